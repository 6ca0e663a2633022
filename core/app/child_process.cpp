#include "child_process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>

extern char** environ;

namespace zmpctl::app {

std::string ChildStatus::describe() const {
  if (!started) return "not started: " + error;
  if (exited) return "exit " + std::to_string(code);
  return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
}

std::filesystem::path self_executable() { return std::filesystem::read_symlink("/proc/self/exe"); }

namespace {

pid_t spawn(const std::filesystem::path& exe, const ChildCommand& c, std::string& error) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, c.stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (c.stderr_path == c.stdout_path) posix_spawn_file_actions_adddup2(&fa, 1, 2);
  else posix_spawn_file_actions_addopen(&fa, 2, c.stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> argv_s;
  argv_s.push_back(exe.string());
  argv_s.insert(argv_s.end(), c.args.begin(), c.args.end());
  std::vector<char*> argv;
  for (auto& s : argv_s) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    error = std::string("posix_spawn ") + exe.string() + ": " + std::strerror(rc);
    return -1;
  }
  return pid;
}

}  // namespace

std::vector<ChildStatus> run_children(const std::filesystem::path& exe, const std::vector<ChildCommand>& commands,
                                      std::size_t jobs) {
  std::vector<ChildStatus> status(commands.size());
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  if (jobs == 0) jobs = 1;
  while (next < commands.size() || !running.empty()) {
    while (next < commands.size() && running.size() < jobs) {
      std::string error;
      const pid_t pid = spawn(exe, commands[next], error);
      if (pid < 0) {
        status[next].error = error;
      } else {
        status[next].started = true;
        running[pid] = next;
      }
      ++next;
    }
    if (running.empty()) continue;
    int ws = 0;
    const pid_t pid = ::waitpid(-1, &ws, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;  // no children left to wait for (should not happen)
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;  // not one of ours
    ChildStatus& s = status[it->second];
    if (WIFEXITED(ws)) {
      s.exited = true;
      s.code = WEXITSTATUS(ws);
    } else if (WIFSIGNALED(ws)) {
      s.signal = WTERMSIG(ws);
    }
    running.erase(it);
  }
  return status;
}

}  // namespace zmpctl::app
