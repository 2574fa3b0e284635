// The "Digital implementation at Ts" part of the reproduction report: JSON, Markdown, figures.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "motobalance/report/figures.hpp"
#include "motobalance/study/reproduction.hpp"

namespace motobalance::report {

/// docs/contract.md `discrete`: {Ts, spectral_radius, stability, Ts_max (null when none or not
/// searched), method, poles}.
nlohmann::json sampled_json(const study::SampledResult& s);

/// The keys a design object gets from its digital implementation: "discrete", "discrete_delay1",
/// "fastest_pole", "redesign" (the keys of a design: K, L, controller_poles, observer_poles,
/// closed_loop_poles, stability, design_error, responses, discrete, discrete_delay1, method; or
/// null with "redesign_note") and, for the §3.2 designs, "thesis_c2d" {Ts, equation, num, den,
/// poles, zeros, pole_magnitudes, continuous_poles, comparisons}.
nlohmann::json digital_json(const study::DigitalResult& g);

/// The report chapter: §3.2 as printed, the table of every design as a digital controller, the
/// figures (when `with_figures`) and the findings.
std::string digital_markdown(const study::Reproduction& r, bool with_figures);

/// Figures 3.8-3.11 (pole-zero maps of (3.6)/(3.7) with the unit circle; continuous, thesis-c2d
/// and sampled-data impulse responses; further thesis_c2d entries get C.1, C.2, ...) and D.1, the
/// spectral radius against Ts of every design, from r.rho_curves (InvalidArgument when absent).
/// Without `with_data` only the figures' numbers, captions and stems are meaningful (D.1's
/// curves are not read).
std::vector<DesignFigure> digital_figures(const study::Reproduction& r, bool with_data = true);

}  // namespace motobalance::report
