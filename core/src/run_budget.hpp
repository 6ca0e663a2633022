#pragma once
// The cost of a run, checked before it starts: ticks × physics steps per tick. A run whose
// physics step is tiny next to its duration would "run" for hours (or days) simulating
// nothing useful; it is refused with the numbers, so that `validate` and `run` refuse it alike.
#include <cstdint>

#include "zmpctl/error.hpp"
#include "zmpctl/host/scenario.hpp"

namespace zmpctl::detail {

/// Most physics steps in one run (duration_s / physics_step_s): about an hour of a
/// five-link ODE model on one core; a 60 s run at the finest step allowed (1e-6 s) is 6e7.
constexpr double kMaxPhysicsSteps = 1e9;

/// Adds an issue to @p issues when ticks × @p substeps exceeds kMaxPhysicsSteps.
void check_run_budget(const Scenario& scenario, double physics_step_s, std::uint64_t substeps, IssueList& issues);

}  // namespace zmpctl::detail
