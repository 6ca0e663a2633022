// `zmpctl sweep-merge`: the shards of one sweep into one results.csv, sweep.json, report.md
// (sweep/sweep.hpp). Each shard (`zmpctl sweep --shard i/N`) ran the runs whose index is i mod N
// and wrote its own results.csv and a sweep.json that says which shard it is; the merge checks
// that the shards are exactly 0..N-1 of the same spec, that every run of the plan is there once,
// and then writes the outputs with the same code as an unsharded sweep (Sweep::finish).
#include <algorithm>
#include <fstream>
#include <map>
#include <set>

#include "zmpctl/error.hpp"
#include "zmpctl/sweep/sweep.hpp"

namespace zmpctl::sweep {

namespace fs = std::filesystem;

namespace {

// A results.csv row's outcome again, from its status and exit_code cells (RunOutcome::status()
// read backwards), so that sweep.json's by_status and failures are what the runs gave.
RunOutcome outcome_of(const std::string& status, int exit_code) {
  RunOutcome o;
  o.started = status != "not_started";
  o.timed_out = status == "timeout";
  o.exited = o.started && !o.timed_out && status != "crashed";
  if (o.exited) o.code = exit_code;
  else if (exit_code > 128) o.signal = exit_code - 128;
  return o;
}

struct Shard {
  std::string dir;
  nlohmann::json sweep;
  std::size_t index = 0, count = 0;
};

}  // namespace

int merge_shards(const std::vector<std::string>& dirs, const std::string& out, fs::path zmpctl) {
  IssueList issues;
  std::vector<Shard> shards;
  for (const auto& d : dirs) {
    const fs::path sj = fs::path(d) / "sweep.json";
    Shard s;
    s.dir = d;
    try {
      std::ifstream in(sj);
      if (!in) throw std::runtime_error("cannot read");
      s.sweep = nlohmann::json::parse(in);
    } catch (const std::exception&) {
      issues.add({sj.string(), "", "not the output of a sweep shard (no readable sweep.json)",
                  "the --out folder of `zmpctl sweep SPEC --shard i/N`", "", "did that shard finish?"});
      continue;
    }
    if (!s.sweep.contains("shard") || !s.sweep["shard"].is_object()) {
      issues.add({sj.string(), "/shard", "not a shard: this sweep ran every run", "a sweep run with --shard i/N",
                  "no /shard", "merge only the folders of `zmpctl sweep --shard i/N`"});
      continue;
    }
    s.index = s.sweep["shard"].value("index", std::size_t{0});
    s.count = s.sweep["shard"].value("count", std::size_t{0});
    shards.push_back(std::move(s));
  }
  issues.throw_if_any();
  if (shards.empty())
    throw ConfigError(
        ConfigIssue{"sweep-merge", "", "no shards given", "DIR... of `zmpctl sweep --shard i/N`", "", ""});

  // One spec, one N: a shard of another sweep (another spec, other --set, another N) is foreign.
  const Shard& first = shards.front();
  const std::string first_spec = first.sweep.value("spec", nlohmann::json()).dump();
  const std::string first_resolved = first.sweep.value("resolved", nlohmann::json()).dump();
  for (std::size_t k = 1; k < shards.size(); ++k) {
    const Shard& s = shards[k];
    const fs::path sj = fs::path(s.dir) / "sweep.json";
    if (s.sweep.value("spec", nlohmann::json()).dump() != first_spec ||
        s.sweep.value("resolved", nlohmann::json()).dump() != first_resolved ||
        s.sweep["shard"].value("set", nlohmann::json()) != first.sweep["shard"].value("set", nlohmann::json()))
      issues.add({sj.string(), "/spec", "a shard of another sweep (its spec or --set differ from " + first.dir + "'s)",
                  "shards of one spec: " + first.sweep.value("spec_file", std::string()),
                  s.sweep.value("spec_file", std::string()), "leave it out, or merge it with its own sweep's shards"});
    else if (s.count != first.count)
      issues.add({sj.string(), "/shard/count", "a shard of a sweep split another way",
                  std::to_string(first.count) + " shards, as " + first.dir, std::to_string(s.count), ""});
  }
  issues.throw_if_any();
  std::map<std::size_t, std::string> by_index;
  for (const Shard& s : shards) {
    const auto [it, fresh] = by_index.emplace(s.index, s.dir);
    if (!fresh)
      issues.add({(fs::path(s.dir) / "sweep.json").string(), "/shard/index", "a duplicated shard", "each shard once",
                  std::to_string(s.index) + "/" + std::to_string(s.count) + " twice: " + it->second + " and " + s.dir,
                  "give each shard's folder once"});
  }
  for (std::size_t i = 0; i < first.count; ++i)
    if (!by_index.count(i))
      issues.add({"sweep-merge", "", "a missing shard",
                  std::to_string(first.count) + " shards (0.." + std::to_string(first.count - 1) + ")",
                  "no shard " + std::to_string(i) + "/" + std::to_string(first.count),
                  "run `zmpctl sweep SPEC --shard " + std::to_string(i) + "/" + std::to_string(first.count) +
                      "` and merge its folder too"});
  issues.throw_if_any();

  // The same sweep, loaded and checked as the shards loaded it, writing into OUT.
  Options o;
  const auto& sh = first.sweep["shard"];
  o.spec = sh.value("spec", std::string());
  if (!fs::exists(o.spec)) o.spec = sh.value("spec_absolute", o.spec);
  o.set = sh.value("set", std::vector<std::string>{});
  o.out = out;
  o.executor = "shards";
  Sweep sweep(o, std::move(zmpctl));
  const auto head = sweep.header();
  std::string joined;
  for (std::size_t c = 0; c < head.size(); ++c) joined += (c ? "," : "") + csv_cell(head[c]);

  // Every row of every shard, each run of the plan exactly once, from the shard that owns it.
  std::vector<std::string> rows;
  std::vector<std::string> seen(sweep.plan().runs.size());
  const auto status_col = static_cast<std::size_t>(std::find(head.begin(), head.end(), "status") - head.begin());
  const auto code_col = static_cast<std::size_t>(std::find(head.begin(), head.end(), "exit_code") - head.begin());
  for (const Shard& s : shards) {
    const fs::path csv = fs::path(s.dir) / "results.csv";
    std::ifstream in(csv);
    std::string line;
    if (!std::getline(in, line) || line != joined) {
      issues.add({csv.string(), "", "results.csv has other columns than this sweep", joined, line,
                  "it belongs to another spec"});
      continue;
    }
    std::size_t mine = 0;
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      const auto cells = split_csv(line);
      std::size_t index = 0;
      try {
        index = std::stoul(cells.at(1));
      } catch (const std::exception&) {
        index = sweep.plan().runs.size();
      }
      if (index >= sweep.plan().runs.size() || sweep.plan().runs[index].id != cells.at(0) ||
          index % first.count != s.index) {
        issues.add({csv.string(), "", "a row that is not this shard's run",
                    "runs with index " + std::to_string(s.index) + " mod " + std::to_string(first.count),
                    cells.at(0) + " (index " + (cells.size() > 1 ? cells[1] : "?") + ")", ""});
        continue;
      }
      if (!seen[index].empty()) continue;  // a run listed twice in one file: the first row counts
      seen[index] = s.dir;
      ++mine;
      rows.push_back(line);
      RunRecord r;
      r.index = index;
      r.id = cells[0];
      int code = -1;
      try {
        code = std::stoi(cells.at(code_col));
      } catch (const std::exception&) {
      }
      r.outcome = outcome_of(status_col < cells.size() ? cells[status_col] : "", code);
      sweep.records_.push_back(r);
      if (r.outcome.failed()) ++sweep.failed_now_;
    }
    std::size_t owed = 0;
    for (const auto& run : sweep.plan().runs) owed += run.index % first.count == s.index;
    if (mine != owed)
      issues.add({csv.string(), "", "an unfinished shard", std::to_string(owed) + " runs",
                  std::to_string(mine) + " runs",
                  "finish it with `zmpctl sweep SPEC --shard " + std::to_string(s.index) + "/" +
                      std::to_string(first.count) + " --resume --out " + s.dir + "`"});
  }
  issues.throw_if_any();

  std::error_code ec;
  fs::create_directories(sweep.out() / "runs", ec);
  if (ec)
    throw ConfigError(ConfigIssue{sweep.out().string(), "", "cannot use the output directory (" + ec.message() + ")",
                                  "a writable directory", "", "give another --out"});
  if (fs::exists(sweep.out() / "results.csv"))
    throw ConfigError(ConfigIssue{(sweep.out() / "results.csv").string(), "", "results of an earlier sweep are here",
                                  "a new output directory", "", "give another --out"});
  {
    std::ofstream csv(sweep.out() / "results.csv");
    csv << joined << "\n";
    for (const auto& r : rows) csv << r << "\n";
  }
  sweep.done_now_ = rows.size();
  return sweep.finish(false, std::to_string(first.count) + " shards");
}

}  // namespace zmpctl::sweep
