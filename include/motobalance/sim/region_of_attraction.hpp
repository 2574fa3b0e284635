// The region of attraction of a loop on the simulated robot: the largest initial lean from rest
// from which it recovers (docs/contract.md, "Verdict", roa_deg), and the islands beyond it.
#pragma once

#include <functional>
#include <utility>
#include <vector>

namespace motobalance::sim {

/// The search of region_of_attraction, radians.
/// - `fall_angle`: leans from fall_angle on are not tried (the robot has fallen).
/// - `smallest`: the smallest lean tried; a loop that does not recover from it has roa 0.
/// - `scan_step`: the leans scanned upward, smallest + k scan_step.
/// - `resolution`: the bisection between the last lean of the scan that recovers and the first
///   that does not stops at this width (the contract's 0.001°).
struct RoaOptions {
  double fall_angle = 12.0 * 0.017453292519943295;
  double smallest = 0.001 * 0.017453292519943295;
  double scan_step = 0.1 * 0.017453292519943295;
  double resolution = 0.001 * 0.017453292519943295;
};

/// - `roa`: the largest lean found such that the loop recovers from it and from every scanned
///   lean below it (0: not even from `smallest`); within `resolution` of the first failure.
/// - `first_failure`: the smallest lean found that does not recover; fall_angle when every
///   scanned lean recovers.
/// - `islands`: intervals [a, b] of scanned leans beyond the first failure from which the loop
///   recovers again (saturated loops); resolved to the scan step, no guarantee in between.
/// - `runs`: the simulations the search took.
struct RegionOfAttraction {
  double roa = 0.0;
  double first_failure = 0.0;
  std::vector<std::pair<double, double>> islands;
  int runs = 0;
};

/// Scans `recovers(θ_0)` upward from options.smallest in options.scan_step, bisects the interval
/// of the first failure, then scans on to fall_angle for islands. A failure between two scanned
/// leans below the first scanned failure is not seen (the scan step bounds what is missed).
/// Throws InvalidArgument for options that are not finite and positive, or smallest, scan_step
/// or resolution not below fall_angle.
RegionOfAttraction region_of_attraction(const std::function<bool(double)>& recovers,
                                        const RoaOptions& options = {});

}  // namespace motobalance::sim
