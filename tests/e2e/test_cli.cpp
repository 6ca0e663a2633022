// The command line contract (docs/cli.md): outputs, exit codes 0 / 1 / 2, messages.
#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace {

using zmpctl::test::read_text;
using zmpctl::test::scenario_path;
using zmpctl::test::zmpctl_bin;

std::vector<std::string> csv_header(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cols;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ',')) cols.push_back(c);
  return cols;
}
std::size_t csv_rows(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) ++n;
  return n - 1;
}

}  // namespace

TEST_CASE("zmpctl run writes log.csv, summary.json and config.resolved.json and exits 0") {
  const auto out = zmpctl::test::temp_dir("cli-run");
  std::string output;
  const int rc =
      zmpctl::test::run_command(zmpctl_bin() + " run " + scenario_path("balance.json") +
                                    " --set run.duration_s=2 --set environment.slope_rad=0.1 --out " + out.string(),
                                &output);
  INFO(output);
  REQUIRE(rc == 0);
  const auto cols = csv_header(out / "log.csv");
  for (const char* c : {"t", "phase", "support", "cop", "cop_ref", "phi", "com_x", "q.ankle", "qd.ankle", "tau.ankle",
                        "f.toe", "f.heel"})
    CHECK_MESSAGE(std::find(cols.begin(), cols.end(), c) != cols.end(), c);
  // 2 s at 1 ms: ticks 0 … 1999, every 10th (200 rows), and the last tick, 1999, before the stop.
  CHECK(csv_rows(out / "log.csv") == 201);
  const auto summary = nlohmann::json::parse(read_text(out / "summary.json"));
  CHECK(summary["fell"] == false);
  CHECK(summary["exit_code"] == 0);
  CHECK(summary["backend"]["name"] == "ode");
  CHECK(summary["phases"][0]["phase"] == "balance");
  CHECK(summary["plugins"].size() >= 3);
  // The model as built: single_link_l010 (foot 0.05 kg + body 2.5 kg; cells at x = ±0.1 m).
  CHECK(summary["backend"]["model"]["total_mass_kg"].get<double>() == doctest::Approx(2.55).epsilon(1e-12));
  CHECK(summary["backend"]["model"]["contact_points"].size() == 2);
  // Loop statistics of a simulated run: one sample per tick that wrote a command, not paced.
  const auto& loop = summary["loop"];
  CHECK(loop["paced"] == false);
  CHECK(loop["ticks"].get<long>() == summary["ticks"].get<long>() - 1);  // the last tick only stops
  CHECK(loop["compute_us"]["p50"].get<double>() > 0.0);
  CHECK(loop["compute_us"]["p50"].get<double>() <= loop["compute_us"]["max"].get<double>());
  CHECK(loop["wake_latency_us"].is_null());
  CHECK(csv_rows(out / "loop.csv") == 200);
  const auto resolved = nlohmann::json::parse(read_text(out / "config.resolved.json"));
  CHECK(resolved["environment"]["slope_rad"] == 0.1);
  CHECK(resolved["robot"]["name"] == "single_link_l010");  // inlined: the run can be repeated exactly
  // The resolved config runs again, unchanged, to the same result.
  const auto out2 = zmpctl::test::temp_dir("cli-rerun");
  REQUIRE(zmpctl::test::run_command(zmpctl_bin() + " run " + (out / "config.resolved.json").string() + " --out " +
                                    out2.string()) == 0);
  CHECK(read_text(out / "log.csv") == read_text(out2 / "log.csv"));
}

TEST_CASE("bad input exits 2 with the file, pointer and hint; validate lists every error") {
  std::string output;
  int rc = zmpctl::test::run_command(zmpctl_bin() + " run " + scenario_path("balance.json") +
                                         " --set environment.slope_radd=0.1 --set run.duration_s=-1",
                                     &output);
  CHECK(rc == 2);
  CHECK(output.find("balance.json: /environment/slope_radd: unknown key") != std::string::npos);
  CHECK(output.find("did you mean \"slope_rad\"?") != std::string::npos);
  CHECK(output.find("/run/duration_s: out of range") != std::string::npos);
  rc = zmpctl::test::run_command(zmpctl_bin() + " validate " + scenario_path("balance.json") +
                                     " --set phases.balance.laws.ankle.params.kpp=3 --set environment.friction=-1",
                                 &output);
  CHECK(rc == 2);
  CHECK(output.find("/phases/balance/laws/ankle/params/kpp") != std::string::npos);
  CHECK(output.find("/environment/friction") != std::string::npos);
  CHECK(output.find("2 errors") != std::string::npos);
  CHECK(zmpctl::test::run_command(zmpctl_bin() + " validate " + scenario_path("balance.json")) == 0);
  CHECK(zmpctl::test::run_command(zmpctl_bin() + " run /nonexistent.json", &output) == 2);
  CHECK(output.find("cannot open file") != std::string::npos);
  CHECK(zmpctl::test::run_command(zmpctl_bin() + " run", &output) == 2);  // missing argument
  CHECK(zmpctl::test::run_command(zmpctl_bin() + " frobnicate", &output) == 2);
}

TEST_CASE("a fall exits 1 and the log is complete up to that moment") {
  const auto out = zmpctl::test::temp_dir("cli-fall");
  std::string output;
  // Gains far below the stability condition (5), explicitly allowed: the robot falls.
  const int rc = zmpctl::test::run_command(
      zmpctl_bin() + " run " + scenario_path("balance.json") +
          " --set phases.balance.laws.ankle.params.kp=1 --set phases.balance.laws.ankle.params.kd=0.1"
          " --set phases.balance.laws.ankle.params.allow_unstable=true --set run.log_every=1 --out " +
          out.string(),
      &output);
  INFO(output);
  CHECK(rc == 1);
  CHECK(output.find("the robot fell at t = ") != std::string::npos);
  const auto summary = nlohmann::json::parse(read_text(out / "summary.json"));
  CHECK(summary["fell"] == true);
  const double t_end = summary["t_end_s"].get<double>();
  CHECK(t_end > 0.1);
  CHECK(t_end < 5.0);
  // One row per tick up to the fall.
  CHECK(static_cast<double>(csv_rows(out / "log.csv")) == doctest::Approx(t_end / 1e-3 + 1).epsilon(0.01));
}

TEST_CASE("a simulation that blows up stops with exit 1 naming the time and the signal") {
  const auto out = zmpctl::test::temp_dir("cli-blowup");
  std::string output;
  const int rc = zmpctl::test::run_command(zmpctl_bin() + " run " + scenario_path("balance_welded.json") +
                                               " --set environment.external_force_n=[100000,0]"
                                               " --set phases.balance.laws.ankle.params.allow_unstable=true --out " +
                                               out.string(),
                                           &output);
  INFO(output);
  CHECK(rc == 1);
  CHECK(output.find("simulation blew up at t = ") != std::string::npos);
  CHECK(output.find("qd.ankle") != std::string::npos);
  CHECK(std::filesystem::exists(out / "log.csv"));
  CHECK(std::filesystem::exists(out / "summary.json"));
}

TEST_CASE("zmpctl plugins lists the installed plugins with kind, version and parameters") {
  std::string output;
  REQUIRE(zmpctl::test::run_command(zmpctl_bin() + " plugins", &output) == 0);
  for (const char* p : {"backend  ode", "estimator  cop_estimator", "law  cop_balance", "interpolator  linear",
                        "interpolator  minimum_jerk", "interpolator  raised_cosine"})
    CHECK_MESSAGE(output.find(p) != std::string::npos, p);
  CHECK(output.find("kp") != std::string::npos);
  // A backend's capabilities and the environment keys it honours, as README and error hints say.
  const auto ode = output.find("backend  ode");
  REQUIRE(ode != std::string::npos);
  const std::string block = output.substr(ode, output.find("\n", output.find("honours environment:", ode)) - ode);
  CHECK(block.find("capabilities: ") != std::string::npos);
  CHECK(block.find("actuators") != std::string::npos);
  CHECK(block.find("honours environment: slope_rad, gravity_mps2") != std::string::npos);
  REQUIRE(zmpctl::test::run_command(zmpctl_bin() + " plugins --json", &output) == 0);
  const nlohmann::json list = nlohmann::json::parse(output.substr(0, output.rfind(']') + 1));
  bool found = false;
  for (const auto& p : list)
    if (p["name"] == "ode") {
      found = true;
      CHECK(p["honoured"].size() >= 6);
      CHECK(p["capabilities"].size() >= 3);
    }
  CHECK(found);
}

TEST_CASE("zmpctl plot draws the CoP, CoM and phi figures from runs; a directory without a log is bad input") {
  const auto a = zmpctl::test::temp_dir("cli-plot-a"), b = zmpctl::test::temp_dir("cli-plot-b"),
             figs = zmpctl::test::temp_dir("cli-plot-figs");
  REQUIRE(zmpctl::test::run_command(zmpctl_bin() + " run " + scenario_path("balance.json") +
                                    " --set run.duration_s=1 --out " + a.string()) == 0);
  REQUIRE(zmpctl::test::run_command(zmpctl_bin() + " run " + scenario_path("balance.json") +
                                    " --set run.duration_s=1 --set environment.slope_rad=0.2 --out " + b.string()) ==
          0);
  std::string output;
  const int rc = zmpctl::test::run_command(
      zmpctl_bin() + " plot " + a.string() + " " + b.string() + " --out " + figs.string(), &output);
  INFO(output);
  REQUIRE(rc == 0);
  for (const char* f : {"cop.png", "com_x.png", "phi.png"}) {
    CAPTURE(f);
    CHECK(std::filesystem::file_size(figs / f) > 1000);
  }
  // Runs are labelled by slope. User text reaches gnuplot only as character codes
  // (sprintf("%c%c", 115, 108)): decode every such call and look for the label in the text.
  const std::string script = read_text(figs / "figures.gp");
  std::string decoded;
  for (auto p = script.find("sprintf(\""); p != std::string::npos; p = script.find("sprintf(\"", p + 1)) {
    auto q = script.find('"', p + 9);
    REQUIRE(q != std::string::npos);
    for (++q; q < script.size() && script[q] == ',';) {
      std::size_t used = 0;
      decoded += static_cast<char>(std::stoi(script.substr(q + 1), &used));
      q += 1 + used;
    }
    if (q >= script.size() || script[q] != ')') decoded += '|';
    if (q + 1 < script.size() && script[q + 1] != '.') decoded += '\n';  // the end of one string
  }
  CHECK(decoded.find("slope 0.20 rad") != std::string::npos);
  CHECK(script.find("slope 0.20 rad") == std::string::npos);  // never as script text
  CHECK(zmpctl::test::run_command(zmpctl_bin() + " plot " + figs.string() + "/nope", &output) == 2);
  CHECK(output.find("nope: no such directory") != std::string::npos);
  std::filesystem::create_directories(figs / "empty");
  CHECK(zmpctl::test::run_command(zmpctl_bin() + " plot " + (figs / "empty").string(), &output) == 2);
  CHECK(output.find("no log.csv") != std::string::npos);
}

TEST_CASE(
    "--backend NAME on a scenario without a block for it runs with the backend's defaults; a near name is a typo") {
  const auto dir = zmpctl::test::temp_dir("backend-default-block");
  // balance.json without its mujoco block (as a scenario written before a backend existed).
  nlohmann::json sc = zmpctl::test::read_json(zmpctl::test::source_path("configs/scenarios/balance.json"));
  REQUIRE(sc["backends"].contains("mujoco"));
  sc["backends"].erase("mujoco");
  sc["robot"] = zmpctl::test::source_path("configs/robots/single_link_l010.json").string();
  zmpctl::test::write_text(dir / "no_mujoco.json", sc.dump(2));
  std::string output;
  const int rc =
      zmpctl::test::run_command(zmpctl_bin() + " run " + (dir / "no_mujoco.json").string() +
                                    " --backend mujoco --set run.duration_s=0.05 --out " + (dir / "out").string(),
                                &output);
  INFO(output);
  CHECK(rc == 0);
  // The resolved config writes the defaulted block out: running it again is the same run.
  const nlohmann::json resolved = zmpctl::test::read_json(dir / "out" / "config.resolved.json");
  CHECK(resolved["backend"] == "mujoco");
  CHECK(resolved["backends"]["mujoco"].is_object());
  // A name one edit away from a block the file has is a typo: exit 2 with a did-you-mean, and no
  // error about a backend named "".
  CHECK(zmpctl::test::run_command(zmpctl_bin() + " validate " + scenario_path("balance.json") + " --backend odee",
                                  &output) == 2);
  CHECK(output.find("/backends/odee: no parameter block for --backend odee") != std::string::npos);
  CHECK(output.find("did you mean \"ode\"?") != std::string::npos);
  CHECK(output.find("plugin \"\"") == std::string::npos);
}
