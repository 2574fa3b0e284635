// Robots advanced together: RobotPlant's RK4 step written over arrays (one lane per robot) so the
// compiler vectorizes it, and the ideal profile's sampled-data loop with state feedback, the
// arithmetic of RobotSimulator kept operation for operation (so the runs agree to rounding).
#include "motobalance/robot/robot_batch.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "motobalance/core/error.hpp"

namespace motobalance::robot {
namespace {

constexpr int kW = RobotBatch::kWidth;

// The RK4 stages of every lane, in the order of RobotPlant::rk4_step (derivative, axpy, the
// weighted sum), with batch_sin for std::sin. One loop per stage over the lanes: a lane's four
// stages are a chain of dependent sines, so running a stage for every lane before the next one
// lets the processor overlap the lanes (a loop of whole steps per lane waits on that chain). The
// first stage's state is the state itself (not copied).
struct Stage {
  alignas(64) double th[kW], thd[kW], om[kW];  // the stage's state (stages 2 to 4)
  alignas(64) double k_thd[kW], k_om[kW];      // θ̈ and ω̇ there (θ' and φ' are thd and om)
};

struct Stages {
  Stage s1, s2, s3, s4;
};

struct Increments {
  alignas(64) double theta[kW], theta_dot[kW], omega[kW], phi[kW];
};

struct Coefs {
  const double *km, *ke, *gbj, *invj, *inviw;
};

// A closed-loop run's lanes. alive is 1 until the robot falls, then 0 (it multiplies the
// increments, so a fallen robot stays where it fell and its statistics stop); the rest mirrors
// RobotSimulator's members.
struct Work {
  RobotBatch::Lanes x;
  alignas(64) double alive[kW], u[kW], saturated[kW];
  alignas(64) double max_theta[kW], max_omega[kW], peak_u[kW], u2[kW], saturated_time[kW], fell_at[kW];
  alignas(64) double window_theta[kW], window_rate[kW];  // the settle window's amplitude
};

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define MOTOBALANCE_BATCH_X86 1
#else
#define MOTOBALANCE_BATCH_X86 0
#endif

// The kernels below are compiled once per instruction set (the x86-64 baseline, AVX2, AVX-512)
// from the same always-inlined bodies, with the same IEEE operations in the same order: the file is
// compiled with -ffp-contract=off, so no fused multiply-add changes a rounding and every kernel
// gives the same bits (a test runs each one the processor has).
#define MOTOBALANCE_INLINE inline __attribute__((always_inline))

// θ̈ and ω̇ of every lane at (th, om) under V. With Unreduced, the sine without its reduction
// by π, which is the same sine bit for bit when every |th| < kBatchSinUnreduced (the caller
// checks): it saves 16 of the 38 operations of batch_sin, about a quarter of a step's.
template <bool Unreduced>
MOTOBALANCE_INLINE void derivative(const Coefs& c, const double* V, const double* th, const double* om,
                                   Stage& s) {
  for (int j = 0; j < kW; ++j) {
    const double T = c.km[j] * (V[j] - c.ke[j] * om[j]);
    const double sine = Unreduced ? batch_sin_reduced(th[j]) : batch_sin(th[j]);
    const double thdd = c.gbj[j] * sine - T * c.invj[j];
    s.k_thd[j] = thdd;
    s.k_om[j] = T * c.inviw[j] - thdd;
  }
}

MOTOBALANCE_INLINE void derivative(const Coefs& c, const double* V, const double* th, const double* om,
                                   bool unreduced, Stage& s) {
  if (unreduced) {
    derivative<true>(c, V, th, om, s);
  } else {
    derivative<false>(c, V, th, om, s);
  }
}

// Nonzero when a lane's |θ| is not below kBatchSinUnreduced (or is NaN): an or of 64-bit masks.
MOTOBALANCE_INLINE std::uint64_t beyond(double th) { return std::abs(th) < kBatchSinUnreduced ? 0 : ~0ULL; }

MOTOBALANCE_INLINE std::uint64_t beyond_unreduced(const double* th) {
  std::uint64_t any = 0;
  for (int j = 0; j < kW; ++j) any |= beyond(th[j]);
  return any;
}

// s = x + a k(prev), the next stage's state; with Check, returns beyond_unreduced(s.th).
template <bool Check>
MOTOBALANCE_INLINE std::uint64_t axpy(const RobotBatch::Lanes& x, double a, const double* prev_thd,
                                      const Stage& prev, Stage& s) {
  std::uint64_t any = 0;
  for (int j = 0; j < kW; ++j) {
    const double th = x.theta[j] + a * prev_thd[j];
    s.th[j] = th;
    s.thd[j] = x.theta_dot[j] + a * prev.k_thd[j];
    s.om[j] = x.omega[j] + a * prev.k_om[j];
    if constexpr (Check) any |= beyond(th);
  }
  return Check ? any : ~0ULL;
}

// The four stages of one RK4 step of length h from x. With Check, a stage whose lanes are all
// below kBatchSinUnreduced takes the unreduced sine (the same bits, fewer operations); the check
// is left out of the baseline kernel, where GCC does not vectorize its reduction (a scalar check
// would cost more than it saves).
template <bool Check>
MOTOBALANCE_INLINE void stages(const Coefs& c, const RobotBatch::Lanes& x, const double* V, double h,
                               Stages& st) {
  const double a = 0.5 * h;
  derivative(c, V, x.theta, x.omega, Check && beyond_unreduced(x.theta) == 0, st.s1);
  std::uint64_t any = axpy<Check>(x, a, x.theta_dot, st.s1, st.s2);
  derivative(c, V, st.s2.th, st.s2.om, any == 0, st.s2);
  any = axpy<Check>(x, a, st.s2.thd, st.s2, st.s3);
  derivative(c, V, st.s3.th, st.s3.om, any == 0, st.s3);
  any = axpy<Check>(x, h, st.s3.thd, st.s3, st.s4);
  derivative(c, V, st.s4.th, st.s4.om, any == 0, st.s4);
}

// The weighted sums of lane j, w = h / 6.
#define MOTOBALANCE_RK4_SUMS(x, st, w, j)                                                                \
  const double d_theta =                                                                                 \
      (w) * ((x).theta_dot[(j)] + 2.0 * ((st).s2.thd[(j)] + (st).s3.thd[(j)]) + (st).s4.thd[(j)]);       \
  const double d_theta_dot =                                                                             \
      (w) * ((st).s1.k_thd[(j)] + 2.0 * ((st).s2.k_thd[(j)] + (st).s3.k_thd[(j)]) + (st).s4.k_thd[(j)]); \
  const double d_omega =                                                                                 \
      (w) * ((st).s1.k_om[(j)] + 2.0 * ((st).s2.k_om[(j)] + (st).s3.k_om[(j)]) + (st).s4.k_om[(j)]);     \
  const double d_phi = (w) * ((x).omega[(j)] + 2.0 * ((st).s2.om[(j)] + (st).s3.om[(j)]) + (st).s4.om[(j)])

template <bool Check>
MOTOBALANCE_INLINE void increments_body(const Coefs& c, const RobotBatch::Lanes& x, const double* V, double h,
                                        Increments& d) {
  Stages st;
  stages<Check>(c, x, V, h, st);
  const double w = h / 6.0;
  for (int j = 0; j < kW; ++j) {
    MOTOBALANCE_RK4_SUMS(x, st, w, j);
    d.theta[j] = d_theta;
    d.theta_dot[j] = d_theta_dot;
    d.omega[j] = d_omega;
    d.phi[j] = d_phi;
  }
}

// n RK4 steps of length h from time t of every lane of a closed-loop run at the held voltages
// w.u, with RobotSimulator::step_to's statistics and fall detection: RobotSimulator::integrate
// over one sample without breakpoints; `window`: the sample is in the settle window, so the ends of
// its steps count in the window's amplitude. The whole sample is one kernel call so that the update of
// the state and of the statistics runs in the kernel's vectors too (left at the baseline, outside
// the kernel, it took a fifth of the run's time next to the AVX-512 stages).
template <bool Check>
MOTOBALANCE_INLINE void advance_body(const Coefs& c, Work& w, long n, double h, double t, double fall,
                                     bool window) {
  Stages st;
  alignas(64) double before[kW];  // |θ| before the current RK4 step
  const double sixth = h / 6.0;
  for (long i = 0; i < n; ++i) {
    stages<Check>(c, w.x, w.u, h, st);
    int falls = 0;
    for (int j = 0; j < kW; ++j) {
      MOTOBALANCE_RK4_SUMS(w.x, st, sixth, j);
      const double live = w.alive[j];
      const double th = w.x.theta[j];
      const double th_new = th + live * d_theta;
      w.x.theta[j] = th_new;
      w.x.theta_dot[j] += live * d_theta_dot;
      w.x.omega[j] += live * d_omega;
      w.x.phi[j] += live * d_phi;
      // Branch-free so that the loop vectorizes; a lane that falls within this step counts only
      // from the loop below (its `used` is a fraction of h; here it adds 0, which leaves the sums
      // as they were).
      const double a = std::abs(th_new);
      const bool fell = (live != 0.0) & (a >= fall);
      falls += fell ? 1 : 0;
      before[j] = std::abs(th);
      const double used = fell ? 0.0 : live * h;
      w.max_theta[j] = std::max(w.max_theta[j], std::min(a, fall));
      w.max_omega[j] = std::max(w.max_omega[j], std::abs(w.x.omega[j]));
      w.u2[j] += w.u[j] * w.u[j] * used;
      w.saturated_time[j] += w.saturated[j] * used;
      // As RobotSimulator::step_to, the step in which a lane falls counts (live is still 1 there);
      // a fallen lane (live 0) adds 0, which leaves the maxima (>= 0) as its last step left them.
      if (window) {
        w.window_theta[j] = std::max(w.window_theta[j], live * std::min(a, fall));
        w.window_rate[j] = std::max(w.window_rate[j], live * std::abs(w.x.theta_dot[j]));
      }
    }
    // The fall, interpolated within the step (std::clamp's value by min/max), in the lanes that
    // fell: rare, so the division is not paid in every lane of every step.
    for (int j = 0; falls > 0 && j < kW; ++j) {
      const double a = std::abs(w.x.theta[j]);
      if (!(w.alive[j] != 0.0 && a >= fall)) continue;
      const double fraction = std::min(std::max((fall - before[j]) / (a - before[j]), 0.0), 1.0);
      const double used = h * fraction;
      w.fell_at[j] = t + used;
      w.alive[j] = 0.0;
      w.u2[j] += w.u[j] * w.u[j] * used;
      w.saturated_time[j] += w.saturated[j] * used;
      --falls;
    }
    t += h;
  }
}

// `attributes` is a list of function attributes (target(...)), not an expression: it cannot be
// parenthesized.
// NOLINTBEGIN(bugprone-macro-parentheses)
#define MOTOBALANCE_KERNELS(suffix, attributes, check)                                                       \
  attributes void increments_##suffix(const Coefs& c, const RobotBatch::Lanes& x, const double* V, double h, \
                                      Increments& d) {                                                       \
    increments_body<check>(c, x, V, h, d);                                                                   \
  }                                                                                                          \
  attributes void advance_##suffix(const Coefs& c, Work& w, long n, double h, double t, double fall,         \
                                   bool window) {                                                            \
    advance_body<check>(c, w, n, h, t, fall, window);                                                        \
  }
// NOLINTEND(bugprone-macro-parentheses)

MOTOBALANCE_KERNELS(baseline, , false)
#if MOTOBALANCE_BATCH_X86
MOTOBALANCE_KERNELS(avx2, __attribute__((target("avx2"))), true)
MOTOBALANCE_KERNELS(avx512, __attribute__((target("avx512f"))), true)
#endif

struct Kernels {
  void (*increments)(const Coefs&, const RobotBatch::Lanes&, const double*, double, Increments&);
  void (*advance)(const Coefs&, Work&, long, double, double, double, bool);
};

Kernels kernels(RobotBatch::Kernel k) {
  switch (k) {
#if MOTOBALANCE_BATCH_X86
    case RobotBatch::Kernel::kAvx512:
      return {increments_avx512, advance_avx512};
    case RobotBatch::Kernel::kAvx2:
      return {increments_avx2, advance_avx2};
#endif
    default:
      return {increments_baseline, advance_baseline};
  }
}

}  // namespace

bool RobotBatch::has_kernel(Kernel k) {
#if MOTOBALANCE_BATCH_X86
  __builtin_cpu_init();  // idempotent; needed when called from a static initializer
#endif
  switch (k) {
    case Kernel::kBaseline:
      return true;
#if MOTOBALANCE_BATCH_X86
    // libgcc's processor model also checks that the operating system saves the vector registers.
    case Kernel::kAvx2:
      return __builtin_cpu_supports("avx2");
    case Kernel::kAvx512:
      return __builtin_cpu_supports("avx512f");
#endif
    default:
      return false;
  }
}

RobotBatch::Kernel RobotBatch::best_kernel() {
  static const Kernel best = has_kernel(Kernel::kAvx512) ? Kernel::kAvx512
                             : has_kernel(Kernel::kAvx2) ? Kernel::kAvx2
                                                         : Kernel::kBaseline;
  return best;
}

const char* RobotBatch::kernel_name(Kernel k) {
  switch (k) {
    case Kernel::kAvx2:
      return "avx2";
    case Kernel::kAvx512:
      return "avx512";
    default:
      return "baseline";
  }
}

void RobotBatch::use_kernel(Kernel k) {
  if (!has_kernel(k)) {
    throw InvalidArgument(
        fmt::format("robot batch: the {} kernel is not in this build or this processor", kernel_name(k)));
  }
  kernel_ = k;
}

bool RobotBatch::supports(const RobotProfile& p) {
  return p.exact_state && p.computation_delay == 0 && p.computation_jitter == 0 && !p.quantize_duty &&
         p.motor_connected && !p.clamped_frame && p.viscous_friction == 0 && p.coulomb_friction == 0 &&
         !p.power_chain;
}

RobotBatch::RobotBatch(const RobotProfile& profile, double horizon, const RobotRunOptions& options)
    : p_(profile), o_(options) {
  validate(p_);
  if (!supports(p_)) {
    throw InvalidArgument(
        fmt::format("robot batch: profile '{}' has sensors, delay, duty quantization, friction or a power "
                    "chain: run it robot "
                    "by robot",
                    p_.name));
  }
  if (!std::isfinite(horizon) || !(horizon > 0))
    throw InvalidArgument(fmt::format("robot run: horizon is {}: it must be finite and positive", horizon));
  validate(o_);
  if (o_.stop_unbalanced || o_.stop_off_upright) {
    throw InvalidArgument(
        "robot batch: RobotRunOptions::stop_unbalanced is simulate_robot's: the batch runs every robot to "
        "its horizon or fall");
  }
  if (o_.push_time >= 0) throw InvalidArgument("robot batch: a push is not supported: run it robot by robot");
  samples_ = std::max(1L, std::lround(horizon / p_.ts));
  v_limit_ = p_.v_limit();
}

void RobotBatch::add(const plant::Motorcycle& m, const Eigen::Vector3d& x0) {
  if (size_ >= kWidth) throw InvalidArgument(fmt::format("robot batch: it holds at most {} robots", kWidth));
  if (!x0.allFinite()) throw InvalidArgument("robot run: the initial state must be finite");
  if (!(std::abs(x0(0)) < o_.fall_angle)) {
    throw InvalidArgument(fmt::format("robot run: the initial lean {} rad is not below the fall angle {} rad",
                                      x0(0), o_.fall_angle));
  }
  // The coefficients exactly as RobotPlant computes them.
  const plant::RobotParameters& p = m.parameters();
  const double J = m.A1() - p.I_w_C;
  const int j = size_++;
  const int last = size_ == 1 ? kWidth : j + 1;  // the first robot also fills the unused lanes
  for (int i = j; i < last; ++i) {
    c_.km[i] = p.K_t / p.R_m;
    c_.ke[i] = p.K_e;
    c_.gb_over_j[i] = p.g * m.B1() / J;
    c_.inv_j[i] = 1.0 / J;
    c_.inv_iw[i] = 1.0 / p.I_w_C;
  }
  x0_.theta[j] = x0(0);
  x0_.theta_dot[j] = x0(1);
  x0_.omega[j] = x0(2);
  x0_.phi[j] = 0.0;
}

void RobotBatch::rk4_step(Lanes& x, const double* V, double h) const {
  Increments d;
  kernels(kernel_).increments(Coefs{c_.km, c_.ke, c_.gb_over_j, c_.inv_j, c_.inv_iw}, x, V, h, d);
  for (int j = 0; j < kW; ++j) {
    x.theta[j] += d.theta[j];
    x.theta_dot[j] += d.theta_dot[j];
    x.omega[j] += d.omega[j];
    x.phi[j] += d.phi[j];
  }
}

std::vector<RobotSummary> RobotBatch::run(const embedded::StateFeedback<float, 3>& controller) const {
  return run_feedback(controller);
}
std::vector<RobotSummary> RobotBatch::run(const embedded::StateFeedback<double, 3>& controller) const {
  return run_feedback(controller);
}

template <class T>
std::vector<RobotSummary> RobotBatch::run_feedback(const embedded::StateFeedback<T, 3>& controller) const {
  Work w{};
  const Kernels kernel = kernels(kernel_);
  const Coefs coefs{c_.km, c_.ke, c_.gb_over_j, c_.inv_j, c_.inv_iw};
  w.x = x0_;
  for (int j = 0; j < kW; ++j) {
    w.alive[j] = j < size_ ? 1.0 : 0.0;
    w.max_theta[j] = std::abs(w.x.theta[j]);
    w.max_omega[j] = std::abs(w.x.omega[j]);
  }
  const long window_first = settle_window_first(samples_, p_.ts, o_);
  if (window_first == 0) {  // the window is the whole run: it starts at x0, as in RobotSimulator
    for (int j = 0; j < kW; ++j) {
      w.window_theta[j] = w.max_theta[j];
      w.window_rate[j] = std::abs(w.x.theta_dot[j]);
    }
  }
  embedded::StateFeedback<T, 3> c = controller;
  c.reset(nullptr);
  const double ts = p_.ts, h_max = ts / p_.substeps, eps = 1e-9 * ts;
  const double fall = o_.fall_angle, saturation = v_limit_ * (1.0 - 1e-12);
  int alive = size_;
  long k = 0;
  for (; k < samples_ && alive > 0; ++k) {
    // The controller at t_k (exact state) and the actuator's clip, as simulate_robot and
    // RobotSimulator::actuate.
    for (int j = 0; j < kW; ++j) {
      double ua = 0.0;
      if (w.alive[j] != 0.0) {
        const T y[3] = {static_cast<T>(w.x.theta[j]), static_cast<T>(w.x.theta_dot[j]),
                        static_cast<T>(w.x.omega[j])};
        ua = std::clamp(static_cast<double>(c.step(y)), -v_limit_, v_limit_);
      }
      w.u[j] = ua;
      const double au = std::abs(ua);
      w.peak_u[j] = std::max(w.peak_u[j], au);
      w.saturated[j] = au >= saturation ? 1.0 : 0.0;
    }
    // RobotSimulator::integrate over [t_k, t_(k+1)) without breakpoints.
    const double t = static_cast<double>(k) * ts;
    const double piece = static_cast<double>(k + 1) * ts - t;
    if (piece > eps) {
      const long n = std::max(1L, static_cast<long>(std::ceil(piece / h_max - 1e-9)));
      const double h =
          std::abs(piece - static_cast<double>(n) * h_max) <= eps ? h_max : piece / static_cast<double>(n);
      kernel.advance(coefs, w, n, h, t, fall, k >= window_first);
    }
    alive = 0;
    for (int j = 0; j < kW; ++j) alive += w.alive[j] != 0.0 ? 1 : 0;
  }
  // RobotSimulator::finish.
  std::vector<RobotSummary> out(static_cast<size_t>(size_));
  for (int j = 0; j < size_; ++j) {
    RobotSummary& s = out[static_cast<size_t>(j)];
    const bool fell = w.alive[j] == 0.0;
    s.fell_at = fell ? std::optional<double>(w.fell_at[j]) : std::nullopt;
    s.duration = fell ? w.fell_at[j] : static_cast<double>(k) * ts;
    s.final_state = RobotState{w.x.theta[j], w.x.theta_dot[j], w.x.omega[j], w.x.phi[j]};
    s.outcome = outcome_of(fell, k >= samples_, w.window_theta[j], w.window_rate[j], o_);
    s.window_max_theta = w.window_theta[j];
    s.window_max_theta_dot = w.window_rate[j];
    s.max_abs_theta = w.max_theta[j];
    s.peak_wheel_speed = w.max_omega[j];
    s.peak_voltage = w.peak_u[j];
    s.rms_voltage = s.duration > 0 ? std::sqrt(w.u2[j] / s.duration) : 0.0;
    // Capped at 1 as in RobotSimulator::finish (the summed step lengths may round past the duration).
    s.saturated_fraction = s.duration > 0 ? std::min(1.0, w.saturated_time[j] / s.duration) : 0.0;
  }
  return out;
}

}  // namespace motobalance::robot
