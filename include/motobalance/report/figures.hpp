// Figure descriptions for the reproduction report, built from result structs (no computation
// beyond choosing what to show).
#pragma once

#include "motobalance/report/plot.hpp"
#include "motobalance/study/model_analysis.hpp"

namespace motobalance::report {

/// Figure 2.4: open-loop poles (x) and zeros (o) in the s-plane.
Plot pole_zero_figure(const study::ModelAnalysis& model, const std::string& stem);
/// Figure 2.5: root locus of -G, branches with the gain k marked at powers of ten (k = -K_p in
/// the thesis's feedback(G, K_p)).
Plot root_locus_figure(const study::ModelAnalysis& model, const std::string& stem);

}  // namespace motobalance::report

#include "motobalance/study/reproduction.hpp"

namespace motobalance::report {

/// A figure of the thesis drawn from design results.
struct DesignFigure {
  std::string number;  ///< "3.2", "4.12", ...
  std::string caption;
  Plot plot;
};

/// Figures 3.2-3.6, 4.2-4.9, 4.12, 4.13 and 5.3-5.6 for the designs present in the study (a
/// figure whose designs are missing is left out).
std::vector<DesignFigure> design_figures(const study::Reproduction& r);

}  // namespace motobalance::report
