// Constrained planar rigid-body dynamics at rest (see planar_dynamics.hpp).
#include "zmpctl/analyze/planar_dynamics.hpp"

#include <array>
#include <cmath>
#include <span>
#include <stdexcept>

#include "zmpctl/sim/weld_split.hpp"

namespace zmpctl::analyze {

namespace {
constexpr double kJacStep = 1e-6;  // rad, central differences of the exact kinematics
}

PlanarDynamics::PlanarDynamics(const RobotModel& model, const Environment& env, Contacts contacts)
    : model_(model), env_(env), contacts_(std::move(contacts)), n_(model.joints().size()) {
  ext_link_ = model.link_index(env.external_force_link);
  if (contacts_.theta_lock.size() != static_cast<Eigen::Index>(n_)) contacts_.theta_lock = Eigen::VectorXd::Zero(n_);
}

LinkPoses PlanarDynamics::poses(const Eigen::VectorXd& theta) const {
  std::array<double, kMaxJoints> th{};
  for (std::size_t j = 0; j < n_; ++j) th[j] = theta[static_cast<Eigen::Index>(j)];
  LinkPoses out{};
  forward_kinematics(model_, contacts_.base_link, Pose2{}, std::span<const double>(th.data(), n_), out);
  return out;
}

std::size_t PlanarDynamics::constraint_rows() const noexcept {
  return 3 * contacts_.held_links.size() + contacts_.locked_joints.size();
}

Eigen::VectorXd PlanarDynamics::constraint(const Eigen::VectorXd& theta) const {
  Eigen::VectorXd c(static_cast<Eigen::Index>(constraint_rows()));
  const LinkPoses p = poses(theta);
  Eigen::Index r = 0;
  for (std::size_t link : contacts_.held_links) {
    c[r++] = p[link].position.x;
    c[r++] = p[link].position.y;
    c[r++] = std::remainder(p[link].angle_rad, 2.0 * 3.14159265358979323846);
  }
  for (std::size_t j : contacts_.locked_joints)
    c[r++] = theta[static_cast<Eigen::Index>(j)] - contacts_.theta_lock[static_cast<Eigen::Index>(j)];
  return c;
}

Eigen::MatrixXd PlanarDynamics::constraint_jacobian(const Eigen::VectorXd& theta) const {
  const auto m = static_cast<Eigen::Index>(constraint_rows());
  Eigen::MatrixXd phi(m, static_cast<Eigen::Index>(n_));
  for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(n_); ++j) {
    Eigen::VectorXd tp = theta, tm = theta;
    tp[j] += kJacStep;
    tm[j] -= kJacStep;
    phi.col(j) = (constraint(tp) - constraint(tm)) / (2.0 * kJacStep);
  }
  return phi;
}

void PlanarDynamics::link_jacobians(const Eigen::VectorXd& theta, std::vector<Eigen::MatrixXd>& jv,
                                    std::vector<Eigen::RowVectorXd>& jw) const {
  const std::size_t nl = model_.links().size();
  const auto n = static_cast<Eigen::Index>(n_);
  jv.assign(nl, Eigen::MatrixXd::Zero(2, n));
  jw.assign(nl, Eigen::RowVectorXd::Zero(n));
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::VectorXd tp = theta, tm = theta;
    tp[j] += kJacStep;
    tm[j] -= kJacStep;
    const LinkPoses pp = poses(tp), pm = poses(tm);
    for (std::size_t i = 0; i < nl; ++i) {
      const Vec2 c = model_.links()[i].com_m;
      const Vec2 d = pp[i].apply(c) - pm[i].apply(c);
      jv[i](0, j) = d.x / (2.0 * kJacStep);
      jv[i](1, j) = d.y / (2.0 * kJacStep);
      jw[i](j) = std::remainder(pp[i].angle_rad - pm[i].angle_rad, 2.0 * 3.14159265358979323846) / (2.0 * kJacStep);
    }
  }
}

Eigen::MatrixXd PlanarDynamics::mass_matrix(const Eigen::VectorXd& theta) const {
  std::vector<Eigen::MatrixXd> jv;
  std::vector<Eigen::RowVectorXd> jw;
  link_jacobians(theta, jv, jw);
  const auto n = static_cast<Eigen::Index>(n_);
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t i = 0; i < model_.links().size(); ++i) {
    const Link& l = model_.links()[i];
    m += l.mass_kg * jv[i].transpose() * jv[i] + l.inertia_kgm2 * jw[i].transpose() * jw[i];
  }
  return 0.5 * (m + m.transpose());
}

Eigen::VectorXd PlanarDynamics::gravity_force(const Eigen::VectorXd& theta) const {
  std::vector<Eigen::MatrixXd> jv;
  std::vector<Eigen::RowVectorXd> jw;
  link_jacobians(theta, jv, jw);
  const Vec2 g = env_.gravity_vector();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n_));
  for (std::size_t i = 0; i < model_.links().size(); ++i)
    q += model_.links()[i].mass_kg * jv[i].transpose() * Eigen::Vector2d(g.x, g.y);
  if (ext_link_ != RobotModel::npos)
    q += jv[ext_link_].transpose() * Eigen::Vector2d(env_.external_force_n.x, env_.external_force_n.y);
  return q;
}

double PlanarDynamics::potential(const Eigen::VectorXd& theta) const {
  const LinkPoses p = poses(theta);
  const Vec2 g = env_.gravity_vector();
  double v = 0.0;
  for (std::size_t i = 0; i < model_.links().size(); ++i)
    v -= model_.links()[i].mass_kg * dot(g, p[i].apply(model_.links()[i].com_m));
  if (ext_link_ != RobotModel::npos)
    v -= dot(env_.external_force_n, p[ext_link_].apply(model_.links()[ext_link_].com_m));
  return v;
}

Accel PlanarDynamics::accelerate(const Eigen::VectorXd& theta, const Eigen::VectorXd& tau) const {
  std::vector<Eigen::MatrixXd> jv;
  std::vector<Eigen::RowVectorXd> jw;
  link_jacobians(theta, jv, jw);
  const auto n = static_cast<Eigen::Index>(n_);
  const auto m = static_cast<Eigen::Index>(constraint_rows());
  const Vec2 g = env_.gravity_vector();
  Eigen::MatrixXd mass = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd q = tau;
  for (std::size_t i = 0; i < model_.links().size(); ++i) {
    const Link& l = model_.links()[i];
    mass += l.mass_kg * jv[i].transpose() * jv[i] + l.inertia_kgm2 * jw[i].transpose() * jw[i];
    q += l.mass_kg * jv[i].transpose() * Eigen::Vector2d(g.x, g.y);
  }
  if (ext_link_ != RobotModel::npos)
    q += jv[ext_link_].transpose() * Eigen::Vector2d(env_.external_force_n.x, env_.external_force_n.y);
  const Eigen::MatrixXd phi = constraint_jacobian(theta);
  // [M −Φᵀ; Φ 0] [θ''; λ] = [Q; 0]
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + m, n + m);
  kkt.topLeftCorner(n, n) = mass;
  kkt.topRightCorner(n, m) = -phi.transpose();
  kkt.bottomLeftCorner(m, n) = phi;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + m);
  rhs.head(n) = q;
  const Eigen::VectorXd sol = kkt.colPivHouseholderQr().solve(rhs);
  Accel out;
  out.theta_ddot = sol.head(n);
  const Eigen::VectorXd lambda = sol.tail(m);
  out.ok = sol.allFinite() && (kkt * sol - rhs).norm() <= 1e-8 * (1.0 + rhs.norm());

  // Ground wrenches: the held feet's are λ (force, moment about the foot frame origin); the
  // base foot's follows from the whole robot's momentum balance about the ground origin.
  const LinkPoses p = poses(theta);
  Vec2 f_base{0.0, 0.0};
  double m_base = 0.0;
  for (std::size_t i = 0; i < model_.links().size(); ++i) {
    const Link& l = model_.links()[i];
    const Eigen::Vector2d a = jv[i] * out.theta_ddot;
    const double alpha = jw[i].dot(out.theta_ddot);
    const Vec2 r = p[i].apply(l.com_m);
    const Vec2 net = l.mass_kg * (Vec2{a.x(), a.y()} - g);  // m(a − g)
    f_base = f_base + net;
    m_base += cross(r, net) + l.inertia_kgm2 * alpha;
  }
  if (ext_link_ != RobotModel::npos) {
    const Vec2 r = p[ext_link_].apply(model_.links()[ext_link_].com_m);
    f_base = f_base - env_.external_force_n;
    m_base -= cross(r, env_.external_force_n);
  }
  out.cell_force_n.assign(model_.load_cells().size(), 0.0);
  auto split = [&](std::size_t link, Vec2 force, double moment_origin, Vec2 point) {
    for (const Foot& foot : model_.feet()) {
      if (foot.link != link) continue;
      const Vec2 ca = p[link].apply(model_.load_cells()[foot.inner_cell].position_m);
      const Vec2 cb = p[link].apply(model_.load_cells()[foot.outer_cell].position_m);
      const CellPair c = split_vertical_load(force, moment_origin, point, ca, cb);
      out.cell_force_n[foot.inner_cell] = c.a;
      out.cell_force_n[foot.outer_cell] = c.b;
    }
  };
  Eigen::Index r = 0;
  for (std::size_t link : contacts_.held_links) {
    const Vec2 force{lambda[r], lambda[r + 1]};
    const double moment = lambda[r + 2];
    r += 3;
    const Vec2 o = p[link].position;
    split(link, force, moment, o);
    f_base = f_base - force;
    m_base -= moment + cross(o, force);
  }
  split(contacts_.base_link, f_base, m_base, Vec2{0.0, 0.0});
  return out;
}

double PlanarDynamics::project(Eigen::VectorXd& theta) const {
  if (constraint_rows() == 0) return 0.0;
  double res = constraint(theta).lpNorm<Eigen::Infinity>();
  for (int it = 0; it < 60 && res > 1e-13; ++it) {
    const Eigen::MatrixXd phi = constraint_jacobian(theta);
    const Eigen::VectorXd c = constraint(theta);
    theta -= phi.transpose() * (phi * phi.transpose()).ldlt().solve(c);
    res = constraint(theta).lpNorm<Eigen::Infinity>();
  }
  return res;
}

}  // namespace zmpctl::analyze
