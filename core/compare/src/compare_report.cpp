// comparison.json and report.md of `zmpctl compare`.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "zmpctl/compare/compare.hpp"

namespace zmpctl::compare {

namespace {

std::string num(double v, const char* f = "%.4g") {
  if (!std::isfinite(v)) return "—";
  char buf[48];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string with_unit(double v, const std::string& unit) { return std::isfinite(v) ? num(v) + " " + unit : "—"; }

double jnum(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

/// Simulated physics steps of a run: ticks × (control period / physics step).
double physics_steps(const nlohmann::json& s) {
  const double ticks = jnum(s, "ticks"), cp = jnum(s, "control_period_s"), h = jnum(s, "physics_step_s");
  if (!(h > 0.0) || !std::isfinite(cp)) return NAN;
  return ticks * std::round(cp / h);
}

const nlohmann::json& backend_block(const nlohmann::json& s) {
  static const nlohmann::json none = nlohmann::json::object();
  return s.is_object() && s.contains("backend") && s["backend"].is_object() ? s["backend"] : none;
}

nlohmann::json stats_json(const Stats& s, const std::string& signal) {
  return {{"unit", signal_unit(signal)},
          {"compared", s.compared},
          {"skipped_nan", s.skipped_nan},
          {"rms", s.rms},
          {"max_abs", s.max_abs},
          {"t_max_s", s.t_max_s},
          {"scale", s.scale},
          {"nrms", s.nrms}};
}

nlohmann::json events_json(const std::vector<std::string>& sources, const std::vector<EventRow>& rows) {
  nlohmann::json r = nlohmann::json::array();
  for (const auto& row : rows) {
    nlohmann::json cells = nlohmann::json::object();
    for (std::size_t k = 0; k < row.cells.size() && k < sources.size(); ++k)
      cells[sources[k]] = row.cells[k] ? nlohmann::json{{"name", row.cells[k]->name}, {"t_s", row.cells[k]->t_s}}
                                       : nlohmann::json(nullptr);
    r.push_back({{"events", cells}, {"same", row.same}, {"spread_s", row.spread_s}});
  }
  return r;
}

const PairResult* find_pair(const Comparison& c, const std::string& a, const std::string& b, const std::string& s) {
  for (const auto& p : c.pairs)
    if (p.a == a && p.b == b && p.signal == s) return &p;
  return nullptr;
}

const SelfResult* find_self(const Comparison& c, const std::string& b, const std::string& s) {
  for (const auto& r : c.self)
    if (r.backend == b && r.signal == s) return &r;
  return nullptr;
}

std::vector<std::pair<std::string, std::string>> pair_names(const Comparison& c) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& p : c.pairs) {
    const std::pair<std::string, std::string> ab{p.a, p.b};
    if (std::find(out.begin(), out.end(), ab) == out.end()) out.push_back(ab);
  }
  return out;
}

void event_table(std::ostringstream& o, const std::vector<std::string>& sources, const std::vector<EventRow>& rows) {
  if (rows.empty()) {
    o << "(none recorded)\n\n";
    return;
  }
  o << "| # |";
  for (const auto& s : sources) o << ' ' << s << " |";
  o << " same | spread |\n|---|";
  for (std::size_t k = 0; k < sources.size(); ++k) o << "---|";
  o << "---|---|\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    o << "| " << i + 1 << " |";
    for (const auto& cell : rows[i].cells)
      o << ' ' << (cell ? cell->name + " @ " + num(cell->t_s, "%.4f") + " s" : std::string("—")) << " |";
    o << ' ' << (rows[i].same ? "yes" : "**no**") << " | " << num(rows[i].spread_s * 1e3, "%.1f") << " ms |\n";
  }
  o << '\n';
}

const char* kBandRule =
    "band(t) = max(floor(signal), k·E_A(t), k·E_B(t)), where E_X(t) is the running maximum up to t of "
    "|run_X(h) − run_X(h/2)| (engine X's own step-size error, Erez, Tassa & Todorov, ICRA 2015); a source "
    "without a self-check (the robot, an external reference) contributes only the floor";
const char* kNrmsRule =
    "normalised RMS = RMS(A − B) / max(peak-to-peak of A, peak-to-peak of B, floor(signal)) over the compared samples";
const char* kFloors = "floors: cop, com_x 1e-4 m; phi, q.* 1e-4 rad; tau.* 1e-3 N·m; f.* 0.05 N";

}  // namespace

nlohmann::json to_json(const Comparison& c, const std::vector<RunData>& runs, const ReportContext& ctx) {
  nlohmann::json j;
  j["scenario"] = ctx.scenario;
  j["overrides"] = ctx.overrides;
  j["reference"] = ctx.reference_file.empty() ? nlohmann::json(nullptr) : nlohmann::json(ctx.reference_file);
  j["sources"] = c.sources;
  j["signals"] = c.signals;
  j["rules"] = {{"band", kBandRule},
                {"band_factor", c.band_factor},
                {"floors", kFloors},
                {"normalised_rms", kNrmsRule},
                {"alignment",
                 "the sparser source's time stamps within the overlap; the other source interpolated "
                 "linearly where its stamps differ; samples where either is NaN skipped and counted"},
                {"model_tolerance", 1e-9}};
  nlohmann::json backends = nlohmann::json::array();
  for (const auto& r : runs) {
    nlohmann::json b;
    const auto& bb = backend_block(r.summary);
    b["name"] = r.backend;
    b["dir"] = r.dir.string();
    b["produced_log"] = r.log.has_value();
    b["failure"] = r.failure;
    b["realtime"] = r.realtime;
    b["engine"] = bb.value("engine", "");
    b["engine_version"] = bb.value("engine_version", "");
    b["exit_code"] = r.summary.is_object() ? r.summary.value("exit_code", -1) : -1;
    b["fell"] = r.summary.is_object() ? r.summary.value("fell", false) : false;
    b["message"] = r.summary.is_object() ? r.summary.value("message", "") : "";
    b["t_end_s"] = jnum(r.summary, "t_end_s");
    b["physics_step_s"] = jnum(r.summary, "physics_step_s");
    b["control_period_s"] = jnum(r.summary, "control_period_s");
    b["ticks"] = jnum(r.summary, "ticks");
    b["wall_time_s"] = jnum(r.summary, "wall_time_s");
    b["ticks_per_wall_s"] = jnum(r.summary, "ticks") / jnum(r.summary, "wall_time_s");
    b["physics_steps"] = physics_steps(r.summary);
    b["physics_steps_per_wall_s"] = physics_steps(r.summary) / jnum(r.summary, "wall_time_s");
    if (!r.half_dir.empty()) {
      b["self_check"] = {{"dir", r.half_dir.string()},
                         {"produced_log", r.half_log.has_value()},
                         {"failure", r.half_failure},
                         {"physics_step_s", jnum(r.half_summary, "physics_step_s")},
                         {"wall_time_s", jnum(r.half_summary, "wall_time_s")},
                         {"t_end_s", jnum(r.half_summary, "t_end_s")},
                         {"fell", r.half_summary.is_object() ? r.half_summary.value("fell", false) : false}};
    } else {
      b["self_check"] = nullptr;
    }
    backends.push_back(b);
  }
  j["backends"] = backends;
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& p : c.pairs) {
    nlohmann::json e = stats_json(p.stats, p.signal);
    e["a"] = p.a;
    e["b"] = p.b;
    e["signal"] = p.signal;
    e["floor"] = signal_floor(p.signal);
    e["band_at_end"] = p.band.band_at_end;
    e["first_exit_t_s"] = p.band.first_exit_t_s;
    e["samples_outside_band"] = p.band.outside;
    e["verdict"] = p.band.agree() ? "agree" : "disagree";
    e["t_begin_s"] = p.t_begin_s;
    e["t_end_s"] = p.t_end_s;
    e["interpolated"] = p.interpolated;
    pairs.push_back(e);
  }
  j["pairs"] = pairs;
  nlohmann::json tri = nlohmann::json::array();
  for (const auto& t : c.triangulations)
    tri.push_back({{"signal", t.signal},
                   {"engines", t.engines},
                   {"verdict", t.verdict},
                   {"outlier", t.outlier.empty() ? nlohmann::json(nullptr) : nlohmann::json(t.outlier)},
                   {"from_t_s", t.from_t_s},
                   {"detail", t.detail}});
  j["triangulation"] = tri;
  nlohmann::json self = nlohmann::json::array();
  for (const auto& s : c.self) {
    nlohmann::json e = stats_json(s.stats, s.signal);
    e["backend"] = s.backend;
    e["signal"] = s.signal;
    e["t_end_s"] = s.t_end_s;
    self.push_back(e);
  }
  j["self_consistency"] = self;
  j["phases"] = events_json(c.phase_sources, c.phases);
  j["supports"] = events_json(c.phase_sources, c.supports);
  j["fail_above"] = c.fail_above ? nlohmann::json(*c.fail_above) : nlohmann::json(nullptr);
  j["above"] = c.above;
  j["notes"] = c.notes;
  nlohmann::json figs = nlohmann::json::array();
  for (const auto& f : ctx.figures) figs.push_back({{"title", f.title}, {"path", f.path}});
  j["figures"] = figs;
  j["figures_note"] = ctx.figures_note;
  return j;
}

std::string report_markdown(const Comparison& c, const std::vector<RunData>& runs, const ReportContext& ctx) {
  std::ostringstream o;
  const auto pairs = pair_names(c);
  o << "# zmpctl compare: " << ctx.scenario << "\n\n";
  o << "Backends: ";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& bb = backend_block(runs[i].summary);
    o << (i ? ", " : "") << "**" << runs[i].backend << "**";
    if (bb.contains("engine")) o << " (" << bb.value("engine", "") << " " << bb.value("engine_version", "") << ")";
  }
  o << ".";
  if (!ctx.overrides.empty()) {
    o << " Overrides:";
    for (const auto& s : ctx.overrides) o << " `--set " << s << "`";
    o << ".";
  }
  if (!ctx.reference_file.empty()) o << " Reference: `" << ctx.reference_file << "`.";
  o << "\n\nEvery backend built the same model (total mass, CoM, each link's mass, inertia and CoM, contact "
       "points: within 1e-9).\n\n";

  o << "## Verdict per signal\n\n";
  if (pairs.empty()) {
    o << "Nothing to compare (fewer than two sources with a log).\n\n";
  } else {
    o << "`agree`: |A − B| stays within the tolerance band over the compared time; `disagree @ t`: first left it at "
         "t.\n\n"
      << "| signal |";
    for (const auto& [a, b] : pairs) o << ' ' << a << " vs " << b << " |";
    o << "\n|---|";
    for (std::size_t k = 0; k < pairs.size(); ++k) o << "---|";
    o << '\n';
    for (const auto& s : c.signals) {
      o << "| " << s << " |";
      for (const auto& [a, b] : pairs) {
        const PairResult* p = find_pair(c, a, b, s);
        if (!p) o << " — |";
        else if (p->band.agree()) o << " agree |";
        else o << " **disagree** @ " << num(p->band.first_exit_t_s, "%.3f") << " s |";
      }
      o << '\n';
    }
    o << "\nTolerance band: " << kBandRule << "; k = " << num(c.band_factor) << " (the error of a first-order "
      << "integrator at h is ≈ 2·|run(h) − run(h/2)|, and two engines' errors can add); " << kFloors << ".\n\n";
  }
  if (!c.triangulations.empty()) {
    o << "## Triangulation\n\nWith three or more engines, per signal: the engine that leaves its band against every "
         "other while those agree among themselves is the **outlier** (from the first time it left a band); when "
         "every pair leaves its band, all differ.\n\n| signal | verdict | from | detail |\n|---|---|---|---|\n";
    for (const auto& t : c.triangulations) {
      std::string verdict = t.verdict;
      if (t.verdict == "outlier") verdict = "**outlier: " + t.outlier + "**";
      if (t.verdict == "all differ") verdict = t.engines.size() == 3 ? "**all three differ**" : "**all differ**";
      o << "| " << t.signal << " | " << verdict << " | "
        << (std::isfinite(t.from_t_s) ? num(t.from_t_s, "%.3f") + " s" : std::string("—")) << " | " << t.detail
        << " |\n";
    }
    o << '\n';
  }
  if (c.fail_above) {
    o << "`--fail-above " << num(*c.fail_above) << "`: ";
    if (c.above.empty()) {
      o << "no normalised RMS difference exceeds it.\n\n";
    } else {
      o << "**exceeded** (exit 1) by:\n\n";
      for (const auto& a : c.above) o << "- " << a << '\n';
      o << '\n';
    }
  }
  for (const auto& n : c.notes) o << "> note: " << n << "\n\n";

  o << "## Differences\n\n" << kNrmsRule << ". Times: first time outside the band, and the time of the max.\n\n";
  for (const auto& [a, b] : pairs) {
    o << "### " << a << " vs " << b << "\n\n";
    const PairResult* any = nullptr;
    for (const auto& s : c.signals)
      if (!any) any = find_pair(c, a, b, s);
    if (any)
      o << "Compared over " << num(any->t_begin_s, "%.4f") << "–" << num(any->t_end_s, "%.4f") << " s"
        << (any->interpolated ? " (time stamps differ: interpolated linearly)" : " (common time stamps)") << ".\n\n";
    o << "| signal | RMS | max (at t) | normalised RMS | band at end | first out of band | samples out | NaN skipped | "
         "verdict |\n"
         "|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& s : c.signals) {
      const PairResult* p = find_pair(c, a, b, s);
      if (!p) continue;
      const std::string u = signal_unit(s);
      o << "| " << s << " | " << with_unit(p->stats.rms, u) << " | " << with_unit(p->stats.max_abs, u) << " ("
        << num(p->stats.t_max_s, "%.3f") << " s) | " << num(p->stats.nrms) << " | " << with_unit(p->band.band_at_end, u)
        << " | " << (p->band.agree() ? std::string("never") : num(p->band.first_exit_t_s, "%.3f") + " s") << " | "
        << p->band.outside << " / " << p->stats.compared << " | " << p->stats.skipped_nan << " | "
        << (p->band.agree() ? "agree" : "**disagree**") << " |\n";
    }
    o << '\n';
  }

  o << "## Each engine's own step-size error: run(h) vs run(h/2)\n\n";
  std::vector<std::string> checked;
  for (const auto& r : runs)
    if (r.half_log && r.log) checked.push_back(r.backend);
  if (checked.empty()) {
    o << "No self-check available.\n\n";
  } else {
    o << "| signal |";
    for (const auto& b : checked) o << ' ' << b << " RMS | " << b << " max |";
    o << "\n|---|";
    for (std::size_t k = 0; k < checked.size(); ++k) o << "---|---|";
    o << '\n';
    for (const auto& s : c.signals) {
      o << "| " << s << " |";
      for (const auto& b : checked) {
        const SelfResult* r = find_self(c, b, s);
        o << ' ' << (r ? with_unit(r->stats.rms, signal_unit(s)) : "—") << " | "
          << (r ? with_unit(r->stats.max_abs, signal_unit(s)) : "—") << " |";
      }
      o << '\n';
    }
    o << "\nPhysics steps: ";
    bool first = true;
    for (const auto& r : runs) {
      if (!r.half_log) continue;
      o << (first ? "" : "; ") << r.backend << " h = " << num(jnum(r.summary, "physics_step_s"))
        << " s vs h/2 = " << num(jnum(r.half_summary, "physics_step_s")) << " s (`" << r.half_dir.filename().string()
        << "/`)";
      first = false;
    }
    o << ".\n\n";
  }

  o << "## Phases (entered, from summary.json)\n\nColumns `<backend>@half` are the self-checks at half the physics "
       "step; "
       "spread = latest − earliest time of the switch over all columns.\n\n";
  event_table(o, c.phase_sources, c.phases);
  o << "## Supports (from log.csv: the first sample and every change)\n\n";
  event_table(o, c.phase_sources, c.supports);

  o << "## Outcome\n\n| run | exit | fell | ran to | steps | message |\n|---|---|---|---|---|---|\n";
  const auto outcome_row = [&](const std::string& name, const nlohmann::json& s, const std::string& failure) {
    if (!s.is_object()) {
      o << "| " << name << " | — | — | — | — | no log: " << failure << " |\n";
      return;
    }
    o << "| " << name << " | " << s.value("exit_code", -1) << " | " << (s.value("fell", false) ? "**yes**" : "no")
      << " | " << num(jnum(s, "t_end_s"), "%.4f") << " s | " << s.value("steps_completed", 0) << " | "
      << s.value("message", "") << " |\n";
  };
  for (const auto& r : runs) {
    outcome_row(r.backend, r.summary, r.failure);
    if (!r.half_dir.empty()) outcome_row(r.half_dir.filename().string(), r.half_summary, r.half_failure);
  }
  o << "\n## Speed\n\nWall time of the run loop as measured by each run (summary.json wall_time_s); up to " << ctx.jobs
    << " runs at a time, so times include contention for the cores.\n\n"
    << "| run | physics step | ticks | wall time | ticks / s | physics steps | physics steps / s |\n"
       "|---|---|---|---|---|---|---|\n";
  const auto speed_row = [&](const std::string& name, const nlohmann::json& s) {
    if (!s.is_object()) return;
    const double w = jnum(s, "wall_time_s"), steps = physics_steps(s);
    o << "| " << name << " | " << with_unit(jnum(s, "physics_step_s"), "s") << " | " << num(jnum(s, "ticks"), "%.0f")
      << " | " << with_unit(w, "s") << " | " << num(jnum(s, "ticks") / w, "%.0f") << " | " << num(steps, "%.0f")
      << " | " << num(steps / w, "%.0f") << " |\n";
  };
  for (const auto& r : runs) {
    speed_row(r.backend, r.summary);
    if (r.half_log) speed_row(r.half_dir.filename().string(), r.half_summary);
  }
  o << "\n## Figures\n\n";
  if (!ctx.figures_note.empty()) o << ctx.figures_note << "\n\n";
  for (const auto& f : ctx.figures) o << "![" << f.title << "](" << f.path << ")\n\n";
  o << "## Files\n\n";
  for (const auto& r : runs) {
    o << "- `" << r.dir.filename().string() << "/`: log.csv, summary.json, config.resolved.json, run.log\n";
    if (!r.half_dir.empty()) o << "- `" << r.half_dir.filename().string() << "/`: the same at half the physics step\n";
  }
  o << "- `comparison.json`: every number of this report\n";
  return o.str();
}

}  // namespace zmpctl::compare
