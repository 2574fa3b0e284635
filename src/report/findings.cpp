// The findings phrased: one function per kind, from the values the study computed.
#include "motobalance/report/findings.hpp"

#include <fmt/format.h>

#include <cmath>

#include "motobalance/core/error.hpp"
#include "motobalance/report/json.hpp"

namespace motobalance::report {

using nlohmann::json;
using study::Finding;
using study::FindingValues;

namespace {

// "a" for a real number (imaginary part below 1e-12 relative), "a + bi" / "a - bi" otherwise, 5
// significant digits.
std::string c(Complex z) {
  if (std::abs(z.imag()) < 1e-12 * std::max(1.0, std::abs(z))) return fmt::format("{:.5g}", z.real());
  return fmt::format("{:.5g} {} {:.5g}i", z.real(), z.imag() < 0 ? "-" : "+", std::abs(z.imag()));
}

// The entries of `items` joined by `separator`.
template <class F>
std::string joined(const std::vector<study::FindingItem>& items, F&& entry, const char* separator = "; ") {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : separator) + entry(item);
  return out;
}

// The worst entry recorded by chapter2.cpp's add_worst under `prefix`, or "" when there is none.
std::string worst(const FindingValues& v, const std::string& prefix) {
  if (!v.has(prefix + ".quantity")) return "";
  return fmt::format("{}: printed {}, computed {:.6g} ({:+.3g} %)", v.text(prefix + ".quantity"),
                     v.text(prefix + ".printed"), v.number(prefix + ".computed"),
                     v.number(prefix + ".percent"));
}

std::string provenance(const FindingValues& v) {
  const std::int64_t appendix_off = v.count("appendix.off");
  return fmt::format(
      "The printed matrices were computed with the appendix .1 parameters (g = 9.80665 m/s^2, "
      "inertias from the geometry: I_w^C = {:.6g}, I_r^B = {:.6g} kg m^2), not with Table 2.1 "
      "(g = 9.81, I_w^C = 8.68e-5, I_r^B = 4.46e-4). Of the entries that depend on g and the "
      "inertias (A(2,1), A(3,1), B), {} of {} differ beyond rounding for Table 2.1 (worst {}); "
      "for appendix .1 {} of {} differ{}, and {} are its values truncated after the printed digits.",
      v.number("I_w_C"), v.number("I_r_B"), v.count("table.off"), v.count("table.count"),
      worst(v, "table.worst"), appendix_off, v.count("appendix.count"),
      appendix_off > 0 ? fmt::format(" (worst {})", worst(v, "appendix.worst")) : "",
      v.count("appendix.truncated"));
}

std::string a33_inconsistent(const FindingValues& v) {
  return fmt::format(
      "The printed A(3,3) = {} contradicts the printed B and A(2,3): the model's structure "
      "gives A(3,3) = -(A_1/I_w^C) A(2,3) and B(3) = -(A_1/I_w^C) B(2), so the printed "
      "B implies A_1/I_w^C = {:.5g} and A(3,3) = {:.5g} (+-{:.1g} from the rounding of "
      "A(2,3)). Table 2.1 gives {:.5g}, appendix .1 gives {:.5g}: the printed value is "
      "{:.2g} % too large in magnitude, beyond any rounding.",
      v.text("printed_A33"), v.number("ratio"), v.number("implied_A33"), v.number("implied_A33_rounding"),
      v.number("table_A33"), v.number("appendix_A33"), v.number("excess_percent"));
}

std::string zero_at_origin(const FindingValues& v) {
  return fmt::format(
      "The numerator of G(s) is b2 s + (a23 b3 - a33 b2). For any parameters the "
      "structure of (2.14) makes a23 b3 = a33 b2, so the exact zero is at s = 0 and the DC "
      "gain is 0 (a constant voltage cannot hold a constant lean: in steady state the wheel "
      "spins at V/K_e and the motor gives no torque). The printed -0.0078 exists only "
      "because the printed A(3,3) is inconsistent: the printed numbers give "
      "a23 b3 - a33 b2 = {:.5g}, while A(3,3) = a23 b3 / b2 = {:.5g} gives 0. For this "
      "robot the computed zero is {:.3g}. This matters for chapter 3: a PID's integrator "
      "at s = 0 meets this zero.",
      v.number("printed_constant"), v.number("consistent_A33"), v.number("zero"));
}

std::string printed_deviations(const FindingValues& v) {
  return fmt::format(
      "for {}: {} of {} values differ beyond the printed rounding (largest relative deviation {}); they "
      "follow from the matrices, see the findings above",
      v.text("robot"), v.count("off"), v.count("count"), worst(v, "worst"));
}

// Where a pole lies relative to the unit circle, as the study classified it.
std::string circle_position(const FindingValues& v) {
  const std::string& circle = v.text("circle");
  if (circle == "on") return "on the unit circle";
  return fmt::format("{} the unit circle (|z| - 1 = {:+.3g})", circle, v.number("abs_z_minus_1"));
}

std::string thesis_c2d(const Finding& f) {
  const FindingValues& v = f.values;
  const std::string near_one = joined(f.items, [](const study::FindingItem& item) {
    const FindingValues& p = item.values;
    return fmt::format("z = {} (|z| = {:.9f}, {}; the image of the continuous pole s = {})",
                       c(p.complex("z")), p.number("abs_z"), circle_position(p), c(p.complex("s")));
  });
  const std::string& thesis = v.text("thesis_verdict");
  std::string text = fmt::format(
      "Eq. {} is c2d(feedback(G, C), {} s, 'zoh'): it samples the continuous closed loop after it was "
      "closed, so every pole is z = e^(s Ts) of a continuous closed-loop pole and |z| < 1 exactly when "
      "Re s < 0. It cannot show a loss of stability by discretization, only the continuous loop's own "
      "stability. Poles with |z| within 1e-3 of 1: {}. ",
      v.text("equation"), v.number("Ts"), near_one.empty() ? "none" : near_one);
  text += fmt::format(
      "The thesis calls this discrete loop {}; its poles make it {}. The loop the robot would run at the "
      "thesis's Ts = {} s (ZOH plant, backward-Euler PID, no delay): {}. ",
      thesis, v.text("c2d_verdict"), v.number("Ts"), sampled_verdict_text(v.loop("sampled")));
  text += v.flag("thesis_holds")
              ? fmt::format("The thesis's conclusion ({}) holds for the sampled-data loop.", thesis)
              : fmt::format("The thesis's conclusion ({}) does not survive the correct analysis ({}).",
                            thesis, analysis::to_string(v.loop("sampled").stability));
  text +=
      fmt::format(" At the study's Ts = {} s: {}; with one sample of delay: {}; Ts_max = {}; with delay, {}.",
                  v.number("study_Ts"), sampled_verdict_text(v.loop("discrete")),
                  sampled_verdict_text(v.loop("discrete_delay1")), ts_max_text(v.loop("discrete")),
                  ts_max_text(v.loop("discrete_delay1")));
  return text;
}

std::string digital_summary(const FindingValues& v) {
  return fmt::format(
      "Of {} designs, {} are stable in continuous time, {} as sampled-data loops at Ts = {} s "
      "(continuous gains, no delay) and {} with one sample of computation delay.",
      v.count("designs"), v.count("continuous_stable"), v.count("sampled_stable"), v.number("Ts"),
      v.count("delay_stable"));
}

// "id (rho = 1.234, Ts_max = ...)" for each lost design.
std::string lost_list(const Finding& f) {
  return joined(f.items, [](const study::FindingItem& item) {
    const study::LoopVerdict& l = item.values.loop("loop");
    return fmt::format("{} (rho = {:.4g}, Ts_max = {})", item.id, l.spectral_radius, ts_max_text(l));
  });
}

std::string beyond_nyquist(const Finding& f) {
  const std::string list = joined(f.items, [](const study::FindingItem& item) {
    return fmt::format("{} ({:.4g} rad/s, |s| Ts = {:.3g})", item.id, item.values.number("fastest_pole"),
                       item.values.number("pole_Ts"));
  });
  return fmt::format(
      "Closed-loop or observer poles beyond the Nyquist frequency pi / Ts = {:.4g} rad/s: at "
      "{:.4g} Hz the continuous gains are no valid approximation of these designs (only a "
      "redesign for the sampled plant can place such poles): {}.",
      f.values.number("nyquist"), f.values.number("sampling_frequency"), list);
}

std::string redesigns(const Finding& f) {
  const FindingValues& v = f.values;
  const std::string fails = joined(f.items, [](const study::FindingItem& item) {
    return fmt::format("{}: {}", item.id, item.values.text("note"));
  });
  return fmt::format(
      "Discrete redesigns at Ts (dlqr with the same Q and R, placement of z = e^(s Ts), "
      "observers and Kalman filters on the ZOH model): {} of {} designed ({} PID/PD designs "
      "have no redesign rule), {} of them stable without delay.{}",
      v.count("redesigned"), v.count("designs"), v.count("pids"), v.count("redesign_stable"),
      fails.empty() ? "" : fmt::format(" Not redesigned: {}.", fails));
}

std::string delay_aware(const Finding& f) {
  const std::string list = joined(f.items, [](const study::FindingItem& item) {
    const study::LoopVerdict& a = item.values.loop("ignoring");
    const study::LoopVerdict& b = item.values.loop("knowing");
    return fmt::format("{}: rho {:.4g} ({}) ignoring the delay, {:.4g} ({}) knowing it", item.id,
                       a.spectral_radius, analysis::to_string(a.stability), b.spectral_radius,
                       analysis::to_string(b.stability));
  });
  return fmt::format(
      "One sample of computation delay, LQR redesigns at Ts = {} s (dlqr, and dlqr on the ZOH model with "
      "the delay as a state): {}.",
      f.values.number("Ts"), list);
}

// The items of `f` whose id starts with `prefix` ("crossing." for crossing.1, crossing.2...).
std::vector<study::FindingItem> items_of(const Finding& f, const std::string& prefix) {
  std::vector<study::FindingItem> out;
  for (const auto& item : f.items)
    if (item.id.rfind(prefix, 0) == 0) out.push_back(item);
  return out;
}

// The complex values `name` of `items`, "a, b + ci, b - ci".
std::string poles(const std::vector<study::FindingItem>& items, const char* name) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + c(item.values.complex(name));
  return out;
}

// A sentence of the design layer, starting with a capital letter and ending with a period.
std::string capitalized(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = static_cast<char>(s[0] - 'a' + 'A');
  if (!s.empty() && s.back() != '.') s += '.';
  return s;
}

std::string ziegler_nichols(const Finding& f) {
  const FindingValues& v = f.values;
  std::string reported;
  for (const char* key : {"Ku", "Pu"}) {
    const std::string name = std::string("printed_") + key;
    if (v.has(name))
      reported += fmt::format("{}{} = {}{}", reported.empty() ? "" : " and ", key, v.text(name),
                              std::string(key) == "Pu" ? " s" : "");
  }
  if (v.has("error")) {
    std::string why = v.text("error");
    if (!why.empty() && why.back() != '.') why += '.';
    return fmt::format("{}Not computed on this model: {}",
                       reported.empty() ? "" : fmt::format("The thesis reports {}. ", reported), why);
  }
  std::string crossings;
  for (const auto& x : items_of(f, "crossing.")) {
    crossings += fmt::format("{}K = {:.6g} at w = {:.5g} rad/s", crossings.empty() ? "" : "; ",
                             x.values.number("gain"), x.values.number("frequency"));
  }
  std::string stabilizing;
  for (const auto& g : items_of(f, "stabilizing.")) {
    stabilizing += fmt::format("{}({:.6g}, {:.6g})", stabilizing.empty() ? "" : ", ",
                               g.values.number("lower"), g.values.number("upper"));
  }
  std::string text = fmt::format(
      "{}Computed exactly on this model (u = -K y): the roots of the proportional loop cross the imaginary "
      "axis at {}; proportional gains that stabilize the loop: {}. {}",
      reported.empty() ? "" : fmt::format("The thesis reports {}. ", reported),
      crossings.empty() ? "no gain" : crossings, stabilizing.empty() ? "none" : stabilizing,
      capitalized(v.text("reason")));
  const auto boundary = items_of(f, "boundary_pole.");
  if (!boundary.empty()) {
    text += fmt::format(" Closed-loop poles at the boundary gain: {}", poles(boundary, "s"));
    if (v.has("boundary_period")) {
      text += fmt::format(
          "; the lightly damped pair has period {:.5g} s, which is what the thesis measured as Pu "
          "from the peaks of an impulse response",
          v.number("boundary_period"));
    }
    text += ".";
  }
  return text;
}

std::string not_stable(const Finding& f) {
  const FindingValues& v = f.values;
  return fmt::format(
      "The closed loop is {}, not stable as the thesis concludes: its rightmost pole is {} (every pole: "
      "{}).{}",
      v.text("stability"), c(v.complex("rightmost")), poles(f.items, "s"),
      v.flag("integrator_meets_zero")
          ? " The pole at s = 0 is the PID's integrator meeting the plant's zero at s = 0 (chapter 2): it "
            "cancels in θ(s), so the angle's impulse response looks settled, but the integrator state and "
            "the wheel speed never return to zero."
          : "");
}

std::string slow_pole(const FindingValues& v) {
  return fmt::format(
      "Stable, but with a slow pole {} (time constant {:.3g} s): the {:g} s window shows a settled "
      "response while this mode has barely started to decay; the robot must stand for minutes.",
      c(v.complex("pole")), v.number("time_constant"), v.number("window"));
}

std::string not_reproduced(const FindingValues& v) {
  const double computed = v.number("worst.computed");
  return fmt::format(
      "{} of {} printed values are not reproduced within rounding; the largest difference is {}: printed "
      "{}, computed {}.",
      v.count("off"), v.count("count"), v.text("worst.quantity"), v.text("worst.printed"),
      std::isfinite(computed) ? fmt::format("{:.6g}", computed) : std::string("none (does not settle)"));
}

std::string final_value_hides_loop(const Finding& f) {
  return fmt::format(
      "{} end within the 2 % band about 0 at the end of the {:g} s window, as the thesis's \"stability at "
      "0\" says, but the loop is {}: the window hides it.",
      joined(
          f.items, [](const study::FindingItem& item) { return item.id; }, ", "),
      f.values.number("window"), f.values.text("stability"));
}

std::string bryson(const Finding& f) {
  const FindingValues& v = f.values;
  if (f.kind == study::FindingKind::kBrysonHandR) {
    return fmt::format(
        "Bryson's rule with these maxima gives Q = diag({:.6g}, {:.6g}, {:.6g}); the thesis computes with "
        "Q = diag({:g}, {:g}, {:g}) (eq. (4.28) rounds it) and an R = {:g} chosen by hand, not by the rule "
        "(§4.5: r is \"reduced\" while Q stays), and so does this study to reproduce it.",
        v.number("rule.Q11"), v.number("rule.Q22"), v.number("rule.Q33"), v.number("Q11"), v.number("Q22"),
        v.number("Q33"), v.number("R"));
  }
  return fmt::format(
      "Bryson's rule with these maxima gives Q = diag({:.6g}, {:.6g}, {:.6g}) and R = {:.6g}; the thesis "
      "computes with Q = diag({:g}, {:g}, {:g}), R = {:g} (eqs. (4.26)-(4.28) round them), and so does this "
      "study to reproduce it.",
      v.number("rule.Q11"), v.number("rule.Q22"), v.number("rule.Q33"), v.number("rule.R"), v.number("Q11"),
      v.number("Q22"), v.number("Q33"), v.number("R"));
}

// The items whose id starts with `prefix` ("L." ...), their values.
std::vector<const FindingValues*> values_of(const Finding& f, const std::string& prefix) {
  std::vector<const FindingValues*> out;
  for (const auto& item : f.items)
    if (item.id.rfind(prefix, 0) == 0) out.push_back(&item.values);
  return out;
}

std::string numbers(const std::vector<const FindingValues*>& items, const char* name) {
  std::string out;
  for (const FindingValues* v : items)
    out += fmt::format("{}{:.6g}", out.empty() ? "" : ", ", v->number(name));
  return out;
}

std::string printed_poles_observer(const Finding& f) {
  const FindingValues& v = f.values;
  std::string poles, rel;
  for (const FindingValues* p : values_of(f, "pole."))
    poles += (poles.empty() ? "" : ", ") + c(p->complex("design"));
  const auto L = values_of(f, "L.");
  for (const FindingValues* x : L)
    rel += fmt::format("{}{:+.2g} %", rel.empty() ? "" : ", ", 100.0 * x->number("relative"));
  const double N = v.number("factor");
  return fmt::format(
      "The thesis placed this observer at its printed poles {} ({:g} x its printed, rounded controller "
      "poles); this design places it at {:g} x the computed controller poles ({}). At the printed "
      "poles L = [{}]{}; at the computed poles L = [{}] ({} relative to the printed-poles L){}.",
      v.text("printed_poles"), N, N, poles, numbers(L, "printed_poles"),
      v.flag("L_reproduced") ? ", which reproduces the printed L: the thesis computed its L this way (the "
                               "table's L rows compare that computation)"
                             : "",
      numbers(L, "design"), rel,
      v.has("theta_min")
          ? fmt::format(", and the impulse response of θ spans [{:.4g}, {:.4g}] rad instead of "
                        "[{:.4g}, {:.4g}] rad at the printed poles",
                        v.number("theta_min"), v.number("theta_max"), v.number("variant_theta_min"),
                        v.number("variant_theta_max"))
          : std::string());
}

std::string printed_poles_not_n_times(const Finding& f) {
  const FindingValues& v = f.values;
  const double N = v.number("factor");
  std::string off;
  for (const FindingValues* x : values_of(f, "off.")) {
    off += fmt::format("{}{} (not {:g} x {} = {})", off.empty() ? "" : "; ", c(x->complex("printed")), N,
                       c(x->complex("controller_pole")), c(x->complex("n_times")));
  }
  return fmt::format(
      "Printed observer poles that are not {:g} x the printed controller poles of {}: {}. With {:g} x the "
      "printed controller poles L would be [{}]{}.",
      N, v.text("controller"), off, N, numbers(values_of(f, "L."), "at_n_times"),
      v.flag("L_reproduced") ? ": the printed L is reproduced with the printed observer poles, so the thesis "
                               "computed with those"
                             : "");
}

json value_json(const study::FindingValue& value) {
  return std::visit(
      [](const auto& x) -> json {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Complex>) {
          return json::array({x.real(), x.imag()});
        } else if constexpr (std::is_same_v<T, study::LoopVerdict>) {
          return loop_verdict_json(x);
        } else {
          return json(x);
        }
      },
      value);
}

json values_json(const FindingValues& v) {
  json j = json::object();
  for (const auto& e : v.entries()) j[e.name] = value_json(e.value);
  return j;
}

}  // namespace

std::string sampled_verdict_text(const study::LoopVerdict& v) {
  if (!v.realizable) return fmt::format("not realizable ({})", v.note);
  return fmt::format("spectral radius {:.6f}, {}", v.spectral_radius, analysis::to_string(v.stability));
}

std::string ts_max_text(const study::LoopVerdict& v) {
  if (!v.Ts_max_searched) return "not searched";
  if (!v.Ts_max) return fmt::format("none (not stable at the smallest period searched, {:g} s)", v.ts_lo);
  if (*v.Ts_max >= v.ts_hi) return fmt::format(">= {:g} s (stable over the whole range searched)", v.ts_hi);
  return fmt::format("{:.4g} s", *v.Ts_max);
}

std::string finding_text(const Finding& f) {
  using K = study::FindingKind;
  switch (f.kind) {
    case K::kText:
      return f.text;
    case K::kPrintedProvenance:
      return provenance(f.values);
    case K::kA33Inconsistent:
      return a33_inconsistent(f.values);
    case K::kZeroAtOrigin:
      return zero_at_origin(f.values);
    case K::kPrintedDeviations:
      return printed_deviations(f.values);
    case K::kKineticEnergyPairing:
      return "The kinetic energy (2.1) pairs m_w with |v_B| and m_r with |v_C|; the pairing of "
             "(2.2) (m_r l_AB^2 + m_w l_AC^2), which (2.6) and (2.14) use, is the right one and is "
             "what this model implements (tests check energy conservation of the nonlinear "
             "equations).";
    case K::kThesisC2d:
      return thesis_c2d(f);
    case K::kDigitalSummary:
      return digital_summary(f.values);
    case K::kLostBySampling:
      return fmt::format("Stable in continuous time but not as digital controllers at Ts = {} s: {}.",
                         f.values.number("Ts"), lost_list(f));
    case K::kLostByDelay:
      return fmt::format(
          "Stable at Ts = {} s without delay but not with one sample of computation delay: {}.",
          f.values.number("Ts"), lost_list(f));
    case K::kBeyondNyquist:
      return beyond_nyquist(f);
    case K::kRedesigns:
      return redesigns(f);
    case K::kDelayAwareRedesigns:
      return delay_aware(f);
    case K::kZieglerNichols:
      return ziegler_nichols(f);
    case K::kNotStable:
      return not_stable(f);
    case K::kSlowPole:
      return slow_pole(f.values);
    case K::kFactorOfTen:
      return fmt::format(
          "{}: printed {}, computed {:.4g}: a factor of ten, most likely a misplaced decimal point in the "
          "thesis.",
          f.values.text("quantity"), f.values.text("printed"), f.values.number("computed"));
    case K::kNotReproduced:
      return not_reproduced(f.values);
    case K::kDegreeCell:
      return fmt::format(
          "The degree cell of {} contradicts its own radian cell: printed {}° beside {} rad = {:.4g}° "
          "({:.4g}° "
          "to {:.4g}° within the radian cell's rounding).",
          f.values.text("quantity"), f.values.text("printed_deg"), f.values.text("printed_rad"),
          f.values.number("rad_in_deg"), f.values.number("deg_lo"), f.values.number("deg_hi"));
    case K::kFinalValueHidesLoop:
      return final_value_hides_loop(f);
    case K::kRiseTimeIsPeakTime:
      return fmt::format(
          "The printed rise time {} s of {} is its peak time ({:.3g} s, the time from 0 to the peak); its "
          "10-90 % rise time is {:.3g} s.",
          f.values.text("printed"), f.values.text("response"), f.values.number("peak_time"),
          f.values.number("rise_time"));
    case K::kBrysonHandR:
    case K::kBrysonRounded:
      return bryson(f);
    case K::kPrintedPolesObserver:
      return printed_poles_observer(f);
    case K::kPrintedPolesNotNTimes:
      return printed_poles_not_n_times(f);
  }
  throw InvalidArgument(fmt::format("finding '{}': unknown kind", f.where));
}

json loop_verdict_json(const study::LoopVerdict& v) {
  return json{{"realizable", v.realizable},
              {"note", v.note},
              {"spectral_radius", v.realizable ? json(v.spectral_radius) : json()},
              {"stability", analysis::to_string(v.stability)},
              {"Ts_max_searched", v.Ts_max_searched},
              {"Ts_max", v.Ts_max ? json(*v.Ts_max) : json()},
              {"ts_lo", v.ts_lo},
              {"ts_hi", v.ts_hi}};
}

json finding_json(const Finding& f) {
  json items = json::array();
  for (const auto& item : f.items)
    items.push_back(json{{"id", item.id}, {"values", values_json(item.values)}});
  return json{
      {"where", f.where}, {"text", finding_text(f)},         {"kind", std::string(study::to_string(f.kind))},
      {"refs", f.refs},   {"values", values_json(f.values)}, {"items", items}};
}

}  // namespace motobalance::report
