#pragma once
/// @file The analytic stability boundary of a 2-D sweep whose one grid axis is a gain (K_p, K_d or
/// K_f) of a `cop_balance` law (paper eq. (4)): at each value of the other axis, the plant that
/// `zmpctl analyze` linearises from that run's resolved scenario (I about the ankle, A L, ℓ; the
/// robot, slope and other gains as the run has them) and the paper's conditions (5)–(7) give the
/// gain's stability limit, held against where the simulated runs of every backend stop falling.
///
///   K_p: stable above max(A L, K_d ℓ A L / (K_d ℓ − K_f I))       ((5), (7); needs (6))
///   K_d: stable above K_f I K_p / (ℓ (K_p − A L))                  ((7); needs (5), then (6) follows)
///   K_f: stable below min(K_d ℓ / I, K_d ℓ (K_p − A L) / (I K_p))   ((6), (7); needs (5))
#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>

#include "zmpctl/sweep/expand.hpp"
#include "zmpctl/sweep/spec.hpp"

namespace zmpctl::sweep {

/// A grid axis "phases.<phase>.laws.<law>.params.<kp|kd|kf>" of a 2-D grid without random samples.
struct GainAxis {
  std::size_t gain_axis = 0, other_axis = 1;  ///< indices into Spec::grid
  std::string phase, law, gain;
};
std::optional<GainAxis> gain_axis(const Spec& spec);

/// The analytic stability limit of @p gain for the plant (I, A L, ℓ) and the two other gains, and
/// whether the stable side is above it; NaN (with @p why) when no value of that gain is stable.
struct GainLimit {
  double value = 0.0;
  bool stable_above = true;
  std::string why;
};
GainLimit gain_limit(const std::string& gain, double inertia, double al, double l, double kd, double kp, double kf);

/// sweep.json's "analytic_boundary": null when the grid has no such axis; else the law, the axes,
/// and per value of the other axis the plant, the analytic limit and, per backend, where the runs of
/// @p results_csv fell and stood and how many are on the wrong side of the analytic limit. A value
/// whose scenario cannot be analysed (the law is not the phase's primary, more than one degree of
/// freedom) has "analytic": null and the reason. Never throws (an error becomes "error").
nlohmann::json analytic_boundary(const Spec& spec, const Plan& plan, const std::filesystem::path& results_csv);

}  // namespace zmpctl::sweep
