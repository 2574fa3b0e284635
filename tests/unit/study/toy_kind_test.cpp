// A design kind added the way docs/architecture.md ("add a design kind") says: one spec type, one
// result type and their functions, then one more entry in a KindTable. The study's own table is
// closed (StudyKinds), so this test instantiates the same template with the toy kind beside a study
// kind and goes through the table: parse by its word, run, summary, continuous loop, digital
// controller and redesign. Every number is checked against Eigen's own eigenvalues of the matrices
// built here, not against the functions under test.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <algorithm>
#include <complex>
#include <set>
#include <string>
#include <vector>

#include "motobalance/core/error.hpp"
#include "motobalance/design/place.hpp"
#include "motobalance/plant/robot.hpp"
#include "motobalance/sim/response.hpp"
#include "motobalance/study/designs.hpp"
#include "support/oracle.hpp"

// The toy kind "shift": pole placement at the open-loop poles moved left by `shift` (1/s), in a
// namespace of its own as a kind outside the study would be.
namespace toy {

using namespace motobalance;

struct ShiftDesign;

struct ShiftSpec {
  using Design = ShiftDesign;
  static constexpr const char* kName = "shift";
  static constexpr bool kInStudyFiles = true;
  static constexpr bool kStateFeedback = true;
  static constexpr int kThesisChapter = 0;
  static std::vector<std::string> input_keys() { return {"shift"}; }
  static std::vector<std::string> response_names() { return {"impulse.theta"}; }
  static std::vector<std::string> printed_keys() { return {"K"}; }
  static ShiftSpec parse(const toml::table& t, const study::ParseContext&) {
    const std::optional<double> s = t["shift"].value<double>();
    if (!s || !(*s > 0)) throw ParseError("shift must be a number > 0");
    return ShiftSpec{*s};
  }
  double shift = 0;
};

struct ShiftDesign {
  design::PlaceResult place;
  CVector poles;
};

CVector shifted(const Matrix& A, double shift) {
  const CVector open = A.eigenvalues();
  return open - CVector::Constant(open.size(), Complex(shift, 0));
}

std::string controller_of(const ShiftSpec&) { return ""; }
study::RunOutput<ShiftDesign> run(const ShiftSpec& s, const study::RunContext& c) {
  const lti::StateSpace& sys = c.model.sys;
  study::RunOutput<ShiftDesign> r;
  r.design.place = design::place(sys.A(), sys.B(), shifted(sys.A(), s.shift));
  r.design.poles = Matrix(sys.A() - sys.B() * r.design.place.K).eigenvalues();
  const lti::StateSpace cl = design::state_feedback_loop(sys, r.design.place.K);
  const sim::Response resp = sim::impulse(cl, c.window, c.dt);
  r.responses.push_back(study::response_result("impulse.theta", resp.t, resp.output(0)));
  return r;
}
study::DesignSummary summary(const ShiftDesign& d) {
  study::DesignSummary s;
  s.K = d.place.K;
  s.controller_poles = s.closed_loop_poles = d.poles;
  s.stability = analysis::classify(d.poles, lti::Timebase::continuous());
  return s;
}
lti::StateSpace continuous_loop(const ShiftDesign& d, const study::ModelAnalysis& m) {
  return design::state_feedback_loop(m.sys, d.place.K);
}
design::DigitalController digital_controller(const ShiftDesign& d, const study::ModelAnalysis&, double Ts,
                                             sim::ComputationDelay delay) {
  return design::realize_state_feedback(d.place.K, Ts, "state_feedback_zoh", delay);
}
std::string sampled_method(const ShiftSpec&) { return "state_feedback_zoh"; }
study::SampledResponses sampled_responses(const ShiftSpec&) { return study::SampledResponses::kStates; }
study::RedesignOutcome redesign(const ShiftSpec&, const ShiftDesign&, const study::RedesignContext&) {
  return std::string("a toy kind has no redesign");
}

// The same kind without its redesign: not a design kind.
struct NoRedesign {
  using Design = ShiftDesign;
  static constexpr const char* kName = "no_redesign";
  static constexpr bool kInStudyFiles = true;
  static constexpr bool kStateFeedback = true;
  static constexpr int kThesisChapter = 0;
  static std::vector<std::string> input_keys() { return {}; }
  static std::vector<std::string> response_names() { return {}; }
  static std::vector<std::string> printed_keys() { return {}; }
  static NoRedesign parse(const toml::table&, const study::ParseContext&) { return {}; }
};
std::string controller_of(const NoRedesign&) { return ""; }
study::RunOutput<ShiftDesign> run(const NoRedesign&, const study::RunContext& c) {
  return run(ShiftSpec{1.0}, c);
}
std::string sampled_method(const NoRedesign&) { return "state_feedback_zoh"; }
study::SampledResponses sampled_responses(const NoRedesign&) { return study::SampledResponses::kStates; }

}  // namespace toy

namespace motobalance::study {
namespace {

static_assert(DesignKindSpec<toy::ShiftSpec>, "the toy kind provides every function");
static_assert(!DesignKindSpec<toy::NoRedesign>, "a kind without redesign(spec, design, context) is refused");

// The study's placement beside the toy kind: the same table template as StudyKinds.
using ToyKinds = KindTable<PlaceSpec, toy::ShiftSpec>;

ModelAnalysis kit_model() {
  return analyze_model(plant::load_robot_file(testing::kSourceDir + "/robots/arduino-kit-rev2.toml"),
                       RootLocusPolicy::kSkip);
}

// The largest distance from each expected pole to its nearest computed one.
double pole_error(const CVector& expected, const CVector& computed) {
  double worst = 0;
  for (Eigen::Index i = 0; i < expected.size(); ++i) {
    double nearest = 1e300;
    for (Eigen::Index j = 0; j < computed.size(); ++j)
      nearest = std::min(nearest, std::abs(expected(i) - computed(j)));
    worst = std::max(worst, nearest / std::max(1.0, std::abs(expected(i))));
  }
  return worst;
}

TEST(ToyKind, GoesThroughTheTable) {
  EXPECT_EQ(ToyKinds::study_names(), "place, shift");
  const toml::table t = toml::parse("id = \"toy\"\nkind = \"shift\"\nshift = 2.5\n");
  std::set<std::string> state_feedback;
  const std::optional<ToyKinds::Parameters> p = ToyKinds::parse("shift", "toy", t, state_feedback);
  ASSERT_TRUE(p.has_value());
  ASSERT_TRUE(std::holds_alternative<toy::ShiftSpec>(*p));
  EXPECT_EQ(std::get<toy::ShiftSpec>(*p).shift, 2.5);
  EXPECT_EQ(ToyKinds::name(*p), "shift");
  EXPECT_EQ(state_feedback.count("toy"), 1u);  // a state-feedback kind: compensators may name it
  EXPECT_FALSE(ToyKinds::parse("lqr", "x", t, state_feedback).has_value());  // not a kind of this table

  const ModelAnalysis model = kit_model();
  const std::map<std::string, PrintedMatrix> printed;
  const RunContext context{model, 1.0, 0.01, printed, [](const std::string& id) -> const DesignSummary& {
                             throw InvalidArgument("no earlier design " + id);
                           }};
  const auto [design, responses] = ToyKinds::run_kind(*p, context);
  const DesignSummary s = ToyKinds::summary_of(design);
  const Matrix& A = model.sys.A();
  const Matrix& B = model.sys.B();
  // The closed loop's poles are the open loop's moved left by 2.5 (Eigen, on A - B K).
  const CVector expected = toy::shifted(A, 2.5);
  EXPECT_LT(pole_error(expected, Matrix(A - B * s.K).eigenvalues()), 1e-6);
  EXPECT_LT(pole_error(expected, s.closed_loop_poles), 1e-6);
  ASSERT_EQ(responses.size(), 1u);
  EXPECT_EQ(responses[0].name, "impulse.theta");
  // The continuous loop is A - B K.
  EXPECT_LT((ToyKinds::loop_of(design, model).A() - (A - B * s.K)).norm(), 1e-9 * A.norm());
  // Its digital controller holds the same gain.
  const design::DigitalController c = ToyKinds::realize(design, model, 0.01, sim::ComputationDelay::kNone);
  EXPECT_LT((design::state_gains(c).K - s.K).norm(), 1e-12 * s.K.norm());
  EXPECT_EQ(ToyKinds::method_of(*p), "state_feedback_zoh");
  const RedesignContext xc{model, 0.01, 1.0,
                           [](const std::string&, std::string&) -> const RedesignResult* { return nullptr; }};
  const RedesignOutcome x = ToyKinds::redesign_of(*p, design, xc);
  ASSERT_TRUE(std::holds_alternative<std::string>(x));
  EXPECT_EQ(std::get<std::string>(x), "a toy kind has no redesign");
}

TEST(ToyKind, KeysAreCheckedAsForTheStudyKinds) {
  std::set<std::string> state_feedback;
  const toml::table unknown = toml::parse("id = \"toy\"\nkind = \"shift\"\nshift = 1\nQ = 2\n");
  EXPECT_THROW(ToyKinds::parse("shift", "toy", unknown, state_feedback), ParseError);
  const toml::table bad = toml::parse("id = \"toy\"\nkind = \"shift\"\nshift = -1\n");
  EXPECT_THROW(ToyKinds::parse("shift", "toy", bad, state_feedback), ParseError);
  EXPECT_TRUE(state_feedback.empty());
}

}  // namespace
}  // namespace motobalance::study
