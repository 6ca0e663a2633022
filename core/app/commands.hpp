#pragma once
// The zmpctl subcommands. Each returns the process exit code (0 ok, 1 fell/fault, 2 bad input).
#include <string>
#include <vector>

namespace zmpctl::app {

struct RunOptions {
  std::string config;
  std::string backend;
  std::vector<std::string> set;
  std::string out;
};

int cmd_run(const RunOptions& options);
int cmd_validate(const RunOptions& options);
int cmd_plugins(bool json);
int cmd_plot(const std::vector<std::string>& runs, const std::string& out_dir, const std::string& title);

/// Print set-up errors (ConfigError / PluginError / others) and return 2.
int report_setup_error(const std::exception& e);

}  // namespace zmpctl::app
