// End-to-end: in-place lateral stepping (paper Sec. IV) composed in JSON, on ODE with real
// contacts (stepping.json, the feasible variant of docs/model.md §4.2), on flat ground and on a
// slope with the same file; the paper's central claim; the composition claim; no allocation.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "test_support.hpp"
#include "zmpctl/host/runner.hpp"

using namespace zmpctl;

namespace {

struct Run {
  std::vector<double> t, cop, phi, com_x, force_total;
  std::map<std::string, std::vector<double>> f;  // load cells by name
  std::vector<std::string> phase, support;
  std::vector<std::pair<std::string, double>> phases;  // entered, time
  RunResult result;
};

Run run_stepping(std::vector<std::string> set) {
  LoadOptions o;
  o.set = std::move(set);
  const Scenario sc = load_scenario(test::source_path("configs/scenarios/stepping.json").string(), o);
  Runner runner(sc, test::registry());
  Run r;
  r.result = runner.run(test::temp_dir("stepping"));
  const Recorder& rec = runner.recorder();
  const std::size_t ct = rec.column("t"), cc = rec.column("cop"), cp = rec.column("phi"), cph = rec.column("phase"),
                    cs = rec.column("support");
  const char* supports[] = {"none", "double", "left", "right", "single"};
  const std::size_t cx = rec.column("com_x"), cf = rec.column("force_total");
  std::map<std::string, std::size_t> cells;
  for (const char* c : {"right_outer", "right_inner", "left_inner", "left_outer"})
    cells[c] = rec.column(std::string("f.") + c);
  for (std::size_t i = 0; i < rec.rows(); ++i) {
    r.t.push_back(rec.row(i)[ct]);
    r.com_x.push_back(rec.row(i)[cx]);
    r.force_total.push_back(rec.row(i)[cf]);
    for (const auto& [name, col] : cells) r.f[name].push_back(rec.row(i)[col]);
    r.cop.push_back(rec.row(i)[cc]);
    r.phi.push_back(rec.row(i)[cp]);
    r.phase.push_back(runner.phases().phase_name(static_cast<std::uint32_t>(rec.row(i)[cph])));
    r.support.push_back(supports[static_cast<int>(rec.row(i)[cs])]);
  }
  for (std::size_t i = 0; i < runner.phases().history_size(); ++i)
    r.phases.emplace_back(runner.phases().phase_name(runner.phases().history(i).phase), runner.phases().history(i).t_s);
  return r;
}

double entry(const Run& r, const std::string& phase, int nth = 1) {
  int n = 0;
  for (const auto& [p, t] : r.phases)
    if (p == phase && ++n == nth) return t;
  return NAN;
}

const Run& flat() {
  static const Run r = run_stepping({});
  return r;
}
const Run& slope() {
  static const Run r = run_stepping({"environment.slope_rad=0.2"});
  return r;
}

void check_run(const Run& r) {
  REQUIRE(r.result.exit_code == kExitOk);
  CHECK_FALSE(r.result.fell);
  // The phase graph of the file: 2 steps per side, then settle and end.
  const std::vector<std::string> expected = {
      "shift_left",  "stance_left", "hold_left",   "shift_right",  "stance_right", "hold_right", "shift_left",
      "stance_left", "hold_left",   "shift_right", "stance_right", "hold_right",   "settle",     "end"};
  std::vector<std::string> got;
  for (const auto& p : r.phases) got.push_back(p.first);
  CHECK(got == expected);
  CHECK(r.result.steps_completed == 4);
  // In single support the CoP stays inside the stance foot (cells at ±(x_f ∓ ℓ_f) = ±0.05…±0.09 m).
  std::size_t n_single = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    if (r.support[i] == "left") {
      ++n_single;
      CHECK(r.cop[i] > 0.05);
      CHECK(r.cop[i] < 0.09);
    } else if (r.support[i] == "right") {
      ++n_single;
      CHECK(r.cop[i] < -0.05);
      CHECK(r.cop[i] > -0.09);
    }
  }
  CHECK(n_single > r.t.size() / 3);  // most of the run is single support (4 × ~11 s of 78 s)
}

// The HOLD after each touchdown (law landed_load): the landed foot stays loaded near its 2 N
// target and the stance foot keeps both cells loaded (the plain position hold this replaced
// settled at 5.6 N on the landed foot with the stance foot on its outer edge). On flat ground
// the last sample of each hold also obeys the closed-chain statics the law is built on:
// moments about the stance ankle, F_L D = (F_out - F_in) l_f + W d, with D = 2 x_f = 0.14 m,
// l_f = 0.02 m and d the CoM's distance inward of the stance ankle.
void check_holds(const Run& r, bool flat) {
  int holds = 0;
  double min_stance = 1e9;
  for (std::size_t i = 0; i + 1 < r.t.size(); ++i) {
    const bool left = r.phase[i] == "hold_left";
    if (!left && r.phase[i] != "hold_right") continue;
    const std::string st = left ? "left" : "right", other = left ? "right" : "left";
    const double f_in = r.f.at(st + "_inner")[i], f_out = r.f.at(st + "_outer")[i];
    min_stance = std::min({min_stance, f_in, f_out});
    if (r.phase[i + 1] == r.phase[i]) continue;
    ++holds;  // last sample of this hold
    const double f_l = r.f.at(other + "_inner")[i] + r.f.at(other + "_outer")[i];
    CAPTURE(r.t[i]);
    CHECK(f_l > 1.0);
    CHECK(f_l < 3.0);
    if (flat) {
      const double ankle = left ? 0.07 : -0.07;
      const double d = left ? ankle - r.com_x[i] : r.com_x[i] - ankle;
      const double lhs = f_l * 0.14, rhs = (f_out - f_in) * 0.02 + r.force_total[i] * d;
      MESSAGE("hold ending " << r.t[i] << " s: F_L = " << f_l << " N, F_L D = " << lhs
                             << " N m, (F_out - F_in) l_f + W d = " << rhs);
      // Exact for a static robot (it is Σ F_i x_i = W x_CoM rearranged); 0.02 N m = 0.4 mm of CoM
      // covers the residual motion and the estimator's kinematic CoM.
      CHECK(std::abs(lhs - rhs) < 0.02);
    }
  }
  CHECK(holds == 4);
  MESSAGE("smallest stance cell in any hold: " << min_stance << " N");
  CHECK(min_stance > 5.0);
}

}  // namespace

TEST_CASE("stepping.json on flat ground: four steps, no fall, CoP inside the stance foot, docs/model.md 4.3 events") {
  const Run& r = flat();
  check_run(r);
  check_holds(r, true);
  // docs/model.md §4.3 "physical (60/55 mm, 0.3 rad), α=0": lift-off 4.951 s, touchdown 16.323 s
  // (indicative: they depend on the profile and seek choices, which this file shares).
  CHECK(entry(r, "stance_left") == doctest::Approx(4.951).epsilon(0.02));
  CHECK(entry(r, "hold_left") == doctest::Approx(16.323).epsilon(0.02));
}

TEST_CASE("stepping.json on a 0.2 rad slope, same file: four steps, no fall, docs/model.md 4.3 events") {
  const Run& r = slope();
  check_run(r);
  check_holds(r, false);
  CHECK(entry(r, "stance_left") == doctest::Approx(4.938).epsilon(0.02));
  CHECK(entry(r, "hold_left") == doctest::Approx(16.372).epsilon(0.02));
}

TEST_CASE("the paper's claim: the CoP profile is invariant to the slope while phi shifts by about the slope") {
  const Run& a = flat();
  const Run& b = slope();
  REQUIRE(a.t.size() > 1000);
  const std::size_t n = std::min(a.t.size(), b.t.size());
  double sq = 0.0, dphi_sum = 0.0;
  std::size_t m = 0, k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(a.cop[i]) || !std::isfinite(b.cop[i])) continue;
    sq += (a.cop[i] - b.cop[i]) * (a.cop[i] - b.cop[i]);
    ++m;
    if (a.support[i] == "left" && b.support[i] == "left") {  // settled single support
      dphi_sum += b.phi[i] - a.phi[i];
      ++k;
    }
  }
  const double rms_cop = std::sqrt(sq / static_cast<double>(m));
  const double dphi = dphi_sum / static_cast<double>(k);
  MESSAGE("CoP RMS difference flat vs 0.2 rad: " << rms_cop * 1e3 << " mm; mean phi shift in left stance: " << dphi
                                                 << " rad");
  // "nearly the same" against a profile that swings ±70 mm: within 5 mm RMS.
  CHECK(rms_cop < 0.005);
  // The body tilts by about the slope (Sec. V-C, Fig. 6(c)); the parallelogram closed form of
  // docs/model.md §3.3 gives a tilt change of 0.2 − 0.007 rad for the weight-shift posture.
  CHECK(dphi == doctest::Approx(0.2).epsilon(0.1));
}

TEST_CASE("composition: the switch threshold and the number of steps are JSON, not code") {
  // Lower the CoP threshold of the (mirrored) weight shift from 55 mm to 45 mm: single support
  // starts earlier, at a CoP of 45 mm.
  const Run base = run_stepping({"run.duration_s=6"});
  const Run low = run_stepping({"run.duration_s=6", "phases.shift_left.exits.0.when.above=0.045"});
  const double t_base = entry(base, "stance_left"), t_low = entry(low, "stance_left");
  REQUIRE(std::isfinite(t_base));
  REQUIRE(std::isfinite(t_low));
  CHECK(t_low < t_base - 0.3);
  std::size_t i = 0;
  while (i < low.t.size() && low.phase[i] != "stance_left") ++i;
  REQUIRE(i > 0);
  CHECK(low.cop[i - 1] == doctest::Approx(0.045).epsilon(0.03));
  CHECK(base.cop[i - 1] < 0.045);  // the unchanged file has not switched yet at that time
  // One step per side instead of two: settle after the first right step.
  const Run one = run_stepping(
      {"phases.hold_left.exits.0.when.all.1.at_least=1", "run.duration_s=45", "success.0.steps_at_least=2"});
  CHECK(one.result.exit_code == kExitOk);
  CHECK(one.result.steps_completed == 2);
  CHECK(entry(one, "settle") < 40.0);
}

TEST_CASE("a control tick allocates nothing in any phase of stepping") {
  LoadOptions o;
  const Scenario sc = load_scenario(test::source_path("configs/scenarios/stepping.json").string(), o);
  Runner runner(sc, test::registry());
  runner.start();
  for (int i = 0; i < 100; ++i) REQUIRE(runner.tick());
  std::map<std::string, long> per_phase;
  std::map<std::string, long> ticks;
  bool more = true;
  while (more) {
    const std::string& phase = runner.phases().phase_name(runner.phases().current());
    const test::AllocationCounter counter;
    more = runner.tick();
    const long n = counter.count();
    per_phase[phase] += n;
    ++ticks[phase];
  }
  for (const char* p :
       {"shift_left", "stance_left", "hold_left", "shift_right", "stance_right", "hold_right", "settle"}) {
    CAPTURE(p);
    CHECK(ticks[p] > 0);
    CHECK(per_phase[p] == 0);
  }
}
