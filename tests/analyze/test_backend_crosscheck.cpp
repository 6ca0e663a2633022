// The linearised plant from the planar dynamics against the ODE engine's own: finite
// differences of one physics step about the operating point, the backend created through the
// real plugin loader in welded mode (the analysis holds the feet in contact, docs/model.md 2.5).
// One step of ODE's semi-implicit Euler from rest gives θ'(h) = h θ''(θ0, τ), so
// ∂θ''/∂θ and ∂θ''/∂τ follow from central differences of θ'(h).
#include "analyze_helpers.hpp"
#include "zmpctl/analyze/planar_dynamics.hpp"
#include "zmpctl/backend.hpp"

using namespace zmpctl;
using namespace zmpctl::test;

namespace {

Eigen::VectorXd ode_accel(const Scenario& s, const Eigen::VectorXd& theta, const Eigen::VectorXd& tau,
                          std::size_t base_link, Eigen::VectorXd* cells) {
  auto backend = registry().create<Backend>(s.backend.plugin, s.backend.params, s.file, s.backend.pointer);
  Environment env = s.environment;
  env.contact = ContactMode::welded;
  backend->load(s.robot, env);
  InitialState init;
  for (Eigen::Index j = 0; j < theta.size(); ++j) init.theta_rad[static_cast<std::size_t>(j)] = theta[j];
  init.base_link = base_link;
  backend->reset(init);
  ActuatorCommand cmd;
  cmd.mode = ActuatorMode::torque;
  for (Eigen::Index j = 0; j < tau.size(); ++j) cmd.tau_nm[static_cast<std::size_t>(j)] = tau[j];
  ContactRequest weld;
  weld.weld.fill(true);
  REQUIRE(backend->write(cmd, weld) == Status::ok);
  const double h = backend->physics_step_s();
  REQUIRE(backend->advance(h) == Status::ok);
  SensorFrame f;
  REQUIRE(backend->read(f) != Status::not_finite);
  Eigen::VectorXd a(theta.size());
  for (Eigen::Index j = 0; j < theta.size(); ++j) a[j] = f.theta_dot_radps[static_cast<std::size_t>(j)] / h;
  if (cells) {
    cells->resize(static_cast<Eigen::Index>(s.robot.load_cells().size()));
    for (Eigen::Index i = 0; i < cells->size(); ++i) (*cells)[i] = f.cell_force_n[static_cast<std::size_t>(i)];
  }
  return a;
}

Eigen::VectorXd theta_of(const Scenario& s, const nlohmann::json& op) {
  Eigen::VectorXd th(static_cast<Eigen::Index>(s.robot.joints().size()));
  for (std::size_t j = 0; j < s.robot.joints().size(); ++j)
    th[static_cast<Eigen::Index>(j)] = op.at("theta_rad").at(s.robot.joints()[j].name).get<double>();
  return th;
}

Eigen::VectorXd tau_of(const Scenario& s, const nlohmann::json& op) {
  Eigen::VectorXd t = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.robot.joints().size()));
  for (std::size_t j = 0; j < s.robot.joints().size(); ++j)
    if (op.at("torque_nm").contains(s.robot.joints()[j].name))
      t[static_cast<Eigen::Index>(j)] = op.at("torque_nm").at(s.robot.joints()[j].name).get<double>();
  return t;
}

}  // namespace

TEST_CASE("single link: stiffness and input gain of the linearisation agree with ODE's physics step") {
  const Scenario s = scenario("balance_welded.json", {"environment.slope_rad=0.1"});
  const nlohmann::json op = op_of(phase_of(analyse(s), "balance"), "rest");
  const Eigen::VectorXd th0 = theta_of(s, op), tau0 = tau_of(s, op);
  const std::size_t foot = s.robot.link_index("foot");
  analyze::Contacts c;
  c.base_link = foot;
  const analyze::PlanarDynamics dyn(s.robot, s.environment, c);
  const double d = 1e-4;
  auto model = [&](double dth, double dtau) {
    Eigen::VectorXd th = th0, tau = tau0;
    th[0] += dth;
    tau[0] += dtau;
    return dyn.accelerate(th, tau).theta_ddot[0];
  };
  auto engine = [&](double dth, double dtau) {
    Eigen::VectorXd th = th0, tau = tau0;
    th[0] += dth;
    tau[0] += dtau;
    return ode_accel(s, th, tau, foot, nullptr)[0];
  };
  const double k_model = (model(d, 0) - model(-d, 0)) / (2 * d), k_ode = (engine(d, 0) - engine(-d, 0)) / (2 * d);
  const double b_model = (model(0, 0.01) - model(0, -0.01)) / 0.02, b_ode = (engine(0, 0.01) - engine(0, -0.01)) / 0.02;
  MESSAGE("d theta''/d theta: model " << k_model << ", ODE " << k_ode << "; d theta''/d tau: model " << b_model
                                      << ", ODE " << b_ode);
  CHECK(k_model == doctest::Approx(4.905 / 0.1333333).epsilon(1e-4));  // A L / I (docs/model.md 1.3)
  CHECK(k_ode == doctest::Approx(k_model).epsilon(2e-3));
  CHECK(b_ode == doctest::Approx(b_model).epsilon(2e-3));
}

TEST_CASE("five-link double support: the closed chain's stiffness, input gain and CoP sensitivity agree with ODE") {
  const Scenario s = scenario("weight_shift.json", {"environment.slope_rad=0.2", "robot=../robots/biped5_xf10.json"});
  const nlohmann::json op = op_of(phase_of(analyse(s), "shift"), "end");
  const Eigen::VectorXd th0 = theta_of(s, op), tau0 = tau_of(s, op);
  const std::size_t right = s.robot.link_index("right_foot"), left = s.robot.link_index("left_foot");
  analyze::Contacts c;
  c.base_link = right;
  c.held_links = {left};
  const analyze::PlanarDynamics dyn(s.robot, s.environment, c);
  // A step along the chain: φ moves by d, the chain closed (projected).
  const auto jrh = static_cast<Eigen::Index>(s.robot.joint_index("right_hip"));
  const auto jra = static_cast<Eigen::Index>(s.robot.joint_index("right_ankle"));
  const auto jla = static_cast<Eigen::Index>(s.robot.joint_index("left_ankle"));
  auto along = [&](double dphi) {
    Eigen::VectorXd th = th0;
    th[jra] += dphi;
    th[jla] -= dphi;
    dyn.project(th);
    return th;
  };
  auto phi_dd = [](const Eigen::VectorXd& a, Eigen::Index ra, Eigen::Index la) { return 0.5 * (a[ra] - a[la]); };
  auto cop = [&](const Eigen::VectorXd& cells) {
    double f = 0, m = 0;
    for (Eigen::Index i = 0; i < cells.size(); ++i) {
      f += cells[i];
      m += cells[i] * s.robot.load_cells()[static_cast<std::size_t>(i)].position_m.x;
    }
    return m / f;
  };
  const double d = 1e-4;
  const Eigen::VectorXd thp = along(d), thm = along(-d);
  const double dphi = 0.5 * ((thp[jra] - thp[jla]) - (thm[jra] - thm[jla]));
  const double k_model = (phi_dd(dyn.accelerate(thp, tau0).theta_ddot, jra, jla) -
                          phi_dd(dyn.accelerate(thm, tau0).theta_ddot, jra, jla)) /
                         dphi;
  const double k_ode = (phi_dd(ode_accel(s, thp, tau0, right, nullptr), jra, jla) -
                        phi_dd(ode_accel(s, thm, tau0, right, nullptr), jra, jla)) /
                       dphi;
  Eigen::VectorXd tp = tau0, tm = tau0;
  tp[jrh] += 0.05;
  tm[jrh] -= 0.05;
  const auto mp = dyn.accelerate(th0, tp), mm = dyn.accelerate(th0, tm);
  Eigen::VectorXd cp, cm;
  const Eigen::VectorXd ap = ode_accel(s, th0, tp, right, &cp), am = ode_accel(s, th0, tm, right, &cm);
  const double b_model = (phi_dd(mp.theta_ddot, jra, jla) - phi_dd(mm.theta_ddot, jra, jla)) / 0.1;
  const double b_ode = (phi_dd(ap, jra, jla) - phi_dd(am, jra, jla)) / 0.1;
  const Eigen::VectorXd cells_p = Eigen::Map<const Eigen::VectorXd>(mp.cell_force_n.data(), cp.size());
  const Eigen::VectorXd cells_m = Eigen::Map<const Eigen::VectorXd>(mm.cell_force_n.data(), cm.size());
  const double p_model = (cop(cells_p) - cop(cells_m)) / 0.1, p_ode = (cop(cp) - cop(cm)) / 0.1;
  MESSAGE("d phi''/d phi: model " << k_model << ", ODE " << k_ode << "; d phi''/d tau_RH: model " << b_model << ", ODE "
                                  << b_ode << "; d P/d tau_RH: model " << p_model << ", ODE " << p_ode);
  CHECK(k_ode == doctest::Approx(k_model).epsilon(5e-3));
  CHECK(b_ode == doctest::Approx(b_model).epsilon(5e-3));
  CHECK(p_ode == doctest::Approx(p_model).epsilon(5e-3));
}
