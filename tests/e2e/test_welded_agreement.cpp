// Cross-engine agreement in welded mode (issue 4): weight_shift.json with welded feet on ODE,
// Simbody and MuJoCo (where built), against the double-support reference D1, D2, D4 (tools/reference/weight_shift.py:
// DOP853, rtol 1e-10, welded massless feet; samples in tests/data/reference/).
//
// The robot is biped5_xf07_light_feet / biped5_xf10_light_feet: the 5-link robot of
// docs/conventions.md with 1e-6 kg feet, so that the CoG (and with it φ and the static CoP) is the
// massless reference's; welded feet do not move, so their inertia is irrelevant. With the robot's
// 20 g feet φ would sit 2.8 mrad off (tests/e2e/test_weight_shift_reference.cpp explains that case).
//
// Reference numbers: φ [rad] and P [mm] at t = 1, 2.5, 4, 5, 6, 7.5 s. Tolerances: φ 2e-4 rad and
// P 0.03 mm: 4-digit rounding of the samples (5e-5 rad, 5e-3 mm) plus the zero-order hold of the
// 0.1 ms control loop (a ~50 µs delay on the 1.7 rad/s sway mode: 1e-4 rad of phase; the slow mode
// at up to 0.4 rad/s of φ' gives ≤ 2e-5 rad; 0.02 mm of P). D1 and D2 start in equilibrium with
// τ_f0 = 0 (parallelogram, Q_φ(φ0) = 0); D4 (x_f = 0.10 on the slope) needs
// τ_f0 = −Q_φ(φ0)/K_f = −5.256e-4, which cop_weight_shift takes from the model at the start of a
// run — without it P starts 1 mm out of balance and the samples miss by up to 1.6 mm.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "zmpctl/host/runner.hpp"

using namespace zmpctl;

namespace {

struct Sample {
  double t, phi, p_mm;
};

/// The reference samples of case D1, D2 or D4 (tests/data/reference/weight_shift_samples.csv, made
/// by tools/reference/weight_shift.py) at t = 1, 2.5, 4, 5, 6, 7.5 s.
std::array<Sample, 6> samples(const std::string& name) {
  std::array<Sample, 6> out{};
  std::size_t n = 0;
  for (const auto& r : test::read_reference("weight_shift_samples.csv"))
    if (r.text("case") == name && r.num("t_s") <= 7.5) {
      REQUIRE(n < out.size());
      out[n++] = {r.num("t_s"), r.num("phi_rad"), r.num("p_mm")};
    }
  REQUIRE(n == out.size());
  return out;
}

void check_against(const std::string& backend, double slope, const std::array<Sample, 6>& ref,
                   const char* robot = "biped5_xf07_light_feet") {
  LoadOptions o;
  o.backend = backend;
  o.set = {"environment.contact=welded",
           std::string("robot=../robots/") + robot + ".json",
           "environment.slope_rad=" + std::to_string(slope),
           "run.duration_s=7.6",
           "run.log_every=10",
           "success=[]"};  // 7.6 s: the CoP is still on its way to 50 mm; the file's checks judge the 20 s run
  const Scenario sc = load_scenario(test::source_path("configs/scenarios/weight_shift.json").string(), o);
  Runner runner(sc, test::registry());
  const RunResult r = runner.run(test::temp_dir("welded-agreement-" + backend));
  REQUIRE(r.exit_code == kExitOk);
  const Recorder& rec = runner.recorder();
  const std::size_t ct = rec.column("t"), cc = rec.column("cop"), cp = rec.column("phi");
  for (const Sample& s : ref) {
    CAPTURE(s.t);
    std::size_t best = 0;
    for (std::size_t i = 0; i < rec.rows(); ++i)
      if (std::abs(rec.row(i)[ct] - s.t) < std::abs(rec.row(best)[ct] - s.t)) best = i;
    REQUIRE(std::abs(rec.row(best)[ct] - s.t) < 1e-6);
    const double phi = rec.row(best)[cp], p_mm = 1e3 * rec.row(best)[cc];
    MESSAGE(backend << " alpha=" << slope << " t=" << s.t << ": phi " << phi << " (ref " << s.phi << "), P " << p_mm
                    << " mm (ref " << s.p_mm << ")");
    CHECK(std::abs(phi - s.phi) < 2e-4);
    CHECK(std::abs(p_mm - s.p_mm) < 0.03);
  }
}

// The engines: ODE, Simbody, and MuJoCo where it was built (ZMPCTL_TEST_MUJOCO).
const std::vector<const char*>& engines() {
  static const std::vector<const char*> names = {
      "ode",
      "simbody",
#ifdef ZMPCTL_TEST_MUJOCO
      "mujoco",
#endif
  };
  return names;
}

}  // namespace

TEST_CASE("welded weight shift D1 (x_f = 0.07, flat): every engine follows the reference") {
  for (const char* b : engines()) {
    CAPTURE(b);
    check_against(b, 0.0, samples("D1"));
  }
}

TEST_CASE("welded weight shift D2 (x_f = 0.07, slope 0.2): every engine follows the reference") {
  for (const char* b : engines()) {
    CAPTURE(b);
    check_against(b, 0.2, samples("D2"));
  }
}

// Both engines. The CoP ramp starts from the static CoP (weight_shift.json: "from": "cop_static",
// the CoM projected along gravity onto the ground, 0 for this balanced posture), not from the
// first frame's measured CoP: Simbody's first frame carries the loads of the posture under zero
// joint torques, P(0) = -1.04 mm here (the robot not yet held), ODE's none; started from that
// measurement, Simbody missed the samples by up to 1.5 mm. In D1-D3 the zero-torque P(0) is 0.
TEST_CASE(
    "welded weight shift D4 (x_f = 0.10, slope 0.2): every engine follows the reference from tau_f0 = -Q_phi/K_f") {
  for (const char* b : engines()) {
    CAPTURE(b);
    check_against(b, 0.2, samples("D4"), "biped5_xf10_light_feet");
  }
}
