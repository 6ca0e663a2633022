// The robot file's actuator block through the real command line: `zmpctl validate` accepts the
// paper's robot (configs/robots/biped5_paper.json) in the shipped 5-link scenario, and refuses a
// bad actuator value with exit 2, naming the robot file and the JSON pointer of the value.
#include <doctest/doctest.h>

#include <filesystem>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Outcome {
  int code = -1;
  std::string text;
};
Outcome cli(std::vector<std::string> args) {
  args.insert(args.begin(), zmpctl::test::zmpctl_bin());
  Outcome o;
  o.code = zmpctl::test::run_argv(args, &o.text);
  return o;
}
bool has(const Outcome& o, const std::string& s) { return o.text.find(s) != std::string::npos; }

json paper_robot() { return zmpctl::test::read_json(zmpctl::test::source_path("configs/robots/biped5_paper.json")); }

/// biped5_paper.json with one edit, written to @p dir/robot.json; returns its path.
std::string robot_with(const fs::path& dir, int joint, const std::string& key, const json& value) {
  json r = paper_robot();
  r["joints"][joint]["actuator"][key] = value;
  const fs::path p = dir / "robot.json";
  zmpctl::test::write_text(p, r.dump(2));
  return p.string();
}

}  // namespace

TEST_CASE("actuator block: validate accepts weight_shift.json with the paper's robot") {
  const Outcome o =
      cli({"validate", zmpctl::test::scenario_path("weight_shift.json"), "--set", "robot=../robots/biped5_paper.json"});
  INFO(o.text);
  CHECK(o.code == 0);
  CHECK(has(o, ": ok (backend ode"));
}

TEST_CASE("actuator block: validate refuses a value outside its motor class with exit 2 and the pointer") {
  const fs::path dir = zmpctl::test::temp_dir("actuator-class");
  // 50 N m at a hip: a peak torque in the wrong unit or for another motor.
  const std::string robot = robot_with(dir, 1, "peak_torque_nm", 50.0);
  const Outcome o = cli({"validate", zmpctl::test::scenario_path("weight_shift.json"), "--set", "robot=" + robot});
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(has(o, robot + ": /joints/1/actuator/peak_torque_nm: outside the plausible range of motor class "
                       "\"geared_dc_10_20w\""));
  CHECK(has(o, "peak torque at the joint in [3, 8] N m"));
  CHECK(has(o, "found peak torque at the joint = 50 N m"));
}

TEST_CASE("actuator block: validate refuses a delay that is no multiple of the physics step") {
  const fs::path dir = zmpctl::test::temp_dir("actuator-delay");
  const std::string robot = robot_with(dir, 3, "delay_s", 0.00025);  // 2.5 steps of 0.1 ms
  const Outcome o = cli({"validate", zmpctl::test::scenario_path("weight_shift.json"), "--set", "robot=" + robot});
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(has(o, robot + ": /joints/3/actuator/delay_s: the transport delay must be a whole number of physics steps "
                       "(0.0001 s)"));
  CHECK(has(o, "use 0.0002 or 0.0003"));
  // The same robot on a 0.05 ms physics step: 5 steps, accepted.
  const Outcome fine = cli({"validate", zmpctl::test::scenario_path("weight_shift.json"), "--set", "robot=" + robot,
                            "--set", "backends.ode.physics_step_s=0.00005", "--set", "run.control_period_s=0.0001"});
  INFO(fine.text);
  CHECK(fine.code == 0);
}

TEST_CASE("actuator block: an inline robot's bad value is reported at /robot/joints/<i>/actuator/<key>") {
  const fs::path dir = zmpctl::test::temp_dir("actuator-inline");
  json sc = zmpctl::test::read_json(zmpctl::test::source_path("configs/scenarios/weight_shift.json"));
  sc["robot"] = paper_robot();
  const fs::path file = dir / "inline.json";
  zmpctl::test::write_text(file, sc.dump(2));
  const Outcome ok = cli({"validate", file.string()});
  INFO(ok.text);
  CHECK(ok.code == 0);
  const Outcome o = cli({"validate", file.string(), "--set", "robot.joints.0.actuator.gear_ratio=0"});
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(has(o, file.string() + ": /robot/joints/0/actuator/gear_ratio: out of range (value from --set "
                               "robot.joints.0.actuator.gear_ratio=0); expected a number > 0, found number 0"));
  const Outcome typo = cli({"validate", file.string(), "--set", "robot.joints.2.actuator.backlash=0.01"});
  INFO(typo.text);
  CHECK(typo.code == 2);
  CHECK(has(typo, "/robot/joints/2/actuator/backlash: unknown key"));
  CHECK(has(typo, "did you mean \"backlash_rad\"?"));
  // A number beyond a double through --set: refused where the value is read, not as infinity.
  const Outcome huge = cli({"validate", file.string(), "--set", "robot.joints.1.actuator.peak_torque_nm=1e400"});
  INFO(huge.text);
  CHECK(huge.code == 2);
  CHECK(has(huge, "/robot/joints/1/actuator/peak_torque_nm: number out of range"));
}
