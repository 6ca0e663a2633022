// A corpus of malformed and hostile inputs, each through the real command line (no shell in
// between: run_argv). Every one must be refused with exit code 2 and a message that names the
// file (or option) and the place (JSON pointer or line); none may crash, abort with a raw
// library message, or let gnuplot or a shell interpret user text. Inputs are the files under
// tests/data/hostile/ or generated here (deep nesting, files that are folders, ...).
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_support.hpp"

namespace {

using zmpctl::test::read_text;
using zmpctl::test::scenario_path;
using zmpctl::test::write_text;
using zmpctl::test::zmpctl_bin;

namespace fs = std::filesystem;

std::string hostile(const std::string& name) {
  return zmpctl::test::source_path("tests/data/hostile/" + name).string();
}

struct Outcome {
  int code = -1;
  std::string text;
};
Outcome cli(std::vector<std::string> args) {
  args.insert(args.begin(), zmpctl_bin());
  Outcome o;
  o.code = zmpctl::test::run_argv(args, &o.text);
  return o;
}
bool has(const Outcome& o, const std::string& s) { return o.text.find(s) != std::string::npos; }
/// A 0.2 s run of balance.json into @p out, for the plot cases; fails the case if it does not run.
void short_balance_run(const fs::path& out) {
  const Outcome o = cli({"run", scenario_path("balance.json"), "--set", "run.duration_s=0.2", "--out", out.string()});
  INFO(o.text);
  REQUIRE(o.code == 0);
}
/// Checks a plot into @p figs: exit 0 and a drawn cop.png, or, without gnuplot, exit 2 saying so.
/// Returns whether there is a figure to look at.
bool check_plot(const Outcome& o, const fs::path& figs) {
  if (has(o, "gnuplot not found")) {
    CHECK(o.code == 2);
    return false;
  }
  CHECK(o.code == 0);
  const bool drawn = fs::exists(figs / "cop.png") && fs::file_size(figs / "cop.png") > 1000;
  CHECK(drawn);
  return drawn;
}
std::size_t count(const std::string& text, const std::string& s) {
  std::size_t n = 0;
  for (auto p = text.find(s); p != std::string::npos; p = text.find(s, p + 1)) ++n;
  return n;
}
// No raw library text: nlohmann's exception tags, libstdc++'s stream errors, an abort.
void check_no_raw_message(const Outcome& o) {
  CHECK_FALSE(has(o, "[json.exception"));
  CHECK_FALSE(has(o, "basic_filebuf"));
  CHECK_FALSE(has(o, "terminate called"));
  CHECK_FALSE(has(o, "bad_alloc"));
  CHECK_FALSE(has(o, "internal error"));
}

}  // namespace

TEST_CASE("hostile: 100000 nested arrays under an unknown key are refused, not a stack overflow") {
  const auto dir = zmpctl::test::temp_dir("hostile-deep");
  std::string text = read_text(hostile("overflow_number.json"));
  text.replace(text.find("1e400"), 5, "0.0");
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  text.insert(text.find('{') + 1, "\n  \"zzz\": " + deep + ",");
  write_text(dir / "deep.json", text);
  fs::copy_file(hostile("robot_ok.json"), dir / "robot_ok.json");
  for (const std::string cmd : {"validate", "run"}) {
    std::vector<std::string> args{cmd, (dir / "deep.json").string()};
    if (cmd == "run") args.insert(args.end(), {"--out", (dir / "out").string()});
    const Outcome o = cli(args);
    INFO(cmd << ": " << o.text);
    CHECK(o.code == 2);
    CHECK(has(o, (dir / "deep.json").string() + ": /zzz"));
    CHECK(has(o, "nesting too deep"));
    CHECK(has(o, "line 2"));
    check_no_raw_message(o);
  }
  // The same through --set.
  const std::string deep_arg = std::string(30000, '[') + std::string(30000, ']');  // one argv string < 128 kB
  const Outcome o = cli({"validate", scenario_path("balance.json"), "--set", "environment.x=" + deep_arg});
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(has(o, "nesting too deep"));
  CHECK(has(o, "--set environment.x="));
}

TEST_CASE("hostile: a number beyond a double, in a file and through --set, names the file and the pointer") {
  Outcome o = cli({"validate", hostile("overflow_number.json")});
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(has(o, hostile("overflow_number.json") + ": /environment/slope_rad: number out of range"));
  CHECK(has(o, "1e400 at line 5"));
  check_no_raw_message(o);
  for (const std::string cmd : {"validate", "run"}) {
    o = cli(
        {cmd, scenario_path("balance.json"), "--set", "environment.slope_rad=1e400", "--set", "run.duration_s=0.1"});
    INFO(o.text);
    CHECK(o.code == 2);
    CHECK(has(o, "--set environment.slope_rad=1e400: /environment/slope_rad: number out of range"));
    check_no_raw_message(o);
  }
  o = cli({"validate", scenario_path("balance.json"), "--set", "run.duration_s=-1e999"});
  CHECK(o.code == 2);
  CHECK(has(o, "/run/duration_s: number out of range"));
}

TEST_CASE("hostile: a folder where a file is expected") {
  const auto dir = zmpctl::test::temp_dir("hostile-folder");
  Outcome o = cli({"validate", dir.string()});
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(has(o, dir.string() + ": /: is a directory"));
  check_no_raw_message(o);
  // The robot path of a scenario is a folder.
  o = cli({"run", hostile("robot_is_a_folder.json"), "--out", (dir / "out").string()});
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(has(o, hostile("robot_is_a_folder.json") + ": /robot: cannot read the robot description"));
  CHECK(has(o, "is a directory"));
  check_no_raw_message(o);
  // A file given as a run directory to plot, and a run directory without log.csv.
  write_text(dir / "file.txt", "x");
  o = cli({"plot", (dir / "file.txt").string()});
  CHECK(o.code == 2);
  CHECK(has(o, (dir / "file.txt").string() + ": not a directory"));
  o = cli({"plot", dir.string()});
  CHECK(o.code == 2);
  CHECK(has(o, dir.string() + ": no log.csv"));
}

TEST_CASE("hostile: run --out and plot --out onto a regular file exit 2 with the path") {
  const auto dir = zmpctl::test::temp_dir("hostile-out");
  write_text(dir / "taken", "a file");
  Outcome o =
      cli({"run", scenario_path("balance.json"), "--set", "run.duration_s=0.1", "--out", (dir / "taken").string()});
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(has(o, "--out " + (dir / "taken").string() + ": exists and is not a directory"));
  o = cli(
      {"run", scenario_path("balance.json"), "--set", "run.duration_s=0.1", "--out", (dir / "taken" / "sub").string()});
  CHECK(o.code == 2);
  CHECK(has(o, "--out " + (dir / "taken" / "sub").string() + ": cannot create the directory"));
  // A real run for plot to read, then plot onto the file.
  o = cli({"run", scenario_path("balance.json"), "--set", "run.duration_s=0.2", "--out", (dir / "run").string()});
  REQUIRE(o.code == 0);
  o = cli({"plot", (dir / "run").string(), "--out", (dir / "taken").string()});
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(
      (has(o, "--out " + (dir / "taken").string() + ": exists and is not a directory") || has(o, "gnuplot not found")));
  check_no_raw_message(o);
  o = cli({"compare", scenario_path("balance.json"), "--backends", "ode", "--out", (dir / "taken").string()});
  CHECK(o.code == 2);
  CHECK(has(o, "--out " + (dir / "taken").string() + ": exists and is not a directory"));
}

TEST_CASE("hostile: an unknown subcommand is named") {
  const Outcome o = cli({"valdiate", scenario_path("balance.json")});
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(has(o, "unknown command \"valdiate\""));
  CHECK(has(o, "did you mean \"validate\"?"));
}

TEST_CASE("hostile: a key given twice is refused, naming both places, in scenarios and robot files") {
  Outcome o = cli({"validate", hostile("duplicate_key.json")});
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(has(o, hostile("duplicate_key.json") + ": /environment/slope_rad: duplicate key \"slope_rad\""));
  CHECK(has(o, "at line 5, column 5 and again at line 7, column 5"));
  o = cli({"run", hostile("duplicate_key_in_robot.json")});
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(has(o, hostile("robot_duplicate_key.json") + ": /name: duplicate key \"name\""));
  CHECK(has(o, "line 2, column 3 and again at line 3, column 3"));
  o = cli(
      {"validate", scenario_path("balance.json"), "--set", "fall={\"max_abs_phi_rad\": 1, \"max_abs_phi_rad\": 2}"});
  CHECK(o.code == 2);
  CHECK(has(o, "/fall/max_abs_phi_rad: duplicate key"));
}

TEST_CASE("hostile: validate refuses a huge run.duration_s as run does, at once and without allocating for it") {
  for (const std::string cmd : {"validate", "run"}) {
    const Outcome o = cli({cmd, scenario_path("balance.json"), "--set", "run.duration_s=1e300"});
    INFO(cmd << ": " << o.text);
    CHECK(o.code == 2);
    CHECK(has(o, scenario_path("balance.json") + ": /run/duration_s: too many ticks"));
    check_no_raw_message(o);
  }
}

TEST_CASE("hostile: physics step and total work have bounds from physics and cost") {
  // Below 1 us (the stiffest contact, 1e6 N/m on a foot, has a period of milliseconds).
  Outcome o = cli({"validate", scenario_path("balance.json"), "--set", "backends.ode.physics_step_s=1e-9"});
  INFO(o.text);
  CHECK(o.code == 2);
  // The pointer is where the key is in the file: /backends/ode/physics_step_s (no /params level).
  CHECK(has(o, scenario_path("balance.json") + ": /backends/ode/physics_step_s"));
  CHECK_FALSE(has(o, "/backends/ode/params"));
  // 2e7 ticks x 100 physics steps = 2e9 > 1e9.
  for (const std::string cmd : {"validate", "run"}) {
    o = cli({cmd, scenario_path("balance.json"), "--set", "run.duration_s=20000", "--set",
             "backends.ode.physics_step_s=1e-5"});
    INFO(cmd << ": " << o.text);
    CHECK(o.code == 2);
    CHECK(has(o, scenario_path("balance.json") + ": /run/duration_s: run too long for its physics step"));
    CHECK(has(o, "2e+09 physics steps"));
  }
}

TEST_CASE("hostile: initial joint angles beyond the robot's joint limits are refused by validate") {
  // single_link_l010.json: ankle angle_limits_rad [-1.2, 1.2].
  const Outcome o = cli({"validate", scenario_path("balance.json"), "--set", "initial.joint_angles_rad.ankle=2.0"});
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(has(o, scenario_path("balance.json") + ": /initial/joint_angles_rad/ankle: out of range"));
  CHECK(has(o, "(value from --set initial.joint_angles_rad.ankle=2.0)"));
  CHECK(has(o, "expected a number in [-1.2, 1.2], found number 2.0"));
}

TEST_CASE("hostile: one bad value in a robot file gives one error, no false unknown keys") {
  const Outcome o = cli({"validate", hostile("one_bad_value_in_robot.json")});
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(has(o, hostile("robot_negative_mass.json") + ": /links/0/mass_kg: out of range"));
  CHECK(count(o.text, "error: ") == 1);
  CHECK_FALSE(has(o, "unknown key"));
  CHECK(has(o, "\n1 error\n"));
}

TEST_CASE("hostile: robot names that would break the log's CSV header are refused") {
  const Outcome o = cli({"validate", hostile("comma_in_joint_name.json")});
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(has(o, hostile("robot_comma_in_name.json") + ": /joints/0/name: invalid name"));
}

TEST_CASE("hostile: compare refuses a backend name that is a path") {
  const auto dir = zmpctl::test::temp_dir("hostile-compare");
  const Outcome o =
      cli({"compare", scenario_path("balance.json"), "--backends", "../../escape", "--out", dir.string()});
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(has(o, "--backends: /: invalid backend name"));
  CHECK_FALSE(fs::exists(dir.parent_path().parent_path() / "escape"));
}

TEST_CASE("hostile: plot titles and run folder names are data, never gnuplot or shell syntax") {
  const auto dir = zmpctl::test::temp_dir("hostile-plot");
  // A run folder whose name is itself an injection attempt.
  const fs::path run = dir / "it's a \"run\" `touch BACKQUOTE` $(touch DOLLAR)";
  short_balance_run(run);
  const std::string marker = (dir / "PWNED").string();
  const std::vector<std::string> titles = {
      "it's an apostrophe",
      "x'; system('touch " + marker + "'); print '",
      "x\"; system(\"touch " + marker + "\"); print \"",
      "`touch " + marker + "`",
      "@ARG0 $(touch " + marker + ") \\n\nnew line",
      "unicode \xc3\xa9 and a tab\t",
  };
  for (const auto& t : titles) {
    fs::remove_all(dir / "figs");
    const Outcome o = cli({"plot", run.string(), "--out", (dir / "figs").string(), "--title", t});
    INFO(t << ": " << o.text);
    if (!check_plot(o, dir / "figs")) continue;
    const std::string script = read_text(dir / "figs" / "figures.gp");
    // No byte of the title or the folder name is in the script as text.
    CHECK(script.find("touch") == std::string::npos);
    CHECK(script.find("apostrophe") == std::string::npos);
  }
  CHECK_FALSE(fs::exists(marker));
  for (const char* f : {"BACKQUOTE", "DOLLAR"}) {
    CHECK_FALSE(fs::exists(dir / f));
    CHECK_FALSE(fs::exists(fs::current_path() / f));
  }
}

TEST_CASE("hostile: plot draws a run whose summary.json lacks, mistypes or garbles its fields") {
  // The summary of an interrupted run (written when it starts) has no environment or backend;
  // a hand-edited one may have anything. plot labels such a run by its folder name and draws it.
  const auto dir = zmpctl::test::temp_dir("hostile-plot-summary");
  const fs::path run = dir / "run";
  short_balance_run(run);
  const std::vector<std::string> summaries = {
      R"({"complete": true})",
      R"({"complete": false, "scenario": "x"})",
      R"({"environment": 5, "backend": [1, 2]})",
      R"({"environment": {"slope_rad": "steep"}, "backend": {"name": null}})",
      R"({"environment": {}, "backend": {}})",
      R"([1, 2, 3])",
      R"("just a string")",
      R"({"complete": "yes", "t_logged_s": "soon"})",
      "{not json",
      "",
  };
  for (const auto& text : summaries) {
    write_text(run / "summary.json", text);
    fs::remove_all(dir / "figs");
    const Outcome o = cli({"plot", run.string(), "--out", (dir / "figs").string()});
    INFO("summary.json = " << text << "\n" << o.text);
    CHECK(o.text.find("internal error") == std::string::npos);
    check_plot(o, dir / "figs");
  }
}

TEST_CASE(
    "hostile: plot on a log.csv with a non-numeric or short row is exit 2 naming the row; a cut-off last line is "
    "left out") {
  const auto dir = zmpctl::test::temp_dir("hostile-plot-rows");
  short_balance_run(dir / "run");
  const std::string log = read_text(dir / "run" / "log.csv");
  REQUIRE(log.size() > 100);
  std::vector<std::string> lines;
  for (std::size_t a = 0, b; (b = log.find('\n', a)) != std::string::npos; a = b + 1)
    lines.push_back(log.substr(a, b - a));
  REQUIRE(lines.size() > 5);
  auto with_row3 = [&](const std::string& row, bool trailing_newline = true) {
    std::string text;
    for (std::size_t i = 0; i < lines.size(); ++i) text += (i == 3 ? row : lines[i]) + "\n";
    if (!trailing_newline) text += row;
    write_text(dir / "run" / "log.csv", text);
  };
  // A number replaced by text in data row 3 (line 4): named by row, line and column.
  std::string bad = lines[3];
  const std::size_t comma = bad.find(',');  // t, then phase: the first cell is t
  bad = "abc" + bad.substr(comma);
  with_row3(bad);
  Outcome o = cli({"plot", (dir / "run").string(), "--out", (dir / "figs").string()});
  INFO(o.text);
  CHECK(o.code == 2);
  CHECK(has(o, "log.csv: row 3 (line 4) column t: not a number (\"abc\")"));
  // A row with a cell missing.
  with_row3(lines[3].substr(0, lines[3].rfind(',')));
  o = cli({"plot", (dir / "run").string(), "--out", (dir / "figs").string()});
  CHECK(o.code == 2);
  CHECK(has(o, "log.csv: row 3 (line 4) has "));
  // The log as written plus a final line a kill cut off mid-number: drawn, the cut line left out.
  std::string text = log + lines.back().substr(0, lines.back().size() / 2);
  write_text(dir / "run" / "log.csv", text);
  fs::remove_all(dir / "figs");
  o = cli({"plot", (dir / "run").string(), "--out", (dir / "figs").string()});
  check_plot(o, dir / "figs");
}
