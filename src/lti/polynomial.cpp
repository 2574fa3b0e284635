// Polynomial helpers: products, roots (companion eigenvalues), evaluation.
#include "motobalance/lti/polynomial.hpp"

#include <algorithm>

namespace motobalance::lti {

Polynomial poly_trim(const Polynomial& p) {
  Eigen::Index first = 0;
  while (first + 1 < p.size() && p(first) == 0.0) ++first;
  if (p.size() == 0) return Polynomial::Zero(1);
  return p.tail(p.size() - first);
}

Polynomial poly_from_roots(const CVector& roots) {
  Eigen::VectorXcd c = Eigen::VectorXcd::Zero(roots.size() + 1);
  c(0) = 1.0;
  for (Eigen::Index k = 0; k < roots.size(); ++k) {
    // Multiply by (x - r): new[i] = old[i] - r * old[i-1].
    for (Eigen::Index i = k + 1; i >= 1; --i) c(i) -= roots(k) * c(i - 1);
  }
  return c.real();
}

Polynomial poly_mul(const Polynomial& p, const Polynomial& q) {
  if (p.size() == 0 || q.size() == 0) return Polynomial::Zero(1);
  Polynomial r = Polynomial::Zero(p.size() + q.size() - 1);
  for (Eigen::Index i = 0; i < p.size(); ++i) r.segment(i, q.size()) += p(i) * q;
  return r;
}

Polynomial poly_add(const Polynomial& p, const Polynomial& q) {
  const Eigen::Index n = std::max(p.size(), q.size());
  Polynomial r = Polynomial::Zero(n);
  r.tail(p.size()) += p;
  r.tail(q.size()) += q;
  return r;
}

Complex poly_eval(const Polynomial& p, Complex x) {
  Complex acc = 0.0;
  for (Eigen::Index i = 0; i < p.size(); ++i) acc = acc * x + p(i);
  return acc;
}

Eigen::Index poly_degree(const Polynomial& p) { return poly_trim(p).size() - 1; }

CVector poly_roots(const Polynomial& p_in) {
  const Polynomial p = poly_trim(p_in);
  Eigen::Index n = p.size() - 1;
  if (n <= 0) return CVector(0);
  // Trailing zeros are exact roots at 0.
  Eigen::Index zeros = 0;
  while (zeros < n && p(n - zeros) == 0.0) ++zeros;
  const Eigen::Index m = n - zeros;
  CVector out(n);
  out.tail(zeros).setZero();
  if (m > 0) {
    Matrix comp = Matrix::Zero(m, m);
    for (Eigen::Index j = 0; j < m; ++j) comp(0, j) = -p(j + 1) / p(0);
    if (m > 1) comp.bottomLeftCorner(m - 1, m - 1).setIdentity();
    // Eigen's EigenSolver balances internally only through the Hessenberg reduction; the
    // companion matrices here are small (order <= 10) and well scaled after division by p(0).
    Eigen::EigenSolver<Matrix> es(comp, false);
    out.head(m) = es.eigenvalues();
  }
  return out;
}

}  // namespace motobalance::lti
