// Law models: the control equations of plugins/law_*/ restated for linearisation.
#include "zmpctl/analyze/law_models.hpp"

#include "zmpctl/laws/weight_shift_math.hpp"  // the plugin's own Jacobian and distribution (header-only)

namespace zmpctl::analyze {

void EstimatorModel::derive(Measurement& m) const {
  double total = 0.0, moment = 0.0;
  m.foot_force.assign(feet, 0.0);
  for (Eigen::Index i = 0; i < m.cells.size(); ++i) {
    const double f = m.cells[i];
    total += f;
    moment += f * cell_x[static_cast<std::size_t>(i)];
    const std::size_t ft = cell_foot[static_cast<std::size_t>(i)];
    if (ft < feet) m.foot_force[ft] += f;
  }
  m.force_total = total;
  m.cop = total > 0.0 ? moment / total : 0.0;  // eq. (18)
  const double scale = plus.size() + minus.size() > 0 ? 1.0 / static_cast<double>(plus.size() + minus.size()) : 0.0;
  double phi = 0.0, phi_dot = 0.0;
  for (std::size_t j : plus) {
    phi += m.theta[static_cast<Eigen::Index>(j)];
    phi_dot += m.theta_dot[static_cast<Eigen::Index>(j)];
  }
  for (std::size_t j : minus) {
    phi -= m.theta[static_cast<Eigen::Index>(j)];
    phi_dot -= m.theta_dot[static_cast<Eigen::Index>(j)];
  }
  m.phi = phi * scale;  // eq. (25)
  m.phi_dot = phi_dot * scale;
}

namespace {

class CopBalance final : public LawModel {
 public:
  explicit CopBalance(const CopBalanceParams& p) : p_(p) {}
  std::size_t states() const override { return 1; }
  void output(const double* w, const double*, const Measurement& y, Eigen::VectorXd& tau) const override {
    const auto j = static_cast<Eigen::Index>(p_.joint);
    tau[j] += -p_.kd * y.theta_dot[j] + p_.kp * (theta_d_ - y.theta[j]) + p_.kf * w[0];  // eq. (4)
  }
  void rate(const double*, const double*, const Measurement& y, double* w_rate) const override {
    w_rate[0] = y.cells[static_cast<Eigen::Index>(p_.heel)] - y.cells[static_cast<Eigen::Index>(p_.toe)];  // eq. (8)
  }
  void latch(const Measurement& entry) override { theta_d_ = entry.theta[static_cast<Eigen::Index>(p_.joint)]; }
  double gain(const std::string& n) const override {
    return n == "kp" ? p_.kp : n == "kd" ? p_.kd : n == "kf" ? p_.kf : 0.0;
  }
  void set_gain(const std::string& n, double v) override {
    if (n == "kp") p_.kp = v;
    if (n == "kd") p_.kd = v;
    if (n == "kf") p_.kf = v;
  }
  std::vector<std::size_t> joints() const override { return {p_.joint}; }

 private:
  CopBalanceParams p_;
  double theta_d_ = 0.0;
};

class WeightShift final : public LawModel {
 public:
  explicit WeightShift(const WeightShiftParams& p) : p_(p), geometry_{p.half_body_m, p.leg_m, p.half_stance_m} {}
  std::size_t states() const override { return 1; }
  std::size_t refs() const override { return 1; }
  void output(const double* w, const double* r, const Measurement& y, Eigen::VectorXd& tau) const override {
    namespace ws = zmpctl::weight_shift;
    const ws::Vec4 th = gather(y.theta);
    const ws::Vec4 jac = ws::jacobian(geometry_, th);                                     // eq. (33)–(36)
    const double tau_phi = -p_.kd * y.phi_dot + p_.kp * (phi_d_ - y.phi) + p_.kf * w[0];  // eq. (26)
    const ws::Vec4 t = p_.hip_weighted
                           ? ws::hip_weighted(jac, tau_phi, ws::hip_weights(geometry_.half_stance_m, r[0], p_.w_min))
                           : ws::pseudo_inverse(jac, tau_phi);  // eq. (38)
    for (std::size_t k = 0; k < 4; ++k) tau[static_cast<Eigen::Index>(p_.joints[k])] += t[k];
  }
  void rate(const double*, const double* r, const Measurement& y, double* w_rate) const override {
    w_rate[0] = r[0] - y.cop;  // eq. (26): τ_f' = P_d − P
  }
  void latch(const Measurement& entry) override { phi_d_ = entry.phi; }
  double gain(const std::string& n) const override {
    return n == "kp" ? p_.kp : n == "kd" ? p_.kd : n == "kf" ? p_.kf : 0.0;
  }
  void set_gain(const std::string& n, double v) override {
    if (n == "kp") p_.kp = v;
    if (n == "kd") p_.kd = v;
    if (n == "kf") p_.kf = v;
  }
  std::vector<std::size_t> joints() const override { return {p_.joints.begin(), p_.joints.end()}; }

 private:
  zmpctl::weight_shift::Vec4 gather(const Eigen::VectorXd& v) const {
    return {v[static_cast<Eigen::Index>(p_.joints[0])], v[static_cast<Eigen::Index>(p_.joints[1])],
            v[static_cast<Eigen::Index>(p_.joints[2])], v[static_cast<Eigen::Index>(p_.joints[3])]};
  }
  WeightShiftParams p_;
  zmpctl::weight_shift::Geometry geometry_;
  double phi_d_ = 0.0;
};

class JointPd final : public LawModel {
 public:
  explicit JointPd(const JointPdParams& p) : p_(p) {}
  std::size_t states() const override { return 0; }
  void output(const double*, const double*, const Measurement& y, Eigen::VectorXd& tau) const override {
    const auto j = static_cast<Eigen::Index>(p_.joint);
    tau[j] += p_.kp * (ref_ - y.theta[j]) - p_.kd * y.theta_dot[j];
  }
  void rate(const double*, const double*, const Measurement&, double*) const override {}
  void latch(const Measurement& entry) override { ref_ = entry.theta[static_cast<Eigen::Index>(p_.joint)]; }
  double gain(const std::string& n) const override { return n == "kp" ? p_.kp : n == "kd" ? p_.kd : 0.0; }
  void set_gain(const std::string& n, double v) override {
    if (n == "kp") p_.kp = v;
    if (n == "kd") p_.kd = v;
  }
  std::vector<std::size_t> joints() const override { return {p_.joint}; }

 private:
  JointPdParams p_;
  double ref_ = 0.0;
};

class LandedLoad final : public LawModel {
 public:
  explicit LandedLoad(const LandedLoadParams& p) : p_(p) {}
  std::size_t states() const override { return 1; }
  void output(const double* w, const double*, const Measurement& y, Eigen::VectorXd& tau) const override {
    const auto j = static_cast<Eigen::Index>(p_.joint);
    tau[j] += -p_.kd * y.theta_dot[j] + p_.kp * (theta_0_ - y.theta[j]) + w[0];
  }
  void rate(const double*, const double*, const Measurement& y, double* w_rate) const override {
    const double f = p_.landed_foot < y.foot_force.size() ? y.foot_force[p_.landed_foot] : 0.0;
    w_rate[0] = -p_.side * p_.ki * (f - p_.target_n);  // τ_I' = −s K_i (F_L − F_d)
  }
  void latch(const Measurement& entry) override { theta_0_ = entry.theta[static_cast<Eigen::Index>(p_.joint)]; }
  double gain(const std::string& n) const override {
    return n == "kp" ? p_.kp : n == "kd" ? p_.kd : n == "ki" ? p_.ki : 0.0;
  }
  void set_gain(const std::string& n, double v) override {
    if (n == "kp") p_.kp = v;
    if (n == "kd") p_.kd = v;
    if (n == "ki") p_.ki = v;
  }
  std::vector<std::size_t> joints() const override { return {p_.joint}; }

 private:
  LandedLoadParams p_;
  double theta_0_ = 0.0;
};

}  // namespace

std::unique_ptr<LawModel> make_landed_load(const LandedLoadParams& p) { return std::make_unique<LandedLoad>(p); }

std::unique_ptr<LawModel> make_cop_balance(const CopBalanceParams& p) { return std::make_unique<CopBalance>(p); }
std::unique_ptr<LawModel> make_weight_shift(const WeightShiftParams& p) { return std::make_unique<WeightShift>(p); }
std::unique_ptr<LawModel> make_joint_pd(const JointPdParams& p) { return std::make_unique<JointPd>(p); }

}  // namespace zmpctl::analyze
