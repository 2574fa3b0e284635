// The JSON of the design and simulate commands, from the study's results.
#include "motobalance/report/command_json.hpp"

#include "motobalance/report/digital_report.hpp"
#include "motobalance/report/json.hpp"

namespace motobalance::report {

using nlohmann::json;

json controller_json(const study::DesignResult& c) {
  if (c.spec.is<study::GainSpec>()) {
    const study::DesignSummary s = c.summary();
    return {{"id", "given"}, {"K", to_json(s.K)}, {"controller_poles", to_json(s.controller_poles)}};
  }
  return design_json(c);
}

json design_command_json(const study::DesignResult& d, const study::DigitalResult* digital,
                         const study::DesignResult* controller, const plant::RobotSource& source, double dt) {
  json j = design_json(d);
  if (digital != nullptr) j.update(digital_json(*digital));
  j["schema"] = kDesignSchema;
  j["robot"] = robot_json(source);
  j["dt"] = dt;
  if (controller != nullptr) j["controller_design"] = controller_json(*controller);
  return j;
}

json simulation_json(const study::DesignResult& d, const study::DigitalResult* digital,
                     const std::optional<Vector>& x0, const plant::RobotSource& source, double dt) {
  json j = loop_json(d);
  if (digital != nullptr) j.update(digital_json(*digital));
  j["schema"] = kSimulationSchema;
  j["robot"] = robot_json(source);
  j["dt"] = dt;
  j["excitation"] = x0 ? "initial" : "impulse";
  if (x0) j["x0"] = to_json(Matrix(*x0));
  return j;
}

json kalman_json(const design::LqeResult& k, const Matrix& Qn, const Matrix& Rn,
                 analysis::Stability stability, const plant::RobotSource& source) {
  return json{{"schema", kDesignSchema},
              {"id", "kalman"},
              {"kind", "kalman"},
              {"robot", robot_json(source)},
              {"Qn", to_json(Qn)},
              {"Rn", to_json(Rn)},
              {"L", to_json(k.L)},
              {"P", to_json(k.P)},
              {"estimator_poles", to_json(k.estimator_poles)},
              {"stability", analysis::to_string(stability)},
              {"design_error", k.residual}};
}

}  // namespace motobalance::report
