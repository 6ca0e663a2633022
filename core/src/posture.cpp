#include "zmpctl/host/posture.hpp"

#include <Eigen/Dense>

#include <cmath>

#include "zmpctl/kinematics.hpp"

namespace zmpctl {

double static_cop(const RobotModel& model, const Environment& env, std::span<const double> theta,
                  std::size_t base_link) {
  LinkPoses poses;
  forward_kinematics(model, base_link, Pose2{}, theta, poses);
  const Vec2 g = env.gravity_vector();
  double moment = 0.0, weight_y = 0.0;
  for (std::size_t i = 0; i < model.links().size(); ++i) {
    const Link& l = model.links()[i];
    const Vec2 r = poses[i].apply(l.com_m);
    moment += cross(r, l.mass_kg * g);
    weight_y += l.mass_kg * g.y;
  }
  const std::size_t fl = model.link_index(env.external_force_link);
  if (fl != RobotModel::npos) {
    const Vec2 r = poses[fl].apply(model.links()[fl].com_m);
    moment += cross(r, env.external_force_n);
    weight_y += env.external_force_n.y;
  }
  const double reaction_y = -weight_y;
  return reaction_y != 0.0 ? -moment / reaction_y : 0.0;
}

namespace {

Eigen::VectorXd residual(const RobotModel& model, const Environment& env, std::size_t base,
                         const std::array<double, kMaxJoints>& theta, double cop_m) {
  LinkPoses poses;
  const std::span<const double> th(theta.data(), model.joints().size());
  forward_kinematics(model, base, Pose2{}, th, poses);
  std::vector<double> r;
  for (const Foot& f : model.feet()) {
    if (f.link == base) continue;
    const Pose2& p = poses[f.link];  // reference placement is the identity pose
    r.push_back(p.position.x);
    r.push_back(p.position.y);
    r.push_back(p.angle_rad);
  }
  r.push_back(static_cop(model, env, th, base) - cop_m);
  return Eigen::Map<Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
}

}  // namespace

PostureResult balanced_posture(const RobotModel& model, const Environment& env, std::size_t base_link,
                               const std::array<double, kMaxJoints>& guess, double cop_m) {
  PostureResult out;
  out.theta_rad = guess;
  const auto n = static_cast<Eigen::Index>(model.joints().size());
  if (n == 0) return out;
  for (int iter = 0; iter < 100; ++iter) {
    const Eigen::VectorXd r = residual(model, env, base_link, out.theta_rad, cop_m);
    out.residual = r.cwiseAbs().maxCoeff();
    if (out.residual < 1e-12) {
      out.converged = true;
      return out;
    }
    Eigen::MatrixXd jac(r.size(), n);
    for (Eigen::Index j = 0; j < n; ++j) {
      auto plus = out.theta_rad, minus = out.theta_rad;
      const double h = 1e-7;
      plus[static_cast<std::size_t>(j)] += h;
      minus[static_cast<std::size_t>(j)] -= h;
      jac.col(j) =
          (residual(model, env, base_link, plus, cop_m) - residual(model, env, base_link, minus, cop_m)) / (2 * h);
    }
    // Least-change step: the minimum-norm solution of J·Δ = −r.
    const Eigen::VectorXd step = jac.completeOrthogonalDecomposition().solve(-r);
    for (Eigen::Index j = 0; j < n; ++j) out.theta_rad[static_cast<std::size_t>(j)] += step(j);
  }
  out.converged = out.residual < 1e-9;
  return out;
}

}  // namespace zmpctl
