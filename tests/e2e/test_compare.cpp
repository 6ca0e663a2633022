// `zmpctl compare` and `zmpctl describe` end to end, through the real command line: input
// checks (exit 2), the model check against the fake backend of tests/plugins_fake (a rigidly
// standing robot: a test fixture, not a simulator), a crashing backend (exit 1), and a short
// comparison of ODE with the fake on balance.json whose outputs and self-consistency numbers
// are checked. Also the runner's refusal of an environment setting a backend cannot honour.
#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

std::string zmpctl_bin() {
  const char* b = std::getenv("ZMPCTL_BIN");
  return b ? b : zmpctl::test::binary_path("bin/zmpctl").string();
}
/// The command line with the fake backend's directory first on the plugin path.
std::string with_fake() {
  const char* f = std::getenv("ZMPCTL_FAKE_PLUGIN_DIR");
  const std::string fake = f ? f : zmpctl::test::binary_path("tests/fake_plugins").string();
  return "ZMPCTL_PLUGIN_PATH='" + fake + ":" + zmpctl::test::binary_path("lib/zmpctl").string() + "' " + zmpctl_bin();
}
std::string scenario(const std::string& name) {
  return zmpctl::test::source_path("configs/scenarios/" + name).string();
}
std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(read_file(p)); }

const nlohmann::json* find(const nlohmann::json& list, const std::string& key1, const std::string& v1,
                           const std::string& key2, const std::string& v2) {
  for (const auto& e : list)
    if (e.value(key1, "") == v1 && e.value(key2, "") == v2) return &e;
  return nullptr;
}

// balance.json for 2 s (the robot settles from θ = 0.05 rad); the fake at ODE's physics step.
const char* kShort = " --set run.duration_s=2 --set 'backends.fake={\"physics_step_s\":0.0001}'";

}  // namespace

TEST_CASE("run: an environment setting the backend does not honour is refused, exit 2, naming /environment/slope_rad") {
  std::string output;
  const std::string base = with_fake() + " run " + scenario("balance.json") +
                           " --backend fake --set 'backends.fake={}' --set run.duration_s=0.1 --out " +
                           zmpctl::test::temp_dir("fake-run").string();
  REQUIRE(zmpctl::test::run_command(base, &output) == 0);  // flat ground: the fake runs
  CHECK(zmpctl::test::run_command(base + " --set environment.slope_rad=0.1", &output) == 2);
  CHECK(output.find("balance.json: /environment/slope_rad: backend \"fake\"") != std::string::npos);
  CHECK(output.find("cannot honour this setting") != std::string::npos);
}

TEST_CASE("describe prints the backend and its model as built, without running") {
  std::string output;
  REQUIRE(zmpctl::test::run_command(zmpctl_bin() + " describe " + scenario("balance.json") + " 2>/dev/null", &output) ==
          0);
  const auto j = nlohmann::json::parse(output);
  CHECK(j["backend"]["name"] == "ode");
  CHECK(j["backend"]["realtime"] == false);
  CHECK(j["backend"]["physics_step_s"].get<double>() == doctest::Approx(1e-4));
  // single_link_l010.json: foot 0.05 kg + body 2.5 kg.
  CHECK(j["backend"]["model"]["total_mass_kg"].get<double>() == doctest::Approx(2.55).epsilon(1e-12));
  CHECK(j["backend"]["model"]["contact_points"].size() == 2);
}

TEST_CASE("compare: bad input exits 2 before anything runs, naming what to fix") {
  const auto out = zmpctl::test::temp_dir("cmp-bad");
  const std::string base = zmpctl_bin() + " compare " + scenario("balance.json") + " --out " + out.string();
  std::string output;
  CHECK(zmpctl::test::run_command(base + " --backends ode,odee", &output) == 2);
  CHECK(output.find("/backends/odee: no parameter block for --backend odee") != std::string::npos);
  CHECK(output.find("did you mean \"ode\"?") != std::string::npos);
  CHECK(zmpctl::test::run_command(base + " --backends ode,ode", &output) == 2);
  CHECK(output.find("backend \"ode\" named twice") != std::string::npos);
  // A block for a backend that is not installed.
  CHECK(zmpctl::test::run_command(base + " --backends ode,nosuch --set 'backends.nosuch={}'", &output) == 2);
  CHECK(output.find("unknown backend plugin \"nosuch\"") != std::string::npos);
  CHECK(zmpctl::test::run_command(base + " --backends ode --set environment.slope_radd=0.1", &output) == 2);
  CHECK(output.find("/environment/slope_radd: unknown key") != std::string::npos);
  CHECK(zmpctl::test::run_command(base + " --backends ode --reference /nonexistent/ref.csv", &output) == 2);
  CHECK(output.find("/nonexistent/ref.csv") != std::string::npos);
  const fs::path ref = out / "ref.csv";
  std::ofstream(ref) << "t,P,xyz\n0,0,1\n";
  CHECK(zmpctl::test::run_command(base + " --backends ode --reference " + ref.string(), &output) == 2);
  CHECK(output.find(ref.string() + ": column xyz: unknown column") != std::string::npos);
  CHECK(output.find("--reference-map") != std::string::npos);
  CHECK(zmpctl::test::run_command(base + " --backends ode --reference-map P=cop", &output) == 2);
  CHECK(output.find("--reference-map: /: given without --reference") != std::string::npos);
  CHECK_FALSE(fs::exists(out / "ode" / "log.csv"));  // nothing ran
}

TEST_CASE("compare: backends that built different models are refused with a table of the differences") {
  const auto out = zmpctl::test::temp_dir("cmp-model");
  std::string output;
  // The fake built 1 % heavier.
  int rc = zmpctl::test::run_command(with_fake() + " compare " + scenario("balance.json") +
                                         " --backends ode,fake --set 'backends.fake={\"physics_step_s\":0.0001,"
                                         "\"mass_scale\":1.01}' --out " +
                                         out.string(),
                                     &output);
  INFO(output);
  CHECK(rc == 2);
  CHECK(output.find("the backends built different models") != std::string::npos);
  CHECK(output.find("| quantity | ode | fake | difference (fake − ode) |") != std::string::npos);
  CHECK(output.find("| total_mass_kg | 2.55 | 2.5755 | 0.0255 |") != std::string::npos);
  CHECK(output.find("| links[body].mass_kg | 2.5 | 2.525 | 0.025 |") != std::string::npos);
  CHECK_FALSE(fs::exists(out / "ode" / "log.csv"));  // refused before running
  CHECK(fs::exists(out / "model_check.md"));
  // The fake moved the toe contact point by 2 mm.
  rc = zmpctl::test::run_command(with_fake() + " compare " + scenario("balance.json") +
                                     " --backends ode,fake --set 'backends.fake={\"physics_step_s\":0.0001,"
                                     "\"contact_offset_m\":0.002}' --out " +
                                     out.string(),
                                 &output);
  CHECK(rc == 2);
  CHECK(output.find("| contact_points[toe].position_m.x | 0.1 | 0.102 | 0.002 |") != std::string::npos);
  CHECK(output.find("total_mass_kg") == std::string::npos);  // the mass is right this time
}

TEST_CASE("compare: a backend whose run crashes without a log exits 1, naming the run and its run.log") {
  const auto out = zmpctl::test::temp_dir("cmp-crash");
  std::string output;
  const int rc = zmpctl::test::run_command(with_fake() + " compare " + scenario("balance.json") +
                                               " --backends fake --set run.duration_s=1 --set "
                                               "'backends.fake={\"abort_after_s\":0.05}' --out " +
                                               out.string(),
                                           &output);
  INFO(output);
  CHECK(rc == 1);
  CHECK(output.find("error: fake produced no complete log (killed by signal 6") != std::string::npos);
  CHECK(output.find((out / "fake" / "run.log").string()) != std::string::npos);
  CHECK(fs::exists(out / "report.md"));
  // The run streamed its log and summary.json ("complete": false) before it was killed: the
  // report names it as interrupted, not compared.
  CHECK(read_file(out / "report.md").find("interrupted run: summary.json says it did not finish (killed by signal 6") !=
        std::string::npos);
}

TEST_CASE("compare: ODE and the fake on balance.json — outputs, verdicts and each engine's own step-size error") {
  const auto out = zmpctl::test::temp_dir("cmp-balance");
  std::string output;
  const int rc = zmpctl::test::run_command(
      with_fake() + " compare " + scenario("balance.json") + " --backends ode,fake" + kShort + " --out " + out.string(),
      &output);
  INFO(output);
  REQUIRE(rc == 0);
  for (const char* d : {"ode", "ode@half", "fake", "fake@half"})
    for (const char* f : {"log.csv", "summary.json", "config.resolved.json", "run.log"})
      CHECK_MESSAGE(fs::exists(out / d / f), d, "/", f);
  CHECK(fs::exists(out / "report.md"));
  const auto c = read_json(out / "comparison.json");
  // Half steps ran at h/2.
  CHECK(read_json(out / "ode@half" / "summary.json")["physics_step_s"].get<double>() == doctest::Approx(5e-5));
  CHECK(read_json(out / "fake@half" / "summary.json")["physics_step_s"].get<double>() == doctest::Approx(5e-5));

  // ODE's own step-size error on this run is small and not zero: halving the step moves φ
  // by well under a µrad RMS and the CoP by under a µm (measured 3e-8 rad, 5e-7 m).
  const auto* phi = find(c["self_consistency"], "backend", "ode", "signal", "phi");
  const auto* cop = find(c["self_consistency"], "backend", "ode", "signal", "cop");
  REQUIRE(phi);
  REQUIRE(cop);
  CHECK((*phi)["rms"].get<double>() > 0.0);
  CHECK((*phi)["rms"].get<double>() < 1e-6);
  CHECK((*cop)["rms"].get<double>() > 0.0);
  CHECK((*cop)["rms"].get<double>() < 1e-5);
  // The fake's statics do not depend on the step at all.
  const auto* fake_phi = find(c["self_consistency"], "backend", "fake", "signal", "phi");
  REQUIRE(fake_phi);
  CHECK((*fake_phi)["max_abs"].get<double>() == 0.0);

  // ODE's robot settles from 0.05 rad toward 0 under the ankle law while the fake's stands
  // rigid at 0.05 rad: φ differs by up to the 8 mrad ODE moved in 2 s, far beyond the band
  // (the floor, 1e-4 rad, since 4 × ODE's self-error is smaller), so "disagree".
  const auto* pphi = find(c["pairs"], "a", "ode", "signal", "phi");
  REQUIRE(pphi);
  CHECK((*pphi)["b"] == "fake");
  CHECK((*pphi)["verdict"] == "disagree");
  CHECK((*pphi)["max_abs"].get<double>() > 1e-3);
  CHECK((*pphi)["max_abs"].get<double>() < 0.05);
  CHECK((*pphi)["band_at_end"].get<double>() == doctest::Approx(1e-4));
  CHECK((*pphi)["first_exit_t_s"].get<double>() < 0.5);
  // The log's first sample has no CoP (ODE's contacts load over the first ms): skipped, counted.
  const auto* pcop = find(c["pairs"], "a", "ode", "signal", "cop");
  REQUIRE(pcop);
  CHECK((*pcop)["skipped_nan"].get<int>() >= 1);
  // Both entered the one phase at 0.
  REQUIRE(c["phases"].size() == 1);
  CHECK(c["phases"][0]["same"] == true);
  const auto& backends = c["backends"];
  REQUIRE(backends.size() == 2);
  CHECK(backends[0]["ticks"].get<double>() == doctest::Approx(2000));
  CHECK(backends[0]["physics_steps"].get<double>() == doctest::Approx(20000));
  CHECK(backends[0]["physics_steps_per_wall_s"].get<double>() > 0.0);
  const std::string report = read_file(out / "report.md");
  CHECK(report.find("| phi | **disagree** @ ") != std::string::npos);
  CHECK(report.find("## Each engine's own step-size error") != std::string::npos);
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    CHECK(fs::exists(out / "figures" / "cop.png"));
    CHECK(fs::exists(out / "figures" / "q.ankle.png"));
    CHECK(report.find("![phi](figures/phi.png)") != std::string::npos);
  } else {
    CHECK(report.find("gnuplot not found") != std::string::npos);
  }

  // --fail-above: the same comparison exits 1 once a normalised RMS exceeds X, and says which.
  const int rc2 = zmpctl::test::run_command(with_fake() + " compare " + scenario("balance.json") +
                                                " --backends ode,fake --no-self-check --fail-above 0.01" + kShort +
                                                " --out " + out.string(),
                                            &output);
  CHECK(rc2 == 1);
  CHECK(output.find("--fail-above 0.01 exceeded: ode vs fake: phi") != std::string::npos);
  CHECK(read_file(out / "report.md").find("**exceeded** (exit 1)") != std::string::npos);
  CHECK_FALSE(fs::exists(out / "ode@half" / "log.csv"));  // --no-self-check: the earlier self-check is removed
}

TEST_CASE(
    "compare: an external reference (docs/model.md test D1) is one more column, mapped from docs/model.md's names") {
  const auto out = zmpctl::test::temp_dir("cmp-reference");
  // docs/model.md §3.3 test D1 (x_f = 0.07, α = 0): its samples (φ [rad], P) at t = 1, 2.5, 4, 5 s, in
  // the layout of ds_timeseries_*.csv (SI units); for the parallelogram θ_RA = φ.
  const fs::path ref = out / "d1.csv";
  std::ofstream(ref) << "t,phi,P,thRA\n0,0,0,0\n1,0.0254,0.00355,0.0254\n2.5,0.1722,0.02587,0.1722\n"
                        "4,0.2496,0.03697,0.2496\n5,0.3159,0.04655,0.3159\n";
  std::string output;
  const int rc = zmpctl::test::run_command(zmpctl_bin() + " compare " + scenario("weight_shift.json") +
                                               " --backends ode --no-self-check --set run.duration_s=5.1 --reference " +
                                               ref.string() + " --out " + out.string(),
                                           &output);
  INFO(output);
  REQUIRE(rc == 0);
  const auto c = read_json(out / "comparison.json");
  const auto* cop = find(c["pairs"], "a", "ode", "signal", "cop");
  REQUIRE(cop);
  CHECK((*cop)["b"] == "reference");
  // The reference is the sparser source: its 5 stamps are used (the log has them all); at t = 0
  // the log has no CoP yet (ODE's contacts load over the first ms), so 4 are compared, 1 skipped.
  CHECK((*cop)["compared"].get<int>() == 4);
  CHECK((*cop)["skipped_nan"].get<int>() == 1);
  CHECK((*cop)["interpolated"] == false);
  // P follows the reference within test_weight_shift_reference.cpp's 0.5 mm; φ within 4 mrad
  // (the robot's 20 g feet move φ by up to 3.5 mrad from docs/model.md's massless feet).
  CHECK((*cop)["max_abs"].get<double>() < 5e-4);
  const auto* phi = find(c["pairs"], "a", "ode", "signal", "phi");
  REQUIRE(phi);
  CHECK((*phi)["max_abs"].get<double>() < 4e-3);
  CHECK((*phi)["max_abs"].get<double>() > 1e-4);                            // but not equal: the foot mass shows
  const auto* q = find(c["pairs"], "a", "ode", "signal", "q.right_ankle");  // thRA
  REQUIRE(q);
  CHECK((*q)["max_abs"].get<double>() == doctest::Approx((*phi)["max_abs"].get<double>()).epsilon(0.05));
  CHECK_FALSE(find(c["pairs"], "a", "ode", "signal", "f.left_outer"));  // not in this reference
  CHECK(read_file(out / "report.md").find("| signal | ode vs reference |") != std::string::npos);
}
