// Robot logs fit for replay, and `zmpctl replay` on them, end to end: `zmpctl run --backend
// robot` (the real command line) against the in-process emulator (backed by ODE), then the
// log's time base, the last tick, what was applied at a fault, the safe damping on the wire, and
// the controller replay (exact; with a changed gain, the closed-form difference). The realtime
// cases need UDP timing: run them alone (ctest label realtime).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "zmpctl/host/scenario.hpp"
#include "zmpctl/robot/emulator.hpp"

using namespace zmpctl;

namespace {

std::string bin() {
  const char* b = std::getenv("ZMPCTL_BIN");
  return b ? b : test::binary_path("bin/zmpctl").string();
}
std::string balance() { return test::source_path("configs/scenarios/balance.json").string(); }

using test::read_json;
using Csv = test::NumericCsv;
Csv read_csv(const std::filesystem::path& p) { return test::read_numeric_csv(p); }
void write_json(const std::filesystem::path& p, const nlohmann::json& j) { test::write_text(p, j.dump(2) + "\n"); }

std::string set_args(const std::vector<std::string>& set) {
  std::string s;
  for (const auto& a : set) s += " --set '" + a + "'";
  return s;
}

struct RobotRun {
  int rc = -1;
  std::string output;
  std::filesystem::path dir;
  nlohmann::json summary;
  Csv log, frames;
  EmulatorStats emu;
};

/// The emulator on port 0, the scenario through the robot backend against it (watchdog 0.1 s
/// unless @p default_watchdog: a loaded 2-core machine can hold a thread off the CPU for 20 ms).
RobotRun run_robot(const std::string& name, std::vector<std::string> set, EmulatorOptions options = {},
                   bool default_watchdog = false, const std::vector<std::string>& emulator_set = {},
                   const std::string& scenario = balance()) {
  if (!default_watchdog) set.push_back("backends.robot.watchdog_s=0.1");
  options.listen = "127.0.0.1:0";
  LoadOptions lo;
  lo.set = set;
  lo.set.insert(lo.set.end(), emulator_set.begin(), emulator_set.end());
  Emulator emulator(load_scenario(scenario, lo), test::registry(), options);
  emulator.start();
  RobotRun r;
  r.dir = test::temp_dir(name);
  r.rc = test::run_command(bin() + " run " + scenario + " --backend robot" + set_args(set) +
                               " --set backends.robot.address=127.0.0.1:" + std::to_string(emulator.port()) +
                               " --out " + r.dir.string(),
                           &r.output);
  emulator.stop();
  r.emu = emulator.stats();
  if (std::filesystem::exists(r.dir / "summary.json")) r.summary = read_json(r.dir / "summary.json");
  if (std::filesystem::exists(r.dir / "log.csv")) r.log = read_csv(r.dir / "log.csv");
  if (std::filesystem::exists(r.dir / "frames.csv")) r.frames = read_csv(r.dir / "frames.csv");
  return r;
}

int replay(const std::string& args, std::string* output) {
  return test::run_command(bin() + " replay " + args, output);
}

}  // namespace

TEST_CASE("ODE log: t from 0, the stop tick logged although 1005 ticks is not a multiple of log_every = 10") {
  const auto dir = test::temp_dir("log-last-tick-ode");
  std::string out;
  REQUIRE(test::run_command(bin() + " run " + balance() + " --set run.duration_s=1.005 --out " + dir.string(), &out) ==
          0);
  const Csv log = read_csv(dir / "log.csv");
  const auto summary = read_json(dir / "summary.json");
  CHECK(summary["ticks"] == 1005);
  // Ticks 0, 10, …, 1000 (101 rows), and the last tick, 1004, at t = 1.004 s.
  REQUIRE(log.rows.size() == 102);
  CHECK(summary["log_rows"] == 102);
  CHECK(log.at(0, "t") == 0.0);
  CHECK(log.at(100, "t") == doctest::Approx(1.000).epsilon(1e-12));
  CHECK(log.at(101, "t") == doctest::Approx(1.004).epsilon(1e-12));
  CHECK(summary["t_offset_s"] == 0.0);
  // A simulator has no clock of its own: no robot columns, no frames.csv.
  CHECK(!log.has("t_robot"));
  CHECK(!std::filesystem::exists(dir / "frames.csv"));
}

TEST_CASE(
    "robot log: t from 0 at the first tick, the robot's clock in t_robot, the last tick logged, frames.csv exact" *
    doctest::test_suite("realtime")) {
  const RobotRun r = run_robot("replay-log-robot", {"run.duration_s=1.005"});
  INFO(r.output);
  REQUIRE(r.rc == 0);
  REQUIRE(r.summary["ticks"] == 1005);
  REQUIRE(r.log.rows.size() == 102);  // as on ODE: ticks 0, 10, …, 1000 and 1004
  CHECK(r.log.at(0, "t") == 0.0);
  // The emulator's clock started before the run (the dry read alone takes 50 frames = 50 ms).
  const double t0 = r.log.at(0, "t_robot");
  CHECK(t0 > 0.045);
  CHECK(r.summary["t_offset_s"].get<double>() == doctest::Approx(t0).epsilon(1e-9));
  for (std::size_t i = 0; i < r.log.rows.size(); ++i) {
    CAPTURE(i);
    CHECK(std::abs(r.log.at(i, "t") - (r.log.at(i, "t_robot") - t0)) < 1e-9);
  }
  // frames.csv: the same ticks, the tick number itself, the robot clock to the bit (µs on the wire).
  REQUIRE(r.frames.rows.size() == r.log.rows.size());
  CHECK(r.frames.at(101, "tick") == 1004);
  CHECK(r.frames.at(100, "tick") == 1000);
  for (std::size_t i = 0; i < r.frames.rows.size(); ++i) {
    const double us = r.frames.at(i, "t_frame") * 1e6;
    CHECK(std::abs(us - std::round(us)) < 1e-6);
    CHECK(r.frames.at(i, "sequence") == r.log.at(i, "sequence"));
  }
  // Sequence numbers are the robot's: one per emulator period between the first and last row.
  const double periods = (r.log.at(101, "t_robot") - t0) / 1e-3;
  CHECK(r.log.at(101, "sequence") - r.log.at(0, "sequence") == doctest::Approx(periods).epsilon(1e-6));
  // The run's end sent the safe command with the default damping (0.5 N m s/rad), and the
  // emulator applied it as damping until it stopped.
  CHECK(r.emu.last_safe_damping_nms == 0.5);
  CHECK(r.emu.damped_periods > 0);
}

TEST_CASE("robot log: at a watchdog trip tau is the safe command that was sent, not the law's" *
          doctest::test_suite("realtime")) {
  for (const std::string mode : {"damping", "zero_torque"}) {
    CAPTURE(mode);
    EmulatorOptions o;
    o.die_after_s = 1.0;
    o.listen_after_death = true;
    const RobotRun r = run_robot("replay-log-watchdog-" + mode,
                                 {"run.log_every=1", "environment.slope_rad=0.1", "actuator.safe_mode=" + mode}, o,
                                 /*default_watchdog=*/true);
    INFO(r.output);
    REQUIRE(r.rc == 1);
    REQUIRE(r.output.find("watchdog") != std::string::npos);
    REQUIRE(!r.frames.rows.empty());
    const std::size_t last = r.frames.rows.size() - 1;
    const double d = mode == "damping" ? 0.5 : 0.0;
    CHECK(r.emu.last_safe_damping_nms == d);  // the gain on the wire (docs/robot_protocol.md)
    // The law still asked for the torque that holds 0.1 rad (≈ M g L sin 0.1 = 0.49 N m).
    CHECK(std::abs(r.frames.at(last, "tau_cmd.ankle")) > 0.2);
    // A trip found by read() replaces that tick's command by the safe one: mode 2 and
    // τ = −d·θ' at the frame used, in the log. A trip found by advance() comes after the
    // tick's torque was sent: then the last row is that torque command, as sent.
    if (r.frames.at(last, "mode") == 2) {
      CHECK(r.frames.at(last, "mode_cmd") == 1);
      CHECK(r.frames.at(last, "tau.ankle") == -d * r.frames.at(last, "theta_dot.ankle"));
      CHECK(r.log.at(last, "tau.ankle") == doctest::Approx(-d * r.frames.at(last, "theta_dot.ankle")).epsilon(1e-9));
    } else {
      CHECK(r.frames.at(last, "mode") == 1);
      CHECK(r.frames.at(last, "tau.ankle") == r.frames.at(last, "tau_cmd.ankle"));
    }
    // Every torque command before was logged as given.
    for (std::size_t i = 0; i + 1 < last; ++i) {
      CHECK(r.frames.at(i, "mode") == 1);
      CHECK(r.frames.at(i, "tau.ankle") == r.frames.at(i, "tau_cmd.ankle"));
    }
    // Stale frames (the emulator is dead) are flagged: bit 0.
    CHECK((static_cast<int>(r.frames.at(last, "flags")) & 1) == 1);
  }
}

TEST_CASE("zmpctl replay --mode controller: bad inputs are clear errors, exit 2") {
  std::string out;
  CHECK(replay("/nonexistent/run --mode controller", &out) == 2);
  CHECK(out.find("not a run directory") != std::string::npos);
  // A simulator's run has no frames.csv.
  const auto ode = test::temp_dir("replay-bad-ode");
  REQUIRE(test::run_command(bin() + " run " + balance() + " --set run.duration_s=0.05 --out " + ode.string(), &out) ==
          0);
  CHECK(replay(ode.string() + " --mode controller --out " + test::temp_dir("replay-bad-ode-out").string(), &out) == 2);
  CHECK(out.find("no frames.csv") != std::string::npos);
  CHECK(out.find("--backend robot") != std::string::npos);
  // An interrupted run.
  auto summary = read_json(ode / "summary.json");
  summary["complete"] = false;
  write_json(ode / "summary.json", summary);
  CHECK(replay(ode.string() + " --mode controller", &out) == 2);
  CHECK(out.find("interrupted run: its last rows are missing") != std::string::npos);
  // A hand-edited summary: not an object, or no boolean "complete".
  for (const char* text : {"[1, 2]", "{\"complete\": \"yes\"}", "{}"}) {
    test::write_text(ode / "summary.json", text);
    INFO(text);
    CHECK(replay(ode.string() + " --mode controller", &out) == 2);
    CHECK(out.find((ode / "summary.json").string()) != std::string::npos);
    CHECK(out.find("record the run again") != std::string::npos);
    CHECK(out.find("json.exception") == std::string::npos);
  }
  std::filesystem::remove(ode / "summary.json");
  CHECK(replay(ode.string() + " --mode controller", &out) == 2);
  CHECK(out.find("interrupted run") != std::string::npos);
}

TEST_CASE(
    "zmpctl replay --mode controller: a robot log replays bit for bit; a changed Kd differs by exactly -dKd*theta'" *
    doctest::test_suite("realtime")) {
  const RobotRun r = run_robot("replay-controller", {"run.log_every=1", "run.duration_s=2", "environment.slope_rad=0.1",
                                                     "initial.joint_angles_rad.ankle=0.0"});
  INFO(r.output);
  REQUIRE(r.rc == 0);
  std::string out;
  const auto same = test::temp_dir("replay-controller-same");
  CHECK(replay(r.dir.string() + " --mode controller --out " + same.string(), &out) == 0);
  INFO(out);
  const auto cmp = read_json(same / "comparison.json");
  CHECK(cmp["exact"] == true);
  CHECK(cmp["ticks_compared"] == 2000);
  CHECK(cmp["ticks_differing"] == 0);
  CHECK(std::filesystem::exists(same / "report.md"));
  CHECK(std::filesystem::exists(same / "controller" / "frames.csv"));

  // eq. (4): tau = -Kd theta' + Kp (theta_d - theta) + Kf tau_f: Kd 30 -> 31 changes every
  // command by -(theta' - theta'_0) (no velocity filter, no clamp at these torques), and nothing
  // else: the bumpless start sets tau_f(0) = (tau(0-) + Kd theta'_0) / Kf (docs/model.md 1.2), so
  // the first tick's rate theta'_0 enters every later command through the integral state.
  const auto kd = test::temp_dir("replay-controller-kd");
  CHECK(replay(r.dir.string() + " --mode controller --set phases.balance.laws.ankle.params.kd=31 --out " + kd.string(),
               &out) == 1);
  const auto diff = read_json(kd / "comparison.json");
  CHECK(diff["exact"] == false);
  double max_rate = 0.0;
  std::size_t moving = 0;
  const double rate0 = r.frames.at(0, "theta_dot.ankle");
  for (std::size_t i = 0; i < r.frames.rows.size(); ++i) {
    const double v = std::abs(r.frames.at(i, "theta_dot.ankle") - rate0);
    max_rate = std::max(max_rate, v);
    moving += v != 0.0 ? 1 : 0;
  }
  REQUIRE(max_rate > 1e-3);
  const auto& j = diff["joints"][0];
  CHECK(j["joint"] == "ankle");
  CHECK(j["max_abs_nm"].get<double>() == doctest::Approx(max_rate).epsilon(1e-9));
  // (A tick whose −θ' is below half an ulp of its τ keeps its bits: measured 2 of 3000.)
  CHECK(static_cast<double>(j["ticks_differing"].get<std::size_t>()) >= 0.99 * static_cast<double>(moving));
  CHECK(out.find("ticks differ") != std::string::npos);

  // Refusals on this robot log: another robot, a decimated log, a gap in the ticks.
  CHECK(replay(r.dir.string() + " --mode controller --set robot=" +
                   test::source_path("configs/robots/single_link_l002.json").string(),
               &out) == 2);
  CHECK(out.find("a log from another robot") != std::string::npos);
  auto summary = read_json(r.dir / "summary.json");
  summary["log_every"] = 10;
  write_json(r.dir / "summary.json", summary);
  CHECK(replay(r.dir.string() + " --mode controller", &out) == 2);
  CHECK(out.find("a decimated log: controller mode needs every tick") != std::string::npos);
  CHECK(out.find("run.log_every=1") != std::string::npos);
  summary["log_every"] = 1;
  write_json(r.dir / "summary.json", summary);
  {
    std::ifstream in(r.dir / "frames.csv");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    const auto a = text.find('\n', text.find('\n', text.find('\n') + 1) + 1);  // after header and 2 rows
    const auto b = text.find('\n', a + 1);
    text.erase(a, b - a);  // drop the row of tick 2
    std::ofstream(r.dir / "frames.csv") << text;
  }
  CHECK(replay(r.dir.string() + " --mode controller", &out) == 2);
  CHECK(out.find("ticks missing") != std::string::npos);
}

namespace {

struct OpenLoop {
  nlohmann::json engine;  // comparison.json "engines"[0]
  double early(const std::string& signal) const {
    for (const auto& s : engine["signals"])
      if (s["signal"] == signal) return s["early_error"].get<double>();
    FAIL("no signal " << signal);
    return 0.0;
  }
};

OpenLoop open_loop(const std::filesystem::path& run, const std::string& name, const std::string& backend = "ode") {
  const auto out = test::temp_dir(name);
  std::string text;
  const int rc = replay(run.string() + " --mode open-loop --backends " + backend + " --out " + out.string(), &text);
  INFO(text);
  REQUIRE(rc == 0);
  const auto j = read_json(out / "comparison.json");
  REQUIRE(j["engines"].size() == 1);
  return OpenLoop{j["engines"][0]};
}

}  // namespace

TEST_CASE("zmpctl replay --mode open-loop: ODE predicts an ODE log over the whole run; restarts carry the rates") {
  // A simulator's own log (every tick, 10 digits): from t = 0 the prediction starts where the
  // run did and follows it to the end within the floors; restarts mid-run start from the
  // recorded angles and rates (InitialState::theta_dot_radps) with freshly placed contacts.
  const auto dir = test::temp_dir("replay-open-loop-ode-log");
  std::string out;
  REQUIRE(test::run_command(bin() + " run " + balance() +
                                " --set run.log_every=1 --set run.duration_s=3 --set environment.slope_rad=0.1 --out " +
                                dir.string(),
                            &out) == 0);
  const OpenLoop ol = open_loop(dir, "replay-open-loop-ode-log-out");
  CHECK(ol.engine["horizon_s"].get<double>() == doctest::Approx(2.999).epsilon(1e-9));
  // Open-loop balance is unstable (pole +6.07 1/s: sqrt(m g l / I) = sqrt(2.5 * 9.81 * 0.2 / 0.1333)),
  // so a restart's small contact transient grows e-fold every 0.16 s; measured 0.50-0.54 s.
  REQUIRE(ol.engine["curve"].size() == 6);
  for (const auto& c : ol.engine["curve"]) {
    CAPTURE(c.dump());
    CHECK(c["horizon_s"].get<double>() > 0.3);
  }
  // A decimated log cannot drive a simulator tick by tick.
  const auto dec = test::temp_dir("replay-open-loop-decimated");
  REQUIRE(test::run_command(bin() + " run " + balance() + " --set run.duration_s=0.5 --out " + dec.string(), &out) ==
          0);
  CHECK(replay(dec.string() + " --mode open-loop --backends ode", &out) == 2);
  CHECK(out.find("a decimated log") != std::string::npos);
  CHECK(out.find("run.log_every=1") != std::string::npos);
}

TEST_CASE("zmpctl replay --mode open-loop: an emulator log is predicted to its noise; a 10 % mass error shows" *
          doctest::test_suite("realtime")) {
  // The emulator (ODE) quantises the encoders to 2^16 counts per turn and adds N(0, 0.01 N) to
  // each load cell. A prediction restarted from the recorded (quantised) angle with the right
  // model has, over its first 20 ms, the mean error of the quantisation, q/sqrt(12) =
  // 2.77e-5 rad, and of the cell noise, E|N(0, s)| = s sqrt(2/pi) = 0.0080 N.
  const std::vector<std::string> set = {"run.log_every=1", "run.duration_s=2"};
  const RobotRun right = run_robot("replay-open-loop-right", set);
  INFO(right.output);
  REQUIRE(right.rc == 0);
  const OpenLoop r = open_loop(right.dir, "replay-open-loop-right-out");
  const double quantum = 2.0 * M_PI / 65536.0;
  CHECK(r.early("q.ankle") == doctest::Approx(quantum / std::sqrt(12.0)).epsilon(0.3));
  CHECK(r.early("f.toe") == doctest::Approx(0.01 * std::sqrt(2.0 / M_PI)).epsilon(0.4));
  CHECK(r.early("f.heel") == doctest::Approx(0.01 * std::sqrt(2.0 / M_PI)).epsilon(0.4));
  CHECK(r.early("force_total") < 0.03);

  // The emulator's body 10 % heavier (2.75 kg instead of 2.5): the load cells carry
  // 0.25 kg * 9.81 m/s^2 = 2.4525 N more than the model predicts from the first step, and the
  // prediction leaves its band sooner.
  nlohmann::json robot = read_json(test::source_path("configs/robots/single_link_l010.json"));
  for (auto& l : robot["links"])
    if (l["name"] == "body") l["mass_kg"] = 2.75;
  const auto heavy_file = test::temp_dir("replay-open-loop-heavy-robot") / "single_link_l010_heavy.json";
  write_json(heavy_file, robot);
  const RobotRun heavy = run_robot("replay-open-loop-heavy", set, {}, false, {"robot=" + heavy_file.string()});
  INFO(heavy.output);
  REQUIRE(heavy.rc == 0);
  const OpenLoop h = open_loop(heavy.dir, "replay-open-loop-heavy-out");
  CHECK(h.early("force_total") == doctest::Approx(0.25 * 9.81).epsilon(0.05));
  MESSAGE("median horizon: right model " << r.engine["median_horizon_s"] << " s, body 10 % heavier "
                                         << h.engine["median_horizon_s"] << " s");
  // (The median over the restarts, not the single prediction from t = 0: how long that one lasts
  // depends on the run's first frames, measured 0.03-0.28 s with the right model.)
  CHECK(h.engine["median_horizon_s"].get<double>() < r.engine["median_horizon_s"].get<double>());
}

TEST_CASE(
    "zmpctl replay: the weight shift through the robot backend against an ODE emulator replays exactly, and "
    "ODE predicts every joint to the encoders' quantisation" *
    doctest::test_suite("realtime")) {
  // The 5-link robot in double support at the experiment's 1 ms loop (weight_shift.json, eq. (26)
  // + (38)); the emulator's harness holds the posture at the physics step before the run starts.
  const std::vector<std::string> set = {"run.log_every=1", "run.duration_s=3", "run.control_period_s=0.001"};
  const RobotRun r = run_robot("replay-weight-shift", set, {}, false, {},
                               test::source_path("configs/scenarios/weight_shift.json").string());
  INFO(r.output);
  // 3 s of the 5 s ramp: the scenario's end-state checks are not met yet (exit 4), but it stands.
  REQUIRE((r.rc == 0 || r.rc == 4));
  REQUIRE(r.summary["fell"] == false);
  REQUIRE(r.summary["complete"] == true);
  std::string out;
  const auto ctl = test::temp_dir("replay-weight-shift-controller");
  CHECK(replay(r.dir.string() + " --mode controller --out " + ctl.string(), &out) == 0);
  CHECK(read_json(ctl / "comparison.json")["exact"] == true);
  const OpenLoop ol = open_loop(r.dir, "replay-weight-shift-open-loop");
  const double level = 2.0 * M_PI / 65536.0 / std::sqrt(12.0);  // quantisation's mean error, 2.77e-5 rad
  for (const char* q : {"q.right_ankle", "q.right_hip", "q.left_hip", "q.left_ankle"}) {
    CAPTURE(q);
    CHECK(ol.early(q) < 1.5 * level);
  }
  CHECK(ol.engine["median_horizon_s"].get<double>() > 0.1);
}
