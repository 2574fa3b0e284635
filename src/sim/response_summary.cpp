// Block-wise free responses reduced to their metrics and a thinned trace (long windows at tiny Ts).
#include "motobalance/sim/response_summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "motobalance/core/check.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/sim/response.hpp"

namespace motobalance::sim {

namespace {

constexpr Eigen::Index kBlock = 512;

// The states x_k, x_{k+1}, ... into the rows of X (len x n) by the recursion x <- F x, which
// keeps the accuracy of a step-by-step simulation (a power F^512 of a loop with large observer
// gains loses digits to non-normal growth); on return x is the state after the block.
// Fixed-size for the usual loop sizes (no heap, unrolled products), dynamic beyond.
template <int N>
void propagate_fixed(const MatrixRef& F, Vector& x, Matrix& X, Eigen::Index len) {
  const Eigen::Matrix<double, N, N> Ff = F;
  Eigen::Matrix<double, N, 1> xf = x;
  for (Eigen::Index k = 0; k < len; ++k) {
    X.row(k) = xf.transpose();
    xf = Ff * xf;
  }
  x = xf;
}

// propagate_fixed<N> for the loop sizes N = 1 ... 8, at index N - 1 (one list instead of a case per size).
using Propagator = void (*)(const MatrixRef&, Vector&, Matrix&, Eigen::Index);
template <std::size_t... I>
constexpr std::array<Propagator, sizeof...(I)> fixed_propagators(std::index_sequence<I...> /*sizes*/) {
  return {&propagate_fixed<static_cast<int>(I) + 1>...};
}
constexpr auto kFixedPropagators = fixed_propagators(std::make_index_sequence<8>{});

void propagate(const MatrixRef& F, Vector& x, Matrix& X, Eigen::Index len) {
  const auto n = static_cast<std::size_t>(F.rows());
  if (n >= 1 && n <= kFixedPropagators.size()) return kFixedPropagators[n - 1](F, x, X, len);
  X.row(0) = x.transpose();
  for (Eigen::Index k = 1; k < len; ++k) X.row(k).noalias() = X.row(k - 1) * F.transpose();
  x.noalias() = F * X.row(len - 1).transpose();
}

// What is kept of one output while the blocks go by.
struct Accumulator {
  Eigen::Index samples = 0;  // samples taken so far
  bool cut = false;          // a non-finite or too large sample ended the signal
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  double peak_abs = -1.0;
  Eigen::Index peak = 0;
  std::vector<double> trace;
  Vector block_max, block_first;  // per block: largest |y|, first sample
};

double sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

void check_inputs(const MatrixRef& F, const MatrixRef& Cy, const VectorRef& x0, Eigen::Index max_trace_points,
                  double overflow_limit) {
  check::square("initial_summary: F", F);
  const Eigen::Index n = F.rows(), p = Cy.rows();
  check::size("initial_summary: Cy", Cy, p, n);
  check::size("initial_summary: x0", x0, n, 1);
  check::finite("initial_summary: F", F);
  check::finite("initial_summary: Cy", Cy);
  check::finite("initial_summary: x0", x0);
  if (max_trace_points < 2) {
    throw InvalidArgument(
        fmt::format("initial_summary: max_trace_points = {} must be >= 2", max_trace_points));
  }
  if (!(overflow_limit > 0.0)) {
    throw InvalidArgument(fmt::format("initial_summary: overflow_limit = {} must be > 0", overflow_limit));
  }
}

// The outputs block by block. Block i: the states from its checkpoint (the state at k = i nb),
// then Y = X Cy^T, one column per output (a sum of the columns of X that Cy names). The same
// computation in both passes, so that a block recomputed for the settling time is the block the
// metrics saw.
class BlockOutputs {
 public:
  BlockOutputs(const MatrixRef& F, const MatrixRef& Cy, const VectorRef& x0, Eigen::Index N)
      : F_(F),
        Cy_(Cy),
        N_(N),
        nb_(std::min(N, kBlock)),
        blocks_((N + nb_ - 1) / nb_),
        checkpoints_(F.rows(), blocks_),
        X_(nb_, F.rows()),
        Y_(nb_, Cy.rows()),
        x_(F.rows()) {
    checkpoints_.col(0) = x0;
  }

  Eigen::Index size() const { return nb_; }
  Eigen::Index count() const { return blocks_; }

  // Block i into Y (its checkpoint is known once the blocks before it were computed); returns Y.
  const Matrix& compute(Eigen::Index i) {
    x_ = checkpoints_.col(i);
    const Eigen::Index len = std::min(nb_, N_ - i * nb_);
    propagate(F_, x_, X_, len);
    for (Eigen::Index q = 0; q < Cy_.rows(); ++q) {
      auto y = Y_.col(q).head(len);
      y.setZero();
      for (Eigen::Index j = 0; j < F_.rows(); ++j) {
        if (Cy_(q, j) != 0.0) y += Cy_(q, j) * X_.col(j).head(len);
      }
    }
    if (i + 1 < blocks_) checkpoints_.col(i + 1) = x_;
    return Y_;
  }

 private:
  const MatrixRef& F_;
  const MatrixRef& Cy_;
  Eigen::Index N_, nb_, blocks_;
  Matrix checkpoints_, X_, Y_;
  Vector x_;
};

// Output q's samples k0 ... k0 + len - 1 (block i, `seg`) into its accumulator: up to its first
// sample that is not finite or reaches overflow_limit (then the signal is cut), a trace point at
// every multiple of `stride`.
void accumulate(Accumulator& a, const Eigen::Ref<const Vector>& seg, Eigen::Index q, Eigen::Index i,
                Eigen::Index k0, Eigen::Index stride, double overflow_limit) {
  const Eigen::Index len = seg.size();
  Eigen::Index good = len;
  if (!(seg.allFinite() && std::max(-seg.minCoeff(), seg.maxCoeff()) < overflow_limit)) {
    good = 0;
    while (good < len && std::isfinite(seg(good)) && std::abs(seg(good)) < overflow_limit) ++good;
    a.cut = true;
    if (k0 == 0 && good == 0) {
      if (!std::isfinite(seg(0))) {
        throw InvalidArgument(
            fmt::format("initial_summary: output {} is {} at t = 0, not a finite value", q, seg(0)));
      }
      good = 1;  // a first sample beyond the limit is kept, so that there is a signal
    }
  }
  if (good == 0) return;
  const auto s = seg.head(good);
  const double lo = s.minCoeff(), hi = s.maxCoeff(), m = std::max(-lo, hi);
  a.min = std::min(a.min, lo);
  a.max = std::max(a.max, hi);
  if (m > a.peak_abs) {  // the first largest |y|, as response_metrics
    Eigen::Index at = 0;
    while (std::abs(s(at)) != m) ++at;
    a.peak_abs = m;
    a.peak = k0 + at;
  }
  a.block_max(i) = m;
  a.block_first(i) = s(0);
  for (Eigen::Index k = (k0 + stride - 1) / stride * stride; k < k0 + good; k += stride)
    a.trace.push_back(s(k - k0));
  a.samples += good;
}

// The first pass: every block once, each output reduced into its accumulator, until every
// output is cut or the grid's N samples are done.
std::vector<Accumulator> first_pass(BlockOutputs& blocks, Eigen::Index p, Eigen::Index N, Eigen::Index stride,
                                    double overflow_limit) {
  const Eigen::Index nb = blocks.size();
  std::vector<Accumulator> acc(static_cast<size_t>(p));
  for (auto& a : acc) {
    a.block_max = Vector::Zero(blocks.count());
    a.block_first = Vector::Zero(blocks.count());
    a.trace.reserve(static_cast<size_t>(std::min(N, (N - 1) / stride + 1)));
  }
  for (Eigen::Index i = 0; i < blocks.count(); ++i) {
    if (std::all_of(acc.begin(), acc.end(), [](const Accumulator& a) { return a.cut; })) break;
    const Matrix& Y = blocks.compute(i);
    const Eigen::Index k0 = i * nb, len = std::min(nb, N - k0);
    for (Eigen::Index q = 0; q < p; ++q) {
      Accumulator& a = acc[static_cast<size_t>(q)];
      if (!a.cut) accumulate(a, Y.col(q).head(len), q, i, k0, stride, overflow_limit);
    }
  }
  return acc;
}

// Settling time (metrics.hpp) of output q: the last sample with |y_k| > b, b = band max |y|, then
// the crossing of the band edge on the straight line to the next sample; that sample is found in
// the last block whose largest |y| exceeds b, recomputed. 0 when no sample is outside the band,
// nullopt when the last one is.
std::optional<double> settling_time(BlockOutputs& blocks, const Accumulator& a, Eigen::Index q, double dt) {
  const double b = kSettlingBand * a.peak_abs;
  const Eigen::Index nb = blocks.size();
  const Eigen::Index used_blocks = (a.samples + nb - 1) / nb;
  Eigen::Index i = used_blocks - 1;
  while (i >= 0 && !(a.block_max(i) > b)) --i;
  if (i < 0) return 0.0;
  const Matrix& Y = blocks.compute(i);
  const Eigen::Index k0 = i * nb, len = std::min(nb, a.samples - k0);
  const auto seg = Y.col(q).head(len);
  Eigen::Index j = len - 1;
  while (!(std::abs(seg(j)) > b)) --j;  // block_max(i) > b: such a j exists
  const Eigen::Index k = k0 + j;
  if (k == a.samples - 1) return std::nullopt;
  const double y_next = j + 1 < len ? seg(j + 1) : a.block_first(i + 1);
  const double d = std::abs(seg(j)), tk = static_cast<double>(k) * dt, tk1 = static_cast<double>(k + 1) * dt;
  return tk + (tk1 - tk) * (d - b) / (d - sign(seg(j)) * y_next);
}

}  // namespace

std::vector<ResponseSummary> initial_summary(const MatrixRef& F, const MatrixRef& Cy, const VectorRef& x0,
                                             double t_final, double dt, Eigen::Index max_trace_points,
                                             double overflow_limit) {
  check_inputs(F, Cy, x0, max_trace_points, overflow_limit);
  const Eigen::Index p = Cy.rows();
  const Eigen::Index N = time_grid_size(t_final, dt);
  const Eigen::Index stride =
      std::max<Eigen::Index>(1, (N - 1 + max_trace_points - 2) / (max_trace_points - 1));
  BlockOutputs blocks(F, Cy, x0, N);
  const std::vector<Accumulator> acc = first_pass(blocks, p, N, stride, overflow_limit);

  std::vector<ResponseSummary> out(static_cast<size_t>(p));
  for (Eigen::Index q = 0; q < p; ++q) {
    const Accumulator& a = acc[static_cast<size_t>(q)];
    ResponseSummary& r = out[static_cast<size_t>(q)];
    r.samples = a.samples;
    r.stride = stride;
    r.y = Eigen::Map<const Vector>(a.trace.data(), static_cast<Eigen::Index>(a.trace.size()));
    r.t.resize(r.y.size());
    for (Eigen::Index j = 0; j < r.t.size(); ++j) r.t(j) = static_cast<double>(j * stride) * dt;
    r.metrics.min = a.min;
    r.metrics.max = a.max;
    r.metrics.peak_time = static_cast<double>(a.peak) * dt;
    r.metrics.settling_time = settling_time(blocks, a, q, dt);
  }
  return out;
}

}  // namespace motobalance::sim
