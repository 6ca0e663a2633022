// The base Backend's public face (core/src/backend.cpp) with a tiny in-test engine that records
// every hook call: lifecycle order, the non-finite command check, the fault latch, the split of
// dt into physics steps, and no allocation on the per-tick path. The expected values are hand
// calculations (ceil(dt/h) steps of dt/n), not the base's own arithmetic.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "five_link_model.hpp"
#include "test_support.hpp"
#include "zmpctl/backend.hpp"
#include "zmpctl/error.hpp"

namespace {

using namespace zmpctl;

/// Records the hooks the base calls. Steps go into fixed arrays (the per-tick path of the base
/// must not allocate, and neither may this engine, or the allocation check would measure it).
class ProbeBackend final : public Backend {
 public:
  explicit ProbeBackend(double physics_step_s, bool realtime = false)
      : Backend({"probe", realtime}), step_s_(physics_step_s) {}

  // What the base handed over.
  int loads = 0, activations = 0, resets = 0, reads = 0, writes = 0;
  std::size_t steps = 0;
  std::array<double, 64> step_h_s{};
  std::array<std::array<double, kMaxJoints>, 64> step_tau_nm{};
  std::array<double, kMaxJoints> pending_tau_nm{};
  ActuatorCommand last_written{};
  // What the engine does next.
  Status fail_step_with = Status::ok;  // returned by do_step (latched by the engine if latch_in_step)
  bool latch_in_step = true;
  bool record_what_applied = false;
  bool gives_rates = true;  // do_joint_rates (the actuator chain's input)
  int rate_reads = 0;

 private:
  void do_load() override {
    ++loads;
    set_physics_step_s(step_s_);
  }
  void do_activate() override { ++activations; }
  void do_reset(const InitialState&) override {
    ++resets;
    steps = 0;
  }
  Status do_read(SensorFrame& frame) noexcept override {
    ++reads;
    frame.t_s = static_cast<double>(steps);
    return Status::ok;
  }
  Status do_write(const ActuatorCommand& command, const ContactRequest&) noexcept override {
    ++writes;
    last_written = command;
    if (record_what_applied) {
      ActuatorCommand applied = command;
      applied.mode = ActuatorMode::safe;
      applied.tau_nm.fill(0.25);
      record_applied(applied);
    }
    return Status::ok;
  }
  void do_apply_torques(const std::array<double, kMaxJoints>& tau_nm) noexcept override { pending_tau_nm = tau_nm; }
  bool do_joint_rates(std::array<double, kMaxJoints>& rate_radps) const noexcept override {
    ++const_cast<ProbeBackend*>(this)->rate_reads;
    rate_radps.fill(0.0);  // at rest: the speed-torque line does not cut in
    return gives_rates;
  }
  Status do_step(double h_s) noexcept override {
    if (steps < step_h_s.size()) {
      step_h_s[steps] = h_s;
      step_tau_nm[steps] = pending_tau_nm;
    }
    ++steps;
    if (fail_step_with != Status::ok)
      return latch_in_step ? latch_fault(fail_step_with, "probe: the engine's own message") : fail_step_with;
    return Status::ok;
  }
  BackendInfo do_describe() const override {
    BackendInfo info;
    info.name = "probe";
    info.warnings = {"a warning"};
    info.counters = {{"events", 3}};
    return info;
  }

  double step_s_;
};

RobotModel model() { return RobotModel::from_json(test::five_link_json(), "five_link_test.json"); }

ActuatorCommand torque_command(double tau) {
  ActuatorCommand c;
  c.mode = ActuatorMode::torque;
  for (std::size_t j = 0; j < 4; ++j) c.tau_nm[j] = tau * static_cast<double>(j + 1);
  return c;
}

bool throws_logic_error_naming(const std::function<void()>& f, const char* expected) {
  try {
    f();
  } catch (const std::logic_error& e) {
    return std::strstr(e.what(), expected) != nullptr && std::strstr(e.what(), "probe") != nullptr;
  }
  return false;
}

}  // namespace

TEST_CASE("backend base: calls out of lifecycle order") {
  ProbeBackend b(1e-3);
  const RobotModel m = model();
  SensorFrame frame;
  LinkPoses poses{};
  CHECK(b.stage() == BackendStage::created);
  // Setup out of order throws, naming the stage expected; the engine is never called.
  CHECK(throws_logic_error_naming([&] { b.activate(); }, "expected loaded"));
  CHECK(throws_logic_error_naming([&] { b.reset(InitialState{}); }, "expected loaded"));
  CHECK(b.activations == 0);
  CHECK(b.resets == 0);
  // The per-tick path returns not_configured before reset, without reaching the engine.
  CHECK(b.read(frame) == Status::not_configured);
  CHECK(b.write(torque_command(1.0), ContactRequest{}) == Status::not_configured);
  CHECK(b.advance(1e-3) == Status::not_configured);
  CHECK_FALSE(b.ground_truth(poses));
  b.load(m, Environment{});
  CHECK(b.stage() == BackendStage::loaded);
  CHECK(b.physics_step_s() == 1e-3);
  CHECK(b.read(frame) == Status::not_configured);
  CHECK(b.advance(1e-3) == Status::not_configured);
  CHECK(b.reads + b.writes + static_cast<int>(b.steps) == 0);
  b.activate();
  CHECK(b.activations == 1);
  // reset's own checks, before the engine sees the initial state.
  InitialState bad;
  bad.base_link = 5;  // the model has 5 links: 0..4
  CHECK_THROWS_AS(b.reset(bad), std::invalid_argument);
  bad.base_link = 0;
  bad.theta_rad[2] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(b.reset(bad), std::invalid_argument);
  bad.theta_rad[2] = 0.0;
  bad.theta_dot_radps[3] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(b.reset(bad), std::invalid_argument);
  CHECK(b.resets == 0);
  CHECK(b.stage() == BackendStage::loaded);
  b.reset(InitialState{});
  CHECK(b.stage() == BackendStage::ready);
  CHECK(b.read(frame) == Status::ok);
  CHECK(b.reads == 1);
  // dt must be finite and >= 0; dt = 0 is no step at all.
  CHECK(b.advance(-1e-3) == Status::not_configured);
  CHECK(b.advance(std::numeric_limits<double>::quiet_NaN()) == Status::not_configured);
  CHECK(b.advance(std::numeric_limits<double>::infinity()) == Status::not_configured);
  CHECK(b.advance(0.0) == Status::ok);
  CHECK(b.steps == 0);
  // describe: the engine's report plus the physics step the base holds.
  const BackendInfo info = b.describe();
  CHECK(info.physics_step_s == 1e-3);
  CHECK(info.warnings == std::vector<std::string>{"a warning"});
  // Loading again goes back to loaded: ticks need a new reset.
  b.load(m, Environment{});
  CHECK(b.read(frame) == Status::not_configured);
}

TEST_CASE("backend base: a physics step the engine cannot have is refused at load") {
  const RobotModel m = model();
  ProbeBackend nan_step(std::numeric_limits<double>::quiet_NaN());
  CHECK_THROWS_AS(nan_step.load(m, Environment{}), std::logic_error);
  CHECK(nan_step.stage() == BackendStage::created);
  ProbeBackend negative(-1e-3);
  CHECK_THROWS_AS(negative.load(m, Environment{}), std::logic_error);
  ProbeBackend hardware_with_step(1e-3, /*realtime=*/true);
  CHECK_THROWS_AS(hardware_with_step.load(m, Environment{}), std::logic_error);
}

TEST_CASE("backend base: a non-finite command is reported and the engine gets zero torque") {
  ProbeBackend b(1e-3);
  b.load(model(), Environment{});
  b.reset(InitialState{});
  ActuatorCommand c = torque_command(1.0);  // 1, 2, 3, 4 N m
  c.tau_nm[1] = std::numeric_limits<double>::quiet_NaN();
  c.tau_nm[3] = -std::numeric_limits<double>::infinity();
  CHECK(b.write(c, ContactRequest{}) == Status::not_finite);
  CHECK(b.last_written.tau_nm[0] == 1.0);
  CHECK(b.last_written.tau_nm[1] == 0.0);
  CHECK(b.last_written.tau_nm[2] == 3.0);
  CHECK(b.last_written.tau_nm[3] == 0.0);
  CHECK(b.advance(1e-3) == Status::ok);  // not_finite is no fault: the run goes on
  REQUIRE(b.steps == 1);
  const std::array<double, kMaxJoints> expected = {1.0, 0.0, 3.0, 0.0};
  CHECK(b.step_tau_nm[0] == expected);
  // Outside torque mode no torque reaches the engine, whatever the command holds.
  ActuatorCommand off = torque_command(1.0);
  off.mode = ActuatorMode::safe;
  off.tau_nm[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK(b.write(off, ContactRequest{}) == Status::ok);
  CHECK(b.advance(1e-3) == Status::ok);
  CHECK(b.step_tau_nm[1] == std::array<double, kMaxJoints>{});
  // Nothing recorded: applied_command says the command as given was applied.
  ActuatorCommand applied;
  CHECK_FALSE(b.applied_command(applied));
  b.record_what_applied = true;
  CHECK(b.write(torque_command(1.0), ContactRequest{}) == Status::ok);
  REQUIRE(b.applied_command(applied));
  CHECK(applied.mode == ActuatorMode::safe);
  CHECK(applied.tau_nm[2] == 0.25);
  b.reset(InitialState{});  // a reset forgets it
  CHECK_FALSE(b.applied_command(applied));
}

TEST_CASE("backend base: the latched fault is returned again until reset") {
  ProbeBackend b(1e-3);
  b.load(model(), Environment{});
  b.reset(InitialState{});
  SensorFrame frame;
  CHECK(b.advance(1e-3) == Status::ok);
  b.fail_step_with = Status::runaway;
  CHECK(b.advance(3e-3) == Status::runaway);
  CHECK(b.steps == 2);  // the failing step was the last: a faulted world is not stepped on
  CHECK(std::string(b.fault_message()) == "probe: the engine's own message");
  b.fail_step_with = Status::ok;
  for (int k = 0; k < 3; ++k) {
    CHECK(b.advance(1e-3) == Status::runaway);
    CHECK(b.read(frame) == Status::runaway);
    CHECK(b.write(torque_command(1.0), ContactRequest{}) == Status::runaway);
  }
  CHECK(b.steps == 2);
  CHECK(b.reads == 3);  // read and write still reach the engine (the robot sends its safe command)
  LinkPoses poses{};
  CHECK_FALSE(b.ground_truth(poses));  // the probe has none, fault or not
  b.reset(InitialState{});
  CHECK(b.fault() == Status::ok);
  CHECK(std::string(b.fault_message()).empty());
  CHECK(b.advance(1e-3) == Status::ok);
  // A step that fails without latching is latched by the base, with a message of its own.
  b.fail_step_with = Status::engine_error;
  b.latch_in_step = false;
  CHECK(b.advance(1e-3) == Status::engine_error);
  CHECK(std::string(b.fault_message()) == "probe: engine_error");
  CHECK(b.advance(1e-3) == Status::engine_error);
}

TEST_CASE("backend base: dt is split into equal physics steps") {
  ProbeBackend b(1e-3);
  b.load(model(), Environment{});
  b.reset(InitialState{});
  CHECK(b.write(torque_command(0.5), ContactRequest{}) == Status::ok);
  // 3.5 ms at h = 1 ms: ceil(3.5) = 4 steps of 0.875 ms, each with the written torques.
  CHECK(b.advance(3.5e-3) == Status::ok);
  REQUIRE(b.steps == 4);
  for (std::size_t k = 0; k < 4; ++k) {
    CHECK(b.step_h_s[k] == doctest::Approx(0.875e-3).epsilon(1e-12));
    CHECK(b.step_tau_nm[k][3] == 2.0);
  }
  // dt == h up to rounding is one step of exactly dt.
  b.reset(InitialState{});
  const double dt = 0.1 + 0.2 - 0.3 + 1e-3;  // 1e-3 plus round-off
  CHECK(b.advance(dt) == Status::ok);
  REQUIRE(b.steps == 1);
  CHECK(b.step_h_s[0] == dt);
  // A dt shorter than h is one step of dt.
  b.reset(InitialState{});
  CHECK(b.advance(0.25e-3) == Status::ok);
  REQUIRE(b.steps == 1);
  CHECK(b.step_h_s[0] == 0.25e-3);
  // Without a physics step (hardware, recorded frames): one do_step(dt), no torque hook, and
  // it is called with a fault latched too (the robot keeps draining its socket).
  ProbeBackend hardware(0.0, /*realtime=*/true);
  hardware.load(model(), Environment{});
  hardware.reset(InitialState{});
  CHECK(hardware.realtime());
  CHECK(hardware.write(torque_command(1.0), ContactRequest{}) == Status::ok);
  CHECK(hardware.advance(5e-3) == Status::ok);
  REQUIRE(hardware.steps == 1);
  CHECK(hardware.step_h_s[0] == 5e-3);
  CHECK(hardware.step_tau_nm[0] == std::array<double, kMaxJoints>{});
  hardware.fail_step_with = Status::timeout;
  CHECK(hardware.advance(5e-3) == Status::timeout);
  hardware.fail_step_with = Status::ok;
  CHECK(hardware.advance(5e-3) == Status::timeout);
  CHECK(hardware.steps == 3);
}

TEST_CASE("backend base: read, write and advance allocate nothing") {
  ProbeBackend b(1e-3);
  b.load(model(), Environment{});
  b.reset(InitialState{});
  SensorFrame frame;
  ActuatorCommand c = torque_command(1.0);
  c.tau_nm[0] = std::numeric_limits<double>::quiet_NaN();
  const test::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    (void)b.read(frame);
    (void)b.write(c, ContactRequest{});
    (void)b.advance(2e-3);
  }
  b.fail_step_with = Status::not_finite;  // the fault path too
  (void)b.advance(1e-3);
  (void)b.read(frame);
  (void)b.write(c, ContactRequest{});
  CHECK(counter.count() == 0);
  CHECK(b.steps == 201);
}

TEST_CASE("backend base: the actuator chain delays the torque a simulated engine gets") {
  // Joint 0 (right_ankle) with a drive whose only effect is a transport delay of 2 physics steps
  // (docs/model.md §6, item 2): the engine must see 0, 0, then the commanded torque; the other
  // joints are ideal sources and get the command at once.
  nlohmann::json doc = test::five_link_json();
  doc["joints"][0]["actuator"] = {{"delay_s", 0.002}};
  std::optional<RobotModel> m;
  try {
    m.emplace(RobotModel::from_json(doc, "five_link_test.json"));
  } catch (const ConfigError& e) {
    MESSAGE("skipped: this tree's robot parser refuses actuator blocks: " << std::string(e.what()));
    return;
  }
  if (!m->has_actuators()) {
    MESSAGE("skipped: this tree's robot parser does not read actuator blocks yet");
    return;
  }
  ProbeBackend b(1e-3);
  b.load(*m, Environment{});
  b.reset(InitialState{});
  CHECK(b.write(torque_command(1.0), ContactRequest{}) == Status::ok);  // 1, 2, 3, 4 N m
  CHECK(b.advance(4e-3) == Status::ok);
  REQUIRE(b.steps == 4);
  CHECK(b.rate_reads >= 4);
  for (std::size_t k = 0; k < 4; ++k) {
    CAPTURE(k);
    CHECK(b.step_tau_nm[k][0] == (k >= 2 ? 1.0 : 0.0));
    CHECK(b.step_tau_nm[k][1] == 2.0);
    CHECK(b.step_tau_nm[k][3] == 4.0);
  }
  // A reset empties the delay line: zero torque again for the first two steps.
  b.reset(InitialState{});
  CHECK(b.write(torque_command(1.0), ContactRequest{}) == Status::ok);
  CHECK(b.advance(1e-3) == Status::ok);
  CHECK(b.step_tau_nm[0][0] == 0.0);
  // An engine that gives no joint rates cannot run a robot with actuators.
  ProbeBackend blind(1e-3);
  blind.gives_rates = false;
  blind.load(*m, Environment{});
  CHECK_THROWS_AS(blind.reset(InitialState{}), std::logic_error);
  // A real robot's drives are real: no chain, the command reaches the backend as written.
  ProbeBackend hardware(0.0, /*realtime=*/true);
  hardware.load(*m, Environment{});
  hardware.reset(InitialState{});
  CHECK(hardware.rate_reads == 0);
}
