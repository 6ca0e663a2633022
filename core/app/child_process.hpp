#pragma once
// Child processes of `zmpctl compare`: each backend runs as its own `zmpctl` process (engines
// are never mixed in one process, never run on threads), output redirected to files.
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace zmpctl::app {

struct ChildCommand {
  std::vector<std::string> args;  ///< argv[1..]; argv[0] is the executable
  std::filesystem::path stdout_path;
  std::filesystem::path stderr_path;  ///< may equal stdout_path (both streams into one file)
};

struct ChildStatus {
  bool started = false;
  bool exited = false;  ///< exited normally (else killed by a signal, or never started)
  int code = -1;        ///< exit code if exited
  int signal = 0;       ///< the signal if killed
  std::string error;    ///< why it could not be started
  /// "exit 0", "killed by signal 11 (Segmentation fault)", "not started: …"
  std::string describe() const;
};

/// The running executable (/proc/self/exe).
std::filesystem::path self_executable();

/// Run @p commands with @p exe, at most @p jobs at a time (≥ 1); statuses in the same order.
std::vector<ChildStatus> run_children(const std::filesystem::path& exe, const std::vector<ChildCommand>& commands,
                                      std::size_t jobs);

}  // namespace zmpctl::app
