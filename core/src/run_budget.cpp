#include "run_budget.hpp"

#include <cmath>
#include <cstdio>

namespace zmpctl::detail {

void check_run_budget(const Scenario& scenario, double physics_step_s, std::uint64_t substeps, IssueList& issues) {
  const double ticks = std::ceil(scenario.run.duration_s / scenario.run.control_period_s);
  const double steps = ticks * static_cast<double>(substeps);
  if (!(steps > kMaxPhysicsSteps)) return;
  char found[160];
  std::snprintf(found, sizeof found, "%.3g ticks x %llu physics steps of %.3g s = %.3g physics steps", ticks,
                static_cast<unsigned long long>(substeps), physics_step_s, steps);
  issues.add({scenario.file, "/run/duration_s", "run too long for its physics step",
              "at most 1e9 physics steps (run.duration_s / physics_step_s)", found,
              "shorten run.duration_s or raise " + scenario.backend.pointer + "/physics_step_s"});
}

}  // namespace zmpctl::detail
