// The robot backend (sims/robot) through the real loader, against a hand-played robot: a UDP
// socket in the test that sends crafted sensor frames and reads the commands. Checks the dry
// read, calibration, frame filtering and its counters, torque and angle limits, the watchdog,
// and that the per-tick path allocates nothing.
#include <doctest/doctest.h>

#include <atomic>
#include <cstdlib>
#include <chrono>
#include <cmath>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "zmpctl/backend.hpp"
#include "zmpctl/robot/protocol.hpp"

using namespace zmpctl;

namespace {

struct FakeRobot {
  wire::UdpSocket socket{wire::parse_endpoint("127.0.0.1:0")};
  sockaddr_in host{};
  bool have_host = false;
  std::uint32_t sequence = 100;
  std::uint64_t timestamp_us = 5'000'000;
  double angle_raw = 0.05;                  // raw encoder angle
  std::array<double, 2> cells{7.25, 12.5};  // raw toe, heel
  std::uint32_t faults = 0;
  bool noise = true;
  std::vector<wire::CommandMessage> commands;

  std::string address() const { return "127.0.0.1:" + std::to_string(socket.local_port()); }

  wire::SensorMessage frame() {
    wire::SensorMessage m;
    m.sequence = ++sequence;
    timestamp_us += 1000;
    m.timestamp_us = timestamp_us;
    m.joints = 1;
    m.cells = 2;
    m.faults = faults;
    m.angle_rad[0] = angle_raw;
    m.velocity_radps[0] = 0.0;
    const double n = noise ? 1e-3 * static_cast<double>(sequence % 7) : 0.0;
    m.cell_raw[0] = cells[0] == 0.0 ? 0.0 : cells[0] + n;  // a cell at 0 is a dead one: no noise
    m.cell_raw[1] = cells[1] == 0.0 ? 0.0 : cells[1] + n;
    return m;
  }
  void send(const wire::SensorMessage& m, int flip_bit = -1) {
    std::array<std::uint8_t, wire::kMaxDatagramBytes> b{};
    const std::size_t n = wire::encode(m, b);
    if (flip_bit >= 0) b[static_cast<std::size_t>(flip_bit) / 8] ^= static_cast<std::uint8_t>(1u << (flip_bit % 8));
    REQUIRE(have_host);
    REQUIRE(socket.send(std::span<const std::uint8_t>(b.data(), n), host));
  }
  /// Read every waiting command; returns how many.
  std::size_t receive(double wait_s = 0.0) {
    if (wait_s > 0.0) (void)socket.wait_readable(wait_s);
    std::size_t got = 0;
    std::array<std::uint8_t, wire::kMaxDatagramBytes> b{};
    for (;;) {
      sockaddr_in from{};
      const long n = socket.receive(b, from);
      if (n <= 0) break;
      wire::CommandMessage c;
      if (wire::decode(std::span<const std::uint8_t>(b.data(), static_cast<std::size_t>(n)), c) !=
          wire::DecodeError::ok)
        continue;
      host = from;
      have_host = true;
      commands.push_back(c);
      ++got;
    }
    return got;
  }
};

/// Stream frames every ms (answering the dry read) until stopped.
class Streamer {
 public:
  explicit Streamer(FakeRobot& r)
      : robot_(r), thread_([this] {
          while (!stop_) {
            robot_.receive(0.001);
            if (robot_.have_host) robot_.send(robot_.frame());
          }
        }) {}
  ~Streamer() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

 private:
  FakeRobot& robot_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

RobotModel single_link() {
  return RobotModel::from_file(test::source_path("configs/robots/single_link_l010.json").string());
}

PluginPtr<Backend> make(const nlohmann::json& params) {
  return test::registry().create<Backend>("robot", params, "test.json", "/backends/robot");
}

std::uint64_t counter(const Backend& b, const std::string& name) {
  for (const auto& [n, v] : b.describe().counters)
    if (n == name) return v;
  FAIL("no counter " << name);
  return 0;
}

InitialState initial(double theta) {
  InitialState s;
  s.theta_rad[0] = theta;
  return s;
}

/// Calibration used below: θ = −(raw − 0.1), F_toe = 2 (raw − 1), heel identity.
nlohmann::json calibrated_params(const FakeRobot& r) {
  return {{"address", r.address()},
          {"calibration",
           {{"encoders", {{"ankle", {{"direction", -1}, {"zero_rad", 0.1}}}}},
            {"load_cells", {{"toe", {{"scale_n_per_unit", 2.0}, {"zero", 1.0}}}}}}},
          {"torque_limit_nm", {{"ankle", 5.0}}}};
}

std::string refusal(FakeRobot& robot, const nlohmann::json& params, double initial_theta = 0.05) {
  auto b = make(params);
  b->load(single_link(), Environment{});
  b->activate();
  Streamer s(robot);
  try {
    b->reset(initial(initial_theta));
  } catch (const std::runtime_error& e) {
    s.stop();
    robot.receive();
    for (const auto& c : robot.commands) CHECK(c.mode == wire::CommandMode::disabled);  // never any torque
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("robot backend: dry read, calibration, frame filtering with counters, limits, no allocation" *
          doctest::test_suite("realtime")) {
  FakeRobot robot;
  auto b = make(calibrated_params(robot));
  CHECK(b->realtime());
  b->load(single_link(), Environment{});
  b->activate();
  {
    Streamer s(robot);
    b->reset(initial(0.05));
  }
  robot.receive();
  REQUIRE(robot.commands.size() >= 50);
  for (const auto& c : robot.commands) CHECK(c.mode == wire::CommandMode::disabled);  // dry read: no torque
  robot.commands.clear();

  SensorFrame f;
  // A new frame: calibrated, time is the robot's.
  auto m = robot.frame();
  robot.send(m);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  REQUIRE(b->read(f) == Status::ok);
  CHECK(f.theta_rad[0] == doctest::Approx(-(0.05 - 0.1)));
  CHECK(f.cell_force_n[0] == doctest::Approx(2.0 * (m.cell_raw[0] - 1.0)));
  CHECK(f.cell_force_n[1] == doctest::Approx(m.cell_raw[1]));
  CHECK(f.t_s == doctest::Approx(static_cast<double>(m.timestamp_us) * 1e-6));
  CHECK((f.status & kSensorStale) == 0);
  const std::uint64_t accepted0 = counter(*b, "frames_accepted");
  const std::uint64_t superseded0 = counter(*b, "frames_superseded");
  const std::uint64_t lost0 = counter(*b, "frames_lost");

  // Duplicate, out of order, stale (clock did not advance), corrupt, wrong shape, foreign.
  robot.send(m);  // duplicate
  auto old = m;
  old.sequence -= 5;
  robot.send(old);  // out of order
  auto stale = robot.frame();
  stale.timestamp_us = m.timestamp_us;
  robot.send(stale);                      // newer sequence, same robot time
  robot.send(robot.frame(), 8 * 40 + 3);  // one bit flipped in the payload
  auto shape = robot.frame();
  shape.joints = 2;
  robot.send(shape);
  {
    wire::UdpSocket other(wire::parse_endpoint("127.0.0.1:0"));
    std::array<std::uint8_t, wire::kMaxDatagramBytes> buf{};
    const std::size_t n = wire::encode(robot.frame(), buf);
    REQUIRE(other.send(std::span<const std::uint8_t>(buf.data(), n), robot.host));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const double theta_before = f.theta_rad[0];
  REQUIRE(b->read(f) == Status::ok);
  CHECK((f.status & kSensorStale) != 0);  // nothing usable arrived
  CHECK(f.theta_rad[0] == theta_before);
  CHECK(counter(*b, "frames_duplicate") == 1);
  CHECK(counter(*b, "frames_out_of_order") == 1);
  CHECK(counter(*b, "frames_stale") == 1);
  CHECK(counter(*b, "frames_corrupt") == 1);
  CHECK(counter(*b, "frames_bad_crc") == 1);
  CHECK(counter(*b, "frames_wrong_shape") == 1);
  CHECK(counter(*b, "frames_foreign") == 1);
  CHECK(counter(*b, "frames_dropped") == 6);
  CHECK(counter(*b, "frames_accepted") == accepted0);

  // Two new frames in one read: the newest is used, the other superseded; gaps are counted lost.
  robot.angle_raw = 0.04;
  robot.send(robot.frame());
  robot.angle_raw = 0.03;
  robot.sequence += 2;  // two frames never sent
  robot.send(robot.frame());
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  REQUIRE(b->read(f) == Status::ok);
  CHECK(f.theta_rad[0] == doctest::Approx(0.07));
  CHECK(counter(*b, "frames_superseded") == superseded0 + 1);
  CHECK(counter(*b, "frames_lost") == lost0 + 2 + 4);  // and the 4 consumed by the rejected frames above

  // Commands: clamped to the backend's limit, in the robot's direction; NaN never sent.
  ActuatorCommand cmd;
  cmd.mode = ActuatorMode::torque;
  cmd.tau_nm[0] = 100.0;
  CHECK(b->write(cmd, {}) == Status::limit_clamped);
  cmd.tau_nm[0] = -2.0;
  CHECK(b->write(cmd, {}) == Status::ok);
  cmd.tau_nm[0] = std::nan("");
  CHECK(b->write(cmd, {}) == Status::not_finite);
  cmd.mode = ActuatorMode::safe;
  CHECK(b->write(cmd, {}) == Status::ok);
  REQUIRE(robot.receive(0.1) >= 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  robot.receive();
  REQUIRE(robot.commands.size() == 4);
  CHECK(robot.commands[0].mode == wire::CommandMode::torque);
  CHECK(robot.commands[0].torque_nm[0] == -5.0);  // direction −1, |τ| ≤ 5
  CHECK(robot.commands[1].torque_nm[0] == 2.0);
  CHECK(robot.commands[2].torque_nm[0] == 0.0);
  CHECK(robot.commands[3].mode == wire::CommandMode::safe);
  CHECK(robot.commands[3].ack_sequence == robot.sequence);
  CHECK(counter(*b, "torque_clamps") == 1);

  // The per-tick path allocates nothing.
  {
    cmd.mode = ActuatorMode::torque;
    cmd.tau_nm[0] = 1.0;
    robot.send(robot.frame());
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    test::AllocationCounter guard;
    for (int i = 0; i < 20; ++i) {
      (void)b->read(f);
      (void)b->write(cmd, {});
      (void)b->advance(1e-3);
    }
    CHECK(guard.count() == 0);
  }

  // Beyond the joint limits (the model's [-1.2, 1.2] rad): safe mode and a latched fault.
  robot.angle_raw = 0.1 - 1.3;  // θ = 1.3
  robot.send(robot.frame());
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  (void)b->read(f);
  CHECK(f.theta_rad[0] == doctest::Approx(1.3));
  robot.receive();
  robot.commands.clear();
  cmd.tau_nm[0] = 1.0;
  CHECK(b->write(cmd, {}) == Status::runaway);
  CHECK(b->advance(1e-3) == Status::runaway);
  CHECK(std::string(b->fault_message()).find("joint 'ankle' at 1.3000 rad outside its limits") != std::string::npos);
  robot.receive(0.1);
  REQUIRE(!robot.commands.empty());
  for (const auto& c : robot.commands) CHECK(c.mode == wire::CommandMode::safe);
}

TEST_CASE("robot backend: the watchdog commands safe mode and names the last good frame" *
          doctest::test_suite("realtime")) {
  FakeRobot robot;
  auto b = make({{"address", robot.address()}, {"watchdog_s", 0.02}});
  b->load(single_link(), Environment{});
  b->activate();
  {
    Streamer s(robot);
    b->reset(initial(0.05));
  }
  SensorFrame f;
  (void)b->read(f);
  const std::uint64_t last = f.sequence;
  robot.receive();
  robot.commands.clear();
  // Nothing arrives any more. (Bounds with scheduling slack: 20 ms is the contract.)
  const auto t0 = std::chrono::steady_clock::now();
  Status s = Status::ok;
  while (s == Status::ok && std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(500)) {
    std::this_thread::sleep_for(std::chrono::microseconds(500));
    s = b->advance(1e-3);
  }
  const double waited_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  CHECK(s == Status::timeout);
  // The last frame came at most a few ms before t0; 40 ms of slack for a loaded machine (this
  // thread is not real-time). The tight bound is checked end to end in test_robot_emulator.cpp.
  CHECK(waited_ms >= 10.0);
  CHECK(waited_ms < 60.0);
  const std::string msg = b->fault_message();
  CHECK(msg.find("watchdog") != std::string::npos);
  CHECK(msg.find("limit 20.0 ms") != std::string::npos);
  CHECK(msg.find("last good frame #" + std::to_string(last)) != std::string::npos);
  CHECK(counter(*b, "watchdog_trips") == 1);
  robot.receive(0.1);
  REQUIRE(robot.commands.size() >= 3);  // safe_repeats
  for (const auto& c : robot.commands) CHECK(c.mode == wire::CommandMode::safe);
  // Whatever the law asks afterwards, the robot gets the safe command.
  robot.commands.clear();
  ActuatorCommand cmd;
  cmd.mode = ActuatorMode::torque;
  cmd.tau_nm[0] = 3.0;
  CHECK(b->write(cmd, {}) == Status::timeout);
  robot.receive(0.1);
  REQUIRE(robot.commands.size() == 1);
  CHECK(robot.commands[0].mode == wire::CommandMode::safe);
}

TEST_CASE("robot backend: start-up refused for a dead, stuck or faulty sensor, a wrong weight or posture, no robot" *
          doctest::test_suite("realtime")) {
  FakeRobot robot;
  const nlohmann::json p = {{"address", robot.address()}};
  robot.cells = {25.0, 0.0};
  CHECK(refusal(robot, p).find("load cell 'heel' reads 0.000 N in all 50 frames (dead?)") != std::string::npos);
  robot.cells = {12.5, 12.5};
  robot.noise = false;
  CHECK(refusal(robot, p).find("load cell 'toe' reads 12.500 N in all 50 frames (stuck?)") != std::string::npos);
  robot.noise = true;
  robot.cells = {1.0, 1.0};
  CHECK(refusal(robot, p).find("the load cells carry 2.") != std::string::npos);
  robot.cells = {12.5, 1000.0};
  CHECK(refusal(robot, p).find("load cell 'heel' reads 1000.") != std::string::npos);
  robot.cells = {12.5, 12.5};
  robot.faults = wire::kFaultCell0 << 1;
  CHECK(refusal(robot, p).find("the robot reports faults 0x00000200 (load cell 'heel')") != std::string::npos);
  robot.faults = 0;
  robot.angle_raw = 0.6;
  CHECK(refusal(robot, p).find("joint 'ankle' is at 0.6000 rad, the scenario starts at 0.0500 rad") !=
        std::string::npos);
  robot.angle_raw = 1.5;
  CHECK(refusal(robot, p).find("encoder 'ankle' reads 1.5000 rad, outside its limits") != std::string::npos);
  robot.angle_raw = std::nan("");
  CHECK(refusal(robot, p).find("encoder 'ankle' reads a non-finite value") != std::string::npos);
  // Nobody there.
  auto b = make({{"address", "127.0.0.1:9"}, {"dry_read_timeout_s", 0.2}});
  b->load(single_link(), Environment{});
  b->activate();
  CHECK_THROWS_WITH(b->reset(initial(0.05)), doctest::Contains("only 0 of 50 sensor frames within 0.2 s"));
}

TEST_CASE("robot backend: bad parameters are set-up errors naming the field") {
  CHECK_THROWS_WITH(make({{"address", "localhost"}}), doctest::Contains("/backends/robot/address: bad address"));
  CHECK_THROWS_WITH(make({{"address", "127.0.0.1:99999"}}), doctest::Contains("port beyond 65535"));
  auto b = make({{"calibration", {{"encoders", {{"ankel", {{"direction", -1}}}}}}}});
  try {
    b->load(single_link(), Environment{});
    FAIL("accepted");
  } catch (const ConfigError& e) {
    CHECK(e.issues().at(0).pointer == "/backends/robot/calibration/encoders/ankel");
    CHECK(e.issues().at(0).hint == "did you mean \"ankle\"?");
  }
}

TEST_CASE("robot backend: load opens nothing, activate binds; zmpctl validate never binds the UDP port") {
  // The port is taken by this test: whoever binds it next fails with EADDRINUSE.
  wire::UdpSocket holder{wire::parse_endpoint("127.0.0.1:0")};
  const std::string bind = "127.0.0.1:" + std::to_string(holder.local_port());
  auto b = make({{"bind", bind}});
  b->load(single_link(), Environment{});  // configure: must not touch the port
  const std::string cannot_bind = "cannot bind UDP " + bind;
  CHECK_THROWS_WITH(b->activate(), doctest::Contains(cannot_bind.c_str()));
  CHECK_THROWS_WITH(b->reset(initial(0.05)), doctest::Contains("before activate()"));

  const char* env_bin = std::getenv("ZMPCTL_BIN");
  const std::string zmpctl = env_bin ? env_bin : test::binary_path("bin/zmpctl").string();
  const std::string scenario = test::source_path("configs/scenarios/balance.json").string();
  const std::string args = " " + scenario + " --backend robot --set backends.robot.bind=" + bind +
                           " --set backends.robot.dry_read_timeout_s=0.2";
  std::string output;
  const int validate_rc = test::run_command(zmpctl + " validate" + args, &output);
  INFO(output);
  CHECK(validate_rc == 0);
  // The control: `run` does bind, so with the port taken it stops before the dry read.
  const auto out = test::temp_dir("robot-validate-bind");
  std::string run_output;
  const int run_rc = test::run_command(zmpctl + " run" + args + " --out " + out.string(), &run_output);
  INFO(run_output);
  CHECK(run_rc != 0);
  CHECK(run_output.find("cannot bind UDP " + bind) != std::string::npos);
}
