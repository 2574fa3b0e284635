// Markdown, JSON and figures of the thesis reproduction.
#include "motobalance/report/reproduction_report.hpp"

#include <fmt/format.h>

#include <map>
#include <optional>
#include <utility>

#include "motobalance/core/error.hpp"
#include "motobalance/report/digital_report.hpp"
#include "motobalance/report/figures.hpp"
#include "motobalance/report/findings.hpp"
#include "motobalance/report/format.hpp"
#include "motobalance/report/json.hpp"

namespace motobalance::report {

namespace fs = std::filesystem;
using nlohmann::json;

json reproduction_json(const study::Reproduction& r) {
  // Built by moves: an initializer list would copy every subtree (the designs are most of it).
  json designs = json::array();
  for (size_t i = 0; i < r.designs.size(); ++i) {
    json d = design_json(r.designs[i]);
    if (i < r.digital.size()) d.update(digital_json(r.digital[i]));
    designs.push_back(std::move(d));
  }
  json digital_findings = json::array();
  for (const auto& f : r.digital_findings) digital_findings.push_back(finding_json(f));
  json findings = json::array();
  for (const auto& f : r.findings) findings.push_back(finding_json(f));
  json zn = json::array();
  for (const auto& c : r.zn_comparisons) zn.push_back(comparison_json(c));
  json out = json::object();
  out["schema"] = "motobalance.reproduction/1";
  out["study"] = r.study_name;
  out["grid"] = r.grid;
  out["ts"] = r.ts;
  out["robot"] = robot_json(r.model.source);
  out["model"] = model_body_json(r.model);
  out["chapter2"] = chapter2_json(r.chapter2);
  out["ziegler_nichols"] = ziegler_nichols_json(r.ziegler_nichols);
  out["ziegler_nichols_comparisons"] = std::move(zn);
  out["designs"] = std::move(designs);
  out["findings"] = std::move(findings);
  out["digital_findings"] = std::move(digital_findings);
  return out;
}

namespace {

std::string comparison_table(const study::ComparisonGroup& g) {
  if (!g.note.empty() && g.rows.empty()) return fmt::format("*{}*\n\n", g.note);
  std::string out =
      "| quantity | printed | computed | deviation | within rounding |\n|---|---:|---:|---:|:---:|\n";
  for (const auto& c : g.rows) {
    out += fmt::format("| {} | {} | {} | {} | {} |\n", c.quantity, c.printed.text, num(c.computed, 6),
                       c.deviation == 0 ? std::string("0") : fmt::format("{:+.3g}", c.deviation),
                       c.within_rounding ? "yes" : (c.truncated ? "truncated" : "**no**"));
  }
  if (!g.note.empty()) out += fmt::format("\n*{}*\n", g.note);
  return out + "\n";
}

std::string roots_list(const CVector& v) {
  std::string out;
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + complex(v(i), 6);
  return out.empty() ? "none" : out;
}

std::string comparison_rows(const std::vector<study::Comparison>& rows) {
  study::ComparisonGroup g{"", "", rows, ""};
  return comparison_table(g);
}

std::string metric(const std::optional<double>& v) { return v ? num(*v, 4) : std::string("does not settle"); }

// The inputs that define a design, in a sentence.
struct Inputs {
  const study::DesignResult& d;
  const study::DesignSummary& sum;
  std::string operator()(const study::PidSpec& s) const {
    return fmt::format("PID, parallel form, closed as feedback(G, C): Kp = {}, Ki = {}, Kd = {}{}",
                       num(s.pid.Kp), num(s.pid.Ki), num(s.pid.Kd),
                       s.pid.Tf > 0 ? fmt::format(", Tf = {}", num(s.pid.Tf)) : "");
  }
  std::string operator()(const study::PlaceSpec& s) const {
    return fmt::format("pole placement at {}", roots_list(s.poles));
  }
  std::string operator()(const study::LqrSpec&) const {
    return fmt::format("LQR with Q = {}, R = {}", matrix(sum.Q, 4), matrix(sum.R, 4));
  }
  std::string operator()(const study::CompensatorSpec& s) const {
    if (s.printed_poles_variant)
      return fmt::format(
          "controller {} with a Luenberger observer {}x faster (beside it, the thesis's computation at the "
          "observer poles it printed, {} x its rounded controller poles)",
          s.controller, num(s.observer_factor), num(s.observer_factor));
    return fmt::format(
        "controller {} with a Luenberger observer {}x faster (observer poles = {} x controller poles)",
        s.controller, num(s.observer_factor), num(s.observer_factor));
  }
  std::string operator()(const study::LqgSpec& s) const {
    return fmt::format("LQG: K of {}, Kalman filter with Qn = {}, Rn = {}; initial state x0 = {}, e0 = {}",
                       s.controller, matrix(s.Qn, 3), matrix(s.Rn, 3), matrix(s.x0.transpose(), 3),
                       matrix(s.e0.transpose(), 3));
  }
  std::string operator()(const study::GainSpec& s) const {
    return fmt::format("state feedback with the given gain K = {}", matrix(s.K, 4));
  }
  std::string operator()(const study::HinfSpec& s) const {
    const auto* x = d.get_if<study::HinfDesign>();
    if (x == nullptr) return "mixed-sensitivity H-infinity";
    const study::HinfWeights& w = x->weights;
    return fmt::format(
        "mixed-sensitivity H-infinity, u = K (r - theta): W1 = 1/{} on S, W2 = {} deg / {} V on K S, W3 = "
        "makeweight({}, {} rad/s, {}) on T (the spread; 100 % model error where the delay tau = {} s is "
        "pi/3 out of phase); gamma = {} x the optimum = {}, {} controller states{}",
        num(s.sensitivity_peak), num(s.lean_deg), num(w.v_max), num(w.w3_dc), num(w.w3_wc, 5), num(w.w3_hf),
        num(w.delay, 4), num(s.gamma_factor), num(x->synthesis.gamma, 6), x->synthesis.K.nx(),
        x->reduction ? fmt::format(", run with {} (balanced truncation; weighted norm {})",
                                   x->controller.nx(), num(x->weighted_norm, 6))
                     : std::string());
  }
  std::string operator()(const study::RobustSfSpec& s) const {
    const auto* x = d.get_if<study::RobustSfDesign>();
    if (x == nullptr) return "robust state feedback";
    const design::MinimaxGainResult& t = x->tuning;
    const std::string which =
        x->note.empty()
            ? fmt::format("the corners of the +-{} box of the physical parameters and the nominal robot",
                          num(s.spread))
            : x->note;
    return fmt::format(
        "robust state feedback u = -K x: K minimizes the worst cost trace(X0 P) over {} scenario robots ({}; "
        "at "
        "the delays {} and {} s, sampled at {} s), Q = {}, R = {}, X0 = diag(x_max^2); from the nominal dlqr "
        "gain {} (worst cost {}) to {} in {} evaluations",
        x->scenarios.size(), which, num(x->delay_lo, 4), num(x->delay_hi, 4), num(s.ts), matrix(sum.Q, 4),
        matrix(sum.R, 4), matrix(x->K_start, 5), num(t.start_objective, 6), num(t.objective, 6),
        t.evaluations);
  }
};

std::string inputs_of(const study::DesignResult& d) {
  return std::visit(Inputs{d, d.summary()}, d.spec.parameters);
}

// One design's section: its inputs, gains, poles, responses and printed values.
std::string design_section(const study::DesignResult& d) {
  const study::DesignSummary sum = d.summary();
  std::string md = fmt::format("### {} ({})\n\n", d.spec.id, d.spec.thesis);
  md += inputs_of(d) + ".\n\n";
  for (const auto& [key, why] : d.spec.inferred) {
    md += fmt::format("- *inferred* (the thesis does not state it): {}{}: {}\n", key,
                      key == "window" ? fmt::format(" = {} s", num(d.spec.window)) : std::string(), why);
  }
  if (sum.K.size() > 0) md += fmt::format("- K = {}\n", matrix(sum.K, 6));
  if (sum.L.size() > 0) md += fmt::format("- L = {}\n", matrix(sum.L.transpose(), 6));
  if (sum.observer_poles.size() > 0)
    md += fmt::format("- observer poles: {}\n", roots_list(sum.observer_poles));
  if (const auto* c = std::get_if<study::CompensatorDesign>(&d.design); c != nullptr && c->printed_poles) {
    md +=
        fmt::format("- the thesis's computation (observer at its printed poles {}): L = {}\n",
                    roots_list(c->printed_poles->poles), matrix(c->printed_poles->observer.L.transpose(), 6));
  }
  md += fmt::format("- closed-loop poles: {}\n", roots_list(sum.closed_loop_poles));
  md += fmt::format("- stability: **{}**\n", analysis::to_string(sum.stability));
  if (sum.margins && sum.margins->phase_margin) {
    md += fmt::format("- loop crossover {} rad/s, phase margin {} deg\n",
                      num(sum.margins->phase_margin->frequency, 5),
                      num(sum.margins->phase_margin->phase_deg, 4));
  }
  if (sum.pidtune_gains) {
    md += fmt::format("- motobalance's pidtune for wc = {} rad/s, PM = {} deg: Kp = {}, Ki = {}, Kd = {}\n",
                      num(d.spec.get<study::PidSpec>().pidtune->first),
                      num(d.spec.get<study::PidSpec>().pidtune->second), num(sum.pidtune_gains->Kp, 6),
                      num(sum.pidtune_gains->Ki, 6), num(sum.pidtune_gains->Kd, 6));
  }
  md += "\n| response | min | max | peak time (s) | settling time (s) |\n|---|---:|---:|---:|---:|\n";
  for (const auto& x : d.responses) {
    md += fmt::format("| {} | {} | {} | {} | {} |\n", x.name, num(x.metrics.min, 4), num(x.metrics.max, 4),
                      num(x.metrics.peak_time, 3), metric(x.metrics.settling_time));
  }
  md += "\n";
  if (!d.comparisons.empty()) md += comparison_rows(d.comparisons);
  return md;
}

std::string designs_markdown(const study::Reproduction& r, bool with_figures) {
  if (r.designs.empty()) return "";
  std::string md = "## Chapters 3-5: the controllers\n\n";
  md +=
      "Every closed-loop pole below is a pole of the whole interconnection (controller and observer states "
      "included, none cancelled); *stable* means every pole has Re p < -1e-9.\n\n";
  md +=
      "| design | thesis | stability | rightmost pole | printed values reproduced "
      "|\n|---|---|---|---:|---:|\n";
  for (const auto& d : r.designs) {
    const study::DesignSummary sum = d.summary();
    Complex worst(-1e300, 0);
    for (auto p : sum.closed_loop_poles)
      if (p.real() > worst.real()) worst = p;
    size_t ok = 0;
    for (const auto& c : d.comparisons) ok += (c.within_rounding || c.truncated) ? 1 : 0;
    md += fmt::format("| {} | {} | {} | {} | {} |\n", d.spec.id, d.spec.thesis,
                      sum.stability == analysis::Stability::kStable
                          ? std::string("stable")
                          : "**" + analysis::to_string(sum.stability) + "**",
                      complex(worst, 5),
                      d.comparisons.empty() ? std::string("none printed")
                                            : fmt::format("{} of {}", ok, d.comparisons.size()));
  }
  md += "\n### §3.1.2: Ziegler-Nichols on the model\n\n";
  md += fmt::format("{}\n\n", r.ziegler_nichols.reason);
  if (!r.zn_comparisons.empty()) md += comparison_rows(r.zn_comparisons);
  std::map<std::string, std::string> figure_of;
  if (with_figures) {
    for (const auto& f : design_figures(r)) {
      figure_of[f.plot.stem] = f.number;
    }
  }
  for (const auto& d : r.designs) md += design_section(d);
  if (with_figures) {
    md += "### Figures\n\n";
    for (const auto& f : design_figures(r)) {
      md += fmt::format("![Figure {}](figures/{}.png)\n\n*{} ([SVG](figures/{}.svg)).*\n\n", f.number,
                        f.plot.stem, f.caption, f.plot.stem);
    }
  }
  md += "### Findings (chapters 3-5)\n\n";
  for (const auto& f : r.findings) md += fmt::format("- **{}.** {}\n", f.where, finding_text(f));
  return md + "\n";
}

// Printed values of one thesis chapter: how many, how many within rounding, how many truncated.
struct Tally {
  size_t total = 0, ok = 0, cut = 0, uncompared = 0;
  // `printed`: how many printed numbers the rows stand for (the rest were not compared).
  void add(const std::vector<study::Comparison>& rows, size_t printed) {
    for (const auto& c : rows) {
      ++total;
      ok += c.within_rounding ? 1 : 0;
      cut += c.truncated ? 1 : 0;
    }
    uncompared += printed > rows.size() ? printed - rows.size() : 0;
  }
};

// The numbers of a printed table (chapters 3-5), a printed real root [re, "0"] being two (as compared).
size_t cells(const study::PrintedMatrix& m) {
  size_t n = 0;
  for (const auto& row : m) n += row.size();
  return n;
}

// The summary lines of chapters 3-5: every printed value of the designs (PID designs, the
// Ziegler-Nichols values and §3.2's c2d coefficients in chapter 3; placement, LQR and compensators
// in chapter 4; LQG in chapter 5), each counted once.
std::string chapter_summaries(const study::Reproduction& r) {
  std::map<int, Tally> chapters;
  size_t zn = 0;
  for (const char* key : {"Ku", "Pu", "pid_Kp", "pid_Ki", "pid_Kd", "pd_Kp", "pd_Kd"})
    zn += r.printed.contains(std::string("zn.") + key) ? 1 : 0;
  chapters[3].add(r.zn_comparisons, zn);
  for (const auto& d : r.designs) {
    const int chapter = d.spec.thesis_chapter();
    size_t printed = 0;
    for (const auto& [key, m] : d.spec.printed) printed += key.ends_with("poles") ? 2 * m.size() : cells(m);
    if (chapter > 0) chapters[chapter].add(d.comparisons, printed);
  }
  for (const auto& g : r.digital)
    if (g.thesis_c2d)
      chapters[3].add(g.thesis_c2d->comparisons,
                      cells(g.thesis_c2d->spec.num) + cells(g.thesis_c2d->spec.den));
  std::string md;
  for (const auto& [chapter, t] : chapters) {
    if (t.total + t.uncompared == 0) continue;
    md += fmt::format(
        "**Chapter {}: {} of {} printed values reproduced within rounding, {} more as truncated digits, {} "
        "not{}.**\n\n",
        chapter, t.ok, t.total, t.cut, t.total - t.ok - t.cut,
        t.uncompared
            ? fmt::format("; {} more printed values could not be compared on this model", t.uncompared)
            : "");
  }
  return md;
}

}  // namespace

std::string reproduction_markdown(const study::Reproduction& r, bool with_figures) {
  const auto& m = r.model;
  const auto& ch2 = r.chapter2;
  size_t total = 0, ok = 0, cut = 0;
  for (const auto& g : ch2.groups) {
    for (const auto& c : g.rows) {
      ++total;
      ok += c.within_rounding ? 1 : 0;
      cut += c.truncated ? 1 : 0;
    }
  }
  std::string md;
  md += fmt::format("# Thesis reproduction: {}\n\n", m.source.name);
  md += fmt::format("Study: *{}* ({}). Robot: `{}`.\n\n", r.study_name, r.study_origin, m.source.origin);
  md +=
      "Every computed value below comes from the robot file and the design inputs; the printed value is the "
      "thesis's. *Within rounding* means |computed − printed| ≤ half a unit of the last printed digit; "
      "*truncated* means the printed digits are the computed value cut off, not rounded (the thesis does "
      "this in places).\n\n";
  md += total == 0
            ? std::string("**Chapter 2: the study prints no values to compare with.**\n\n")
            : fmt::format(
                  "**Chapter 2: {} of {} printed values reproduced within rounding, {} more as truncated "
                  "digits.**\n\n",
                  ok, total, cut);
  md += chapter_summaries(r);

  md += "## Chapter 2: the model\n\n";
  if (m.source.robot) {
    md += "Parameters (SI units):\n\n| parameter | value | unit | meaning |\n|---|---:|---|---|\n";
    for (const auto& info : plant::parameter_table()) {
      md += fmt::format("| {} | {} | {} | {} |\n", info.key, num((*m.source.robot).*info.member, 6),
                        info.unit, info.description);
    }
    md += "\n";
  } else {
    md += "This robot file gives the linear model's matrices directly (no physical parameters).\n\n";
  }
  md +=
      "Linear model at the upright equilibrium, x = [θ, θ̇, ω], u = V_m, y = θ (eqs. (2.14), (2.15), "
      "(2.19)):\n\n```\n";
  md += fmt::format("A = {}\nB = {}\nC = {}\nD = {}\nF = {}\n", matrix(m.matrices.A, 6),
                    matrix(m.matrices.B, 6), matrix(m.matrices.C, 6), matrix(m.matrices.D, 6),
                    matrix(m.matrices.F, 6));
  md += fmt::format("\nG(s) = {}\n     = {}\n", transfer_function(m.tf, 5), zpk(m.zpk, 5));
  const double scale = m.poles.size() ? m.poles.cwiseAbs().maxCoeff() : 1.0;
  md += fmt::format("\npoles: {}\nzeros: {}\nDC gain: {}\n", roots_list(chop(m.poles, scale)),
                    roots_list(chop(m.zeros, scale)), num(chop(m.dcgain(0, 0), 1.0), 6));
  md += fmt::format("rank ctrb = {} of {}, rank obsv = {} of {}\n", m.ctrb_rank, m.sys.nx(), m.obsv_rank,
                    m.sys.nx());
  if (m.ctrb.size() == 0 || m.obsv.size() == 0)
    md += "(ctrb or obsv not representable in double, its entries overflow: rank by the staircase form)\n";
  md += "```\n\n";
  for (const auto& g : ch2.groups) {
    md += fmt::format("### {}\n\n", g.title);
    md += comparison_table(g);
  }
  if (with_figures) {
    md += "### Figures\n\n";
    md +=
        "![Figure 2.4: pole-zero map](figures/fig2_4_pole_zero.png)\n\n*Figure 2.4: pole-zero map of G(s) "
        "([SVG](figures/fig2_4_pole_zero.svg)).*\n\n";
    md +=
        "![Figure 2.5: root locus](figures/fig2_5_root_locus.png)\n\n*Figure 2.5: root locus of −G(s), "
        "the closed-loop poles of feedback(G, K_p) for K_p = −k ≤ 0 "
        "([SVG](figures/fig2_5_root_locus.svg)).*\n\n";
  }
  md += "### Findings\n\n";
  for (const auto& f : ch2.findings) md += fmt::format("- **{}.** {}\n", f.where, finding_text(f));
  md += "\n";
  md += designs_markdown(r, with_figures);
  md += digital_markdown(r, with_figures);
  return md;
}

std::vector<io::Pending*> StagedReport::outputs() {
  std::vector<io::Pending*> out{&folder};
  if (json) out.push_back(&*json);
  return out;
}

StagedReport stage_report_folder(const ReportFolder& f, const io::OutputFolder& out,
                                 const WriteOptions& options) {
  if (options.json) io::check_apart(out, *options.json);
  StagedReport staged{out.stage(), std::nullopt, {}};
  staged.folder.write(f.page_name, f.page);
  staged.files.push_back(f.page_name);
  staged.folder.write(f.json_name, f.json);
  staged.files.push_back(f.json_name);
  if (options.figures && f.figures) {
    for (const Plot& p : f.figures()) {
      render(p, staged.folder, "figures");
      staged.files.push_back("figures/" + p.stem + ".png");
      staged.files.push_back("figures/" + p.stem + ".svg");
    }
  }
  if (options.json) staged.json.emplace(options.json->stage(f.json));
  return staged;
}

StagedReport stage_reproduction(const study::Reproduction& r, const io::OutputFolder& out,
                                const WriteOptions& options) {
  const auto figures = [&r] {
    std::vector<Plot> plots{pole_zero_figure(r.model, "fig2_4_pole_zero"),
                            root_locus_figure(r.model, "fig2_5_root_locus")};
    for (const auto& f : design_figures(r)) plots.push_back(f.plot);
    for (const auto& f : digital_figures(r)) plots.push_back(f.plot);
    return plots;
  };
  return stage_report_folder({"report.md", reproduction_markdown(r, options.figures), "reproduction.json",
                              dump(reproduction_json(r)), figures},
                             out, options);
}

}  // namespace motobalance::report
