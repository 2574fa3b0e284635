// What the study found where the thesis does not hold, as data: one struct per kind of finding
// (namespace finding), with the numbers it rests on as typed members, and the thesis's equations and
// tables it concerns. The study computes them; report::finding_text phrases each kind (one overload
// per struct) and report::finding_json writes each from its own field list, so a value renamed or
// retyped here fails to compile where it is made, phrased and written.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "motobalance/analysis/stability.hpp"
#include "motobalance/core/types.hpp"

namespace motobalance::study {

/// A sampled-data loop as a finding records it: its verdict and its Ts_max search (the numbers of
/// a study::SampledResult without its poles and responses; study::loop_verdict makes it).
struct LoopVerdict {
  bool realizable = true;
  std::string note;  ///< why it is not realizable
  double spectral_radius = 0;
  analysis::Stability stability = analysis::Stability::kUnstable;
  bool Ts_max_searched = false;
  std::optional<double> Ts_max;  ///< the largest stable period found (ts_hi: the whole range)
  double ts_lo = 0, ts_hi = 0;   ///< the range searched
};

/// The kinds of finding, one struct each. Every kind has
/// - `kId`, its stable id ("chapter2.provenance", "digital.summary"...), as JSON writes it;
/// - `fields(f)`, which calls f(name, value) for each of its values under the name JSON gives it,
///   a value being a count (std::int64_t), a number (double, SI units where it has one), a
///   complex number (a pole or zero), a text (std::string: a design id, a value as printed, a
///   verdict word), a yes/no (bool) or a LoopVerdict; a std::optional of one is left out when
///   empty;
/// - when it lists items (a design, a pole), `items(g)`, which calls g(id, fields) for each, in
///   order, `fields` being a callable that takes f as above.
/// The function that makes a kind is in src/study/chapter2.cpp, src/study/digital_findings.cpp or
/// src/study/design_findings.cpp; its phrasing is report::finding_text.
namespace finding {

/// The item id "<prefix><n>" of the n-th entry of a list ("crossing.1", "z3").
inline std::string item_id(const char* prefix, std::size_t n) { return prefix + std::to_string(n); }

/// A sentence written by the study, carried as it is.
struct Text {
  static constexpr std::string_view kId = "text";
  std::string text{};
  template <class F>
  void fields(F&&) const {}
};

/// The entry of a group of printed values that deviates most (relative to its printed value)
/// beyond rounding.
struct Worst {
  std::string quantity{};
  std::string printed{};  ///< as printed
  double computed = 0;
  double percent = 0;  ///< signed: positive when the computed value is larger in magnitude
  /// The values under "<prefix>quantity", "<prefix>printed"...
  template <class F>
  void fields(F&& f, const std::string& prefix) const {
    f(prefix + "quantity", quantity);
    f(prefix + "printed", printed);
    f(prefix + "computed", computed);
    f(prefix + "percent", percent);
  }
};

/// Which parameters the printed appendix .2 matrices come from: of the entries that depend on g
/// and the inertias (A(2,1), A(3,1), B), how many are beyond rounding with Table 2.1 ("table") and
/// with appendix .1 ("appendix"), and the worst of each.
struct PrintedProvenance {
  static constexpr std::string_view kId = "chapter2.provenance";
  double I_w_C = 0, I_r_B = 0;  ///< appendix .1's inertias, kg m^2
  std::int64_t table_off = 0, table_count = 0;
  std::optional<Worst> table_worst{};  ///< none when every entry is within rounding
  std::int64_t appendix_off = 0, appendix_count = 0;
  std::optional<Worst> appendix_worst{};
  std::int64_t appendix_truncated = 0;  ///< entries that are appendix .1's values truncated
  template <class F>
  void fields(F&& f) const {
    f("I_w_C", I_w_C);
    f("I_r_B", I_r_B);
    f("table.off", table_off);
    f("table.count", table_count);
    if (table_worst) table_worst->fields(f, "table.worst.");
    f("appendix.off", appendix_off);
    f("appendix.count", appendix_count);
    if (appendix_worst) appendix_worst->fields(f, "appendix.worst.");
    f("appendix.truncated", appendix_truncated);
  }
};

/// The printed A(3,3) against the printed B and A(2,3).
struct A33Inconsistent {
  static constexpr std::string_view kId = "chapter2.a33_inconsistent";
  std::string printed_A33{};  ///< as printed
  double ratio = 0;           ///< A_1 / I_w^C as the printed B implies it
  double implied_A33 = 0, implied_A33_rounding = 0;
  double table_A33 = 0, appendix_A33 = 0;
  double excess_percent = 0;  ///< how much the printed value is too large in magnitude, %
  template <class F>
  void fields(F&& f) const {
    f("printed_A33", printed_A33);
    f("ratio", ratio);
    f("implied_A33", implied_A33);
    f("implied_A33_rounding", implied_A33_rounding);
    f("table_A33", table_A33);
    f("appendix_A33", appendix_A33);
    f("excess_percent", excess_percent);
  }
};

/// The printed zero -0.0078 against the structural zero at s = 0.
struct ZeroAtOrigin {
  static constexpr std::string_view kId = "chapter2.zero_at_origin";
  double printed_constant = 0;  ///< a23 b3 - a33 b2 from the printed numbers
  double consistent_A33 = 0;    ///< a23 b3 / b2
  double zero = 0;              ///< this robot's computed zero
  template <class F>
  void fields(F&& f) const {
    f("printed_constant", printed_constant);
    f("consistent_A33", consistent_A33);
    f("zero", zero);
  }
};

/// A printed group with values beyond rounding.
struct PrintedDeviations {
  static constexpr std::string_view kId = "chapter2.printed_deviations";
  std::string group{};  ///< the comparison group's id
  std::string robot{};
  std::int64_t off = 0, count = 0;
  std::optional<Worst> worst{};
  template <class F>
  void fields(F&& f) const {
    f("group", group);
    f("robot", robot);
    f("off", off);
    f("count", count);
    if (worst) worst->fields(f, "worst.");
  }
};

/// The mass pairing of (2.1) against (2.2): a statement without numbers.
struct KineticEnergyPairing {
  static constexpr std::string_view kId = "chapter2.kinetic_energy_pairing";
  template <class F>
  void fields(F&&) const {}
};

/// Where a pole lies relative to the unit circle (on it: within analysis::kStabilityTolerance).
enum class UnitCircle { kOn, kInside, kOutside };
/// "on", "inside", "outside".
std::string to_string(UnitCircle c);

/// §3.2's c2d(feedback(G, C)) against the sampled-data loop.
struct ThesisC2d {
  static constexpr std::string_view kId = "digital.thesis_c2d";
  /// A pole of the thesis's H(z) within 1e-3 of the unit circle.
  struct NearPole {
    std::size_t index = 0;  ///< its place among the poles of H(z), from 1
    Complex z{};
    double abs_z = 0, abs_z_minus_1 = 0;
    UnitCircle circle = UnitCircle::kOn;
    Complex s{};  ///< the continuous closed-loop pole it is the image of, z = e^(s Ts)
  };
  std::string equation{};
  double Ts = 0;                                                     ///< the thesis's
  std::string thesis_verdict{};                                      ///< the thesis's word
  analysis::Stability c2d_verdict = analysis::Stability::kUnstable;  ///< what the poles of H(z) make it
  LoopVerdict sampled{};      ///< the loop the robot would run at the thesis's Ts
  bool thesis_holds = false;  ///< the thesis's word is the sampled loop's
  double study_Ts = 0;
  LoopVerdict discrete{}, discrete_delay1{};  ///< at the study's Ts, without and with one sample of delay
  std::vector<NearPole> near_unit_circle{};
  template <class F>
  void fields(F&& f) const {
    f("equation", equation);
    f("Ts", Ts);
    f("thesis_verdict", thesis_verdict);
    f("c2d_verdict", analysis::to_string(c2d_verdict));
    f("sampled", sampled);
    f("thesis_holds", thesis_holds);
    f("study_Ts", study_Ts);
    f("discrete", discrete);
    f("discrete_delay1", discrete_delay1);
  }
  template <class G>
  void items(G&& g) const {
    for (const NearPole& p : near_unit_circle) {
      g(item_id("z", p.index), [&](auto&& f) {
        f("z", p.z);
        f("abs_z", p.abs_z);
        f("abs_z_minus_1", p.abs_z_minus_1);
        f("circle", to_string(p.circle));
        f("s", p.s);
      });
    }
  }
};

/// How many designs are stable continuous, sampled, with delay.
struct DigitalSummary {
  static constexpr std::string_view kId = "digital.summary";
  double Ts = 0;
  std::int64_t designs = 0, continuous_stable = 0, sampled_stable = 0, delay_stable = 0;
  template <class F>
  void fields(F&& f) const {
    f("Ts", Ts);
    f("designs", designs);
    f("continuous_stable", continuous_stable);
    f("sampled_stable", sampled_stable);
    f("delay_stable", delay_stable);
  }
};

/// A design and the verdict on the loop it loses.
struct LostDesign {
  std::string id{};
  LoopVerdict loop{};
};

/// Stable continuous designs unstable as digital controllers (the loop without delay).
struct LostBySampling {
  static constexpr std::string_view kId = "digital.lost_by_sampling";
  double Ts = 0;
  std::vector<LostDesign> designs{};
  template <class F>
  void fields(F&& f) const {
    f("Ts", Ts);
  }
  template <class G>
  void items(G&& g) const {
    for (const LostDesign& d : designs) g(d.id, [&](auto&& f) { f("loop", d.loop); });
  }
};

/// Designs stable at Ts without delay, unstable with one sample (the loop with delay).
struct LostByDelay {
  static constexpr std::string_view kId = "digital.lost_by_delay";
  double Ts = 0;
  std::vector<LostDesign> designs{};
  template <class F>
  void fields(F&& f) const {
    f("Ts", Ts);
  }
  template <class G>
  void items(G&& g) const {
    for (const LostDesign& d : designs) g(d.id, [&](auto&& f) { f("loop", d.loop); });
  }
};

/// Designs with poles beyond pi / Ts.
struct BeyondNyquist {
  static constexpr std::string_view kId = "digital.beyond_nyquist";
  struct Design {
    std::string id{};
    double fastest_pole = 0;  ///< rad/s
    double pole_Ts = 0;       ///< |s| Ts
  };
  double Ts = 0;
  double nyquist = 0;  ///< pi / Ts, rad/s
  double sampling_frequency = 0;
  std::vector<Design> designs{};
  template <class F>
  void fields(F&& f) const {
    f("Ts", Ts);
    f("nyquist", nyquist);
    f("sampling_frequency", sampling_frequency);
  }
  template <class G>
  void items(G&& g) const {
    for (const Design& d : designs) {
      g(d.id, [&](auto&& f) {
        f("fastest_pole", d.fastest_pole);
        f("pole_Ts", d.pole_Ts);
      });
    }
  }
};

/// The discrete redesigns at Ts.
struct Redesigns {
  static constexpr std::string_view kId = "digital.redesigns";
  /// A design that has no redesign, and why.
  struct NotRedesigned {
    std::string id{};
    std::string note{};
  };
  double Ts = 0;
  std::int64_t designs = 0, redesigned = 0, pids = 0, redesign_stable = 0;
  std::vector<NotRedesigned> not_redesigned{};
  template <class F>
  void fields(F&& f) const {
    f("Ts", Ts);
    f("designs", designs);
    f("redesigned", redesigned);
    f("pids", pids);
    f("redesign_stable", redesign_stable);
  }
  template <class G>
  void items(G&& g) const {
    for (const NotRedesigned& d : not_redesigned) g(d.id, [&](auto&& f) { f("note", d.note); });
  }
};

/// LQR redesigns ignoring and knowing one sample of delay.
struct DelayAwareRedesigns {
  static constexpr std::string_view kId = "digital.delay_aware_redesigns";
  struct Design {
    std::string id{};
    LoopVerdict ignoring{}, knowing{};  ///< the loop with one sample of delay
  };
  double Ts = 0;
  std::vector<Design> designs{};
  template <class F>
  void fields(F&& f) const {
    f("Ts", Ts);
  }
  template <class G>
  void items(G&& g) const {
    for (const Design& d : designs) {
      g(d.id, [&](auto&& f) {
        f("ignoring", d.ignoring);
        f("knowing", d.knowing);
      });
    }
  }
};

/// §3.1.2's Ku and Pu against the exact crossings of the proportional loop.
struct ZieglerNichols {
  static constexpr std::string_view kId = "design.ziegler_nichols";
  /// A gain at which a root of the proportional loop is on the imaginary axis, at `frequency` rad/s.
  struct Crossing {
    double gain = 0, frequency = 0;
  };
  /// A stabilizing gain interval (+-inf at its open ends, null in JSON).
  struct Interval {
    double lower = 0, upper = 0;
  };
  std::optional<std::string> printed_Ku{}, printed_Pu{};  ///< as printed, when the study gives them
  std::string reason{};                                   ///< the design layer's words on Ku and Pu
  std::optional<std::string> error{};       ///< why the step could not run on this model, only then
  std::optional<double> boundary_period{};  ///< the lightly damped pair's period at the boundary gain
  std::vector<Crossing> crossings{};
  std::vector<Interval> stabilizing{};
  std::vector<Complex> boundary_poles{};  ///< the closed-loop poles at Ku
  template <class F>
  void fields(F&& f) const {
    f("printed_Ku", printed_Ku);
    f("printed_Pu", printed_Pu);
    f("reason", reason);
    f("error", error);
    f("boundary_period", boundary_period);
  }
  template <class G>
  void items(G&& g) const {
    for (std::size_t i = 0; i < crossings.size(); ++i) {
      g(item_id("crossing.", i + 1), [&](auto&& f) {
        f("gain", crossings[i].gain);
        f("frequency", crossings[i].frequency);
      });
    }
    for (std::size_t i = 0; i < stabilizing.size(); ++i) {
      g(item_id("stabilizing.", i + 1), [&](auto&& f) {
        f("lower", stabilizing[i].lower);
        f("upper", stabilizing[i].upper);
      });
    }
    for (std::size_t i = 0; i < boundary_poles.size(); ++i)
      g(item_id("boundary_pole.", i + 1), [&](auto&& f) { f("s", boundary_poles[i]); });
  }
};

/// A design the thesis calls stable whose closed loop is not.
struct NotStable {
  static constexpr std::string_view kId = "design.not_stable";
  analysis::Stability stability = analysis::Stability::kUnstable;
  Complex rightmost{};                 ///< the pole with the largest real part
  bool integrator_meets_zero = false;  ///< a PID's integrator at s = 0 on the plant's zero at s = 0
  std::vector<Complex> poles{};        ///< every closed-loop pole
  template <class F>
  void fields(F&& f) const {
    f("stability", analysis::to_string(stability));
    f("rightmost", rightmost);
    f("integrator_meets_zero", integrator_meets_zero);
  }
  template <class G>
  void items(G&& g) const {
    for (std::size_t i = 0; i < poles.size(); ++i)
      g(item_id("p", i + 1), [&](auto&& f) { f("s", poles[i]); });
  }
};

/// A stable design with a pole slower than its response window shows.
struct SlowPole {
  static constexpr std::string_view kId = "design.slow_pole";
  Complex pole{};
  double time_constant = 0;  ///< 1 / |Re|, s
  double window = 0;         ///< s
  template <class F>
  void fields(F&& f) const {
    f("pole", pole);
    f("time_constant", time_constant);
    f("window", window);
  }
};

/// A printed value ten times (or a tenth of) the computed one.
struct FactorOfTen {
  static constexpr std::string_view kId = "design.factor_of_ten";
  std::string quantity{};
  std::string printed{};  ///< as printed
  double computed = 0;
  double ratio = 0;  ///< computed / printed
  template <class F>
  void fields(F&& f) const {
    f("quantity", quantity);
    f("printed", printed);
    f("computed", computed);
    f("ratio", ratio);
  }
};

/// How many printed values of a design are beyond rounding, and the worst.
struct NotReproduced {
  static constexpr std::string_view kId = "design.not_reproduced";
  std::int64_t off = 0, count = 0;
  std::string worst_quantity{};
  std::string worst_printed{};  ///< as printed
  double worst_computed = 0;    ///< NaN when the metric does not exist (a response that does not settle)
  template <class F>
  void fields(F&& f) const {
    f("off", off);
    f("count", count);
    f("worst.quantity", worst_quantity);
    f("worst.printed", worst_printed);
    f("worst.computed", worst_computed);
  }
};

/// A degree cell that contradicts the radian cell of the same metric.
struct DegreeCell {
  static constexpr std::string_view kId = "design.degree_cell";
  std::string quantity{};                    ///< the radian cell's key
  std::string printed_deg{}, printed_rad{};  ///< as printed
  double rad_in_deg = 0;                     ///< the radian cell in degrees
  double deg_lo = 0, deg_hi = 0;             ///< its rounding interval in degrees
  template <class F>
  void fields(F&& f) const {
    f("quantity", quantity);
    f("printed_deg", printed_deg);
    f("printed_rad", printed_rad);
    f("rad_in_deg", rad_in_deg);
    f("deg_lo", deg_lo);
    f("deg_hi", deg_hi);
  }
};

/// Responses ending near 0 in the window of a loop that is not stable.
struct FinalValueHidesLoop {
  static constexpr std::string_view kId = "design.final_value_hides_loop";
  double window = 0;  ///< s
  analysis::Stability stability = analysis::Stability::kUnstable;
  std::vector<std::string> responses{};  ///< those that end within the 2 % band (items without values)
  template <class F>
  void fields(F&& f) const {
    f("window", window);
    f("stability", analysis::to_string(stability));
  }
  template <class G>
  void items(G&& g) const {
    for (const std::string& r : responses) g(r, [](auto&&) {});
  }
};

/// A printed rise time that is the response's peak time.
struct RiseTimeIsPeakTime {
  static constexpr std::string_view kId = "design.rise_time_is_peak_time";
  std::string response{};
  std::string printed{};  ///< as printed
  double peak_time = 0;
  double rise_time = 0;  ///< the 10-90 % one
  template <class F>
  void fields(F&& f) const {
    f("response", response);
    f("printed", printed);
    f("peak_time", peak_time);
    f("rise_time", rise_time);
  }
};

/// The diagonal of a 3 x 3 weight as "<prefix>Q11", "<prefix>Q22", "<prefix>Q33".
template <class F>
void diagonal_fields(F&& f, const std::string& prefix, const std::array<double, 3>& q) {
  f(prefix + "Q11", q[0]);
  f(prefix + "Q22", q[1]);
  f(prefix + "Q33", q[2]);
}

/// Bryson's Q with an R chosen by hand (§4.5).
struct BrysonHandR {
  static constexpr std::string_view kId = "design.bryson_hand_r";
  std::array<double, 3> rule_Q{};  ///< the diagonal of Bryson's Q
  std::array<double, 3> Q{};       ///< the diagonal of the Q used
  double R = 0;                    ///< the R used
  template <class F>
  void fields(F&& f) const {
    diagonal_fields(f, "rule.", rule_Q);
    diagonal_fields(f, "", Q);
    f("R", R);
  }
};

/// Bryson's Q and R against the rounded weights the thesis uses.
struct BrysonRounded {
  static constexpr std::string_view kId = "design.bryson_rounded";
  std::array<double, 3> rule_Q{};
  double rule_R = 0;
  std::array<double, 3> Q{};
  double R = 0;
  template <class F>
  void fields(F&& f) const {
    diagonal_fields(f, "rule.", rule_Q);
    f("rule.R", rule_R);
    diagonal_fields(f, "", Q);
    f("R", R);
  }
};

/// The design's observer beside the thesis's, at its printed poles (Tables 4.12, 4.14).
struct PrintedPolesObserver {
  static constexpr std::string_view kId = "design.printed_poles_observer";
  /// The span of the impulse response of θ, of the design and at the printed poles.
  struct ThetaSpan {
    double theta_min = 0, theta_max = 0;
    double variant_theta_min = 0, variant_theta_max = 0;
  };
  /// One entry of L at the printed poles and of the design.
  struct Gain {
    double printed_poles = 0, design = 0;
    double relative = 0;  ///< design / printed_poles - 1
  };
  double factor = 0;                 ///< N: observer poles N x the controller poles
  std::string printed_poles{};       ///< as printed
  bool L_reproduced = false;         ///< the L rows, at the printed poles, within rounding
  std::optional<ThetaSpan> theta{};  ///< when the design has an impulse response of θ
  std::vector<Complex> poles{};      ///< the design's observer poles
  std::vector<Gain> L{};
  template <class F>
  void fields(F&& f) const {
    f("factor", factor);
    f("printed_poles", printed_poles);
    f("L_reproduced", L_reproduced);
    if (theta) {
      f("theta_min", theta->theta_min);
      f("theta_max", theta->theta_max);
      f("variant_theta_min", theta->variant_theta_min);
      f("variant_theta_max", theta->variant_theta_max);
    }
  }
  template <class G>
  void items(G&& g) const {
    for (std::size_t i = 0; i < poles.size(); ++i)
      g(item_id("pole.", i + 1), [&](auto&& f) { f("design", poles[i]); });
    for (std::size_t i = 0; i < L.size(); ++i) {
      g(item_id("L.", i + 1), [&](auto&& f) {
        f("printed_poles", L[i].printed_poles);
        f("design", L[i].design);
        f("relative", L[i].relative);
      });
    }
  }
};

/// Printed observer poles that are not N x the printed controller poles (Table 4.14).
struct PrintedPolesNotNTimes {
  static constexpr std::string_view kId = "design.printed_poles_not_n_times";
  /// A printed observer pole that is not N x the nearest printed controller pole.
  struct Off {
    std::size_t index = 0;  ///< its place among the printed observer poles, from 1
    Complex printed{}, controller_pole{}, n_times{};
  };
  double factor = 0;
  std::string controller{};  ///< the controller design's id
  bool L_reproduced = false;
  std::vector<Off> off{};
  std::vector<double> L_at_n_times{};  ///< L with N x the printed controller poles
  template <class F>
  void fields(F&& f) const {
    f("factor", factor);
    f("controller", controller);
    f("L_reproduced", L_reproduced);
  }
  template <class G>
  void items(G&& g) const {
    for (const Off& x : off) {
      g(item_id("off.", x.index), [&](auto&& f) {
        f("printed", x.printed);
        f("controller_pole", x.controller_pole);
        f("n_times", x.n_times);
      });
    }
    for (std::size_t i = 0; i < L_at_n_times.size(); ++i)
      g(item_id("L.", i + 1), [&](auto&& f) { f("at_n_times", L_at_n_times[i]); });
  }
};

}  // namespace finding

/// The data of a finding: one of the kinds. The set is closed: a kind added here must be phrased
/// (report::finding_text) before anything compiles.
using FindingData =
    std::variant<finding::Text, finding::PrintedProvenance, finding::A33Inconsistent, finding::ZeroAtOrigin,
                 finding::PrintedDeviations, finding::KineticEnergyPairing, finding::ThesisC2d,
                 finding::DigitalSummary, finding::LostBySampling, finding::LostByDelay,
                 finding::BeyondNyquist, finding::Redesigns, finding::DelayAwareRedesigns,
                 finding::ZieglerNichols, finding::NotStable, finding::SlowPole, finding::FactorOfTen,
                 finding::NotReproduced, finding::DegreeCell, finding::FinalValueHidesLoop,
                 finding::RiseTimeIsPeakTime, finding::BrysonHandR, finding::BrysonRounded,
                 finding::PrintedPolesObserver, finding::PrintedPolesNotNTimes>;

/// A place where the thesis's printed values or claims do not hold, with the numbers: where it
/// belongs, its data, and the thesis's equations and tables it concerns ("eq. (2.14)", "Table 2.1").
struct Finding {
  std::string where{};
  FindingData data{};
  std::vector<std::string> refs{};
  /// The data as kind T, or nullptr when it is another kind.
  template <class T>
  const T* get() const {
    return std::get_if<T>(&data);
  }
  /// The stable id of its kind.
  std::string_view kind() const;
};

/// The stable id of every kind, in the order of FindingData.
std::vector<std::string_view> finding_kinds();

}  // namespace motobalance::study
