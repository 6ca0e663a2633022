// Closed loop of one phase: nonlinear evaluation and central-difference linearisation.
#include "zmpctl/analyze/closed_loop.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>

namespace zmpctl::analyze {

namespace {
constexpr double kStepZ = 1e-5;  // rad (reduced coordinates are angle-like)
constexpr double kStepV = 1e-5;  // rad/s
constexpr double kStepU = 1e-3;  // N m (the dynamics are linear in τ)
constexpr double kStepW = 1e-4;  // law states (τ_f), scaled by max(1, |w|)
constexpr double kStepR = 1e-5;  // references (m or rad)
constexpr double kStepY = 1e-5;  // measurements
}  // namespace

ClosedLoop::ClosedLoop(PlanarDynamics dynamics, EstimatorModel estimator, std::vector<std::unique_ptr<LawModel>> laws,
                       Eigen::VectorXd theta_entry)
    : dyn_(std::move(dynamics)), est_(std::move(estimator)), laws_(std::move(laws)) {
  for (const auto& l : laws_) {
    w_offset_.push_back(nw_);
    r_offset_.push_back(nr_);
    nw_ += l->states();
    nr_ += l->refs();
  }
  dyn_.project(theta_entry);
  recentre(theta_entry);
  w0_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nw_));
  r0_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nr_));
  const Measurement entry =
      measure(Eigen::VectorXd::Zero(basis_.cols()), Eigen::VectorXd::Zero(basis_.cols()), nullptr);
  for (auto& l : laws_) l->latch(entry);
}

void ClosedLoop::recentre(const Eigen::VectorXd& theta) {
  theta0_ = theta;
  const auto n = static_cast<Eigen::Index>(dyn_.joints());
  if (dyn_.constraint_rows() == 0) {
    basis_ = Eigen::MatrixXd::Identity(n, n);
    return;
  }
  const Eigen::MatrixXd phi = dyn_.constraint_jacobian(theta);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(phi, Eigen::ComputeFullV);
  const double tol = 1e-9 * std::max(1.0, svd.singularValues().size() ? svd.singularValues()[0] : 1.0);
  Eigen::Index rank = 0;
  for (Eigen::Index i = 0; i < svd.singularValues().size(); ++i)
    if (svd.singularValues()[i] > tol) ++rank;
  basis_ = svd.matrixV().rightCols(n - rank);
  // Sign convention: the largest entry of each basis vector positive (stable output).
  for (Eigen::Index k = 0; k < basis_.cols(); ++k) {
    Eigen::Index imax = 0;
    basis_.col(k).cwiseAbs().maxCoeff(&imax);
    if (basis_(imax, k) < 0.0) basis_.col(k) *= -1.0;
  }
}

Eigen::VectorXd ClosedLoop::theta_at(const Eigen::VectorXd& z) const {
  Eigen::VectorXd th = theta0_ + basis_ * z;
  dyn_.project(th);
  return th;
}

Measurement ClosedLoop::measure(const Eigen::VectorXd& z, const Eigen::VectorXd& v,
                                const Eigen::VectorXd* cells) const {
  Measurement m;
  m.theta = theta_at(z);
  m.theta_dot = basis_ * v;
  m.cells = cells ? *cells : Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dyn_.model().load_cells().size()));
  est_.derive(m);
  return m;
}

Eigen::VectorXd ClosedLoop::law_output(const Eigen::VectorXd& w, const Eigen::VectorXd& r, const Measurement& y) const {
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dyn_.joints()));
  for (std::size_t l = 0; l < laws_.size(); ++l)
    laws_[l]->output(w.data() + w_offset_[l], r.data() + r_offset_[l], y, tau);
  return tau;
}

Eigen::VectorXd ClosedLoop::law_rate(const Eigen::VectorXd& w, const Eigen::VectorXd& r, const Measurement& y) const {
  Eigen::VectorXd rate = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nw_));
  for (std::size_t l = 0; l < laws_.size(); ++l)
    laws_[l]->rate(w.data() + w_offset_[l], r.data() + r_offset_[l], y, rate.data() + w_offset_[l]);
  return rate;
}

bool ClosedLoop::solve_equilibrium(const Eigen::VectorXd& r, std::string& why) {
  r0_ = r;
  const auto d = basis_.cols();
  const auto nw = static_cast<Eigen::Index>(nw_);
  auto residual = [&](const Eigen::VectorXd& x) {
    const Eigen::VectorXd z = x.head(d), w = x.tail(nw), v = Eigen::VectorXd::Zero(d);
    Measurement y = measure(z, v, nullptr);
    const Eigen::VectorXd tau = law_output(w, r, y);
    const Accel acc = dyn_.accelerate(y.theta, tau);
    y.cells =
        Eigen::Map<const Eigen::VectorXd>(acc.cell_force_n.data(), static_cast<Eigen::Index>(acc.cell_force_n.size()));
    est_.derive(y);
    Eigen::VectorXd f(d + nw);
    f.head(d) = basis_.transpose() * acc.theta_ddot;
    f.tail(nw) = law_rate(w, r, y);
    return f;
  };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(d + nw);
  x.tail(nw) = w0_;
  double res = residual(x).norm();
  for (int it = 0; it < 40 && res > 1e-11; ++it) {
    Eigen::MatrixXd jac(d + nw, d + nw);
    for (Eigen::Index k = 0; k < d + nw; ++k) {
      const double h = k < d ? kStepZ : kStepW * std::max(1.0, std::abs(x[k]));
      Eigen::VectorXd xp = x, xm = x;
      xp[k] += h;
      xm[k] -= h;
      jac.col(k) = (residual(xp) - residual(xm)) / (2.0 * h);
    }
    const Eigen::VectorXd f = residual(x);
    Eigen::VectorXd step = jac.colPivHouseholderQr().solve(-f);
    if (!step.allFinite()) break;
    // Limit angle steps to 0.2 rad per iteration.
    const double zmax = d > 0 ? step.head(d).lpNorm<Eigen::Infinity>() : 0.0;
    if (zmax > 0.2) step *= 0.2 / zmax;
    x += step;
    res = residual(x).norm();
    // Recentre the coordinates on the new point (keeps the tangent basis accurate).
    if (d > 0) {
      const Eigen::VectorXd th = theta_at(x.head(d));
      recentre(th);
      x.head(d).setZero();
    }
  }
  w0_ = x.tail(nw);
  if (!(res <= 1e-6)) {
    why = "no equilibrium found near the phase's entry posture (residual " + std::to_string(res) + ")";
    return false;
  }
  return true;
}

Eigen::VectorXd ClosedLoop::torque() const {
  const auto d = basis_.cols();
  return law_output(w0_, r0_, measure(Eigen::VectorXd::Zero(d), Eigen::VectorXd::Zero(d), nullptr));
}

Measurement ClosedLoop::measurement() const {
  const auto d = basis_.cols();
  Measurement y = measure(Eigen::VectorXd::Zero(d), Eigen::VectorXd::Zero(d), nullptr);
  const Accel acc = dyn_.accelerate(y.theta, torque());
  y.cells =
      Eigen::Map<const Eigen::VectorXd>(acc.cell_force_n.data(), static_cast<Eigen::Index>(acc.cell_force_n.size()));
  est_.derive(y);
  return y;
}

std::vector<std::size_t> ClosedLoop::driven() const {
  std::vector<std::size_t> out;
  for (const auto& l : laws_)
    for (std::size_t j : l->joints())
      if (std::find(out.begin(), out.end(), j) == out.end()) out.push_back(j);
  std::sort(out.begin(), out.end());
  return out;
}

LinearBlocks ClosedLoop::linearize() const {
  const auto d = basis_.cols();
  const auto n = static_cast<Eigen::Index>(dyn_.joints());
  const auto nc = static_cast<Eigen::Index>(dyn_.model().load_cells().size());
  const auto ny = 2 * n + nc;
  const auto nw = static_cast<Eigen::Index>(nw_);
  const auto nr = static_cast<Eigen::Index>(nr_);
  const Eigen::VectorXd u0 = torque();

  // Plant: (x, u) -> (x', y).
  auto plant = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd& xdot, Eigen::VectorXd& y) {
    const Eigen::VectorXd z = x.head(d), v = x.tail(d);
    const Eigen::VectorXd th = theta_at(z);
    const Accel acc = dyn_.accelerate(th, u);
    xdot.resize(2 * d);
    xdot.head(d) = v;
    xdot.tail(d) = basis_.transpose() * acc.theta_ddot;
    y.resize(ny);
    y.head(n) = th;
    y.segment(n, n) = basis_ * v;
    for (Eigen::Index i = 0; i < nc; ++i) y[2 * n + i] = acc.cell_force_n[static_cast<std::size_t>(i)];
  };
  LinearBlocks b;
  b.A.resize(2 * d, 2 * d);
  b.C.resize(ny, 2 * d);
  b.B.resize(2 * d, n);
  b.D.resize(ny, n);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(2 * d);
  for (Eigen::Index k = 0; k < 2 * d; ++k) {
    const double h = k < d ? kStepZ : kStepV;
    Eigen::VectorXd xp = x0, xm = x0, fp, fm, yp, ym;
    xp[k] += h;
    xm[k] -= h;
    plant(xp, u0, fp, yp);
    plant(xm, u0, fm, ym);
    b.A.col(k) = (fp - fm) / (2.0 * h);
    b.C.col(k) = (yp - ym) / (2.0 * h);
  }
  for (Eigen::Index k = 0; k < n; ++k) {
    Eigen::VectorXd up = u0, um = u0, fp, fm, yp, ym;
    up[k] += kStepU;
    um[k] -= kStepU;
    plant(x0, up, fp, yp);
    plant(x0, um, fm, ym);
    b.B.col(k) = (fp - fm) / (2.0 * kStepU);
    b.D.col(k) = (yp - ym) / (2.0 * kStepU);
  }

  // Controller: (w, r, y) -> (w', u), y unpacked into a Measurement.
  Eigen::VectorXd y0(ny);
  {
    Eigen::VectorXd f;
    plant(x0, u0, f, y0);
  }
  auto unpack = [&](const Eigen::VectorXd& y) {
    Measurement m;
    m.theta = y.head(n);
    m.theta_dot = y.segment(n, n);
    m.cells = y.tail(nc);
    est_.derive(m);
    return m;
  };
  b.Aw.resize(nw, nw);
  b.Cw.resize(n, nw);
  b.Bw.resize(nw, ny);
  b.Dw.resize(n, ny);
  b.Br.resize(nw, nr);
  b.Dr.resize(n, nr);
  const Measurement m0 = unpack(y0);
  for (Eigen::Index k = 0; k < nw; ++k) {
    const double h = kStepW * std::max(1.0, std::abs(w0_[k]));
    Eigen::VectorXd wp = w0_, wm = w0_;
    wp[k] += h;
    wm[k] -= h;
    b.Aw.col(k) = (law_rate(wp, r0_, m0) - law_rate(wm, r0_, m0)) / (2.0 * h);
    b.Cw.col(k) = (law_output(wp, r0_, m0) - law_output(wm, r0_, m0)) / (2.0 * h);
  }
  for (Eigen::Index k = 0; k < ny; ++k) {
    Eigen::VectorXd yp = y0, ym = y0;
    yp[k] += kStepY;
    ym[k] -= kStepY;
    const Measurement mp = unpack(yp), mm = unpack(ym);
    b.Bw.col(k) = (law_rate(w0_, r0_, mp) - law_rate(w0_, r0_, mm)) / (2.0 * kStepY);
    b.Dw.col(k) = (law_output(w0_, r0_, mp) - law_output(w0_, r0_, mm)) / (2.0 * kStepY);
  }
  for (Eigen::Index k = 0; k < nr; ++k) {
    Eigen::VectorXd rp = r0_, rm = r0_;
    rp[k] += kStepR;
    rm[k] -= kStepR;
    b.Br.col(k) = (law_rate(w0_, rp, m0) - law_rate(w0_, rm, m0)) / (2.0 * kStepR);
    b.Dr.col(k) = (law_output(w0_, rp, m0) - law_output(w0_, rm, m0)) / (2.0 * kStepR);
  }
  return b;
}

namespace {
/// u = G (Cw w + Dw C x + Dr r) with G = (I − Dw D K)⁻¹ K-scaled; returns the pieces.
struct Feedback {
  Eigen::MatrixXd ux, uw, ur;  // u_ctrl in terms of x, w, r
};
Feedback feedback(const LinearBlocks& b, const Eigen::MatrixXd& k) {
  const auto n = b.B.cols();
  const Eigen::MatrixXd g = (Eigen::MatrixXd::Identity(n, n) - b.Dw * b.D * k).inverse();
  return {g * b.Dw * b.C, g * b.Cw, g * b.Dr};
}
ClosedLoopMatrices assemble(const LinearBlocks& b, const Eigen::MatrixXd& k) {
  const Feedback f = feedback(b, k);
  const auto nx = b.A.rows(), nw = b.Aw.rows();
  ClosedLoopMatrices m;
  m.A.resize(nx + nw, nx + nw);
  m.A.topLeftCorner(nx, nx) = b.A + b.B * k * f.ux;
  m.A.topRightCorner(nx, nw) = b.B * k * f.uw;
  m.A.bottomLeftCorner(nw, nx) = b.Bw * (b.C + b.D * k * f.ux);
  m.A.bottomRightCorner(nw, nw) = b.Aw + b.Bw * b.D * k * f.uw;
  m.Br.resize(nx + nw, b.Br.cols());
  m.Br.topRows(nx) = b.B * k * f.ur;
  m.Br.bottomRows(nw) = b.Bw * b.D * k * f.ur + b.Br;
  return m;
}
}  // namespace

ClosedLoopMatrices continuous_closed_loop(const LinearBlocks& b) {
  return assemble(b, Eigen::MatrixXd::Identity(b.B.cols(), b.B.cols()));
}

Eigen::MatrixXd continuous_closed_loop_scaled(const LinearBlocks& b, std::size_t joint, double gain) {
  Eigen::MatrixXd k = Eigen::MatrixXd::Identity(b.B.cols(), b.B.cols());
  k(static_cast<Eigen::Index>(joint), static_cast<Eigen::Index>(joint)) = gain;
  return assemble(b, k).A;
}

void zoh(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double period_s, Eigen::MatrixXd& phi,
         Eigen::MatrixXd& gamma) {
  const auto n = a.rows(), m = b.cols();
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(n + m, n + m);
  big.topLeftCorner(n, n) = a * period_s;
  big.topRightCorner(n, m) = b * period_s;
  const Eigen::MatrixXd e = big.exp();
  phi = e.topLeftCorner(n, n);
  gamma = e.topRightCorner(n, m);
}

ClosedLoopMatrices discrete_closed_loop(const LinearBlocks& b, double period_s,
                                        const std::vector<std::size_t>& driven) {
  const auto nx = b.A.rows(), nw = b.Aw.rows(), n = b.B.cols();
  const auto np = static_cast<Eigen::Index>(driven.size());
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(np, n);  // u_prev = S u
  for (Eigen::Index i = 0; i < np; ++i) s(i, static_cast<Eigen::Index>(driven[static_cast<std::size_t>(i)])) = 1.0;
  Eigen::MatrixXd phi, gamma;
  zoh(b.A, b.B, period_s, phi, gamma);
  // u_k = Cw w + Dw (C x + D Sᵀ p) + Dr r
  const Eigen::MatrixXd ux = b.Dw * b.C, uw = b.Cw, up = b.Dw * b.D * s.transpose(), ur = b.Dr;
  const auto dim = nx + nw + np;
  ClosedLoopMatrices m;
  m.A = Eigen::MatrixXd::Zero(dim, dim);
  m.Br = Eigen::MatrixXd::Zero(dim, b.Br.cols());
  // x+ = Φ x + Γ u
  m.A.block(0, 0, nx, nx) = phi + gamma * ux;
  m.A.block(0, nx, nx, nw) = gamma * uw;
  m.A.block(0, nx + nw, nx, np) = gamma * up;
  m.Br.topRows(nx) = gamma * ur;
  // w+ = w + T (Aw w + Bw (C x + D Sᵀ p) + Br r)   (the plugins' forward-Euler integrators)
  m.A.block(nx, 0, nw, nx) = period_s * b.Bw * b.C;
  m.A.block(nx, nx, nw, nw) = Eigen::MatrixXd::Identity(nw, nw) + period_s * b.Aw;
  m.A.block(nx, nx + nw, nw, np) = period_s * b.Bw * b.D * s.transpose();
  m.Br.middleRows(nx, nw) = period_s * b.Br;
  // p+ = S u
  m.A.block(nx + nw, 0, np, nx) = s * ux;
  m.A.block(nx + nw, nx, np, nw) = s * uw;
  m.A.block(nx + nw, nx + nw, np, np) = s * up;
  m.Br.bottomRows(np) = s * ur;
  return m;
}

std::complex<double> OpenLoop::at(std::complex<double> s) const {
  const auto n = A.rows();
  const Eigen::MatrixXcd m = s * Eigen::MatrixXcd::Identity(n, n) - A.cast<std::complex<double>>();
  const Eigen::VectorXcd x = m.partialPivLu().solve(b.cast<std::complex<double>>());
  return -(c.cast<std::complex<double>>() * x)(0) - d;
}

OpenLoop open_loop_at(const LinearBlocks& b, std::size_t joint) {
  // Channel j of the plant input is v; the controller's u_j is the output; the others closed.
  const auto n = b.B.cols(), nx = b.A.rows(), nw = b.Aw.rows();
  const auto j = static_cast<Eigen::Index>(joint);
  Eigen::MatrixXd s = Eigen::MatrixXd::Identity(n, n);
  s(j, j) = 0.0;
  const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, j);
  // u_ctrl = G (Cw w + Dw C x + Dw D e v), G = (I − Dw D S)⁻¹; u_applied = S u_ctrl + e v.
  const Eigen::MatrixXd g = (Eigen::MatrixXd::Identity(n, n) - b.Dw * b.D * s).inverse();
  const Eigen::MatrixXd ux = g * b.Dw * b.C, uw = g * b.Cw;
  const Eigen::VectorXd uv = g * b.Dw * b.D * e;
  OpenLoop o;
  o.A.resize(nx + nw, nx + nw);
  o.A.topLeftCorner(nx, nx) = b.A + b.B * s * ux;
  o.A.topRightCorner(nx, nw) = b.B * s * uw;
  o.A.bottomLeftCorner(nw, nx) = b.Bw * (b.C + b.D * s * ux);
  o.A.bottomRightCorner(nw, nw) = b.Aw + b.Bw * b.D * s * uw;
  o.b.resize(nx + nw);
  o.b.head(nx) = b.B * (s * uv + e);
  o.b.tail(nw) = b.Bw * b.D * (s * uv + e);
  o.c.resize(nx + nw);
  o.c.head(nx) = ux.row(j);
  o.c.tail(nw) = uw.row(j);
  o.d = uv[j];
  // L = −(u_ctrl_j / v): negative-feedback convention, the loop is closed by v = u_ctrl_j.
  return o;
}

std::vector<std::complex<double>> eigenvalues(const Eigen::MatrixXd& m) {
  std::vector<std::complex<double>> out;
  if (m.rows() == 0) return out;
  Eigen::EigenSolver<Eigen::MatrixXd> es(m, false);
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) out.push_back(es.eigenvalues()[i]);
  std::sort(out.begin(), out.end(),
            [](auto a, auto b) { return a.real() != b.real() ? a.real() < b.real() : a.imag() > b.imag(); });
  return out;
}

}  // namespace zmpctl::analyze
