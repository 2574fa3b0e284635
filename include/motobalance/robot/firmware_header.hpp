// `motobalance export`: the numbers an embedded controller needs, as a deterministic C++11 header
// for the firmware (no timestamp: the same inputs give the same bytes).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "motobalance/design/digital_controller.hpp"
#include "motobalance/robot/controller_binding.hpp"
#include "motobalance/robot/robot_controller.hpp"

namespace motobalance::robot {

/// What the header says about where its numbers come from.
/// - `robot`, `study`: names (file paths or "built-in ...") and a content hash of each text.
/// - `design`, `gains`: the study's design id and "continuous" / "redesign".
struct FirmwareSource {
  std::string robot, study, design, gains;
  std::uint64_t robot_hash = 0, study_hash = 0;
};

/// FNV-1a (64 bit) of `text`, the content hash the header prints.
std::uint64_t content_hash(std::string_view text);

/// The header: namespace motobalance_gains with `Controller` (the embedded class that runs `c` on
/// the robot, as its law's binding names it: robot::Binding, the one robot::RobotController
/// runs), `params()` (its Params, every number printed with 9 significant digits so that the float
/// read back is the float the simulator ran), kTs, kVMax, kMeasured (the robot's states,
/// y = [theta, theta_dot, omega], or its output, y = [theta]; the names are plant::state_names())
/// and, for an emulated compensator, the map from the estimate to its initial state (start()).
/// Its functions have internal linkage (static inline): two translation units that include the
/// headers of two designs do not merge one design's params() into the other's at link time.
/// Throws as robot::RobotController for a controller the robot cannot run, and InvalidArgument
/// when Ts is not a whole number of microseconds (kTsMicros would round it: the firmware would
/// run another rate) or an emulated law's state is not the robot's size (start() fills it).
std::string firmware_header(const design::DigitalController& c, double v_max, const FirmwareSource& source);

namespace detail {
/// What the header prints of a bound law (EmbeddedClass of its class).
struct BoundText {
  const char* header = "";
  std::string type, params;
  int measured = 0;
  bool full_state = false, delay_aware = false;
  std::optional<design::EmulationStart> start;
};
std::string header_text(const design::DigitalCommon& c, double v_max, const FirmwareSource& s,
                        const BoundText& b);
void check_firmware_period(double Ts);
void check_firmware_state(const design::DigitalCommon& c, const std::optional<design::EmulationStart>& start);
}  // namespace detail

/// The header of any law with a binding (the function above is this for the law of c): the
/// simulator's refusals, then Binding<Law> in float, printed by the EmbeddedClass of its class.
template <class Law>
std::string firmware_header(const design::DigitalCommon& c, const Law& law, double v_max,
                            const FirmwareSource& source) {
  const RobotController check = RobotController::of(c, law, v_max);  // the same refusals as the simulator
  detail::check_firmware_period(c.Ts());
  return Binding<Law>::template bind<float>(c, law, v_max, [&](const auto& b) {
    using C = typename std::decay_t<decltype(b)>::Controller;
    detail::check_firmware_state(c, b.start);
    detail::BoundText t;
    t.header = EmbeddedClass<C>::kHeader;
    t.type = EmbeddedClass<C>::type();
    t.params = EmbeddedClass<C>::params(b.params);
    t.measured = check.inputs();
    t.full_state = Law::kFullState;
    t.delay_aware = Binding<Law>::kDelayAware;
    t.start = b.start;
    return detail::header_text(c, v_max, source, t);
  });
}

}  // namespace motobalance::robot
