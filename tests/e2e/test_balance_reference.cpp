// End-to-end: the Sec. II balance scenarios, run through the real loader, plugins and ODE,
// against the independent reference solution of tools/reference/single_link.py (scipy DOP853, rtol
// 1e-11; tests/data/reference/single_link_*.csv).
#include <doctest/doctest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "test_support.hpp"
#include "zmpctl/host/runner.hpp"

using namespace zmpctl;

namespace {

struct Trace {
  std::vector<double> t, theta, cop, f_toe, f_heel;
  RunResult result;
};

Trace run_balance(const std::string& scenario, std::vector<std::string> set) {
  set.push_back("run.log_every=1");
  LoadOptions o;
  o.set = set;
  const Scenario sc = load_scenario(test::source_path("configs/scenarios/" + scenario).string(), o);
  Runner runner(sc, test::registry());
  Trace tr;
  tr.result = runner.run(test::temp_dir("balance"));
  const Recorder& rec = runner.recorder();
  const std::size_t ct = rec.column("t"), cq = rec.column("q.ankle"), cc = rec.column("cop"), ft = rec.column("f.toe"),
                    fh = rec.column("f.heel");
  for (std::size_t i = 0; i < rec.rows(); ++i) {
    tr.t.push_back(rec.row(i)[ct]);
    tr.theta.push_back(rec.row(i)[cq]);
    tr.cop.push_back(rec.row(i)[cc]);
    tr.f_toe.push_back(rec.row(i)[ft]);
    tr.f_heel.push_back(rec.row(i)[fh]);
  }
  return tr;
}

/// Last time |θ − θ_f| exceeds @p band (docs/model.md §1.5's definition of settling time).
double settling_time(const Trace& tr, double theta_f, double band) {
  double ts = 0.0;
  for (std::size_t i = 0; i < tr.t.size(); ++i)
    if (std::abs(tr.theta[i] - theta_f) > band) ts = tr.t[i];
  return ts;
}

double theta_at(const Trace& tr, double t) {
  for (std::size_t i = 1; i < tr.t.size(); ++i)
    if (tr.t[i] >= t) {
      const double a = (t - tr.t[i - 1]) / (tr.t[i] - tr.t[i - 1]);
      return tr.theta[i - 1] + a * (tr.theta[i] - tr.theta[i - 1]);
    }
  return tr.theta.back();
}

struct Row {
  double slope, theta0, ts2, ts_mrad;
};

/// The reference rows for foot half-length @p half_length_m (tests/data/reference/
/// single_link_summary.csv, made by tools/reference/single_link.py): α = 0, 0.1, 0.2.
std::vector<Row> reference_rows(double half_length_m) {
  std::vector<Row> rows;
  for (const auto& r : test::read_reference("single_link_summary.csv"))
    if (std::abs(r.num("half_length_m") - half_length_m) < 1e-12)
      rows.push_back({r.num("alpha_rad"), r.num("theta0_rad"), r.num("settle_2pct_s"), r.num("settle_1mrad_s")});
  REQUIRE(rows.size() == 3);
  return rows;
}

/// θ(t) of the reference for (ℓ, α) at the times @p ts.
std::vector<double> reference_theta(double half_length_m, double slope, const std::vector<double>& ts) {
  std::vector<double> out;
  for (double t : ts)
    for (const auto& r : test::read_reference("single_link_samples.csv"))
      if (std::abs(r.num("half_length_m") - half_length_m) < 1e-12 && std::abs(r.num("alpha_rad") - slope) < 1e-12 &&
          std::abs(r.num("t_s") - t) < 1e-9)
        out.push_back(r.num("theta_rad"));
  REQUIRE(out.size() == ts.size());
  return out;
}

}  // namespace

// ℓ = 0.10 rows of docs/model.md §1.5, real (unilateral) contact: the contacts stay loaded.
TEST_CASE("balance.json settles to theta = slope with F_H = F_T, as the reference (l = 0.10, real contact)") {
  const std::vector<Row> rows = reference_rows(0.10);
  for (const Row& r : rows) {
    CAPTURE(r.slope);
    const Trace tr = run_balance("balance.json",
                                 {"environment.slope_rad=" + std::to_string(r.slope),
                                  "initial.joint_angles_rad.ankle=" + std::to_string(r.theta0), "run.duration_s=120"});
    REQUIRE(tr.result.exit_code == kExitOk);
    // Settled posture: θ = θ_f = α exactly (tilted gravity, docs/model.md §1.4), CoP = 0. The slow
    // pole is −0.0996 1/s, so after 120 s the residual is 0.2·e^(−12) ≈ 1e-6 rad.
    CHECK(std::abs(tr.theta.back() - r.slope) < 2e-5);
    CHECK(std::abs(tr.cop.back()) < 1e-5);                       // m; F_H = F_T
    CHECK(std::abs(tr.f_heel.back() - tr.f_toe.back()) < 0.01);  // N, of ~25 N
    // Settling times of the slow pole (−0.0996 1/s): within 3 % of the reference.
    const double band2 = 0.02 * std::abs(r.theta0 - r.slope);
    CHECK(settling_time(tr, r.slope, band2) == doctest::Approx(r.ts2).epsilon(0.03));
    CHECK(settling_time(tr, r.slope, 1e-3) == doctest::Approx(r.ts_mrad).epsilon(0.03));
    // Real contact: both cells keep a load (docs/model.md table: min(F_H, F_T) ≥ 6.68 N).
    double min_f = 1e9;
    for (std::size_t i = 100; i < tr.t.size(); ++i) min_f = std::min({min_f, tr.f_toe[i], tr.f_heel[i]});
    CHECK(min_f > 3.0);
  }
}

// ℓ = 0.02 rows, welded foot: forces from the ankle reaction (docs/model.md §1.6, §2.5).
TEST_CASE("balance_welded.json reproduces the l = 0.02 rows and samples of the reference") {
  const std::vector<Row> rows = reference_rows(0.02);
  for (const Row& r : rows) {
    CAPTURE(r.slope);
    const Trace tr = run_balance("balance_welded.json",
                                 {"environment.slope_rad=" + std::to_string(r.slope),
                                  "initial.joint_angles_rad.ankle=" + std::to_string(r.theta0), "run.duration_s=30"});
    REQUIRE(tr.result.exit_code == kExitOk);
    // Slow pole −0.5075 1/s: residual after 30 s ≈ 0.2·e^(−15) ≈ 6e-8 rad.
    CHECK(std::abs(tr.theta.back() - r.slope) < 1e-5);
    CHECK(std::abs(tr.f_heel.back() - tr.f_toe.back()) < 0.05);
    const double band2 = 0.02 * std::abs(r.theta0 - r.slope);
    CHECK(settling_time(tr, r.slope, band2) == doctest::Approx(r.ts2).epsilon(0.03));
    CHECK(settling_time(tr, r.slope, 1e-3) == doctest::Approx(r.ts_mrad).epsilon(0.03));
    if (r.slope == 0.2) {
      // θ(t) samples of docs/model.md §1.5 for α = 0.2, ℓ = 0.02 (rod inertia).
      const std::vector<double> ts = {0.5, 1, 2, 5, 10};
      const std::vector<double> ref = reference_theta(0.02, 0.2, ts);
      for (int k = 0; k < 5; ++k) {
        CAPTURE(ts[k]);
        CHECK(std::abs(theta_at(tr, ts[k]) - ref[k]) < 1.5e-3);
      }
      // The toe force goes tensile (≈ −19 N in the reference): infeasible with real contact.
      double min_f = 1e9;
      for (std::size_t i = 0; i < tr.t.size(); ++i) min_f = std::min({min_f, tr.f_toe[i], tr.f_heel[i]});
      CHECK(min_f < -10.0);
    }
  }
}
