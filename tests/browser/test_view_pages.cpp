// The viewer's pages in a real browser (headless Debian chromium): `zmpctl view` on the outputs
// of real `zmpctl run` and `zmpctl compare` runs (short scenarios), the page loaded at #t=T, and
// the DOM it built read back. The drawn robot is checked against the project's C++ kinematics
// (zmpctl::forward_kinematics) applied to the log's q.* at the shown sample and the robot of
// config.resolved.json — not against the page's own JavaScript. Screenshots of a run page and a
// compare page are written to the build tree (tests/browser/screenshots/). Every time plot's y axis
// is checked for readable ticks against the data of log.csv, and the paths a page shows against
// where zmpctl ran (never an absolute path of this machine).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "browser.hpp"
#include "test_support.hpp"
#include "zmpctl/host/log_table.hpp"
#include "zmpctl/kinematics.hpp"
#include "zmpctl/model.hpp"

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

/// `zmpctl ARGS...` without a shell; fails the test unless it exits 0 (or 4 for a run: a short
/// run reaches its end without meeting the scenario's success checks, which need the whole run).
void run_zmpctl(std::vector<std::string> args) {
  const bool run = args.front() == "run";
  args.insert(args.begin(), zmpctl_bin());
  std::string output;
  const int rc = zmpctl::test::run_argv(args, &output);
  INFO(output);
  REQUIRE((rc == 0 || (run && rc == 4)));
}

fs::path screenshot_dir() {
  const fs::path d = zmpctl::test::binary_path("tests/browser/screenshots");
  fs::create_directories(d);
  return d;
}

/// The page finished (data-ready="1") and reported no error (no window.onerror, no console.error).
void check_ready_without_errors(const std::string& dom) {
  const auto html = elements(dom, "html");
  REQUIRE(html.size() == 1);
  CHECK(html[0].at("data-ready") == "1");
  INFO("errors reported by the page: " << zmpctl::test::browser::element_text(dom, "pre", "zmpctl-errors"));
  CHECK(html[0].at("data-errors") == "0");
}

struct RobotGroup {
  Element g;
  std::vector<Element> joints, cells, cops, coms;
};

/// The document without the text of its scripts (the page's own code, uPlot, the data), so that
/// only elements are searched.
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

/// The <g class="robot"> groups of the scene, each with the joint and cell circles inside it.
std::vector<RobotGroup> robot_groups(const std::string& dom_with_scripts) {
  const std::string dom = without_scripts(dom_with_scripts);
  std::vector<RobotGroup> out;
  for (const auto& g : elements(dom, "g"))
    if (g.has("class") && g.at("class") == "robot") out.push_back({g, {}, {}, {}, {}});
  auto owner = [&](std::size_t offset) -> RobotGroup* {
    RobotGroup* o = nullptr;
    for (auto& r : out)
      if (r.g.offset < offset) o = &r;
    return o;
  };
  for (const auto& c : elements(dom, "circle")) {
    RobotGroup* r = owner(c.offset);
    if (!r || !c.has("class")) continue;
    if (c.at("class") == "joint") r->joints.push_back(c);
    if (c.at("class") == "cell") r->cells.push_back(c);
    if (c.at("class") == "com") r->coms.push_back(c);
  }
  for (const auto& p : elements(dom, "polygon")) {
    RobotGroup* r = owner(p.offset);
    if (r && p.has("class") && p.at("class") == "cop") r->cops.push_back(p);
  }
  return out;
}

/// Where the page must have drawn run @p dir at the shown sample, computed here from log.csv and
/// config.resolved.json with the C++ kinematics, and compared with the DOM: the shown sample is
/// the last one at or before @p t_requested (at most one embedded stride before it); every joint
/// and load cell within 1e-6 m in the ground frame and within one pixel on the screen, by the
/// transform the group states (scale, origin, rotation by the slope); the CoP marker's tip at the
/// log's cop on the ground.
void check_robot(const RobotGroup& rg, const fs::path& dir, double t_requested) {
  const nlohmann::json resolved = nlohmann::json::parse(read_file(dir / "config.resolved.json"));
  const zmpctl::RobotModel robot =
      zmpctl::RobotModel::from_json(resolved["robot"], (dir / "config.resolved.json").string(), "/robot");
  const zmpctl::LogTable log = zmpctl::LogTable::read_csv(dir / "log.csv");
  const auto& t = log.values("t");
  const double shown = rg.g.num("data-t");
  std::size_t row = log.rows();
  for (std::size_t i = 0; i < log.rows(); ++i)
    if (std::abs(t[i] - shown) < 1e-9) row = i;
  INFO("run " << dir.string() << ", shown t = " << shown << ", requested " << t_requested);
  REQUIRE(row < log.rows());
  const double log_dt = t[1] - t[0];
  CHECK(shown <= t_requested + 1e-9);
  CHECK(t_requested - shown < 2.0 * log_dt + 1e-9);  // not decimated here: the page shows the log's own row

  // The link at its reference pose: the stance foot in single support, else the initial base link.
  const std::string support = log.text("support")[row];
  std::size_t base = robot.root_link();
  if (resolved.contains("initial") && resolved["initial"].contains("base_link"))
    base = robot.link_index(resolved["initial"]["base_link"].get<std::string>());
  for (const auto& f : robot.feet())
    if ((f.side == zmpctl::Side::left && support == "left") || (f.side == zmpctl::Side::right && support == "right"))
      base = f.link;
  CHECK(rg.g.at("data-base") == robot.links()[base].name);
  std::vector<double> theta;
  for (const auto& j : robot.joints()) theta.push_back(log.values("q." + j.name)[row]);
  zmpctl::LinkPoses poses{};
  zmpctl::forward_kinematics(robot, base, zmpctl::Pose2{}, theta, poses);

  const double s = rg.g.num("data-scale"), ox = rg.g.num("data-ox"), oy = rg.g.num("data-oy"),
               rot = rg.g.num("data-rot");
  double slope = 0.0;
  if (resolved.contains("environment") && resolved["environment"].contains("slope_rad"))
    slope = resolved["environment"]["slope_rad"].get<double>();
  CHECK(rot == doctest::Approx(slope).epsilon(1e-12));
  CHECK(s > 100.0);  // a robot of some 0.3 m is drawn at least 30 px tall
  auto check_point = [&](const Element& e, zmpctl::Vec2 w) {
    INFO(e.tag << " " << (e.has("data-joint") ? e.at("data-joint") : e.at("data-cell")));
    CHECK(std::abs(e.num("data-wx") - w.x) < 1e-6);
    CHECK(std::abs(e.num("data-wy") - w.y) < 1e-6);
    const double px = ox + s * (std::cos(rot) * w.x - std::sin(rot) * w.y);
    const double py = oy - s * (std::sin(rot) * w.x + std::cos(rot) * w.y);
    CHECK(std::abs(e.num("cx") - px) < 1.0);
    CHECK(std::abs(e.num("cy") - py) < 1.0);
  };
  REQUIRE(rg.joints.size() == robot.joints().size());
  for (std::size_t j = 0; j < robot.joints().size(); ++j) {
    CHECK(rg.joints[j].at("data-joint") == robot.joints()[j].name);
    const auto& jt = robot.joints()[j];
    check_point(rg.joints[j], poses[jt.child].apply(jt.anchor_m));
  }
  REQUIRE(rg.cells.size() == robot.load_cells().size());
  for (std::size_t c = 0; c < robot.load_cells().size(); ++c) {
    const auto& cell = robot.load_cells()[c];
    check_point(rg.cells[c], poses[cell.link].apply(cell.position_m));
  }
  // The centre of mass (the single-link robot's rod ends there): zmpctl::center_of_mass.
  const zmpctl::Vec2 com = zmpctl::center_of_mass(robot, poses);
  REQUIRE(rg.coms.size() == 1);
  CHECK(std::abs(rg.coms[0].num("data-wx") - com.x) < 1e-6);
  CHECK(std::abs(rg.coms[0].num("data-wy") - com.y) < 1e-6);
  CHECK(std::abs(rg.coms[0].num("cx") - (ox + s * (std::cos(rot) * com.x - std::sin(rot) * com.y))) < 1.0);
  CHECK(std::abs(rg.coms[0].num("cy") - (oy - s * (std::sin(rot) * com.x + std::cos(rot) * com.y))) < 1.0);
  // The CoP marker's tip: x = (midpoint of the ankles) + cop on the ground line (docs/conventions.md).
  const double cop = log.values("cop")[row];
  if (std::isfinite(cop)) {
    REQUIRE(rg.cops.size() == 1);
    double mid = 0.0;
    for (const auto& f : robot.feet())
      mid += robot.joints()[f.ankle_joint].anchor_m.x / static_cast<double>(robot.feet().size());
    const std::string pts = rg.cops[0].at("points");
    const double tip_x = std::strtod(pts.c_str(), nullptr);
    const double tip_y = std::strtod(pts.substr(pts.find(',') + 1).c_str(), nullptr);
    CHECK(std::abs(tip_x - (ox + s * std::cos(rot) * (mid + cop))) < 1.0);
    CHECK(std::abs(tip_y - (oy - s * std::sin(rot) * (mid + cop))) < 1.0);
  }
}

/// The text of the first <@p tag> element (entities decoded as the DOM serialises them: only &lt; &gt; &amp;).
std::string first_text(const std::string& dom, const std::string& tag) {
  const auto all = elements(dom, tag);
  REQUIRE(!all.empty());
  const std::size_t start = dom.find('>', all[0].offset) + 1;
  std::string t = dom.substr(start, dom.find("</" + tag + ">", start) - start);
  for (const auto& [ent, ch] : {std::pair<std::string, std::string>{"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}})
    for (std::size_t p = t.find(ent); p != std::string::npos; p = t.find(ent, p + 1)) t.replace(p, ent.size(), ch);
  return t;
}

/// The page data a page embeds (its <script type="application/json" id="zmpctl-data">).
nlohmann::json page_data_of(const fs::path& page) {
  const std::string html = read_file(page);
  const std::string open = "<script type=\"application/json\" id=\"zmpctl-data\">";
  const std::size_t a = html.find(open);
  REQUIRE(a != std::string::npos);
  const std::size_t b = html.find("</script>", a);
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

/// No absolute path of this machine (the source tree, the build tree) is shown by the page.
void check_no_absolute_paths(const std::string& dom_without_scripts) {
  for (const fs::path& root : {zmpctl::test::source_path(""), zmpctl::test::binary_path("")}) {
    const std::string r = fs::weakly_canonical(root).string();
    INFO("absolute path shown: " << r);
    CHECK(dom_without_scripts.find(r) == std::string::npos);
    CHECK(dom_without_scripts.find(root.lexically_normal().string()) == std::string::npos);
  }
}

/// How a page run in @p cwd shows @p file (view_io.hpp shown_path): relative to @p cwd when that
/// climbs at most two directories up, else "…/" and the last two components. Here by
/// std::filesystem::relative on canonical paths.
std::string expected_shown(const fs::path& file, const fs::path& cwd) {
  const fs::path rel = fs::relative(fs::canonical(file), fs::canonical(cwd));
  int up = 0;
  for (const auto& part : rel) up += part == ".." ? 1 : 0;
  if (up <= 2) return rel.string();
  return "\u2026/" + file.parent_path().filename().string() + "/" + file.filename().string();
}

/// Every time plot of a run or compare page has a readable y axis (web/axes.js): the label names
/// the unit; at least 3 labelled ticks, numbers, equally spaced, inside the axis' range; the range
/// holds the data of log.csv (every run's columns of that plot, read here from the files); one
/// tick step is at most half of the data's range, so a value can be read off against the ticks.
/// uPlot's own ticks on the 150 px plots before this gave 1 or 2 labels ("0", "0.05").
void check_y_axes(const std::string& dom, const std::vector<fs::path>& dirs) {
  struct Panel {
    std::string title, unit;
    std::vector<std::string> columns;  // a name ending in '.' is a prefix (tau., f.)
  };
  const std::vector<Panel> panels = {{"CoP and its reference", "(m)", {"cop", "cop_ref"}},
                                     {"sway angle \xCF\x86", "(rad)", {"phi"}},
                                     {"CoM x", "(m)", {"com_x"}},
                                     {"joint torques \xCF\x84", "(N\xC2\xB7m)", {"tau."}},
                                     {"load-cell forces f", "(N)", {"f."}}};
  std::vector<zmpctl::LogTable> logs;
  for (const auto& d : dirs) logs.push_back(zmpctl::LogTable::read_csv(d / "log.csv"));
  for (const auto& panel : panels) {
    CAPTURE(panel.title);
    const Element* chart = nullptr;
    const auto divs = elements(dom, "div");
    for (const auto& d : divs)
      if (d.has("data-chart") && d.at("data-chart") == panel.title) chart = &d;
    REQUIRE(chart != nullptr);
    CHECK(chart->at("data-y-label").find(panel.unit) != std::string::npos);
    const std::vector<std::string> labels = zmpctl::test::browser::y_tick_labels(*chart);
    CAPTURE(chart->at("data-y-ticks"));
    REQUIRE(labels.size() >= 3);
    std::vector<double> ticks;
    for (const auto& l : labels) {
      char* end = nullptr;
      ticks.push_back(std::strtod(l.c_str(), &end));
      CHECK(end == l.c_str() + l.size());  // a number, nothing else
    }
    const double y_min = chart->num("data-y-min"), y_max = chart->num("data-y-max");
    const double step = ticks[1] - ticks[0];
    CHECK(step > 0.0);
    for (std::size_t i = 0; i < ticks.size(); ++i) {
      CHECK(ticks[i] >= y_min);
      CHECK(ticks[i] <= y_max);
      if (i > 0) CHECK(std::abs((ticks[i] - ticks[i - 1]) - step) <= 1e-9 * step);
    }
    double d_min = INFINITY, d_max = -INFINITY;
    for (const auto& log : logs)
      for (const auto& name : log.names()) {
        bool in = false;
        for (const auto& c : panel.columns) in = in || (c.back() == '.' ? name.rfind(c, 0) == 0 : name == c);
        if (!in) continue;
        for (const double v : log.values(name))
          if (std::isfinite(v)) d_min = std::min(d_min, v), d_max = std::max(d_max, v);
      }
    REQUIRE(d_max > d_min);
    CHECK(y_min <= d_min);
    CHECK(y_max >= d_max);
    CHECK(step <= 0.5 * (d_max - d_min));
  }
}

}  // namespace

TEST_CASE("view: stepping flat and on 0.2 rad overlaid; at #t=T both robots drawn where the C++ kinematics puts them") {
  const fs::path dir = zmpctl::test::temp_dir("view-stepping");
  // 7.5 s: the weight shift to the left and the start of single support on the left foot.
  run_zmpctl({"run", scenario("stepping.json"), "--set", "run.duration_s=7.5", "--out", (dir / "flat").string()});
  run_zmpctl({"run", scenario("stepping.json"), "--set", "run.duration_s=7.5", "--set", "environment.slope_rad=0.2",
              "--out", (dir / "slope0.2").string()});
  const fs::path page = dir / "view.html";
  run_zmpctl({"view", (dir / "flat").string(), (dir / "slope0.2").string(), "--out", page.string()});
  const std::string html = read_file(page);
  CHECK(html.find("uPlot") != std::string::npos);        // the charting library is inlined ...
  CHECK(html.find("<script src") == std::string::npos);  // ... and nothing is fetched
  CHECK(html.find("<link ") == std::string::npos);

  for (const double T : {0.0, 3.005, 7.2}) {
    CAPTURE(T);
    const std::string dom =
        without_scripts(zmpctl::test::browser::dump_dom(page, "#t=" + std::to_string(T), dir / "chromium.log"));
    check_ready_without_errors(dom);
    const auto groups = robot_groups(dom);
    REQUIRE(groups.size() == 2);
    check_robot(groups[0], dir / "flat", T);
    check_robot(groups[1], dir / "slope0.2", T);
    // Five synchronised plots (CoP, phi, CoM x, torques, forces), each with its time cursor.
    std::size_t charts = 0;
    for (const auto& d : elements(dom, "div"))
      if (d.has("class") && d.at("class") == "chart") ++charts;
    CHECK(charts == 5);
    check_y_axes(dom, {dir / "flat", dir / "slope0.2"});
    // The title: the runs' folder names.
    CHECK(first_text(dom, "h1") == "flat, slope0.2");
    check_no_absolute_paths(dom);
  }
  zmpctl::test::browser::screenshot(page, "#t=7.2", screenshot_dir() / "view-run.png", 1300, 1400);
  CHECK(fs::file_size(screenshot_dir() / "view-run.png") > 10000);
}

TEST_CASE("view: the single-link robot on 0.2 rad, one run dir, default --out DIR/view.html") {
  const fs::path dir = zmpctl::test::temp_dir("view-balance") / "balance";
  run_zmpctl({"run", scenario("balance.json"), "--set", "run.duration_s=1", "--set", "environment.slope_rad=0.2",
              "--out", dir.string()});
  run_zmpctl({"view", dir.string()});
  REQUIRE(fs::exists(dir / "view.html"));
  const std::string dom =
      without_scripts(zmpctl::test::browser::dump_dom(dir / "view.html", "#t=0.5", dir.parent_path() / "chromium.log"));
  check_ready_without_errors(dom);
  const auto groups = robot_groups(dom);
  REQUIRE(groups.size() == 1);
  check_robot(groups[0], dir, 0.5);
}

TEST_CASE(
    "view: a comparison page: engines ghosted, each drawn by the C++ kinematics; difference plots; verdict links") {
  const fs::path dir = zmpctl::test::temp_dir("view-compare") / "cmp";
  // Run where a user would, in the source tree: the page then shows configs/scenarios/balance.json.
  std::string output;
  const int rc = zmpctl::test::browser::run_in(zmpctl::test::source_path(""),
                                               {zmpctl_bin(), "compare", scenario("balance.json"), "--backends",
                                                "ode,simbody", "--set", "run.duration_s=1", "--out", dir.string()},
                                               &output);
  INFO(output);
  REQUIRE(rc == 0);
  // compare wrote its report.html through the viewer
  REQUIRE(fs::exists(dir / "report.html"));
  run_zmpctl({"view", dir.string(), "--out", (dir / "view.html").string()});
  const nlohmann::json c = nlohmann::json::parse(read_file(dir / "comparison.json"));
  for (const char* name : {"report.html", "view.html"}) {
    CAPTURE(name);
    const std::string dom =
        without_scripts(zmpctl::test::browser::dump_dom(dir / name, "#t=0.4", dir.parent_path() / "chromium.log"));
    check_ready_without_errors(dom);
    const auto groups = robot_groups(dom);
    REQUIRE(groups.size() == 2);
    check_robot(groups[0], dir / "ode", 0.4);
    check_robot(groups[1], dir / "simbody", 0.4);
    // One verdict row per pair of comparison.json; a link to the first divergence for each pair that left its band.
    std::size_t rows = 0, links = 0, disagree = 0;
    for (const auto& tr : elements(dom, "tr"))
      rows += tr.has("class") && (tr.at("class") == "agree" || tr.at("class") == "disagree") ? 1 : 0;
    for (const auto& p : c["pairs"]) disagree += p["verdict"] == "disagree" ? 1 : 0;
    for (const auto& a : elements(dom, "a"))
      if (a.has("class") && a.at("class") == "jump") {
        ++links;
        CHECK(a.at("href").rfind("#t=", 0) == 0);
      }
    CHECK(rows == c["pairs"].size());
    CHECK(links == disagree);
    // The cop difference of ode vs simbody is drawn (one plot per pair of the chosen signal).
    std::size_t diff_plots = 0;
    for (const auto& d : elements(dom, "div"))
      if (d.has("data-pair") && d.at("data-signal") == "cop") ++diff_plots;
    CHECK(diff_plots == 1);
    check_y_axes(dom, {dir / "ode", dir / "simbody"});
    for (const auto& d : elements(dom, "div"))
      if (d.has("data-pair")) {
        CHECK(zmpctl::test::browser::y_tick_labels(d).size() >= 3);
        CHECK(d.at("data-y-label") == "A \xE2\x88\x92 B (m)");
      }
    // The scenario as it is from where the page was written: compare ran in the source tree, view here.
    const std::string shown = std::string(name) == "report.html"
                                  ? std::string("configs/scenarios/balance.json")
                                  : expected_shown(scenario("balance.json"), fs::current_path());
    CHECK(first_text(dom, "h1") == "comparison: " + shown);
    CHECK(dom.find("Scenario " + shown + ", --set run.duration_s=1.") != std::string::npos);
    check_no_absolute_paths(dom);
  }
  // Run in a folder one level down from the scenarios, the page shows ../scenarios/balance.json; in one
  // five levels down, the last two components.
  const fs::path deep = dir.parent_path() / "a" / "b" / "c" / "d" / "e";
  fs::create_directories(deep);
  for (const fs::path& cwd : {zmpctl::test::source_path("configs/robots"), deep}) {
    CAPTURE(cwd);
    std::string out;
    REQUIRE(zmpctl::test::browser::run_in(cwd, {zmpctl_bin(), "view", dir.string(), "--out", (dir / "p.html").string()},
                                          &out) == 0);
    const std::string shown = page_data_of(dir / "p.html")["title"].get<std::string>();
    CHECK(shown == "comparison: " + expected_shown(scenario("balance.json"), cwd));
    CHECK(shown ==
          (cwd == deep ? "comparison: \u2026/scenarios/balance.json" : "comparison: ../scenarios/balance.json"));
  }
  // A verdict link (#t=<first exit>&signal=<signal>) opens the page at that time with that signal's differences.
  const nlohmann::json* first_disagree = nullptr;
  for (const auto& p : c["pairs"])
    if (p["verdict"] == "disagree" && !first_disagree) first_disagree = &p;
  if (first_disagree) {
    const double t_exit = (*first_disagree)["first_exit_t_s"].get<double>();
    const std::string signal = (*first_disagree)["signal"].get<std::string>();
    char fragment[128];
    std::snprintf(fragment, sizeof fragment, "#t=%.17g&signal=%s", t_exit, signal.c_str());
    const std::string dom = without_scripts(
        zmpctl::test::browser::dump_dom(dir / "report.html", fragment, dir.parent_path() / "chromium.log"));
    check_ready_without_errors(dom);
    const auto groups = robot_groups(dom);
    REQUIRE(groups.size() == 2);
    check_robot(groups[0], dir / "ode", t_exit);
    std::size_t shown = 0, other = 0;
    for (const auto& d : elements(dom, "div"))
      if (d.has("data-pair")) (d.at("data-signal") == signal ? shown : other) += 1;
    CHECK(shown == 1);
    CHECK(other == 0);
  }
  zmpctl::test::browser::screenshot(dir / "report.html", "#t=0.4", screenshot_dir() / "view-compare.png", 1300, 1500);
  CHECK(fs::file_size(screenshot_dir() / "view-compare.png") > 10000);
}

TEST_CASE("view: hostile text in a run directory's name and the scenario description is shown as text, never run") {
  // A directory name cannot hold '/', so the full "</script>" goes into the description.
  const std::string name =
      "run\"<img src=x onerror=\"document.documentElement.dataset.pwned=1\"><script>alert(1)<\\script>";
  const std::string description =
      "</script><script>alert(1);document.documentElement.dataset.pwned=2</script>\" ' & <b>bold</b>";
  const fs::path base = zmpctl::test::temp_dir("view-hostile");
  const fs::path dir = base / name;
  run_zmpctl({"run", scenario("balance.json"), "--set", "run.duration_s=0.3", "--set", "description=" + description,
              "--out", dir.string()});
  const fs::path page = base / "hostile.html";
  run_zmpctl({"view", dir.string(), "--out", page.string()});
  const std::string dom = without_scripts(zmpctl::test::browser::dump_dom(page, "#t=0.1", base / "chromium.log"));
  check_ready_without_errors(dom);
  CHECK(elements(dom, "html")[0].has("data-pwned") == false);  // neither payload ran
  CHECK(elements(dom, "img").empty());                         // no element was made from the text
  // The texts are in the document, literally (serialised as text: &lt;script&gt;…).
  std::string label, desc;
  for (const auto& e : elements(dom, "b"))
    if (e.has("class") && e.at("class") == "label")
      label = dom.substr(dom.find('>', e.offset) + 1, dom.find("</b>", e.offset) - dom.find('>', e.offset) - 1);
  CHECK(label ==
        "run\"&lt;img src=x "
        "onerror=\"document.documentElement.dataset.pwned=1\"&gt;&lt;script&gt;alert(1)&lt;\\script&gt;");
  CHECK(dom.find("&lt;/script&gt;&lt;script&gt;alert(1);document.documentElement.dataset.pwned=2&lt;/script&gt;\" ' "
                 "&amp; &lt;b&gt;bold&lt;/b&gt;") != std::string::npos);
  const auto groups = robot_groups(dom);
  REQUIRE(groups.size() == 1);
  check_robot(groups[0], dir, 0.1);
}
