#pragma once
/// @file Emulator: plays the robot's I/O computer over UDP (docs/robot_protocol.md), backed by a
/// simulator backend, so that the robot backend can be tested without hardware. Used by
/// `zmpctl emulate` and, in-process on its own thread, by tests.
///
/// Every control period (the scenario's run.control_period_s, on CLOCK_MONOTONIC with absolute
/// deadlines) it drains the command socket, applies the newest valid command, steps the
/// simulation by one period (physics steps of the simulator), and sends one sensor frame to the
/// host that sent the last valid command. Raw readings are the inverse of the scenario's
/// backends.robot.calibration (so a calibrated host sees SI values), angles quantised to the
/// encoder resolution, load cells with Gaussian noise. Faults (drop, corrupt, duplicate, delay,
/// jitter, death) are drawn per frame from the seed, so the same frames are hit every run.
///
/// Until the first `torque` command the emulated robot is held at its initial posture by a stiff
/// joint PD (as standing in a harness); afterwards `disabled`, `safe`, or no valid command for
/// command_timeout_s mean zero torque.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "zmpctl/host/plugin_loader.hpp"
#include "zmpctl/host/scenario.hpp"
#include "zmpctl/types/limits.hpp"

namespace zmpctl {

struct EmulatorOptions {
  std::string listen = "127.0.0.1:47001";  ///< HOST:PORT to receive commands on (port 0: any)
  double drop = 0.0;                       ///< probability that a sensor frame is not sent
  double corrupt = 0.0;                    ///< probability that one bit of a sent frame is flipped (after the CRC)
  double duplicate = 0.0;                  ///< probability that a frame is sent twice
  double delay_s = 0.0;                    ///< every frame sent this much later
  double jitter_s = 0.0;                   ///< plus a uniform delay in [−jitter, +jitter] (frames may reorder)
  double die_after_s = -1.0;               ///< robot time at which the I/O computer dies (< 0: never)
  std::uint64_t seed = 1;
  std::uint32_t encoder_counts_per_rev =
      65536;  ///< per motor revolution (a count is 2π/(counts·N) at the joint); 0: the robot file's own, else none
  double cell_noise_n = 0.01;           ///< load-cell noise σ in N (a live cell is never constant)
  std::vector<std::string> dead_cells;  ///< load cells that read raw 0 (a dead cell)
  double command_timeout_s = 0.1;       ///< enabled, no valid command this long: zero torque
  /// SCHED_FIFO priority of the loop's thread when permitted (an I/O computer is real-time);
  /// 0: normal scheduling. Not permitted: normal scheduling, EmulatorStats::realtime false.
  int realtime_priority = 70;
  /// Tests only: after death keep receiving (not sending) and record when the first safe command
  /// arrives, to measure the host's watchdog.
  bool listen_after_death = false;
};

struct EmulatorStats {
  std::uint64_t periods = 0;             ///< control periods simulated
  std::uint64_t late_wakeups = 0;        ///< wake-ups that had to simulate more than one period
  double max_wake_latency_s = 0.0;       ///< longest delay of a wake-up past its deadline
  std::uint64_t frames_sent = 0;         ///< datagrams handed to the kernel (duplicates included)
  std::uint64_t frames_unaddressed = 0;  ///< frames not sent: no host has commanded yet
  std::uint64_t frames_dropped = 0;
  std::uint64_t frames_corrupted = 0;
  std::uint64_t frames_duplicated = 0;
  std::uint64_t frames_delayed = 0;
  std::uint64_t commands_received = 0;                 ///< valid command frames
  std::uint64_t commands_rejected = 0;                 ///< datagrams that failed to decode
  std::array<std::uint64_t, 3> commands_by_mode{};     ///< disabled, torque, safe
  std::array<double, kMaxJoints> max_abs_torque_nm{};  ///< over all torque-mode commands received (raw)
  std::uint64_t damped_periods = 0;            ///< periods in safe mode with a damping gain > 0 (τ = −d·θ')
  double last_safe_damping_nms = 0.0;          ///< gain of the newest safe command received
  double t_s = 0.0;                            ///< robot time now
  double t_enabled_s = -1.0;                   ///< robot time of the first torque command
  double t_died_s = -1.0;                      ///< robot time of death
  std::int64_t died_ns = 0;                    ///< CLOCK_MONOTONIC at death
  std::int64_t first_safe_after_death_ns = 0;  ///< CLOCK_MONOTONIC when a safe command first arrived after death
  std::uint64_t safe_after_death = 0;
  bool sim_fault = false;  ///< the simulator reported a fault (frames carry the power fault bit)
  bool realtime = false;   ///< the loop ran under SCHED_FIFO
};

/// Parse "HOST:PORT" and check every option; throws ConfigError naming the option and the fix.
void validate_emulator_options(const EmulatorOptions& options, const RobotModel& model);

class Emulator {
 public:
  /// Creates and resets the scenario's (simulator) backend through @p registry and binds the
  /// socket. Throws ConfigError / PluginError / std::runtime_error.
  Emulator(const Scenario& scenario, const PluginRegistry& registry, EmulatorOptions options);
  ~Emulator();
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;

  std::uint16_t port() const noexcept;
  /// Run on the calling thread until @p stop is set, stop() is called, or the robot dies.
  void run(const std::atomic<bool>* stop = nullptr) noexcept;
  /// Run on an own thread; stop() or the destructor joins it.
  void start();
  void stop() noexcept;
  bool running() const noexcept;
  EmulatorStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace zmpctl
