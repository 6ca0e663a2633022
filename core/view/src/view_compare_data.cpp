// A comparison directory for the page (view.hpp): the backends' runs, the verdict table of
// comparison.json, and per pair and signal A − B against time with the tolerance band, computed
// again by the compare library from the logs and the <backend>@half self-checks with the band
// factor comparison.json records (the very numbers compare judged by).
#include <cmath>
#include <cstdio>

#include "view_io.hpp"
#include "zmpctl/compare/compare.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/view/view.hpp"

namespace zmpctl::view {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json num(double v) { return page_number(v, 6); }

std::optional<LogTable> try_log(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  try {
    return LogTable::read_csv(file);
  } catch (const std::exception& e) {
    throw ConfigError(ConfigIssue{file.string(), "", "cannot read the log", "a log.csv of zmpctl run", e.what(),
                                  "run zmpctl compare again"});
  }
}

json optional_json(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return nullptr;
  try {
    return read_json_file(file, "summary.json");
  } catch (const ConfigError&) {
    return nullptr;
  }
}

/// A − B and its band, at most @p max points: per stride the sample farthest outside (or closest
/// to) its band, so that no exit is lost to the decimation.
json difference_curve(const compare::PairResult& p, std::size_t max_points) {
  const std::size_t n = p.t_s.size();
  const std::size_t stride = n > max_points ? (n + max_points - 1) / max_points : 1;
  json t = json::array(), d = json::array(), b = json::array();
  for (std::size_t i = 0; i < n; i += stride) {
    std::size_t best = i;
    double worst = -INFINITY;
    for (std::size_t k = i; k < std::min(n, i + stride); ++k) {
      const double excess = std::abs(p.diff[k]) - p.band_value[k];
      if (std::isfinite(excess) && excess > worst) {
        worst = excess;
        best = k;
      }
    }
    t.push_back(num(p.t_s[best]));
    d.push_back(num(p.diff[best]));
    b.push_back(num(p.band_value[best]));
  }
  return {{"a", p.a},
          {"b", p.b},
          {"signal", p.signal},
          {"unit", compare::signal_unit(p.signal)},
          {"first_exit_t_s", num(p.band.first_exit_t_s)},
          {"t", t},
          {"diff", d},
          {"band", b},
          {"stride", stride}};
}

/// The backend entry @p i of comparison.json: an object whose name is a plain folder name (the
/// backend's run folder inside the comparison), never a path out of it.
std::string backend_name(const fs::path& file, const json& entry, std::size_t i) {
  const std::string at = "/backends/" + std::to_string(i);
  if (!entry.is_object())
    throw ConfigError(ConfigIssue{file.string(), at, "not a backend entry of zmpctl compare",
                                  "an object with a \"name\"", entry.type_name(), "run zmpctl compare again"});
  const std::string name = lenient_field(entry, "name", "").get<std::string>();
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      name.find('\0') != std::string::npos)
    throw ConfigError(ConfigIssue{file.string(), at + "/name", "not a backend name",
                                  "the name of a backend's run folder (e.g. \"ode\"), not a path",
                                  entry.contains("name") ? entry["name"].dump() : std::string("nothing"),
                                  "run zmpctl compare again"});
  return name;
}

}  // namespace

json compare_page_data(const fs::path& dir, const Limits& limits) {
  const fs::path cj = dir / "comparison.json";
  const json c = read_json_file(cj, "the comparison.json that `zmpctl compare` writes");
  if (!c.is_object() || !c.contains("backends") || !c["backends"].is_array() || !c.contains("pairs") ||
      !c["pairs"].is_array())
    throw ConfigError(ConfigIssue{cj.string(), "/backends", "not a comparison of zmpctl compare",
                                  "backends and pairs arrays", "neither", "run zmpctl compare again"});
  compare::Options opt;
  if (const json::json_pointer p("/rules/band_factor"); c.contains(p) && c[p].is_number())
    opt.band_factor = c[p].get<double>();

  json out;
  // comparison.json is read leniently where the page only shows a field (lenient_field).
  // Paths as the page shows them (shown_path): relative to where this runs, never this machine's absolute paths.
  out["scenario"] = shown_path(lenient_field(c, "scenario", "").get<std::string>());
  out["overrides"] = lenient_field(c, "overrides", json::array());
  out["dir"] = shown_path(dir.string());
  out["band_factor"] = opt.band_factor;
  out["runs"] = json::array();
  std::vector<compare::RunData> runs;
  for (std::size_t i = 0; i < c["backends"].size(); ++i) {
    const json& b = c["backends"][i];
    const std::string name = backend_name(cj, b, i);
    compare::RunData r;
    r.backend = name;
    r.dir = dir / name;
    r.realtime = lenient_field(b, "realtime", false).get<bool>();
    r.log = try_log(r.dir / "log.csv");
    if (!r.log) continue;  // a backend that produced no log: only in the verdict table's notes
    r.summary = optional_json(r.dir / "summary.json");
    if (!r.realtime) {
      r.half_dir = dir / (name + "@half");
      r.half_log = try_log(r.half_dir / "log.csv");
      r.half_summary = optional_json(r.half_dir / "summary.json");
    }
    out["runs"].push_back(run_data(r.dir, name, limits));
    runs.push_back(std::move(r));
  }
  if (runs.empty())
    throw ConfigError(ConfigIssue{dir.string(), "", "no backend of this comparison produced a log",
                                  "<backend>/log.csv for a backend of comparison.json", "none",
                                  "see the backends' run.log, fix the cause and run zmpctl compare again"});
  const compare::Comparison cmp = compare::analyse(runs, nullptr, opt);
  json diffs = json::array();
  for (const auto& p : cmp.pairs) diffs.push_back(difference_curve(p, limits.max_diff_points));
  out["differences"] = diffs;
  // The verdict table as compare wrote it (reference pairs included; their curves are not redrawn).
  json verdicts = json::array();
  auto number_field = [](const json& p, const char* key) {  // a number, or null (none)
    return p.contains(key) && p[key].is_number() ? p[key] : json(nullptr);
  };
  for (const auto& p : c["pairs"]) {
    if (!p.is_object()) continue;  // not a verdict: nothing to show
    verdicts.push_back({{"a", lenient_field(p, "a", "")},
                        {"b", lenient_field(p, "b", "")},
                        {"signal", lenient_field(p, "signal", "")},
                        {"unit", lenient_field(p, "unit", "")},
                        {"verdict", lenient_field(p, "verdict", "")},
                        {"nrms", number_field(p, "nrms")},
                        {"max_abs", number_field(p, "max_abs")},
                        {"first_exit_t_s", number_field(p, "first_exit_t_s")},
                        {"samples_outside_band", lenient_field(p, "samples_outside_band", 0)}});
  }
  out["verdicts"] = verdicts;
  out["notes"] = lenient_field(c, "notes", json::array());
  out["triangulation"] = lenient_field(c, "triangulation", json::array());
  return out;
}

}  // namespace zmpctl::view
