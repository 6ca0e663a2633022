// The whole sampled loop of a phase: plant + actuators stepped at the physics step under the
// held command, sensor delays as delay states, the laws' integrators at the control period.
#include "zmpctl/analyze/whole_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace zmpctl::analyze {

namespace {
using Eigen::Index;
using Eigen::MatrixXd;

Index idx(std::size_t i) { return static_cast<Index>(i); }

/// One measurement channel (rows of y) with its delay.
struct Channel {
  std::vector<Index> rows;
  DelaySplit delay;
};
}  // namespace

DelaySplit split_steps(std::size_t steps, std::size_t substeps_per_tick) {
  const std::size_t m = std::max<std::size_t>(1, substeps_per_tick);
  return {steps / m, steps % m};
}

DelaySplit split_delay(double delay_s, double physics_step_s, std::size_t substeps_per_tick) {
  const double steps = delay_s > 0.0 && physics_step_s > 0.0 ? std::round(delay_s / physics_step_s) : 0.0;
  return split_steps(static_cast<std::size_t>(steps), substeps_per_tick);
}

std::vector<JointDrive> joint_drives(const RobotModel& model, double physics_step_s) {
  std::vector<JointDrive> out(model.joints().size());
  for (std::size_t j = 0; j < out.size(); ++j) {
    const Joint& jt = model.joints()[j];
    if (!jt.has_actuator) continue;
    const Actuator& a = jt.actuator;
    out[j].reflected_inertia_kgm2 = a.reflected_inertia_kgm2();
    out[j].viscous_nms_per_rad = a.viscous_nms_per_rad;
    out[j].lag_s = a.lag_s;
    out[j].delay_steps = static_cast<std::size_t>(std::max(0.0, std::round(a.delay_s / physics_step_s)));
  }
  return out;
}

WholeLoop build_whole_loop(const LinearBlocks& b, const Eigen::MatrixXd& basis, const Eigen::MatrixXd& mr,
                           const std::vector<std::size_t>& driven, const WholeLoopSpec& spec) {
  const Index n = b.B.cols(), d = basis.cols(), nx = 2 * d, ny = b.C.rows(), nw = b.Aw.rows();
  const std::size_t m = std::max<std::size_t>(1, spec.substeps);
  const double h = spec.physics_step_s, period = h * static_cast<double>(m);
  std::vector<JointDrive> drives = spec.drives;
  drives.resize(static_cast<std::size_t>(n));
  std::vector<bool> is_driven(static_cast<std::size_t>(n), false);
  for (std::size_t j : driven) is_driven[j] = true;

  // 1. Continuous plant with the drives' reflected inertia J and viscous friction b on the joint
  // coordinates: Nᵀ(M + J)N z'' = K_r z − NᵀbN z' + Nᵀτ, the rigid terms (K_r, Nᵀ) recovered from
  // the rigid linearisation as M_r·A and M_r·B. The load cells are those of the rigid plant under
  // the net torque τ − J θ'' − b θ' (the same accelerations).
  MatrixXd jm = MatrixXd::Zero(n, n), bm = MatrixXd::Zero(n, n);
  for (Index j = 0; j < n; ++j) {
    jm(j, j) = drives[static_cast<std::size_t>(j)].reflected_inertia_kgm2;
    bm(j, j) = drives[static_cast<std::size_t>(j)].viscous_nms_per_rad;
  }
  MatrixXd ap = b.A, bp = b.B, cy = b.C, dy = b.D;
  if (!jm.isZero(0.0) || !bm.isZero(0.0)) {
    const MatrixXd mr2 = mr + basis.transpose() * jm * basis;
    MatrixXd force_x = mr * b.A.bottomRows(d);
    force_x.rightCols(d) -= basis.transpose() * bm * basis;
    const MatrixXd force_u = mr * b.B.bottomRows(d);
    const auto lu = mr2.partialPivLu();
    ap.bottomRows(d) = lu.solve(force_x);
    bp.bottomRows(d) = lu.solve(force_u);
    MatrixXd tx = -jm * basis * ap.bottomRows(d);
    tx.rightCols(d) -= bm * basis;
    const MatrixXd tu = MatrixXd::Identity(n, n) - jm * basis * bp.bottomRows(d);
    cy = b.C + b.D * tx;
    dy = b.D * tu;
  }

  // 2. The first-order torque lags as states a: τ_app = a (lagged joints) or e, a' = (e − a)/lag.
  std::vector<Index> lagged;
  for (Index j = 0; j < n; ++j)
    if (is_driven[static_cast<std::size_t>(j)] && drives[static_cast<std::size_t>(j)].lag_s > 0.0) lagged.push_back(j);
  const Index nl = idx(lagged.size());
  MatrixXd la = MatrixXd::Zero(n, nl), le = MatrixXd::Identity(n, n), el = MatrixXd::Zero(nl, n);
  MatrixXd ac = MatrixXd::Zero(nx + nl, nx + nl), bc = MatrixXd::Zero(nx + nl, n);
  for (Index i = 0; i < nl; ++i) {
    const Index j = lagged[static_cast<std::size_t>(i)];
    const double tau = drives[static_cast<std::size_t>(j)].lag_s;
    la(j, i) = 1.0;
    le(j, j) = 0.0;
    el(i, j) = 1.0;
    ac(nx + i, nx + i) = -1.0 / tau;
    bc(nx + i, j) = 1.0 / tau;
  }
  ac.topLeftCorner(nx, nx) = ap;
  ac.block(0, nx, nx, nl) = bp * la;
  bc.topRows(nx) = bp * le;
  MatrixXd fc, gc;
  zoh(ac, bc, h, fc, gc);  // exact over one physics step: the command is constant within it

  // 3. Transport delay registers (whole physics steps): e_j = the command of delay_steps ago.
  std::vector<Index> reg_offset(static_cast<std::size_t>(n), -1);
  Index nreg = 0;
  for (Index j = 0; j < n; ++j) {
    const std::size_t nd = drives[static_cast<std::size_t>(j)].delay_steps;
    if (is_driven[static_cast<std::size_t>(j)] && nd > 0) {
      reg_offset[static_cast<std::size_t>(j)] = nx + nl + nreg;
      nreg += idx(nd);
    }
  }
  const Index nX = nx + nl + nreg;
  MatrixXd re = MatrixXd::Zero(n, nX), ue = MatrixXd::Zero(n, n);
  MatrixXd f = MatrixXd::Zero(nX, nX), g = MatrixXd::Zero(nX, n);
  for (Index j = 0; j < n; ++j) {
    const Index off = reg_offset[static_cast<std::size_t>(j)];
    if (off < 0) {
      ue(j, j) = 1.0;
      continue;
    }
    const Index nd = idx(drives[static_cast<std::size_t>(j)].delay_steps);
    re(j, off + nd - 1) = 1.0;
    g(off, j) = 1.0;
    for (Index i = 1; i < nd; ++i) f(off + i, off + i - 1) = 1.0;
  }
  f.topLeftCorner(nx + nl, nx + nl) = fc;
  f.topRows(nx + nl) += gc * re;
  g.topRows(nx + nl) = gc * ue;
  // Torque applied during a physics step (lag state at its start): τ_app = Sa X + Su u.
  MatrixXd sa = le * re, su = le * ue;
  sa.block(0, nx, n, nl) += la;
  MatrixXd cyx = MatrixXd::Zero(ny, nX);
  cyx.leftCols(nx) = cy;

  // 4. Powers over the tick: X_i = F^i X_0 + G_i u (i physics steps into the tick).
  std::vector<MatrixXd> fpow(m + 1), gsum(m + 1);
  fpow[0] = MatrixXd::Identity(nX, nX);
  gsum[0] = MatrixXd::Zero(nX, n);
  for (std::size_t i = 0; i < m; ++i) {
    fpow[i + 1] = f * fpow[i];
    gsum[i + 1] = f * gsum[i] + g;
  }

  // 5. Channels: the encoders (θ, θ') and the load cells, each with its delay; merged when equal.
  std::vector<Channel> channels;
  {
    Channel enc, cells;
    for (Index r = 0; r < 2 * n; ++r) enc.rows.push_back(r);
    for (Index r = 2 * n; r < ny; ++r) cells.rows.push_back(r);
    enc.delay = spec.encoder_delay;
    cells.delay = spec.cell_delay;
    if (enc.delay.ticks == cells.delay.ticks && enc.delay.substeps == cells.delay.substeps) {
      enc.rows.insert(enc.rows.end(), cells.rows.begin(), cells.rows.end());
      channels.push_back(enc);
    } else {
      channels.push_back(enc);
      channels.push_back(cells);
    }
  }
  // What the laws use of y: q = [Dw; Bw] y (their output feed-through and integrator inputs).
  const Index nq = n + nw;
  MatrixXd qfull(nq, ny);
  qfull.topRows(n) = b.Dw;
  qfull.bottomRows(nw) = b.Bw;

  // Layout of ξ. Each channel's delay states hold only the rank-r combinations of its rows that
  // the laws use (q_c = W_c Q_c y by the SVD, e.g. r = 2 for eq. (26): τ_φ and the CoP error), so a
  // long delay line stays small.
  const Index op = nX, ow = nX + n;
  Index dim = ow + nw;
  struct ChannelLayout {
    Index s = -1, line = -1, rank = 0;
    MatrixXd w, q;  // nq × r, r × ny
  };
  std::vector<ChannelLayout> lay(channels.size());
  for (std::size_t c = 0; c < channels.size(); ++c) {
    MatrixXd masked = MatrixXd::Zero(nq, ny);
    for (Index r : channels[c].rows) masked.col(r) = qfull.col(r);
    Eigen::JacobiSVD<MatrixXd> svd(masked, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const auto& sv = svd.singularValues();
    const double tol = 1e-12 * (sv.size() > 0 ? std::max(sv[0], 1e-300) : 1.0);
    Index r = 0;
    while (r < sv.size() && sv[r] > tol) ++r;
    lay[c].rank = r;
    lay[c].w = svd.matrixU().leftCols(r);
    lay[c].q = sv.head(r).asDiagonal() * svd.matrixV().leftCols(r).transpose();
    if (channels[c].delay.substeps > 0 && channels[c].delay.substeps < m) {
      lay[c].s = dim;
      dim += r;
    }
    if (channels[c].delay.ticks > 0) {
      lay[c].line = dim;
      dim += r * idx(channels[c].delay.ticks);
    }
  }

  WholeLoop out;
  out.period_s = period;
  out.driven = driven;
  out.plant_states = nX;
  out.phi = MatrixXd::Zero(dim, dim);
  out.gamma = MatrixXd::Zero(dim, n);
  MatrixXd used = MatrixXd::Zero(nq, dim);  // q as the laws see it at this tick, in terms of ξ
  std::vector<MatrixXd> sels, ws;           // per channel: used = Σ W_c sel_c ξ
  // Plant and the last physics step's torque.
  out.phi.block(0, 0, nX, nX) = fpow[m];
  out.gamma.topRows(nX) = gsum[m];
  out.phi.block(op, 0, n, nX) = sa * fpow[m - 1];
  out.gamma.middleRows(op, n) = sa * gsum[m - 1] + su;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const MatrixXd& q = lay[c].q;
    const Index r = lay[c].rank;
    MatrixXd src = MatrixXd::Zero(r, dim);
    if (lay[c].s >= 0) {
      // s⁺ = the measurement j physics steps before the next tick (inside this tick).
      const std::size_t at = m - channels[c].delay.substeps;
      out.phi.block(lay[c].s, 0, r, nX) = q * cyx * fpow[at] + q * dy * sa * fpow[at - 1];
      out.gamma.middleRows(lay[c].s, r) = q * cyx * gsum[at] + q * dy * (sa * gsum[at - 1] + su);
      src.block(0, lay[c].s, r, r) = MatrixXd::Identity(r, r);
    } else {
      src.leftCols(nX) = q * cyx;
      src.middleCols(op, n) = q * dy;
    }
    MatrixXd sel = src;
    if (lay[c].line >= 0) {
      const Index ticks = idx(channels[c].delay.ticks);
      out.phi.middleRows(lay[c].line, r) += src;
      for (Index i = 1; i < ticks; ++i)
        out.phi.block(lay[c].line + i * r, lay[c].line + (i - 1) * r, r, r) = MatrixXd::Identity(r, r);
      sel = MatrixXd::Zero(r, dim);
      sel.middleCols(lay[c].line + (ticks - 1) * r, r) = MatrixXd::Identity(r, r);
    }
    used += lay[c].w * sel;
    sels.push_back(sel);
    ws.push_back(lay[c].w);
  }
  // Laws: u = Cw w + Dw y_used; w⁺ = w + T (Aw w + Bw y_used) (the plugins' forward Euler).
  out.k = used.topRows(n);
  out.k.middleCols(ow, nw) += b.Cw;
  out.phi.block(ow, ow, nw, nw) += MatrixXd::Identity(nw, nw) + period * b.Aw;
  out.phi.middleRows(ow, nw) += period * used.bottomRows(nw);
  // The loop cut where the laws read the measurement: closed = Φ_ol + B_ν C_ν (uniform-delay crossing).
  {
    Index rt = 0;
    for (const auto& m2 : sels) rt += m2.rows();
    out.nu_c = MatrixXd::Zero(rt, dim);
    MatrixXd wst = MatrixXd::Zero(nq, rt);
    Index at = 0;
    for (std::size_t c = 0; c < sels.size(); ++c) {
      out.nu_c.middleRows(at, sels[c].rows()) = sels[c];
      wst.middleCols(at, sels[c].rows()) = ws[c];
      at += sels[c].rows();
    }
    MatrixXd bq = MatrixXd::Zero(dim, nq);
    bq.leftCols(n) = out.gamma;
    bq.block(ow, n, nw, nw) = period * MatrixXd::Identity(nw, nw);
    out.nu_b = bq * wst;
    out.phi_ol = out.phi;
    out.phi_ol.middleRows(ow, nw) -= period * used.bottomRows(nw);
    out.phi_ol += out.gamma * (out.k - used.topRows(n));
  }
  return out;
}

double spectral_radius(const Eigen::MatrixXd& m) {
  if (m.rows() == 0) return 0.0;
  Eigen::EigenSolver<Eigen::MatrixXd> es(m, false);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

std::complex<double> loop_transfer(const WholeLoop& w, std::size_t joint, std::complex<double> z) {
  const Index j = idx(joint), dim = w.phi.rows();
  MatrixXd sk = w.k;
  sk.row(j).setZero();
  const Eigen::MatrixXcd a = (w.phi + w.gamma * sk).cast<std::complex<double>>();
  const Eigen::MatrixXcd lhs = z * Eigen::MatrixXcd::Identity(dim, dim) - a;
  const Eigen::VectorXcd x = lhs.partialPivLu().solve(w.gamma.col(j).cast<std::complex<double>>());
  return -(w.k.row(j).cast<std::complex<double>>() * x)(0);
}

DiscreteMargins discrete_margins(const WholeLoop& w, std::size_t joint) {
  DiscreteMargins out;
  out.joint = joint;
  const Index j = idx(joint);
  const double period = w.period_s, nyquist = std::numbers::pi / period;
  auto rho_at_gain = [&](double gain) {
    MatrixXd k = w.k;
    k.row(j) *= gain;
    return spectral_radius(w.phi + w.gamma * k);
  };
  // Gain interval on the eigenvalues (exact also when the open loop is unstable).
  if (rho_at_gain(1.0) < 1.0) {
    auto edge = [&](double factor, double limit, bool& unbounded) {
      double inside = 1.0, outside = factor;
      while (rho_at_gain(outside) < 1.0) {
        inside = outside;
        outside *= factor;
        if ((factor > 1.0 && outside > limit) || (factor < 1.0 && outside < limit)) {
          unbounded = true;
          return inside;
        }
      }
      for (int it = 0; it < 40; ++it) {
        const double mid = std::sqrt(inside * outside);
        (rho_at_gain(mid) < 1.0 ? inside : outside) = mid;
      }
      return inside;
    };
    bool low_unbounded = false;
    out.gain_high = edge(2.0, 1e4, out.high_unbounded);
    out.gain_low = edge(0.5, 1e-4, low_unbounded);
    if (low_unbounded) out.gain_low = 0.0;
  } else {
    out.gain_low = out.gain_high = std::numeric_limits<double>::quiet_NaN();
  }
  // Frequency response on the unit circle z = e^{iωT}, ω up to the Nyquist frequency π/T.
  auto at = [&](double om) { return loop_transfer(w, joint, std::polar(1.0, om * period)); };
  const int points = 1500;
  const double om_min = 1e-3;
  std::vector<double> om(points);
  std::vector<std::complex<double>> l(points);
  for (int i = 0; i < points; ++i) {
    om[static_cast<std::size_t>(i)] =
        i == points - 1 ? nyquist : om_min * std::pow(nyquist / om_min, static_cast<double>(i) / (points - 1));
    l[static_cast<std::size_t>(i)] = at(om[static_cast<std::size_t>(i)]);
  }
  auto refine = [&](double a, double b, const auto& f) {
    const double fa = f(at(a));
    for (int it = 0; it < 50; ++it) {
      const double mid = 0.5 * (a + b);
      ((f(at(mid)) > 0.0) == (fa > 0.0) ? a : b) = mid;
    }
    return 0.5 * (a + b);
  };
  const auto mag = [](std::complex<double> v) { return std::abs(v) - 1.0; };
  const auto imag = [](std::complex<double> v) { return v.imag(); };
  out.phase_margin_deg = std::numeric_limits<double>::infinity();
  for (int i = 1; i < points; ++i) {
    const auto a = static_cast<std::size_t>(i - 1), bb = static_cast<std::size_t>(i);
    if ((mag(l[a]) > 0.0) != (mag(l[bb]) > 0.0)) {
      const double wc = refine(om[a], om[bb], mag);
      double pm = std::arg(at(wc)) * 180.0 / std::numbers::pi + 180.0;  // distance from −1
      if (pm > 180.0) pm -= 360.0;
      if (pm < out.phase_margin_deg) {
        out.phase_margin_deg = pm;
        out.crossover_radps = wc;
        out.delay_margin_s = pm > 0.0 ? pm * std::numbers::pi / 180.0 / wc : 0.0;
        out.has_crossover = true;
      }
    }
    if ((imag(l[a]) > 0.0) != (imag(l[bb]) > 0.0)) {
      const double wp = refine(om[a], om[bb], imag);
      const std::complex<double> v = at(wp);
      if (v.real() < 0.0) out.phase_crossovers.push_back({wp, 1.0 / std::abs(v)});
    }
  }
  if (l.back().real() < 0.0 && std::abs(l.back().imag()) < 1e-9 * std::max(1.0, std::abs(l.back())))
    out.phase_crossovers.push_back({nyquist, 1.0 / std::abs(l.back())});
  if (!out.has_crossover) out.phase_margin_deg = 0.0;
  return out;
}

}  // namespace zmpctl::analyze

namespace zmpctl::analyze {

CriticalDelay critical_delay(const WholeLoopInputs& in, std::size_t max_added_steps) {
  CriticalDelay out;
  const std::size_t m = std::max<std::size_t>(1, in.spec.substeps);
  const std::size_t enc0 = in.spec.encoder_delay.total_steps(m), cell0 = in.spec.cell_delay.total_steps(m);
  auto stable = [&](std::size_t added) {
    WholeLoopSpec s = in.spec;
    s.encoder_delay = split_steps(enc0 + added, m);
    s.cell_delay = split_steps(cell0 + added, m);
    return in.stable(s);
  };
  out.nominal_stable = stable(0);
  if (!out.nominal_stable) return out;
  std::size_t lo = 0, hi = m;
  while (stable(hi)) {
    lo = hi;
    if (hi >= max_added_steps) {
      out.last_stable_steps = hi;
      return out;
    }
    hi = std::min(2 * hi, max_added_steps);
  }
  while (hi - lo > 1) {
    const std::size_t mid = lo + (hi - lo) / 2;
    (stable(mid) ? lo : hi) = mid;
  }
  out.found = true;
  out.last_stable_steps = lo;
  out.first_unstable_steps = hi;
  return out;
}

LargestPeriod largest_stable_period(const WholeLoopInputs& in, std::size_t max_substeps) {
  LargestPeriod out;
  const std::size_t m0 = std::max<std::size_t>(1, in.spec.substeps);
  auto stable = [&](std::size_t m) {
    WholeLoopSpec s = in.spec;
    s.substeps = m;
    s.encoder_delay = {in.spec.encoder_delay.ticks, 0};  // a delay in ticks stays in ticks
    s.cell_delay = {in.spec.cell_delay.ticks, 0};
    return in.stable(s);
  };
  out.nominal_stable = stable(m0);
  std::size_t lo = 0, hi = m0;
  if (out.nominal_stable) {
    lo = m0;
    hi = 2 * m0;
    while (stable(hi)) {
      lo = hi;
      if (hi >= max_substeps) {
        out.last_stable_substeps = hi;
        return out;
      }
      hi = std::min(2 * hi, max_substeps);
    }
  }
  while (hi - lo > 1) {
    const std::size_t mid = lo + (hi - lo) / 2;
    (stable(mid) ? lo : hi) = mid;
  }
  out.found = lo > 0 || out.nominal_stable;
  out.last_stable_substeps = lo;
  out.first_unstable_substeps = hi;
  return out;
}

}  // namespace zmpctl::analyze

namespace zmpctl::analyze {

DelayCrossing uniform_delay_crossing(const WholeLoop& w) {
  DelayCrossing out;
  const Index dim = w.phi_ol.rows(), r = w.nu_c.rows();
  if (r == 0) return out;
  const Eigen::MatrixXcd a = w.phi_ol.cast<std::complex<double>>(), b = w.nu_b.cast<std::complex<double>>(),
                         c = w.nu_c.cast<std::complex<double>>();
  auto mu = [&](double th) {
    const Eigen::MatrixXcd lhs = std::polar(1.0, th) * Eigen::MatrixXcd::Identity(dim, dim) - a;
    const Eigen::MatrixXcd g = c * lhs.partialPivLu().solve(b);
    Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(g, false);
    return Eigen::VectorXcd(es.eigenvalues());
  };
  auto outside = [&](double th) {
    const Eigen::VectorXcd m = mu(th);
    int k = 0;
    for (Index i = 0; i < m.size(); ++i) k += std::abs(m[i]) > 1.0 ? 1 : 0;
    return k;
  };
  const int points = 3000;
  const double th_min = 1e-8, th_max = std::numbers::pi;
  double prev_th = th_min;
  int prev = outside(prev_th);
  for (int i = 1; i < points; ++i) {
    const double th = th_min * std::pow(th_max / th_min, static_cast<double>(i) / (points - 1));
    const int now = outside(th);
    if (now != prev) {
      double lo = prev_th, hi = th;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (outside(mid) == prev ? lo : hi) = mid;
      }
      const double tc = 0.5 * (lo + hi);
      const Eigen::VectorXcd m = mu(tc);
      Index best = 0;
      for (Index k = 1; k < m.size(); ++k)
        if (std::abs(std::abs(m[k]) - 1.0) < std::abs(std::abs(m[best]) - 1.0)) best = k;
      // e^{−iNθ} μ = 1: N θ = arg μ (mod 2π), the smallest N ≥ 0.
      double ang = std::arg(m[best]);
      if (ang < 0.0) ang += 2.0 * std::numbers::pi;
      const double ticks = ang / tc;
      if (!out.found || ticks < out.ticks) {
        out.found = true;
        out.ticks = ticks;
        out.theta = tc;
      }
    }
    prev = now;
    prev_th = th;
  }
  return out;
}

}  // namespace zmpctl::analyze
