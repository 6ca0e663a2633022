// End-to-end: stepping.json on the shipped biped5_xf10 (20 cm between the ankles, the paper's
// robot's) on ODE with the weight-shift law's "gravity_loaded" distribution (docs/model.md §3.4)
// set on shift_left, which shift_right and settle inherit: four steps, no fall, the file's three
// success checks, the CoP inside the stance foot in single support (cells at ±(x_f ∓ ℓ_f) =
// ±0.08 … ±0.12 m, docs/model.md §2.1), and the switch times as measured with HIPW on the same
// robot (lift-off / touchdown within 0.2 s: the distribution changes only the internal loads).
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "zmpctl/host/runner.hpp"

using namespace zmpctl;

TEST_CASE("stepping.json on biped5_xf10 (ODE) with the gravity_loaded weight shift steps four times") {
  LoadOptions o;
  o.set = {"robot=" + test::source_path("configs/robots/biped5_xf10.json").string(),
           "phases.shift_left.laws.shift.params.distribution=gravity_loaded"};
  const Scenario sc = load_scenario(test::source_path("configs/scenarios/stepping.json").string(), o);
  Runner runner(sc, test::registry());
  const RunResult r = runner.run(test::temp_dir("stepping-gravity-loaded"));
  REQUIRE(r.exit_code == kExitOk);
  CHECK_FALSE(r.fell);
  CHECK(r.steps_completed == 4);
  REQUIRE(r.success.size() == 3);
  for (const auto& s : r.success) CHECK(s.passed);

  const Recorder& rec = runner.recorder();
  const std::size_t cc = rec.column("cop"), cs = rec.column("support");
  std::size_t single = 0, outside = 0;
  double last_cop = NAN;
  for (std::size_t i = 0; i < rec.rows(); ++i) {
    const double cop = rec.row(i)[cc];
    if (std::isfinite(cop)) last_cop = cop;
    const int s = static_cast<int>(rec.row(i)[cs]);  // 2 = left, 3 = right
    if (s != 2 && s != 3) continue;
    ++single;
    const double side = s == 2 ? 1.0 : -1.0;
    if (!(side * cop >= 0.08 - 1e-9 && side * cop <= 0.12 + 1e-9)) ++outside;
  }
  CHECK(single > 3000);
  CHECK(outside == 0);
  CHECK(std::abs(last_cop) < 0.01);

  // Lift-off (single support entered) and touchdown (hold entered) of the four steps. HIPW on the
  // same robot and file (measured with the CLI): 5.123/17.160, 23.375/35.218, 41.426/53.135,
  // 59.314/70.926 s.
  const std::vector<double> hipw = {5.123, 17.160, 23.375, 35.218, 41.426, 53.135, 59.314, 70.926};
  std::vector<double> events;
  for (std::size_t i = 0; i < runner.phases().history_size(); ++i) {
    const std::string p = runner.phases().phase_name(runner.phases().history(i).phase);
    if (p.rfind("stance_", 0) == 0 || p.rfind("hold_", 0) == 0) events.push_back(runner.phases().history(i).t_s);
  }
  REQUIRE(events.size() == hipw.size());
  for (std::size_t k = 0; k < events.size(); ++k) {
    CAPTURE(k);
    MESSAGE(std::string(k % 2 == 0 ? "lift-off " : "touchdown ") << events[k] << " s (HIPW " << hipw[k] << " s)");
    CHECK(std::abs(events[k] - hipw[k]) < 0.2);
  }
  MESSAGE("final CoP " << last_cop * 1e3 << " mm, wall " << r.wall_time_s << " s");
}
