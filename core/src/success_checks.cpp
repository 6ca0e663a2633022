// The scenario's success checks (host/success_checks.hpp).
#include "zmpctl/host/success_checks.hpp"

#include <cmath>
#include <cstdio>

namespace zmpctl {

SuccessChecks::SuccessChecks(const Scenario& sc, const std::vector<std::string>& phase_names, IssueList& issues) {
  for (const SuccessCheckSpec& spec : sc.success) {
    Check c;
    c.kind = spec.kind;
    c.value = spec.value;
    switch (spec.kind) {
      case SuccessCheckSpec::Kind::below:
      case SuccessCheckSpec::Kind::above:
      case SuccessCheckSpec::Kind::abs_below:
        if (!SignalRef::resolve(spec.name, sc.robot, c.signal))
          issues.add({sc.file, spec.pointer + "/signal", "unknown signal",
                      "a signal such as cop, phi, com_x, theta.<joint>", "\"" + spec.name + "\"",
                      did_you_mean_hint(spec.name, SignalRef::all_names(sc.robot))});
        break;
      case SuccessCheckSpec::Kind::reached: {
        bool found = spec.name == "end";
        for (std::uint32_t i = 0; i < phase_names.size() && !found; ++i)
          if (phase_names[i] == spec.name) {
            c.phase = i;
            found = true;
          }
        if (!found) {
          std::vector<std::string> names = phase_names;
          names.push_back("end");
          issues.add({sc.file, spec.pointer + "/reached", "unknown phase",
                      "the name of a phase under /phases, or \"end\"", "\"" + spec.name + "\"",
                      did_you_mean_hint(spec.name, names)});
        }
        break;
      }
      case SuccessCheckSpec::Kind::steps_at_least:
        break;
    }
    checks_.push_back(c);
  }
}

std::vector<SuccessOutcome> SuccessChecks::evaluate(const State& s, const PhaseMachine& phases) const {
  std::vector<SuccessOutcome> out;
  out.reserve(checks_.size());
  for (const Check& c : checks_) {
    SuccessOutcome o;
    switch (c.kind) {
      case SuccessCheckSpec::Kind::steps_at_least:
        o.value = static_cast<double>(phases.steps());
        o.passed = o.value >= c.value;
        break;
      case SuccessCheckSpec::Kind::reached:
        o.value =
            c.phase == PhaseMachine::kEnd ? (phases.ended() ? 1.0 : 0.0) : static_cast<double>(phases.entries(c.phase));
        o.passed = o.value >= 1.0;
        break;
      case SuccessCheckSpec::Kind::below:
      case SuccessCheckSpec::Kind::above:
      case SuccessCheckSpec::Kind::abs_below:
        // The CoP of a robot with no load is undefined: no value, and the check fails.
        o.value = c.signal.kind() == SignalRef::Kind::cop && !s.cop_valid ? NAN : c.signal.read(s);
        // Comparisons with NaN are false: a signal without a value never passes.
        o.passed = c.kind == SuccessCheckSpec::Kind::below   ? o.value < c.value
                   : c.kind == SuccessCheckSpec::Kind::above ? o.value > c.value
                                                             : std::fabs(o.value) < c.value;
        break;
    }
    out.push_back(o);
  }
  return out;
}

std::string success_failure_message(const Scenario& sc, const std::vector<SuccessOutcome>& outcomes, double t_end_s) {
  std::size_t failed = 0, first = outcomes.size();
  for (std::size_t i = 0; i < outcomes.size(); ++i)
    if (!outcomes[i].passed) {
      ++failed;
      if (first == outcomes.size()) first = i;
    }
  if (failed == 0 || first >= sc.success.size()) return "";
  const SuccessCheckSpec& spec = sc.success[first];
  const double v = outcomes[first].value;
  const bool count =
      spec.kind == SuccessCheckSpec::Kind::steps_at_least || spec.kind == SuccessCheckSpec::Kind::reached;
  const std::string value = !std::isfinite(v) ? std::string("none (no value)")
                            : count           ? std::to_string(static_cast<std::uint64_t>(v))
                                              : nlohmann::json(v).dump();
  nlohmann::json shown = spec.given;  // the check as written, without its description
  if (shown.is_object()) shown.erase("description");
  std::string measured;
  char t[64];
  std::snprintf(t, sizeof t, "%.4f", t_end_s);
  switch (spec.kind) {
    case SuccessCheckSpec::Kind::steps_at_least:
      measured = "steps_completed = " + value;
      break;
    case SuccessCheckSpec::Kind::reached:
      measured = spec.name == "end"
                     ? std::string("the phases never reached \"end\" (the run stopped at run.duration_s)")
                     : "phase \"" + spec.name + "\" entered " + value + " times";
      break;
    default:
      measured = spec.name + " = " + value + " at the end of the run";
      break;
  }
  std::string msg = "ran to t = " + std::string(t) +
                    " s but did not meet its success checks: " + (sc.file.empty() ? std::string() : sc.file + ": ") +
                    spec.pointer + " " + shown.dump() + " failed, " + measured;
  if (failed > 1) msg += " (" + std::to_string(failed) + " of " + std::to_string(outcomes.size()) + " checks failed)";
  return msg;
}

}  // namespace zmpctl
