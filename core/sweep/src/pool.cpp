// Child processes of a sweep, with a wall-time limit each (sweep/pool.hpp).
#include "zmpctl/sweep/pool.hpp"

#include <sys/wait.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <thread>

#include "child_process.hpp"

namespace zmpctl::sweep {

namespace fs = std::filesystem;

namespace {
std::string limit_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}
}  // namespace

Pool::Pool(const RunContext& context, std::size_t slots) : ctx_(context), slots_(slots ? slots : 1) {}

Pool::~Pool() { stop_all(); }

void Pool::start(const RunPoint& run) {
  const fs::path dir = ctx_.out / "runs" / run.id;
  std::error_code ec;
  fs::remove_all(dir, ec);  // an earlier, interrupted attempt of the same run
  fs::create_directories(dir, ec);
  app::ChildCommand cmd;
  cmd.args = {"run", ctx_.scenario, "--backend", run.backend};
  for (const auto& s : run.set) cmd.args.insert(cmd.args.end(), {"--set", s});
  if (!ctx_.log_format.empty()) cmd.args.insert(cmd.args.end(), {"--log-format", ctx_.log_format});
  cmd.args.insert(cmd.args.end(), {"--out", dir.string()});
  cmd.stdout_path = dir / "run.log";
  cmd.stderr_path = cmd.stdout_path;
  std::string error;
  const pid_t pid = ec ? -1 : app::start_child(ctx_.zmpctl, cmd, error);
  if (pid < 0) {
    RunOutcome o;
    o.error = ec ? "cannot create " + dir.string() + ": " + ec.message() : error;
    not_started_.push_back(finish(Child{run.index, run.id, std::chrono::steady_clock::now()}, o));
    return;
  }
  running_[pid] = Child{run.index, run.id, std::chrono::steady_clock::now()};
}

RunRecord Pool::finish(const Child& c, RunOutcome o) {
  const fs::path dir = ctx_.out / "runs" / c.id;
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count();
  RunRecord r;
  r.index = c.index;
  r.id = c.id;
  if (o.started) {
    const std::string line = first_error_line(dir / "run.log");
    if (o.timed_out)
      o.error = "killed after the wall-time limit of " + limit_text(ctx_.wall_time_s) + " s (limits.wall_time_s)";
    else if (!o.exited)
      o.error = "killed by signal " + std::to_string(o.signal) + " (" + strsignal(o.signal) + ")" +
                (line.empty() ? "" : ": " + line);
    else if (o.code != 0) o.error = line;
  }
  r.metrics = metric_cells(dir, ctx_.joints, ctx_.metrics);
  r.loop_wall_s = summary_wall_time(dir);
  r.outcome = o;
  if (!o.failed() && !ctx_.keep_runs) {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  return r;
}

std::vector<RunRecord> Pool::poll() {
  std::vector<RunRecord> done;
  done.swap(not_started_);
  const auto now = std::chrono::steady_clock::now();
  for (auto it = running_.begin(); it != running_.end();) {
    int ws = 0;
    const pid_t pid = ::waitpid(it->first, &ws, WNOHANG);
    if (pid == it->first) {
      RunOutcome o;
      o.started = true;
      o.timed_out = it->second.killed;
      if (WIFEXITED(ws)) {
        o.exited = true;
        o.code = WEXITSTATUS(ws);
      } else if (WIFSIGNALED(ws)) {
        o.signal = WTERMSIG(ws);
      }
      done.push_back(finish(it->second, o));
      it = running_.erase(it);
      continue;
    }
    if (!it->second.killed && std::chrono::duration<double>(now - it->second.start).count() > ctx_.wall_time_s) {
      ::kill(it->first, SIGKILL);  // a hung run: no clean stop to wait for
      it->second.killed = true;
    }
    ++it;
  }
  return done;
}

void Pool::stop_all() {
  if (running_.empty()) return;
  for (const auto& [pid, c] : running_) ::kill(pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (!running_.empty()) {
    for (auto it = running_.begin(); it != running_.end();) {
      int ws = 0;
      if (::waitpid(it->first, &ws, WNOHANG) == it->first) it = running_.erase(it);
      else ++it;
    }
    if (running_.empty()) break;
    if (std::chrono::steady_clock::now() > deadline) {
      for (const auto& [pid, c] : running_) ::kill(pid, SIGKILL);
      for (const auto& [pid, c] : running_) {
        int ws = 0;
        ::waitpid(pid, &ws, 0);
      }
      running_.clear();
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace zmpctl::sweep
