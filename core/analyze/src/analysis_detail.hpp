#pragma once
// Internal pieces of the analysis (analysis.cpp, response.cpp, design.cpp).
#include <nlohmann/json.hpp>

#include <array>
#include <complex>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "phase_model.hpp"
#include "zmpctl/analyze/analysis.hpp"
#include "zmpctl/analyze/closed_loop.hpp"
#include "zmpctl/analyze/riccati.hpp"
#include "zmpctl/analyze/whole_loop.hpp"

namespace zmpctl::analyze {

struct OpAnalysis {
  bool ok = false;
  nlohmann::json json;
  LinearBlocks blocks;
  ClosedLoopMatrices cont, disc;
  std::vector<std::size_t> driven;
  std::vector<std::complex<double>> poles, dpoles;
};

double max_real(const std::vector<std::complex<double>>& p);
double max_abs(const std::vector<std::complex<double>>& p);
double settle_estimate(const std::vector<std::complex<double>>& p);
Eigen::RowVectorXd signal_row(const ClosedLoop& loop, const std::function<double(const Measurement&)>& f);

/// @p whole: the phase with its tracking joints free (build_phase(..., true)) for the whole loop,
/// nullptr when it is @p pm itself.
OpAnalysis analyse_operating_point(PhaseModel& pm, const Scenario& s, const Eigen::VectorXd& r, const std::string& name,
                                   PhaseModel* whole = nullptr, bool with_whole_loop = true);

/// (5)–(7) with their margins; the parallelogram analogue for eq. (26) (docs/model.md §3.1).
nlohmann::json conditions_cop_balance(double kd, double kp, double kf, double inertia, double al, double l);
nlohmann::json conditions_weight_shift(double kd, double kp, double kf, double m_phi, double k_g, double f_all);
std::vector<std::complex<double>> cubic_roots(const std::array<double, 4>& a);

/// The posture at a phase's first logged tick in a recorded run (log.csv: "phase", "t", "q.<joint>").
struct RunEntry {
  Eigen::VectorXd theta;
  double t_s = 0.0;
};
/// Every phase's first entry in DIR/log.csv. Throws ConfigError naming the file.
std::map<std::string, RunEntry> run_entries(const Scenario& s, const std::string& dir);

/// The physics step the runner uses (the backend's physics_step_s, a whole fraction of the period).
double physics_step_of(const Scenario& s);
/// The sampled whole loop of an operating point and its report (whole_loop_report.cpp).
WholeLoopInputs whole_loop_inputs(const ClosedLoop& loop, const OpAnalysis& op, const Scenario& s);
nlohmann::json whole_loop_json(const WholeLoopInputs& in, const RobotModel& model);

nlohmann::json margins_at(const LinearBlocks& b, std::size_t joint, const std::string& name);
nlohmann::json root_locus(PhaseModel& pm, const Scenario& s, const Eigen::VectorXd& r, PhaseFigures& fig);
/// Response of the discrete linear closed loop from the run's start (initial phase) or to the
/// reference's change; the loop is re-linearised about the equilibrium for @p r_model.
nlohmann::json simulate_response(PhaseModel& pm, const Scenario& s, const Eigen::VectorXd& r_model, PhaseFigures* fig);

/// Plant + the primary law's integrator with the law's scalar output μ as the input
/// (τ for cop_balance, τ_φ for the weight shift), for one degree of freedom: the law is the
/// state feedback μ = [−K_p c, −K_d c, K_f] [z, z', τ_f].
struct Augmented {
  bool ok = false;
  std::string why;
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
  double c_pos = 0.0, c_vel = 0.0;  // law coordinate (θ_j or φ) per z, its rate per z'
};
Augmented augmented_model(PhaseModel& pm, const OpAnalysis& op);

nlohmann::json design_gains(PhaseModel& pm, const Scenario& s, const PluginRegistry& registry,
                            const Eigen::VectorXd& r_end, const DesignSpec& spec, const Eigen::VectorXd& r_sim,
                            AnalyzeResult& out);

}  // namespace zmpctl::analyze
