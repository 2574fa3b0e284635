// Many simulated robots advanced together: the plant of robot::RobotPlant in structure-of-arrays
// form (one array per state and per coefficient, one lane per robot) so that the compiler
// vectorizes the RK4 step across robots, and the ideal profile's loop with saturated state
// feedback around it, for Monte Carlo runs (robot::monte_carlo).
#pragma once

#include <cstdint>
#include <vector>

#include "motobalance/embedded/state_feedback.hpp"
#include "motobalance/robot/robot_plant.hpp"
#include "motobalance/robot/robot_profile.hpp"
#include "motobalance/robot/robot_sim.hpp"

namespace motobalance::robot {

/// sin r for |r| <= π/2 from its Taylor series to the r^21 term (the first term left out is below
/// 1.3e-18 for |r| <= π/2), as r + r z p(z) with z = r² and p by Horner's rule: batch_sin's
/// polynomial, after the reduction.
inline double batch_sin_reduced(double r) {
  const double z = r * r;
  double p = 1.9572941063391263e-20;
  p = p * z - 8.22063524662433e-18;
  p = p * z + 2.8114572543455206e-15;
  p = p * z - 7.647163731819816e-13;
  p = p * z + 1.6059043836821613e-10;
  p = p * z - 2.505210838544172e-08;
  p = p * z + 2.7557319223985893e-06;
  p = p * z - 0.0001984126984126984;
  p = p * z + 0.008333333333333333;
  p = p * z - 0.16666666666666666;
  return r + r * z * p;
}

/// Below this |x| batch_sin(x) is batch_sin_reduced(x), bit for bit: x / π rounds to k = 0 there
/// (|x| / π < 0.48), so the reduction gives r = x exactly and the sign 1 (a test checks it).
inline constexpr double kBatchSinUnreduced = 1.5;

/// sin x from a polynomial that the compiler can vectorize (std::sin is a library call, which it
/// cannot): x = k π + r with k = round(x / π) (Cody-Waite reduction with π split in two parts, so
/// r is exact for k = 0, that is |x| < π/2), sin x = (−1)^k sin r, and sin r by
/// batch_sin_reduced. Within 2 ulp of the correctly rounded sine for |x| < 1e6 (a test checks it
/// against std::sin), branch-free.
inline double batch_sin(double x) {
  constexpr double kShift = 0x1.8p52;  // adding and subtracting it rounds to an integer
  constexpr double kInvPi = 0.3183098861837907;
  constexpr double kPiHi = 0x1.921fb544p+1;  // π to 32 bits: k kPiHi is exact for |k| < 2^21
  constexpr double kPiLo = 0x1.0b4611a626331p-33;
  const double k = (x * kInvPi + kShift) - kShift;
  const double r = (x - k * kPiHi) - k * kPiLo;
  const double odd = k - 2.0 * ((0.5 * k + kShift) - kShift);  // 0 for even k, ±1 for odd k
  const double sign = 1.0 - 2.0 * odd * odd;
  return sign * batch_sin_reduced(r);
}

/// Up to kWidth robots (different physical parameters, the same profile and controller gains)
/// run together under a profile that RobotBatch::supports: the ideal profile of docs/contract.md
/// "verdict" (exact state at t_k, no delay, no quantization, u_k held over [t_k, t_(k+1))), motor
/// connected, no friction. Each robot's run is the one simulate_robot gives with
/// embedded::StateFeedback, step for step: the same RK4 steps of ts / substeps, the same control
/// in the controller's scalar, the same fall detection and summary; only sin differs (batch_sin,
/// within 2 ulp of std::sin), so the states agree to rounding and an outcome can differ only for
/// a robot within rounding of a threshold. A fallen robot is frozen where it fell (its lane is
/// masked, not removed); the batch stops when every robot has fallen.
class RobotBatch {
 public:
  static constexpr int kWidth = 64;

  /// The instruction sets the batch's loops are compiled for: the x86-64 baseline (SSE2, two
  /// lanes per instruction), AVX2 (four) and AVX-512F (eight); off x86-64 GCC, the baseline alone.
  /// Every kernel does the same IEEE operations in the same order, so a run's numbers do not depend
  /// on which one runs.
  enum class Kernel { kBaseline, kAvx2, kAvx512 };
  /// True when this build has `k` and the processor (with its operating system) runs it.
  static bool has_kernel(Kernel k);
  /// The widest kernel this processor runs, the one a batch uses unless told otherwise.
  static Kernel best_kernel();
  /// "baseline", "avx2" or "avx512".
  static const char* kernel_name(Kernel k);
  /// Makes this batch use `k` (for benchmarks and tests). Throws InvalidArgument when !has_kernel(k).
  void use_kernel(Kernel k);
  Kernel kernel() const { return kernel_; }

  /// True when the batch can run `profile`: exact_state, computation_delay == 0 and no jitter, no
  /// quantize_duty, motor_connected, no clamped frame, no viscous or Coulomb friction, no power chain.
  static bool supports(const RobotProfile& profile);

  /// `horizon` in seconds (rounded to whole samples, at least 1). Throws InvalidArgument as
  /// RobotSimulator for a bad profile, horizon or options, when !supports(profile), for a push
  /// (RobotRunOptions::push_time >= 0) and for options.stop_unbalanced (the batch runs every robot
  /// to its horizon or fall).
  RobotBatch(const RobotProfile& profile, double horizon, const RobotRunOptions& options = {});

  /// Adds a robot with x0 = [θ, θ̇, ω] (φ = 0). Throws InvalidArgument when the batch is full,
  /// for a non-finite x0 or |θ_0| >= fall_angle.
  void add(const plant::Motorcycle& m, const Eigen::Vector3d& x0);
  /// Removes every robot.
  void clear() { size_ = 0; }
  int size() const { return size_; }

  /// Runs every robot to the horizon (or its fall) under u = sat(−K x) computed by `controller`
  /// (an embedded::StateFeedback, stateless: one object serves every lane) and returns one
  /// summary per robot, in the order they were added. The robots are back at their x0 afterwards.
  std::vector<RobotSummary> run(const embedded::StateFeedback<float, 3>& controller) const;
  std::vector<RobotSummary> run(const embedded::StateFeedback<double, 3>& controller) const;

  /// The plant alone: one RK4 step of length h for every lane of `x` at the voltages V (kWidth
  /// each), with the coefficients of the robots added (lanes beyond size() use the first robot).
  /// For benchmarks and tests of the plant; the same arithmetic as RobotPlant::rk4_step but sin.
  struct Lanes {
    alignas(64) double theta[kWidth];
    alignas(64) double theta_dot[kWidth];
    alignas(64) double omega[kWidth];
    alignas(64) double phi[kWidth];
  };
  void rk4_step(Lanes& x, const double* V, double h) const;

 private:
  struct Coefficients {
    alignas(64) double km[kWidth];         // K_t / R_m
    alignas(64) double ke[kWidth];         // K_e
    alignas(64) double gb_over_j[kWidth];  // g B_1 / J
    alignas(64) double inv_j[kWidth];      // 1 / J
    alignas(64) double inv_iw[kWidth];     // 1 / I_w
  };
  template <class T>
  std::vector<RobotSummary> run_feedback(const embedded::StateFeedback<T, 3>& controller) const;

  RobotProfile p_;
  RobotRunOptions o_;
  long samples_ = 0;
  double v_limit_ = 0.0;
  int size_ = 0;
  Kernel kernel_ = best_kernel();
  Coefficients c_{};
  Lanes x0_{};
};

}  // namespace motobalance::robot
