// zmpctl compare: one scenario on several backends, each a child process, then where and by
// how much they differ, judged against each engine's own step-size error (compare.hpp).
//
// Order: check the inputs (backends, --set, reference) → `zmpctl describe` per backend, and
// refuse when the models as built differ → `zmpctl run` per backend, and again at half its
// physics step → comparison.json, report.md, figures/.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "child_process.hpp"
#include "commands.hpp"
#include "compare_plots.hpp"
#include "zmpctl/compare/compare.hpp"
#include "zmpctl/host/provenance.hpp"
#include "zmpctl/host/runner.hpp"
#include "zmpctl/view/view.hpp"

namespace zmpctl::app {

namespace {

namespace fs = std::filesystem;
using compare::RunData;

constexpr double kModelTolerance = 1e-9;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> run_args(const CompareOptions& o, const std::string& command, const std::string& backend) {
  std::vector<std::string> a = {command, o.config, "--backend", backend};
  for (const auto& s : o.set) {
    a.push_back("--set");
    a.push_back(s);
  }
  return a;
}

std::string format_step(double h) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", h);
  return buf;
}

/// The inputs, before anything runs: backend names, each backend's scenario (with --set), the
/// reference. Returns the first backend's scenario (for the robot), or throws.
Scenario check_inputs(const CompareOptions& o, std::optional<compare::Reference>& reference) {
  IssueList issues;
  if (o.backends.empty())
    issues.add(
        {"--backends", "", "no backend given", "a comma-separated list", "nothing", "e.g. --backends ode,simbody"});
  for (std::size_t i = 0; i < o.backends.size(); ++i) {
    if (o.backends[i].empty())
      issues.add({"--backends", "", "empty backend name", "NAME[,NAME…]", "\"\"", "e.g. --backends ode,simbody"});
    // A backend names a folder under --out and a --set key: a plain name, never a path.
    else if (!std::all_of(o.backends[i].begin(), o.backends[i].end(), [](char c) {
               return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                      c == '-';
             }))
      issues.add({"--backends", "", "invalid backend name", "letters, digits, '_' or '-' (a plugin name)",
                  "\"" + o.backends[i] + "\"", "`zmpctl plugins` lists the backends"});
    for (std::size_t j = 0; j < i; ++j)
      if (o.backends[j] == o.backends[i])
        issues.add({"--backends", "", "backend \"" + o.backends[i] + "\" named twice", "each backend once", "", ""});
  }
  if (o.fail_above >= 0.0 && !std::isfinite(o.fail_above))
    issues.add({"--fail-above", "", "not a finite number", "X ≥ 0", std::to_string(o.fail_above), ""});
  if (!(o.band_factor > 0.0) || !std::isfinite(o.band_factor))
    issues.add({"--band-factor", "", "out of range", "k > 0", std::to_string(o.band_factor), "the default is 4"});
  if (!o.reference_map.empty() && o.reference.empty())
    issues.add({"--reference-map", "", "given without --reference", "--reference CSV", "", "add --reference FILE"});
  issues.throw_if_any();

  const PluginRegistry registry;
  std::optional<Scenario> first;
  for (const auto& b : o.backends) {
    try {
      LoadOptions lo;
      lo.set = o.set;
      lo.backend = b;
      Scenario sc = load_scenario(o.config, lo);
      registry.find("backend", b, sc.file, sc.backend.pointer);
      if (!first) first.emplace(std::move(sc));
    } catch (const ConfigError& e) {
      for (const auto& i : e.issues()) issues.add_unique(i);
    }
  }
  issues.throw_if_any();
  if (!o.reference.empty()) {
    compare::Reference r;
    r.file = o.reference;
    try {
      r.table = LogTable::read_csv(o.reference);
    } catch (const std::exception& e) {
      throw ConfigError(ConfigIssue{o.reference, "", std::string("cannot read the reference: ") + e.what(),
                                    "a CSV file with a header row (t, …)", "", "check the path given to --reference"});
    }
    r.columns = compare::map_reference(r.table.names(), o.reference_map, first->robot, o.reference);
    reference.emplace(std::move(r));
  }
  return std::move(*first);
}

std::optional<nlohmann::json> read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

/// Read one run's outputs; @p failure says why there are none.
void collect(const fs::path& dir, const ChildStatus& st, std::optional<LogTable>& log, nlohmann::json& summary,
             std::string& failure) {
  const auto s = read_json(dir / "summary.json");
  if (s && s->is_object() && s->contains("complete") && (*s)["complete"] == false) {
    // Streamed logs of a run that was killed part way: not a result to compare.
    failure = "interrupted run: summary.json says it did not finish (" + st.describe() + "); see " +
              (dir / "run.log").string();
    return;
  }
  if (fs::exists(dir / "log.csv") && s) {
    try {
      log = LogTable::read_csv(dir / "log.csv");
      summary = *s;
      return;
    } catch (const std::exception& e) {
      failure = std::string("unreadable log: ") + e.what() + "; see " + (dir / "run.log").string();
      return;
    }
  }
  failure = "no log.csv/summary.json (" + st.describe() + "); see " + (dir / "run.log").string();
}

void remove_outputs(const fs::path& dir) {
  for (const char* f : {"log.csv", "summary.json", "config.resolved.json", "run.log"}) fs::remove(dir / f);
}

}  // namespace

int cmd_compare(const CompareOptions& o) {
  std::optional<compare::Reference> reference;
  std::optional<Scenario> scenario;
  try {
    scenario.emplace(check_inputs(o, reference));
  } catch (const std::exception& e) {
    return report_setup_error(e);
  }
  const fs::path out =
      o.out.empty() ? fs::path("out") / ("compare-" + fs::path(o.config).stem().string()) : fs::path(o.out);
  fs::path exe;
  if (!prepare_output_dir(out, o.out.empty() ? "output directory" : "--out")) return kExitBadInput;
  for (const auto& b : o.backends)
    if (!prepare_output_dir(out / b, "backend folder")) return kExitBadInput;
  try {
    exe = self_executable();
  } catch (const std::exception& e) {
    std::cerr << "error: cannot find the running executable: " << e.what() << '\n';
    return kExitInternal;
  }

  // Model check: each backend's model as built, from `zmpctl describe` (load + reset, no run).
  std::vector<ChildCommand> describe;
  for (const auto& b : o.backends)
    describe.push_back({run_args(o, "describe", b), out / b / "describe.json", out / b / "describe.log"});
  const auto dst = run_children(exe, describe, o.backends.size());
  std::vector<nlohmann::json> built(o.backends.size());
  int describe_rc = kExitOk;
  for (std::size_t i = 0; i < o.backends.size(); ++i) {
    const auto j = read_json(out / o.backends[i] / "describe.json");
    if (dst[i].exited && dst[i].code == 0 && j) {
      built[i] = *j;
      continue;
    }
    std::cerr << "error: backend \"" << o.backends[i] << "\": `zmpctl describe` failed (" << dst[i].describe() << "); "
              << (out / o.backends[i] / "describe.log").string() << ":\n"
              << read_text(out / o.backends[i] / "describe.log");
    describe_rc = dst[i].exited && dst[i].code == kExitBadInput && describe_rc != kExitFell ? kExitBadInput : kExitFell;
  }
  if (describe_rc != kExitOk) return describe_rc;
  bool models_differ = false;
  std::string model_report;
  for (std::size_t i = 1; i < o.backends.size(); ++i) {
    const auto diffs =
        compare::compare_models(built[0]["backend"]["model"], built[i]["backend"]["model"], kModelTolerance);
    if (diffs.empty()) continue;
    models_differ = true;
    model_report += "\n" + o.backends[0] + " vs " + o.backends[i] + ":\n\n" +
                    compare::model_difference_table(o.backends[0], o.backends[i], diffs);
  }
  if (models_differ) {
    const std::string text =
        "the backends built different models (beyond 1e-9 in SI units); refusing to compare, "
        "because their trajectories would differ for that reason alone\n" +
        model_report;
    std::cerr << "error: " << text
              << "fix the backend that does not build the robot file as written (see `zmpctl describe " << o.config
              << " --backend NAME`)\n";
    try {
      write_text(out / "model_check.md", "# Model check failed\n\n" + text);
    } catch (...) {
    }
    return kExitBadInput;
  }

  // Runs: every backend, and every simulator again at half its physics step.
  std::vector<RunData> runs(o.backends.size());
  std::vector<ChildCommand> commands;
  std::vector<std::pair<std::size_t, bool>> which;  // (backend, half step)
  for (std::size_t i = 0; i < o.backends.size(); ++i) {
    const std::string& b = o.backends[i];
    RunData& r = runs[i];
    r.backend = b;
    r.dir = out / b;
    r.realtime = built[i]["backend"].value("realtime", false);
    remove_outputs(r.dir);
    auto args = run_args(o, "run", b);
    args.insert(args.end(), {"--out", r.dir.string()});
    commands.push_back({args, r.dir / "run.log", r.dir / "run.log"});
    which.emplace_back(i, false);
    const auto& h = built[i]["backend"]["physics_step_s"];
    if (o.no_self_check || r.realtime || !h.is_number() || !(h.get<double>() > 0.0)) {
      remove_outputs(out / (b + "@half"));  // never leave an earlier self-check beside this run
      continue;
    }
    r.half_dir = out / (b + "@half");
    fs::create_directories(r.half_dir);
    remove_outputs(r.half_dir);
    auto half = run_args(o, "run", b);
    half.insert(half.end(), {"--set", "backends." + b + ".physics_step_s=" + format_step(0.5 * h.get<double>()),
                             "--out", r.half_dir.string()});
    commands.push_back({half, r.half_dir / "run.log", r.half_dir / "run.log"});
    which.emplace_back(i, true);
  }
  const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t jobs = o.jobs ? o.jobs : std::min(commands.size(), cores);
  std::cout << "zmpctl compare: " << commands.size() << (commands.size() == 1 ? " run of " : " runs of ") << o.config
            << ", " << jobs << " at a time, into " << out.string() << '\n';
  const auto st = run_children(exe, commands, jobs);

  bool crashed = false, bad_input = false;
  for (std::size_t k = 0; k < commands.size(); ++k) {
    RunData& r = runs[which[k].first];
    const bool half = which[k].second;
    const fs::path dir = half ? r.half_dir : r.dir;
    if (half) collect(dir, st[k], r.half_log, r.half_summary, r.half_failure);
    else collect(dir, st[k], r.log, r.summary, r.failure);
    const std::string& failure = half ? r.half_failure : r.failure;
    std::cout << "  " << dir.filename().string() << ": " << st[k].describe()
              << (st[k].exited && st[k].code == kExitUnmet ? " (ran to its end, but did not meet its success checks)"
                                                           : "")
              << (failure.empty() ? "" : " — " + failure) << '\n';
    if (!failure.empty()) {
      crashed = true;
      if (st[k].exited && st[k].code == kExitBadInput) bad_input = true;
      std::cerr << "error: " << dir.filename().string() << " produced no complete log (" << st[k].describe()
                << "); see " << (dir / "run.log").string() << '\n';
    }
  }

  compare::Options opt;
  opt.band_factor = o.band_factor;
  if (o.fail_above >= 0.0) opt.fail_above = o.fail_above;
  const compare::Comparison c = compare::analyse(runs, reference ? &*reference : nullptr, opt);

  compare::ReportContext ctx;
  ctx.scenario = o.config;
  ctx.overrides = o.set;
  ctx.reference_file = o.reference;
  ctx.jobs = jobs;
  std::vector<std::string> plotted;
  for (const auto& s : c.signals)
    if (s == "cop" || s == "phi" || s.rfind("q.", 0) == 0) plotted.push_back(s);
  ctx.figures = draw_compare_figures(out, runs, reference ? &*reference : nullptr, c, plotted, ctx.figures_note);
  try {
    nlohmann::json comparison = compare::to_json(c, runs, ctx);
    // The hash is the first backend's resolved config (each backend's own is in its folder).
    comparison["provenance"] = provenance(scenario->resolved);
    write_text(out / "comparison.json",
               comparison.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    write_text(out / "report.md", compare::report_markdown(c, runs, ctx));
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kExitFell;
  }
  // report.html: the same page as `zmpctl view OUT` (core/view); a comparison without it still stands.
  std::string html_note;
  if (!view::have_charting()) {
    html_note = "no report.html: this zmpctl was built without uPlot (run scripts/install-deps.sh, re-run cmake)";
  } else {
    try {
      view::write_page(out / "report.html", view::render_html(view::page_data({out}, view::Limits{})), "report.html");
    } catch (const std::exception& e) {
      html_note = std::string("no report.html: ") + e.what();
    }
  }
  std::size_t disagree = 0;
  for (const auto& p : c.pairs) disagree += p.band.agree() ? 0 : 1;
  std::cout << "  " << c.pairs.size() << " signal comparisons, " << disagree << " disagree beyond the band\n"
            << "  report: " << (out / "report.md").string() << ", "
            << (html_note.empty() ? (out / "report.html").string() + ", " : std::string())
            << (out / "comparison.json").string() << '\n';
  if (!html_note.empty()) std::cout << "  " << html_note << '\n';
  if (!ctx.figures_note.empty()) std::cout << "  " << ctx.figures_note << '\n';
  for (const auto& a : c.above)
    std::cerr << "zmpctl compare: --fail-above " << o.fail_above << " exceeded: " << a << '\n';
  if (bad_input) return kExitBadInput;
  if (crashed || !c.above.empty()) return kExitFell;
  return kExitOk;
}

}  // namespace zmpctl::app
