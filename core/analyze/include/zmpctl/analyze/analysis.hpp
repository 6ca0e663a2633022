#pragma once
/// @file `zmpctl analyze`: linear analysis and gain design of a scenario's phases.
///
/// For each phase: the plant from the robot file's planar rigid-body dynamics with the
/// phase's contacts as constraints, the phase's laws and the estimator's signals, linearised
/// about the operating point (the phase's equilibrium with its reference at the start and at
/// the end value); continuous and discrete (ZOH at the control period) poles, the paper's
/// stability conditions as margins, controllability, loop-at-a-time gain and phase margins at
/// the actuator, a root locus over K_p and the response of the discrete linear model. Phases
/// that cannot be linearised are reported with the reason.
#include <nlohmann/json.hpp>

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "zmpctl/host/plugin_loader.hpp"
#include "zmpctl/host/scenario.hpp"

namespace zmpctl::analyze {

struct DesignSpec {
  enum class Kind { poles, lqr } kind = Kind::poles;
  std::vector<std::complex<double>> poles;  ///< continuous, 1/s
  std::vector<double> q;                    ///< LQR state weights on [coordinate, its rate, τ_f]
  double r = 1.0;                           ///< LQR input weight
};

/// Parse "poles=-2,-20,-150" (complex as a+bj, its conjugate implied) or "lqr".
/// Throws ConfigError naming the option.
DesignSpec parse_design(const std::string& design, const std::string& q, const std::string& r);

struct AnalyzeOptions {
  std::string phase;                 ///< "" = every phase
  std::optional<DesignSpec> design;  ///< gain design for the primary law of each analysed phase
  /// A recorded run (zmpctl run's output directory): the phases entered from a motion are
  /// linearised at the posture of their first logged tick there.
  std::string from_run;
};

/// Data behind a phase's figures.
struct PhaseFigures {
  std::string phase;
  std::string gain_name;  ///< swept gain, e.g. "kp"
  double gain_nominal = 0.0;
  std::vector<std::array<double, 3>> locus;  ///< gain, Re, Im
  std::vector<std::array<double, 2>> nominal_poles;
  std::string signal, signal_unit;              ///< response signal, e.g. "theta.ankle" [rad]
  std::vector<std::array<double, 3>> response;  ///< t, signal, reference (NaN if none)
};

struct AnalyzeResult {
  nlohmann::json json;  ///< analysis.json
  std::vector<PhaseFigures> figures;
  std::vector<std::string> set_lines;              ///< designed gains as --set lines
  nlohmann::json patch = nlohmann::json::array();  ///< RFC 6902 patch of the scenario
  bool design_ok = true;
};

AnalyzeResult analyze_scenario(const Scenario& scenario, const PluginRegistry& registry, const AnalyzeOptions& options);

}  // namespace zmpctl::analyze
