// Chapter 2 reproduction: comparisons and findings, all computed from the robot and the print.
#include "motobalance/study/chapter2.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "motobalance/core/error.hpp"
#include "motobalance/plant/motorcycle.hpp"

namespace motobalance::study {

namespace {

Matrix column(const Vector& v) { return v; }

// Adds a group of comparisons to `out` when the study gives its printed values, every one in
// `needed` (a hand-written study may give none: then there is nothing to compare and no group).
void add_group(std::vector<ComparisonGroup>& out, const PrintedValues& printed, const std::string& id,
               const std::string& title, std::initializer_list<const char*> needed, auto&& make) {
  for (const char* key : needed) {
    if (!printed.contains(id + "." + key)) return;
  }
  ComparisonGroup g{id, title, {}, ""};
  try {
    g.rows = make();
  } catch (const DimensionError& e) {
    g.note = fmt::format("not comparable with the printed values: {}", e.what());
  }
  if (!g.rows.empty() || !g.note.empty()) out.push_back(std::move(g));
}

void append(std::vector<Comparison>& a, const std::vector<Comparison>& b) {
  a.insert(a.end(), b.begin(), b.end());
}

size_t count_off(const std::vector<Comparison>& rows) {
  return static_cast<size_t>(std::count_if(
      rows.begin(), rows.end(), [](const Comparison& c) { return !c.within_rounding && !c.truncated; }));
}

size_t count_truncated(const std::vector<Comparison>& rows) {
  return static_cast<size_t>(
      std::count_if(rows.begin(), rows.end(), [](const Comparison& c) { return c.truncated; }));
}

std::string describe_worst(const std::vector<Comparison>& rows) {
  const Comparison* worst = nullptr;
  double wr = -1;
  for (const auto& c : rows) {
    if (c.within_rounding || c.truncated) continue;
    const double r = std::abs(c.deviation) / std::max(std::abs(c.printed.value), 1e-300);
    if (r > wr) {
      wr = r;
      worst = &c;
    }
  }
  if (worst == nullptr) return "";
  return fmt::format("{}: printed {}, computed {:.6g} ({:+.3g} %)", worst->quantity, worst->printed.text,
                     worst->computed,
                     100 * wr * (worst->deviation >= 0 ? 1 : -1) * (worst->printed.value >= 0 ? 1 : -1));
}

std::vector<Comparison> compare_ab(const PrintedValues& printed, const std::string& id,
                                   const plant::LinearMatrices& m) {
  std::vector<Comparison> rows = compare("A", printed.at(id + ".A"), m.A);
  append(rows, compare("B", printed.at(id + ".B"), m.B));
  return rows;
}

// Which parameter set do the printed appendix .2 matrices come from?
Finding provenance(const PrintedValues& printed) {
  const auto table = compare_ab(printed, "appendix_2", plant::Motorcycle(plant::kit_rev2()).linearize());
  const auto appx =
      compare_ab(printed, "appendix_2", plant::Motorcycle(plant::appendix_geometry_robot()).linearize());
  const auto b_only = [](const std::vector<Comparison>& rows) {
    std::vector<Comparison> r;
    for (const auto& c : rows) {
      if (c.quantity.rfind("B", 0) == 0 || c.quantity == "A(2,1)" || c.quantity == "A(3,1)") r.push_back(c);
    }
    return r;
  };
  const auto bt = b_only(table), ba = b_only(appx);
  return Finding{
      "eq. (2.14), appendix .2",
      fmt::format(
          "The printed matrices were computed with the appendix .1 parameters (g = 9.80665 m/s^2, "
          "inertias from the geometry: I_w^C = {:.6g}, I_r^B = {:.6g} kg m^2), not with Table 2.1 "
          "(g = 9.81, I_w^C = 8.68e-5, I_r^B = 4.46e-4). Of the entries that depend on g and the "
          "inertias (A(2,1), A(3,1), B), {} of {} differ beyond rounding for Table 2.1 (worst {}); "
          "for appendix .1 {} of {} differ{}, and {} are its values truncated after the printed digits.",
          plant::appendix_geometry_robot().I_w_C, plant::appendix_geometry_robot().I_r_B, count_off(bt),
          bt.size(), describe_worst(bt), count_off(ba), ba.size(),
          count_off(ba) ? fmt::format(" (worst {})", describe_worst(ba)) : "", count_truncated(ba))};
}

// A(3,3) = -(A_1 / I_w) A(2,3) and B(3) = -(A_1 / I_w) B(2) by the structure of (2.14).
Finding a33_consistency(const PrintedValues& printed) {
  const auto& A = printed.at("appendix_2.A");
  const auto& B = printed.at("appendix_2.B");
  const double ratio = -B[2][0].value / B[1][0].value;  // A_1 / I_w implied by the printed B
  const double implied = -ratio * A[1][2].value;
  const double kit = plant::Motorcycle(plant::kit_rev2()).linearize().A(2, 2);
  const double appx = plant::Motorcycle(plant::appendix_geometry_robot()).linearize().A(2, 2);
  return Finding{
      "eq. (2.14), A(3,3)",
      fmt::format("The printed A(3,3) = {} contradicts the printed B and A(2,3): the model's structure "
                  "gives A(3,3) = -(A_1/I_w^C) A(2,3) and B(3) = -(A_1/I_w^C) B(2), so the printed "
                  "B implies A_1/I_w^C = {:.5g} and A(3,3) = {:.5g} (+-{:.1g} from the rounding of "
                  "A(2,3)). Table 2.1 gives {:.5g}, appendix .1 gives {:.5g}: the printed value is "
                  "{:.2g} % too large in magnitude, beyond any rounding.",
                  A[2][2].text, ratio, implied, ratio * A[1][2].half_unit, kit, appx,
                  100 * (std::abs(A[2][2].value) / std::abs(appx) - 1))};
}

// The printed zero -0.0078 comes from the inconsistent A(3,3): with the structural value the
// numerator's constant term a23 b3 - a33 b2 vanishes and the zero sits at s = 0.
Finding zero_at_origin(const PrintedValues& printed, const ModelAnalysis& model) {
  const auto& A = printed.at("appendix_2.A");
  const auto& B = printed.at("appendix_2.B");
  const double a23 = A[1][2].value, a33 = A[2][2].value, b2 = B[1][0].value, b3 = B[2][0].value;
  const double constant = a23 * b3 - a33 * b2;  // numerator of (2.16): b2 s + (a23 b3 - a33 b2)
  const double consistent_a33 = a23 * b3 / b2;
  double zero_here = 0;
  for (auto z : model.zeros) zero_here = z.real();
  return Finding{
      "eqs. (2.16)-(2.17), the zero",
      fmt::format("The numerator of G(s) is b2 s + (a23 b3 - a33 b2). For any parameters the "
                  "structure of (2.14) makes a23 b3 = a33 b2, so the exact zero is at s = 0 and the DC "
                  "gain is 0 (a constant voltage cannot hold a constant lean: in steady state the wheel "
                  "spins at V/K_e and the motor gives no torque). The printed -0.0078 exists only "
                  "because the printed A(3,3) is inconsistent: the printed numbers give "
                  "a23 b3 - a33 b2 = {:.5g}, while A(3,3) = a23 b3 / b2 = {:.5g} gives 0. For this "
                  "robot the computed zero is {:.3g}. This matters for chapter 3: a PID's integrator "
                  "at s = 0 meets this zero.",
                  constant, consistent_a33, zero_here)};
}

}  // namespace

Chapter2 reproduce_chapter2(const ModelAnalysis& model, const PrintedValues& printed) {
  Chapter2 out{model, {}, {}};
  const auto& m = model.matrices;
  bool table_2_1 = false;
  for (const auto& info : plant::parameter_table())
    table_2_1 = table_2_1 || printed.contains(std::string("table_2_1.") + info.key);
  if (model.source.robot) {
    add_group(out.groups, printed, "table_2_1", "Parameters, Table 2.1", {}, [&] {
      std::vector<Comparison> rows;
      for (const auto& info : plant::parameter_table()) {
        const std::string key = std::string("table_2_1.") + info.key;
        if (printed.contains(key))
          rows.push_back(compare(info.key, printed.at(key)[0][0], (*model.source.robot).*info.member));
      }
      return rows;
    });
  } else if (table_2_1) {
    out.groups.push_back(ComparisonGroup{
        "table_2_1", "Parameters, Table 2.1", {}, "this robot file gives matrices, not parameters"});
  }
  add_group(out.groups, printed, "eq_2_14", "State matrices, eq. (2.14)", {"A", "B"},
            [&] { return compare_ab(printed, "eq_2_14", m); });
  add_group(out.groups, printed, "appendix_2", "State matrices as typed in appendix .2", {"A", "B"},
            [&] { return compare_ab(printed, "appendix_2", m); });
  add_group(out.groups, printed, "eq_2_16", "Transfer function, eq. (2.16)", {"num", "den"}, [&] {
    std::vector<Comparison> rows = compare("num", printed.at("eq_2_16.num"), column(model.tf.num()));
    append(rows, compare("den", printed.at("eq_2_16.den"), column(model.tf.den())));
    return rows;
  });
  add_group(
      out.groups, printed, "eq_2_17", "Zero-pole-gain form, eq. (2.17)", {"gain", "zeros", "poles"}, [&] {
        std::vector<Comparison> rows{compare("gain", printed.at("eq_2_17.gain")[0][0], model.zpk.gain())};
        append(rows, compare_roots("zero", printed.at("eq_2_17.zeros"), model.zeros));
        append(rows, compare_roots("pole", printed.at("eq_2_17.poles"), model.poles));
        return rows;
      });
  add_group(out.groups, printed, "eq_2_20", "Disturbance matrix F, eqs. (2.19)-(2.20)", {"F"}, [&] {
    if (m.F.cols() == 0) throw DimensionError("the robot file has no F");
    return compare("F", printed.at("eq_2_20.F"), m.F);
  });
  add_group(out.groups, printed, "eq_4_2", "Controllability matrix, eq. (4.2)", {"ctrb"},
            [&] { return compare("ctrb", printed.at("eq_4_2.ctrb"), model.ctrb); });
  add_group(out.groups, printed, "eq_4_4", "Observability matrix, eq. (4.4)", {"obsv"},
            [&] { return compare("obsv", printed.at("eq_4_4.obsv"), model.obsv); });

  // The findings on the printed appendix .2 matrices need them, as the thesis's 3x3 and 3x1.
  if (printed.contains("appendix_2.A") && printed.contains("appendix_2.B")) {
    const auto& A = printed.at("appendix_2.A");
    const auto& B = printed.at("appendix_2.B");
    if (A.size() == 3 && A[0].size() == 3 && B.size() == 3 && B[0].size() == 1) {
      out.findings.push_back(provenance(printed));
      out.findings.push_back(a33_consistency(printed));
      out.findings.push_back(zero_at_origin(printed, model));
    }
  }
  for (const auto& g : out.groups) {
    const size_t off = count_off(g.rows);
    if (off == 0) continue;
    out.findings.push_back(
        Finding{g.title, fmt::format("for {}: {} of {} values differ beyond the printed rounding "
                                     "(largest relative deviation {}); they follow from the "
                                     "matrices, see the findings above",
                                     model.source.name, off, g.rows.size(), describe_worst(g.rows))});
  }
  out.findings.push_back(
      Finding{"eq. (2.1)",
              "The kinetic energy (2.1) pairs m_w with |v_B| and m_r with |v_C|; the pairing of "
              "(2.2) (m_r l_AB^2 + m_w l_AC^2), which (2.6) and (2.14) use, is the right one and is "
              "what this model implements (tests check energy conservation of the nonlinear "
              "equations)."});
  return out;
}

}  // namespace motobalance::study
