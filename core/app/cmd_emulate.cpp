// zmpctl emulate: plays the robot's I/O computer over UDP, backed by the scenario's simulator,
// so that `zmpctl run --backend robot` can be tested without hardware.
#include <sys/mman.h>

#include <iostream>

#include "commands.hpp"
#include "zmpctl/robot/emulator.hpp"
#include "zmpctl/robot/protocol.hpp"
#include "zmpctl/host/runner.hpp"

namespace zmpctl::app {

namespace {
bool eo_realtime(const EmulateOptions& o) { return o.emulator.realtime_priority > 0; }
}  // namespace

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
      eo.listen = r.contains("backends") && r["backends"].contains("robot") && r["backends"]["robot"].contains("address")
                      ? r["backends"]["robot"]["address"].get<std::string>()
                      : "127.0.0.1:47001";
    }
    registry = std::make_unique<PluginRegistry>();
    emulator = std::make_unique<Emulator>(*scenario, *registry, eo);
    std::cout << "zmpctl emulate: robot \"" << scenario->robot.name() << "\" on " << scenario->backend.plugin
              << ", listening on " << wire::to_string(wire::parse_endpoint(eo.listen).address).substr(
                     0, wire::to_string(wire::parse_endpoint(eo.listen).address).rfind(':'))
              << ":" << emulator->port() << ", a sensor frame every " << scenario->run.control_period_s * 1e3
              << " ms" << std::endl;
  } catch (const std::exception& e) {
    return report_setup_error(e);
  }
  // An I/O computer does not page: lock memory when permitted (the loop also asks for SCHED_FIFO).
  const bool locked = eo_realtime(o) && ::mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  emulator->run(&Runner::stop_flag());
  if (locked) ::munlockall();
  const EmulatorStats s = emulator->stats();
  std::cout << "zmpctl emulate: " << (s.t_died_s >= 0 ? "died (--die-after-s) at robot time " : "stopped at robot time ")
            << s.t_s << " s; " << s.periods << " periods, " << s.frames_sent << " frames sent (" << s.frames_dropped
            << " dropped, " << s.frames_corrupted << " corrupted, " << s.frames_duplicated << " duplicated, "
            << s.frames_delayed << " delayed), " << s.commands_received << " commands received ("
            << s.commands_by_mode[1] << " torque, " << s.commands_by_mode[2] << " safe), " << s.commands_rejected
            << " rejected, " << s.late_wakeups << " late wake-ups (longest " << s.max_wake_latency_s * 1e3 << " ms"
            << (s.realtime ? ", SCHED_FIFO" : ", normal scheduling") << (locked ? ", memory locked)" : ")")
            << (s.sim_fault ? "; the simulator faulted" : "")
            << std::endl;
  return kExitOk;
}

}  // namespace zmpctl::app
