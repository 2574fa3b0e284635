// Study files shared by the integration tests.
#pragma once

#include <string>

namespace motobalance::testing {

/// A study named `name` with one design, the LQR of the thesis' §4.5 with its printed weights
/// (`lqr.case2`), so that the commands that run a whole study are quick.
inline std::string lqr_case2_study(const std::string& name) {
  return "\n[study]\nname = \"" + name + R"("
grid = 0.01
ts = 0.01

[[design]]
id = "lqr.case2"
kind = "lqr"
Q = [[100, 0, 0], [0, 0.25, 0], [0, 0, 1e-5]]
R = [[0.0069]]
)";
}

}  // namespace motobalance::testing
