// c2d and d2c: hold equivalents through one exponential (or logarithm) of an augmented matrix,
// the bilinear transformation in its balanced realization, and pole-zero matching.
#include "motobalance/lti/c2d.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <unsupported/Eigen/MatrixFunctions>

#include "motobalance/core/eig.hpp"
#include "motobalance/core/enum_names.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/core/expm.hpp"
#include "motobalance/lti/conversions.hpp"

namespace motobalance::lti {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// beta of s = beta (z - 1) / (z + 1).
double bilinear_beta(double Ts, double prewarp_rad_s) {
  if (!std::isfinite(prewarp_rad_s) || prewarp_rad_s < 0.0) {
    throw InvalidArgument(
        fmt::format("prewarp_rad_s is {}: a pre-warping frequency must be finite and >= 0 rad/s "
                    "(0 means no pre-warping)",
                    prewarp_rad_s));
  }
  if (prewarp_rad_s == 0.0) return 2.0 / Ts;
  const double half_angle = prewarp_rad_s * Ts / 2.0;
  if (!(half_angle < std::numbers::pi / 2.0)) {
    throw InvalidArgument(
        fmt::format("prewarp_rad_s is {} rad/s: it must lie below the Nyquist frequency pi / Ts = {} "
                    "rad/s",
                    prewarp_rad_s, std::numbers::pi / Ts));
  }
  return prewarp_rad_s / std::tan(half_angle);
}

void require_no_prewarp(C2dMethod method, double prewarp_rad_s, const char* what) {
  if (method != C2dMethod::kTustin && prewarp_rad_s != 0.0) {
    throw InvalidArgument(
        fmt::format("{}: prewarp_rad_s = {} is only meaningful with the Tustin method, "
                    "not with '{}'",
                    what, prewarp_rad_s, to_string(method)));
  }
}

// Solves (M) X = R with a check that M is safely invertible; `what` describes the failure.
Matrix solve_checked(const Matrix& M, const Matrix& R, const std::string& what) {
  if (M.rows() == 0) return Matrix::Zero(0, R.cols());
  const Eigen::PartialPivLU<Matrix> lu(M);
  if (!(lu.rcond() > kEps)) throw NoSolution(what);
  return lu.solve(R);
}

StateSpace c2d_zoh(const StateSpace& sys, double Ts) {
  const Eigen::Index n = sys.nx(), m = sys.nu();
  Matrix M = Matrix::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = sys.A() * Ts;
  M.topRightCorner(n, m) = sys.B() * Ts;
  const Matrix E = expm(M);
  return StateSpace(E.topLeftCorner(n, n), E.topRightCorner(n, m), sys.C(), sys.D(), Timebase(Ts));
}

StateSpace c2d_foh(const StateSpace& sys, double Ts) {
  const Eigen::Index n = sys.nx(), m = sys.nu();
  Matrix M = Matrix::Zero(n + 2 * m, n + 2 * m);
  M.block(0, 0, n, n) = sys.A() * Ts;
  M.block(0, n, n, m) = sys.B() * Ts;
  M.block(n, n + m, m, m) = Matrix::Identity(m, m);  // (I / Ts) * Ts
  const Matrix E = expm(M);
  const Matrix Phi = E.block(0, 0, n, n);
  const Matrix Gamma1 = E.block(0, n, n, m);
  const Matrix Gamma2 = E.block(0, n + m, n, m);
  const Matrix Bd = Gamma1 + (Phi - Matrix::Identity(n, n)) * Gamma2;
  const Matrix Dd = sys.D() + sys.C() * Gamma2;
  return StateSpace(Phi, Bd, sys.C(), Dd, Timebase(Ts));
}

StateSpace c2d_tustin(const StateSpace& sys, double Ts, double prewarp_rad_s) {
  const double alpha = 1.0 / bilinear_beta(Ts, prewarp_rad_s);
  const Eigen::Index n = sys.nx();
  const Matrix I = Matrix::Identity(n, n);
  const Matrix rhs = (Matrix(n, n + sys.nu()) << I + alpha * sys.A(), sys.B()).finished();
  // W [I + alpha A, B] with W = (I - alpha A)^{-1}.
  const Matrix WX = solve_checked(I - alpha * sys.A(), rhs,
                                  fmt::format("c2d (tustin): I - A / beta is singular: A has an "
                                              "eigenvalue at s = beta = {}, which maps to z = infinity",
                                              1.0 / alpha));
  const Matrix Ad = WX.leftCols(n);
  const Matrix WB = WX.rightCols(sys.nu());
  // C W = C (I - alpha A)^{-1}: solve the transposed system.
  const Matrix CW = solve_checked((I - alpha * sys.A()).transpose(), sys.C().transpose(),
                                  "c2d (tustin): I - A / beta is singular")
                        .transpose();
  const double r = std::sqrt(2.0 * alpha);
  return StateSpace(Ad, r * WB, r * CW, sys.D() + alpha * sys.C() * WB, Timebase(Ts));
}

bool near_any(const CVector& v, double s0, double tol) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (std::abs(v(i) - s0) < tol) return true;
  }
  return false;
}

Zpk c2d_matched(const Zpk& g, double Ts) {
  const CVector& zc = g.zeros();
  const CVector& pc = g.poles();
  const Eigen::Index nz = zc.size(), np = pc.size();
  const Eigen::Index at_minus_one = np > nz ? np - nz - 1 : 0;
  CVector zd(nz + at_minus_one), pd(np);
  for (Eigen::Index i = 0; i < nz; ++i) zd(i) = std::exp(zc(i) * Ts);
  for (Eigen::Index i = 0; i < at_minus_one; ++i) zd(nz + i) = Complex(-1.0, 0.0);
  for (Eigen::Index i = 0; i < np; ++i) pd(i) = std::exp(pc(i) * Ts);
  for (Eigen::Index i = 0; i < zd.size(); ++i) {
    if (!std::isfinite(zd(i).real()) || !std::isfinite(zd(i).imag())) {
      throw InvalidArgument(fmt::format("c2d (matched): zero {}{:+}i maps to a non-finite z with Ts = {}",
                                        zc(i).real(), zc(i).imag(), Ts));
    }
  }
  for (Eigen::Index i = 0; i < np; ++i) {
    if (!std::isfinite(pd(i).real()) || !std::isfinite(pd(i).imag())) {
      throw InvalidArgument(fmt::format("c2d (matched): pole {}{:+}i maps to a non-finite z with Ts = {}",
                                        pc(i).real(), pc(i).imag(), Ts));
    }
  }
  // The real matching point s0 (z0 = e^{s0 Ts}): DC unless a pole or zero sits there.
  const double tol = std::sqrt(kEps);
  double s0 = 0.0;
  while (near_any(zc, s0, tol) || near_any(pc, s0, tol)) s0 += 0.1 / Ts;
  const double z0 = std::exp(s0 * Ts);
  Complex ratio = g.gain();
  for (Eigen::Index i = 0; i < nz; ++i) ratio *= s0 - zc(i);
  for (Eigen::Index i = 0; i < np; ++i) ratio /= s0 - pc(i);
  for (Eigen::Index i = 0; i < np; ++i) ratio *= z0 - pd(i);
  for (Eigen::Index i = 0; i < zd.size(); ++i) ratio /= z0 - zd(i);
  return Zpk(zd, pd, ratio.real(), Timebase(Ts));
}

void check_c2d_inputs(const Timebase& tb, double Ts, C2dMethod method, double prewarp_rad_s) {
  require_continuous(tb, "c2d");
  check_sampling_time("c2d: Ts", Ts);
  require_no_prewarp(method, prewarp_rad_s, "c2d");
}

// True when z is zero or on the closed negative real axis (no real principal logarithm).
bool no_real_log(Complex z, double zero_tol) {
  if (std::abs(z) <= zero_tol) return true;
  return z.real() <= 0.0 && std::abs(z.imag()) <= 1e-12 * std::abs(z);
}

StateSpace d2c_zoh(const StateSpace& sys) {
  const Eigen::Index n = sys.nx(), m = sys.nu();
  const double Ts = sys.ts();
  if (n > 0) {
    const CVector z = eigenvalues(sys.A());
    const double zero_tol = 1e-14 * std::max(1.0, sys.A().cwiseAbs().colwise().sum().maxCoeff());
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      if (no_real_log(z(i), zero_tol)) {
        throw NoSolution(
            fmt::format("d2c (zoh): the discrete model has the pole z = {}{:+}i, at zero or on the "
                        "negative real axis, which is the image e^(s Ts) of no real continuous pole",
                        z(i).real(), z(i).imag()));
      }
    }
  }
  Matrix M = Matrix::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = sys.A();
  M.topRightCorner(n, m) = sys.B();
  M.bottomRightCorner(m, m).setIdentity();
  const Matrix L = Matrix(M.log()) / Ts;
  return StateSpace(L.topLeftCorner(n, n), L.topRightCorner(n, m), sys.C(), sys.D(), Timebase());
}

StateSpace d2c_tustin(const StateSpace& sys, double prewarp_rad_s) {
  const double alpha = 1.0 / bilinear_beta(sys.ts(), prewarp_rad_s);
  const Eigen::Index n = sys.nx(), m = sys.nu();
  const Matrix I = Matrix::Identity(n, n);
  const Matrix P = sys.A() + I;  // Ad + I
  const std::string why = "d2c (tustin): the discrete model has a pole at z = -1, the image of s = infinity";
  const Matrix rhs = (Matrix(n, n + m) << sys.A() - I, sys.B()).finished();
  const Matrix X = solve_checked(P, rhs, why);  // (Ad + I)^{-1} [Ad - I, Bd]
  const Matrix CP = solve_checked(P.transpose(), sys.C().transpose(), why).transpose();
  const double r = std::sqrt(2.0 / alpha);
  return StateSpace(X.leftCols(n) / alpha, r * X.rightCols(m), r * CP, sys.D() - CP * sys.B(), Timebase());
}

}  // namespace

const char* to_string(C2dMethod method) {
  static constexpr EnumNames<C2dMethod, 4> kNames{{{C2dMethod::kZoh, "zoh"},
                                                   {C2dMethod::kFoh, "foh"},
                                                   {C2dMethod::kTustin, "tustin"},
                                                   {C2dMethod::kMatched, "matched"}}};
  return name_of(kNames, method);
}

StateSpace c2d(const StateSpace& sys, double Ts, C2dMethod method, double prewarp_rad_s) {
  check_c2d_inputs(sys.timebase(), Ts, method, prewarp_rad_s);
  switch (method) {
    case C2dMethod::kZoh:
      return c2d_zoh(sys, Ts);
    case C2dMethod::kFoh:
      return c2d_foh(sys, Ts);
    case C2dMethod::kTustin:
      return c2d_tustin(sys, Ts, prewarp_rad_s);
    case C2dMethod::kMatched:
      require_siso(sys, "c2d (matched)");
      return ss(c2d_matched(zpk(sys), Ts));
  }
  throw InvalidArgument("c2d: unknown discretization method");
}

TransferFunction c2d(const TransferFunction& g, double Ts, C2dMethod method, double prewarp_rad_s) {
  check_c2d_inputs(g.timebase(), Ts, method, prewarp_rad_s);
  if (method == C2dMethod::kMatched) return tf(c2d_matched(zpk(g), Ts));
  return tf(c2d(ss(g), Ts, method, prewarp_rad_s));
}

Zpk c2d(const Zpk& g, double Ts, C2dMethod method, double prewarp_rad_s) {
  check_c2d_inputs(g.timebase(), Ts, method, prewarp_rad_s);
  if (method == C2dMethod::kMatched) return c2d_matched(g, Ts);
  return zpk(c2d(ss(g), Ts, method, prewarp_rad_s));
}

StateSpace d2c(const StateSpace& sys, C2dMethod method, double prewarp_rad_s) {
  require_discrete(sys.timebase(), "d2c");
  require_no_prewarp(method, prewarp_rad_s, "d2c");
  switch (method) {
    case C2dMethod::kZoh:
      return d2c_zoh(sys);
    case C2dMethod::kTustin:
      return d2c_tustin(sys, prewarp_rad_s);
    case C2dMethod::kFoh:
    case C2dMethod::kMatched:
      break;
  }
  throw InvalidArgument(
      fmt::format("d2c: the '{}' method is not supported (use zoh or tustin)", to_string(method)));
}

}  // namespace motobalance::lti
