// Phase and support sequences of several runs, side by side (the i-th switch of each run).
#include <algorithm>

#include "zmpctl/compare/compare.hpp"

namespace zmpctl::compare {

std::vector<Event> phase_events(const nlohmann::json& summary) {
  std::vector<Event> out;
  if (!summary.is_object() || !summary.contains("phases") || !summary["phases"].is_array()) return out;
  for (const auto& p : summary["phases"]) {
    if (!p.is_object() || !p.contains("phase") || !p.contains("t_s")) continue;
    out.push_back({p["t_s"].get<double>(), p["phase"].get<std::string>()});
  }
  return out;
}

std::vector<Event> support_events(const LogTable& log) {
  std::vector<Event> out;
  if (!log.has("t") || !log.has("support")) return out;
  const auto& t = log.values("t");
  const auto& s = log.text("support");
  if (s.empty()) return out;  // numeric support column: not a zmpctl log
  for (std::size_t i = 0; i < s.size(); ++i)
    if (out.empty() || s[i] != out.back().name) out.push_back({t[i], s[i]});
  return out;
}

std::vector<EventRow> align_events(const std::vector<std::vector<Event>>& per_source) {
  std::size_t n = 0;
  for (const auto& e : per_source) n = std::max(n, e.size());
  std::vector<EventRow> rows(n);
  for (std::size_t i = 0; i < n; ++i) {
    EventRow& r = rows[i];
    double tmin = INFINITY, tmax = -INFINITY;
    const std::string* first = nullptr;
    for (const auto& events : per_source) {
      if (i >= events.size()) {
        r.cells.emplace_back(std::nullopt);
        r.same = false;
        continue;
      }
      r.cells.emplace_back(events[i]);
      tmin = std::min(tmin, events[i].t_s);
      tmax = std::max(tmax, events[i].t_s);
      if (!first)
        first = &events[i].name;
      else if (events[i].name != *first)
        r.same = false;
    }
    r.spread_s = tmax >= tmin ? tmax - tmin : 0.0;
  }
  return rows;
}

}  // namespace zmpctl::compare
