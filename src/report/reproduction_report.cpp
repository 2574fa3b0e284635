// Markdown, JSON and figures of the thesis reproduction.
#include "motobalance/report/reproduction_report.hpp"

#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <random>

#include "motobalance/core/error.hpp"
#include "motobalance/report/figures.hpp"
#include "motobalance/report/format.hpp"
#include "motobalance/report/json.hpp"

namespace motobalance::report {

namespace fs = std::filesystem;
using nlohmann::json;

json reproduction_json(const study::Reproduction& r) {
  return json{{"schema", "motobalance.reproduction/1"}, {"study", r.study_name},
              {"robot", robot_json(r.model.source)},    {"model", model_body_json(r.model)},
              {"chapter2", chapter2_json(r.chapter2)},  {"designs", json::array()}};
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
  md += fmt::format(
      "**Chapter 2: {} of {} printed values reproduced within rounding, {} more as truncated "
      "digits.**\n\n",
      ok, total, cut);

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
  md += fmt::format("rank ctrb = {} of {}, rank obsv = {} of {}\n```\n\n", m.ctrb_rank, m.sys.nx(),
                    m.obsv_rank, m.sys.nx());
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
  for (const auto& f : ch2.findings) md += fmt::format("- **{}.** {}\n", f.where, f.text);
  return md + "\n";
}

namespace {

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  if (!out) throw Error(fmt::format("cannot write {}", p.string()));
}

fs::path temp_sibling(const fs::path& out_dir) {
  std::random_device rd;
  const fs::path parent = fs::absolute(out_dir).parent_path();
  for (int i = 0; i < 100; ++i) {
    fs::path p = parent / fmt::format(".{}.tmp-{:08x}", out_dir.filename().string(), rd());
    std::error_code ec;
    if (fs::create_directories(p, ec) && !ec) return p;
  }
  throw Error(fmt::format("cannot create a temporary folder next to {}", out_dir.string()));
}

}  // namespace

std::vector<std::string> write_reproduction(const study::Reproduction& r, const fs::path& out_dir,
                                            const WriteOptions& options) {
  std::error_code ec;
  fs::create_directories(fs::absolute(out_dir).parent_path(), ec);
  const fs::path tmp = temp_sibling(out_dir);
  std::vector<std::string> files;
  try {
    write_text(tmp / "report.md", reproduction_markdown(r, options.figures));
    files.push_back("report.md");
    const std::string js = dump(reproduction_json(r));
    write_text(tmp / "reproduction.json", js);
    files.push_back("reproduction.json");
    if (options.figures) {
      fs::create_directories(tmp / "figures");
      for (const Plot& p :
           {pole_zero_figure(r.model, "fig2_4_pole_zero"), root_locus_figure(r.model, "fig2_5_root_locus")}) {
        render(p, tmp / "figures");
        files.push_back("figures/" + p.stem + ".png");
        files.push_back("figures/" + p.stem + ".svg");
      }
    }
    if (options.json) {
      const fs::path j = *options.json;
      const fs::path jtmp = j.string() + ".tmp";
      write_text(jtmp, js);
      fs::rename(jtmp, j);
    }
    // Swap into place: the old folder (if any) is moved aside first and removed last.
    fs::path old;
    if (fs::exists(out_dir)) {
      old = tmp.string() + ".old";
      fs::rename(out_dir, old);
    }
    fs::rename(tmp, out_dir);
    if (!old.empty()) fs::remove_all(old, ec);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  return files;
}

}  // namespace motobalance::report
