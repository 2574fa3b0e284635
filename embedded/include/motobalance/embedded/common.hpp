// The small pieces every embedded controller shares: the saturation of the motor voltage, the
// finiteness test and fixed-size dot products. Header-only, C++11, no standard library beyond
// what a freestanding target has: these headers are compiled for the robot's Cortex-M0+ too.
#pragma once

namespace motobalance {
namespace embedded {
namespace detail {

/// True unless x is NaN or infinite (x - x is NaN for both). Needs IEEE arithmetic: with
/// -ffast-math (-ffinite-math-only) the compiler may assume the test away.
template <typename T>
inline bool finite(T x) {
  return x - x == T(0);  // NOLINT(misc-redundant-expression): the point of the test
}

/// True when the n values at p are all finite.
template <typename T>
inline bool all_finite(const T* p, int n) {
  for (int i = 0; i < n; ++i)
    if (!finite(p[i])) return false;
  return true;
}

/// x clamped to [-limit, limit] (limit >= 0).
template <typename T>
inline T saturate(T x, T limit) {
  if (x > limit) return limit;
  if (x < -limit) return -limit;
  return x;
}

/// sum_i a[i] b[i] over n >= 1 entries, summed from the first product: on a processor without
/// an FPU every addition is a library call (about 66 instructions on the Cortex-M0+), and 0 + x may
/// not be dropped by the compiler (it is -0 + 0 = +0); the value is the same but for that sign.
template <typename T>
inline T dot(const T* a, const T* b, int n) {
  T s = a[0] * b[0];
  for (int i = 1; i < n; ++i) s += a[i] * b[i];
  return s;
}

}  // namespace detail

/// What every controller of this layer does with its command v (the law's output, closed as
/// u = -v): u = sat(-v, +-v_max), and 0 (with `faulted` set) when v is not finite.
template <typename T>
inline T plant_input(T v, T v_max, bool& faulted) {
  if (!detail::finite(v)) {
    faulted = true;
    return T(0);
  }
  return detail::saturate(-v, v_max);
}

}  // namespace embedded
}  // namespace motobalance
