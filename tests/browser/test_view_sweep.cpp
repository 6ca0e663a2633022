// The sweep page in a real browser (headless Debian chromium): `zmpctl sweep` on balance.json (ODE,
// runs of a few seconds), its report.html and `zmpctl view DIR`, the DOM read back. Every heatmap
// cell against results.csv (the file, parsed here), every cell's place against the axis map the
// heatmap states, the analytic boundary's place against the closed form of docs/model.md 1.3 computed
// here from the robot file (tests/sweep/balance_closed_form.hpp), the kept runs' links against the
// files on disk; a 1-D sweep and a Monte Carlo; hostile text in swept values, an error line and the
// description shown as text. A screenshot of the 2-D page goes to tests/browser/screenshots/.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "../sweep/balance_closed_form.hpp"
#include "browser.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using zmpctl::test::browser::Element;
using zmpctl::test::browser::elements;

std::string zmpctl_bin() {
  const char* b = std::getenv("ZMPCTL_BIN");
  return b ? b : zmpctl::test::binary_path("bin/zmpctl").string();
}
std::string scenario(const std::string& name) {
  return zmpctl::test::source_path("configs/scenarios/" + name).string();
}
std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void run_zmpctl(std::vector<std::string> args) {
  args.insert(args.begin(), zmpctl_bin());
  std::string output;
  const int rc = zmpctl::test::run_argv(args, &output);
  INFO(output);
  REQUIRE(rc == 0);
}

/// `zmpctl sweep` of @p spec (written to DIR/spec.json) into DIR/sweep, run in DIR as a user would
/// (`zmpctl sweep spec.json --out sweep`): the page shows the spec as spec.json.
fs::path sweep(const fs::path& dir, const nlohmann::json& spec, bool keep_runs) {
  std::ofstream(dir / "spec.json") << spec.dump(2);
  std::vector<std::string> args = {zmpctl_bin(), "sweep", "spec.json", "--jobs", "2", "--out", "sweep"};
  if (keep_runs) args.push_back("--keep-runs");
  std::string output;
  const int rc = zmpctl::test::browser::run_in(dir, args, &output);
  INFO(output);
  REQUIRE(rc == 0);
  return dir / "sweep";
}

/// How a page written in @p cwd shows @p file (view_io.hpp shown_path): relative to @p cwd when that
/// climbs at most two directories up, else "…/" and the last two components.
std::string expected_shown(const fs::path& file, const fs::path& cwd) {
  const fs::path rel = fs::relative(fs::canonical(file), fs::canonical(cwd));
  int up = 0;
  for (const auto& part : rel) up += part == ".." ? 1 : 0;
  if (up <= 2) return rel.string();
  return "\u2026/" + file.parent_path().filename().string() + "/" + file.filename().string();
}

/// The significant digits of a number's text (sign, point, exponent and leading zeros not counted).
int significant_digits(const std::string& text) {
  std::string m = text.substr(0, text.find_first_of("eE"));
  std::string digits;
  for (const char c : m)
    if (c >= '0' && c <= '9') digits += c;
  const std::size_t first = digits.find_first_not_of('0');
  return first == std::string::npos ? 1 : static_cast<int>(digits.size() - first);
}

/// A cell of results.csv with a fractional part or an exponent (what the table rounds).
bool is_fractional_number(const std::string& cell) {
  if (cell.empty() || cell.find_first_not_of("+-0123456789.eE") != std::string::npos) return false;
  if (cell.find_first_of(".eE") == std::string::npos) return false;
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size() && std::isfinite(v);
}

/// A CSV line → cells, quoted cells as zmpctl sweep writes them (an independent reader).
std::vector<std::string> csv(const std::string& line) {
  std::vector<std::string> out(1);
  bool q = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (q && c == '"' && i + 1 < line.size() && line[i + 1] == '"') out.back() += '"', ++i;
    else if (c == '"') q = !q;
    else if (c == ',' && !q) out.emplace_back();
    else out.back() += c;
  }
  return out;
}
std::string csv_join(const std::vector<std::string>& cells) {
  std::string s;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    std::string c = cells[i];
    if (c.find_first_of(",\"") != std::string::npos) {
      std::string q = "\"";
      for (char ch : c) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      c = q + "\"";
    }
    s += (i ? "," : "") + c;
  }
  return s;
}
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& n) const {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), n) - header.begin());
  }
};
Csv read_csv(const fs::path& p) {
  std::ifstream in(p);
  Csv c;
  std::string line;
  std::getline(in, line);
  c.header = csv(line);
  while (std::getline(in, line))
    if (!line.empty()) c.rows.push_back(csv(line));
  return c;
}

std::string without_scripts(const std::string& dom) {
  std::string out;
  std::size_t p = 0;
  for (std::size_t s = dom.find("<script", p); s != std::string::npos; s = dom.find("<script", p)) {
    out += dom.substr(p, s - p);
    const std::size_t e = dom.find("</script>", s);
    if (e == std::string::npos) return out;
    p = e + 9;
  }
  return out + dom.substr(p);
}

std::string dom_of(const fs::path& page, const fs::path& log) {
  const std::string dom = without_scripts(zmpctl::test::browser::dump_dom(page, "", log));
  const auto html = elements(dom, "html");
  REQUIRE(html.size() == 1);
  CHECK(html[0].at("data-ready") == "1");
  INFO("errors reported by the page: " << zmpctl::test::browser::element_text(dom, "pre", "zmpctl-errors"));
  CHECK(html[0].at("data-errors") == "0");
  return dom;
}

bool has_class(const Element& e, const std::string& c) {
  if (!e.has("class")) return false;
  std::stringstream ss(e.at("class"));
  std::string w;
  while (ss >> w)
    if (w == c) return true;
  return false;
}

fs::path screenshot_dir() {
  const fs::path d = zmpctl::test::binary_path("tests/browser/screenshots");
  fs::create_directories(d);
  return d;
}

/// The heatmap's linear map of one axis, as its <svg> states it.
double map_axis(const Element& svg, const std::string& axis, double v) {
  const double lo = svg.num("data-" + axis + "-min"), hi = svg.num("data-" + axis + "-max");
  const double p0 = svg.num("data-" + axis + "-px-min"), p1 = svg.num("data-" + axis + "-px-max");
  return hi > lo ? p0 + (v - lo) / (hi - lo) * (p1 - p0) : p0;
}

}  // namespace

TEST_CASE(
    "view sweep: a 2-D sweep's heatmaps equal results.csv cell by cell, the analytic K_p boundary is drawn at "
    "the closed form within a pixel, kept runs are links to their pages") {
  const fs::path dir = zmpctl::test::temp_dir("view-sweep-2d");
  const nlohmann::json spec = {
      {"description", "balance.json, 3 s per run: slope x K_p across the stability boundary of (5)-(7)"},
      {"scenario", scenario("balance.json")},
      {"backends", {"ode"}},
      {"set", {{"run.duration_s", 3.0}, {"phases.balance.laws.ankle.params.allow_unstable", true}}},
      {"grid",
       {{"environment.slope_rad", {-0.4, 0.0, 0.4}}, {"phases.balance.laws.ankle.params.kp", {2.0, 4.0, 6.0, 9.0}}}}};
  const fs::path out = sweep(dir, spec, true);
  REQUIRE(fs::exists(out / "report.html"));
  run_zmpctl({"view", out.string()});
  REQUIRE(fs::exists(out / "view.html"));
  const Csv res = read_csv(out / "results.csv");
  REQUIRE(res.rows.size() == 12);
  const auto plant = zmpctl::test::closed_form::single_link("single_link_l010.json");
  const double kp_star = plant.kp_boundary(30.0, 1.0);

  for (const std::string name : {"report.html", "view.html"}) {
    CAPTURE(name);
    const std::string dom = dom_of(out / name, dir / "chromium.log");
    // Paths as they are from where the page was written, never an absolute path of this machine: the
    // spec as the sweep was given it (spec.json, relative: kept as typed), the scenario's absolute path
    // relative to where the page was written (the sweep ran in DIR; view here). The header only: a
    // run's first error line is shown as results.csv has it.
    const fs::path wrote_in = name == "report.html" ? dir : fs::current_path();
    const std::size_t h0 = dom.find("<header>"), h1 = dom.find("</header>");
    REQUIRE(h1 != std::string::npos);
    const std::string header = dom.substr(h0, h1 - h0);
    CHECK(header.find("<h1>sweep: spec.json</h1>") != std::string::npos);
    CHECK(header.find("Scenario " + expected_shown(scenario("balance.json"), wrote_in) + " on ode;") !=
          std::string::npos);
    for (const fs::path& root : {zmpctl::test::source_path(""), zmpctl::test::binary_path("")})
      CHECK(header.find(fs::weakly_canonical(root).string()) == std::string::npos);
    // The table of runs: a metric to 4 significant digits, a swept value to 6, each within half a unit of
    // its last digit of results.csv's cell, which is the cell's title; integers and text as written.
    std::size_t rounded = 0, cells = 0;
    for (const auto& td : elements(dom, "td")) {
      if (!td.has("data-col") || td.at("data-col") == "error") continue;
      std::size_t row_at = 0;
      for (const auto& tr : elements(dom, "tr"))
        if (tr.offset < td.offset && tr.has("data-run"))
          row_at = static_cast<std::size_t>(std::stoul(tr.at("data-run")));
      REQUIRE(row_at < res.rows.size());
      const std::size_t col = res.col(td.at("data-col"));
      REQUIRE(col < res.header.size());
      const std::string raw = res.rows[row_at][col];
      REQUIRE(res.rows[row_at][res.col("index")] == std::to_string(row_at));
      const std::size_t t0 = dom.find('>', td.offset) + 1;
      const std::string shown = dom.substr(t0, dom.find("</td>", t0) - t0);
      CAPTURE(raw);
      CAPTURE(shown);
      ++cells;
      if (!is_fractional_number(raw)) {
        CHECK(shown == raw);
        continue;
      }
      const bool swept =
          td.at("data-col") == "environment.slope_rad" || td.at("data-col") == "phases.balance.laws.ankle.params.kp";
      const int digits = swept ? 6 : 4;
      CHECK(significant_digits(shown) <= digits);
      const double v = std::stod(raw), unit = std::pow(10.0, std::floor(std::log10(std::abs(v))) - (digits - 1));
      CHECK(std::abs(std::stod(shown) - v) <= 0.5 * unit * (1 + 1e-9));
      if (shown != raw) {
        ++rounded;
        CHECK(td.at("title") == raw);
      }
    }
    CHECK(cells == res.rows.size() * 9);  // index, backend, 2 swept values, status, exit code, 3 metrics
    CHECK(rounded > 0);                   // min_margin_single_m has 16 digits in results.csv
    std::vector<Element> svgs;
    for (const auto& s : elements(dom, "svg"))
      if (has_class(s, "heatmap")) svgs.push_back(s);
    const auto svg_of = [&](std::size_t offset) -> const Element* {
      const Element* o = nullptr;
      for (const auto& s : svgs)
        if (s.offset < offset) o = &s;
      return o;
    };
    // Every cell of every metric's heatmap: its run's values in results.csv, and its place on the axes.
    std::map<std::string, std::size_t> cells_per_metric;
    for (const auto& r : elements(dom, "rect")) {
      if (!has_class(r, "hm-cell")) continue;
      const std::string m = r.at("data-metric");
      ++cells_per_metric[m];
      std::size_t found = 0;
      for (const auto& row : res.rows)
        if (row[res.col("environment.slope_rad")] == r.at("data-x") &&
            row[res.col("phases.balance.laws.ankle.params.kp")] == r.at("data-y") && row[res.col("backend")] == "ode") {
          ++found;
          CAPTURE(m);
          REQUIRE(res.col(m) < res.header.size());
          CHECK(r.at("data-value") == row[res.col(m)]);
          CHECK(r.at("data-status") == row[res.col("status")]);
          CHECK(r.at("data-exit-code") == row[res.col("exit_code")]);
          CHECK(r.at("data-run-id") == row[res.col("run_id")]);
          // Its tooltip: the swept values, status and exit code, and the first error line (as text).
          const std::size_t t0 = dom.find("<title>", r.offset), t1 = dom.find("</title>", t0);
          REQUIRE(t1 != std::string::npos);
          const std::string tip = dom.substr(t0 + 7, t1 - t0 - 7);
          CHECK(tip.find("environment.slope_rad = " + r.at("data-x")) != std::string::npos);
          CHECK(tip.find("phases.balance.laws.ankle.params.kp = " + r.at("data-y")) != std::string::npos);
          CHECK(tip.find("status " + row[res.col("status")] + ", exit code " + row[res.col("exit_code")]) !=
                std::string::npos);
          std::string err;
          for (const char ch : row[res.col("error")])
            err += ch == '<' ? "&lt;" : ch == '>' ? "&gt;" : ch == '&' ? "&amp;" : std::string(1, ch);
          if (!err.empty()) CHECK(tip.find("first error line: " + err) != std::string::npos);
          CHECK(tip.find(r.at("data-kept") == "1" ? "run kept: click to open runs/" : "run not kept") !=
                std::string::npos);
        }
      CHECK(found == 1);
      const Element* svg = svg_of(r.offset);
      REQUIRE(svg != nullptr);
      CHECK(svg->at("data-metric") == m);
      // The cell covers its values' place on the axes (it reaches half way to its neighbours).
      const double px = map_axis(*svg, "x", std::stod(r.at("data-x"))),
                   py = map_axis(*svg, "y", std::stod(r.at("data-y")));
      CHECK(px > r.num("x") + 1.0);
      CHECK(px < r.num("x") + r.num("width") - 1.0);
      CHECK(py > r.num("y") + 1.0);
      CHECK(py < r.num("y") + r.num("height") - 1.0);
    }
    REQUIRE(cells_per_metric.count("fell"));
    for (const auto& [m, n] : cells_per_metric) {
      CAPTURE(m);
      CHECK(n == res.rows.size());
    }
    // The analytic boundary: one point per slope at (slope, K_p*) on every heatmap, on the fell map too.
    std::size_t points_on_fell = 0;
    for (const auto& c : elements(dom, "circle")) {
      if (!has_class(c, "boundary-point")) continue;
      const Element* svg = svg_of(c.offset);
      REQUIRE(svg != nullptr);
      if (svg->at("data-metric") == "fell") ++points_on_fell;
      CHECK(std::abs(c.num("cy") - map_axis(*svg, "y", kp_star)) < 1.0);
      CHECK(std::abs(c.num("cx") - map_axis(*svg, "x", c.num("data-other"))) < 1.0);
      // and the y axis spans the grid's K_p (2 .. 9): the line sits between K_p = 4 and 6.
      CHECK(svg->num("data-y-min") == 2.0);
      CHECK(svg->num("data-y-max") == 9.0);
    }
    CHECK(points_on_fell == 3);
    std::size_t polylines = 0;
    for (const auto& p : elements(dom, "polyline")) polylines += has_class(p, "boundary") ? 1 : 0;
    CHECK(polylines == cells_per_metric.size());
    // Kept runs (--keep-runs): every link opens a run page that exists, one per run in the table.
    std::size_t links = 0;
    std::set<std::string> linked;
    for (const auto& a : elements(dom, "a")) {
      if (!has_class(a, "run-link")) continue;
      ++links;
      const fs::path target = out / a.at("href");
      CAPTURE(a.at("href"));
      CHECK(a.at("href") == "runs/" + a.at("data-run-id") + "/view.html");
      CHECK(fs::is_regular_file(target));
      CHECK(read_file(target).find("\"kind\":\"runs\"") != std::string::npos);
      linked.insert(a.at("data-run-id"));
    }
    CHECK(linked.size() == res.rows.size());
    CHECK(links == res.rows.size() * (cells_per_metric.size() + 1));  // every heatmap cell and every table row
  }
  zmpctl::test::browser::screenshot(out / "report.html", "", screenshot_dir() / "view-sweep.png", 1300, 1300);
  CHECK(fs::file_size(screenshot_dir() / "view-sweep.png") > 10000);
}

TEST_CASE(
    "view sweep: a run not kept is said so, not linked; a 1-D sweep plots each metric per backend; a Monte "
    "Carlo counts its outcomes as results.csv has them") {
  const fs::path dir1 = zmpctl::test::temp_dir("view-sweep-1d");
  const nlohmann::json spec1 = {{"scenario", scenario("balance.json")},
                                {"backends", {"ode"}},
                                {"set", {{"run.duration_s", 0.5}}},
                                {"grid", {{"environment.slope_rad", {0.0, 0.1, 0.2}}}}};
  const fs::path out1 = sweep(dir1, spec1, false);
  const std::string dom1 = dom_of(out1 / "report.html", dir1 / "chromium.log");
  std::size_t charts = 0, links = 0, not_kept = 0;
  for (const auto& d : elements(dom1, "div"))
    if (has_class(d, "sweep-chart")) {
      ++charts;
      CAPTURE(d.at("data-chart"));
      CHECK(zmpctl::test::browser::y_tick_labels(d).size() >= 3);  // web/axes.js: 3 to 7 labelled ticks
    }
  for (const auto& a : elements(dom1, "a")) links += has_class(a, "run-link") ? 1 : 0;
  for (std::size_t p = dom1.find(">not kept<"); p != std::string::npos; p = dom1.find(">not kept<", p + 1)) ++not_kept;
  CHECK(charts >= 2);  // fell and min_margin at least: every metric with a finite value
  CHECK(links == 0);
  CHECK(not_kept == 3);

  const fs::path dir2 = zmpctl::test::temp_dir("view-sweep-mc");
  const nlohmann::json spec2 = {{"scenario", scenario("balance.json")},
                                {"backends", {"ode"}},
                                {"set", {{"run.duration_s", 0.3}}},
                                {"random",
                                 {{"samples", 5},
                                  {"params",
                                   {{"environment.friction", {{"uniform", {0.5, 1.0}}}},
                                    {"robot.links.1.mass_kg", {{"uniform", {0.9, 1.1}}, {"scale", true}}}}}}},
                                {"seed", 3}};
  const fs::path out2 = sweep(dir2, spec2, false);
  const Csv res = read_csv(out2 / "results.csv");
  REQUIRE(res.rows.size() == 5);
  std::size_t stand = 0;
  for (const auto& r : res.rows) stand += r[res.col("status")] == "ok" || r[res.col("status")] == "unmet" ? 1 : 0;
  const std::string dom2 = dom_of(out2 / "report.html", dir2 / "chromium.log");
  bool row_found = false;
  for (const auto& tr : elements(dom2, "tr")) {
    if (!tr.has("data-backend") || tr.at("data-backend") != "ode") continue;
    row_found = true;
    const std::size_t td = dom2.find("<td>", dom2.find("<td>", tr.offset) + 1);  // the second cell: stand
    CHECK(std::stoul(dom2.substr(td + 4)) == stand);
  }
  CHECK(row_found);
  std::size_t scatters = 0;
  for (const auto& d : elements(dom2, "div")) scatters += has_class(d, "sweep-chart") ? 1 : 0;
  CHECK(scatters == 2);  // one per sampled key
}

TEST_CASE("view sweep: hostile swept values, error line and description are shown as text, never run") {
  const fs::path dir = zmpctl::test::temp_dir("view-sweep-hostile");
  const std::string v1 = "</script><script>document.documentElement.dataset.pwned=1</script>";
  const std::string v2 = "\"><img src=x onerror=\"document.documentElement.dataset.pwned=2\">";
  const nlohmann::json spec = {{"scenario", scenario("balance.json")},
                               {"backends", {"ode"}},
                               {"set", {{"run.duration_s", 0.2}}},
                               {"grid", {{"description", {v1, v2}}}}};
  const fs::path out = sweep(dir, spec, false);
  // A first error line and a description as a run's output or an edited spec could hold them.
  const std::string err = "error: <img src=y onerror=\"document.documentElement.dataset.pwned=3\">, <b>bold</b>";
  Csv res = read_csv(out / "results.csv");
  REQUIRE(res.rows.size() == 2);
  res.rows[1][res.col("error")] = err;
  {
    std::ofstream o(out / "results.csv");
    o << csv_join(res.header) << "\n";
    for (const auto& r : res.rows) o << csv_join(r) << "\n";
  }
  nlohmann::json sj = nlohmann::json::parse(read_file(out / "sweep.json"));
  sj["spec"]["description"] = "<script>document.documentElement.dataset.pwned=4</script> & more";
  std::ofstream(out / "sweep.json") << sj.dump(2);
  run_zmpctl({"view", out.string()});
  const std::string dom = dom_of(out / "view.html", dir / "chromium.log");
  CHECK(elements(dom, "html")[0].has("data-pwned") == false);
  CHECK(elements(dom, "img").empty());
  CHECK(dom.find("&lt;/script&gt;&lt;script&gt;document.documentElement.dataset.pwned=1&lt;/script&gt;") !=
        std::string::npos);
  CHECK(dom.find("\"&gt;&lt;img src=x onerror=\"document.documentElement.dataset.pwned=2\"&gt;") != std::string::npos);
  CHECK(dom.find(
            "error: &lt;img src=y onerror=\"document.documentElement.dataset.pwned=3\"&gt;, &lt;b&gt;bold&lt;/b&gt;") !=
        std::string::npos);
  CHECK(dom.find("&lt;script&gt;document.documentElement.dataset.pwned=4&lt;/script&gt; &amp; more") !=
        std::string::npos);
}

TEST_CASE("view sweep: the cross-engine agreement map of two backends says, per grid point, what results.csv says") {
  // ODE and the fake backend (tests/plugins_fake: stands rigidly; abort_after_s > 0 crashes it):
  // points where both stand, and points where the fake run crashed ("failed").
  const fs::path dir = zmpctl::test::temp_dir("view-sweep-agree");
  const nlohmann::json spec = {
      {"scenario", scenario("balance.json")},
      {"backends", {"ode", "fake"}},
      {"set", {{"backends.fake", {{"physics_step_s", 0.0001}}}, {"run.duration_s", 0.1}}},
      {"grid", {{"backends.fake.abort_after_s", {0, 0.05}}, {"phases.balance.laws.ankle.params.kp", {300, 500}}}}};
  std::ofstream(dir / "spec.json") << spec.dump(2);
  const std::string path =
      zmpctl::test::binary_path("tests/fake_plugins").string() + ":" + zmpctl::test::binary_path("lib/zmpctl").string();
  std::string output;
  const int rc =
      zmpctl::test::run_command("ZMPCTL_PLUGIN_PATH='" + path + "' " + zmpctl_bin() + " sweep " +
                                    (dir / "spec.json").string() + " --jobs 2 --out " + (dir / "sweep").string(),
                                &output);
  INFO(output);
  REQUIRE(rc == 1);  // the crashed runs are failures
  const Csv res = read_csv(dir / "sweep" / "results.csv");
  REQUIRE(res.rows.size() == 8);
  const std::size_t cx = res.col("backends.fake.abort_after_s"), cy = res.col("phases.balance.laws.ankle.params.kp");
  std::map<std::pair<std::string, std::string>, std::vector<std::string>> outcomes;
  for (const auto& r : res.rows) {
    const std::string& st = r[res.col("status")];
    outcomes[{r[cx], r[cy]}].push_back(st == "fell" ? "fall" : st == "ok" || st == "unmet" ? "stand" : "failed");
  }
  const std::string dom = dom_of(dir / "sweep" / "report.html", dir / "chromium.log");
  std::set<std::string> seen;
  std::size_t cells = 0;
  for (const auto& r : elements(dom, "rect")) {
    if (!has_class(r, "agreement")) continue;
    ++cells;
    const auto& o = outcomes.at({r.at("data-x"), r.at("data-y")});
    REQUIRE(o.size() == 2);
    const std::string expected = std::count(o.begin(), o.end(), "failed")       ? "failed"
                                 : std::count(o.begin(), o.end(), "stand") == 2 ? "all stand"
                                 : std::count(o.begin(), o.end(), "fall") == 2  ? "all fall"
                                                                                : "one falls";
    CHECK(r.at("data-agreement") == expected);
    seen.insert(expected);
  }
  CHECK(cells == 4);
  CHECK(seen == std::set<std::string>{"all stand", "failed"});
}
