#pragma once
/// @file The scenario's success checks (`"success": [...]`, scenario.hpp SuccessCheckSpec):
/// resolved once when the run is built, evaluated once when it has ended without a fall, a
/// fault or a stop, from the final state, the steps completed and the times each phase was
/// entered. A run that fails one exits 4 (kExitUnmet). Nothing here runs per tick.
#include <cstdint>
#include <string>
#include <vector>

#include "zmpctl/host/phase_machine.hpp"
#include "zmpctl/host/scenario.hpp"
#include "zmpctl/host/signal.hpp"
#include "zmpctl/state.hpp"

namespace zmpctl {

/// The outcome of one check.
struct SuccessOutcome {
  bool passed = false;
  /// What was measured: steps completed (steps_at_least), times the phase was entered (reached;
  /// 0 or 1 for "end"), the signal's value at the end of the run (NaN: it has none, e.g. cop
  /// with no load).
  double value = 0.0;
};

class SuccessChecks {
 public:
  SuccessChecks() = default;
  /// Resolve signal and phase names. The scenario loader has already refused unknown ones in a
  /// file (with did-you-mean); for a scenario built in code they are added to @p issues.
  SuccessChecks(const Scenario& scenario, const std::vector<std::string>& phase_names, IssueList& issues);

  bool empty() const noexcept { return checks_.empty(); }
  std::size_t size() const noexcept { return checks_.size(); }
  /// Evaluate every check, in the order written.
  std::vector<SuccessOutcome> evaluate(const State& final_state, const PhaseMachine& phases) const;

 private:
  struct Check {
    SuccessCheckSpec::Kind kind = SuccessCheckSpec::Kind::steps_at_least;
    double value = 0.0;
    SignalRef signal;
    std::uint32_t phase = PhaseMachine::kEnd;
  };
  std::vector<Check> checks_;
};

/// "" if every check passed; else the message of the first that failed: file, pointer, the
/// check as written and what was measured, and how many failed.
std::string success_failure_message(const Scenario& scenario, const std::vector<SuccessOutcome>& outcomes,
                                    double t_end_s);

}  // namespace zmpctl
