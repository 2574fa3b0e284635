// `motobalance export`: the numbers an embedded controller needs, as a deterministic C++11 header
// for the firmware (no timestamp: the same inputs give the same bytes).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "motobalance/design/digital_controller.hpp"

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
/// the three-state robot, as robot::RobotController chooses it), `params()` (its Params, every
/// number printed with 9 significant digits so that the float read back is the float the
/// simulator ran), kTs, kVMax, kMeasured (3: y = [θ, θ̇, ω]; 1: y = [θ]) and, for an emulated
/// compensator, the map from the estimate to its initial state (start()). Its functions have
/// internal linkage (static inline): two translation units that include the headers of two
/// designs do not merge one design's params() into the other's at link time. Throws as
/// robot::RobotController for a controller the robot cannot run, and InvalidArgument when Ts is not
/// a whole number of microseconds (kTsMicros would round it: the firmware would run another rate).
std::string firmware_header(const design::DigitalController& c, double v_max, const FirmwareSource& source);

}  // namespace motobalance::robot
