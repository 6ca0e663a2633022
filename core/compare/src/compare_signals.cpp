// Signal math of `zmpctl compare`: alignment on common stamps, RMS / max / normalised RMS,
// the self-consistency envelope and the tolerance band (compare.hpp states the rules).
#include <algorithm>
#include <cmath>
#include <limits>

#include "zmpctl/compare/compare.hpp"

namespace zmpctl::compare {

namespace {

constexpr double kStampTolerance_s = 1e-9;

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

double mean_spacing(const Series& s) {
  if (s.t_s.size() < 2) return std::numeric_limits<double>::infinity();
  return (s.t_s.back() - s.t_s.front()) / static_cast<double>(s.t_s.size() - 1);
}

}  // namespace

Series series(const LogTable& log, const std::string& signal) {
  Series s;
  if (!log.has("t") || !log.has(signal)) return s;
  const auto& t = log.values("t");
  const auto& v = log.values(signal);
  s.t_s.reserve(t.size());
  s.value.reserve(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) continue;
    if (!s.t_s.empty() && !(t[i] > s.t_s.back())) continue;  // keep stamps strictly increasing
    s.t_s.push_back(t[i]);
    s.value.push_back(v[i]);
  }
  return s;
}

double interpolate(const Series& s, double t) {
  if (s.t_s.empty() || !(t >= s.t_s.front() - kStampTolerance_s) || !(t <= s.t_s.back() + kStampTolerance_s))
    return NAN;
  auto it = std::lower_bound(s.t_s.begin(), s.t_s.end(), t - kStampTolerance_s);
  const auto i = static_cast<std::size_t>(it - s.t_s.begin());
  if (i < s.t_s.size() && std::abs(s.t_s[i] - t) <= kStampTolerance_s) return s.value[i];
  if (i == 0 || i >= s.t_s.size()) return NAN;
  const double t0 = s.t_s[i - 1], t1 = s.t_s[i];
  const double v0 = s.value[i - 1], v1 = s.value[i];
  if (std::isnan(v0) || std::isnan(v1)) return NAN;
  const double w = (t - t0) / (t1 - t0);
  return v0 + w * (v1 - v0);
}

Difference difference(const Series& a, const Series& b) {
  Difference d;
  if (a.t_s.empty() || b.t_s.empty()) return d;
  d.t_begin_s = std::max(a.t_s.front(), b.t_s.front());
  d.t_end_s = std::min(a.t_s.back(), b.t_s.back());
  if (d.t_end_s < d.t_begin_s - kStampTolerance_s) return d;
  // The sparser source sets the stamps: interpolating it onto a finer grid would invent detail.
  const bool grid_is_a = mean_spacing(a) >= mean_spacing(b) * (1.0 - 1e-9);
  const Series& grid = grid_is_a ? a : b;
  const Series& other = grid_is_a ? b : a;
  for (std::size_t i = 0; i < grid.t_s.size(); ++i) {
    const double t = grid.t_s[i];
    if (t < d.t_begin_s - kStampTolerance_s || t > d.t_end_s + kStampTolerance_s) continue;
    const double on_grid = grid.value[i];
    const double off_grid = interpolate(other, t);
    {
      auto it = std::lower_bound(other.t_s.begin(), other.t_s.end(), t - kStampTolerance_s);
      if (it == other.t_s.end() || std::abs(*it - t) > kStampTolerance_s) d.interpolated = true;
    }
    const double va = grid_is_a ? on_grid : off_grid;
    const double vb = grid_is_a ? off_grid : on_grid;
    d.t_s.push_back(t);
    d.a.push_back(va);
    d.b.push_back(vb);
    if (std::isnan(va) || std::isnan(vb)) {
      d.diff.push_back(NAN);
      ++d.skipped_nan;
    } else {
      d.diff.push_back(va - vb);
    }
  }
  return d;
}

Stats statistics(const Difference& d, double floor) {
  Stats s;
  s.skipped_nan = d.skipped_nan;
  double sum2 = 0.0, max_abs = -1.0;
  double amin = INFINITY, amax = -INFINITY, bmin = INFINITY, bmax = -INFINITY;
  for (std::size_t i = 0; i < d.t_s.size(); ++i) {
    if (std::isnan(d.diff[i])) continue;
    ++s.compared;
    sum2 += d.diff[i] * d.diff[i];
    if (std::abs(d.diff[i]) > max_abs) {
      max_abs = std::abs(d.diff[i]);
      s.t_max_s = d.t_s[i];
    }
    amin = std::min(amin, d.a[i]);
    amax = std::max(amax, d.a[i]);
    bmin = std::min(bmin, d.b[i]);
    bmax = std::max(bmax, d.b[i]);
  }
  if (s.compared == 0) return s;
  s.rms = std::sqrt(sum2 / static_cast<double>(s.compared));
  s.max_abs = max_abs;
  s.scale = std::max({amax - amin, bmax - bmin, floor});
  s.nrms = s.scale > 0.0 ? s.rms / s.scale : NAN;
  return s;
}

Envelope::Envelope(const Difference& self) {
  double m = 0.0;
  for (std::size_t i = 0; i < self.t_s.size(); ++i) {
    if (!std::isnan(self.diff[i])) m = std::max(m, std::abs(self.diff[i]));
    t_s_.push_back(self.t_s[i]);
    running_.push_back(m);
  }
}

double Envelope::at(double t) const {
  if (t_s_.empty() || t < t_s_.front() - kStampTolerance_s) return 0.0;
  auto it = std::upper_bound(t_s_.begin(), t_s_.end(), t + kStampTolerance_s);
  return running_[static_cast<std::size_t>(it - t_s_.begin()) - 1];
}

double Band::at(double t) const {
  double b = floor;
  for (const Envelope* e : self)
    if (e) b = std::max(b, factor * e->at(t));
  return b;
}

BandCheck check_band(const Difference& d, const Band& band) {
  BandCheck c;
  for (std::size_t i = 0; i < d.t_s.size(); ++i) {
    if (std::isnan(d.diff[i])) continue;
    const double b = band.at(d.t_s[i]);
    c.band_at_end = b;
    if (std::abs(d.diff[i]) > b) {
      if (c.outside == 0) c.first_exit_t_s = d.t_s[i];
      ++c.outside;
    }
  }
  return c;
}

double signal_floor(const std::string& signal) {
  if (signal == "cop" || signal == "com_x" || signal == "cop_ref") return 1e-4;
  if (signal == "phi" || starts_with(signal, "q.")) return 1e-4;
  if (starts_with(signal, "qd.")) return 1e-3;
  if (starts_with(signal, "tau.")) return 1e-3;
  if (starts_with(signal, "f.") || signal == "force_total") return 0.05;
  return 1e-6;
}

std::string signal_unit(const std::string& signal) {
  if (signal == "cop" || signal == "com_x" || signal == "cop_ref") return "m";
  if (signal == "phi" || starts_with(signal, "q.")) return "rad";
  if (starts_with(signal, "qd.")) return "rad/s";
  if (starts_with(signal, "tau.")) return "N·m";
  if (starts_with(signal, "f.") || signal == "force_total") return "N";
  return "";
}

std::vector<std::string> compared_signals(const RobotModel& robot) {
  std::vector<std::string> s = {"cop", "phi", "com_x"};
  for (const auto& j : robot.joints()) s.push_back("q." + j.name);
  for (const auto& j : robot.joints()) s.push_back("tau." + j.name);
  for (const auto& c : robot.load_cells()) s.push_back("f." + c.name);
  return s;
}

std::vector<std::string> compared_signals(const LogTable& log) {
  std::vector<std::string> s;
  for (const char* c : {"cop", "phi", "com_x"})
    if (log.has(c)) s.emplace_back(c);
  for (const char* prefix : {"q.", "tau.", "f."})
    for (const auto& n : log.names())
      if (starts_with(n, prefix)) s.push_back(n);
  return s;
}

}  // namespace zmpctl::compare
