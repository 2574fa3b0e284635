// c2d / d2c: analytic discrete equivalents, the thesis's §3.2 transfer functions (3.6) and (3.7),
// round trips, errors, and the Octave reference data of tests/oracle when present.
#include "motobalance/lti/c2d.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <utility>

#include "../design/thesis_plant.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/lti/conversions.hpp"
#include "motobalance/lti/interconnect.hpp"
#include "support/oracle.hpp"
#include "support/polynomial.hpp"

namespace motobalance::lti {
namespace {

using testing::load_oracle;
using testing::matrix_of;

using motobalance::testing::poly;

// Coefficients of num/den after normalizing to a monic denominator, compared entrywise.
void expect_tf_near(const TransferFunction& g, const Polynomial& num, const Polynomial& den, double tol) {
  ASSERT_EQ(g.den().size(), den.size());
  for (Eigen::Index i = 0; i < den.size(); ++i) EXPECT_NEAR(g.den()(i), den(i) / den(0), tol) << "den " << i;
  // Pad the numerator to the denominator's length for a position-independent comparison.
  Polynomial a = Polynomial::Zero(den.size()), b = Polynomial::Zero(den.size());
  a.tail(g.num().size()) = g.num();
  b.tail(num.size()) = num / den(0);
  for (Eigen::Index i = 0; i < a.size(); ++i) EXPECT_NEAR(a(i), b(i), tol) << "num " << i;
}

// A value printed with `digits` significant figures: |actual - printed| <= half a unit of the
// last printed digit.
void expect_printed(double actual, double printed, int digits) {
  const double unit = std::pow(10.0, std::floor(std::log10(std::abs(printed))) - (digits - 1));
  EXPECT_LE(std::abs(actual - printed), 0.5 * unit + 1e-15) << "actual " << actual << ", printed " << printed;
}

// The thesis's rounded matrices (appendix .2; robots/thesis-printed.toml).
using testing::thesis_plant_ss;

// The coefficients of `p` from index `first` on against their printed values (value, significant
// figures), in order.
void expect_printed_coefficients(const Polynomial& p, Eigen::Index first,
                                 std::initializer_list<std::pair<double, int>> printed) {
  Eigen::Index i = first;
  for (const auto& [value, digits] : printed) {
    SCOPED_TRACE("coefficient " + std::to_string(i));
    expect_printed(p(i++), value, digits);
  }
}

TEST(C2d, ZohFirstOrderIsExact) {
  // 1 / (s + a) -> (1 - e^{-a Ts}) / a / (z - e^{-a Ts}), i.e. a / (s + a) has unit DC gain and
  // gives (1 - e^{-a Ts}) / (z - e^{-a Ts}).
  const double a = 3.0, Ts = 0.1, e = std::exp(-a * Ts);
  const TransferFunction gd = c2d(tf(poly({1}), poly({1, a})), Ts);
  EXPECT_EQ(gd.ts(), Ts);
  expect_tf_near(gd, poly({(1 - e) / a}), poly({1, -e}), 1e-15);
  expect_tf_near(c2d(tf(poly({a}), poly({1, a})), Ts), poly({1 - e}), poly({1, -e}), 1e-15);
  // The state-space result is the scalar pair directly.
  const StateSpace sd =
      c2d(ss(Matrix::Constant(1, 1, -a), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1)), Ts);
  EXPECT_NEAR(sd.A()(0, 0), e, 1e-16);
  EXPECT_NEAR(sd.B()(0, 0), (1 - e) / a, 1e-16);
}

TEST(C2d, ZohDoubleIntegrator) {
  Matrix A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const double Ts = 0.25;
  const StateSpace sd = c2d(ss(A, B, Matrix::Identity(2, 2), Matrix::Zero(2, 1)), Ts, C2dMethod::kZoh);
  Matrix Ad(2, 2), Bd(2, 1);
  Ad << 1, Ts, 0, 1;
  Bd << Ts * Ts / 2, Ts;
  EXPECT_LT((sd.A() - Ad).norm(), 1e-15);
  EXPECT_LT((sd.B() - Bd).norm(), 1e-15);
  EXPECT_EQ(sd.C(), Matrix::Identity(2, 2));
  // Transfer function Ts^2 / 2 (z + 1) / (z - 1)^2.
  const TransferFunction g = c2d(tf(poly({1}), poly({1, 0, 0})), Ts);
  expect_tf_near(g, poly({Ts * Ts / 2, Ts * Ts / 2}), poly({1, -2, 1}), 1e-14);
}

TEST(C2d, FohIntegratorsAreTrapezoidAndSimpson) {
  const double Ts = 0.2;
  // Triangle hold of 1/s: the trapezoidal rule Ts/2 (z + 1)/(z - 1).
  expect_tf_near(c2d(tf(poly({1}), poly({1, 0})), Ts, C2dMethod::kFoh), poly({Ts / 2, Ts / 2}), poly({1, -1}),
                 1e-15);
  // Of 1/s^2: Ts^2/6 (z^2 + 4 z + 1) / (z - 1)^2.
  const double k = Ts * Ts / 6;
  expect_tf_near(c2d(tf(poly({1}), poly({1, 0, 0})), Ts, C2dMethod::kFoh), poly({k, 4 * k, k}),
                 poly({1, -2, 1}), 1e-15);
}

TEST(C2d, FohIsExactForRampInputs) {
  // 1/(s + a) driven by u(t) = t: x(t) = t/a - (1 - e^{-a t})/a^2. The FOH model with
  // u[k] = k Ts reproduces y[k] = x(k Ts) at every sample.
  const double a = 2.0, Ts = 0.05;
  const StateSpace sd = c2d(ss(tf(poly({1}), poly({1, a}))), Ts, C2dMethod::kFoh);
  Vector xi = Vector::Zero(1);  // xi[0] = x(0) - Gamma2 u[0] = 0 for u[0] = 0
  for (int k = 0; k <= 40; ++k) {
    const double t = k * Ts, u = t;
    const double y = (sd.C() * xi)(0) + sd.D()(0, 0) * u;
    EXPECT_NEAR(y, t / a - (1 - std::exp(-a * t)) / (a * a), 1e-15) << "k = " << k;
    xi = sd.A() * xi + sd.B() * u;
  }
}

// The 2 x 2 system of Octave's control package self-tests of c2d and d2c (@lti/c2d.m, control 3.4.0).
StateSpace octave_selftest_system() {
  Matrix A(2, 2), B(2, 2), C(2, 2), D(2, 2);
  A << 1.0, 0.5, 0.5, 1.0;
  B << 0.0, -1.0, 1.0, 0.0;
  C << -1.0, 0.0, 0.0, 1.0;
  D << 1.0, 0.0, 0.0, -1.0;
  return ss(A, B, C, D);
}

// The first-order-hold case of Octave's control package self-tests (@lti/c2d.m, control 3.4.0),
// printed there to 4 decimals.
TEST(C2d, FohMatchesOctaveSelfTest) {
  const StateSpace sys = octave_selftest_system();
  const StateSpace d = c2d(sys, 2.0, C2dMethod::kFoh);
  Matrix Ae(2, 2), Be(2, 2), De(2, 2);
  Ae << 11.4019, 8.6836, 8.6836, 11.4019;
  Be << 37.5206, -43.4256, 43.4256, -37.5206;
  De << -0.0690, 2.5056, 2.5056, -2.0690;
  EXPECT_LE((d.A() - Ae).cwiseAbs().maxCoeff(), 0.5e-4);
  EXPECT_LE((d.B() - Be).cwiseAbs().maxCoeff(), 0.5e-4);
  EXPECT_EQ(d.C(), sys.C());
  EXPECT_LE((d.D() - De).cwiseAbs().maxCoeff(), 0.5e-4);
}

TEST(C2d, TustinIsTheBilinearSubstitution) {
  // G(s) = (s + 3) / (s^2 + 2 s + 10); H(z) = G(2/Ts (z - 1)/(z + 1)) at a few points.
  const TransferFunction g = tf(poly({1, 3}), poly({1, 2, 10}));
  const double Ts = 0.1;
  const StateSpace hs = c2d(ss(g), Ts, C2dMethod::kTustin);
  const TransferFunction h = tf(hs);
  for (Complex z : {Complex(0.3, 0.4), Complex(-0.5, 0.1), Complex(2.0, -1.0), Complex(1.0, 0.5)}) {
    const Complex s = 2.0 / Ts * (z - 1.0) / (z + 1.0);
    EXPECT_LT(std::abs(h(z) - g(s)), 1e-12 * std::abs(g(s)));
  }
  // The balanced realization: B and C carry sqrt(Ts) each.
  const Matrix I = Matrix::Identity(2, 2);
  const Matrix W = (I - Ts / 2 * ss(g).A()).inverse();
  EXPECT_LT((hs.B() - std::sqrt(Ts) * W * ss(g).B()).norm(), 1e-14);
}

TEST(C2d, TustinPrewarpMatchesAtTheWarpFrequency) {
  // A lightly damped resonance at 30 rad/s sampled at 20 Hz: plain Tustin moves the peak,
  // pre-warping at 30 rad/s makes H(e^{j w0 Ts}) = G(j w0) exactly.
  const TransferFunction g = tf(poly({900}), poly({1, 3, 900}));
  const double Ts = 0.05, w0 = 30.0;
  const TransferFunction h = c2d(g, Ts, C2dMethod::kTustin, w0);
  const Complex gw = g(Complex(0, w0));
  const Complex hw = h(std::exp(Complex(0, w0 * Ts)));
  EXPECT_LT(std::abs(hw - gw), 1e-11 * std::abs(gw));
  const TransferFunction plain = c2d(g, Ts, C2dMethod::kTustin);
  EXPECT_GT(std::abs(plain(std::exp(Complex(0, w0 * Ts))) - gw), 0.1 * std::abs(gw));
  // DC is preserved by both.
  EXPECT_NEAR(h(1.0).real(), 1.0, 1e-12);
}

TEST(C2d, MatchedFirstAndSecondOrder) {
  const double Ts = 0.1;
  // 1/(s + a): pole e^{-a Ts}, no zero, gain matched at DC: (1 - e^{-a Ts}) / a / (z - e^{-a Ts}).
  const double a = 4.0, e = std::exp(-a * Ts);
  const Zpk g1 =
      c2d(zpk(CVector(0), (CVector(1) << Complex(-a, 0)).finished(), 1.0), Ts, C2dMethod::kMatched);
  ASSERT_EQ(g1.zeros().size(), 0);
  EXPECT_NEAR(g1.poles()(0).real(), e, 1e-16);
  EXPECT_NEAR(g1.gain(), (1 - e) / a, 1e-16);
  // w^2 / (s^2 + 2 zeta w s + w^2): poles e^{p Ts}, one zero at -1 (relative degree 2), DC gain 1.
  const double w = 5.0, zeta = 0.3;
  const TransferFunction g2 = tf(poly({w * w}), poly({1, 2 * zeta * w, w * w}));
  const Zpk d2 = c2d(zpk(g2), Ts, C2dMethod::kMatched);
  ASSERT_EQ(d2.zeros().size(), 1);
  EXPECT_NEAR(std::abs(d2.zeros()(0) - Complex(-1, 0)), 0.0, 1e-15);
  ASSERT_EQ(d2.poles().size(), 2);
  const Complex p(-zeta * w, w * std::sqrt(1 - zeta * zeta));
  const Complex pd = std::exp(p * Ts);
  const double mind = std::min(std::abs(d2.poles()(0) - pd), std::abs(d2.poles()(1) - pd));
  EXPECT_LT(mind, 1e-14);
  EXPECT_NEAR(d2(1.0).real(), 1.0, 1e-13);
  // The tf overload maps directly and agrees; the ss overload realizes the same function.
  const TransferFunction t2 = c2d(g2, Ts, C2dMethod::kMatched);
  const TransferFunction s2 = tf(c2d(ss(g2), Ts, C2dMethod::kMatched));
  for (Complex z : {Complex(0.2, 0.3), Complex(-0.7, 0.0), Complex(1.5, 1.0)}) {
    EXPECT_LT(std::abs(t2(z) - d2(z)), 1e-12 * std::abs(d2(z)));
    EXPECT_LT(std::abs(s2(z) - d2(z)), 1e-11 * std::abs(d2(z)));
  }
}

TEST(C2d, MatchedIntegratorMatchesAwayFromDc) {
  // 1/(s (s + 1)): DC gain is infinite, so the gain is matched at s0 = 0.1/Ts, z0 = e^{0.1}.
  const double Ts = 0.5;
  const TransferFunction g = tf(poly({1}), poly({1, 1, 0}));
  const TransferFunction h = c2d(g, Ts, C2dMethod::kMatched);
  const double s0 = 0.1 / Ts;
  EXPECT_NEAR(h(std::exp(s0 * Ts)).real(), g(s0).real(), 1e-12 * std::abs(g(s0)));
  // Poles 1 and e^{-Ts}, one zero at -1.
  const CVector z = poly_roots(h.num());
  ASSERT_EQ(z.size(), 1);
  EXPECT_NEAR(z(0).real(), -1.0, 1e-12);
  EXPECT_NEAR(h.den()(1), -(1 + std::exp(-Ts)), 1e-14);
  EXPECT_NEAR(h.den()(2), std::exp(-Ts), 1e-14);
}

TEST(C2d, MatchedNeedsSiso) {
  const StateSpace mimo =
      ss(-Matrix::Identity(2, 2), Matrix::Identity(2, 2), Matrix::Identity(2, 2), Matrix::Zero(2, 2));
  EXPECT_THROW(c2d(mimo, 0.1, C2dMethod::kMatched), DimensionError);
}

// Thesis §3.2.1, eq. (3.6): c2d(feedback(G, C), 0.01, 'zoh') with the PD C(s) = Kd s + Kp,
// Kp = -2209, Kd = -70, printed with 4 significant figures.
TEST(C2d, ThesisPdClosedLoopEq36) {
  const TransferFunction G = tf(thesis_plant_ss());
  const TransferFunction pd = tf(poly({-70, -2209}), poly({1}));
  const TransferFunction H = feedback(G, pd);
  ASSERT_EQ(H.order(), 3);
  const TransferFunction Hd = tf(c2d(ss(H), 0.01, C2dMethod::kZoh));
  ASSERT_EQ(Hd.den().size(), 4);
  ASSERT_EQ(Hd.num().size(), 3);
  expect_printed_coefficients(Hd.num(), 0, {{-4.009e-5, 4}, {8.608e-6, 4}, {3.148e-5, 4}});
  EXPECT_EQ(Hd.den()(0), 1.0);
  expect_printed_coefficients(Hd.den(), 1, {{-2.334, 4}, {1.819, 4}, {-0.4852, 4}});
  // The tf overload gives the same function.
  const TransferFunction Hd2 = c2d(H, 0.01);
  for (Eigen::Index i = 0; i < 4; ++i) EXPECT_NEAR(Hd2.den()(i), Hd.den()(i), 1e-12);
}

// Thesis §3.2.2, eq. (3.7): the PID C(s) = (Kd s^2 + Kp s + Ki) / s, Kp = -280, Ki = -60, Kd = -23.
TEST(C2d, ThesisPidClosedLoopEq37) {
  const TransferFunction G = tf(thesis_plant_ss());
  const TransferFunction pid = tf(poly({-23, -280, -60}), poly({1, 0}));
  const TransferFunction H = feedback(G, pid);
  ASSERT_EQ(H.order(), 4);
  const TransferFunction Hd = tf(c2d(ss(H), 0.01, C2dMethod::kZoh));
  ASSERT_EQ(Hd.den().size(), 5);
  ASSERT_EQ(Hd.num().size(), 4);
  expect_printed_coefficients(Hd.num(), 0, {{-4.721e-5, 4}, {5.087e-5, 4}, {3.989e-5, 4}, {-4.355e-5, 4}});
  expect_printed_coefficients(Hd.den(), 1, {{-3.768, 4}, {5.321, 4}, {-3.338, 4}, {0.785, 3}});
}

TEST(D2c, ZohRoundTrip) {
  Matrix A(3, 3), B(3, 2), C(1, 3), D(1, 2);
  A << -1, 2, 0, -2, -1, 0.5, 0, 0.3, -4;
  B << 1, 0, 0, 1, 0.5, -1;
  C << 1, 0, 2;
  D << 0.1, 0;
  const StateSpace s = ss(A, B, C, D);
  const StateSpace back = d2c(c2d(s, 0.05));
  EXPECT_TRUE(back.timebase().is_continuous());
  EXPECT_LT((back.A() - A).norm(), 1e-11);
  EXPECT_LT((back.B() - B).norm(), 1e-11);
  EXPECT_EQ(back.D(), D);
}

TEST(D2c, ZohRoundTripWithIntegrators) {
  // Double integrator: Ad has the eigenvalue 1 twice (a Jordan block); log stays well defined.
  Matrix A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const StateSpace back = d2c(c2d(ss(A, B, Matrix::Identity(2, 2), Matrix::Zero(2, 1)), 0.1));
  EXPECT_LT((back.A() - A).norm(), 1e-12);
  EXPECT_LT((back.B() - B).norm(), 1e-12);
}

TEST(D2c, TustinRoundTripWithAndWithoutPrewarp) {
  const StateSpace s = octave_selftest_system();
  for (double w0 : {0.0, 1.0}) {
    const StateSpace back = d2c(c2d(s, 0.2, C2dMethod::kTustin, w0), C2dMethod::kTustin, w0);
    EXPECT_LT((back.A() - s.A()).norm(), 1e-13);
    EXPECT_LT((back.B() - s.B()).norm(), 1e-13);
    EXPECT_LT((back.C() - s.C()).norm(), 1e-13);
    EXPECT_LT((back.D() - s.D()).norm(), 1e-13);
  }
}

TEST(D2c, NoRealLogarithm) {
  // z = -0.5 (negative real axis) and z = 0 (a pure delay) have no continuous ZOH preimage.
  EXPECT_THROW(
      d2c(ss(Matrix::Constant(1, 1, -0.5), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1), 0.1)),
      NoSolution);
  Matrix Ad(2, 2);
  Ad << 0.5, 0, 0, 0;
  EXPECT_THROW(d2c(ss(Ad, Matrix::Ones(2, 1), Matrix::Ones(1, 2), Matrix::Zero(1, 1), 0.1)), NoSolution);
  // Tustin: a pole at z = -1 is the image of s = infinity.
  EXPECT_THROW(
      d2c(ss(Matrix::Constant(1, 1, -1.0), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1), 0.1),
          C2dMethod::kTustin),
      NoSolution);
  // A complex pair with negative real part is fine (it is e^{s Ts} of a fast oscillation).
  Matrix R(2, 2);
  R << -0.5, 0.6, -0.6, -0.5;
  EXPECT_NO_THROW(d2c(ss(R, Matrix::Ones(2, 1), Matrix::Ones(1, 2), Matrix::Zero(1, 1), 0.1)));
}

TEST(C2d, Errors) {
  const StateSpace s = thesis_plant_ss();
  const StateSpace sd = c2d(s, 0.01);
  EXPECT_THROW(c2d(sd, 0.01), TimebaseError);
  EXPECT_THROW(d2c(s), TimebaseError);
  EXPECT_THROW(c2d(s, 0.0), InvalidArgument);
  EXPECT_THROW(c2d(s, -0.01), InvalidArgument);
  EXPECT_THROW(c2d(s, std::nan("")), InvalidArgument);
  EXPECT_THROW(c2d(s, INFINITY), InvalidArgument);
  EXPECT_THROW(c2d(s, 0.01, C2dMethod::kTustin, -1.0), InvalidArgument);
  EXPECT_THROW(c2d(s, 0.01, C2dMethod::kTustin, std::numbers::pi / 0.01), InvalidArgument);
  EXPECT_THROW(c2d(s, 0.01, C2dMethod::kZoh, 10.0), InvalidArgument);
  EXPECT_THROW(d2c(sd, C2dMethod::kFoh), InvalidArgument);
  EXPECT_THROW(d2c(sd, C2dMethod::kMatched), InvalidArgument);
  // Tustin with a pole exactly at s = 2/Ts.
  EXPECT_THROW(
      c2d(ss(Matrix::Constant(1, 1, 200.0), Matrix::Ones(1, 1), Matrix::Ones(1, 1), Matrix::Zero(1, 1)), 0.01,
          C2dMethod::kTustin),
      NoSolution);
  EXPECT_THROW(c2d(tf(poly({1}), poly({1, 1}), 0.1), 0.1), TimebaseError);
  // An improper transfer function has no realization (except through matched).
  EXPECT_THROW(c2d(tf(poly({1, 0}), poly({1})), 0.1), InvalidArgument);
}

TEST(C2d, StaticGain) {
  const StateSpace g = ss(Matrix::Constant(1, 1, 2.5));
  for (C2dMethod m : {C2dMethod::kZoh, C2dMethod::kFoh, C2dMethod::kTustin}) {
    const StateSpace d = c2d(g, 0.1, m);
    EXPECT_EQ(d.nx(), 0);
    EXPECT_DOUBLE_EQ(d.D()(0, 0), 2.5);
  }
}

// Compares c2d(plant, Ts, zoh / tustin) with the matrices under `disc` ({"Ts", "zoh": {A, B, C,
// D}, "tustin": {...}}), entrywise relative to the largest entry of each matrix.
void expect_discrete_matches(const StateSpace& plant, const nlohmann::json& disc, const std::string& label) {
  const double Ts = disc.at("Ts").get<double>();
  for (auto [key, method] : {std::pair{"zoh", C2dMethod::kZoh}, std::pair{"tustin", C2dMethod::kTustin}}) {
    const auto& ref = disc.at(key);
    const StateSpace d = c2d(plant, Ts, method);
    for (auto [name, ours] :
         {std::pair{"A", &d.A()}, std::pair{"B", &d.B()}, std::pair{"C", &d.C()}, std::pair{"D", &d.D()}}) {
      const Matrix theirs = matrix_of(ref.at(name));
      ASSERT_EQ(ours->rows(), theirs.rows()) << label << " " << key << " " << name;
      ASSERT_EQ(ours->cols(), theirs.cols()) << label << " " << key << " " << name;
      EXPECT_LE((*ours - theirs).cwiseAbs().maxCoeff(), 1e-13 * std::max(1.0, theirs.cwiseAbs().maxCoeff()))
          << label << " " << key << " " << name;
    }
  }
}

// Octave reference (tests/oracle/design_reference.m, key "discrete"): c2d at Ts = 0.01 of the
// motorcycle model of every robot file, zoh and tustin.
TEST(C2d, MatchesOctaveOnMotorcycleModels) {
  int checked = 0;
  for (const char* robot : {"thesis-printed", "arduino-kit-rev2", "appendix-geometry", "heavy-wheel"}) {
    const nlohmann::json j = load_oracle(std::string("design_") + robot + ".json");  // throws if missing
    const auto& p = j.at("plant");
    const StateSpace plant =
        ss(matrix_of(p.at("A")), matrix_of(p.at("B")), matrix_of(p.at("C")), matrix_of(p.at("D")));
    expect_discrete_matches(plant, j.at("discrete"), robot);
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

// Octave reference (tests/oracle/generic_reference.m): three plants that are not the motorcycle,
// among them a MIMO one.
TEST(C2d, MatchesOctaveOnGenericPlants) {
  const nlohmann::json j = load_oracle("generic.json");  // throws if missing
  for (const char* name : {"mimo4", "double_integrator", "oscillator"}) {
    const auto& p = j.at(name);
    const StateSpace plant =
        ss(matrix_of(p.at("A")), matrix_of(p.at("B")), matrix_of(p.at("C")), matrix_of(p.at("D")));
    expect_discrete_matches(plant, p.at("discrete"), name);
  }
}

}  // namespace
}  // namespace motobalance::lti
