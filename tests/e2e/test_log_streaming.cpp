// "Nothing lost": log.csv and loop.csv stream to disk while a run goes on, so a run killed by
// SIGKILL keeps its log up to shortly before the kill, in whole lines, and its summary.json
// says it did not finish; a SIGINT/SIGTERM stop takes effect inside a long tick and is
// reported as a stop (exit 130, "stopped": true), not as a fall.
#include <doctest/doctest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "test_support.hpp"
#include "zmpctl/host/log_table.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

std::string bin() {
  const char* b = std::getenv("ZMPCTL_BIN");
  return b ? b : zmpctl::test::binary_path("bin/zmpctl").string();
}

pid_t spawn(std::vector<std::string> args, const fs::path& output) {
  args.insert(args.begin(), bin());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

std::size_t lines(const fs::path& p) {
  std::ifstream in(p);
  std::size_t n = 0;
  std::string l;
  while (std::getline(in, l)) ++n;
  return n;
}

// Wait (polling, generous bound: the machine may be busy) until @p done or 120 s passed.
template <class F>
bool wait_for(F done) {
  for (int i = 0; i < 1200; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("a run killed by SIGKILL keeps its log up to the kill, in whole lines, and says it is incomplete") {
  const auto dir = zmpctl::test::temp_dir("stream-kill");
  const fs::path out = dir / "run";
  // balance.json: log every 10th tick of 1 ms; 600 s would take minutes of wall time.
  const pid_t pid = spawn({"run", zmpctl::test::source_path("configs/scenarios/balance.json").string(), "--set",
                           "run.duration_s=600", "--out", out.string()},
                          dir / "run.txt");
  REQUIRE(pid > 0);
  const bool streaming = wait_for([&] { return fs::exists(out / "log.csv") && lines(out / "log.csv") > 200; });
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  INFO(read(dir / "run.txt"));
  REQUIRE(streaming);
  REQUIRE(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGKILL);

  // The summary written at the start says the run did not finish.
  const auto summary = read_json(out / "summary.json");
  CHECK(summary["complete"] == false);
  CHECK_FALSE(fs::exists(out / "summary.json.tmp"));

  // Whole lines only: the file ends with a newline and every row has the header's columns.
  const std::string text = read(out / "log.csv");
  REQUIRE_FALSE(text.empty());
  CHECK(text.back() == '\n');
  const zmpctl::LogTable log = zmpctl::LogTable::read_csv(out / "log.csv");  // throws on a ragged row
  REQUIRE(log.rows() > 200);
  // Every logged tick from t = 0 on, none missing: t_i = i * 10 ms.
  const auto& t = log.values("t");
  for (std::size_t i = 0; i < t.size(); ++i) {
    CHECK_MESSAGE(std::abs(t[i] - 0.01 * static_cast<double>(i)) < 1e-9, "row " << i << ": t = " << t[i]);
    if (std::abs(t[i] - 0.01 * static_cast<double>(i)) >= 1e-9) break;
  }
  // The balance law held the robot up to the kill (a log of a real run, not of zeros).
  const auto& phi = log.values("phi");
  CHECK(std::abs(phi.back()) < 0.5);
  CHECK(lines(out / "loop.csv") > 1);

  // plot says that the run was interrupted, and still draws it.
  std::string plot;
  const int rc = zmpctl::test::run_argv({bin(), "plot", out.string(), "--out", (dir / "figs").string()}, &plot);
  INFO(plot);
  CHECK(plot.find("interrupted run") != std::string::npos);
  CHECK((rc == 0 || plot.find("gnuplot not found") != std::string::npos));
}

TEST_CASE("SIGTERM inside one long tick stops the run there, reported as a stop and not as a fall") {
  const auto dir = zmpctl::test::temp_dir("stream-stop");
  const fs::path out = dir / "run";
  // One tick = 1 s of 1e6 physics steps of 1 us (seconds of wall time per tick).
  const pid_t pid = spawn({"run", zmpctl::test::source_path("configs/scenarios/balance.json").string(), "--set",
                           "run.duration_s=10", "--set", "run.control_period_s=1.0", "--set", "run.log_every=1",
                           "--set", "backends.ode.physics_step_s=1e-6", "--out", out.string()},
                          dir / "run.txt");
  REQUIRE(pid > 0);
  // The header is written when the first tick starts.
  const bool started = wait_for([&] { return fs::exists(out / "log.csv") && fs::file_size(out / "log.csv") > 0; });
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const std::string output = read(dir / "run.txt");
  INFO(output);
  REQUIRE(started);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const auto summary = read_json(out / "summary.json");
  CHECK(summary["complete"] == true);
  CHECK(summary["stopped"] == true);
  CHECK(summary["fell"] == false);
  CHECK(summary["message"] == "stopped by a signal (SIGINT/SIGTERM)");
  // Stopped inside the first (or at the latest the second) tick of ten.
  CHECK(summary["ticks"].get<int>() <= 2);
  CHECK(output.find("fell") == std::string::npos);
}
