#include "zmpctl/robot/emulator.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <ctime>
#include <mutex>
#include <pthread.h>
#include <sched.h>
#include <thread>

#include "zmpctl/backend.hpp"
#include "zmpctl/clock.hpp"
#include "zmpctl/host/counter_random.hpp"
#include "zmpctl/host/run_setup.hpp"
#include "zmpctl/robot/protocol.hpp"

namespace zmpctl {

namespace {

/// The per-frame random stream is a pure function of (seed, frame, draw) (counter_random.hpp), so
/// the same frames are dropped / corrupted whatever the timing; 64 draws are reserved per frame.
constexpr std::uint64_t kDrawsPerFrame = 64;
double uniform(std::uint64_t seed, std::uint64_t frame, std::uint64_t draw) noexcept {
  return counter_random::uniform(seed, frame, draw, kDrawsPerFrame);
}
double gaussian(std::uint64_t seed, std::uint64_t frame, std::uint64_t draw) noexcept {
  return counter_random::gaussian(seed, frame, draw, kDrawsPerFrame);
}

ConfigIssue option_issue(const std::string& option, const std::string& message, const std::string& expected,
                         const std::string& found, const std::string& hint = "") {
  return ConfigIssue{"zmpctl emulate", option, message, expected, found, hint};
}

double json_number(const nlohmann::json& j, const char* key, double fallback) {
  return j.is_object() && j.contains(key) && j.at(key).is_number() ? j.at(key).get<double>() : fallback;
}

}  // namespace

void validate_emulator_options(const EmulatorOptions& o, const RobotModel& model) {
  IssueList issues;
  try {
    (void)wire::parse_endpoint(o.listen);
  } catch (const std::invalid_argument& e) {
    issues.add(option_issue("--listen", "bad address", "HOST:PORT", "\"" + o.listen + "\"", e.what()));
  }
  auto prob = [&](const char* name, double p) {
    if (!(p >= 0.0 && p <= 1.0))
      issues.add(option_issue(name, "not a probability", "a number in [0, 1] (0.05 = 5 %)", std::to_string(p)));
  };
  prob("--drop", o.drop);
  prob("--corrupt", o.corrupt);
  prob("--duplicate", o.duplicate);
  auto nonneg = [&](const char* name, double v, const char* unit) {
    if (!(v >= 0.0) || !std::isfinite(v))
      issues.add(option_issue(name, "out of range", std::string("a finite number >= 0 in ") + unit, std::to_string(v)));
  };
  nonneg("--delay-ms", o.delay_s * 1e3, "ms");
  nonneg("--jitter-ms", o.jitter_s * 1e3, "ms");
  nonneg("--cell-noise-n", o.cell_noise_n, "N");
  if (!(o.command_timeout_s > 0.0))
    issues.add(option_issue("--command-timeout-ms", "out of range", "a time > 0", std::to_string(o.command_timeout_s)));
  if (o.die_after_s == 0.0 || !std::isfinite(o.die_after_s))
    issues.add(
        option_issue("--die-after-s", "out of range", "a time > 0 in s (robot time)", std::to_string(o.die_after_s)));
  for (const auto& c : o.dead_cells)
    if (model.cell_index(c) == RobotModel::npos) {
      const std::string near = did_you_mean(c, model.cell_names());
      std::string list;
      for (const auto& n : model.cell_names()) list += (list.empty() ? "" : ", ") + n;
      issues.add(option_issue("--dead-cell", "unknown load cell", "one of: " + list, "\"" + c + "\"",
                              near.empty() ? "" : "did you mean \"" + near + "\"?"));
    }
  issues.throw_if_any();
}

struct Emulator::Impl {
  Scenario scenario;
  EmulatorOptions options;
  PluginPtr<Backend> sim;
  wire::UdpSocket socket;
  std::size_t nj = 0, nc = 0;
  double period_s = 1e-3, physics_s = 1e-4;
  std::size_t substeps = 1;
  InitialState initial{};
  std::array<double, kMaxJoints> direction{}, zero_rad{};
  std::array<double, kMaxCells> scale{}, cell_zero{};
  std::array<bool, kMaxCells> dead{};
  double hold_kp = 0.0, hold_kd = 0.0;
  std::array<double, kMaxJoints> quantum_rad{};  // the encoder's count at the joint, 0: exact

  // Loop state (fixed buffers).
  SensorFrame frame{};
  ActuatorCommand applied{};
  ContactRequest contacts{};
  wire::CommandMessage command{};
  bool have_command = false;
  std::int64_t command_ns = 0;
  sockaddr_in peer{};
  bool have_peer = false;
  bool enabled = false;
  bool dead_now = false;
  std::uint32_t tx_sequence = 0;
  std::array<std::uint8_t, wire::kMaxDatagramBytes> rx{}, tx{};
  struct Pending {
    std::int64_t due_ns = 0;
    std::size_t size = 0;
    std::array<std::uint8_t, wire::kMaxSensorFrameBytes> bytes{};
  };
  static constexpr std::size_t kQueue = 1024;
  std::array<Pending, kQueue> queue{};  // delayed frames; size == 0 marks a free slot
  EmulatorStats st{};

  mutable std::mutex mutex;
  EmulatorStats published{};
  std::atomic<bool> stop_requested{false};
  std::atomic<bool> is_running{false};
  std::thread thread;

  void publish() noexcept {
    std::lock_guard<std::mutex> lock(mutex);
    published = st;
  }

  void drain_commands(std::int64_t t_ns) noexcept {
    for (int guard = 0; guard < 4096; ++guard) {
      sockaddr_in from{};
      const long n = socket.receive(rx, from);
      if (n <= 0) return;
      wire::CommandMessage c;
      if (static_cast<std::size_t>(n) > rx.size() ||
          wire::decode(std::span<const std::uint8_t>(rx.data(), static_cast<std::size_t>(n)), c) !=
              wire::DecodeError::ok ||
          c.joints != nj) {
        ++st.commands_rejected;
        continue;
      }
      ++st.commands_received;
      ++st.commands_by_mode[static_cast<std::size_t>(c.mode)];
      if (c.mode == wire::CommandMode::torque) {
        for (std::size_t j = 0; j < nj; ++j)
          st.max_abs_torque_nm[j] = std::max(st.max_abs_torque_nm[j], std::abs(c.torque_nm[j]));
        if (!enabled) st.t_enabled_s = st.t_s;
        enabled = true;
      }
      if (c.mode == wire::CommandMode::safe) st.last_safe_damping_nms = c.safe_damping_nms;
      if (dead_now) {
        if (c.mode == wire::CommandMode::safe) {
          if (st.first_safe_after_death_ns == 0) st.first_safe_after_death_ns = t_ns;
          ++st.safe_after_death;
        }
        continue;
      }
      // Newest by sequence wins; the robot streams to whoever commands it.
      if (!have_command || wire::sequence_diff(c.sequence, command.sequence) > 0) {
        command = c;
        command_ns = t_ns;
        have_command = true;
      }
      peer = from;
      have_peer = true;
    }
  }

  void choose_torques(std::int64_t t_ns) noexcept {
    applied.t_s = st.t_s;
    applied.tau_nm.fill(0.0);
    if (!enabled) {
      // The harness: hold the initial posture.
      applied.mode = ActuatorMode::torque;
      for (std::size_t j = 0; j < nj; ++j)
        applied.tau_nm[j] = hold_kp * (initial.theta_rad[j] - frame.theta_rad[j]) - hold_kd * frame.theta_dot_radps[j];
      return;
    }
    const bool fresh = have_command && static_cast<double>(t_ns - command_ns) * 1e-9 <= options.command_timeout_s;
    if (fresh && command.mode == wire::CommandMode::torque) {
      applied.mode = ActuatorMode::torque;
      for (std::size_t j = 0; j < nj; ++j) applied.tau_nm[j] = direction[j] * command.torque_nm[j];
    } else if (fresh && command.mode == wire::CommandMode::safe && command.safe_damping_nms > 0.0) {
      // Safe mode with damping: τ_raw = −d·θ'_raw per joint, i.e. τ = −d·θ' (direction² = 1).
      applied.mode = ActuatorMode::torque;
      for (std::size_t j = 0; j < nj; ++j) applied.tau_nm[j] = -command.safe_damping_nms * frame.theta_dot_radps[j];
      ++st.damped_periods;
    } else {
      applied.mode = ActuatorMode::disabled;
    }
  }

  void step_period() noexcept {
    if (st.sim_fault) return;
    Status s = Status::ok;
    if (!enabled) {
      // The harness holds the posture with its own servo at the physics step, as a robot's
      // joint servos run far faster than the host's period: held over a 1 ms period the PD is
      // unstable on a light link (K_d T / I > 2 for a leg of the 5-link robot at T = 1 ms).
      for (std::size_t i = 0; i < substeps && (s == Status::ok || s == Status::limit_clamped); ++i) {
        for (std::size_t j = 0; j < nj; ++j)
          applied.tau_nm[j] =
              hold_kp * (initial.theta_rad[j] - frame.theta_rad[j]) - hold_kd * frame.theta_dot_radps[j];
        s = sim->write(applied, contacts);
        if (s == Status::ok || s == Status::limit_clamped) s = sim->advance(physics_s);
        if (s == Status::ok || s == Status::limit_clamped) s = sim->read(frame);
      }
    } else {
      s = sim->write(applied, contacts);
      for (std::size_t i = 0; i < substeps && s == Status::ok; ++i) s = sim->advance(physics_s);
      if (s == Status::ok || s == Status::limit_clamped) s = sim->read(frame);
    }
    if (s != Status::ok && s != Status::limit_clamped) st.sim_fault = true;
  }

  std::size_t encode_frame(std::int64_t t_ns) noexcept {
    wire::SensorMessage m;
    m.sequence = ++tx_sequence;
    m.timestamp_us = static_cast<std::uint64_t>(std::llround(st.t_s * 1e6));
    m.joints = static_cast<std::uint8_t>(nj);
    m.cells = static_cast<std::uint8_t>(nc);
    const bool fresh = have_command && static_cast<double>(t_ns - command_ns) * 1e-9 <= options.command_timeout_s;
    m.status = (applied.mode == ActuatorMode::torque && enabled ? wire::kStatusDrivesEnabled : 0u) |
               (have_command && command.mode == wire::CommandMode::safe ? wire::kStatusSafeMode : 0u) |
               (enabled && !fresh ? wire::kStatusCommandTimeout : 0u);
    m.faults = st.sim_fault ? wire::kFaultPower : 0u;
    for (std::size_t j = 0; j < nj; ++j) {
      double raw = direction[j] * frame.theta_rad[j] + zero_rad[j];
      if (quantum_rad[j] > 0.0) raw = std::round(raw / quantum_rad[j]) * quantum_rad[j];
      m.angle_rad[j] = raw;
      m.velocity_radps[j] = direction[j] * frame.theta_dot_radps[j];
    }
    for (std::size_t k = 0; k < nc; ++k) {
      const double noise =
          options.cell_noise_n > 0.0 ? options.cell_noise_n * gaussian(options.seed, m.sequence, 10 + 2 * k) : 0.0;
      m.cell_raw[k] = dead[k] ? 0.0 : (frame.cell_force_n[k] + noise) / scale[k] + cell_zero[k];
    }
    return wire::encode(m, tx);
  }

  void send_now(const std::uint8_t* bytes, std::size_t n) noexcept {
    if (socket.send(std::span<const std::uint8_t>(bytes, n), peer)) ++st.frames_sent;
  }

  void emit(std::int64_t t_ns) noexcept {
    const std::size_t n = encode_frame(t_ns);
    if (!have_peer) {
      ++st.frames_unaddressed;
      return;
    }
    const std::uint64_t f = tx_sequence;
    const std::uint64_t seed = options.seed;
    if (uniform(seed, f, 0) < options.drop) {
      ++st.frames_dropped;
      return;
    }
    if (uniform(seed, f, 1) < options.corrupt) {
      const auto bit = static_cast<std::size_t>(uniform(seed, f, 2) * static_cast<double>(8 * n)) % (8 * n);
      tx[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
      ++st.frames_corrupted;
    }
    const int copies = uniform(seed, f, 3) < options.duplicate ? 2 : 1;
    if (copies == 2) ++st.frames_duplicated;
    double delay = options.delay_s;
    if (options.jitter_s > 0.0) delay += options.jitter_s * (2.0 * uniform(seed, f, 4) - 1.0);
    for (int c = 0; c < copies; ++c) {
      if (delay <= 0.0) {
        send_now(tx.data(), n);
        continue;
      }
      Pending* slot = nullptr;
      for (auto& q : queue)
        if (q.size == 0) {
          slot = &q;
          break;
        }
      if (!slot) {  // queue full: send now rather than lose the frame silently
        send_now(tx.data(), n);
        continue;
      }
      ++st.frames_delayed;
      slot->due_ns = t_ns + static_cast<std::int64_t>(delay * 1e9);
      slot->size = n;
      std::copy(tx.begin(), tx.begin() + static_cast<long>(n), slot->bytes.begin());
    }
  }

  void flush_due(std::int64_t t_ns) noexcept {
    // Oldest due first, so that equal delays keep the order.
    for (;;) {
      Pending* next = nullptr;
      for (auto& q : queue)
        if (q.size != 0 && q.due_ns <= t_ns && (!next || q.due_ns < next->due_ns)) next = &q;
      if (!next) return;
      send_now(next->bytes.data(), next->size);
      next->size = 0;
    }
  }

  void loop(const std::atomic<bool>* external_stop) noexcept {
    is_running = true;
    // Real-time scheduling for this thread when permitted (restored at the end: run() may be
    // called on the command's main thread).
    int old_policy = SCHED_OTHER;
    sched_param old_param{};
    (void)pthread_getschedparam(pthread_self(), &old_policy, &old_param);
    if (options.realtime_priority > 0) {
      sched_param p{};
      p.sched_priority = std::min(options.realtime_priority, sched_get_priority_max(SCHED_FIFO));
      st.realtime = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
    }
    const std::int64_t period_ns = static_cast<std::int64_t>(std::llround(period_s * 1e9));
    const std::int64_t t0 = monotonic_ns();
    std::uint64_t k = 0;  // periods simulated
    while (!stop_requested.load(std::memory_order_relaxed) &&
           !(external_stop && external_stop->load(std::memory_order_relaxed))) {
      const std::int64_t deadline = t0 + static_cast<std::int64_t>(k + 1) * period_ns;
      sleep_until_ns(deadline);
      const std::int64_t t = monotonic_ns();
      st.max_wake_latency_s = std::max(st.max_wake_latency_s, 1e-9 * static_cast<double>(t - deadline));
      drain_commands(t);
      if (!dead_now) {
        // Keep robot time with wall time: simulate every period that has elapsed (at most 20 per
        // wake-up; beyond that the emulator runs slow rather than in bursts).
        const auto due = static_cast<std::uint64_t>((t - t0) / period_ns);
        std::uint64_t n = due > k ? due - k : 1;
        if (n > 1) ++st.late_wakeups;
        n = std::min<std::uint64_t>(n, 20);
        for (std::uint64_t i = 0; i < n && !dead_now; ++i) {
          choose_torques(t);
          step_period();
          ++k;
          ++st.periods;
          st.t_s = static_cast<double>(k) * period_s;
          if (options.die_after_s > 0.0 && st.t_s >= options.die_after_s - 1e-12) {
            dead_now = true;
            st.t_died_s = st.t_s;
            st.died_ns = monotonic_ns();
            break;
          }
          emit(t);
        }
        flush_due(monotonic_ns());
      } else {
        ++k;
      }
      publish();
      if (dead_now && !options.listen_after_death) break;
    }
    if (st.realtime) (void)pthread_setschedparam(pthread_self(), old_policy, &old_param);
    publish();
    is_running = false;
  }
};

Emulator::Emulator(const Scenario& scenario, const PluginRegistry& registry, EmulatorOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.scenario = scenario;
  m.options = std::move(options);
  const Scenario& sc = m.scenario;
  const RobotModel& model = sc.robot;
  validate_emulator_options(m.options, model);
  m.nj = model.joints().size();
  m.nc = model.load_cells().size();

  m.sim = registry.create_at<Backend>(sc.backend.plugin, sc.backend.params, sc.file, sc.backend.pointer,
                                      sc.backend.pointer);
  if (m.sim->realtime())
    throw ConfigError(option_issue("--backend", "the emulator needs a simulator backend", "a simulator such as ode",
                                   "\"" + sc.backend.plugin + "\" (a real-time backend)",
                                   "pass --backend ode (the emulator plays the robot, backed by a simulation)"));
  m.sim->load(model, sc.environment);
  m.sim->activate();
  m.physics_s = m.sim->physics_step_s();
  m.period_s = sc.run.control_period_s;
  m.substeps = physics_substeps(m.period_s, m.physics_s);
  if (m.substeps == 0)
    throw ConfigError(
        ConfigIssue{sc.file, "/run/control_period_s", "control period is not an integer multiple of the physics step",
                    "a multiple of " + std::to_string(m.physics_s) + " s", std::to_string(m.period_s), ""});

  // The initial posture, as the runner computes it (as written, or balanced from the environment).
  IssueList posture_issues;
  m.initial = initial_posture(sc, posture_issues);
  posture_issues.throw_if_any();
  m.sim->reset(m.initial);
  if (m.sim->read(m.frame) != Status::ok) throw std::runtime_error("emulate: the simulator failed its first read");

  // Raw readings are the inverse of the host's calibration (backends.robot.calibration).
  m.direction.fill(1.0);
  m.scale.fill(1.0);
  const nlohmann::json& doc = sc.resolved;
  nlohmann::json cal = nlohmann::json::object();
  if (doc.contains("backends") && doc["backends"].contains("robot") && doc["backends"]["robot"].is_object() &&
      doc["backends"]["robot"].contains("calibration"))
    cal = doc["backends"]["robot"]["calibration"];
  if (cal.is_object() && cal.contains("encoders") && cal["encoders"].is_object())
    for (auto it = cal["encoders"].begin(); it != cal["encoders"].end(); ++it) {
      const std::size_t j = model.joint_index(it.key());
      if (j == RobotModel::npos) continue;  // the robot backend reports unknown names
      m.direction[j] = json_number(*it, "direction", 1.0) < 0.0 ? -1.0 : 1.0;
      m.zero_rad[j] = json_number(*it, "zero_rad", 0.0);
    }
  if (cal.is_object() && cal.contains("load_cells") && cal["load_cells"].is_object())
    for (auto it = cal["load_cells"].begin(); it != cal["load_cells"].end(); ++it) {
      const std::size_t k = model.cell_index(it.key());
      if (k == RobotModel::npos) continue;
      const double s = json_number(*it, "scale_n_per_unit", 1.0);
      m.scale[k] = s != 0.0 ? s : 1.0;
      m.cell_zero[k] = json_number(*it, "zero", 0.0);
    }
  for (const auto& c : m.options.dead_cells) m.dead[model.cell_index(c)] = true;
  // The encoders sit on the motors (model.hpp Actuator): --encoder-counts counts per motor
  // revolution, a count is 2π/(counts·N) at a joint of gear ratio N (1 without a drive); without
  // the option a robot as built reads with its drives' own encoder_counts_per_rev.
  for (std::size_t j = 0; j < model.joints().size(); ++j) {
    const Joint& joint = model.joints()[j];
    const double n = joint.has_actuator ? joint.actuator.gear_ratio : 1.0;
    const double counts = m.options.encoder_counts_per_rev > 0 ? static_cast<double>(m.options.encoder_counts_per_rev)
                          : joint.has_actuator                 ? joint.actuator.encoder_counts_per_rev
                                                               : 0.0;
    m.quantum_rad[j] = counts > 0.0 ? 2.0 * M_PI / (counts * n) : 0.0;
  }

  // Harness gains: forty times the gravity stiffness M g l of the whole robot, critically damped
  // on its inertia about the ground (l, I from the reference pose).
  double l = 0.0, inertia = 0.0;
  for (const Link& link : model.links()) {
    l = std::max(l, std::hypot(link.com_m.x, link.com_m.y));
    inertia += link.inertia_kgm2 + link.mass_kg * (link.com_m.x * link.com_m.x + link.com_m.y * link.com_m.y);
  }
  m.hold_kp = 40.0 * model.total_mass_kg() * sc.environment.gravity_mps2 * std::max(l, 0.05);
  m.hold_kd = 2.0 * std::sqrt(m.hold_kp * std::max(inertia, 1e-4));

  m.socket = wire::UdpSocket(wire::parse_endpoint(m.options.listen));
}

Emulator::~Emulator() { stop(); }

std::uint16_t Emulator::port() const noexcept { return impl_->socket.local_port(); }

void Emulator::run(const std::atomic<bool>* stop) noexcept { impl_->loop(stop); }

void Emulator::start() {
  if (impl_->thread.joinable()) return;
  impl_->stop_requested = false;
  impl_->is_running = true;
  impl_->thread = std::thread([this] { impl_->loop(nullptr); });
}

void Emulator::stop() noexcept {
  impl_->stop_requested = true;
  if (impl_->thread.joinable()) impl_->thread.join();
}

bool Emulator::running() const noexcept { return impl_->is_running.load(); }

EmulatorStats Emulator::stats() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->published;
}

}  // namespace zmpctl
