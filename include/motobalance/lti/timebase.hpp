// The timebase of a model: continuous (Ts = 0) or discrete with sampling time Ts > 0.
#pragma once

#include <string>
#include <string_view>

namespace motobalance::lti {

/// Continuous time when `Ts == 0`, discrete time with sampling period `Ts` (seconds) otherwise.
class Timebase {
 public:
  /// Continuous time.
  Timebase() = default;
  /// Continuous for `Ts == 0`, discrete for `Ts > 0`; throws InvalidArgument for a negative or
  /// non-finite `Ts`.
  explicit Timebase(double Ts);

  static Timebase continuous() { return Timebase(); }
  /// Discrete time; throws InvalidArgument unless `Ts` is finite and > 0.
  static Timebase discrete(double Ts);

  double ts() const { return ts_; }
  bool is_continuous() const { return ts_ == 0.0; }
  bool is_discrete() const { return ts_ > 0.0; }
  bool operator==(const Timebase& other) const = default;
  /// "continuous" or "discrete (Ts = 0.01 s)".
  std::string describe() const;

 private:
  double ts_ = 0.0;
};

/// Throws TimebaseError unless `a == b`; `what` names the operation for the message.
void require_same_timebase(const Timebase& a, const Timebase& b, std::string_view what);
/// Throws TimebaseError unless `t` is continuous; `what` names the operation.
void require_continuous(const Timebase& t, std::string_view what);
/// Throws TimebaseError unless `t` is discrete; `what` names the operation.
void require_discrete(const Timebase& t, std::string_view what);
/// Throws InvalidArgument unless `Ts` is a valid sampling time (finite, > 0); `name` names it.
void check_sampling_time(std::string_view name, double Ts);

}  // namespace motobalance::lti
