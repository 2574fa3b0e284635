// Readable text of the open-loop model (`motobalance model` without --json).
#pragma once

#include <string>

#include "motobalance/study/model_analysis.hpp"

namespace motobalance::report {

/// Matrices, G(s) as in (2.16), its zpk form (2.17), poles, zeros, DC gain and ranks.
std::string model_text(const study::ModelAnalysis& model);

}  // namespace motobalance::report
