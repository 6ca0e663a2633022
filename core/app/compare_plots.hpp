#pragma once
// Figures of `zmpctl compare` (gnuplot, PNG), per signal: the overlay of every backend's run at
// its own physics step (and the external reference if one maps to the signal), and the
// difference of each pair of sources against time inside its tolerance band (±band(t)).
#include <filesystem>
#include <string>
#include <vector>

#include "zmpctl/compare/compare.hpp"

namespace zmpctl::app {

/// Draw figures/<signal>.png under @p out_dir for @p signals. Returns the figures drawn
/// (paths relative to @p out_dir); sets @p note when gnuplot is missing or failed (then
/// nothing is drawn, and the caller goes on without figures).
std::vector<compare::Figure> draw_compare_figures(const std::filesystem::path& out_dir,
                                                  const std::vector<compare::RunData>& runs,
                                                  const compare::Reference* reference,
                                                  const compare::Comparison& comparison,
                                                  const std::vector<std::string>& signals, std::string& note);

}  // namespace zmpctl::app
