#include "robot_backend.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "zmpctl/clock.hpp"
#include "zmpctl/error.hpp"

namespace zmpctl::robot {

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// Names of the sensors whose fault bits are set (set-up path only).
std::string fault_names(std::uint32_t bits, const RobotModel& m) {
  std::string s;
  auto add = [&](const std::string& x) { s += (s.empty() ? "" : ", ") + x; };
  for (std::size_t j = 0; j < kMaxJoints; ++j)
    if (bits & (wire::kFaultEncoder0 << j))
      add("encoder '" + (j < m.joints().size() ? m.joints()[j].name : std::to_string(j)) + "'");
  for (std::size_t k = 0; k < kMaxCells; ++k)
    if (bits & (wire::kFaultCell0 << k))
      add("load cell '" + (k < m.load_cells().size() ? m.load_cells()[k].name : std::to_string(k)) + "'");
  if (bits & wire::kFaultDrive) add("a drive");
  if (bits & wire::kFaultPower) add("power");
  return s.empty() ? "unknown bits" : s;
}

}  // namespace

RobotBackend::RobotBackend(const nlohmann::json& params)
    : Backend({"robot", true}),
      params_(parse_params(params)),
      robot_(wire::parse_endpoint(params_.address)),
      bind_(wire::parse_endpoint(params_.bind)) {}

RobotBackend::~RobotBackend() {
  if (socket_.is_open() && stage() == BackendStage::ready) send_safe();
}

void RobotBackend::do_load() {
  const RobotModel& model = this->model();
  const Environment& environment = this->environment();
  nj_ = model.joints().size();
  nc_ = model.load_cells().size();
  IssueList issues;
  auto unknown = [&](const std::string& pointer, const std::string& name, const std::vector<std::string>& names,
                     const char* what) {
    const std::string near = did_you_mean(name, names);
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    issues.add({"", "/backends/robot" + pointer, std::string("unknown ") + what, "one of: " + list, "\"" + name + "\"",
                near.empty() ? "" : "did you mean \"" + near + "\"?"});
  };
  const auto joints = model.joint_names();
  const auto cells = model.cell_names();
  for (const auto& [name, cal] : params_.encoders) {
    const std::size_t j = model.joint_index(name);
    if (j == RobotModel::npos) unknown("/calibration/encoders/" + name, name, joints, "joint");
    else enc_[j] = cal;
  }
  for (const auto& [name, cal] : params_.cells) {
    const std::size_t k = model.cell_index(name);
    if (k == RobotModel::npos) unknown("/calibration/load_cells/" + name, name, cells, "load cell");
    else cell_[k] = cal;
  }
  for (std::size_t j = 0; j < nj_; ++j) {
    tau_limit_[j] = model.joints()[j].torque_limit_nm;
    theta_min_[j] = model.joints()[j].angle_min_rad;
    theta_max_[j] = model.joints()[j].angle_max_rad;
  }
  for (const auto& [name, v] : params_.torque_limit_nm) {
    const std::size_t j = model.joint_index(name);
    if (j == RobotModel::npos) unknown("/torque_limit_nm/" + name, name, joints, "joint");
    else tau_limit_[j] = v;
  }
  for (const auto& [name, v] : params_.joint_limits_rad) {
    const std::size_t j = model.joint_index(name);
    if (j == RobotModel::npos) unknown("/joint_limits_rad/" + name, name, joints, "joint");
    else {
      theta_min_[j] = v.first;
      theta_max_[j] = v.second;
    }
  }
  for (std::size_t j = 0; j < nj_; ++j)
    if (!std::isfinite(tau_limit_[j]))
      issues.add({"", "/backends/robot/torque_limit_nm/" + model.joints()[j].name,
                  "a real robot needs a finite torque limit on every joint", "a limit in N m",
                  "none (the model gives no torque_limit_nm)",
                  "add backends.robot.torque_limit_nm." + model.joints()[j].name +
                      " or torque_limit_nm in the robot description"});
  issues.throw_if_any();
  weight_n_ = model.total_mass_kg() * environment.gravity_mps2;
  if (params_.load_cell_max_n == 0.0) params_.load_cell_max_n = 4.0 * weight_n_;
}

void RobotBackend::do_activate() {
  if (!socket_.is_open()) socket_ = wire::UdpSocket(bind_);
}

void RobotBackend::calibrate(const wire::SensorMessage& m, SensorFrame& out) const noexcept {
  out.t_s = static_cast<double>(m.timestamp_us) * 1e-6;
  out.sequence = sequence64_;
  out.theta_rad.fill(0.0);
  out.theta_dot_radps.fill(0.0);
  out.cell_force_n.fill(0.0);
  for (std::size_t j = 0; j < nj_; ++j) {
    out.theta_rad[j] = enc_[j].direction * (m.angle_rad[j] - enc_[j].zero_rad);
    out.theta_dot_radps[j] = enc_[j].direction * m.velocity_radps[j];
  }
  for (std::size_t k = 0; k < nc_; ++k)
    out.cell_force_n[k] = cell_[k].scale_n_per_unit * (m.cell_raw[k] - cell_[k].zero);
  out.status = m.faults != 0 ? kSensorFault : kSensorOk;
}

bool RobotBackend::drain(std::int64_t t_ns) noexcept {
  bool got = false;
  wire::SensorMessage m;
  for (int guard = 0; guard < 4096; ++guard) {  // bounded: a flood cannot hold the tick forever
    sockaddr_in from{};
    const long n = socket_.receive(rx_buffer_, from);
    if (n <= 0) break;
    ++stats_.received;
    if (!wire::same_endpoint(from, robot_.address)) {
      ++stats_.foreign;
      continue;
    }
    wire::DecodeError e;
    if (static_cast<std::size_t>(n) > rx_buffer_.size()) {
      ++stats_.oversized;
      e = wire::DecodeError::bad_length;
    } else {
      e = wire::decode(std::span<const std::uint8_t>(rx_buffer_.data(), static_cast<std::size_t>(n)), m);
    }
    if (e != wire::DecodeError::ok) {
      ++stats_.corrupt;
      ++stats_.corrupt_by_reason[static_cast<std::size_t>(e)];
      continue;
    }
    if (m.joints != nj_ || m.cells != nc_) {
      ++stats_.wrong_shape;
      continue;
    }
    if (have_frame_) {
      const std::int32_t d = wire::sequence_diff(m.sequence, last_sequence_);
      if (d == 0) {
        ++stats_.duplicate;
        continue;
      }
      if (d < 0) {
        ++stats_.out_of_order;
        continue;
      }
      if (m.timestamp_us <= last_timestamp_us_) {
        ++stats_.stale;
        continue;
      }
      sequence64_ += static_cast<std::uint64_t>(d);
      stats_.lost += static_cast<std::uint64_t>(d - 1);
    } else {
      sequence64_ = m.sequence;
    }
    if (got) ++stats_.superseded;
    ++stats_.accepted;
    got = true;
    have_frame_ = true;
    last_sequence_ = m.sequence;
    last_timestamp_us_ = m.timestamp_us;
    last_rx_ns_ = t_ns;
    rx_ = m;
  }
  if (got) calibrate(rx_, latest_);
  return got;
}

void RobotBackend::send_command(wire::CommandMode mode, const std::array<double, kMaxJoints>& tau_raw) noexcept {
  wire::CommandMessage c;
  c.sequence = ++tx_sequence_;
  c.ack_sequence = have_frame_ ? last_sequence_ : 0u;
  c.flags = have_frame_ ? wire::kCommandAckValid : 0u;
  c.safe_damping_nms = safe_damping_nms_;
  c.mode = mode;
  c.joints = static_cast<std::uint8_t>(nj_);
  c.torque_nm = tau_raw;
  const std::size_t n = wire::encode(c, tx_buffer_);
  if (n != 0 && socket_.send(std::span<const std::uint8_t>(tx_buffer_.data(), n), robot_.address))
    ++stats_.commands_sent;
  else ++stats_.send_errors;
  if (mode == wire::CommandMode::safe) ++stats_.safe_commands;
}

void RobotBackend::send_safe() noexcept {
  const std::array<double, kMaxJoints> zero{};
  for (int i = 0; i < params_.safe_repeats; ++i) send_command(wire::CommandMode::safe, zero);
  note_safe();
}

void RobotBackend::note_safe() noexcept {
  // What the robot does in safe mode (docs/robot_protocol.md): τ = −d·θ', within its limits.
  applied_.mode = ActuatorMode::safe;
  applied_.safe_damping_nms = safe_damping_nms_;
  applied_.tau_nm.fill(0.0);
  for (std::size_t j = 0; j < nj_; ++j) {
    const double v = latest_.theta_dot_radps[j];
    if (std::isfinite(v)) applied_.tau_nm[j] = std::clamp(-safe_damping_nms_ * v, -tau_limit_[j], tau_limit_[j]);
  }
  record_applied(applied_);
}

void RobotBackend::trip(Fault f, Status s) noexcept {
  if (fault() != Status::ok) return;  // the first fault is the one reported
  const auto sequence = static_cast<unsigned long long>(sequence64_);
  char message[320];
  switch (f) {
    case Fault::watchdog:
      std::snprintf(message, sizeof message,
                    "watchdog: no valid sensor frame from %s for %.1f ms (limit %.1f ms); last good frame #%llu at "
                    "robot time %.4f s; safe mode commanded",
                    robot_.text.c_str(), fault_age_s_ * 1e3, params_.watchdog_s * 1e3, sequence, latest_.t_s);
      break;
    case Fault::robot_fault_bits:
      std::snprintf(message, sizeof message,
                    "the robot reports fault bits 0x%08x in frame #%llu (bit j: encoder j, 8+k: load cell k, 16: "
                    "drive, 17: power); safe mode commanded",
                    fault_bits_, sequence);
      break;
    case Fault::joint_limit:
      std::snprintf(message, sizeof message,
                    "joint '%s' at %.4f rad outside its limits [%.4g, %.4g] rad; safe mode commanded",
                    fault_joint_ < nj_ ? model().joints()[fault_joint_].name.c_str() : "?", fault_value_,
                    theta_min_[fault_joint_], theta_max_[fault_joint_]);
      break;
  }
  (void)latch_fault(s, message);
  send_safe();
}

bool RobotBackend::watchdog_expired(std::int64_t t_ns) noexcept {
  const double age_s = static_cast<double>(t_ns - last_rx_ns_) * 1e-9;
  if (age_s <= params_.watchdog_s) return false;
  if (fault() == Status::ok) {
    ++stats_.watchdog_trips;
    fault_age_s_ = age_s;
    trip(Fault::watchdog, Status::timeout);
  }
  return true;
}

void RobotBackend::do_reset(const InitialState& initial) {
  if (!socket_.is_open()) throw std::logic_error("robot: reset() called before activate() (no UDP socket bound)");
  const RobotModel& m = model();
  have_frame_ = false;
  enabled_once_ = false;
  applied_ = ActuatorCommand{};
  record_applied(applied_);  // nothing sent yet: the drives are off
  stats_ = RobotStats{};

  const std::size_t need = static_cast<std::size_t>(params_.dry_read_frames);
  std::vector<SensorFrame> frames;
  frames.reserve(need);
  const std::array<double, kMaxJoints> zero{};
  const std::int64_t t0 = monotonic_ns();
  const auto deadline = t0 + static_cast<std::int64_t>(params_.dry_read_timeout_s * 1e9);
  std::int64_t last_send = 0;
  std::string problem;
  while (frames.size() < need && monotonic_ns() < deadline) {
    // `disabled` keeps the robot's drives off and tells the I/O computer where to stream to;
    // one per frame received, and every 5 ms while nothing comes.
    const std::int64_t t = monotonic_ns();
    if (t - last_send > 5'000'000) {
      send_command(wire::CommandMode::disabled, zero);
      last_send = t;
    }
    (void)socket_.wait_readable(0.005);
    if (!drain(monotonic_ns())) continue;
    send_command(wire::CommandMode::disabled, zero);
    last_send = monotonic_ns();
    frames.push_back(latest_);
    if (rx_.faults != 0) {
      char hex[16];
      std::snprintf(hex, sizeof hex, "0x%08x", rx_.faults);
      problem = "the robot reports faults " + std::string(hex) + " (" + fault_names(rx_.faults, m) + ")";
      break;
    }
  }
  const std::string head = "robot " + robot_.text + ": refusing to start: ";
  if (!problem.empty()) throw std::runtime_error(head + problem);
  if (frames.size() < need) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "only %zu of %zu sensor frames within %.3g s (%llu datagrams received, %llu corrupt, %llu from other "
                  "addresses, %llu of the wrong shape)",
                  frames.size(), need, params_.dry_read_timeout_s, static_cast<unsigned long long>(stats_.received),
                  static_cast<unsigned long long>(stats_.corrupt), static_cast<unsigned long long>(stats_.foreign),
                  static_cast<unsigned long long>(stats_.wrong_shape));
    throw std::runtime_error(head + buf + "; is the robot (or `zmpctl emulate CONFIG --listen " + robot_.text +
                             "`) running and reachable?");
  }
  const std::string n_frames = std::to_string(need) + " frames";
  // Encoders: finite, within the joint limits, plausible speed, near the scenario's start.
  for (std::size_t j = 0; j < nj_; ++j) {
    const std::string name = "encoder '" + m.joints()[j].name + "'";
    for (const SensorFrame& f : frames) {
      if (!std::isfinite(f.theta_rad[j]) || !std::isfinite(f.theta_dot_radps[j]))
        throw std::runtime_error(head + name + " reads a non-finite value (dead?)");
      if (f.theta_rad[j] < theta_min_[j] || f.theta_rad[j] > theta_max_[j])
        throw std::runtime_error(head + name + " reads " + fmt("%.4f", f.theta_rad[j]) + " rad, outside its limits [" +
                                 fmt("%.4g", theta_min_[j]) + ", " + fmt("%.4g", theta_max_[j]) +
                                 "] rad (calibration zero_rad / direction?)");
      if (std::abs(f.theta_dot_radps[j]) > params_.max_joint_speed_radps)
        throw std::runtime_error(head + name + " reads " + fmt("%.4g", f.theta_dot_radps[j]) +
                                 " rad/s at rest (limit " + fmt("%.4g", params_.max_joint_speed_radps) + ")");
    }
    const double dev = frames.back().theta_rad[j] - initial.theta_rad[j];
    if (std::abs(dev) > params_.initial_tolerance_rad)
      throw std::runtime_error(
          head + "joint '" + m.joints()[j].name + "' is at " + fmt("%.4f", frames.back().theta_rad[j]) +
          " rad, the scenario starts at " + fmt("%.4f", initial.theta_rad[j]) + " rad (tolerance " +
          fmt("%.3g", params_.initial_tolerance_rad) + " rad): place the robot in its initial posture");
  }
  // Load cells: finite, in range, not stuck; the total carries the robot's weight.
  double total = 0.0;
  for (std::size_t k = 0; k < nc_; ++k) {
    const std::string name = "load cell '" + m.load_cells()[k].name + "'";
    double lo = frames.front().cell_force_n[k], hi = lo;
    for (const SensorFrame& f : frames) {
      const double v = f.cell_force_n[k];
      if (!std::isfinite(v)) throw std::runtime_error(head + name + " reads a non-finite value (dead?)");
      if (std::abs(v) > params_.load_cell_max_n)
        throw std::runtime_error(head + name + " reads " + fmt("%.3f", v) + " N, beyond the plausible " +
                                 fmt("%.4g", params_.load_cell_max_n) + " N (calibration scale? overload?)");
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      total += v;
    }
    // A live cell always shows some noise; the same value in every frame is a dead or stuck one.
    if (need > 1 && lo == hi)
      throw std::runtime_error(head + name + " reads " + fmt("%.3f", lo) + " N in all " + n_frames +
                               (std::abs(lo) < 1e-3 ? " (dead?)" : " (stuck?)"));
  }
  total /= static_cast<double>(frames.size());
  const double expected = weight_n_ * std::cos(environment().slope_rad);
  if (std::abs(total - expected) > params_.weight_tolerance * weight_n_)
    throw std::runtime_error(head + "the load cells carry " + fmt("%.3f", total) + " N in total, the robot weighs " +
                             fmt("%.3f", expected) + " N (is it standing on the ground? load-cell calibration?)");
}

Status RobotBackend::do_read(SensorFrame& frame) noexcept {
  const std::int64_t t = monotonic_ns();
  const bool fresh = drain(t);
  frame = latest_;
  if (!fresh) {
    frame.status |= kSensorStale;
    ++stats_.stale_reads;
  }
  if (fresh && rx_.faults != 0 && fault() == Status::ok) {
    fault_bits_ = rx_.faults;
    trip(Fault::robot_fault_bits, Status::sensor_fault);
  }
  (void)watchdog_expired(t);
  return fault();
}

Status RobotBackend::do_write(const ActuatorCommand& command, const ContactRequest& contacts) noexcept {
  (void)contacts;  // a real robot's feet are never welded
  applied_.t_s = command.t_s;
  if (std::isfinite(command.safe_damping_nms) && command.safe_damping_nms >= 0.0)
    safe_damping_nms_ = command.safe_damping_nms;
  // Angle limits on the newest measurement: outside, the robot goes to its safe mode.
  for (std::size_t j = 0; j < nj_ && fault() == Status::ok; ++j) {
    const double th = latest_.theta_rad[j];
    if (!(th >= theta_min_[j] && th <= theta_max_[j])) {
      fault_joint_ = j;
      fault_value_ = th;
      trip(Fault::joint_limit, Status::runaway);
    }
  }
  if (fault() != Status::ok || command.mode == ActuatorMode::safe) {
    const std::array<double, kMaxJoints> zero{};
    send_command(wire::CommandMode::safe, zero);
    note_safe();
    return fault();
  }
  std::array<double, kMaxJoints> raw{};
  Status s = Status::ok;
  const bool torque = command.mode == ActuatorMode::torque;
  bool clamped = false;
  for (std::size_t j = 0; j < nj_ && torque; ++j) {
    double tau = command.tau_nm[j];  // finite: the base replaced a non-finite torque by 0
    if (tau > tau_limit_[j] || tau < -tau_limit_[j]) {
      tau = std::clamp(tau, -tau_limit_[j], tau_limit_[j]);
      clamped = true;
    }
    raw[j] = enc_[j].direction * tau;
  }
  if (clamped) {
    ++stats_.torque_clamps;
    s = Status::limit_clamped;
  }
  enabled_once_ = enabled_once_ || torque;
  send_command(torque ? wire::CommandMode::torque : wire::CommandMode::disabled, raw);
  applied_.mode = torque ? ActuatorMode::torque : ActuatorMode::disabled;
  applied_.safe_damping_nms = safe_damping_nms_;
  for (std::size_t j = 0; j < kMaxJoints; ++j) applied_.tau_nm[j] = j < nj_ ? enc_[j].direction * raw[j] : 0.0;
  record_applied(applied_);
  return s;
}

Status RobotBackend::do_step(double dt_s) noexcept {
  (void)dt_s;
  // Look at the socket first: the watchdog is about frames received, and the runner may have
  // been busy (e.g. mlockall at start) while they queued up.
  const std::int64_t t = monotonic_ns();
  (void)drain(t);
  (void)watchdog_expired(t);
  return fault();
}

BackendInfo RobotBackend::do_describe() const {
  BackendInfo info;
  info.name = "robot";
  info.engine = "robot over UDP";
  info.engine_version = "protocol " + std::to_string(wire::kProtocolVersion) + ", " + robot_.text;
  info.capabilities = string_list(kCapabilities);
  // The environment is the floor the robot stands on (or the world `zmpctl emulate` builds from
  // the same scenario): accepted, never set by this backend, and flagged below when not default.
  info.honoured = {"slope_rad", "gravity_mps2", "external_force_n", "external_force_link", "friction"};
  if (stage() != BackendStage::created) {
    for (const Link& l : model().links()) {
      info.links.push_back({l.name, l.mass_kg, l.inertia_kgm2, l.com_m});
    }
    summarise_mass(info);
    for (const LoadCell& c : model().load_cells()) info.cells.push_back({c.name, c.position_m});
    if (environment().slope_rad != 0.0)
      info.warnings.push_back("environment.slope_rad = " + fmt("%.4g", environment().slope_rad) +
                              " is not set by the robot backend: it must be the real floor's");
  }
  const RobotStats& s = stats_;
  info.counters = {{"frames_received", s.received},         {"frames_accepted", s.accepted},
                   {"frames_superseded", s.superseded},     {"frames_dropped", s.dropped()},
                   {"frames_corrupt", s.corrupt},           {"frames_oversized", s.oversized},
                   {"frames_wrong_shape", s.wrong_shape},   {"frames_foreign", s.foreign},
                   {"frames_duplicate", s.duplicate},       {"frames_lost", s.lost},
                   {"frames_out_of_order", s.out_of_order}, {"frames_stale", s.stale},
                   {"stale_reads", s.stale_reads},          {"commands_sent", s.commands_sent},
                   {"send_errors", s.send_errors},          {"torque_clamps", s.torque_clamps},
                   {"safe_commands", s.safe_commands},      {"watchdog_trips", s.watchdog_trips}};
  for (std::size_t r = 1; r < s.corrupt_by_reason.size(); ++r)
    info.counters.emplace_back(std::string("frames_") + wire::to_string(static_cast<wire::DecodeError>(r)),
                               s.corrupt_by_reason[r]);
  if (s.dropped() > 0)
    info.warnings.push_back("robot link: " + std::to_string(s.dropped()) + " of " + std::to_string(s.received) +
                            " sensor frames dropped (" + std::to_string(s.corrupt) + " corrupt, " +
                            std::to_string(s.duplicate) + " duplicate, " + std::to_string(s.out_of_order) +
                            " out of order, " + std::to_string(s.stale) + " stale); see backend.counters");
  return info;
}

}  // namespace zmpctl::robot
