// JSON output of results, in the shapes of CONTRACT.md.
#include "motobalance/report/json.hpp"

namespace motobalance::report {

using nlohmann::json;

json to_json(const Matrix& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json r = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) r.push_back(m(i, j));
    rows.push_back(r);
  }
  return rows;
}

json to_json(const CVector& v) {
  json a = json::array();
  for (auto c : v) a.push_back(json::array({c.real(), c.imag()}));
  return a;
}

namespace {

json poly_json(const Vector& p) {
  json a = json::array();
  for (auto c : p) a.push_back(c);
  return a;
}

json comparison_json(const study::Comparison& c) {
  return json{{"quantity", c.quantity},
              {"printed", c.printed.text},
              {"computed", c.computed},
              {"deviation", c.deviation},
              {"within_rounding", c.within_rounding},
              {"truncated", c.truncated}};
}

}  // namespace

json robot_json(const plant::RobotSource& source) {
  if (!source.robot) return json{{"name", source.name}, {"origin", source.origin}, {"V_max", source.V_max}};
  json r{{"name", source.robot->name}, {"origin", source.origin}};
  for (const auto& info : plant::parameter_table()) r[info.key] = (*source.robot).*info.member;
  return r;
}

json model_body_json(const study::ModelAnalysis& m) {
  return json{{"A", to_json(m.matrices.A)},
              {"B", to_json(m.matrices.B)},
              {"C", to_json(m.matrices.C)},
              {"D", to_json(m.matrices.D)},
              {"F", to_json(m.matrices.F)},
              {"tf", {{"num", poly_json(m.tf.num())}, {"den", poly_json(m.tf.den())}}},
              {"zpk", {{"zeros", to_json(m.zeros)}, {"poles", to_json(m.poles)}, {"gain", m.zpk.gain()}}},
              {"poles", to_json(m.poles)},
              {"zeros", to_json(m.zeros)},
              {"dcgain", to_json(m.dcgain)},
              {"ctrb", to_json(m.ctrb)},
              {"ctrb_rank", m.ctrb_rank},
              {"obsv", to_json(m.obsv)},
              {"obsv_rank", m.obsv_rank}};
}

json model_json(const study::ModelAnalysis& m) {
  json j{{"schema", "motobalance.model/1"}, {"robot", robot_json(m.source)}};
  j.update(model_body_json(m));
  return j;
}

json chapter2_json(const study::Chapter2& ch2) {
  json groups = json::array();
  for (const auto& g : ch2.groups) {
    json rows = json::array();
    for (const auto& c : g.rows) rows.push_back(comparison_json(c));
    groups.push_back(json{{"id", g.id}, {"title", g.title}, {"rows", rows}, {"note", g.note}});
  }
  json findings = json::array();
  for (const auto& f : ch2.findings) findings.push_back(json{{"where", f.where}, {"text", f.text}});
  return json{{"comparisons", groups}, {"findings", findings}};
}

std::string dump(const json& j) { return j.dump(2) + "\n"; }

}  // namespace motobalance::report
