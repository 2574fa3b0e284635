// State-space models x' = A x + B u, y = C x + D u (continuous) or x[k+1] = A x[k] + B u[k].
#pragma once

#include "motobalance/core/types.hpp"
#include "motobalance/lti/timebase.hpp"

namespace motobalance::lti {

/// A state-space model with n states, m inputs and p outputs on a timebase.
/// Sizes: A n x n, B n x m, C p x n, D p x m. Entries are finite.
class StateSpace {
 public:
  /// Throws DimensionError when the sizes do not fit and InvalidArgument for non-finite entries.
  StateSpace(Matrix A, Matrix B, Matrix C, Matrix D, Timebase timebase = {});

  const Matrix& A() const { return A_; }
  const Matrix& B() const { return B_; }
  const Matrix& C() const { return C_; }
  const Matrix& D() const { return D_; }
  const Timebase& timebase() const { return timebase_; }
  double ts() const { return timebase_.ts(); }
  bool is_discrete() const { return timebase_.is_discrete(); }
  Eigen::Index nx() const { return A_.rows(); }
  Eigen::Index nu() const { return B_.cols(); }
  Eigen::Index ny() const { return C_.rows(); }
  bool is_siso() const { return nu() == 1 && ny() == 1; }

 private:
  Matrix A_, B_, C_, D_;
  Timebase timebase_;
};

/// MATLAB-style factory: `ss(A, B, C, D)` continuous, `ss(A, B, C, D, Ts)` discrete.
StateSpace ss(const MatrixRef& A, const MatrixRef& B, const MatrixRef& C, const MatrixRef& D,
              double Ts = 0.0);
/// A static gain D (no states).
StateSpace ss(const MatrixRef& D, double Ts = 0.0);

/// Throws DimensionError unless `sys` is single-input single-output; `what` names the operation.
void require_siso(const StateSpace& sys, const char* what);

}  // namespace motobalance::lti
