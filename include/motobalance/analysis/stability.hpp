// Stability classification of a set of poles on a timebase.
#pragma once

#include <string>

#include "motobalance/core/enum_names.hpp"
#include "motobalance/core/types.hpp"
#include "motobalance/lti/timebase.hpp"

namespace motobalance::analysis {

enum class Stability { kStable, kMarginal, kUnstable };

/// Default tolerance on the boundary: a continuous pole with |Re p| <= tol, or a discrete pole
/// with ||p| - 1| <= tol, is on the boundary ("marginal").
inline constexpr double kStabilityTolerance = 1e-9;

/// "stable" when every pole is strictly inside the stable region by more than `tol`
/// (Re p < -tol, or |p| < 1 - tol), "marginal" when none is outside and at least one is within
/// `tol` of the boundary, "unstable" otherwise.
Stability classify(const CVector& poles, const lti::Timebase& timebase, double tol = kStabilityTolerance);
/// The words of the verdicts: "stable", "marginal", "unstable" (the strings of the JSON contract,
/// and the words a study file's thesis_verdict accepts).
inline constexpr EnumNames<Stability, 3> kStabilityNames{
    {{Stability::kStable, "stable"}, {Stability::kMarginal, "marginal"}, {Stability::kUnstable, "unstable"}}};
/// The verdict's word in kStabilityNames.
std::string to_string(Stability s);
/// max |p| (discrete) or max Re p (continuous).
double stability_abscissa(const CVector& poles, const lti::Timebase& timebase);

}  // namespace motobalance::analysis
