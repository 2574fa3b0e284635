// The [plant] table of a generalized plant file.
#include "motobalance/plant/generalized_plant.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>

#include "motobalance/core/error.hpp"
#include "motobalance/core/keys.hpp"
#include "motobalance/plant/toml_read.hpp"

namespace motobalance::plant {
namespace {

namespace tr = toml_read;

Eigen::Index whole(const toml::table& t, const char* key, Eigen::Index lo, Eigen::Index hi, const char* why) {
  const std::string name = fmt::format("[plant] {}", key);
  const double v = tr::number(tr::required(t, key, "the partition of P"), name);
  if (!(v == std::floor(v) && v >= static_cast<double>(lo) && v <= static_cast<double>(hi))) {
    throw ParseError(
        fmt::format("{} is {}: it must be a whole number in [{}, {}] ({})", name, v, lo, hi, why));
  }
  return static_cast<Eigen::Index>(v);
}

GeneralizedPlant parse(const toml::table& root, const std::string& origin) {
  keys::require_known("", root, {"plant"});
  const toml::table& t = tr::table(root, "plant", "the generalized plant");
  keys::require_known("[plant]", t, {"name", "A", "B", "C", "D", "nmeas", "ncon", "ts"});
  GeneralizedPlant g;
  g.name = t.get("name") != nullptr ? tr::string(*t.get("name"), "[plant] name") : origin;
  const Matrix D = tr::matrix(tr::required(t, "D", "the feedthrough"), "[plant] D");
  const bool states = t.get("A") != nullptr || t.get("B") != nullptr || t.get("C") != nullptr;
  Matrix A(0, 0), B(0, D.cols()), C(D.rows(), 0);
  if (states) {
    A = tr::matrix(tr::required(t, "A", "with B and C"), "[plant] A");
    B = tr::matrix(tr::required(t, "B", "with A and C"), "[plant] B");
    C = tr::matrix(tr::required(t, "C", "with A and B"), "[plant] C");
  }
  const auto fits = [](const char* key, const Matrix& M, Eigen::Index r, Eigen::Index c, const char* why) {
    if (M.rows() != r || M.cols() != c) {
      throw ParseError(
          fmt::format("[plant] {} is {}x{} but must be {}x{} ({})", key, M.rows(), M.cols(), r, c, why));
    }
  };
  const Eigen::Index n = A.rows();
  fits("A", A, n, n, "A must be square");
  fits("B", B, n, D.cols(), "B: as many rows as A, as many columns as D");
  fits("C", C, D.rows(), n, "C: as many rows as D, as many columns as A");
  g.ncon =
      whole(t, "ncon", 1, D.cols() - 1, "the controls are P's last inputs, after at least one disturbance");
  g.nmeas =
      whole(t, "nmeas", 1, D.rows() - 1, "the measurements are P's last outputs, after at least one error");
  double ts = 0.0;
  if (const toml::node* n_ts = t.get("ts")) {
    ts = tr::number(*n_ts, "[plant] ts");
    if (!(ts >= 0.0))
      throw ParseError(fmt::format("[plant] ts is {}: it must be 0 (continuous) or > 0 s", ts));
  }
  g.P = lti::StateSpace(A, B, C, D, lti::Timebase(ts));
  return g;
}

}  // namespace

GeneralizedPlant read_generalized_plant(const std::string& text, const std::string& origin) {
  const toml::table root = tr::parse(text, origin);
  try {
    return parse(root, origin);
  } catch (const InvalidArgument& e) {
    throw ParseError(origin + ": " + e.what());
  }
}

}  // namespace motobalance::plant
