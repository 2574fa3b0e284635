// The findings phrased: one overload per kind, from the typed values the study computed; their JSON
// from each kind's field list.
#include "motobalance/report/findings.hpp"

#include <fmt/format.h>

#include <cmath>
#include <type_traits>

#include "motobalance/core/error.hpp"
#include "motobalance/report/json.hpp"

namespace motobalance::report {

using nlohmann::json;
namespace finding = study::finding;

namespace {

// "a" for a real number (imaginary part below 1e-12 relative), "a + bi" / "a - bi" otherwise, 5
// significant digits.
std::string c(Complex z) {
  if (std::abs(z.imag()) < 1e-12 * std::max(1.0, std::abs(z))) return fmt::format("{:.5g}", z.real());
  return fmt::format("{:.5g} {} {:.5g}i", z.real(), z.imag() < 0 ? "-" : "+", std::abs(z.imag()));
}

// The entries of `list`, each as `entry` writes it, joined by `separator`.
template <class T, class F>
std::string joined(const std::vector<T>& list, F&& entry, const char* separator = "; ") {
  std::string out;
  for (const auto& x : list) out += (out.empty() ? "" : separator) + entry(x);
  return out;
}

// The complex numbers of `list`, "a, b + ci, b - ci".
std::string poles(const std::vector<Complex>& list) { return joined(list, c, ", "); }

// The numbers of `list`, "a, b, c" with 6 significant digits.
std::string numbers(const std::vector<double>& list) {
  return joined(
      list, [](double x) { return fmt::format("{:.6g}", x); }, ", ");
}

// The worst entry of a group of printed values, or "" when there is none.
std::string worst(const std::optional<finding::Worst>& w) {
  if (!w) return "";
  return fmt::format("{}: printed {}, computed {:.6g} ({:+.3g} %)", w->quantity, w->printed, w->computed,
                     w->percent);
}

// Where a pole lies relative to the unit circle.
std::string circle_position(const finding::ThesisC2d::NearPole& p) {
  if (p.circle == finding::UnitCircle::kOn) return "on the unit circle";
  return fmt::format("{} the unit circle (|z| - 1 = {:+.3g})", to_string(p.circle), p.abs_z_minus_1);
}

// "id (rho = 1.234, Ts_max = ...)" for each lost design.
std::string lost_list(const std::vector<finding::LostDesign>& designs) {
  return joined(designs, [](const finding::LostDesign& d) {
    return fmt::format("{} (rho = {:.4g}, Ts_max = {})", d.id, d.loop.spectral_radius, ts_max_text(d.loop));
  });
}

// A sentence of the design layer, starting with a capital letter and ending with a period.
std::string capitalized(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = static_cast<char>(s[0] - 'a' + 'A');
  if (!s.empty() && s.back() != '.') s += '.';
  return s;
}

// "The thesis reports Ku = -7760 and Pu = 0.07 s. " for what the study gives of them, or "".
std::string zn_reported(const finding::ZieglerNichols& v) {
  std::string reported;
  if (v.printed_Ku) reported = fmt::format("Ku = {}", *v.printed_Ku);
  if (v.printed_Pu) reported += fmt::format("{}Pu = {} s", reported.empty() ? "" : " and ", *v.printed_Pu);
  return reported.empty() ? "" : fmt::format("The thesis reports {}. ", reported);
}

// The closed-loop poles at the boundary gain, and the period the thesis measured, or "".
std::string zn_boundary(const finding::ZieglerNichols& v) {
  if (v.boundary_poles.empty()) return "";
  std::string text = fmt::format(" Closed-loop poles at the boundary gain: {}", poles(v.boundary_poles));
  if (v.boundary_period) {
    text += fmt::format(
        "; the lightly damped pair has period {:.5g} s, which is what the thesis measured as Pu from the "
        "peaks of an impulse response",
        *v.boundary_period);
  }
  return text + ".";
}

// The sentence on the sampled-data loop at the study's Ts, after §3.2's conclusion.
std::string c2d_at_study_ts(const finding::ThesisC2d& v) {
  return fmt::format(
      " At the study's Ts = {} s: {}; with one sample of delay: {}; Ts_max = {}; with delay, {}.", v.study_Ts,
      sampled_verdict_text(v.discrete), sampled_verdict_text(v.discrete_delay1), ts_max_text(v.discrete),
      ts_max_text(v.discrete_delay1));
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

std::string finding_text(const study::Finding& f) {
  return std::visit([](const auto& v) { return finding_text(v); }, f.data);
}

std::string finding_text(const finding::Text& v) { return v.text; }

std::string finding_text(const finding::PrintedProvenance& v) {
  return fmt::format(
      "The printed matrices were computed with the appendix .1 parameters (g = 9.80665 m/s^2, "
      "inertias from the geometry: I_w^C = {:.6g}, I_r^B = {:.6g} kg m^2), not with Table 2.1 "
      "(g = 9.81, I_w^C = 8.68e-5, I_r^B = 4.46e-4). Of the entries that depend on g and the "
      "inertias (A(2,1), A(3,1), B), {} of {} differ beyond rounding for Table 2.1 (worst {}); "
      "for appendix .1 {} of {} differ{}, and {} are its values truncated after the printed digits.",
      v.I_w_C, v.I_r_B, v.table_off, v.table_count, worst(v.table_worst), v.appendix_off, v.appendix_count,
      v.appendix_off > 0 ? fmt::format(" (worst {})", worst(v.appendix_worst)) : "", v.appendix_truncated);
}

std::string finding_text(const finding::A33Inconsistent& v) {
  return fmt::format(
      "The printed A(3,3) = {} contradicts the printed B and A(2,3): the model's structure "
      "gives A(3,3) = -(A_1/I_w^C) A(2,3) and B(3) = -(A_1/I_w^C) B(2), so the printed "
      "B implies A_1/I_w^C = {:.5g} and A(3,3) = {:.5g} (+-{:.1g} from the rounding of "
      "A(2,3)). Table 2.1 gives {:.5g}, appendix .1 gives {:.5g}: the printed value is "
      "{:.2g} % too large in magnitude, beyond any rounding.",
      v.printed_A33, v.ratio, v.implied_A33, v.implied_A33_rounding, v.table_A33, v.appendix_A33,
      v.excess_percent);
}

std::string finding_text(const finding::ZeroAtOrigin& v) {
  return fmt::format(
      "The numerator of G(s) is b2 s + (a23 b3 - a33 b2). For any parameters the "
      "structure of (2.14) makes a23 b3 = a33 b2, so the exact zero is at s = 0 and the DC "
      "gain is 0 (a constant voltage cannot hold a constant lean: in steady state the wheel "
      "spins at V/K_e and the motor gives no torque). The printed -0.0078 exists only "
      "because the printed A(3,3) is inconsistent: the printed numbers give "
      "a23 b3 - a33 b2 = {:.5g}, while A(3,3) = a23 b3 / b2 = {:.5g} gives 0. For this "
      "robot the computed zero is {:.3g}. This matters for chapter 3: a PID's integrator "
      "at s = 0 meets this zero.",
      v.printed_constant, v.consistent_A33, v.zero);
}

std::string finding_text(const finding::PrintedDeviations& v) {
  return fmt::format(
      "for {}: {} of {} values differ beyond the printed rounding (largest relative deviation {}); they "
      "follow from the matrices, see the findings above",
      v.robot, v.off, v.count, worst(v.worst));
}

std::string finding_text(const finding::KineticEnergyPairing&) {
  return "The kinetic energy (2.1) pairs m_w with |v_B| and m_r with |v_C|; the pairing of "
         "(2.2) (m_r l_AB^2 + m_w l_AC^2), which (2.6) and (2.14) use, is the right one and is "
         "what this model implements (tests check energy conservation of the nonlinear "
         "equations).";
}

std::string finding_text(const finding::ThesisC2d& v) {
  const std::string near_one = joined(v.near_unit_circle, [](const finding::ThesisC2d::NearPole& p) {
    return fmt::format("z = {} (|z| = {:.9f}, {}; the image of the continuous pole s = {})", c(p.z), p.abs_z,
                       circle_position(p), c(p.s));
  });
  const std::string& thesis = v.thesis_verdict;
  std::string text = fmt::format(
      "Eq. {} is c2d(feedback(G, C), {} s, 'zoh'): it samples the continuous closed loop after it was "
      "closed, so every pole is z = e^(s Ts) of a continuous closed-loop pole and |z| < 1 exactly when "
      "Re s < 0. It cannot show a loss of stability by discretization, only the continuous loop's own "
      "stability. Poles with |z| within 1e-3 of 1: {}. ",
      v.equation, v.Ts, near_one.empty() ? "none" : near_one);
  text += fmt::format(
      "The thesis calls this discrete loop {}; its poles make it {}. The loop the robot would run at the "
      "thesis's Ts = {} s (ZOH plant, backward-Euler PID, no delay): {}. ",
      thesis, analysis::to_string(v.c2d_verdict), v.Ts, sampled_verdict_text(v.sampled));
  text += v.thesis_holds
              ? fmt::format("The thesis's conclusion ({}) holds for the sampled-data loop.", thesis)
              : fmt::format("The thesis's conclusion ({}) does not survive the correct analysis ({}).",
                            thesis, analysis::to_string(v.sampled.stability));
  return text + c2d_at_study_ts(v);
}

std::string finding_text(const finding::DigitalSummary& v) {
  return fmt::format(
      "Of {} designs, {} are stable in continuous time, {} as sampled-data loops at Ts = {} s "
      "(continuous gains, no delay) and {} with one sample of computation delay.",
      v.designs, v.continuous_stable, v.sampled_stable, v.Ts, v.delay_stable);
}

std::string finding_text(const finding::LostBySampling& v) {
  return fmt::format("Stable in continuous time but not as digital controllers at Ts = {} s: {}.", v.Ts,
                     lost_list(v.designs));
}

std::string finding_text(const finding::LostByDelay& v) {
  return fmt::format("Stable at Ts = {} s without delay but not with one sample of computation delay: {}.",
                     v.Ts, lost_list(v.designs));
}

std::string finding_text(const finding::BeyondNyquist& v) {
  const std::string list = joined(v.designs, [](const finding::BeyondNyquist::Design& d) {
    return fmt::format("{} ({:.4g} rad/s, |s| Ts = {:.3g})", d.id, d.fastest_pole, d.pole_Ts);
  });
  return fmt::format(
      "Closed-loop or observer poles beyond the Nyquist frequency pi / Ts = {:.4g} rad/s: at "
      "{:.4g} Hz the continuous gains are no valid approximation of these designs (only a "
      "redesign for the sampled plant can place such poles): {}.",
      v.nyquist, v.sampling_frequency, list);
}

std::string finding_text(const finding::Redesigns& v) {
  const std::string fails = joined(v.not_redesigned, [](const finding::Redesigns::NotRedesigned& d) {
    return fmt::format("{}: {}", d.id, d.note);
  });
  return fmt::format(
      "Discrete redesigns at Ts (dlqr with the same Q and R, placement of z = e^(s Ts), "
      "observers and Kalman filters on the ZOH model): {} of {} designed ({} PID/PD designs "
      "have no redesign rule), {} of them stable without delay.{}",
      v.redesigned, v.designs, v.pids, v.redesign_stable,
      fails.empty() ? "" : fmt::format(" Not redesigned: {}.", fails));
}

std::string finding_text(const finding::DelayAwareRedesigns& v) {
  const std::string list = joined(v.designs, [](const finding::DelayAwareRedesigns::Design& d) {
    return fmt::format("{}: rho {:.4g} ({}) ignoring the delay, {:.4g} ({}) knowing it", d.id,
                       d.ignoring.spectral_radius, analysis::to_string(d.ignoring.stability),
                       d.knowing.spectral_radius, analysis::to_string(d.knowing.stability));
  });
  return fmt::format(
      "One sample of computation delay, LQR redesigns at Ts = {} s (dlqr, and dlqr on the ZOH model with "
      "the delay as a state): {}.",
      v.Ts, list);
}

std::string finding_text(const finding::ZieglerNichols& v) {
  if (v.error) {
    std::string why = *v.error;
    if (!why.empty() && why.back() != '.') why += '.';
    return fmt::format("{}Not computed on this model: {}", zn_reported(v), why);
  }
  const std::string crossings = joined(v.crossings, [](const finding::ZieglerNichols::Crossing& x) {
    return fmt::format("K = {:.6g} at w = {:.5g} rad/s", x.gain, x.frequency);
  });
  const std::string stabilizing = joined(
      v.stabilizing,
      [](const finding::ZieglerNichols::Interval& g) {
        return fmt::format("({:.6g}, {:.6g})", g.lower, g.upper);
      },
      ", ");
  return fmt::format(
             "{}Computed exactly on this model (u = -K y): the roots of the proportional loop cross the "
             "imaginary axis at {}; proportional gains that stabilize the loop: {}. {}",
             zn_reported(v), crossings.empty() ? "no gain" : crossings,
             stabilizing.empty() ? "none" : stabilizing, capitalized(v.reason)) +
         zn_boundary(v);
}

std::string finding_text(const finding::NotStable& v) {
  return fmt::format(
      "The closed loop is {}, not stable as the thesis concludes: its rightmost pole is {} (every pole: "
      "{}).{}",
      analysis::to_string(v.stability), c(v.rightmost), poles(v.poles),
      v.integrator_meets_zero
          ? " The pole at s = 0 is the PID's integrator meeting the plant's zero at s = 0 (chapter 2): it "
            "cancels in θ(s), so the angle's impulse response looks settled, but the integrator state and "
            "the wheel speed never return to zero."
          : "");
}

std::string finding_text(const finding::SlowPole& v) {
  return fmt::format(
      "Stable, but with a slow pole {} (time constant {:.3g} s): the {:g} s window shows a settled "
      "response while this mode has barely started to decay; the robot must stand for minutes.",
      c(v.pole), v.time_constant, v.window);
}

std::string finding_text(const finding::FactorOfTen& v) {
  return fmt::format(
      "{}: printed {}, computed {:.4g}: a factor of ten, most likely a misplaced decimal point in the "
      "thesis.",
      v.quantity, v.printed, v.computed);
}

std::string finding_text(const finding::NotReproduced& v) {
  return fmt::format(
      "{} of {} printed values are not reproduced within rounding; the largest difference is {}: printed "
      "{}, computed {}.",
      v.off, v.count, v.worst_quantity, v.worst_printed,
      std::isfinite(v.worst_computed) ? fmt::format("{:.6g}", v.worst_computed)
                                      : std::string("none (does not settle)"));
}

std::string finding_text(const finding::DegreeCell& v) {
  return fmt::format(
      "The degree cell of {} contradicts its own radian cell: printed {}° beside {} rad = {:.4g}° ({:.4g}° "
      "to {:.4g}° within the radian cell's rounding).",
      v.quantity, v.printed_deg, v.printed_rad, v.rad_in_deg, v.deg_lo, v.deg_hi);
}

std::string finding_text(const finding::FinalValueHidesLoop& v) {
  return fmt::format(
      "{} end within the 2 % band about 0 at the end of the {:g} s window, as the thesis's \"stability at "
      "0\" says, but the loop is {}: the window hides it.",
      joined(
          v.responses, [](const std::string& r) { return r; }, ", "),
      v.window, analysis::to_string(v.stability));
}

std::string finding_text(const finding::RiseTimeIsPeakTime& v) {
  return fmt::format(
      "The printed rise time {} s of {} is its peak time ({:.3g} s, the time from 0 to the peak); its "
      "10-90 % rise time is {:.3g} s.",
      v.printed, v.response, v.peak_time, v.rise_time);
}

std::string finding_text(const finding::BrysonHandR& v) {
  return fmt::format(
      "Bryson's rule with these maxima gives Q = diag({:.6g}, {:.6g}, {:.6g}); the thesis computes with "
      "Q = diag({:g}, {:g}, {:g}) (eq. (4.28) rounds it) and an R = {:g} chosen by hand, not by the rule "
      "(§4.5: r is \"reduced\" while Q stays), and so does this study to reproduce it.",
      v.rule_Q[0], v.rule_Q[1], v.rule_Q[2], v.Q[0], v.Q[1], v.Q[2], v.R);
}

std::string finding_text(const finding::BrysonRounded& v) {
  return fmt::format(
      "Bryson's rule with these maxima gives Q = diag({:.6g}, {:.6g}, {:.6g}) and R = {:.6g}; the thesis "
      "computes with Q = diag({:g}, {:g}, {:g}), R = {:g} (eqs. (4.26)-(4.28) round them), and so does this "
      "study to reproduce it.",
      v.rule_Q[0], v.rule_Q[1], v.rule_Q[2], v.rule_R, v.Q[0], v.Q[1], v.Q[2], v.R);
}

std::string finding_text(const finding::PrintedPolesObserver& v) {
  std::vector<double> at_printed, design;
  for (const auto& x : v.L) at_printed.push_back(x.printed_poles), design.push_back(x.design);
  const std::string rel = joined(
      v.L,
      [](const finding::PrintedPolesObserver::Gain& x) {
        return fmt::format("{:+.2g} %", 100.0 * x.relative);
      },
      ", ");
  const double N = v.factor;
  return fmt::format(
      "The thesis placed this observer at its printed poles {} ({:g} x its printed, rounded controller "
      "poles); this design places it at {:g} x the computed controller poles ({}). At the printed "
      "poles L = [{}]{}; at the computed poles L = [{}] ({} relative to the printed-poles L){}.",
      v.printed_poles, N, N, poles(v.poles), numbers(at_printed),
      v.L_reproduced ? ", which reproduces the printed L: the thesis computed its L this way (the "
                       "table's L rows compare that computation)"
                     : "",
      numbers(design), rel,
      v.theta ? fmt::format(", and the impulse response of θ spans [{:.4g}, {:.4g}] rad instead of "
                            "[{:.4g}, {:.4g}] rad at the printed poles",
                            v.theta->theta_min, v.theta->theta_max, v.theta->variant_theta_min,
                            v.theta->variant_theta_max)
              : std::string());
}

std::string finding_text(const finding::PrintedPolesNotNTimes& v) {
  const double N = v.factor;
  const std::string off = joined(v.off, [N](const finding::PrintedPolesNotNTimes::Off& x) {
    return fmt::format("{} (not {:g} x {} = {})", c(x.printed), N, c(x.controller_pole), c(x.n_times));
  });
  return fmt::format(
      "Printed observer poles that are not {:g} x the printed controller poles of {}: {}. With {:g} x the "
      "printed controller poles L would be [{}]{}.",
      N, v.controller, off, N, numbers(v.L_at_n_times),
      v.L_reproduced ? ": the printed L is reproduced with the printed observer poles, so the thesis "
                       "computed with those"
                     : "");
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

namespace {

template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

// The value of a field as JSON, by its exact C++ type: a count, a number (null when not finite), a
// complex number [re, im], a text, a yes/no or a loop verdict. Any other type does not compile.
template <class T>
json value_json(const T& v) {
  if constexpr (std::is_same_v<T, std::int64_t> || std::is_same_v<T, double> || std::is_same_v<T, bool> ||
                std::is_same_v<T, std::string>) {
    return json(v);
  } else if constexpr (std::is_same_v<T, Complex>) {
    return json::array({v.real(), v.imag()});
  } else if constexpr (std::is_same_v<T, study::LoopVerdict>) {
    return loop_verdict_json(v);
  } else {
    static_assert(!std::is_same_v<T, T>, "a finding's value is a count, number, complex, text, flag or loop");
  }
}

// The visitor a kind's `fields` calls: each value into a JSON object under its name (a name given
// twice is a mistake in the kind's field list).
struct ValuesJson {
  json j = json::object();
  template <class T>
  void operator()(std::string_view name, const T& v) {
    if constexpr (IsOptional<T>::value) {
      if (v) (*this)(name, *v);
    } else {
      const auto [at, added] = j.emplace(std::string(name), value_json(v));
      if (!added) throw InvalidArgument(fmt::format("finding value '{}' is given twice", name));
    }
  }
};

// The visitor a kind's `items` calls: each item {id, values}.
struct ItemsJson {
  json j = json::array();
  template <class F>
  void operator()(const std::string& id, F&& fields) {
    ValuesJson values;
    fields(values);
    j.push_back(json{{"id", id}, {"values", std::move(values.j)}});
  }
};

}  // namespace

json finding_json(const study::Finding& f) {
  ValuesJson values;
  ItemsJson items;
  std::visit(
      [&](const auto& v) {
        v.fields(values);
        if constexpr (requires { v.items(items); }) v.items(items);
      },
      f.data);
  return json{{"where", f.where}, {"text", finding_text(f)},       {"kind", std::string(f.kind())},
              {"refs", f.refs},   {"values", std::move(values.j)}, {"items", std::move(items.j)}};
}

}  // namespace motobalance::report
