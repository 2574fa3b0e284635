// The guaranteed robust margin of a digital controller on the robot's linear model over its
// physical parameters: every parameter that a Monte Carlo spread moves (robot::MonteCarloOptions)
// within nominal (1 ± x), docs/robust.md.
#pragma once

#include "motobalance/design/digital_controller.hpp"
#include "motobalance/plant/robot.hpp"
#include "motobalance/sim/robust_margin.hpp"

namespace motobalance::robot {

/// The robot's linear models (2.14)-(2.15) as a family over q = the relative deviations of the
/// plant::kSpreadParameters parameters (plant::scaled_parameters: parameter i is
/// nominal_i (1 + q_i), K_e and K_t one factor): `at` linearizes plant::Motorcycle of the scaled
/// parameters, `enclose` is plant::linear_enclosure, C = [1 0 0] (θ measured). The level x of
/// sim::robust_margin is then the spread of robot::MonteCarloOptions. Throws InvalidArgument for
/// invalid nominal parameters.
sim::PlantFamily spread_family(const plant::RobotParameters& nominal);

/// sim::robust_margin of `c` over spread_family(nominal) with the command delay `delay`: the
/// largest spread x for which every robot of the box has a Schur-stable linear loop, and the
/// smallest spread with a known unstable robot. Throws as those functions.
sim::RobustMargin spread_margin(const plant::RobotParameters& nominal, const design::DigitalController& c,
                                const sim::CommandDelay& delay, const sim::RobustMarginOptions& options = {});

}  // namespace motobalance::robot
