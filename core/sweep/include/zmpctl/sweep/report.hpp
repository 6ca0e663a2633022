#pragma once
/// @file The sweep's report: DIR/report.md (totals, failures, the cross-engine agreement per grid
/// point with the disagreeing points listed) and DIR/figures/ drawn with gnuplot: a metric against
/// the swept value per backend for a 1-D grid, heatmaps (fell, settle time, margin) for a 2-D grid,
/// and the agreement map (both stand / both fall / one falls).
#include <string>

namespace zmpctl::sweep {

class Sweep;

/// Write report.md and the figures from DIR/results.csv; returns a note for the console ("" if
/// nothing to say, e.g. "gnuplot not found: no figures").
std::string write_report(const Sweep& sweep);

}  // namespace zmpctl::sweep
