// The response traces as CSV (what --csv writes).
#pragma once

#include <string>
#include <vector>

#include "motobalance/study/designs.hpp"

namespace motobalance::report {

/// A header "t,<name>,<name>,..." and one line per grid point, every value printed with 10
/// significant digits ("{:.10g}"). The responses must share the same grid (all responses of one
/// design do); throws InvalidArgument (naming --csv) otherwise or when there are none.
std::string responses_csv(const std::vector<study::ResponseResult>& responses);

}  // namespace motobalance::report
