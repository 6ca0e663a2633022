// Phase and support sequences of several runs, side by side, aligned by name: the same switch of
// every run in one row even when one run has an extra (brief) phase or support in between.
#include <algorithm>
#include <cmath>

#include "zmpctl/compare/compare.hpp"

namespace zmpctl::compare {

std::vector<Event> phase_events(const nlohmann::json& summary) {
  std::vector<Event> out;
  if (!summary.is_object() || !summary.contains("phases") || !summary["phases"].is_array()) return out;
  for (const auto& p : summary["phases"]) {
    if (!p.is_object() || !p.contains("phase") || !p["phase"].is_string() || !p.contains("t_s") ||
        !p["t_s"].is_number())
      continue;  // not a phase entry of zmpctl run's summary.json (e.g. a hand-edited file)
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

namespace {

/// Representative time of a row: the mean of its events' times.
double row_time(const EventRow& r) {
  double sum = 0.0;
  int n = 0;
  for (const auto& c : r.cells)
    if (c) {
      sum += c->t_s;
      ++n;
    }
  return n ? sum / n : 0.0;
}

const std::string& row_name(const EventRow& r) {
  for (const auto& c : r.cells)
    if (c) return c->name;
  static const std::string none;
  return none;
}

/// Merge the events of source @p k into @p rows (sources 0..k-1 already placed): the alignment
/// that matches the most events by name (a longest common subsequence), among those the one
/// with the smallest total time difference of the matched pairs; unmatched events get rows of
/// their own, in time order between their neighbours.
std::vector<EventRow> merge(const std::vector<EventRow>& rows, const std::vector<Event>& events, std::size_t k,
                            std::size_t n_sources) {
  const std::size_t R = rows.size(), E = events.size();
  // score = matches - 1e-6 * |dt| summed (|dt| well below 1e6 s: a match always outweighs time)
  std::vector<double> best((R + 1) * (E + 1), 0.0);
  auto at = [&](std::size_t i, std::size_t j) -> double& { return best[i * (E + 1) + j]; };
  for (std::size_t i = R; i-- > 0;)
    for (std::size_t j = E; j-- > 0;) {
      double v = std::max(at(i + 1, j), at(i, j + 1));
      if (row_name(rows[i]) == events[j].name)
        v = std::max(v, 1.0 - 1e-6 * std::abs(row_time(rows[i]) - events[j].t_s) + at(i + 1, j + 1));
      at(i, j) = v;
    }
  std::vector<EventRow> out;
  auto with_event = [&](EventRow r, const Event& e) {
    r.cells[k] = e;
    return r;
  };
  auto new_row = [&](const Event& e) {
    EventRow r;
    r.cells.assign(n_sources, std::nullopt);
    r.cells[k] = e;
    return r;
  };
  std::size_t i = 0, j = 0;
  while (i < R || j < E) {
    if (i < R && j < E && row_name(rows[i]) == events[j].name &&
        at(i, j) == 1.0 - 1e-6 * std::abs(row_time(rows[i]) - events[j].t_s) + at(i + 1, j + 1)) {
      out.push_back(with_event(rows[i++], events[j++]));
    } else if (j >= E || (i < R && at(i + 1, j) >= at(i, j + 1) &&
                          (at(i + 1, j) > at(i, j + 1) || row_time(rows[i]) <= events[j].t_s))) {
      out.push_back(rows[i++]);  // a row this source has no event for
    } else {
      out.push_back(new_row(events[j++]));  // an event no earlier source had
    }
  }
  return out;
}

}  // namespace

std::vector<EventRow> align_events(const std::vector<std::vector<Event>>& per_source) {
  const std::size_t n = per_source.size();
  std::vector<EventRow> rows;
  for (std::size_t k = 0; k < n; ++k) {
    for (auto& r : rows) r.cells.resize(n);
    rows = merge(rows, per_source[k], k, n);
  }
  for (EventRow& r : rows) {
    r.cells.resize(n);
    double tmin = INFINITY, tmax = -INFINITY;
    r.same = true;
    for (const auto& c : r.cells) {
      if (!c) {
        r.same = false;
        continue;
      }
      tmin = std::min(tmin, c->t_s);
      tmax = std::max(tmax, c->t_s);
    }
    r.spread_s = tmax >= tmin ? tmax - tmin : 0.0;
  }
  return rows;
}

}  // namespace zmpctl::compare
