// The bindings' parts that are not templates: the emulated law's start map at the robot's size
// and the exporter's source lines.
#include "motobalance/robot/controller_binding.hpp"

namespace motobalance::robot {

design::EmulationStart Binding<design::EmulationLaw>::start(const design::EmulationLaw& law,
                                                            Eigen::Index nc) {
  // The compensator's map when its state is the robot's estimate x̂ (nc x kRobotStates); any other
  // law starts from zero.
  if (law.compensator && law.compensator->start && law.compensator->start->M.rows() == nc &&
      law.compensator->start->M.cols() == kRobotStates) {
    return *law.compensator->start;
  }
  return design::EmulationStart{Matrix::Zero(nc, kRobotStates), Vector::Zero(nc)};
}

std::string float_literal(float x) {
  std::string s = fmt::format("{:.9g}", x);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s + "f";
}

std::string params_vector(const char* name, const float* v, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += fmt::format("  p.{}[{}] = {};\n", name, i, float_literal(v[i]));
  return out;
}

std::string params_matrix(const char* name, const float* v, int rows, int cols) {
  std::string out;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
      out += fmt::format("  p.{}[{}][{}] = {};\n", name, i, j, float_literal(v[i * cols + j]));
  return out;
}

std::string params_value(const char* name, float v) {
  return fmt::format("  p.{} = {};\n", name, float_literal(v));
}

std::string EmbeddedClass<embedded::Pid<float>>::params(const embedded::Pid<float>::Params& p) {
  return params_value("kp", p.kp) + params_value("ci0", p.ci0) + params_value("ci1", p.ci1) +
         params_value("ad", p.ad) + params_value("bd", p.bd) + params_value("v_max", p.v_max) +
         fmt::format("  p.anti_windup = {};\n", p.anti_windup ? "true" : "false");
}

}  // namespace motobalance::robot
