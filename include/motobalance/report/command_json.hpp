// The JSON documents `motobalance design --json` and `motobalance simulate --json` print
// (docs/contract.md): a design object with the robot, the grid and, with --ts, the digital keys.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>

#include "motobalance/analysis/stability.hpp"
#include "motobalance/design/kalman.hpp"
#include "motobalance/plant/robot.hpp"
#include "motobalance/study/designs.hpp"
#include "motobalance/study/digital.hpp"

namespace motobalance::report {

/// Schema tags of the two commands' documents (a design is the design object of docs/contract.md).
inline constexpr const char* kDesignSchema = "motobalance.design/1";
inline constexpr const char* kSimulationSchema = "motobalance.simulation/1";

/// The state feedback of an observer or LQG design: its design object, or {id: "given", K,
/// controller_poles} for a given K.
nlohmann::json controller_json(const study::DesignResult& c);

/// `motobalance design <kind> --json`: design_json(d), the digital keys of `digital` when given
/// (digital_json), schema, robot, dt, and `controller_design` when `controller` is given.
nlohmann::json design_command_json(const study::DesignResult& d, const study::DigitalResult* digital,
                                   const study::DesignResult* controller, const plant::RobotSource& source,
                                   double dt);

/// `motobalance simulate --json`: loop_json(d), the digital keys, schema, robot, dt, excitation
/// ("initial" with x0, "impulse" otherwise) and x0.
nlohmann::json simulation_json(const study::DesignResult& d, const study::DigitalResult* digital,
                               const std::optional<Vector>& x0, const plant::RobotSource& source, double dt);

/// `motobalance design kalman --json`: the filter's Qn, Rn, L, P, estimator poles, the stability of
/// its error dynamics and the Riccati residual (design_error).
nlohmann::json kalman_json(const design::LqeResult& k, const Matrix& Qn, const Matrix& Rn,
                           analysis::Stability stability, const plant::RobotSource& source);

}  // namespace motobalance::report
