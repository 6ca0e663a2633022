// A sweep directory's data for the page (view.hpp): sweep.json (the resolved spec, totals, the
// analytic boundary) and every row of results.csv as the CSV holds it (strings, so that the page
// shows and the tests read back exactly the file's values), with, per row, the page of its kept run.
#include <algorithm>
#include <cctype>
#include <fstream>

#include "view_io.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/view/view.hpp"

namespace zmpctl::view {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// One CSV line → cells (a quoted cell may hold commas and doubled quotes, as zmpctl sweep writes).
std::vector<std::string> csv_cells(const std::string& line) {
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
    } else if (c != '\r') {
      cur += c;
    }
  }
  cells.push_back(cur);
  return cells;
}

/// The page of a kept run (runs/<id>/view.html), written here when missing or older than the run's
/// log; "" if the run was not kept or has no log (a crash before the first row: run.log only).
std::string kept_run_page(const fs::path& dir, const std::string& id, const Limits& limits, json& notes) {
  // Run ids are 12 hex digits; anything but 1-64 of [0-9A-Za-z_-] is not linked.
  const bool safe = !id.empty() && id.size() <= 64 && std::all_of(id.begin(), id.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (!safe) return "";
  const fs::path run = dir / "runs" / id;
  std::error_code ec;
  if (!fs::is_regular_file(run / "log.csv", ec) || !fs::is_regular_file(run / "config.resolved.json", ec)) return "";
  const fs::path page = run / "view.html";
  if (!fs::exists(page, ec) || fs::last_write_time(page, ec) < fs::last_write_time(run / "log.csv", ec)) {
    try {
      write_page(page, render_html(page_data({run}, limits)), "the run's view.html");
    } catch (const std::exception& e) {
      notes.push_back("run " + id + ": no page (" + std::string(e.what()) + ")");
      return "";
    }
  }
  return "runs/" + id + "/view.html";
}

}  // namespace

json sweep_page_data(const fs::path& dir, const Limits& limits) {
  const json sj = read_json_file(dir / "sweep.json", "the sweep.json of zmpctl sweep");
  if (!sj.is_object())
    throw ConfigError(ConfigIssue{(dir / "sweep.json").string(), "", "not the sweep.json of zmpctl sweep", "an object",
                                  sj.type_name(), "give the --out directory of zmpctl sweep"});
  const fs::path csv = dir / "results.csv";
  std::ifstream in(csv);
  if (!in)
    throw ConfigError(ConfigIssue{csv.string(), "", "cannot open the file", "results.csv of zmpctl sweep",
                                  "no such file", "give the --out directory of zmpctl sweep"});
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = csv_cells(line);
  const auto col = [&](const std::string& n) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), n) - header.begin());
  };
  for (const char* need : {"run_id", "index", "backend", "status", "exit_code", "error"})
    if (col(need) == header.size())
      throw ConfigError(ConfigIssue{csv.string(), "", std::string("no column ") + need,
                                    "the header of zmpctl sweep's results.csv", line,
                                    "the file was edited or is not a sweep's results; run the sweep again"});
  json rows = json::array(), pages = json::array(), notes = json::array();
  std::size_t lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    auto cells = csv_cells(line);
    if (cells.size() != header.size()) {
      notes.push_back("results.csv line " + std::to_string(lineno) + ": " + std::to_string(cells.size()) +
                      " cells, not " + std::to_string(header.size()) + ": left out");
      continue;
    }
    pages.push_back(kept_run_page(dir, cells[col("run_id")], limits, notes));
    rows.push_back(cells);
  }
  // sweep.json is read leniently: a field that is missing or of another JSON type than the one
  // zmpctl sweep writes reads as its default (a hand-edited file shows what it has, never throws).
  const json resolved = lenient_field(sj, "resolved", json::object());
  const json spec = lenient_field(sj, "spec", json::object());
  json s;
  // Paths as the page shows them (shown_path): relative to where this runs, never this machine's absolute paths.
  s["spec_file"] = shown_path(lenient_field(sj, "spec_file", "").get<std::string>());
  s["description"] = lenient_field(spec, "description", "");
  s["scenario"] = shown_path(lenient_field(resolved, "scenario", "").get<std::string>());
  s["backends"] = lenient_field(resolved, "backends", json::array());
  s["value_columns"] = lenient_field(resolved, "value_columns", json::array());
  // results.csv's value columns start with the grid axes, in the spec's order (sweep.json's "grid" is
  // an object, whose keys a JSON reader may reorder).
  json grid = json::array();
  const json g = lenient_field(resolved, "grid", json::object());
  for (const auto& k : s["value_columns"])
    if (k.is_string() && g.contains(k.get<std::string>()))
      grid.push_back({{"key", k}, {"values", g[k.get<std::string>()]}});
  s["grid"] = grid;
  s["samples"] = lenient_field(resolved, "samples", 0);
  s["seed"] = lenient_field(resolved, "seed", 0);
  s["random"] = lenient_field(resolved, "random", json::array());
  json metrics = json::array();
  for (const auto& m : lenient_field(spec, "metrics", json::array()))
    if (m.is_object() && m.contains("name") && m["name"].is_string()) metrics.push_back(m["name"]);
  s["spec_metrics"] = metrics;
  s["totals"] = lenient_field(sj, "totals", json::object());
  s["interrupted"] = lenient_field(sj, "interrupted", false);
  s["boundary"] = sj.is_object() && sj.contains("analytic_boundary") && sj["analytic_boundary"].is_object()
                      ? sj["analytic_boundary"]
                      : json();
  s["columns"] = header;
  s["rows"] = rows;
  s["pages"] = pages;
  s["notes"] = notes;
  return s;
}

}  // namespace zmpctl::view
