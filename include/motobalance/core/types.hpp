// Eigen typedefs used across the desktop library (double precision throughout).
#pragma once

#include <Eigen/Dense>
#include <complex>

namespace motobalance {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;
using RowVector = Eigen::RowVectorXd;
using Complex = std::complex<double>;
using CMatrix = Eigen::MatrixXcd;
using CVector = Eigen::VectorXcd;

/// Read-only view of any dense double matrix expression, the argument type of the public API.
using MatrixRef = Eigen::Ref<const Eigen::MatrixXd>;
using VectorRef = Eigen::Ref<const Eigen::VectorXd>;

}  // namespace motobalance
