// The seeded identification runs of the validation on simulated logs (docs/identification.md,
// "Accuracy and coverage"): the eight robots unlike the kit and the logs of each run. Shared by the
// identify layer's accuracy test, the study layer's test of the verdict on an identified robot
// (support/identified_choice.hpp) and bench/validation/identify_validation.cpp.
#pragma once

#include <cstdint>
#include <vector>

#include "motobalance/identify/identify.hpp"
#include "unit/identify/simulated_logs.hpp"

namespace motobalance::identify::testing {

/// Robot `robot` (1 to 8) of the validation: random_robot(100 + robot).
inline plant::RobotSource validation_robot(std::uint64_t robot) { return random_robot(100 + robot); }

/// The logs of run `run` of robot `robot`: a wheel log (seed robot · 100000 + run) and a release
/// log (seed + 7) from a lean of ±(0.5 + 1.5 (run mod 7) / 6)°, the sign alternating with the run.
inline std::vector<ExperimentLog> validation_logs(const plant::RobotSource& truth, std::uint64_t robot,
                                                  int run) {
  const std::uint64_t seed = robot * 100000 + static_cast<std::uint64_t>(run);
  const double theta0 = (0.5 + 1.5 * static_cast<double>(run % 7) / 6.0) * kDeg * (run % 2 ? 1 : -1);
  return {{plant::read_telemetry(simulated_log(truth, embedded::ExperimentKind::kWheel, seed), "wheel.txt"),
           embedded::ExperimentKind::kWheel},
          {plant::read_telemetry(simulated_log(truth, embedded::ExperimentKind::kRelease, seed + 7, theta0),
                                 "release.txt"),
           embedded::ExperimentKind::kRelease}};
}

}  // namespace motobalance::identify::testing
