// zmpctl describe: load a scenario on a backend and reset it, without running, and print
// the backend as built (name, engine, capabilities, honoured keys, physics step, whether it
// runs in real time, and the model: total mass, CoM, links, contact points) as JSON.
// `zmpctl compare` runs it for every backend to check that they built the same robot.
#include <iostream>

#include "commands.hpp"
#include "zmpctl/host/run_report.hpp"
#include "zmpctl/host/runner.hpp"

namespace zmpctl::app {

int cmd_describe(const RunOptions& options) {
  std::unique_ptr<Scenario> scenario;
  std::unique_ptr<PluginRegistry> registry;
  std::unique_ptr<Runner> runner;
  try {
    LoadOptions lo;
    lo.set = options.set;
    lo.backend = options.backend;
    scenario = std::make_unique<Scenario>(load_scenario(options.config, lo));
    registry = std::make_unique<PluginRegistry>();
    runner = std::make_unique<Runner>(*scenario, *registry);
  } catch (const std::exception& e) {
    return report_setup_error(e);
  }
  try {
    runner->start();  // activate and reset: the model as placed in the initial posture
  } catch (const std::exception& e) {
    std::cerr << "error: " << options.config << ": backend \"" << scenario->backend.plugin
              << "\" failed to reset: " << e.what() << '\n';
    return kExitFell;
  }
  const BackendInfo& info = runner->backend_info();
  nlohmann::json j;
  j["scenario"] = scenario->file;
  j["overrides"] = scenario->overrides;
  j["control_period_s"] = scenario->run.control_period_s;
  j["duration_s"] = scenario->run.duration_s;
  j["log_every"] = scenario->run.log_every;
  j["signals"] = runner->recorder().names();
  j["backend"] = {
      {"name", info.name},
      {"plugin", scenario->backend.plugin},
      {"engine", info.engine},
      {"engine_version", info.engine_version},
      {"capabilities", info.capabilities},
      {"honoured", info.honoured},
      {"realtime", runner->backend().realtime()},
      {"physics_step_s", runner->backend().realtime() ? nlohmann::json(nullptr) : nlohmann::json(info.physics_step_s)},
      {"warnings", info.warnings},
      {"model", backend_model_json(info)}};
  std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  return kExitOk;
}

}  // namespace zmpctl::app
