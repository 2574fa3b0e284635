// Design kind "pid": parse, run, loop, digital form, (no) redesign, summary and §3.2's c2d.
#include "motobalance/study/kinds/pid.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "kind_util.hpp"
#include "motobalance/analysis/poles_zeros.hpp"
#include "motobalance/analysis/stability.hpp"
#include "motobalance/core/check.hpp"
#include "motobalance/core/enum_names.hpp"
#include "motobalance/core/keys.hpp"
#include "motobalance/design/pidtune.hpp"
#include "motobalance/lti/c2d.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/sim/response.hpp"
#include "motobalance/study/designs.hpp"
#include "motobalance/study/digital.hpp"

namespace motobalance::study {

namespace {

// PID integral and derivative by backward Euler (proper for the thesis's unfiltered derivative).
const design::DiscretePidOptions kPidForm{design::DiscretizationMethod::kBackwardEuler,
                                          design::DiscretizationMethod::kBackwardEuler};

std::optional<std::pair<double, double>> parse_pidtune(const toml::table& t) {
  if (!t.get("pidtune")) return std::nullopt;
  const toml::table& pt = detail::table(t, "pidtune", "wc, pm_deg");
  keys::require_known("pidtune", pt, {"wc", "pm_deg"});
  const double wc = detail::number(detail::required(pt, "wc", "crossover, rad/s"), "pidtune.wc");
  const double pm = detail::number(detail::required(pt, "pm_deg", "phase margin, deg"), "pidtune.pm_deg");
  check::positive("pidtune.wc", wc);
  check::positive("pidtune.pm_deg", pm);
  return std::make_pair(wc, pm);
}

std::optional<ThesisC2dSpec> parse_thesis_c2d(const toml::table& t) {
  if (!t.get("thesis_c2d")) return std::nullopt;
  const toml::table& ct = detail::table(t, "thesis_c2d", "equation, Ts, num, den, thesis_verdict");
  keys::require_known("thesis_c2d", ct, {"equation", "Ts", "num", "den", "thesis_verdict"});
  ThesisC2dSpec c;
  const auto nonempty = [&](const char* key) {
    std::string v =
        detail::string(detail::required(ct, key, "thesis_c2d"), fmt::format("thesis_c2d.{}", key));
    if (v.empty()) throw ParseError(fmt::format("thesis_c2d.{} must be a non-empty string", key));
    return v;
  };
  c.equation = nonempty("equation");
  c.thesis_verdict = nonempty("thesis_verdict");
  if (!parse_as(analysis::kStabilityNames, c.thesis_verdict)) {
    throw ParseError(fmt::format("thesis_c2d.thesis_verdict is '{}': it must be {}", c.thesis_verdict,
                                 alternatives(analysis::kStabilityNames)));
  }
  c.Ts = detail::number(detail::required(ct, "Ts", "thesis_c2d"), "thesis_c2d.Ts");
  check_sampling_period("thesis_c2d.Ts", c.Ts);
  c.num = detail::printed(detail::required(ct, "num", "thesis_c2d"), "thesis_c2d.num");
  c.den = detail::printed(detail::required(ct, "den", "thesis_c2d"), "thesis_c2d.den");
  return c;
}

}  // namespace

std::vector<std::string> PidSpec::input_keys() { return {"Kp", "Ki", "Kd", "Tf", "pidtune", "thesis_c2d"}; }
std::vector<std::string> PidSpec::response_names() { return {"impulse.theta"}; }
std::vector<std::string> PidSpec::printed_keys() { return {"crossover", "phase_margin_deg"}; }

PidSpec PidSpec::parse(const toml::table& t, const ParseContext&) {
  PidSpec d;
  const auto gain = [&](const char* key) { return t.get(key) ? detail::number(*t.get(key), key) : 0.0; };
  d.pid.Kp = gain("Kp");
  d.pid.Ki = gain("Ki");
  d.pid.Kd = gain("Kd");
  d.pid.Tf = gain("Tf");
  if (d.pid.Tf < 0) throw ParseError(fmt::format("Tf is {}: it must be >= 0", d.pid.Tf));
  d.pidtune = parse_pidtune(t);
  d.thesis_c2d = parse_thesis_c2d(t);
  return d;
}

std::string controller_of(const PidSpec&) { return ""; }

RunOutput<PidDesign> run(const PidSpec& s, const RunContext& c) {
  const design::ClosedLoop cl = design::pid_closed_loop(c.model.tf, s.pid);  // feedback(G, C), §3.1
  RunOutput<PidDesign> r{PidDesign{s.pid, cl, analysis::margin(cl.loop), std::nullopt, std::nullopt}, {}};
  if (s.pidtune) {
    const auto tuned = design::pidtune(c.model.tf, s.pidtune->first, s.pidtune->second);
    r.design.pidtune_gains = tuned.pid;
    r.design.pidtune_margins = tuned.margins;
  }
  const sim::Response resp = sim::impulse(cl.closed_loop, c.window, c.dt);
  r.responses.push_back(response_result("impulse.theta", resp.t, resp.output(0)));
  return r;
}

DesignSummary summary(const PidDesign& d) {
  DesignSummary s;
  s.closed_loop_poles = d.loop.poles;
  s.stability = d.loop.stability;
  s.margins = d.margins;
  s.pidtune_gains = d.pidtune_gains;
  s.pidtune_margins = d.pidtune_margins;
  return s;
}

lti::StateSpace continuous_loop(const PidDesign& d, const ModelAnalysis&) {
  return lti::ss(d.loop.closed_loop);
}

design::DigitalController digital_controller(const PidDesign& d, const ModelAnalysis&, double Ts,
                                             sim::ComputationDelay delay) {
  return design::realize_pid(d.pid, Ts, kPidForm, delay);
}

std::string sampled_method(const PidSpec&) { return "pid_backward_euler"; }
SampledResponses sampled_responses(const PidSpec&) { return SampledResponses::kOutput; }

RedesignOutcome redesign(const PidSpec&, const PidDesign&, const RedesignContext&) {
  return std::string(
      "a PID has no discrete redesign rule here (3 gains for a loop of 4-5 poles); its digital "
      "form is the backward-Euler PID of the sampled-data loop");
}

namespace {

// num and den of H(z) beside the printed coefficients, when the printed ones are a column of the
// same length (else a note says why not).
void compare_coefficients(ThesisC2dResult& r, const char* name, const PrintedMatrix& printed,
                          const Vector& computed) {
  const bool column =
      std::all_of(printed.begin(), printed.end(), [](const auto& row) { return row.size() == 1; });
  if (!column || static_cast<Eigen::Index>(printed.size()) != computed.size()) {
    r.note += fmt::format("{}printed {} has {} coefficients, the computed one {}: not compared.",
                          r.note.empty() ? "" : " ", name, printed.size(), computed.size());
    return;
  }
  const auto rows = compare(name, printed, Matrix(computed));
  r.comparisons.insert(r.comparisons.end(), rows.begin(), rows.end());
}

}  // namespace

std::optional<ThesisC2dResult> thesis_c2d(const PidSpec& s, const PidDesign& d, const ModelAnalysis& model,
                                          double window) {
  if (!s.thesis_c2d) return std::nullopt;
  const ThesisC2dSpec& spec = *s.thesis_c2d;
  ThesisC2dResult r;
  r.spec = spec;
  r.continuous_poles = d.loop.poles;
  const lti::StateSpace Hd = lti::c2d(lti::ss(d.loop.closed_loop), spec.Ts, lti::C2dMethod::kZoh);
  r.H = lti::tf(Hd);
  r.poles = analysis::sort_desc_real(analysis::pole(Hd));
  r.zeros = analysis::zero(r.H);
  r.pole_magnitudes = r.poles.cwiseAbs();
  compare_coefficients(r, "num", spec.num, r.H.num());
  compare_coefficients(r, "den", spec.den, r.H.den());
  // The claim the thesis draws from H(z), checked on the loop the robot would run at its Ts.
  try {
    const design::DigitalController c = digital_controller(d, model, spec.Ts, sim::ComputationDelay::kNone);
    r.sampled = kinds::to_result(sim::sampled_loop(model.sys, c), spec.Ts, sampled_method(s));
  } catch (const NoSolution& e) {
    r.sampled.Ts = spec.Ts;
    r.sampled.method = sampled_method(s);
    r.sampled.realizable = false;
    r.sampled.note = e.what();
    r.sampled.spectral_radius = std::nan("");
  }
  // impulse(Hd) (unit-area pulse u[0] = 1 / Ts) as the free response of [x; u]: from [0; 1 / Ts],
  // x[k+1] = A x[k] + B u[k], u[k+1] = 0, y[k] = C x[k] + D u[k].
  const Eigen::Index nh = Hd.nx();
  Matrix F = Matrix::Zero(nh + 1, nh + 1), Cy(1, nh + 1);
  F.topLeftCorner(nh, nh) = Hd.A();
  F.topRightCorner(nh, 1) = Hd.B();
  Cy << Hd.C(), Hd.D();
  Vector z0 = Vector::Zero(nh + 1);
  z0(nh) = 1.0 / spec.Ts;
  r.impulse = kinds::summarize(F, Cy, z0, window, spec.Ts, {"impulse.theta"}).front();
  return r;
}

}  // namespace motobalance::study
