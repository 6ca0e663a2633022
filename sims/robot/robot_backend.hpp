#pragma once
// The robot backend: the real robot's I/O computer over UDP (docs/robot_protocol.md), behind
// the same Backend interface as the simulators. It calibrates raw readings, checks every
// sensor before any torque is enabled (the dry read), drops stale / duplicated /
// out-of-order / corrupt frames and counts them, enforces torque and joint-angle limits on
// every command, and has a watchdog. read / write / advance never block, allocate or throw;
// the runner paces the loop on a steady clock (realtime() is true).
#include <array>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>

#include "robot_params.hpp"
#include "zmpctl/backend.hpp"
#include "zmpctl/robot/protocol.hpp"

namespace zmpctl::robot {

/// Link counters, for tests and summary.json (backend.warnings carries them as
/// "robot_stats: {json}").
struct RobotStats {
  std::uint64_t received = 0;    ///< datagrams read from the socket
  std::uint64_t accepted = 0;    ///< decoded, newer than the last, used (or superseded)
  std::uint64_t superseded = 0;  ///< accepted, but a newer one arrived in the same read
  std::uint64_t corrupt = 0;     ///< rejected by the decoder (any reason below)
  std::array<std::uint64_t, static_cast<std::size_t>(wire::DecodeError::kCount)> corrupt_by_reason{};
  std::uint64_t oversized = 0;     ///< longer than any frame (counted in corrupt as bad_length)
  std::uint64_t wrong_shape = 0;   ///< valid frame, but joint / cell counts differ from the model
  std::uint64_t foreign = 0;       ///< from another address than the robot's
  std::uint64_t duplicate = 0;     ///< same sequence as the last accepted
  std::uint64_t out_of_order = 0;  ///< older sequence than the last accepted
  std::uint64_t stale = 0;         ///< newer sequence but the robot clock did not advance
  std::uint64_t lost = 0;          ///< sequence numbers skipped between accepted frames (never arrived)
  std::uint64_t commands_sent = 0;
  std::uint64_t send_errors = 0;
  std::uint64_t torque_clamps = 0;  ///< commands with at least one torque clamped to its limit
  std::uint64_t safe_commands = 0;  ///< commands sent in safe mode
  std::uint64_t stale_reads = 0;    ///< read() calls with no new frame since the last
  std::uint64_t watchdog_trips = 0;
  std::uint64_t dropped() const noexcept { return corrupt + wrong_shape + foreign + duplicate + out_of_order + stale; }
};

class RobotBackend final : public Backend {
 public:
  explicit RobotBackend(const nlohmann::json& params);
  ~RobotBackend() override;  // sends the safe command
  RobotBackend(const RobotBackend&) = delete;
  RobotBackend& operator=(const RobotBackend&) = delete;

  const RobotStats& robot_stats() const noexcept { return stats_; }
  std::uint16_t local_port() const noexcept { return socket_.local_port(); }

 private:
  // Hardware has no physics step (the base's physics_step_s() is 0): the runner's control
  // period is the loop period, and realtime() is true. Every command sent is recorded
  // (record_applied) in the host's convention: the clamped torques, or in safe mode the damping
  // torque −d·θ' the robot applies at the newest measured velocity (what the host can know of
  // it), mode safe; the runner logs that.

  /// Checks the model against the calibration and limits; opens nothing (validate calls it).
  void do_load() override;
  /// Binds the UDP socket (params bind).
  void do_activate() override;
  /// The dry read: dry_read_frames plausible frames while sending `disabled`; throws
  /// std::runtime_error naming the faulty sensor otherwise (the run does not start).
  void do_reset(const InitialState& initial) override;
  Status do_read(SensorFrame& frame) noexcept override;
  Status do_write(const ActuatorCommand& command, const ContactRequest& contacts) noexcept override;
  /// Never sleeps (the runner paces): drains the socket and checks the watchdog.
  Status do_step(double dt_s) noexcept override;
  BackendInfo do_describe() const override;

  enum class Fault : std::uint8_t { watchdog, robot_fault_bits, joint_limit };
  /// Read every waiting datagram; returns true if a new frame was accepted (newest in rx_).
  bool drain(std::int64_t now_ns) noexcept;
  void calibrate(const wire::SensorMessage& m, SensorFrame& out) const noexcept;
  void send_command(wire::CommandMode mode, const std::array<double, kMaxJoints>& tau_raw) noexcept;
  void send_safe() noexcept;
  void note_safe() noexcept;  // applied_ = the safe command at the newest measurement
  /// Latch the first fault (its message formatted now, in the base's buffer) and send the safe command.
  void trip(Fault f, Status s) noexcept;
  bool watchdog_expired(std::int64_t now_ns) noexcept;

  RobotParams params_;
  wire::Endpoint robot_;
  wire::Endpoint bind_;
  wire::UdpSocket socket_;
  std::size_t nj_ = 0, nc_ = 0;
  std::array<EncoderCalibration, kMaxJoints> enc_{};
  std::array<CellCalibration, kMaxCells> cell_{};
  std::array<double, kMaxJoints> tau_limit_{};
  std::array<double, kMaxJoints> theta_min_{}, theta_max_{};
  double weight_n_ = 0.0;

  // Per-tick state (fixed buffers).
  std::array<std::uint8_t, wire::kMaxDatagramBytes> rx_buffer_{};
  std::array<std::uint8_t, wire::kMaxCommandFrameBytes> tx_buffer_{};
  wire::SensorMessage rx_{};  // newest accepted message
  SensorFrame latest_{};      // rx_ calibrated
  bool have_frame_ = false;
  std::uint32_t last_sequence_ = 0;
  std::uint64_t last_timestamp_us_ = 0;
  std::uint64_t sequence64_ = 0;  // unwrapped wire sequence
  std::int64_t last_rx_ns_ = 0;   // steady clock at the newest accepted frame
  std::uint32_t tx_sequence_ = 0;
  double safe_damping_nms_ = 0.0;  // gain of the last command written (actuator.safe_mode)
  ActuatorCommand applied_{};      // the last command sent, host convention (recorded in the base)
  bool enabled_once_ = false;      // a torque command was sent
  RobotStats stats_{};

  // What trip() formats into the fault message (the base latches the fault itself).
  double fault_age_s_ = 0.0;
  std::uint32_t fault_bits_ = 0;
  std::size_t fault_joint_ = 0;
  double fault_value_ = 0.0;
};

}  // namespace zmpctl::robot
