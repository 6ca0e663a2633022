#pragma once
// Internal: build the closed-loop model of one phase from the scenario (contacts, locked
// joints, entry posture, law models, references).
#include <memory>
#include <string>
#include <vector>

#include "zmpctl/analyze/closed_loop.hpp"
#include "zmpctl/interpolator.hpp"
#include "zmpctl/host/plugin_loader.hpp"
#include "zmpctl/host/scenario.hpp"

namespace zmpctl::analyze {

struct RefChannel {
  std::string law, channel;
  std::shared_ptr<Interpolator> interpolator;  // none: held at start
  double start = 0.0, end = 0.0;
  double sample(double t_s) const;
};

struct PhaseModel {
  std::string phase;
  bool ok = false;
  std::string reason;  // why it cannot be linearised
  std::unique_ptr<ClosedLoop> loop;
  std::vector<std::string> law_names, law_plugins;
  std::size_t primary = static_cast<std::size_t>(-1);
  std::vector<RefChannel> refs;  // in the loop's reference order
  Eigen::VectorXd theta_entry;
  bool initial_phase = false;
  std::vector<std::string> locked, held_feet;
  std::string base_foot;
  nlohmann::json assumptions = nlohmann::json::array();
  double half_length_m = 0.0;      // cop_balance: ℓ (toe–heel half distance)
  std::size_t balance_joint = 0;   // cop_balance joint
  std::size_t tracking_freed = 0;  // tracking joints modelled as PD (free_tracking_joints)
  Eigen::VectorXd w_start_eq;      // law states at the reference's start equilibrium (first phase)
};

/// @p free_tracking_joints: a joint law tracking a moving reference is modelled as its PD about the
/// operating point (the whole loop; the reference's rate is an input and does not change stability)
/// instead of holding its joint at the entry angle (the one-degree-of-freedom reduction).
PhaseModel build_phase(const Scenario& scenario, const PhaseSpec& phase, const PluginRegistry& registry,
                       bool free_tracking_joints = false, const Eigen::VectorXd* entry_from_run = nullptr,
                       const std::string& entry_source = "");

/// The scenario's initial posture (as the runner computes it).
Eigen::VectorXd initial_posture(const Scenario& scenario, std::size_t& base_link);

}  // namespace zmpctl::analyze
