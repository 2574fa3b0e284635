// Timebase validation and the errors for mixing timebases.
#include "motobalance/lti/timebase.hpp"

#include <fmt/format.h>

#include <cmath>

#include "motobalance/core/error.hpp"

namespace motobalance::lti {

Timebase::Timebase(double Ts) : ts_(Ts) {
  if (!std::isfinite(Ts) || Ts < 0.0) {
    throw InvalidArgument(
        fmt::format("sampling time Ts is {}: it must be 0 (continuous) or a finite "
                    "positive number of seconds",
                    Ts));
  }
}

Timebase Timebase::discrete(double Ts) {
  check_sampling_time("Ts", Ts);
  return Timebase(Ts);
}

std::string Timebase::describe() const {
  return is_continuous() ? std::string("continuous") : fmt::format("discrete (Ts = {:g} s)", ts_);
}

void require_same_timebase(const Timebase& a, const Timebase& b, std::string_view what) {
  if (!(a == b)) {
    throw TimebaseError(
        fmt::format("{}: models on different timebases ({} and {}); convert one with c2d or "
                    "d2c first",
                    what, a.describe(), b.describe()));
  }
}

void require_continuous(const Timebase& t, std::string_view what) {
  if (!t.is_continuous()) {
    throw TimebaseError(fmt::format("{} needs a continuous-time model, got a {} one", what, t.describe()));
  }
}

void require_discrete(const Timebase& t, std::string_view what) {
  if (!t.is_discrete()) {
    throw TimebaseError(fmt::format("{} needs a discrete-time model, got a continuous one", what));
  }
}

void check_sampling_time(std::string_view name, double Ts) {
  if (!std::isfinite(Ts) || !(Ts > 0.0)) {
    throw InvalidArgument(fmt::format("{} is {}: a sampling time must be finite and > 0 s", name, Ts));
  }
}

}  // namespace motobalance::lti
