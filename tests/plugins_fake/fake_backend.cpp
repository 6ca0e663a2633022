// Test fixture, not a simulator: backend "fake", a robot that stands rigidly in its initial
// posture whatever torques it is given. Joint angles stay at their initial values, velocities
// are zero, and the load cells carry the static weight of the robot, split by statics: the
// vertical forces f_i at the cells x_i with Σ f_i = M g and Σ f_i x_i = M g x_G, least-norm
// (f_i = a + b x_i) when more than two cells make it indeterminate — for two cells that is
// the lever rule. Its results do not depend on the physics step, so its own step-size
// error is exactly zero.
//
// Parameters (for the compare tests' model check): mass_scale multiplies every link mass as
// built (1.01 = a model 1 % heavier than the robot file); contact_offset_m moves the first
// contact point along x; abort_after_s > 0 makes the process abort once the simulated time
// reaches it (an engine crash: no log is written). It honours no environment setting (flat ground, default gravity
// and friction only), so `--set environment.slope_rad=0.1` must be refused by the runner.
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdlib>
#include <span>

#include "zmpctl/backend.hpp"
#include "zmpctl/plugin.hpp"

namespace {

using namespace zmpctl;

class FakeBackend final : public Backend {
 public:
  explicit FakeBackend(const nlohmann::json& p)
      : Backend({"fake", false}),
        step_s_(p.value("physics_step_s", 1e-3)),
        mass_scale_(p.value("mass_scale", 1.0)),
        contact_offset_m_(p.value("contact_offset_m", 0.0)),
        abort_after_s_(p.value("abort_after_s", 0.0)) {}

  // The read / write / step hooks run only between a successful reset and the next load (the
  // base checks the stage); advance(dt) reaches do_step once per physics step.
  void do_load() override { set_physics_step_s(step_s_); }

  void do_reset(const InitialState& initial) override {
    const RobotModel& m = model();
    initial_ = initial;
    forward_kinematics(m, initial.base_link, initial.base_pose,
                       std::span<const double>(initial.theta_rad.data(), m.joints().size()), poses_);
    // Statics of the rigid robot on its cells (see the file comment).
    double mass = 0.0;
    Vec2 com;
    for (std::size_t i = 0; i < m.links().size(); ++i) {
      const double mi = mass_scale_ * m.links()[i].mass_kg;
      mass += mi;
      com = com + mi * poses_[i].apply(m.links()[i].com_m);
    }
    com = (1.0 / mass) * com;
    const double weight = mass * -environment().gravity_vector().y;
    const std::size_t n = m.load_cells().size();
    double sx = 0.0, sxx = 0.0;
    for (std::size_t c = 0; c < n; ++c) {
      const double x = cell_position(c).x;
      sx += x;
      sxx += x * x;
    }
    const double nn = static_cast<double>(n);
    const double det = nn * sxx - sx * sx;
    for (std::size_t c = 0; c < n; ++c) {
      if (std::abs(det) < 1e-12) {
        force_n_[c] = weight / nn;
        continue;
      }
      const double a = (weight * sxx - sx * weight * com.x) / det;
      const double b = (nn * weight * com.x - sx * weight) / det;
      force_n_[c] = a + b * cell_position(c).x;
    }
    t_s_ = 0.0;
  }

  Status do_read(SensorFrame& frame) noexcept override {
    frame.t_s = t_s_;
    ++frame.sequence;
    frame.theta_rad = initial_.theta_rad;
    frame.theta_dot_radps.fill(0.0);
    frame.cell_force_n = force_n_;
    frame.status = kSensorSimulated;
    return Status::ok;
  }

  Status do_write(const ActuatorCommand& /*command*/, const ContactRequest& /*contacts*/) noexcept override {
    return Status::ok;
  }

  Status do_step(double h_s) noexcept override {
    t_s_ += h_s;
    if (abort_after_s_ > 0.0 && t_s_ >= abort_after_s_) std::abort();  // a crashing engine, on purpose
    return Status::ok;
  }

  bool do_joint_rates(std::array<double, kMaxJoints>& rate_radps) const noexcept override {
    rate_radps.fill(0.0);  // it stands rigidly
    return true;
  }

  BackendInfo do_describe() const override {
    BackendInfo info;
    info.name = "fake";
    info.engine = "rigid statics (test fixture)";
    info.engine_version = "1";
    info.capabilities = {"unilateral", "welded"};
    info.honoured = {};  // flat ground, default gravity and friction only
    if (stage() == BackendStage::created) return info;
    const RobotModel& m = model();
    const bool ready = stage() == BackendStage::ready;
    for (std::size_t i = 0; i < m.links().size(); ++i) {
      BuiltLink b;
      b.name = m.links()[i].name;
      b.mass_kg = mass_scale_ * m.links()[i].mass_kg;
      b.inertia_kgm2 = m.links()[i].inertia_kgm2;
      b.com_m = ready ? poses_[i].apply(m.links()[i].com_m) : m.links()[i].com_m;
      info.links.push_back(b);
      info.total_mass_kg += b.mass_kg;
      info.com_m = info.com_m + b.mass_kg * b.com_m;
    }
    if (info.total_mass_kg > 0.0) info.com_m = (1.0 / info.total_mass_kg) * info.com_m;
    for (std::size_t c = 0; c < m.load_cells().size(); ++c)
      info.cells.push_back({m.load_cells()[c].name, ready ? cell_position(c) : m.load_cells()[c].position_m});
    return info;
  }

 private:
  /// Contact point c as built, in the initial posture (the first one moved by contact_offset_m).
  Vec2 cell_position(std::size_t c) const {
    const LoadCell& cell = model().load_cells()[c];
    Vec2 local = cell.position_m;
    if (c == 0) local.x += contact_offset_m_;
    return poses_[cell.link].apply(local);
  }

  double step_s_, mass_scale_, contact_offset_m_, abort_after_s_;
  InitialState initial_{};
  LinkPoses poses_{};
  std::array<double, kMaxCells> force_n_{};
  double t_s_ = 0.0;
};

zmpctl_plugin_descriptor fake_descriptor() {
  return zmpctl_plugin_descriptor{
      zmpctl::kPluginAbiVersion,
      sizeof(zmpctl_plugin_descriptor),
      "fake",
      "backend",
      "0.1.0",
      "test fixture: a rigidly standing robot with static load-cell forces (tests/plugins_fake)",
      R"({"type": "object", "additionalProperties": false, "properties": {
           "physics_step_s": {"type": "number", "exclusiveMinimum": 0, "default": 0.001},
           "mass_scale": {"type": "number", "exclusiveMinimum": 0, "default": 1.0},
           "contact_offset_m": {"type": "number", "default": 0.0},
           "abort_after_s": {"type": "number", "minimum": 0, "default": 0.0}}})",
      R"(["unilateral", "welded"])",
  };
}

}  // namespace

ZMPCTL_PLUGIN(zmpctl::Backend, FakeBackend, fake_descriptor())
