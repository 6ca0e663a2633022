// log.mcap (docs/logs.md), checked by an independent reader: @mcap/core (tests/mcap_reader,
// installed by scripts/install-deps.sh) reads every message back, by its stream reader and,
// for a finished run, its indexed reader, and compares each with log.csv of the same run (the
// same ticks, the same values to the printed precision, phase events where the phase changes).
// A SIGKILLed run's file is read up to its last chunk. log.csv itself is unchanged by mcap.
#include <doctest/doctest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using zmpctl::test::read_text;
using zmpctl::test::run_argv;
using zmpctl::test::zmpctl_bin;

// node tests/mcap_reader/read_log.js DIR [--partial]: its JSON line of counts, or fails.
nlohmann::json read_back(const fs::path& dir, bool partial) {
  const fs::path script = zmpctl::test::source_path("tests/mcap_reader/read_log.js");
  REQUIRE_MESSAGE(fs::exists(zmpctl::test::source_path("tests/mcap_reader/node_modules/@mcap/core/package.json")),
                  "@mcap/core is not installed: run scripts/install-deps.sh (npm ci in tests/mcap_reader)");
  std::vector<std::string> argv = {"/usr/bin/env", "node", script.string(), dir.string()};
  if (partial) argv.push_back("--partial");
  std::string out;
  const int rc = run_argv(argv, &out);
  INFO(out);
  REQUIRE(rc == 0);
  const auto nl = out.rfind("{\"rows\"");
  REQUIRE(nl != std::string::npos);
  return nlohmann::json::parse(out.substr(nl));
}

}  // namespace

TEST_CASE("log.mcap of a stepping run: every message equals log.csv, and log.csv is as without mcap") {
  const auto dir = zmpctl::test::temp_dir("mcap-stepping");
  // 7 s of stepping.json: the weight shift and the first lift-off (phase events), 5-link FK.
  const std::string scenario = zmpctl::test::scenario_path("stepping.json");
  std::string out;
  // Cut to 7 s the run misses stepping.json's success checks (exit 4): still a whole run.
  const int rc_mcap = run_argv({zmpctl_bin(), "run", scenario, "--set", "run.duration_s=7", "--log-format", "mcap",
                                "--out", (dir / "mcap").string()},
                               &out);
  REQUIRE((rc_mcap == 0 || rc_mcap == 4));
  const int rc_csv =
      run_argv({zmpctl_bin(), "run", scenario, "--set", "run.duration_s=7", "--out", (dir / "csv").string()}, &out);
  REQUIRE(rc_csv == rc_mcap);
  CHECK_FALSE(fs::exists(dir / "csv" / "log.mcap"));
  // The CSV log is the same bytes with and without the MCAP beside it.
  CHECK(read_text(dir / "mcap" / "log.csv") == read_text(dir / "csv" / "log.csv"));
  const auto counts = read_back(dir / "mcap", false);
  INFO(counts.dump());
  CHECK(counts["rows"].get<int>() > 600);  // 7 s logged every 10 ms, from t = 0
  CHECK(counts["rows"] == counts["csv_rows"]);
  CHECK(counts["phase_events"].get<int>() >= 2);
  CHECK(counts["indexed"]["chunks"].get<int>() >= 1);
  // 4 joints (two ankles, two hips: q, qd, tau), cop, cop_ref, phi, com_x, force_total, 4 cells per row.
  CHECK(counts["values"].get<int>() == counts["rows"].get<int>() * (3 * 4 + 5 + 1 + 4));

  // convert: log.mcap back to the very bytes of log.csv; log.csv (+ summary.json) to a log.mcap
  // that the independent reader finds equal to it; an existing file is never overwritten (exit 2).
  REQUIRE(
      run_argv({zmpctl_bin(), "convert", (dir / "mcap").string(), "--to", "csv", "--out", (dir / "back.csv").string()},
               &out) == 0);
  CHECK(read_text(dir / "back.csv") == read_text(dir / "mcap" / "log.csv"));
  fs::create_directories(dir / "conv");
  for (const char* f : {"log.csv", "summary.json", "config.resolved.json"})
    fs::copy_file(dir / "csv" / f, dir / "conv" / f);
  REQUIRE(run_argv({zmpctl_bin(), "convert", (dir / "conv").string(), "--to", "mcap"}, &out) == 0);
  const auto converted = read_back(dir / "conv", false);
  CHECK(converted["rows"] == counts["rows"]);
  CHECK(converted["values"] == counts["values"]);
  CHECK(run_argv({zmpctl_bin(), "convert", (dir / "conv").string(), "--to", "mcap"}, &out) == 2);
  CHECK(out.find("log.mcap") != std::string::npos);
}

TEST_CASE("a bad log format is exit 2 naming /run/log_format") {
  std::string out;
  const int rc = run_argv({zmpctl_bin(), "run", zmpctl::test::scenario_path("balance.json"), "--log-format", "parquet",
                           "--out", (zmpctl::test::temp_dir("mcap-bad") / "r").string()},
                          &out);
  INFO(out);
  CHECK(rc == 2);
  CHECK(out.find("/run/log_format") != std::string::npos);
  CHECK(out.find("parquet") != std::string::npos);
}

TEST_CASE("a run killed by SIGKILL leaves a log.mcap readable up to its last chunk, a prefix of log.csv") {
  const auto dir = zmpctl::test::temp_dir("mcap-kill");
  const fs::path out = dir / "run";
  std::vector<std::string> args = {zmpctl_bin(),
                                   "run",
                                   zmpctl::test::scenario_path("balance.json"),
                                   "--set",
                                   "run.duration_s=600",
                                   "--log-format",
                                   "mcap",
                                   "--out",
                                   out.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, (dir / "run.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  REQUIRE(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ) == 0);
  posix_spawn_file_actions_destroy(&fa);
  // Wait until a few chunks are on disk (each about 0.1 s of wall time), at most 120 s.
  bool chunks = false;
  for (int i = 0; i < 1200 && !chunks; ++i) {
    std::error_code ec;
    chunks = fs::file_size(out / "log.mcap", ec) > 40000 && !ec;
    if (!chunks) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  INFO(read_text(dir / "run.txt"));
  REQUIRE(chunks);
  REQUIRE(WIFSIGNALED(status));
  const auto counts = read_back(out, true);
  INFO(counts.dump());
  CHECK(counts["complete"] == false);
  CHECK(counts["rows"].get<int>() > 100);
  CHECK(counts["rows"].get<int>() <= counts["csv_rows"].get<int>());
}
