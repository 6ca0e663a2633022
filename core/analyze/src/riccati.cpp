// Riccati by the matrix sign function; Ackermann pole placement; controllability.
#include "zmpctl/analyze/riccati.hpp"

#include <cmath>
#include <stdexcept>

namespace zmpctl::analyze {

CareResult solve_care(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                      const Eigen::MatrixXd& r) {
  const auto n = a.rows();
  const Eigen::MatrixXd rinv = r.inverse();
  const Eigen::MatrixXd g = b * rinv * b.transpose();
  Eigen::MatrixXd h(2 * n, 2 * n);
  h << a, -g, -q, -a.transpose();
  // Z_{k+1} = (Z_k/c + c Z_k⁻¹)/2, c = |det Z_k|^{1/(2n)}  →  sign(H).
  Eigen::MatrixXd z = h;
  CareResult out;
  for (int it = 1; it <= 100; ++it) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(z);
    const Eigen::MatrixXd zinv = lu.inverse();
    const double logdet = lu.matrixLU().diagonal().array().abs().log().sum();
    const double c = std::exp(-logdet / static_cast<double>(2 * n));  // 1/|det|^{1/2n}
    const Eigen::MatrixXd next = 0.5 * (c * z + zinv / c);
    const double change = (next - z).norm() / std::max(1.0, next.norm());
    z = next;
    out.iterations = it;
    if (change < 1e-13) break;
  }
  // sign(H) = W: the stable invariant subspace is the kernel of W + I:
  // [W12; W22 + I] X = −[W11 + I; W21].
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << z.topRightCorner(n, n), z.bottomRightCorner(n, n) + eye;
  rhs << z.topLeftCorner(n, n) + eye, z.bottomLeftCorner(n, n);
  Eigen::MatrixXd x = lhs.colPivHouseholderQr().solve(-rhs);
  x = 0.5 * (x + x.transpose());
  out.x = x;
  out.k = rinv * b.transpose() * x;
  const Eigen::MatrixXd res = a.transpose() * x + x * a - x * g * x + q;
  out.residual = res.norm() / std::max(1.0, q.norm());
  Eigen::EigenSolver<Eigen::MatrixXd> es(a - b * out.k, false);
  bool hurwitz = true;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) hurwitz = hurwitz && es.eigenvalues()[i].real() < 0.0;
  out.ok = x.allFinite() && out.residual < 1e-8 && hurwitz;
  return out;
}

Eigen::RowVectorXd place_poles(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                               const std::vector<std::complex<double>>& poles) {
  const auto n = a.rows();
  if (static_cast<Eigen::Index>(poles.size()) != n)
    throw std::invalid_argument("need " + std::to_string(n) + " poles, got " + std::to_string(poles.size()));
  // Desired characteristic polynomial, real coefficients (conjugate pairs).
  std::vector<std::complex<double>> coef = {1.0};
  for (const auto& p : poles) {
    std::vector<std::complex<double>> next(coef.size() + 1, 0.0);
    for (std::size_t i = 0; i < coef.size(); ++i) {
      next[i] += coef[i];
      next[i + 1] -= p * coef[i];
    }
    coef = next;
  }
  for (const auto& c : coef)
    if (std::abs(c.imag()) > 1e-9 * std::max(1.0, std::abs(c)))
      throw std::invalid_argument("complex poles must come in conjugate pairs");
  // p(A) = Aⁿ + c1 Aⁿ⁻¹ + … + cn I
  Eigen::MatrixXd pa = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t i = 0; i < coef.size(); ++i) pa = pa * a + coef[i].real() * Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd ctrb(n, n);
  Eigen::VectorXd col = b;
  for (Eigen::Index i = 0; i < n; ++i) {
    ctrb.col(i) = col;
    col = a * col;
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(ctrb);
  if (lu.rank() < n) throw std::invalid_argument("the plant is not controllable from this input");
  const Eigen::RowVectorXd last = Eigen::RowVectorXd::Unit(n, n - 1);
  const Eigen::RowVectorXd k_ack = last * ctrb.inverse() * pa;  // eig(A − b k_ack) = poles
  return -k_ack;
}

Controllability controllability(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const auto n = a.rows(), m = b.cols();
  Eigen::MatrixXd ctrb(n, n * m);
  Eigen::MatrixXd blk = b;
  for (Eigen::Index i = 0; i < n; ++i) {
    ctrb.middleCols(i * m, m) = blk;
    blk = a * blk;
  }
  // Scale columns to unit norm so that units do not decide the rank.
  for (Eigen::Index c = 0; c < ctrb.cols(); ++c) {
    const double s = ctrb.col(c).norm();
    if (s > 0.0) ctrb.col(c) /= s;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(ctrb);
  const auto& sv = svd.singularValues();
  Controllability out;
  out.states = static_cast<int>(n);
  if (sv.size() == 0 || sv[0] == 0.0) return out;
  for (Eigen::Index i = 0; i < sv.size(); ++i)
    if (sv[i] > 1e-9 * sv[0]) ++out.rank;
  out.sigma_min_over_max = n <= sv.size() ? sv[n - 1] / sv[0] : 0.0;
  return out;
}

}  // namespace zmpctl::analyze
