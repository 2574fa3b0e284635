// The seeded identification runs of the validation on simulated logs (docs/identification.md,
// "Accuracy and coverage"): the eight robots unlike the kit and the logs of each run. Shared by the
// identify layer's accuracy test, the study layer's test of the verdict on an identified robot
// (support/identified_choice.hpp) and bench/validation/identify_validation.cpp.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "motobalance/core/error.hpp"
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

/// Run `run`'s balance log of robot `robot`: the firmware's plan, seed robot · 100000 + run + 13,
/// from minus half the release's lean; one that check_log refuses (the command clipped at the rail)
/// is made again with the seed + 1000, up to five times, as one would on the robot.
inline ExperimentLog validation_balance_log(const plant::RobotSource& truth, std::uint64_t robot, int run) {
  const std::uint64_t seed = robot * 100000 + static_cast<std::uint64_t>(run) + 13;
  const double theta0 = -0.5 * (0.5 + 1.5 * static_cast<double>(run % 7) / 6.0) * kDeg * (run % 2 ? 1 : -1);
  for (std::uint64_t attempt = 0;; ++attempt) {
    ExperimentLog log{plant::read_telemetry(simulated_log(truth, embedded::ExperimentKind::kBalance,
                                                          seed + 1000 * attempt, theta0),
                                            "balance.txt"),
                      embedded::ExperimentKind::kBalance};
    try {
      check_log(log, truth, IdentifyOptions{}.catch_angle);
      return log;
    } catch (const ParseError&) {
      if (attempt == 4) throw;
    }
  }
}

/// One group's counts over seeded runs: identified, within 2 % of the truth (for c: of
/// max(c, c_floor), a friction near 0 having no relative accuracy), its 1σ interval covering it.
struct Tally {
  int runs = 0, identified = 0, within = 0, covered = 0;
};

/// Counts one identification `id` of a robot whose groups are `want` into `tally`.
inline void count_run(const Identification& id, const GroupValues& want, double c_floor,
                      std::array<Tally, kGroups>& tally) {
  for (std::size_t k = 0; k < kGroups; ++k) {
    const GroupEstimate& g = id.groups[k];
    Tally& t = tally[k];
    ++t.runs;
    if (!g.identified) continue;
    ++t.identified;
    const double scale = k == static_cast<std::size_t>(Group::kC) ? std::max(want[k], c_floor) : want[k];
    const double err = std::abs(g.value - want[k]);
    if (err <= 0.02 * scale) ++t.within;
    if (err <= g.sigma) ++t.covered;
  }
}

}  // namespace motobalance::identify::testing
