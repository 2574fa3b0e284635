// Sampled-data loops built in closed form from the ZOH plant and the discrete controller, and the
// Ts_max scan.
#include "motobalance/sim/sampled_data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/core/check.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/lti/interconnect.hpp"

namespace motobalance::sim {

namespace {

constexpr double kTsMatchTolerance = 1e-12;

SampledLoop finish(lti::StateSpace closed_loop, lti::StateSpace plant, Eigen::Index nc, Eigen::Index nd) {
  const Eigen::Index n = plant.nx();
  CVector poles = analysis::pole(closed_loop);
  const double rho = analysis::stability_abscissa(poles, closed_loop.timebase());
  const analysis::Stability verdict = analysis::classify(poles, closed_loop.timebase());
  return SampledLoop{std::move(closed_loop), std::move(plant), n, nc, nd, std::move(poles), rho, verdict};
}

}  // namespace

lti::StateSpace zoh_model(const lti::StateSpace& plant, double Ts) {
  lti::check_sampling_time("Ts", Ts);
  if (!plant.is_discrete()) return lti::c2d(plant, Ts, lti::C2dMethod::kZoh);
  if (std::abs(plant.ts() - Ts) > kTsMatchTolerance * Ts) {
    throw TimebaseError(fmt::format(
        "zoh_model: the plant is discrete with Ts = {} s but the loop runs at Ts = {} s; give the "
        "continuous plant or its model at the loop's sampling time",
        plant.ts(), Ts));
  }
  return plant;
}

SampledLoop sampled_loop(const lti::StateSpace& plant, const lti::StateSpace& controller,
                         ComputationDelay delay) {
  if (!controller.is_discrete()) {
    throw TimebaseError(
        "sampled_loop: the controller is continuous; a sampled-data loop needs a discrete controller "
        "(discretize it with lti::c2d or use emulated_controller)");
  }
  const double Ts = controller.ts();
  const lti::StateSpace Pd = zoh_model(plant, Ts);
  const Eigen::Index n = Pd.nx(), m = Pd.nu(), p = Pd.ny();
  const Eigen::Index nc = controller.nx();
  if (controller.nu() != p || controller.ny() != m) {
    throw DimensionError(fmt::format(
        "sampled_loop: the controller has {} inputs and {} outputs; the plant has {} outputs and {} inputs, "
        "so the controller must have {} inputs and {} outputs",
        controller.nu(), controller.ny(), p, m, p, m));
  }
  // The controller, followed by the delay block w[k+1] = v[k] when the command is applied one
  // sample late, closed around the plant by lti::feedback: states [x; x_c; w], input r, output y.
  lti::StateSpace H = controller;
  const Eigen::Index nd = delay == ComputationDelay::kOneSample ? m : 0;
  if (nd > 0) {
    const lti::StateSpace hold(Matrix::Zero(m, m), Matrix::Identity(m, m), Matrix::Identity(m, m),
                               Matrix::Zero(m, m), Pd.timebase());
    H = lti::series(H, hold);
  }
  lti::StateSpace loop = [&] {
    try {
      return lti::feedback(Pd, H);
    } catch (const NoSolution&) {
      throw NoSolution(
          "sampled_loop: I + Dc D is singular, the loop u = r - Dc (C x + D u) - Cc x_c has no solution");
    }
  }();
  // The applied command as a second output: u = r - v, v = C_H z_H + D_H y.
  const Eigen::Index N = loop.nx();
  Matrix Uz = -H.D() * loop.C(), Ur = Matrix::Identity(m, m) - H.D() * loop.D();
  Uz.rightCols(N - n) -= H.C();
  Matrix C(p + m, N), D(p + m, m);
  C << loop.C(), Uz;
  D << loop.D(), Ur;
  return finish(lti::StateSpace(loop.A(), loop.B(), C, D, Pd.timebase()), Pd, nc, nd);
}

SampledLoop sampled_loop(const lti::StateSpace& plant, const design::DigitalController& c) {
  if (std::holds_alternative<design::DelayAwareStateFeedbackLaw>(c.form) &&
      c.delay != ComputationDelay::kOneSample) {
    throw InvalidArgument(fmt::format(
        "sampled_loop: {} is designed for one sample of computation delay and runs only with it", c.method));
  }
  if (!c.full_state()) return sampled_loop(plant, c.law, c.delay);
  const Eigen::Index n = plant.nx(), m = plant.nu();
  const lti::StateSpace full(plant.A(), plant.B(), Matrix::Identity(n, n), Matrix::Zero(n, m),
                             plant.timebase());
  return sampled_loop(full, c.law, c.delay);
}

lti::StateSpace plant_input_loop(const lti::StateSpace& plant, const design::DigitalController& c) {
  lti::require_siso(plant, "plant_input_loop");
  const lti::StateSpace Pd = zoh_model(plant, c.Ts());
  const Eigen::Index n = Pd.nx();
  const lti::StateSpace measured = c.full_state() ? lti::StateSpace(Pd.A(), Pd.B(), Matrix::Identity(n, n),
                                                                    Matrix::Zero(n, 1), Pd.timebase())
                                                  : Pd;
  lti::StateSpace L = lti::series(measured, c.law);
  if (c.delay == ComputationDelay::kOneSample) {
    const lti::StateSpace hold(Matrix::Zero(1, 1), Matrix::Identity(1, 1), Matrix::Identity(1, 1),
                               Matrix::Zero(1, 1), Pd.timebase());
    L = lti::series(L, hold);
  }
  return L;
}

SampledMargins sampled_margins(const lti::StateSpace& plant, const design::DigitalController& c) {
  SampledMargins r;
  r.margins = analysis::margin(plant_input_loop(plant, c));
  double lower = 0.0;
  for (const analysis::GainMargin& g : r.margins.gain_margins) {
    if (g.gain < 1.0) lower = std::max(lower, g.gain);
    if (g.gain > 1.0 && (!r.gain_upper || g.gain < *r.gain_upper)) r.gain_upper = g.gain;
  }
  r.gain_lower = lower;
  if (r.margins.phase_margin) {
    r.phase_margin_deg = r.margins.phase_margin->phase_deg;
    r.crossover = r.margins.phase_margin->frequency;
  }
  for (const analysis::PhaseMargin& p : r.margins.phase_margins) {
    if (p.phase_deg <= 0.0 || p.frequency <= 0.0) continue;
    const double d = p.phase_deg * std::acos(-1.0) / 180.0 / p.frequency;
    if (!r.delay_margin || d < *r.delay_margin) r.delay_margin = d;
  }
  return r;
}

SampledLoop sampled_state_feedback(const lti::StateSpace& plant, const MatrixRef& K, double Ts,
                                   ComputationDelay delay) {
  check::size("K", K, plant.nu(), plant.nx());
  return sampled_loop(plant, design::realize_state_feedback(K, Ts, "state_feedback_zoh", delay));
}

SampledLoop sampled_delay_aware_state_feedback(const lti::StateSpace& plant, const MatrixRef& K, double Ts) {
  check::size("K", K, plant.nu(), plant.nx() + plant.nu());
  return sampled_loop(plant, design::realize_delay_aware_state_feedback(K, plant.nx(), Ts));
}

SampledLoop sampled_compensator(const lti::StateSpace& plant, const MatrixRef& K, const MatrixRef& L,
                                double Ts, design::EstimatorForm form, ComputationDelay delay) {
  const lti::StateSpace Pd = zoh_model(plant, Ts);
  return sampled_loop(Pd, design::realize_observer_compensator(Pd, K, L, "compensator", form, delay));
}

SampledLoop sampled_pid(const lti::StateSpace& plant, const design::Pid& pid, double Ts,
                        const design::DiscretePidOptions& options, ComputationDelay delay) {
  lti::require_siso(plant, "sampled_pid");
  return sampled_loop(plant, design::realize_pid(pid, Ts, options, delay));
}

SampledLoop emulated_controller(const lti::StateSpace& plant, const lti::StateSpace& controller, double Ts,
                                lti::C2dMethod method, ComputationDelay delay) {
  return sampled_loop(plant, design::realize_emulation(controller, Ts, method, "emulated", delay));
}

SampledLoop emulated_compensator(const lti::StateSpace& plant, const MatrixRef& K, const MatrixRef& L,
                                 double Ts, lti::C2dMethod method, ComputationDelay delay) {
  return sampled_loop(plant, design::realize_emulated_compensator(plant, K, L, Ts, method, delay));
}

// ---------------------------------------------------------------------------------------------
// Ts_max

namespace {

void check_options(const TsMaxOptions& o) {
  check::positive("TsMaxOptions::ts_lo", o.ts_lo);
  check::positive("TsMaxOptions::ts_hi", o.ts_hi);
  if (!(o.ts_hi > o.ts_lo)) {
    throw InvalidArgument(
        fmt::format("ts_max: TsMaxOptions::ts_hi = {} must exceed ts_lo = {}", o.ts_hi, o.ts_lo));
  }
  if (o.grid_points < 2) {
    throw InvalidArgument(fmt::format("ts_max: TsMaxOptions::grid_points = {} must be >= 2", o.grid_points));
  }
  if (o.coarse_stride < 1) {
    throw InvalidArgument(
        fmt::format("ts_max: TsMaxOptions::coarse_stride = {} must be >= 1", o.coarse_stride));
  }
  if (!(o.rel_tol > 0.0 && o.rel_tol < 1.0)) {
    throw InvalidArgument(fmt::format("ts_max: TsMaxOptions::rel_tol = {} must lie in (0, 1)", o.rel_tol));
  }
  if (!(std::isfinite(o.stability_tol) && o.stability_tol >= 0.0 && o.stability_tol < 1.0)) {
    throw InvalidArgument(
        fmt::format("ts_max: TsMaxOptions::stability_tol = {} must lie in [0, 1)", o.stability_tol));
  }
}

// The spectral radius at Ts; +inf (a loop that cannot be built there) counts as not stable.
double checked_radius(const std::function<double(double)>& f, double Ts) {
  const double rho = f(Ts);
  if (std::isnan(rho) || rho < 0.0 || rho == -std::numeric_limits<double>::infinity()) {
    throw InvalidArgument(fmt::format(
        "ts_max: the spectral radius at Ts = {} s is {}, not a value >= 0 (or +inf for not stable)", Ts,
        rho));
  }
  return rho;
}

// The criterion of the search: g(Ts) < 0 iff the loop is stable at Ts. With `graded`, g is
// rho(Ts) - (1 - stability_tol), whose size the final bracket's refinement uses (+inf: not stable
// and nothing to interpolate); without it, g is -1 or +1 and the refinement bisects.
struct Criterion {
  std::function<double(double)> g;
  bool graded = false;
};

// The first grid point that is not stable, coarse points first (TsMaxOptions::coarse_stride),
// then the points after the last stable coarse point; the bracket [stable, not stable] around it
// is then narrowed until hi - lo <= rel_tol * lo, in x = ln Ts: by the Illinois variant of regula
// falsi when g is graded and finite at both ends, by bisection otherwise and whenever two
// interpolation steps have not halved the bracket.
TsMaxResult search(const Criterion& c, const TsMaxOptions& o) {
  check_options(o);
  TsMaxResult r;
  const Vector grid = log_grid(o.ts_lo, o.ts_hi, o.grid_points);
  const Eigen::Index last = grid.size() - 1, stride = o.coarse_stride;
  Vector g = Vector::Constant(grid.size(), std::nan(""));
  const auto stable_at = [&](Eigen::Index k) {
    ++r.evaluations;
    g(k) = c.g(grid(k));
    return g(k) < 0.0;
  };
  if (!stable_at(0)) return r;  // not stable at ts_lo: no stable range
  Eigen::Index good = 0, bad = -1;
  for (Eigen::Index k = std::min(stride, last);; k = std::min(k + stride, last)) {
    if (!stable_at(k)) {
      bad = k;
      break;
    }
    good = k;
    if (k == last) break;
  }
  if (bad < 0) {
    r.ts_max = o.ts_hi;
    return r;
  }
  Eigen::Index k = good + 1;
  while (k < bad && stable_at(k)) ++k;  // the first failure after `good` (at `bad` at the latest)
  double xl = std::log(grid(k - 1)), xh = std::log(grid(k)), gl = g(k - 1), gh = g(k);
  const double x_tol = std::log1p(o.rel_tol);
  double checked_width = xh - xl;
  int slow_steps = 0;  // interpolation steps since the bracket last halved
  int kept = 0;        // -1: the low end was kept last step, +1: the high end
  while (std::expm1(xh - xl) > o.rel_tol) {
    const double w = xh - xl;
    double x = 0.5 * (xl + xh);
    if (c.graded && std::isfinite(gh) && slow_steps < 2) {
      x = xl + w * (-gl) / (gh - gl);
      // Not closer to an end than half the tolerance, so that the next step can close the bracket.
      const double margin = std::min(0.5 * x_tol, 0.25 * w);
      x = std::clamp(x, xl + margin, xh - margin);
    }
    ++r.evaluations;
    const double gx = c.g(std::exp(x));
    if (gx < 0.0) {
      xl = x;
      gl = gx;
      if (kept == 1) gh *= 0.5;  // Illinois: the high end kept twice
      kept = 1;
    } else {
      xh = x;
      gh = gx;
      if (kept == -1) gl *= 0.5;
      kept = -1;
    }
    if (xh - xl <= 0.5 * checked_width) {
      checked_width = xh - xl;
      slow_steps = 0;
    } else {
      ++slow_steps;
    }
  }
  r.ts_max = std::exp(xl);
  r.first_unstable = std::exp(xh);
  return r;
}

}  // namespace

TsMaxResult ts_max(const std::function<double(double)>& spectral_radius, const TsMaxOptions& options) {
  if (!spectral_radius) throw InvalidArgument("ts_max: the spectral-radius function is empty");
  const double limit = 1.0 - options.stability_tol;
  return search({[&](double Ts) { return checked_radius(spectral_radius, Ts) - limit; }, true}, options);
}

TsMaxResult ts_max(const std::function<analysis::Stability(double)>& verdict, const TsMaxOptions& options) {
  if (!verdict) throw InvalidArgument("ts_max: the verdict function is empty");
  return search({[&](double Ts) { return verdict(Ts) == analysis::Stability::kStable ? -1.0 : 1.0; }, false},
                options);
}

SpectralRadiusCurve spectral_radius_curve(const std::function<double(double)>& spectral_radius,
                                          const VectorRef& Ts_grid) {
  if (!spectral_radius) throw InvalidArgument("spectral_radius_curve: the function is empty");
  SpectralRadiusCurve c{Ts_grid, Vector(Ts_grid.size())};
  for (Eigen::Index k = 0; k < Ts_grid.size(); ++k) {
    lti::check_sampling_time(fmt::format("spectral_radius_curve: Ts_grid[{}]", k), Ts_grid(k));
    const double rho = spectral_radius(Ts_grid(k));
    if (!std::isfinite(rho) || rho < 0.0) {
      throw InvalidArgument(fmt::format(
          "spectral_radius_curve: the spectral radius at Ts = {} s is {}, not a finite value >= 0",
          Ts_grid(k), rho));
    }
    c.spectral_radius(k) = rho;
  }
  return c;
}

}  // namespace motobalance::sim
