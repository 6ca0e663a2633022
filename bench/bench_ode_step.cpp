// Cost of one physics step of the single-link robot standing on two contacts (0.1 ms step):
// raw ODE calls versus the zmpctl ode backend (write + advance + read through the plugin).
// The difference is the framework's overhead per step.
#include <benchmark/benchmark.h>
#include <ode/ode.h>

#include <array>
#include <cmath>
#include <filesystem>

#include "zmpctl/backend.hpp"
#include "zmpctl/host/plugin_loader.hpp"

namespace {

constexpr double kStep = 1e-4;
constexpr double kRadius = 0.002;
// Contact as the backend builds it by default: k = 1e6 N/m, c = 2e3 N s/m per point.
constexpr double kStiffness = 1e6, kDamping = 2e3;

// The ankle PD both benchmarks apply (paper gains, docs/model.md §1.2), upright reference.
double ankle_pd(double theta, double theta_dot) { return -500.0 * theta - 30.0 * theta_dot; }

// configs/robots/single_link_l010.json built directly with ODE: foot (0.05 kg) and body
// (2.5 kg, CoM 0.2 m up), ankle hinge at the origin, cells at x = ±0.1 m.
class RawSingleLink {
 public:
  RawSingleLink() {
    dInitODE2(0);
    dAllocateODEDataForThread(dAllocateMaskAll);
    world_ = dWorldCreate();
    dWorldSetGravity(world_, 0.0, -9.81, 0.0);
    group_ = dJointGroupCreate(0);
    ground_ = dCreatePlane(nullptr, 0.0, 1.0, 0.0, 0.0);
    foot_ = make_body(0.05, 1.6667e-4, 0.0, 0.0);
    body_ = make_body(2.5, 0.033333333333333333, 0.0, 0.2);
    ankle_ = dJointCreateHinge(world_, nullptr);
    dJointAttach(ankle_, body_, foot_);  // child first: +u turns the body CCW
    dJointSetHingeAnchor(ankle_, 0.0, 0.0, 0.0);
    dJointSetHingeAxis(ankle_, 0.0, 0.0, 1.0);
    dJointID plane = dJointCreatePlane2D(world_, nullptr);
    dJointAttach(plane, foot_, nullptr);
    for (int i = 0; i < 2; ++i) {
      spheres_[i] = dCreateSphere(nullptr, kRadius);
      dGeomSetBody(spheres_[i], foot_);
      dGeomSetOffsetPosition(spheres_[i], i == 0 ? 0.1 : -0.1, kRadius, 0.0);
    }
    const double hk = kStep * kStiffness;
    erp_ = hk / (hk + kDamping);
    cfm_ = 1.0 / (hk + kDamping);
  }
  ~RawSingleLink() {
    for (dGeomID s : spheres_) dGeomDestroy(s);
    dGeomDestroy(ground_);
    dJointGroupDestroy(group_);
    dWorldDestroy(world_);
  }
  RawSingleLink(const RawSingleLink&) = delete;
  RawSingleLink& operator=(const RawSingleLink&) = delete;

  // One step; returns the summed normal force so that nothing is optimised away.
  double step() {
    const double theta = -dJointGetHingeAngle(ankle_);  // θ = −q (angle_sign −1)
    const double theta_dot = -dJointGetHingeAngleRate(ankle_);
    dJointGroupEmpty(group_);
    std::array<bool, 2> touching{};
    for (int i = 0; i < 2; ++i) {
      dContact c{};
      if (dCollide(spheres_[i], ground_, 1, &c.geom, sizeof(dContact)) < 1) continue;
      c.surface.mode = dContactSoftERP | dContactSoftCFM | dContactMu2 | dContactFDir1 | dContactApprox1_1;
      c.surface.mu = 1.0;
      c.surface.soft_erp = erp_;
      c.surface.soft_cfm = cfm_;
      c.fdir1[0] = 1.0;
      dJointID j = dJointCreateContact(world_, group_, &c);
      dJointAttach(j, foot_, nullptr);
      dJointSetFeedback(j, &feedback_[i]);
      touching[i] = true;
    }
    dJointAddHingeTorque(ankle_, -ankle_pd(theta, theta_dot));  // u = angle_sign·τ
    dWorldStep(world_, kStep);
    return (touching[0] ? feedback_[0].f1[1] : 0.0) + (touching[1] ? feedback_[1].f1[1] : 0.0);
  }

 private:
  dBodyID make_body(double mass_kg, double inertia, double x, double y) {
    dBodyID b = dBodyCreate(world_);
    dMass m;
    dMassSetZero(&m);
    dMassSetParameters(&m, mass_kg, 0.0, 0.0, 0.0, inertia, inertia, inertia, 0.0, 0.0, 0.0);
    dBodySetMass(b, &m);
    dBodySetPosition(b, x, y, 0.0);
    return b;
  }

  dWorldID world_ = nullptr;
  dJointGroupID group_ = nullptr;
  dGeomID ground_ = nullptr;
  dBodyID foot_ = nullptr, body_ = nullptr;
  dJointID ankle_ = nullptr;
  std::array<dGeomID, 2> spheres_{};
  std::array<dJointFeedback, 2> feedback_{};
  double erp_ = 0.0, cfm_ = 0.0;
};

void BM_OdeStepRaw(benchmark::State& state) {
  RawSingleLink sim;
  double load = 0.0;
  for (auto _ : state) {
    load = sim.step();
    benchmark::DoNotOptimize(load);
  }
  state.counters["load_N"] = load;
}
BENCHMARK(BM_OdeStepRaw);

void BM_OdeStepFramework(benchmark::State& state) {
  const zmpctl::PluginRegistry registry({std::filesystem::path(ZMPCTL_PLUGIN_DIR)});
  auto backend = registry.create<zmpctl::Backend>("ode", nlohmann::json{{"physics_step_s", kStep}},
                                                  "bench_ode_step.cpp", "/backends/ode");
  const auto model = zmpctl::RobotModel::from_file(
      (std::filesystem::path(ZMPCTL_SOURCE_DIR) / "configs/robots/single_link_l010.json").string());
  backend->load(model, zmpctl::Environment{});
  backend->activate();
  backend->reset(zmpctl::InitialState{});
  zmpctl::SensorFrame frame{};
  zmpctl::ActuatorCommand command{};
  command.mode = zmpctl::ActuatorMode::torque;
  const zmpctl::ContactRequest contacts{};
  (void)backend->read(frame);
  for (auto _ : state) {
    command.tau_nm[0] = ankle_pd(frame.theta_rad[0], frame.theta_dot_radps[0]);
    zmpctl::Status s = backend->write(command, contacts);
    if (s == zmpctl::Status::ok) s = backend->advance(kStep);
    if (s == zmpctl::Status::ok) s = backend->read(frame);
    if (s != zmpctl::Status::ok) {
      state.SkipWithError(zmpctl::to_string(s));
      break;
    }
    benchmark::DoNotOptimize(frame);
  }
  state.counters["load_N"] = frame.cell_force_n[0] + frame.cell_force_n[1];
}
BENCHMARK(BM_OdeStepFramework);

}  // namespace
