// zmpctl emulate: plays the robot's I/O computer over UDP, backed by the scenario's simulator,
// so that `zmpctl run --backend robot` can be tested without hardware.
#include <sys/mman.h>

#include <array>
#include <iostream>
#include <memory>

#include "commands.hpp"  // core/app
#include "zmpctl/robot/emulator.hpp"
#include "zmpctl/robot/protocol.hpp"
#include "zmpctl/host/runner.hpp"

namespace zmpctl::app {

struct EmulateOptions {
  std::string config;
  std::string backend;  ///< the simulator ("" = the scenario's backend)
  std::vector<std::string> set;
  EmulatorOptions emulator;  ///< listen "" = the scenario's backends.robot.address
};

namespace {
bool eo_realtime(const EmulateOptions& o) { return o.emulator.realtime_priority > 0; }
}  // namespace

namespace {
int cmd_emulate(const EmulateOptions& o) {
  std::unique_ptr<Scenario> scenario;
  std::unique_ptr<PluginRegistry> registry;
  std::unique_ptr<Emulator> emulator;
  try {
    LoadOptions lo;
    lo.set = o.set;
    lo.backend = o.backend;
    scenario = std::make_unique<Scenario>(load_scenario(o.config, lo));
    EmulatorOptions eo = o.emulator;
    if (eo.listen.empty()) {
      // Default: the address the scenario's robot backend talks to.
      const auto& r = scenario->resolved;
      eo.listen =
          r.contains("backends") && r["backends"].contains("robot") && r["backends"]["robot"].contains("address")
              ? r["backends"]["robot"]["address"].get<std::string>()
              : "127.0.0.1:47001";
    }
    registry = std::make_unique<PluginRegistry>();
    emulator = std::make_unique<Emulator>(*scenario, *registry, eo);
    std::cout << "zmpctl emulate: robot \"" << scenario->robot.name() << "\" on " << scenario->backend.plugin
              << ", listening on "
              << wire::to_string(wire::parse_endpoint(eo.listen).address)
                     .substr(0, wire::to_string(wire::parse_endpoint(eo.listen).address).rfind(':'))
              << ":" << emulator->port() << ", a sensor frame every " << scenario->run.control_period_s * 1e3 << " ms"
              << std::endl;
  } catch (const std::exception& e) {
    return report_setup_error(e);
  }
  // An I/O computer does not page: lock memory when permitted (the loop also asks for SCHED_FIFO).
  const bool locked = eo_realtime(o) && ::mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  emulator->run(&Runner::stop_flag());
  if (locked) ::munlockall();
  const EmulatorStats s = emulator->stats();
  std::cout << "zmpctl emulate: "
            << (s.t_died_s >= 0 ? "died (--die-after-s) at robot time " : "stopped at robot time ") << s.t_s << " s; "
            << s.periods << " periods, " << s.frames_sent << " frames sent (" << s.frames_dropped << " dropped, "
            << s.frames_corrupted << " corrupted, " << s.frames_duplicated << " duplicated, " << s.frames_delayed
            << " delayed), " << s.commands_received << " commands received (" << s.commands_by_mode[1] << " torque, "
            << s.commands_by_mode[2] << " safe), " << s.commands_rejected << " rejected, " << s.late_wakeups
            << " late wake-ups (longest " << s.max_wake_latency_s * 1e3 << " ms"
            << (s.realtime ? ", SCHED_FIFO" : ", normal scheduling") << (locked ? ", memory locked)" : ")")
            << (s.sim_fault ? "; the simulator faulted" : "") << std::endl;
  return kExitOk;
}

}  // namespace

Subcommand add_emulate(CLI::App& app) {
  auto emu = std::make_shared<EmulateOptions>();
  emu->emulator.listen.clear();
  auto delays = std::make_shared<std::array<double, 3>>();
  double& delay_ms = (*delays)[0];
  double& jitter_ms = (*delays)[1];
  double& command_timeout_ms = (*delays)[2];
  command_timeout_ms = emu->emulator.command_timeout_s * 1e3;
  auto* cli = app.add_subcommand("emulate", "play the robot's I/O computer over UDP, backed by a simulator");
  cli->add_option("config", emu->config, "scenario file")->required();
  cli->add_option("--listen", emu->emulator.listen,
                  "HOST:PORT to listen on (default: backends.robot.address; port 0: any)");
  cli->add_option("--backend", emu->backend, "the simulator (default: the scenario's backend, e.g. ode)");
  cli->add_option("--set", emu->set, "override a value: KEY=VALUE")->take_all();
  cli->add_option("--drop", emu->emulator.drop, "probability that a sensor frame is lost, e.g. 0.05");
  cli->add_option("--delay-ms", delay_ms, "delay of every sensor frame in ms");
  cli->add_option("--jitter-ms", jitter_ms, "plus a uniform delay in [-J, +J] ms (frames may reorder)");
  cli->add_option("--corrupt", emu->emulator.corrupt, "probability that a bit of a sensor frame is flipped");
  cli->add_option("--duplicate", emu->emulator.duplicate, "probability that a sensor frame is sent twice");
  cli->add_option("--die-after-s", emu->emulator.die_after_s, "the I/O computer dies at this robot time in s");
  cli->add_option("--seed", emu->emulator.seed, "seed of the fault draws (same seed: same frames hit)");
  cli->add_option("--encoder-counts", emu->emulator.encoder_counts_per_rev,
                  "encoder counts per motor revolution, 2 pi/(counts N) at a joint of gear ratio N (0: the "
                  "robot file's own, else no quantisation)");
  cli->add_option("--cell-noise-n", emu->emulator.cell_noise_n, "load-cell noise sigma in N");
  cli->add_option("--dead-cell", emu->emulator.dead_cells, "a load cell that reads raw 0 (repeatable)");
  cli->add_option("--command-timeout-ms", command_timeout_ms, "no valid command this long: zero torque");
  cli->add_option("--rt-priority", emu->emulator.realtime_priority,
                  "SCHED_FIFO priority when permitted (0: normal scheduling)");
  return Subcommand{cli, [emu, delays, cli] {
                      emu->emulator.delay_s = (*delays)[0] * 1e-3;
                      emu->emulator.jitter_s = (*delays)[1] * 1e-3;
                      emu->emulator.command_timeout_s = (*delays)[2] * 1e-3;
                      // Given but not > 0: let the option check report it (negative means "never" only by default).
                      if (cli->count("--die-after-s") > 0 && !(emu->emulator.die_after_s > 0.0))
                        emu->emulator.die_after_s = 0.0;
                      return cmd_emulate(*emu);
                    }};
}

}  // namespace zmpctl::app
