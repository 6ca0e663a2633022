#pragma once
/// @file The tolerance band of a signal held against a recorded (measured) run: the
/// comparison library's floor (compare::signal_floor, made for engines against engines), or 4σ
/// of the recording's own measurement noise where that is larger — the CoP of noisy load cells
/// is the case. σ comes from the recording itself: the median frame-to-frame difference
/// (robust to the signal's own steps), σ = 1.4826 · median |Δx| / √2.
#include <string>
#include <vector>

namespace zmpctl::replay {

double noise_sigma(const std::vector<double>& x);

/// factor × max(compare::signal_floor(signal), 4 sigma)
double measured_tolerance(const std::string& signal, double sigma, double factor);

/// f.*, force_total and cop: what a simulator only knows once its contacts have settled after a reset.
bool force_signal(const std::string& signal);

}  // namespace zmpctl::replay
