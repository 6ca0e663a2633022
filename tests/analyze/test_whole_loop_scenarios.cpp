// The sampled whole loop of the shipped scenarios against the one-degree-of-freedom analysis it
// extends: with ideal actuators, no sensor delay and a short period, its poles (ln z / T) are the
// continuous 1-DoF poles (docs/model.md 1.3, 3.1: the same numbers test_model_poles checks), and at
// the nominal period its spectral radius is the discrete 1-DoF model's.
#include "analyze_helpers.hpp"

using namespace zmpctl;
using namespace zmpctl::test;

namespace {
std::vector<std::complex<double>> whole_loop_poles(const nlohmann::json& op) {
  std::vector<std::complex<double>> out;
  for (const auto& p : op.at("whole_loop").at("dominant_poles"))
    out.emplace_back(p.at("s_re").get<double>(), p.at("s_im").get<double>());
  return out;
}
}  // namespace

TEST_CASE("whole loop, balance.json: poles -> the 1-DoF poles as the period shrinks; radius = 1-DoF discrete radius") {
  {
    const auto a = analyse(scenario(
        "balance.json", {"run.control_period_s=1e-6", "backends.ode.physics_step_s=1e-6", "run.duration_s=1"}));
    const auto op = op_of(phase_of(a, "balance"), "rest");
    // model.md 1.3: −196.07, −18.829, −0.099647 1/s (paper gains, ℓ = 0.10 m).
    check_poles(whole_loop_poles(op), {{-196.07, 0.0}, {-18.829, 0.0}, {-0.099647, 0.0}}, 2e-3);
    CHECK(op.at("whole_loop").at("stable").get<bool>());
  }
  const auto a = analyse(scenario("balance.json"));
  const auto ph = phase_of(a, "balance");
  const auto op = op_of(ph, "rest");
  const auto& w = op.at("whole_loop");
  CHECK(w.at("physics_step_s").get<double>() == doctest::Approx(1e-4));
  CHECK(w.at("substeps_per_tick").get<int>() == 10);
  CHECK(w.at("spectral_radius").get<double>() ==
        doctest::Approx(op.at("poles_discrete").at(0).at("abs").get<double>()).epsilon(1e-10));
  CHECK(ph.at("verdict") == "stable");
  // The ankle loop carries the whole law: finite gain margin (the D term through the hold and the
  // one-tick-late cells), a phase margin and a delay margin of a few ms.
  REQUIRE(w.at("margins").size() == 1);
  const auto& m = w.at("margins").at(0);
  CHECK(m.at("joint") == "ankle");
  CHECK(m.at("gain_margin_db").get<double>() > 0.0);
  CHECK(m.at("phase_margin_deg").get<double>() > 0.0);
  CHECK(w.at("critical_delay").at("found").get<bool>());
  // The delay-line search and the unit-circle crossing agree within one tick (1 ms).
  CHECK(std::abs(w.at("critical_delay").at("added_s").get<double>() -
                 w.at("critical_delay").at("crossing_estimate_s").get<double>()) <= 1e-3);
  CHECK(w.at("largest_stable_control_period").at("found").get<bool>());
  CHECK(w.at("largest_stable_control_period").at("period_s").get<double>() >= 1e-3);
}

TEST_CASE("whole loop, weight_shift.json: poles -> the 1-DoF poles as the period shrinks") {
  const auto a = analyse(scenario(
      "weight_shift.json", {"run.control_period_s=1e-6", "backends.ode.physics_step_s=1e-6", "run.duration_s=1"}));
  const auto ph = phase_of(a, "shift");
  for (const auto& op : ph.at("operating_points")) {
    INFO(op.at("name").get<std::string>());
    check_poles(whole_loop_poles(op), poles(op), 2e-3);
  }
  const auto nominal = op_of(phase_of(analyse(scenario("weight_shift.json")), "shift"), "end");
  CHECK(nominal.at("whole_loop").at("spectral_radius").get<double>() ==
        doctest::Approx(nominal.at("poles_discrete").at(0).at("abs").get<double>()).epsilon(1e-10));
}
