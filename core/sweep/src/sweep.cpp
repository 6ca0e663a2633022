// One sweep: checks, results.csv, sweep.json (sweep/sweep.hpp).
#include "zmpctl/sweep/sweep.hpp"

#include "zmpctl/host/provenance.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "zmpctl/host/plugin_loader.hpp"
#include "zmpctl/host/runner.hpp"
#include "zmpctl/host/scenario.hpp"
#include "zmpctl/sweep/boundary.hpp"
#include "zmpctl/sweep/report.hpp"
#include "zmpctl/version.hpp"

namespace zmpctl::sweep {

namespace fs = std::filesystem;

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c == '\n' || c == '\r' ? ' ' : c;
  }
  return q + "\"";
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  cells.push_back(cur);
  return cells;
}

namespace {

/// The first cell of a CSV line (run ids are never quoted) and the second (the run index).
std::pair<std::string, std::size_t> id_and_index(const std::string& line) {
  const auto a = line.find(',');
  if (a == std::string::npos) return {"", 0};
  const auto b = line.find(',', a + 1);
  std::size_t index = 0;
  try {
    index = std::stoul(line.substr(a + 1, b - a - 1));
  } catch (...) {
  }
  return {line.substr(0, a), index};
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + csv_cell(v[i]);
  return s;
}

bool write_all(int fd, const std::string& s) {
  std::size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = ::write(fd, s.data() + off, s.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    off += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

Sweep::Sweep(const Options& options, fs::path zmpctl) : options_(options) {
  spec_ = load_spec(options.spec, options.set);
  const nlohmann::json doc = scenario_document(spec_.scenario);
  plan_ = expand(spec_, doc);
  ctx_.zmpctl = std::move(zmpctl);
  ctx_.scenario = spec_.scenario;
  ctx_.out = options.out.empty() ? fs::path("out") / ("sweep-" + fs::path(options.spec).stem().string())
                                 : fs::path(options.out);
  ctx_.wall_time_s = spec_.wall_time_s;
  ctx_.keep_runs = options.keep_runs;
  ctx_.log_format = options.log_format;
  ctx_.metrics = spec_.metrics;

  // Every run's scenario is loaded here, before any starts: a key the scenario does not have, a
  // value out of range, is reported now (naming the run's --set), not as N failed runs. Each
  // backend's plugins are built once, for its first run (their parameter schemas).
  IssueList issues;
  std::set<std::string> checked_backends;
  const PluginRegistry registry;
  std::set<std::string> seen;
  for (const RunPoint& r : plan_.runs) {
    LoadOptions lo;
    lo.set = r.set;
    lo.backend = r.backend;
    try {
      Scenario sc = load_scenario(spec_.scenario, lo);
      if (ctx_.joints.empty())
        for (const auto& j : sc.robot.joints()) ctx_.joints.push_back(j.name);
      for (const auto& m : spec_.metrics) {
        const auto names = LogSchema::names(sc.robot);
        if (std::find(names.begin(), names.end(), m.signal) == names.end() && seen.insert("s" + m.pointer).second)
          issues.add({spec_.file, m.pointer + "/signal", "not a column of log.csv",
                      "a log.csv column such as cop, phi, tau.<joint>", "\"" + m.signal + "\"",
                      did_you_mean_hint(m.signal, names)});
        bool phase_ok = m.phase.empty();
        std::vector<std::string> phases;
        for (const auto& p : sc.phases) {
          phases.push_back(p.name);
          phase_ok = phase_ok || p.name == m.phase;
        }
        if (!phase_ok && seen.insert("p" + m.pointer).second)
          issues.add({spec_.file, m.pointer + "/phase", "unknown phase", "a phase of the scenario",
                      "\"" + m.phase + "\"", did_you_mean_hint(m.phase, phases)});
      }
      if (checked_backends.insert(r.backend).second) {
        registry.find("backend", r.backend, sc.file, sc.backend.pointer);
        const Runner runner(std::move(sc), registry);  // configures every plugin; runs nothing
      }
    } catch (const ConfigError& e) {
      for (auto i : e.issues()) {
        const std::string key = i.file + i.pointer + i.message;
        if (!seen.insert(key).second) continue;
        i.message += " (run " + std::to_string(r.index) + ", " + r.id + ", backend " + r.backend + ")";
        issues.add(i);
      }
    } catch (const PluginError& e) {
      if (seen.insert(std::string("plugin:") + e.what()).second)
        issues.add({spec_.file, "/backends", e.what(), "", "", "`zmpctl plugins` lists what is installed"});
    }
    if (issues.issues().size() > 20) break;  // enough to fix first
  }
  issues.throw_if_any();
  // A shard's share: the run indices are deterministic (expand.hpp), so i modulo N splits the
  // same plan the same way on every node.
  for (const auto& r : plan_.runs)
    if (options.shard_count == 0 || r.index % options.shard_count == options.shard_index) todo_.push_back(r.index);
}

void parse_shard(const std::string& text, Options& o) {
  const auto slash = text.find('/');
  std::size_t i = 0, n = 0;
  bool ok = slash != std::string::npos && slash > 0 && slash + 1 < text.size() &&
            text.find_first_not_of("0123456789/") == std::string::npos &&
            text.find('/', slash + 1) == std::string::npos;
  if (ok) {
    try {
      i = std::stoul(text.substr(0, slash));
      n = std::stoul(text.substr(slash + 1));
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!ok || n == 0 || i >= n)
    throw ConfigError(ConfigIssue{"--shard", "", "not a shard of a sweep", "i/N with 0 <= i < N, e.g. 0/4",
                                  "\"" + text + "\"",
                                  "in a Slurm array (--array=0-(N-1)): --shard $SLURM_ARRAY_TASK_ID/N"});
  o.shard_index = i;
  o.shard_count = n;
}

std::vector<std::string> Sweep::header() const {
  std::vector<std::string> h = {"run_id", "index", "backend"};
  h.insert(h.end(), plan_.value_columns.begin(), plan_.value_columns.end());
  h.insert(h.end(), {"status", "exit_code"});
  const auto m = metric_columns(ctx_.joints, ctx_.metrics);
  h.insert(h.end(), m.begin(), m.end());
  h.insert(h.end(), {"error", "wall_time_s", "ticks_per_s"});
  return h;
}

std::string Sweep::row(const RunRecord& r) const {
  const RunPoint& p = plan_.runs.at(r.index);
  std::vector<std::string> c = {r.id, std::to_string(r.index), p.backend};
  for (const auto& v : p.values) c.push_back(format_value(v));
  c.push_back(r.outcome.status());
  c.push_back(std::to_string(r.outcome.exit_code()));
  c.insert(c.end(), r.metrics.begin(), r.metrics.end());
  c.push_back(r.outcome.error);
  c.push_back(format_number(r.outcome.wall_s));
  double ticks = NAN;
  const auto m = metric_columns(ctx_.joints, ctx_.metrics);
  const auto it = std::find(m.begin(), m.end(), "ticks");
  if (it != m.end()) {
    try {
      ticks = std::stod(r.metrics.at(static_cast<std::size_t>(it - m.begin())));
    } catch (...) {
    }
  }
  c.push_back(r.loop_wall_s > 0.0 && std::isfinite(ticks) ? format_number(std::round(ticks / r.loop_wall_s)) : "nan");
  return join(c);
}

void Sweep::open_outputs() {
  std::error_code ec;
  fs::create_directories(ctx_.out / "runs", ec);
  if (ec || ::access(ctx_.out.c_str(), W_OK | X_OK) != 0)
    throw ConfigError(ConfigIssue{ctx_.out.string(), "",
                                  "cannot use the output directory" + (ec ? " (" + ec.message() + ")" : std::string()),
                                  "a writable directory", "", "give another --out"});
  const fs::path csv = ctx_.out / "results.csv";
  const std::string head = join(header());
  if (fs::exists(csv)) {
    if (!options_.resume)
      throw ConfigError(ConfigIssue{csv.string(), "", "results of an earlier sweep are here",
                                    "a new output directory, or --resume", "",
                                    "pass --resume to go on with it (runs done are skipped), or give another --out"});
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    if (line != head)
      throw ConfigError(ConfigIssue{csv.string(), "", "results.csv has other columns than this sweep", head, line,
                                    "it belongs to another spec: give another --out"});
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // A row cut short by a killed master (no line end) is not a result: dropped, rerun.
    std::stringstream ss(all);
    std::string kept;
    const auto h = header();
    const std::size_t status_col = static_cast<std::size_t>(std::find(h.begin(), h.end(), "status") - h.begin());
    while (std::getline(ss, line)) {
      if (ss.eof() && !all.empty() && all.back() != '\n') break;
      if (line.empty()) continue;
      // A run that could not even be started (no executable, no folder) is tried again.
      const auto cells = split_csv(line);
      if (status_col < cells.size() && cells[status_col] == "not_started") continue;
      done_ids_.insert(id_and_index(line).first);
      kept += line + "\n";
    }
    std::ofstream(csv) << head << "\n" << kept;
    std::vector<std::size_t> left;
    for (std::size_t i : todo_)
      if (done_ids_.count(plan_.runs[i].id)) ++skipped_;
      else left.push_back(i);
    todo_.swap(left);
  } else {
    std::ofstream(csv) << head << "\n";
  }
  fd_ = ::open(csv.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0)
    throw ConfigError(ConfigIssue{csv.string(), "", std::string("cannot write: ") + std::strerror(errno), "", "", ""});
  tty_ = ::isatty(STDOUT_FILENO) != 0;
  start_ = std::chrono::steady_clock::now();
}

void Sweep::record(const RunRecord& r) {
  if (!write_all(fd_, row(r) + "\n"))
    std::cerr << "error: cannot append to " << (ctx_.out / "results.csv").string() << '\n';
  ++done_now_;
  if (r.outcome.failed()) ++failed_now_;
  records_.push_back(r);
  progress(false);
}

void Sweep::progress(bool final) {
  const auto now = std::chrono::steady_clock::now();
  const double el = std::chrono::duration<double>(now - start_).count();
  const std::size_t total = todo_.size();
  const double rate = el > 0 ? static_cast<double>(done_now_) / el : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total - done_now_) / rate : 0.0;
  char line[200];
  std::snprintf(line, sizeof line, "%zu/%zu runs, %zu failed, %.2f runs/s, ETA %.0f s", done_now_, total, failed_now_,
                rate, eta);
  if (tty_) {
    const int width = 30;
    const int fill = total ? static_cast<int>(width * done_now_ / total) : width;
    std::cout << "\r[" << std::string(static_cast<std::size_t>(fill), '#')
              << std::string(static_cast<std::size_t>(width - fill), '.') << "] " << line << "   "
              << (final ? "\n" : "") << std::flush;
  } else if (final || done_now_ == total || std::chrono::duration<double>(now - last_progress_).count() >= 10.0) {
    std::cout << "sweep: " << line << '\n' << std::flush;
    last_progress_ = now;
  }
}

int Sweep::finish(bool interrupted, const std::string& workers) {
  if (tty_) progress(true);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  // results.csv in run order, whatever order the runs finished in (written aside, then renamed).
  const fs::path csv = ctx_.out / "results.csv";
  std::vector<std::pair<std::size_t, std::string>> rows;
  {
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line))
      if (!line.empty()) rows.emplace_back(id_and_index(line).second, line);
  }
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  {
    std::ofstream o(csv.string() + ".tmp");
    o << join(header()) << "\n";
    for (const auto& r : rows) o << r.second << "\n";
  }
  fs::rename(csv.string() + ".tmp", csv);

  std::map<std::string, std::size_t> by_status;
  nlohmann::json failures = nlohmann::json::array();
  for (const auto& r : records_) {
    ++by_status[r.outcome.status()];
    if (r.outcome.failed())
      failures.push_back({{"run_id", r.id},
                          {"index", r.index},
                          {"backend", plan_.runs[r.index].backend},
                          {"status", r.outcome.status()},
                          {"exit_code", r.outcome.exit_code()},
                          {"error", r.outcome.error},
                          {"dir", (ctx_.out / "runs" / r.id).string()}});
  }
  nlohmann::json grid = nlohmann::json::object();
  for (const auto& a : spec_.grid) grid[a.key] = a.values;
  nlohmann::json random = nlohmann::json::array();
  for (const auto& p : spec_.random) {
    const char* kinds[] = {"uniform", "normal", "log_uniform"};
    random.push_back({{"key", p.key},
                      {"distribution", kinds[static_cast<int>(p.dist.kind)]},
                      {"a", p.dist.a},
                      {"b", p.dist.b},
                      {"scale", p.scale},
                      {"offset", p.offset},
                      {"mean", p.dist.mean()},
                      {"variance", p.dist.variance()}});
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  nlohmann::json j;
  j["spec_file"] = spec_.file;
  j["spec"] = spec_.given;
  j["resolved"] = {{"scenario", spec_.scenario},
                   {"backends", spec_.backends},
                   {"set", spec_.set},
                   {"grid", grid},
                   {"samples", spec_.samples},
                   {"random", random},
                   {"seed", spec_.seed},
                   {"limits", {{"wall_time_s", spec_.wall_time_s}}},
                   {"value_columns", plan_.value_columns}};
  j["zmpctl_version"] = kSdkVersion;
  j["provenance"] = provenance(j["resolved"]);
  j["executor"] = {{"kind", options_.executor}, {"workers", workers}};
  j["totals"] = {{"runs", plan_.runs.size()}, {"done_before", skipped_},   {"done_now", done_now_},
                 {"failed_now", failed_now_}, {"in_results", rows.size()}, {"by_status", by_status},
                 {"wall_time_s", wall}};
  j["interrupted"] = interrupted;
  j["failures"] = failures;
  if (options_.shard_count != 0)  // what sweep-merge checks and needs to load the same spec again
    j["shard"] = {{"index", options_.shard_index},
                  {"count", options_.shard_count},
                  {"spec", options_.spec},
                  {"spec_absolute", fs::absolute(options_.spec).string()},
                  {"set", options_.set}};
  j["analytic_boundary"] = analytic_boundary(spec_, plan_, csv);  // null unless a grid axis is a cop_balance gain
  {
    std::ofstream o(ctx_.out / "sweep.json");
    o << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  }
  std::string note;
  try {
    note = write_report(*this);
  } catch (const std::exception& e) {
    note = std::string("no report: ") + e.what();
  }
  std::cout << "zmpctl sweep: " << done_now_ << " runs done now (" << skipped_ << " done before), " << failed_now_
            << " failed, " << rows.size() << " of " << plan_.runs.size() << " in " << csv.string()
            << (interrupted ? " (interrupted)" : "") << "\n";
  for (const auto& f : failures)
    std::cout << "  failed: run " << f["index"].get<std::size_t>() << " (" << f["run_id"].get<std::string>() << ", "
              << f["backend"].get<std::string>() << "): " << f["status"].get<std::string>() << ", exit "
              << f["exit_code"].get<int>()
              << (f["error"].get<std::string>().empty() ? "" : ": " + f["error"].get<std::string>()) << "; see "
              << f["dir"].get<std::string>() << "/run.log\n";
  if (!note.empty()) std::cout << "  " << note << "\n";
  if (interrupted) return kExitStopped;
  return failed_now_ ? kExitFell : kExitOk;
}

}  // namespace zmpctl::sweep
