// `zmpctl view` end to end without a browser: what it refuses (exit 2, naming the path and the
// fix) and what the page it writes holds (self-contained; the log's rows). The pages in a real
// browser: tests/browser.
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

std::string zmpctl_bin() {
  const char* b = std::getenv("ZMPCTL_BIN");
  return b ? b : zmpctl::test::binary_path("bin/zmpctl").string();
}
int run_zmpctl(std::vector<std::string> args, std::string& output) {
  args.insert(args.begin(), zmpctl_bin());
  return zmpctl::test::run_argv(args, &output);
}
std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A short real run, made once for the cases below.
const fs::path& short_run() {
  static const fs::path dir = [] {
    const fs::path d = zmpctl::test::temp_dir("view-e2e-run") / "balance";
    std::string out;
    const int rc = run_zmpctl({"run", zmpctl::test::source_path("configs/scenarios/balance.json").string(), "--set",
                               "run.duration_s=0.5", "--out", d.string()},
                              out);
    if (rc != 0 && rc != 4) throw std::runtime_error("zmpctl run failed: " + out);  // 4: short of its success checks
    return d;
  }();
  return dir;
}

}  // namespace

TEST_CASE("view: a path that is no run or compare directory: exit 2, naming it and the fix") {
  const fs::path base = zmpctl::test::temp_dir("view-bad");
  std::string out;
  CHECK(run_zmpctl({"view", (base / "nope").string()}, out) == 2);
  CHECK(out.find((base / "nope").string() + ": /: no such directory") != std::string::npos);
  fs::create_directories(base / "empty");
  CHECK(run_zmpctl({"view", (base / "empty").string()}, out) == 2);
  CHECK(out.find((base / "empty").string() + ": /: neither a run nor a comparison directory") != std::string::npos);
  CHECK(out.find("give the --out directory of zmpctl run or zmpctl compare") != std::string::npos);
  std::ofstream(base / "file.txt") << "x";
  CHECK(run_zmpctl({"view", (base / "file.txt").string()}, out) == 2);
  CHECK(out.find("not a directory") != std::string::npos);
}

TEST_CASE("view: a log without the columns the viewer needs, or without its resolved config: exit 2 naming the file") {
  const fs::path base = zmpctl::test::temp_dir("view-cols");
  std::string out;
  fs::copy(short_run(), base / "run", fs::copy_options::recursive);
  // drop the cop column
  std::ifstream in(short_run() / "log.csv");
  std::ofstream cut(base / "run" / "log.csv");
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell, row;
    for (int c = 0; std::getline(ss, cell, ','); ++c)
      if (c != 3) row += (row.empty() ? "" : ",") + cell;
    cut << row << '\n';
  }
  cut.close();
  CHECK(run_zmpctl({"view", (base / "run").string()}, out) == 2);
  CHECK(out.find((base / "run" / "log.csv").string() + ": /: missing log column(s) cop") != std::string::npos);
  fs::remove(base / "run" / "config.resolved.json");
  CHECK(run_zmpctl({"view", (base / "run").string()}, out) == 2);
  CHECK(out.find((base / "run" / "config.resolved.json").string() + ": /: missing file") != std::string::npos);
}

TEST_CASE("view: an unwritable --out, or several directories without --out: exit 2 with the fix") {
  std::string out;
  CHECK(run_zmpctl({"view", short_run().string(), "--out", "/nonexistent-dir/x/view.html"}, out) == 2);
  CHECK(out.find("/nonexistent-dir/x/view.html: /: cannot write the page; expected a writable file, found No such file "
                 "or directory") != std::string::npos);
  CHECK(out.find("check that its directory exists and is writable") != std::string::npos);
  CHECK(run_zmpctl({"view", short_run().string(), short_run().string()}, out) == 2);
  CHECK(out.find("--out: needed with more than one directory") != std::string::npos);
}

TEST_CASE("view: the page is one self-contained file holding every logged row of a short run") {
  std::string out;
  const fs::path page = short_run().parent_path() / "page.html";
  REQUIRE(run_zmpctl({"view", short_run().string(), "--out", page.string()}, out) == 0);
  const std::string html = read_file(page);
  CHECK(html.find("<script src") == std::string::npos);
  CHECK(html.find("<link") == std::string::npos);
  CHECK(html.find("src=\"http") == std::string::npos);  // no external resource
  CHECK(html.find("url(http") == std::string::npos);
  CHECK(html.find("@import") == std::string::npos);
  CHECK(html.find("uPlot") != std::string::npos);
  // 0.5 s logged every 10 ms: the rows of the log, undecimated (a stride of 1).
  std::ifstream in(short_run() / "log.csv");
  std::size_t rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  CHECK(html.find("\"rows_in_log\":" + std::to_string(rows - 1)) != std::string::npos);
  CHECK(html.find("\"stride\":1") != std::string::npos);
}

TEST_CASE("view: a log longer than 8000 rows is decimated to every k-th row, k = ceil(rows/8000), the last row kept") {
  // balance.json logged every 1 ms for 9 s: 9000 rows, k = 2, rows 0, 2, ..., 8998 and 8999.
  const fs::path dir = zmpctl::test::temp_dir("view-decimate") / "long";
  std::string out;
  const int rc = run_zmpctl({"run", zmpctl::test::source_path("configs/scenarios/balance.json").string(), "--set",
                             "run.duration_s=9", "--set", "run.log_every=1", "--out", dir.string()},
                            out);
  REQUIRE((rc == 0 || rc == 4));
  REQUIRE(run_zmpctl({"view", dir.string()}, out) == 0);
  const std::string html = read_file(dir / "view.html");
  const std::string open = "<script type=\"application/json\" id=\"zmpctl-data\">";
  const std::size_t a = html.find(open);
  REQUIRE(a != std::string::npos);
  const std::size_t b = html.find("</script>", a);
  const nlohmann::json data = nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
  const auto& run = data["runs"][0];
  CHECK(run["rows_in_log"] == 9000);
  CHECK(run["stride"] == 2);
  const auto& t = run["columns"]["t"];
  REQUIRE(t.size() == 4501);
  CHECK(t[1].get<double>() == doctest::Approx(0.002));
  CHECK(t[4500].get<double>() == doctest::Approx(8.999));  // the last logged row
  CHECK(run["columns"]["q.ankle"].size() == 4501);
}

TEST_CASE(
    "view: a hand-edited comparison.json: a backend entry or name that is no folder is refused, stray fields ignored") {
  const fs::path base = zmpctl::test::temp_dir("view-bad-compare");
  const fs::path cmp = base / "cmp";
  fs::create_directories(cmp);
  fs::copy(short_run(), cmp / "ode", fs::copy_options::recursive);
  const fs::path file = cmp / "comparison.json";
  std::string out;
  // A backend entry that is not an object.
  zmpctl::test::write_text(file, R"({"backends": [5], "pairs": []})");
  CHECK(run_zmpctl({"view", cmp.string(), "--out", (base / "a.html").string()}, out) == 2);
  INFO(out);
  CHECK(out.find(file.string() + ": /backends/0: not a backend entry of zmpctl compare") != std::string::npos);
  CHECK(out.find("json.exception") == std::string::npos);
  // A backend name that is a path out of the comparison (its folder would be read).
  for (const char* name : {"\"../cmp/ode\"", "\"..\"", "\"\"", "7", "null"}) {
    zmpctl::test::write_text(file, std::string(R"({"backends": [{"name": )") + name + R"(}], "pairs": []})");
    CHECK(run_zmpctl({"view", cmp.string(), "--out", (base / "b.html").string()}, out) == 2);
    INFO(name << ": " << out);
    CHECK(out.find(file.string() + ": /backends/0/name: not a backend name") != std::string::npos);
    CHECK(out.find("json.exception") == std::string::npos);
  }
  // Mistyped optional fields and pairs that are no verdicts: the page is written from what there is.
  zmpctl::test::write_text(file, R"({"scenario": 5, "overrides": "x", "notes": {"a": 1}, "triangulation": 3,
    "rules": {"band_factor": "wide"}, "backends": [{"name": "ode", "realtime": "no"}],
    "pairs": [3, "x", {"a": 1, "b": ["ode"], "signal": "cop", "nrms": "big", "samples_outside_band": "many"}]})");
  const int rc = run_zmpctl({"view", cmp.string(), "--out", (base / "c.html").string()}, out);
  INFO(out);
  CHECK(rc == 0);
  CHECK(out.find("json.exception") == std::string::npos);
  const std::string page = read_file(base / "c.html");
  CHECK(page.size() > 1000);
  CHECK(page.find("\"signal\":\"cop\"") != std::string::npos);
  // A backend's summary.json with fields of other types than zmpctl run writes: still shown.
  zmpctl::test::write_text(cmp / "ode" / "summary.json",
                           R"({"complete": true, "phases": [{"phase": 3, "t_s": "x"}, 5], "message": 7,
                               "exit_code": "a", "fell": "no", "backend": [1]})");
  zmpctl::test::write_text(file, R"({"backends": [{"name": "ode"}], "pairs": []})");
  CHECK(run_zmpctl({"view", cmp.string(), "--out", (base / "d.html").string()}, out) == 0);
  CHECK(out.find("json.exception") == std::string::npos);
}
