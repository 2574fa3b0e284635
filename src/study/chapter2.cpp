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

// The entry of `rows` that deviates most (relative to its printed value) beyond rounding; none when
// every entry is within rounding.
std::optional<finding::Worst> worst_of(const std::vector<Comparison>& rows) {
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
  if (worst == nullptr) return std::nullopt;
  return finding::Worst{
      .quantity = worst->quantity,
      .printed = worst->printed.text,
      .computed = worst->computed,
      .percent = 100 * wr * (worst->deviation >= 0 ? 1 : -1) * (worst->printed.value >= 0 ? 1 : -1)};
}

std::int64_t count(size_t n) { return static_cast<std::int64_t>(n); }

// The thesis's name of what a comparison group holds.
std::string group_reference(const std::string& id) {
  if (id == "table_2_1") return "Table 2.1";
  if (id == "appendix_2") return "appendix .2";
  if (id == "eq_2_20") return "eqs. (2.19)-(2.20)";
  if (id.rfind("eq_", 0) == 0 && id.size() > 4) {  // eq_2_14 -> eq. (2.14)
    std::string n = id.substr(3);
    std::replace(n.begin(), n.end(), '_', '.');
    return "eq. (" + n + ")";
  }
  return id;
}

std::vector<Comparison> compare_ab(const PrintedValues& printed, const std::string& id,
                                   const plant::LinearMatrices& m) {
  std::vector<Comparison> rows = compare("A", printed.at(id + ".A"), m.A);
  append(rows, compare("B", printed.at(id + ".B"), m.B));
  return rows;
}

// Which parameter set do the printed appendix .2 matrices come from? The entries that depend on g and
// the inertias (A(2,1), A(3,1), B), compared with Table 2.1 and with appendix .1.
Finding provenance(const PrintedValues& printed) {
  const auto table = compare_ab(printed, "appendix_2", plant::Motorcycle(plant::kit_rev2()).linearize());
  const auto appx =
      compare_ab(printed, "appendix_2", plant::Motorcycle(plant::appendix_geometry_robot()).linearize());
  const auto b_only = [](const std::vector<Comparison>& rows) {
    std::vector<Comparison> r;
    for (const auto& c : rows) {
      if (c.quantity.rfind('B', 0) == 0 || c.quantity == "A(2,1)" || c.quantity == "A(3,1)") r.push_back(c);
    }
    return r;
  };
  const auto bt = b_only(table), ba = b_only(appx);
  finding::PrintedProvenance v;
  v.I_w_C = plant::appendix_geometry_robot().I_w_C;
  v.I_r_B = plant::appendix_geometry_robot().I_r_B;
  v.table_off = count(count_off(bt));
  v.table_count = count(bt.size());
  v.table_worst = worst_of(bt);
  v.appendix_off = count(count_off(ba));
  v.appendix_count = count(ba.size());
  v.appendix_worst = worst_of(ba);
  v.appendix_truncated = count(count_truncated(ba));
  return Finding{"eq. (2.14), appendix .2", v, {"eq. (2.14)", "appendix .2", "appendix .1", "Table 2.1"}};
}

// A(3,3) = -(A_1 / I_w) A(2,3) and B(3) = -(A_1 / I_w) B(2) by the structure of (2.14). Values:
// the printed A(3,3) (as printed), the ratio A_1/I_w^C the printed B implies, the A(3,3) it
// implies and that value's uncertainty from the rounding of A(2,3), A(3,3) for Table 2.1 and for
// appendix .1, and by how much (%) the printed value is too large in magnitude.
Finding a33_consistency(const PrintedValues& printed) {
  const auto& A = printed.at("appendix_2.A");
  const auto& B = printed.at("appendix_2.B");
  const double ratio = -B[2][0].value / B[1][0].value;  // A_1 / I_w implied by the printed B
  const double implied = -ratio * A[1][2].value;
  const double kit = plant::Motorcycle(plant::kit_rev2()).linearize().A(2, 2);
  const double appx = plant::Motorcycle(plant::appendix_geometry_robot()).linearize().A(2, 2);
  const finding::A33Inconsistent v{.printed_A33 = A[2][2].text,
                                   .ratio = ratio,
                                   .implied_A33 = implied,
                                   .implied_A33_rounding = ratio * A[1][2].half_unit,
                                   .table_A33 = kit,
                                   .appendix_A33 = appx,
                                   .excess_percent = 100 * (std::abs(A[2][2].value) / std::abs(appx) - 1)};
  return Finding{"eq. (2.14), A(3,3)", v, {"eq. (2.14)", "appendix .2", "appendix .1", "Table 2.1"}};
}

// The printed zero -0.0078 comes from the inconsistent A(3,3): with the structural value the
// numerator's constant term a23 b3 - a33 b2 vanishes and the zero sits at s = 0. Values: that
// constant term from the printed numbers, the consistent A(3,3) = a23 b3 / b2, and this robot's
// computed zero.
Finding zero_at_origin(const PrintedValues& printed, const ModelAnalysis& model) {
  const auto& A = printed.at("appendix_2.A");
  const auto& B = printed.at("appendix_2.B");
  const double a23 = A[1][2].value, a33 = A[2][2].value, b2 = B[1][0].value, b3 = B[2][0].value;
  double zero_here = 0;
  for (auto z : model.zeros) zero_here = z.real();
  // The numerator of (2.16) is b2 s + (a23 b3 - a33 b2).
  const finding::ZeroAtOrigin v{
      .printed_constant = a23 * b3 - a33 * b2, .consistent_A33 = a23 * b3 / b2, .zero = zero_here};
  return Finding{
      "eqs. (2.16)-(2.17), the zero", v, {"eq. (2.14)", "eq. (2.16)", "eq. (2.17)", "appendix .2"}};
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
    const finding::PrintedDeviations v{.group = g.id,
                                       .robot = model.source.name,
                                       .off = count(off),
                                       .count = count(g.rows.size()),
                                       .worst = worst_of(g.rows)};
    out.findings.push_back(Finding{g.title, v, {group_reference(g.id)}});
  }
  out.findings.push_back(Finding{
      "eq. (2.1)", finding::KineticEnergyPairing{}, {"eq. (2.1)", "eq. (2.2)", "eq. (2.6)", "eq. (2.14)"}});
  return out;
}

}  // namespace motobalance::study
