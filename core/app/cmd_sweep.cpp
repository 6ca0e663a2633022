// zmpctl sweep SPEC.json: many runs of one scenario over a grid and random perturbations, each run
// its own `zmpctl run` child process, N at a time (core/sweep; docs/sweep.md).
#include <iostream>
#include <optional>
#include <thread>

#include "child_process.hpp"
#include "commands.hpp"
#include "zmpctl/error.hpp"
#include "zmpctl/sweep/sweep.hpp"

namespace zmpctl::app {

int cmd_sweep(const sweep::Options& options) {
  std::optional<sweep::Sweep> sw;
  try {
    sw.emplace(options, self_executable());
    sw->open_outputs();
  } catch (const std::exception& e) {
    return report_setup_error(e);
  }
  const std::size_t jobs = options.jobs ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  std::cout << "zmpctl sweep: " << sw->plan().runs.size() << " runs of " << sw->spec().scenario << " ("
            << sw->todo().size() << " to do), " << jobs << " at a time, into " << sw->out().string() << std::endl;
  return sweep::run_with_jobs(*sw, jobs);
}

int cmd_sweep_merge(const std::vector<std::string>& dirs, const std::string& out) {
  try {
    return sweep::merge_shards(dirs, out, self_executable());
  } catch (const ConfigError& e) {
    return report_setup_error(e);
  }
}

}  // namespace zmpctl::app
