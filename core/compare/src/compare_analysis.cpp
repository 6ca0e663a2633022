// analyse(): every pair of sources, every signal, judged against the engines' own
// step-size errors (compare.hpp states the band rule).
#include <algorithm>
#include <cstdio>
#include <map>

#include "zmpctl/compare/compare.hpp"

namespace zmpctl::compare {

namespace {

const char* const kReference = "reference";

void add_unique(std::vector<std::string>& v, const std::string& s) {
  if (std::find(v.begin(), v.end(), s) == v.end()) v.push_back(s);
}

}  // namespace

Comparison analyse(const std::vector<RunData>& runs, const Reference* reference, const Options& options) {
  Comparison c;
  c.band_factor = options.band_factor;
  c.fail_above = options.fail_above;
  std::vector<const RunData*> logged;
  for (const auto& r : runs) {
    if (!r.log) {
      c.notes.push_back(r.backend + ": no log, not compared (" + r.failure + ")");
      continue;
    }
    logged.push_back(&r);
    c.sources.push_back(r.backend);
    for (const auto& s : compared_signals(*r.log)) add_unique(c.signals, s);
  }
  if (reference) c.sources.emplace_back(kReference);

  // Each engine's own step-size error per signal, and its running envelope for the band.
  std::map<std::string, std::map<std::string, Envelope>> envelope;
  for (const RunData* r : logged) {
    if (r->realtime) {
      c.notes.push_back(r->backend +
                        " runs in real time (the robot): no step-size self-check; its side of the band is the floor");
      continue;
    }
    if (!r->half_log) {
      c.notes.push_back(r->backend + ": no self-check at half the physics step" +
                        (r->half_failure.empty() ? std::string() : " (" + r->half_failure + ")") +
                        "; its side of the band is the floor");
      continue;
    }
    // Fields of summary.json read with their types checked (a hand-edited file read by view).
    const auto outcome = [](const nlohmann::json& sm) {
      if (!sm.is_object()) return std::string("no summary");
      const std::string m = sm.contains("message") && sm["message"].is_string() ? sm["message"].get<std::string>() : "";
      return m.empty() ? std::string("ran to the end") : m;
    };
    const auto field = [](const nlohmann::json& sm, const char* key) {
      return sm.contains(key) ? sm[key] : nlohmann::json();
    };
    if (r->summary.is_object() && r->half_summary.is_object() &&
        (field(r->summary, "exit_code") != field(r->half_summary, "exit_code") ||
         field(r->summary, "fell") != field(r->half_summary, "fell")))
      c.notes.push_back(
          r->backend + ": the outcome depends on the physics step — at h: " + outcome(r->summary) +
          "; at h/2: " + outcome(r->half_summary) +
          ". The self-check covers only the time both ran; its envelope stays at its last value after that");
    for (const auto& s : c.signals) {
      const Difference d = difference(series(*r->log, s), series(*r->half_log, s));
      if (d.t_s.empty()) continue;
      SelfResult sr;
      sr.backend = r->backend;
      sr.signal = s;
      sr.stats = statistics(d, signal_floor(s));
      sr.t_end_s = d.t_end_s;
      c.self.push_back(sr);
      envelope[r->backend][s] = Envelope(d);
    }
  }
  const auto env = [&](const std::string& b, const std::string& s) -> const Envelope* {
    auto i = envelope.find(b);
    if (i == envelope.end()) return nullptr;
    auto j = i->second.find(s);
    return j == i->second.end() ? nullptr : &j->second;
  };

  const auto add_pair = [&](const std::string& a, const std::string& b, const std::string& s, const Series& sa,
                            const Series& sb, const std::vector<const Envelope*>& self) {
    if (sa.t_s.empty() || sb.t_s.empty()) return;
    const Difference d = difference(sa, sb);
    PairResult p;
    p.a = a;
    p.b = b;
    p.signal = s;
    p.stats = statistics(d, signal_floor(s));
    p.band = check_band(d, Band{signal_floor(s), options.band_factor, self});
    p.t_begin_s = d.t_begin_s;
    p.t_end_s = d.t_end_s;
    p.interpolated = d.interpolated;
    const Band band{signal_floor(s), options.band_factor, self};
    p.t_s = d.t_s;
    p.diff = d.diff;
    p.band_value.reserve(d.t_s.size());
    for (const double t : d.t_s) p.band_value.push_back(band.at(t));
    if (options.fail_above && p.stats.nrms > *options.fail_above) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.4g", p.stats.nrms);
      c.above.push_back(a + " vs " + b + ": " + s + " (normalised RMS " + buf + ")");
    }
    c.pairs.push_back(std::move(p));
  };
  for (const auto& s : c.signals) {
    for (std::size_t i = 0; i < logged.size(); ++i)
      for (std::size_t j = i + 1; j < logged.size(); ++j)
        add_pair(logged[i]->backend, logged[j]->backend, s, series(*logged[i]->log, s), series(*logged[j]->log, s),
                 {env(logged[i]->backend, s), env(logged[j]->backend, s)});
    if (reference) {
      const Series ref = reference->series_for(s);
      for (const RunData* r : logged)
        add_pair(r->backend, kReference, s, series(*r->log, s), ref, {env(r->backend, s)});
    }
  }

  std::vector<std::string> engines;
  for (const RunData* r : logged) engines.push_back(r->backend);
  if (engines.size() >= 3)
    for (const auto& s : c.signals)
      if (Triangulation t = triangulate(s, engines, c.pairs); !t.verdict.empty())
        c.triangulations.push_back(std::move(t));

  std::vector<std::vector<Event>> phases, supports;
  // The self-checks too: a switch that moves with the step size (or a fall at h/2 only) is
  // the engine's own uncertainty, to be seen beside the cross-engine differences.
  for (const RunData* r : logged) {
    c.phase_sources.push_back(r->backend);
    phases.push_back(phase_events(r->summary));
    supports.push_back(support_events(*r->log));
    if (!r->half_log) continue;
    c.phase_sources.push_back(r->backend + "@half");
    phases.push_back(phase_events(r->half_summary));
    supports.push_back(support_events(*r->half_log));
  }
  c.phases = align_events(phases);
  c.supports = align_events(supports);
  return c;
}

}  // namespace zmpctl::compare
