#include "zmpctl/replay/measured_band.hpp"

#include <algorithm>
#include <cmath>

#include "zmpctl/compare/compare.hpp"

namespace zmpctl::replay {

double noise_sigma(const std::vector<double>& x) {
  std::vector<double> d;
  d.reserve(x.size());
  for (std::size_t i = 1; i < x.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(x[i - 1])) d.push_back(std::abs(x[i] - x[i - 1]));
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return 1.4826 * d[d.size() / 2] / std::sqrt(2.0);
}

double measured_tolerance(const std::string& signal, double sigma, double factor) {
  return factor * std::max(compare::signal_floor(signal), 4.0 * sigma);
}

bool force_signal(const std::string& s) { return s == "cop" || s == "force_total" || s.rfind("f.", 0) == 0; }

}  // namespace zmpctl::replay
