// The H∞ norm by the Hamiltonian level-set iteration.
#include "motobalance/analysis/norms.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "motobalance/core/eig.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/lti/bilinear.hpp"

namespace motobalance::analysis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// σ̄(C (sI − A)⁻¹ B + D) at a complex s.
double sigma_at(const lti::StateSpace& sys, Complex s) {
  const Eigen::Index n = sys.nx();
  CMatrix G = sys.D().cast<Complex>();
  if (n > 0) {
    const CMatrix M = s * CMatrix::Identity(n, n) - sys.A().cast<Complex>();
    G += sys.C().cast<Complex>() * M.partialPivLu().solve(sys.B().cast<Complex>());
  }
  if (G.size() == 0) return 0.0;
  return Eigen::JacobiSVD<CMatrix>(G).singularValues()(0);
}

double sigma_d(const Matrix& D) {
  return D.size() == 0 ? 0.0 : Eigen::JacobiSVD<Matrix>(D).singularValues()(0);
}

// The nonnegative ω of the Hamiltonian's eigenvalues on the imaginary axis at the level γ, sorted.
// An eigenvalue counts as on the axis when its real part is below 1e-8 of its modulus (plus the
// Hamiltonian's scale): a level-set method needs the crossings, and rounding moves them off the
// axis by about eps‖H‖ / the crossing's separation.
std::vector<double> crossings(const lti::StateSpace& sys, double gamma) {
  const Matrix& A = sys.A();
  const Matrix& B = sys.B();
  const Matrix& C = sys.C();
  const Matrix& D = sys.D();
  const Eigen::Index n = A.rows();
  const Matrix R = gamma * gamma * Matrix::Identity(D.cols(), D.cols()) - D.transpose() * D;
  const Eigen::PartialPivLU<Matrix> lu(R);
  const Matrix Ah = A + B * lu.solve(D.transpose() * C);
  const Matrix G = B * lu.solve(B.transpose());
  const Matrix Q = C.transpose() * (Matrix::Identity(D.rows(), D.rows()) + D * lu.solve(D.transpose())) * C;
  Matrix H(2 * n, 2 * n);
  H << Ah, G, -Q, -Ah.transpose();
  const CVector ev = eigenvalues(H);
  const double scale = H.norm();
  std::vector<double> w;
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    const Complex l = ev(i);
    if (std::abs(l.real()) <= 1e-8 * (std::abs(l) + 1e-6 * scale) && l.imag() >= 0.0) w.push_back(l.imag());
  }
  std::sort(w.begin(), w.end());
  return w;
}

HinfNorm continuous_norm(const lti::StateSpace& sys, double tol) {
  const Eigen::Index n = sys.nx();
  HinfNorm out;
  const double dnorm = sigma_d(sys.D());
  if (n == 0) return HinfNorm{dnorm, kInf, dnorm, dnorm};
  const CVector poles = eigenvalues(sys.A());
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    if (!(poles(i).real() < 0.0)) return HinfNorm{kInf, std::abs(poles(i).imag()), kInf, kInf};
  }
  // The lower bound from the candidates of Bruinsma and Steinbuch: ω = ∞ (D), 0, and each pole's |λ|.
  out.lower = dnorm;
  out.frequency = kInf;
  const auto consider = [&](double w) {
    const double s = sigma_at(sys, Complex(0.0, w));
    if (s > out.lower) {
      out.lower = s;
      out.frequency = w;
    }
  };
  consider(0.0);
  for (Eigen::Index i = 0; i < poles.size(); ++i) consider(std::abs(poles(i)));
  if (out.lower == 0.0) return HinfNorm{0.0, 0.0, 0.0, 0.0};
  for (int it = 0; it < 200; ++it) {
    const double gamma = (1.0 + 2.0 * tol) * out.lower;
    const std::vector<double> w = crossings(sys, gamma);
    if (w.empty()) {
      out.upper = gamma;
      out.value = 0.5 * (out.lower + out.upper);
      return out;
    }
    const double before = out.lower;
    if (w.size() == 1) consider(w[0]);
    for (std::size_t k = 0; k + 1 < w.size(); ++k) consider(0.5 * (w[k] + w[k + 1]));
    for (const double x : w) consider(x);
    // No progress: the crossings are rounding's, the bound is as good as the level allows.
    if (!(out.lower > before)) {
      out.upper = gamma;
      out.value = 0.5 * (out.lower + out.upper);
      return out;
    }
  }
  throw NoSolution("hinfnorm: the level-set iteration did not converge in 200 steps");
}

void check(const lti::StateSpace& sys, double tol) {
  if (!(tol > 0.0 && tol <= 0.1)) {
    throw InvalidArgument(fmt::format("hinfnorm: tolerance {} is outside (0, 0.1]", tol));
  }
  if (!sys.A().allFinite() || !sys.B().allFinite() || !sys.C().allFinite() || !sys.D().allFinite()) {
    throw InvalidArgument("hinfnorm: the model has a non-finite entry");
  }
}

}  // namespace

double sigma_max(const lti::StateSpace& sys, double omega) {
  const Complex s = sys.is_discrete() ? std::exp(Complex(0.0, omega * sys.ts())) : Complex(0.0, omega);
  return sigma_at(sys, s);
}

HinfNorm hinfnorm(const lti::StateSpace& sys, double tolerance) {
  check(sys, tolerance);
  if (!sys.is_discrete()) return continuous_norm(sys, tolerance);
  // The discrete model: a pole on or outside the unit circle makes the norm infinite; the rest
  // through z = (1 + s)/(1 − s), whose frequency s = jΩ is θ = 2 atan Ω on the circle.
  const CVector poles = eigenvalues(sys.A());
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    if (!(std::abs(poles(i)) < 1.0))
      return HinfNorm{kInf, std::abs(std::arg(poles(i))) / sys.ts(), kInf, kInf};
  }
  HinfNorm c = continuous_norm(lti::unit_bilinear_to_continuous(sys), tolerance);
  c.frequency = 2.0 * std::atan(c.frequency) / sys.ts();
  return c;
}

}  // namespace motobalance::analysis
