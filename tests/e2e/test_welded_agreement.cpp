// Cross-engine agreement in welded mode (issue 4): weight_shift.json with welded feet on ODE and
// on Simbody, against MODEL.md §3.3 reference test D (DOP853, rtol 1e-10, welded massless feet).
//
// The robot is biped5_xf07_light_feet / biped5_xf10_light_feet: the 5-link robot of MODEL.md §2.1
// with 1e-6 kg feet, so that the CoG (and with it φ and the static CoP) is MODEL.md's massless
// one; welded feet do not move, so their inertia is irrelevant. With the robot's 20 g feet φ
// would sit 2.8 mrad off (tests/e2e/test_weight_shift_reference.cpp explains that case).
//
// Reference numbers: MODEL.md §3.3's samples (φ [rad] to 1e-4, P [mm] to 0.01 mm) at t = 1, 2.5,
// 4, 5, 6, 7.5 s. Tolerances: φ 2e-4 rad and P 0.03 mm, i.e. the samples' rounding (5e-5 rad,
// 5e-3 mm) plus the zero-order hold of the 0.1 ms control loop (a ~50 µs delay on the
// 1.7 rad/s sway mode: 1e-4 rad of phase, MODEL.md §3.3's slow mode at up to 0.4 rad/s of
// φ' gives ≤ 2e-5 rad; 0.02 mm of P). D1 and D2 start in equilibrium with τ_f0 = 0 (parallelogram,
// Q_φ(φ0) = 0); D4 (x_f = 0.10 on the slope) needs τ_f0 = −Q_φ(φ0)/K_f = −5.256e-4, which
// cop_weight_shift now takes from the model at the start of a run — without it P starts 1 mm
// out of balance and the samples below miss by up to 1.6 mm.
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

// MODEL.md §3.3 "Samples (φ [rad], P [mm])".
const std::array<Sample, 6> kD1 = {{{1.0, 0.0254, 3.55},
                                    {2.5, 0.1722, 25.87},
                                    {4.0, 0.2496, 36.97},
                                    {5.0, 0.3159, 46.55},
                                    {6.0, 0.3754, 55.27},
                                    {7.5, 0.3252, 47.77}}};
const std::array<Sample, 6> kD2 = {{{1.0, 0.2253, 3.62},
                                    {2.5, 0.3694, 25.97},
                                    {4.0, 0.4439, 36.88},
                                    {5.0, 0.5104, 46.72},
                                    {6.0, 0.5682, 55.35},
                                    {7.5, 0.5170, 47.55}}};

const std::array<Sample, 6> kD4 = {{{1.0, 0.2255, 3.61},
                                    {2.5, 0.3745, 26.37},
                                    {4.0, 0.4497, 37.15},
                                    {5.0, 0.5171, 46.83},
                                    {6.0, 0.5851, 56.57},
                                    {7.5, 0.5143, 46.30}}};

void check_against(const std::string& backend, double slope, const std::array<Sample, 6>& ref,
                   const char* robot = "biped5_xf07_light_feet") {
  LoadOptions o;
  o.backend = backend;
  o.set = {"environment.contact=welded", std::string("robot=../robots/") + robot + ".json",
           "environment.slope_rad=" + std::to_string(slope), "run.duration_s=7.6", "run.log_every=10"};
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

}  // namespace

TEST_CASE("welded weight shift D1 (x_f = 0.07, flat): ODE and Simbody follow MODEL.md 3.3") {
  for (const char* b : {"ode", "simbody"}) {
    CAPTURE(b);
    check_against(b, 0.0, kD1);
  }
}

TEST_CASE("welded weight shift D2 (x_f = 0.07, slope 0.2): ODE and Simbody follow MODEL.md 3.3") {
  for (const char* b : {"ode", "simbody"}) {
    CAPTURE(b);
    check_against(b, 0.2, kD2);
  }
}

// Both engines. The CoP ramp starts from the static CoP (weight_shift.json: "from": "cop_static",
// the CoM projected along gravity onto the ground, 0 for this balanced posture), not from the
// first frame's measured CoP: Simbody's first frame carries the loads of the posture under zero
// joint torques, P(0) = -1.04 mm here (the robot not yet held), ODE's none; started from that
// measurement, Simbody missed the samples by up to 1.5 mm. In D1-D3 the zero-torque P(0) is 0.
TEST_CASE("welded weight shift D4 (x_f = 0.10, slope 0.2): ODE and Simbody follow MODEL.md 3.3 from tau_f0 = -Q_phi/K_f") {
  for (const char* b : {"ode", "simbody"}) {
    CAPTURE(b);
    check_against(b, 0.2, kD4, "biped5_xf10_light_feet");
  }
}
