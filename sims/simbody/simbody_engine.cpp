// C++17 translation unit (see simbody_engine.hpp): all SimTK calls of the backend.
#include "simbody_engine.hpp"

#include <Simbody.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "planar_weld.hpp"
#include "robot_forces.hpp"
#include "zmpctl/sim/runaway_limits.hpp"
#include "zmpctl/sim/weld_split.hpp"

namespace zmpctl::simbody {

namespace {

// One lockstep interval may take at most this many internal steps (error control shrinking
// the step without end means the state is blowing up or absurdly stiff).
constexpr int kMaxInternalSteps = 20000;

SimTK::Vec3 v3(Vec2 v) { return SimTK::Vec3(v.x, v.y, 0.0); }

}  // namespace

/// The SimTK objects. Heap-allocated once per Engine, so the force element's reference to
/// `data` stays valid.
struct Engine::Impl {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  RobotForceData data;
  std::array<SimTK::MobilizedBodyIndex, kMaxLinks> body{};
  std::array<SimTK::ConstraintIndex, kMaxFeet> weld{};
  std::array<PlanarWeldImpl*, kMaxFeet> weld_impl{};  // owned by the constraints
  std::unique_ptr<SimTK::Integrator> integrator;
  // Preallocated outputs of the weld reaction query.
  SimTK::Vector_<SimTK::SpatialVec> weld_body_forces;
  SimTK::Vector weld_mobility_forces;

  const SimTK::MobilizedBody& mobod(std::size_t link) const { return matter.getMobilizedBody(body[link]); }
  const SimTK::State& state() const { return integrator->getState(); }
};

Engine::Engine(const RobotModel& model, const Environment& environment, const SimbodyParams& params,
               std::size_t external_link)
    : model_(model), params_(params), impl_(std::make_unique<Impl>()) {
  using namespace SimTK;
  Impl& e = *impl_;
  const RobotModel& m = model_;
  const Vec2 g = environment.gravity_vector();
  Force::UniformGravity(e.forces, e.matter, Vec3(g.x, g.y, 0.0));

  // Bodies in the reference pose: every body frame coincides with Ground there, so a link's
  // CoM, a joint anchor and a cell are body-frame coordinates as the model gives them, and the
  // Pin angle is q = child − parent about +z (model.hpp). Only I_zz acts in the plane; the
  // other two moments are set equal to it (any valid inertia does).
  const auto& links = m.links();
  for (const std::size_t i : m.topological_order()) {
    const Link& l = links[i];
    const Vec3 com = v3(l.com_m);
    const Inertia central(l.inertia_kgm2, l.inertia_kgm2, l.inertia_kgm2);
    const Body::Rigid body(MassProperties(l.mass_kg, com, central.shiftFromMassCenter(-com, l.mass_kg)));
    const std::size_t j = m.parent_joint_of(i);
    if (j == RobotModel::npos) {
      // Root link: q = (angle, x, y) of its frame in Ground.
      MobilizedBody::Planar root(e.matter.Ground(), Transform(), body, Transform());
      e.body[i] = root.getMobilizedBodyIndex();
    } else {
      const Joint& joint = m.joints()[j];
      const Transform at(Vec3(joint.anchor_m.x, joint.anchor_m.y, 0.0));
      MobilizedBody::Pin pin(e.matter.updMobilizedBody(e.body[joint.parent]), at, body, at);
      e.body[i] = pin.getMobilizedBodyIndex();
    }
  }

  RobotForceData& d = e.data;
  d.n_joints = m.joints().size();
  for (std::size_t j = 0; j < d.n_joints; ++j) d.joint_child[j] = e.body[m.joints()[j].child];
  d.n_cells = m.load_cells().size();
  d.contact.stiffness_n_per_m = params.contact_stiffness_n_per_m;
  d.contact.damping_ns_per_m = params.contact_damping_ns_per_m;
  d.contact.sphere_radius_m = params.contact_sphere_radius_m;
  d.contact.friction_stiffness_n_per_m = params.friction_stiffness_n_per_m;
  d.contact.friction_damping_ns_per_m = params.friction_damping_ns_per_m;
  d.contact.mu = environment.friction;
  for (std::size_t c = 0; c < d.n_cells; ++c) {
    const LoadCell& cell = m.load_cells()[c];
    d.cell_body[c] = e.body[cell.link];
    // Sphere centred r above the cell, so that it touches y = 0 exactly at the cell.
    d.cell_centre_B[c] = Vec3(cell.position_m.x, cell.position_m.y + params.contact_sphere_radius_m, 0.0);
  }
  if (external_link != RobotModel::npos) {
    d.external = true;
    d.external_body = e.body[external_link];
    d.external_station_B = v3(links[external_link].com_m);
    d.external_force_G = v3(environment.external_force_n);
  }
  Force::Custom(e.forces, new RobotForcesImpl(e.matter, e.data));

  // A planar weld per foot at the middle of its sole, off until switched on.
  const auto& feet = m.feet();
  for (std::size_t f = 0; f < feet.size(); ++f) {
    const Vec2 mid =
        0.5 * (m.load_cells()[feet[f].inner_cell].position_m + m.load_cells()[feet[f].outer_cell].position_m);
    auto* impl = new PlanarWeldImpl(e.matter, e.mobod(feet[f].link), v3(mid));
    Constraint::Custom weld(impl);
    e.weld[f] = weld.getConstraintIndex();
    e.weld_impl[f] = impl;
  }
  e.system.realizeTopology();
  e.weld_body_forces.resize(2);
  e.weld_mobility_forces.resize(0);
}

Engine::~Engine() = default;

void Engine::place(const std::array<Pose2, kMaxLinks>& poses, const std::array<double, kMaxJoints>& q,
                   const std::array<double, 3>& root_u, const std::array<double, kMaxJoints>& u, bool weld_feet) {
  using namespace SimTK;
  const RobotModel& m = model_;
  Impl& e = *impl_;
  State s = e.system.getDefaultState();  // u = 0: at rest
  e.system.realize(s, Stage::Instance);
  const auto& links = m.links();
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (m.parent_joint_of(i) != RobotModel::npos) continue;
    const MobilizedBody& root = e.mobod(i);
    root.setOneQ(s, 0, poses[i].angle_rad);
    root.setOneQ(s, 1, poses[i].position.x);
    root.setOneQ(s, 2, poses[i].position.y);
  }
  for (std::size_t j = 0; j < m.joints().size(); ++j) e.mobod(m.joints()[j].child).setOneQ(s, 0, q[j]);
  // Speeds (the default state's are 0): the root's planar mobilizer has u = q' (rotation,
  // then the origin's translation in the ground frame), every pin u = q'.
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (m.parent_joint_of(i) != RobotModel::npos) continue;
    const MobilizedBody& root = e.mobod(i);
    for (int k = 0; k < 3; ++k) root.setOneU(s, k, root_u[static_cast<std::size_t>(k)]);
  }
  for (std::size_t j = 0; j < m.joints().size(); ++j) e.mobod(m.joints()[j].child).setOneU(s, 0, u[j]);
  e.system.realize(s, Stage::Position);
  // The tree reproduces the given poses if the model and the angles are consistent.
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Transform& X = e.mobod(i).getBodyTransform(s);
    const double gap = std::hypot(X.p()[0] - poses[i].position.x, X.p()[1] - poses[i].position.y);
    if (!(gap < 1e-9))
      throw std::runtime_error("link \"" + links[i].name + "\" placed " + std::to_string(gap) +
                               " m from its forward-kinematics pose (inconsistent model)");
  }

  RobotForceData& d = e.data;
  d.hinge_torque_nm.fill(0.0);
  d.cell_disabled.fill(false);
  d.anchored.fill(false);
  welded_.fill(false);
  if (weld_feet) {
    // Targets first: enabling a constraint drops the state to Stage::Model.
    for (std::size_t f = 0; f < m.feet().size(); ++f) e.weld_impl[f]->set_target_from(s, e.mobod(m.feet()[f].link));
    for (std::size_t f = 0; f < m.feet().size(); ++f) {
      e.matter.getConstraint(e.weld[f]).enable(s);
      welded_[f] = true;
      d.cell_disabled[m.feet()[f].inner_cell] = true;
      d.cell_disabled[m.feet()[f].outer_cell] = true;
    }
  }
  e.system.realize(s, Stage::Acceleration);

  const double h = params_.physics_step_s;
  switch (params_.integrator) {
    case IntegratorKind::rk2:
      e.integrator = std::make_unique<RungeKutta2Integrator>(e.system);
      break;
    case IntegratorKind::rk3:
      e.integrator = std::make_unique<RungeKutta3Integrator>(e.system);
      break;
    case IntegratorKind::rkmerson:
      e.integrator = std::make_unique<RungeKuttaMersonIntegrator>(e.system);
      break;
    case IntegratorKind::rkf:
      e.integrator = std::make_unique<RungeKuttaFeldbergIntegrator>(e.system);
      break;
    case IntegratorKind::semi_explicit_euler:
      e.integrator = std::make_unique<SemiExplicitEulerIntegrator>(e.system, h);
      break;
    case IntegratorKind::semi_explicit_euler2:
      e.integrator = std::make_unique<SemiExplicitEuler2Integrator>(e.system);
      break;
    case IntegratorKind::verlet:
      e.integrator = std::make_unique<VerletIntegrator>(e.system);
      break;
    case IntegratorKind::explicit_euler:
      e.integrator = std::make_unique<ExplicitEulerIntegrator>(e.system, h);
      break;
    case IntegratorKind::cpodes:
      e.integrator = std::make_unique<CPodesIntegrator>(e.system, CPodes::BDF);
      break;
  }
  Integrator& in = *e.integrator;
  if (params_.error_control) {
    in.setAccuracy(params_.accuracy);
    in.setMaximumStepSize(h);
  } else {
    in.setFixedStepSize(h);
  }
  in.setConstraintTolerance(params_.constraint_tolerance);
  in.setAllowInterpolation(false);  // a returned state is always a real step end
  in.setReturnEveryInternalStep(false);
  in.setInternalStepLimit(kMaxInternalSteps);
  in.initialize(s);

  // The model as built and placed, read back from the system.
  const State& st = in.getState();
  for (std::size_t i = 0; i < links.size(); ++i) {
    const MassProperties& mp = e.mobod(i).getBodyMassProperties(st);
    mass_kg_[i] = mp.getMass();
    inertia_kgm2_[i] = mp.calcCentralInertia().getMoments()[2];
    const Vec3 c = e.mobod(i).findMassCenterLocationInGround(st);
    com_m_[i] = {c[0], c[1]};
  }
  for (std::size_t c = 0; c < d.n_cells; ++c) {
    const Vec3 bottom = d.cell_centre_B[c] - Vec3(0.0, params_.contact_sphere_radius_m, 0.0);
    const Vec3 p = e.matter.getMobilizedBody(d.cell_body[c]).findStationLocationInGround(st, bottom);
    cell_m_[c] = {p[0], p[1]};
  }
  after_step();
}

void Engine::set_hinge_torques(const std::array<double, kMaxJoints>& u) noexcept { impl_->data.hinge_torque_nm = u; }

void Engine::set_weld(std::size_t foot, bool on) {
  using namespace SimTK;
  Impl& e = *impl_;
  const Foot& f = model_.feet()[foot];
  // The integrator's own state, changed at Instance stage (this allocates; it happens only at
  // touchdown and lift-off), then the integrator is told so (reinitialize).
  State& s = e.integrator->updAdvancedState();
  e.system.realize(s, Stage::Velocity);
  const Constraint& weld = e.matter.getConstraint(e.weld[foot]);
  if (on) {
    e.weld_impl[foot]->set_target_from(s, e.mobod(f.link));  // weld the foot where it is now
    weld.enable(s);
  } else {
    weld.disable(s);
  }
  e.data.cell_disabled[f.inner_cell] = e.data.cell_disabled[f.outer_cell] = on;
  e.data.anchored[f.inner_cell] = e.data.anchored[f.outer_cell] = false;
  e.system.realize(s, Stage::Velocity);
  if (on) {
    // The foot may still move when it is welded (touchdown): stop it with the plastic impulse
    // that removes the weld's velocity error, Δu = M⁻¹ Gᵀ λ with G M⁻¹ Gᵀ λ = −verr (the rigid
    // impact ODE's fixed joint applies), not a least-squares projection of u.
    const Vector deltaV = -s.getUErr();
    Vector impulse, f_u, du;
    e.matter.solveForConstraintImpulses(s, deltaV, impulse);
    e.matter.multiplyByGTranspose(s, impulse, f_u);
    e.matter.multiplyByMInv(s, f_u, du);
    s.updU() += du;
    e.system.realize(s, Stage::Velocity);
  }
  welded_[foot] = on;
  e.system.realize(s, Stage::Acceleration);
  e.integrator->reinitialize(Stage::Instance, false);  // a new continuous interval from here
  after_step();
}

void Engine::advance(double dt_s) {
  if (params_.integrator != IntegratorKind::cpodes) {
    integrate(dt_s);
    return;
  }
  // CPodes (BDF) carries a multistep history across steps; at a contact switch (a foot
  // touching down with N jumping to c·v) its error test can fail down to h_min. Then restart
  // it once from the state at the start of the interval (a fresh BDF start at order 1 steps
  // over the kink). The copy allocates; Simbody's step allocates far more anyway (README).
  const SimTK::State start = impl_->integrator->getState();
  try {
    integrate(dt_s);
  } catch (const std::exception& first) {
    impl_->integrator->initialize(start);
    try {
      integrate(dt_s);
    } catch (const std::exception& second) {
      throw std::runtime_error(std::string(second.what()) + " (after a restart; first failure: " + first.what() + ")");
    }
  }
}

void Engine::integrate(double dt_s) {
  SimTK::Integrator& in = *impl_->integrator;
  const double t1 = in.getTime() + dt_s;
  // The torques and friction anchors changed since the last step: the advanced state's force
  // and acceleration cache is recomputed before the integrator uses it (it expects a state
  // realized through Acceleration and takes the step's first derivative from it).
  SimTK::State& s = in.updAdvancedState();
  s.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
  impl_->system.realize(s, SimTK::Stage::Acceleration);
  while (in.getTime() < t1) {
    // The scheduled-event time t1 stops the integrator exactly at t1 (no step past it, no
    // interpolation): the torques are held over exactly [t, t1]. The first call after
    // initialize() only reports the start of the interval.
    if (in.stepTo(t1, t1) == SimTK::Integrator::ReachedStepLimit)
      throw std::runtime_error("simbody: the " + std::string(in.getMethodName()) + " integrator took " +
                               std::to_string(kMaxInternalSteps) + " steps without reaching t = " + std::to_string(t1) +
                               " s (last step " + std::to_string(in.getPreviousStepSizeTaken()) +
                               " s): the state is blowing up or too stiff for the accuracy");
  }
  after_step();
}

void Engine::after_step() {
  const RobotModel& m = model_;
  Impl& e = *impl_;
  const SimTK::State& s = e.state();
  update_anchors(e.matter, e.data, s);
  for (std::size_t c = 0; c < e.data.n_cells; ++c)
    cell_force_n_[c] = cell_contact(e.matter, e.data, c, s).normal_n;  // ground on foot, +y
  // Welded feet: the weld reaction, split into the foot's two cells (docs/model.md §2.5). Simbody
  // reports constraint forces with the sign opposite to applied forces, at the body origin,
  // in Ground; the ground's force on the foot is their negative.
  // The integrator leaves its state realized through Velocity only; the reaction needs the
  // multipliers of Stage::Acceleration.
  const auto& feet = m.feet();
  bool any = false;
  for (std::size_t f = 0; f < feet.size(); ++f) any = any || welded_[f];
  if (any) e.system.realize(e.integrator->updAdvancedState(), SimTK::Stage::Acceleration);
  for (std::size_t f = 0; f < feet.size(); ++f) {
    if (!welded_[f]) continue;
    e.matter.getConstraint(e.weld[f]).getConstraintForcesAsVectors(s, e.weld_body_forces, e.weld_mobility_forces);
    const SimTK::SpatialVec& w = e.weld_body_forces[PlanarWeldImpl::kBody];
    const SimTK::Transform& X = e.mobod(feet[f].link).getBodyTransform(s);
    const SimTK::Vec3 a = X * v3(m.load_cells()[feet[f].inner_cell].position_m);
    const SimTK::Vec3 b = X * v3(m.load_cells()[feet[f].outer_cell].position_m);
    const CellPair split =
        split_vertical_load({-w[1][0], -w[1][1]}, -w[0][2], {X.p()[0], X.p()[1]}, {a[0], a[1]}, {b[0], b[1]});
    cell_force_n_[feet[f].inner_cell] = split.a;
    cell_force_n_[feet[f].outer_cell] = split.b;
  }
}

Health Engine::check() const {
  const Impl& e = *impl_;
  const SimTK::State& s = e.state();
  const SimTK::Vector& q = s.getQ();
  const SimTK::Vector& u = s.getU();
  for (int i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i])) return Health::not_finite;
  for (int i = 0; i < u.size(); ++i)
    if (!std::isfinite(u[i])) return Health::not_finite;
  for (std::size_t c = 0; c < e.data.n_cells; ++c)
    if (!std::isfinite(cell_force_n_[c])) return Health::not_finite;
  for (std::size_t i = 0; i < model_.links().size(); ++i) {
    const SimTK::MobilizedBody& b = e.mobod(i);
    if (b.getBodyOriginLocation(s).norm() > kMaxDistance_m || b.getBodyOriginVelocity(s).norm() > kMaxSpeed_mps ||
        b.getBodyAngularVelocity(s).norm() > kMaxAngularSpeed_radps)
      return Health::runaway;
  }
  return Health::ok;
}

double Engine::time_s() const { return impl_->state().getTime(); }

double Engine::q(std::size_t joint) const {
  return impl_->mobod(model_.joints()[joint].child).getOneQ(impl_->state(), 0);
}

double Engine::u(std::size_t joint) const {
  return impl_->mobod(model_.joints()[joint].child).getOneU(impl_->state(), 0);
}

void Engine::link_poses(std::array<Pose2, kMaxLinks>& poses) const {
  const SimTK::State& s = impl_->state();
  for (std::size_t i = 0; i < model_.links().size(); ++i) {
    const SimTK::Transform& X = impl_->mobod(i).getBodyTransform(s);
    poses[i].position = {X.p()[0], X.p()[1]};
    const SimTK::UnitVec3& x_axis = X.R().x();
    poses[i].angle_rad = std::atan2(x_axis[1], x_axis[0]);
  }
}

std::string Engine::warnings() const {
  const SimTK::Integrator& in = *impl_->integrator;
  if (in.getNumErrorTestFailures() == 0 && in.getNumConvergenceTestFailures() == 0) return "";
  return std::to_string(in.getNumErrorTestFailures()) + " error-test and " +
         std::to_string(in.getNumConvergenceTestFailures()) + " convergence failures of the " + in.getMethodName() +
         " integrator since the last reset or weld switch (the steps were retried smaller)";
}

std::string Engine::version() {
  int major = 0, minor = 0, build = 0;
  SimTK_version_simbody(&major, &minor, &build);
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(build);
}

}  // namespace zmpctl::simbody
