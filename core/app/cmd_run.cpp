#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "zmpctl/host/runner.hpp"

namespace zmpctl::app {

int report_setup_error(const std::exception& e) {
  if (const auto* ce = dynamic_cast<const ConfigError*>(&e)) {
    for (const auto& issue : ce->issues()) std::cerr << "error: " << issue.format() << '\n';
    std::cerr << ce->issues().size() << " error" << (ce->issues().size() == 1 ? "" : "s") << '\n';
  } else {
    std::cerr << "error: " << e.what() << '\n';
  }
  return kExitBadInput;
}

namespace {
Scenario load(const RunOptions& o) {
  LoadOptions lo;
  lo.set = o.set;
  // --log-format is run.log_format, checked (and recorded in config.resolved.json) with it.
  if (!o.log_format.empty()) lo.set.push_back("run.log_format=" + o.log_format);
  lo.backend = o.backend;
  return load_scenario(o.config, lo);
}
}  // namespace

int cmd_run(const RunOptions& options) {
  std::unique_ptr<Scenario> scenario;
  std::unique_ptr<PluginRegistry> registry;
  std::unique_ptr<Runner> runner;
  try {
    scenario = std::make_unique<Scenario>(load(options));
    registry = std::make_unique<PluginRegistry>();
    runner = std::make_unique<Runner>(std::move(*scenario), *registry);
  } catch (const std::exception& e) {
    return report_setup_error(e);
  }
  const std::filesystem::path out = options.out.empty()
                                        ? std::filesystem::path("out") / std::filesystem::path(options.config).stem()
                                        : std::filesystem::path(options.out);
  if (!prepare_output_dir(out, options.out.empty() ? "output directory" : "--out")) return kExitBadInput;
  try {
    const RunResult r = runner->run(out);
    std::cout << "zmpctl run: " << options.config << " on " << runner->backend_info().name << " ("
              << runner->backend_info().engine << " " << runner->backend_info().engine_version << ")\n"
              << "  t_end = " << r.t_end_s << " s, " << r.ticks << " ticks, wall " << r.wall_time_s << " s, steps "
              << r.steps_completed << "\n"
              << "  final: phi = " << runner->state().phi_rad << " rad, cop = " << runner->state().cop_m * 1e3
              << " mm\n";
    if (!r.success.empty()) {
      std::size_t passed = 0;
      for (const auto& c : r.success) passed += c.passed ? 1 : 0;
      std::cout << "  success: " << passed << " of " << r.success.size() << " checks passed\n";
    }
    std::cout << "  outputs: " << (out / "log.csv").string() << ", " << (out / "summary.json").string() << ", "
              << (out / "config.resolved.json").string() << '\n';
    if (!r.message.empty()) std::cerr << "zmpctl run: " << r.message << '\n';
    return r.exit_code;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kExitFell;
  }
}

int cmd_validate(const RunOptions& options) {
  try {
    // Collect the scenario's own errors, then go on to build the plugins so that their
    // parameter and configure errors are reported in the same list.
    IssueList issues;
    LoadOptions lo;
    lo.set = options.set;
    lo.backend = options.backend;
    lo.collect = &issues;
    const Scenario scenario = load_scenario(options.config, lo);
    std::string work;  // the cost of the run, announced
    if (scenario.robot_loaded) {
      const PluginRegistry registry;
      try {
        const Runner runner(scenario, registry);  // configures every plugin; activates nothing
        const double ticks = std::ceil(scenario.run.duration_s / scenario.run.control_period_s);
        char buf[160];
        if (runner.backend().realtime())
          std::snprintf(buf, sizeof buf, "%.4g ticks in real time (%.4g s)", ticks, scenario.run.duration_s);
        else
          std::snprintf(buf, sizeof buf, "%.4g ticks x %.4g physics steps of %g s", ticks,
                        std::round(scenario.run.control_period_s / runner.backend().physics_step_s()),
                        runner.backend().physics_step_s());
        work = buf;
      } catch (const ConfigError& e) {
        for (const auto& i : e.issues()) issues.add_unique(i);
      }
    }
    issues.throw_if_any();
    std::cout << options.config << ": ok (backend " << scenario.backend_name << ", " << scenario.phases.size()
              << " phase" << (scenario.phases.size() == 1 ? "" : "s") << (work.empty() ? "" : ", " + work) << ")\n";
    return kExitOk;
  } catch (const std::exception& e) {
    return report_setup_error(e);
  }
}

}  // namespace zmpctl::app
