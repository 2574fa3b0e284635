// The response traces as CSV.
#include "motobalance/report/csv.hpp"

#include <fmt/format.h>

#include "motobalance/core/error.hpp"

namespace motobalance::report {

std::string responses_csv(const std::vector<study::ResponseResult>& responses) {
  if (responses.empty()) throw InvalidArgument("--csv: this design has no responses to write");
  const Vector& t = responses.front().t;
  for (const auto& r : responses) {
    if (r.t.size() != t.size() || r.y.size() != t.size() || r.t != t) {
      throw InvalidArgument(
          fmt::format("--csv: response {} is not on the grid of {}", r.name, responses.front().name));
    }
  }
  std::string out = "t";
  for (const auto& r : responses) out += "," + r.name;
  out += "\n";
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    out += fmt::format("{:.10g}", t(k));
    for (const auto& r : responses) out += fmt::format(",{:.10g}", r.y(k));
    out += "\n";
  }
  return out;
}

}  // namespace motobalance::report
