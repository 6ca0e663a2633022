// End to end over loopback UDP: `zmpctl run --backend robot` (the real command line, the robot
// plugin, the runner's real-time pacing) against the emulator (in-process, on its own thread,
// backed by the real ODE plugin), and `zmpctl emulate` itself. The direct ODE run is the
// independent reference for the settled posture. Assertions are on counts and tolerances, never
// on timing, except the watchdog bound, which is the contract.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "zmpctl/robot/emulator.hpp"
#include "zmpctl/robot/protocol.hpp"
#include "zmpctl/host/scenario.hpp"

using namespace zmpctl;

namespace {

using zmpctl::test::read_json;
using zmpctl::test::zmpctl_bin;

std::string balance() { return test::source_path("configs/scenarios/balance.json").string(); }

using Log = test::NumericCsv;
Log read_log(const std::filesystem::path& p) { return test::read_numeric_csv(p); }

/// The scenario with @p set applied, as both the emulator and `zmpctl run` see it.
Scenario scenario(const std::vector<std::string>& set) {
  LoadOptions o;
  o.set = set;
  return load_scenario(balance(), o);
}

std::string set_args(const std::vector<std::string>& set) {
  std::string s;
  for (const auto& a : set) s += " --set '" + a + "'";
  return s;
}

struct RobotRun {
  int rc = -1;
  std::string output;
  nlohmann::json summary;
  Log log, frames;  // log.csv, frames.csv
  EmulatorStats emu;
};

/// Start the emulator on port 0, run the scenario through the robot backend against it.
/// Tests that are not about the watchdog widen it to 0.1 s: on a loaded 2-core machine an
/// emulator thread without real-time scheduling can be held off the CPU for 20 ms.
RobotRun run_robot(const std::string& name, std::vector<std::string> set, EmulatorOptions options,
                   bool default_watchdog = false) {
  if (!default_watchdog) set.push_back("backends.robot.watchdog_s=0.1");
  options.listen = "127.0.0.1:0";
  Emulator emulator(scenario(set), test::registry(), options);
  emulator.start();
  const auto out = test::temp_dir(name);
  RobotRun r;
  r.rc = test::run_command(zmpctl_bin() + " run " + balance() + " --backend robot" + set_args(set) +
                               " --set backends.robot.address=127.0.0.1:" + std::to_string(emulator.port()) +
                               " --out " + out.string(),
                           &r.output);
  emulator.stop();
  r.emu = emulator.stats();
  if (std::filesystem::exists(out / "summary.json")) r.summary = read_json(out / "summary.json");
  if (std::filesystem::exists(out / "log.csv")) r.log = read_log(out / "log.csv");
  if (std::filesystem::exists(out / "frames.csv")) r.frames = read_log(out / "frames.csv");
  return r;
}

std::uint64_t counter(const RobotRun& r, const char* name) {
  const auto& c = r.summary["backend"]["counters"];
  REQUIRE_MESSAGE(c.contains(name), name);
  return c[name].get<std::uint64_t>();
}

// Slope 0.1 rad from theta = 0, with a faster integral gain so that 10 s settle (the slow pole
// of the paper's Kf = 1 needs ~60 s); raw readings behind a non-identity calibration.
const std::vector<std::string> kSettle = {
    "environment.slope_rad=0.1", "initial.joint_angles_rad.ankle=0.0", "phases.balance.laws.ankle.params.kf=10",
    "run.duration_s=10",
    R"(backends.robot.calibration={"encoders":{"ankle":{"direction":-1,"zero_rad":0.3}},)"
    R"("load_cells":{"toe":{"scale_n_per_unit":0.02,"zero":100},"heel":{"scale_n_per_unit":-0.5,"zero":-3}}})"};

}  // namespace

TEST_CASE("robot backend + emulator: the balance scenario settles like the direct ODE run" *
          doctest::test_suite("realtime")) {
  const RobotRun r = run_robot("robot-settle", kSettle, {});
  INFO(r.output);
  REQUIRE(r.rc == 0);
  // The independent reference: the same scenario on ODE directly (lockstep).
  const auto ref_dir = test::temp_dir("robot-settle-ode");
  std::string ref_out;
  REQUIRE(test::run_command(zmpctl_bin() + " run " + balance() + set_args(kSettle) + " --out " + ref_dir.string(),
                            &ref_out) == 0);
  const Log ref = read_log(ref_dir / "log.csv");
  // Means over the last second: encoder quantisation (2 pi / 2^16 = 9.6e-5 rad) times Kp = 500
  // steps the torque by 0.05 N m, i.e. the CoP by 0.05 / (2.5 kg g) = 2 mm, per encoder count;
  // the integral term (Kf) makes the posture dither between counts in a limit cycle that one
  // second does not average out, so the settled means can sit up to half a count apart:
  // 2 counts (0.2 mrad) in angle, half a count's CoP step (1 mm) in CoP, the matching
  // 0.1 * dF / W = 1 mm in the cells (0.2 N); load-cell noise (0.01 N) is far below that.
  // (A tighter 0.5 mm bound failed once in CI at 0.71 mm: a limit cycle, not a bias.)
  auto mean_last_second = [](const Log& log, const std::string& col) {
    const std::size_t ct = log.col("t"), c = log.col(col);
    const double t_end = log.rows.back()[ct];
    double sum = 0.0;
    int n = 0;
    for (const auto& row : log.rows)
      if (row[ct] > t_end - 1.0) {
        sum += row[c];
        ++n;
      }
    return sum / n;
  };
  CHECK(std::abs(mean_last_second(ref, "q.ankle") - 0.1) < 1e-4);  // the reference has settled: theta = slope
  CHECK(std::abs(mean_last_second(r.log, "q.ankle") - mean_last_second(ref, "q.ankle")) < 2e-4);
  MESSAGE("settled means robot/ode: q.ankle "
          << mean_last_second(r.log, "q.ankle") << " / " << mean_last_second(ref, "q.ankle") << ", cop "
          << mean_last_second(r.log, "cop") << " / " << mean_last_second(ref, "cop") << "; loop "
          << r.summary["loop"].dump());
  CHECK(std::abs(mean_last_second(r.log, "cop") - mean_last_second(ref, "cop")) < 1e-3);
  for (const char* c : {"f.toe", "f.heel"})
    CHECK(std::abs(mean_last_second(r.log, c) - mean_last_second(ref, c)) < 0.2);
  CHECK(r.summary["backend"]["name"] == "robot");
  CHECK(r.summary["ticks"] == 10000);
  CHECK(counter(r, "frames_dropped") == 0);
  CHECK(counter(r, "watchdog_trips") == 0);
  CHECK(counter(r, "frames_accepted") > 9000);
  CHECK(r.summary["loop"]["paced"] == true);
  CHECK(r.emu.commands_by_mode[1] > 9000);  // torque commands reached the robot
}

TEST_CASE("robot backend + emulator: 5 % dropped, corrupt, duplicated and reordered frames are counted, never used" *
          doctest::test_suite("realtime")) {
  EmulatorOptions o;
  o.drop = 0.05;
  o.corrupt = 0.02;
  o.duplicate = 0.02;
  o.delay_s = 0.002;
  o.jitter_s = 0.0015;  // more than a period: frames overtake each other
  o.seed = 7;
  std::vector<std::string> set = kSettle;
  set.push_back("run.duration_s=5");
  const RobotRun r = run_robot("robot-faults", set, o);
  INFO(r.output);
  REQUIRE(r.rc == 0);  // it still completes
  CHECK(r.summary["ticks"] == 5000);
  const double sent = static_cast<double>(r.emu.frames_sent);
  CHECK(static_cast<double>(r.emu.frames_dropped) ==
        doctest::Approx(0.05 * (sent + static_cast<double>(r.emu.frames_dropped))).epsilon(0.2));
  // The emulator keeps sending for a moment after the run ends: allow that tail.
  auto near = [](std::uint64_t seen, std::uint64_t injected) {
    const double d = std::abs(static_cast<double>(seen) - static_cast<double>(injected));
    return d <= 5.0 + 0.05 * static_cast<double>(injected);
  };
  const std::uint64_t corrupt = counter(r, "frames_corrupt");
  CHECK(r.emu.frames_corrupted > 40);
  CHECK(near(corrupt, r.emu.frames_corrupted));  // every corrupted frame was rejected by the CRC (or magic ...)
  std::uint64_t by_reason = 0;
  for (const char* k :
       {"frames_bad_crc", "frames_bad_magic", "frames_bad_version", "frames_bad_counts", "frames_bad_length"})
    by_reason += counter(r, k);
  CHECK(by_reason == corrupt);
  CHECK(counter(r, "frames_bad_crc") > corrupt / 2);
  // A duplicated pair overtaken by a newer frame is counted out of order instead (and a duplicated
  // corrupt frame as two corrupt ones), so duplicates seen <= duplicates sent.
  CHECK(counter(r, "frames_duplicate") > r.emu.frames_duplicated / 2);
  CHECK(counter(r, "frames_duplicate") <= r.emu.frames_duplicated + 5);
  MESSAGE("emulator: sent " << r.emu.frames_sent << ", dropped " << r.emu.frames_dropped << ", corrupted "
                            << r.emu.frames_corrupted << ", duplicated " << r.emu.frames_duplicated
                            << "; backend counters " << r.summary["backend"]["counters"].dump());
  CHECK(counter(r, "frames_out_of_order") > 10);
  // Sequence gaps: frames never delivered (dropped) or rejected (corrupt, late).
  CHECK(near(counter(r, "frames_lost"), r.emu.frames_dropped + corrupt + counter(r, "frames_out_of_order")));
  CHECK(counter(r, "watchdog_trips") == 0);
  // Nothing implausible reached the controller: a used corrupt frame would show as a jump.
  const std::size_t cq = r.log.col("q.ankle"), ct = r.log.col("f.toe"), ch = r.log.col("f.heel");
  for (const auto& row : r.log.rows) {
    CHECK(std::abs(row[cq] - 0.05) < 0.06);
    CHECK(row[ct] > -1.0);
    CHECK(row[ct] < 30.0);
    CHECK(row[ch] > -1.0);
    CHECK(row[ch] < 30.0);
  }
  CHECK(std::abs(r.summary["final"]["theta_rad"]["ankle"].get<double>() - 0.1) < 0.01);
}

TEST_CASE("robot backend + emulator: an emulator that dies mid-run stops the run in safe mode within the watchdog" *
          doctest::test_suite("realtime")) {
  EmulatorOptions o;
  o.die_after_s = 3.0;          // robot time
  o.listen_after_death = true;  // keep listening: record when the safe command arrives
  std::vector<std::string> set = kSettle;
  set.push_back("run.log_every=1");
  const RobotRun r = run_robot("robot-die", set, o, /*default_watchdog=*/true);
  INFO(r.output);
  CHECK(r.rc == 1);
  CHECK(r.output.find("watchdog: no valid sensor frame") != std::string::npos);
  CHECK(r.summary["exit_code"] == 1);
  CHECK(r.summary["message"].get<std::string>().find("last good frame #") != std::string::npos);
  CHECK(counter(r, "watchdog_trips") == 1);
  REQUIRE(r.emu.t_died_s > 0.0);
  REQUIRE(r.emu.first_safe_after_death_ns > 0);
  // The contract: safe mode within the watchdog (20 ms) plus one period (1 ms) of the death, plus
  // the emulator's own 1 ms receive poll and 8 ms of scheduling slack on a loaded machine.
  const double latency_ms = 1e-6 * static_cast<double>(r.emu.first_safe_after_death_ns - r.emu.died_ns);
  MESSAGE("safe command " << latency_ms << " ms after the emulator died");
  CHECK(latency_ms >= 15.0);  // not before the watchdog time (the last frame came 1 ms before death)
  CHECK(latency_ms <= 20.0 + 1.0 + 1.0 + 8.0);
  // The log is complete up to the last frame the robot sent before it died (robot time:
  // t_robot; the log's t starts at 0 at the first tick).
  REQUIRE(!r.log.rows.empty());
  const double t_last = r.log.rows.back()[r.log.col("t_robot")];
  CHECK(t_last <= r.emu.t_died_s + 1e-9);
  CHECK(t_last >= r.emu.t_died_s - 0.005);
  CHECK(r.log.rows.size() == r.summary["log_rows"].get<std::size_t>());
  CHECK(r.log.rows.size() >= r.summary["ticks"].get<std::size_t>());
}

TEST_CASE("robot backend + emulator: commands never exceed the limits, even when the law saturates" *
          doctest::test_suite("realtime")) {
  // 0.2 N m cannot hold the 2.5 kg body at 0.05 rad (m g L sin 0.05 = 0.245 N m): the law
  // saturates, the robot tips over to the backend's angle limit, which commands safe mode.
  std::vector<std::string> set = {"initial.joint_angles_rad.ankle=0.05", "run.duration_s=10", "run.log_every=1",
                                  R"(backends.robot.torque_limit_nm={"ankle":0.2})",
                                  R"(backends.robot.joint_limits_rad={"ankle":[-0.15,0.15]})"};
  const RobotRun r = run_robot("robot-limits", set, {});
  INFO(r.output);
  CHECK(r.rc == 1);
  CHECK(r.output.find("joint 'ankle' at 0.15") != std::string::npos);
  CHECK(r.output.find("outside its limits [-0.15, 0.15] rad") != std::string::npos);
  // What the robot received: never beyond 0.2 N m, then safe.
  CHECK(r.emu.commands_by_mode[1] > 100);
  CHECK(r.emu.max_abs_torque_nm[0] <= 0.2);
  CHECK(r.emu.max_abs_torque_nm[0] > 0.19);  // the limit was reached
  CHECK(r.emu.commands_by_mode[2] >= 1);
  // What the law asked for (frames.csv tau_cmd): far more; what the log shows as applied
  // (log.csv tau, frames.csv tau): the clamped torque.
  double max_law = 0.0, max_logged = 0.0;
  for (const auto& row : r.frames.rows) max_law = std::max(max_law, std::abs(row[r.frames.col("tau_cmd.ankle")]));
  for (const auto& row : r.log.rows) max_logged = std::max(max_logged, std::abs(row[r.log.col("tau.ankle")]));
  CHECK(max_law > 1.0);
  CHECK(max_logged <= 0.2);
  CHECK(counter(r, "torque_clamps") > 100);
}

TEST_CASE("robot backend + emulator: a start-up with a dead load cell is refused before any torque" *
          doctest::test_suite("realtime")) {
  EmulatorOptions o;
  o.dead_cells = {"heel"};
  const RobotRun r = run_robot("robot-dead-cell", {"run.duration_s=5"}, o);
  CHECK(r.rc == 1);
  CHECK(r.output.find("refusing to start: load cell 'heel' reads 0.000 N in all 50 frames (dead?)") !=
        std::string::npos);
  CHECK(r.emu.commands_by_mode[0] >= 50);  // disabled during the dry read
  CHECK(r.emu.commands_by_mode[1] == 0);   // never torque
}

TEST_CASE("robot backend + emulator: SIGINT finishes the log and leaves the robot in safe mode" *
          doctest::test_suite("realtime")) {
  Emulator emulator(scenario({}), test::registry(), [] {
    EmulatorOptions o;
    o.listen = "127.0.0.1:0";
    return o;
  }());
  emulator.start();
  const auto out = test::temp_dir("robot-sigint");
  std::string output;
  const int rc = test::run_command("sh -c '" + zmpctl_bin() + " run " + balance() +
                                       " --backend robot --set backends.robot.watchdog_s=0.1"
                                       " --set backends.robot.address=127.0.0.1:" +
                                       std::to_string(emulator.port()) + " --out " + out.string() +
                                       " & p=$!; sleep 1.5; kill -INT $p; wait $p'",
                                   &output);
  emulator.stop();
  INFO(output);
  CHECK(rc == 130);  // a user's stop, not a fall
  const auto summary = read_json(out / "summary.json");
  MESSAGE("emulator under SCHED_FIFO: " << emulator.stats().realtime);
  CHECK(summary["message"].get<std::string>().find("signal") != std::string::npos);
  CHECK(summary["stopped"] == true);
  CHECK(summary["fell"] == false);
  CHECK(summary["complete"] == true);
  CHECK(summary["ticks"].get<int>() > 200);
  CHECK(read_log(out / "log.csv").rows.size() == summary["log_rows"].get<std::size_t>());
  const EmulatorStats s = emulator.stats();
  CHECK(s.commands_by_mode[1] > 200);
  CHECK(s.commands_by_mode[2] >= 1);  // the last word was safe
}

TEST_CASE("zmpctl emulate: the command plays the robot until --die-after-s; the run then stops on the watchdog" *
          doctest::test_suite("realtime")) {
  const auto out = test::temp_dir("robot-emulate-cli");
  std::string output;
  const int free_port = test::free_udp_port();
  REQUIRE(free_port > 0);
  const std::string port = std::to_string(free_port);
  const int rc = test::run_command("sh -c '" + zmpctl_bin() + " emulate " + balance() + " --listen 127.0.0.1:" + port +
                                       " --die-after-s 2 --drop 0.01 --seed 3 > " + (out / "emulate.txt").string() +
                                       " 2>&1 & e=$!; sleep 0.5; " + zmpctl_bin() + " run " + balance() +
                                       " --backend robot --set backends.robot.address=127.0.0.1:" + port + " --out " +
                                       out.string() + "; r=$?; wait $e; exit $r'",
                                   &output);
  INFO(output);
  CHECK(rc == 1);
  CHECK(output.find("watchdog") != std::string::npos);
  std::ifstream in(out / "emulate.txt");
  std::stringstream ss;
  ss << in.rdbuf();
  INFO(ss.str());
  CHECK(ss.str().find("listening on 127.0.0.1:" + port) != std::string::npos);
  CHECK(ss.str().find("died (--die-after-s) at robot time 2") != std::string::npos);
  const auto summary = read_json(out / "summary.json");
  CHECK(summary["backend"]["counters"]["frames_lost"].get<int>() > 0);
}

TEST_CASE("zmpctl emulate and the robot backend: bad input exits 2 naming the option or field") {
  std::string output;
  CHECK(test::run_command(zmpctl_bin() + " emulate " + balance() + " --listen 127.0.0.1:0 --drop 1.5", &output) == 2);
  CHECK(output.find("--drop: not a probability") != std::string::npos);
  CHECK(test::run_command(zmpctl_bin() + " emulate " + balance() + " --listen nonsense", &output) == 2);
  CHECK(output.find("--listen: bad address") != std::string::npos);
  CHECK(test::run_command(zmpctl_bin() + " emulate " + balance() + " --listen 127.0.0.1:0 --dead-cell hel", &output) ==
        2);
  CHECK(output.find("did you mean \"heel\"?") != std::string::npos);
  CHECK(test::run_command(zmpctl_bin() + " emulate " + balance() + " --backend robot --listen 127.0.0.1:0", &output) ==
        2);
  CHECK(output.find("the emulator needs a simulator backend") != std::string::npos);
  CHECK(test::run_command(zmpctl_bin() + " run " + balance() + " --backend robot --set backends.robot.address=nonsense",
                          &output) == 2);
  CHECK(output.find("/backends/robot/address: bad address; expected HOST:PORT") != std::string::npos);
  CHECK(test::run_command(zmpctl_bin() + " run " + test::source_path("configs/scenarios/balance_welded.json").string() +
                              " --backend robot",
                          &output) == 2);
  CHECK(output.find("does not support this contact mode") != std::string::npos);
  // Nobody listening: a run-time refusal (exit 1), not bad input.
  CHECK(test::run_command(
            zmpctl_bin() + " run " + balance() +
                " --backend robot --set backends.robot.address=127.0.0.1:9 --set backends.robot.dry_read_timeout_s=0.3",
            &output) == 1);
  CHECK(output.find("only 0 of 50 sensor frames within 0.3 s") != std::string::npos);
}

TEST_CASE("emulator: the real-time loop allocates nothing, holds the robot until torque, obeys the modes" *
          doctest::test_suite("realtime")) {
  const Scenario sc = scenario({});
  EmulatorOptions o;
  o.listen = "127.0.0.1:0";
  o.drop = 0.1;
  o.corrupt = 0.1;
  o.duplicate = 0.1;
  o.delay_s = 0.001;
  o.jitter_s = 0.0005;
  Emulator emulator(sc, test::registry(), o);
  wire::UdpSocket host(wire::parse_endpoint("127.0.0.1:0"));
  const wire::Endpoint robot = wire::parse_endpoint("127.0.0.1:" + std::to_string(emulator.port()));
  std::array<std::uint8_t, wire::kMaxDatagramBytes> buf{};
  auto command = [&](wire::CommandMode mode, double tau) {
    wire::CommandMessage c;
    static std::uint32_t seq = 0;
    c.sequence = ++seq;
    c.mode = mode;
    c.joints = 1;
    c.torque_nm[0] = tau;
    const std::size_t n = wire::encode(c, buf);
    REQUIRE(host.send(std::span<const std::uint8_t>(buf.data(), n), robot.address));
  };
  emulator.start();
  command(wire::CommandMode::disabled, 0.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  {
    // Only the emulator's thread runs meanwhile (this one sleeps or sends).
    test::AllocationCounter guard;
    for (int i = 0; i < 200; ++i) {
      command(i < 100 ? wire::CommandMode::disabled : wire::CommandMode::torque, 0.3);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    CHECK(guard.count() == 0);
  }
  command(wire::CommandMode::safe, 0.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  emulator.stop();
  const EmulatorStats s = emulator.stats();
  CHECK(s.periods > 200);
  CHECK(s.commands_received == 202);
  CHECK(s.commands_by_mode[0] == 101);
  CHECK(s.commands_by_mode[1] == 100);
  CHECK(s.commands_by_mode[2] == 1);
  CHECK(s.max_abs_torque_nm[0] == 0.3);
  CHECK(s.t_enabled_s > 0.1);  // held in the harness until the first torque command
  CHECK(s.frames_dropped > 0);
  CHECK(s.frames_corrupted > 0);
  CHECK(s.frames_duplicated > 0);
  CHECK(s.frames_delayed > 0);
  // What the host received: valid frames decode, corrupted ones are refused.
  std::size_t ok = 0, bad = 0;
  sockaddr_in from{};
  for (;;) {
    const long n = host.receive(buf, from);
    if (n <= 0) break;
    wire::SensorMessage m;
    (wire::decode(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)), m) == wire::DecodeError::ok
         ? ok
         : bad)++;
  }
  CHECK(ok > 100);
  CHECK(bad > 0);
}

TEST_CASE("emulator: encoders count at the motor: a joint of gear ratio N reads in counts of 2 pi/(counts N)" *
          doctest::test_suite("realtime")) {
  // The paper's robot as built: every joint geared (its actuator blocks), the weight shift.
  LoadOptions lo;
  lo.set = {"robot=" + test::source_path("configs/robots/biped5_paper.json").string()};
  const Scenario sc = load_scenario(test::source_path("configs/scenarios/weight_shift.json").string(), lo);
  EmulatorOptions o;
  o.listen = "127.0.0.1:0";
  o.encoder_counts_per_rev = 2000;
  Emulator emulator(sc, test::registry(), o);
  wire::UdpSocket host(wire::parse_endpoint("127.0.0.1:0"));
  const wire::Endpoint robot = wire::parse_endpoint("127.0.0.1:" + std::to_string(emulator.port()));
  std::array<std::uint8_t, wire::kMaxDatagramBytes> buf{};
  wire::CommandMessage c;
  c.sequence = 1;
  c.mode = wire::CommandMode::disabled;
  c.joints = static_cast<std::uint8_t>(sc.robot.joints().size());
  emulator.start();
  const std::size_t n = wire::encode(c, buf);
  REQUIRE(host.send(std::span<const std::uint8_t>(buf.data(), n), robot.address));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  emulator.stop();
  std::size_t frames = 0, off_old_grid = 0;
  sockaddr_in from{};
  for (;;) {
    const long got = host.receive(buf, from);
    if (got <= 0) break;
    wire::SensorMessage m;
    if (wire::decode(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(got)), m) !=
        wire::DecodeError::ok)
      continue;
    ++frames;
    for (std::size_t j = 0; j < sc.robot.joints().size(); ++j) {
      const Joint& joint = sc.robot.joints()[j];
      REQUIRE(joint.has_actuator);
      const double motor_count = 2.0 * M_PI / (2000.0 * joint.actuator.gear_ratio);
      const double counts = m.angle_rad[j] / motor_count;
      CHECK(std::fabs(counts - std::round(counts)) < 1e-6);  // on the motor's grid
      const double joint_count = 2.0 * M_PI / 2000.0;        // the old joint-turn grid, N times coarser
      const double c2 = m.angle_rad[j] / joint_count;
      off_old_grid += std::fabs(c2 - std::round(c2)) > 1e-6 ? 1 : 0;
    }
  }
  CHECK(frames > 20);
  CHECK(off_old_grid > frames);  // readings finer than a joint-side count: the gear is counted
}
