#pragma once
// Phase templates: a phase may be written as {"base": "<phase>", "mirror": true,
// "override": {"dotted.path": value}} so that left/right phases are written once.
#include <nlohmann/json.hpp>

#include <string>

#include "zmpctl/error.hpp"

namespace zmpctl::detail {

/// Expand every templated phase of @p phases (the "/phases" object). Issues (unknown base,
/// cycles, bad overrides) are added to @p issues; the result holds plain phases only.
nlohmann::json expand_phase_templates(const nlohmann::json& phases, const std::string& file, IssueList& issues);

/// The left/right mirror of one plain phase (docs/model.md §0: x → −x): "left" ↔ "right" in every
/// string; lateral quantities (cop, com_x, phi, phi_dot, foot.*.cop) negated in guards (with
/// above ↔ below) and in the references started from them. Joint angles are mirror-symmetric
/// in the paper's convention (docs/model.md §2.2) and stay as they are.
nlohmann::json mirror_phase(const nlohmann::json& phase);

/// True for signals whose value changes sign under the left/right mirror.
bool is_lateral_signal(const std::string& signal);

}  // namespace zmpctl::detail
