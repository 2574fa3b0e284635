// impulse, step, initial and lsim: one matrix exponential per grid step size, then exact
// recursions x_{k+1} = Phi x_k + (input terms) on the grid.
#include "motobalance/sim/response.hpp"

#include <fmt/format.h>

#include <cmath>

#include "motobalance/core/check.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/core/expm.hpp"
#include "motobalance/lti/conversions.hpp"

namespace motobalance::sim {

namespace {

constexpr double kGridTolerance = 1e-9;

// Phi = e^{A h}, Gamma1 = int_0^h e^{As} ds B and, for a first-order hold,
// Gamma2 = (1/h) int_0^h e^{As} (h - s) ds B, from one exponential of an augmented matrix.
struct Propagator {
  Matrix Phi, Gamma1, Gamma2;
};

Propagator propagator(const lti::StateSpace& sys, double h, bool first_order) {
  const Eigen::Index n = sys.nx(), m = sys.nu();
  const Eigen::Index size = n + (first_order ? 2 * m : m);
  Matrix M = Matrix::Zero(size, size);
  M.block(0, 0, n, n) = sys.A() * h;
  M.block(0, n, n, m) = sys.B() * h;
  if (first_order) M.block(n, n + m, m, m).setIdentity();  // (I / h) * h
  const Matrix E = expm(M);
  Propagator p;
  p.Phi = E.block(0, 0, n, n);
  p.Gamma1 = E.block(0, n, n, m);
  if (first_order) p.Gamma2 = E.block(0, n + m, n, m);
  return p;
}

// The step of the grid: dt (default kDefaultStep) for continuous models, Ts for discrete ones.
double grid_step(const lti::StateSpace& sys, std::optional<double> dt, const char* what) {
  if (dt) check::positive(fmt::format("{}: dt", what), *dt);
  if (!sys.is_discrete()) return dt.value_or(kDefaultStep);
  if (dt && std::abs(*dt - sys.ts()) > kGridTolerance * sys.ts()) {
    throw TimebaseError(
        fmt::format("{}: dt = {} s on a discrete model with Ts = {} s; a discrete model "
                    "is simulated at its own sampling time",
                    what, *dt, sys.ts()));
  }
  return sys.ts();
}

Response make_response(Vector t, Eigen::Index channels, Eigen::Index n, Eigen::Index p) {
  Response r;
  const Eigen::Index N = t.size();
  r.t = std::move(t);
  r.y.assign(static_cast<std::size_t>(channels), Matrix::Zero(N, p));
  r.x.assign(static_cast<std::size_t>(channels), Matrix::Zero(N, n));
  return r;
}

// Free evolution x_{k+1} = F x_k from x_k0 into rows k0.. of X; Y = X C^T (+ nothing).
void propagate_free(const Matrix& F, Vector x, Eigen::Index k0, Matrix& X) {
  for (Eigen::Index k = k0; k < X.rows(); ++k) {
    X.row(k) = x.transpose();
    x = F * x;
  }
}

void check_index(const char* what, Eigen::Index i, std::size_t count, const char* kind) {
  if (i < 0 || static_cast<std::size_t>(i) >= count) {
    throw DimensionError(
        fmt::format("{}: {} index {} out of range (the response has {})", what, kind, i, count));
  }
}

}  // namespace

Vector Response::output(Eigen::Index output, Eigen::Index input) const {
  check_index("Response::output", input, y.size(), "channel");
  check_index("Response::output", output, static_cast<std::size_t>(y[static_cast<std::size_t>(input)].cols()),
              "output");
  return y[static_cast<std::size_t>(input)].col(output);
}

Vector Response::state(Eigen::Index state, Eigen::Index input) const {
  check_index("Response::state", input, x.size(), "channel");
  check_index("Response::state", state, static_cast<std::size_t>(x[static_cast<std::size_t>(input)].cols()),
              "state");
  return x[static_cast<std::size_t>(input)].col(state);
}

Vector time_grid(double t_final, double dt) {
  const Eigen::Index N = time_grid_size(t_final, dt);
  Vector t(N);
  for (Eigen::Index k = 0; k < N; ++k) t(k) = static_cast<double>(k) * dt;
  return t;
}

Eigen::Index time_grid_size(double t_final, double dt) {
  check::finite("t_final", t_final);
  if (t_final < 0.0) throw InvalidArgument(fmt::format("t_final is {}: it must be >= 0 s", t_final));
  check::positive("dt", dt);
  const double ratio = t_final / dt;
  const double nearest = std::round(ratio);
  const double steps =
      std::abs(ratio - nearest) <= kGridTolerance * std::max(1.0, ratio) ? nearest : std::floor(ratio);
  if (!(steps < 1e8)) {
    throw InvalidArgument(fmt::format("t_final / dt = {}: too many grid points", ratio));
  }
  return static_cast<Eigen::Index>(steps) + 1;
}

Response impulse(const lti::StateSpace& sys, double t_final, std::optional<double> dt) {
  const double h = grid_step(sys, dt, "impulse");
  Response r = make_response(time_grid(t_final, h), sys.nu(), sys.nx(), sys.ny());
  if (sys.is_discrete()) {
    const double Ts = sys.ts();
    for (Eigen::Index j = 0; j < sys.nu(); ++j) {
      Matrix& X = r.x[static_cast<std::size_t>(j)];
      propagate_free(sys.A(), sys.B().col(j) / Ts, 1, X);  // x[0] = 0, x[1] = B_j / Ts
      Matrix& Y = r.y[static_cast<std::size_t>(j)];
      Y = X * sys.C().transpose();
      Y.row(0) = sys.D().col(j).transpose() / Ts;
    }
    return r;
  }
  const Matrix Phi = propagator(sys, h, false).Phi;
  for (Eigen::Index j = 0; j < sys.nu(); ++j) {
    Matrix& X = r.x[static_cast<std::size_t>(j)];
    propagate_free(Phi, sys.B().col(j), 0, X);  // x(0+) = B_j
    r.y[static_cast<std::size_t>(j)] = X * sys.C().transpose();
  }
  return r;
}

Response step(const lti::StateSpace& sys, double t_final, std::optional<double> dt) {
  const double h = grid_step(sys, dt, "step");
  Response r = make_response(time_grid(t_final, h), sys.nu(), sys.nx(), sys.ny());
  Matrix F = sys.A(), G = sys.B();
  if (!sys.is_discrete()) {
    Propagator p = propagator(sys, h, false);
    F = std::move(p.Phi);
    G = std::move(p.Gamma1);
  }
  for (Eigen::Index j = 0; j < sys.nu(); ++j) {
    Matrix& X = r.x[static_cast<std::size_t>(j)];
    Vector x = Vector::Zero(sys.nx());
    for (Eigen::Index k = 0; k < X.rows(); ++k) {
      X.row(k) = x.transpose();
      x = F * x + G.col(j);
    }
    r.y[static_cast<std::size_t>(j)] =
        X * sys.C().transpose() + Vector::Ones(X.rows()) * sys.D().col(j).transpose();
  }
  return r;
}

Response initial(const lti::StateSpace& sys, const VectorRef& x0, double t_final, std::optional<double> dt) {
  check::size("initial: x0", x0, sys.nx(), 1);
  check::finite("initial: x0", x0);
  const double h = grid_step(sys, dt, "initial");
  Response r = make_response(time_grid(t_final, h), 1, sys.nx(), sys.ny());
  const Matrix F = sys.is_discrete() ? sys.A() : propagator(sys, h, false).Phi;
  propagate_free(F, x0, 0, r.x[0]);
  r.y[0] = r.x[0] * sys.C().transpose();
  return r;
}

Response lsim(const lti::StateSpace& sys, const MatrixRef& u, const VectorRef& t, const VectorRef& x0,
              InputHold hold) {
  const Eigen::Index N = t.size(), n = sys.nx();
  if (N == 0) throw InvalidArgument("lsim: the time grid t is empty");
  check::finite("lsim: t", t);
  check::size("lsim: u", u, N, sys.nu());
  check::finite("lsim: u", u);
  check::size("lsim: x0", x0, n, 1);
  check::finite("lsim: x0", x0);
  double h = 0.0;
  if (N > 1) {
    h = (t(N - 1) - t(0)) / static_cast<double>(N - 1);
    if (!(h > 0.0)) throw InvalidArgument("lsim: the time grid t must be increasing");
    for (Eigen::Index k = 0; k + 1 < N; ++k) {
      if (std::abs(t(k + 1) - t(k) - h) > kGridTolerance * h) {
        throw InvalidArgument(
            fmt::format("lsim: the time grid t is not uniform: t[{}] - t[{}] = {}, mean step {}", k + 1, k,
                        t(k + 1) - t(k), h));
      }
    }
    if (sys.is_discrete() && std::abs(h - sys.ts()) > kGridTolerance * sys.ts()) {
      throw TimebaseError(
          fmt::format("lsim: the grid step {} s differs from the discrete model's Ts = {} s", h, sys.ts()));
    }
  }
  Response r = make_response(t, 1, n, sys.ny());
  Matrix& X = r.x[0];
  Vector x = x0;
  if (sys.is_discrete() || N == 1) {
    for (Eigen::Index k = 0; k < N; ++k) {
      X.row(k) = x.transpose();
      x = sys.A() * x + sys.B() * u.row(k).transpose();
    }
  } else {
    const bool foh = hold == InputHold::kFoh;
    const Propagator p = propagator(sys, h, foh);
    for (Eigen::Index k = 0; k < N; ++k) {
      X.row(k) = x.transpose();
      if (k + 1 == N) break;
      x = p.Phi * x + p.Gamma1 * u.row(k).transpose();
      if (foh) x += p.Gamma2 * (u.row(k + 1) - u.row(k)).transpose();
    }
  }
  r.y[0] = X * sys.C().transpose() + u * sys.D().transpose();
  return r;
}

Response lsim(const lti::StateSpace& sys, const MatrixRef& u, const VectorRef& t, InputHold hold) {
  return lsim(sys, u, t, Vector::Zero(sys.nx()), hold);
}

Response impulse(const lti::TransferFunction& g, double t_final, std::optional<double> dt) {
  return impulse(lti::ss(g), t_final, dt);
}

Response step(const lti::TransferFunction& g, double t_final, std::optional<double> dt) {
  return step(lti::ss(g), t_final, dt);
}

}  // namespace motobalance::sim
