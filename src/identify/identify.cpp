// The output-error fit of docs/identification.md: Levenberg-Marquardt on the groups the logs inform
// and each log's nuisance parameters, the residuals weighted per signal, the covariance from the
// information matrix, and the groups the logs do not determine kept from the prior.
#include "motobalance/identify/identify.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "balance_model.hpp"
#include "log_model.hpp"
#include "motobalance/core/error.hpp"

namespace motobalance::identify {

namespace {

using embedded::ExperimentKind;
constexpr std::size_t gi(Group g) { return static_cast<std::size_t>(g); }

// Which groups a log of `kind` informs (docs/identification.md, "What each experiment gives").
bool informs(ExperimentKind kind, Group g) {
  switch (kind) {
    case ExperimentKind::kWheel:
      return g == Group::kA || g == Group::kKe || g == Group::kC || g == Group::kU;
    case ExperimentKind::kRelease:
      // gamma / a = I_w / J sets how much of the wheel's friction and back-EMF torque turns the
      // frame: with a Coulomb friction of tens of rad/s² that is a few percent of alpha theta, so a
      // gamma kept from the prior biased alpha by 1e-3 (noise-free logs). Fitted, it is kept from
      // the prior only when the release does not determine it (the relative-sigma rule).
      return g == Group::kAlpha || g == Group::kGamma;
    case ExperimentKind::kBalance:
      // The motor turns the frame (gamma) against gravity (alpha), and the delay shapes the response
      // to each command; the wheel's groups enter too, but through its speed, which the windows'
      // initial states and a 48-count encoder leave poorly determined: they come from a wheel log.
      return g == Group::kAlpha || g == Group::kGamma || g == Group::kDelay;
    default:
      return false;
  }
}

// The signals of a log: 0 θ, 1 θ̇, 2 φ. A held wheel's IMU reads only its offsets.
constexpr int kSignals = 3;
bool uses(const detail::LogData& d, int s) { return !d.clamped || s == 2; }
const char* signal_name(int s) { return s == 0 ? "theta" : s == 1 ? "theta_dot" : "phi"; }
const char* signal_unit(int s) { return s == 1 ? "rad/s" : "rad"; }

// One fitted parameter: a group (log-scaled: value = prior e^x; c linear: value = prior + scale x),
// a release's initial state (dynamic: the log is simulated again for its Jacobian), an offset of
// one signal of one log (linear: its Jacobian column is known), or a component of a balance
// window's initial state (dynamic, but only that window is simulated again for its Jacobian).
struct Param {
  enum Kind { kGroup, kTheta0, kThetaDot0, kOffset, kWindow } kind;
  std::size_t group = 0;   // kGroup
  std::size_t log = 0;     // the others
  int signal = 0;          // kOffset; kWindow: the state's component (detail::kWindowStates)
  double scale = 1.0;      // the value per unit of x
  std::size_t window = 0;  // kWindow
};

// A balance window's state component c (robot::RobotState's order) in x.
double& component(robot::RobotState& x, int c) {
  return c == 0 ? x.theta : c == 1 ? x.theta_dot : c == 2 ? x.omega : x.phi;
}

// The groups fitted on a linear scale (value = prior + scale x): c and the delay, which may be 0 (a
// log scale could not leave a prior of 0); the others on a log scale (value = prior e^x).
constexpr bool linear(std::size_t g) { return g == gi(Group::kC) || g == gi(Group::kDelay); }

// The spread of gamma about the prior's, on its log scale: the pseudo-measurement that keeps a gamma
// the release barely determines near the prior while its uncertainty still enters alpha's. A
// standard deviation, not a range: over 20000 robots within ±20 % per parameter
// (testing::random_robot) log(γ / γ_kit) has a standard deviation of 0.229 (0.3, the earlier value,
// was nearer the half-range of the ±35 % most of them fall in, and widened alpha's σ by as much).
constexpr double kGammaPriorSigma = 0.23;

// The Newey-West estimate's lags, ticks: the quantization's memory (a signal moving slowly stays in
// a quantum for a few ticks), for the signals whose noise does not dither it (the encoder; see
// Fit::white_noise). On the simulated logs of docs/identification.md, 10 ticks with the
// jitter's share modelled gave 1σ coverages of 65-69 %; a window of n/10 ticks counted much of the
// jitter's slow response twice (72-79 %).
constexpr long kNeweyWestLags = 10;
// Σ_t Σ_s w(|t − s|) g_t g_sᵀ over the columns g_t of G, w(l) = 1 − l/(L+1) for l <= L = lags
// (0 beyond): G B Gᵀ with B the banded Bartlett matrix, B Gᵀ by the band (p n (2L+1) operations
// rather than a p × p product per lag: a balance log has hundreds of parameters).
Eigen::MatrixXd bartlett_sum(const Eigen::MatrixXd& G, Eigen::Index lags) {
  const Eigen::Index n = G.cols();
  Eigen::MatrixXd H = G;  // H = G B, column by column
  for (Eigen::Index lag = 1; lag <= lags; ++lag) {
    const double w = 1.0 - static_cast<double>(lag) / static_cast<double>(lags + 1);
    H.rightCols(n - lag) += w * G.leftCols(n - lag);
    H.leftCols(n - lag) += w * G.rightCols(n - lag);
  }
  return H * G.transpose();
}

// JᵀJ of a Jacobian that is mostly zeros: a balance window's state touches only that window's rows,
// so the product of the sparse matrix costs a fraction of the dense one (hundreds of columns).
Eigen::MatrixXd sparse_gram(const Eigen::MatrixXd& J) {
  const Eigen::SparseMatrix<double> s = J.sparseView();
  return Eigen::MatrixXd(s.transpose() * s);
}

class Fit {
 public:
  Fit(const std::vector<detail::LogData>& data, const plant::RobotSource& prior, const GroupValues& g0,
      const IdentifyOptions& o)
      : data_(data), prior_(prior), g0_(g0), o_(o), weight_(data.size()) {
    for (std::size_t l = 0; l < data.size(); ++l) {
      weight_[l] = {1.0 / data[l].sigma_theta, 1.0 / data[l].sigma_theta_dot, 1.0 / data[l].sigma_phi};
    }
    const plant::RobotParameters& p = *prior.robot;
    c_scale_ = std::max(g0[gi(Group::kC)], 1e-3 / p.I_w_C);
    windows_.resize(data.size());
    for (std::size_t l = 0; l < data.size(); ++l) {
      if (balance(l)) windows_[l] = detail::balance_windows(data[l], prior, o.balance_window);
    }
  }

  bool balance(std::size_t l) const { return data_[l].log->kind == ExperimentKind::kBalance; }
  bool any_balance() const {
    for (std::size_t l = 0; l < data_.size(); ++l)
      if (balance(l)) return true;
    return false;
  }
  const std::vector<detail::Window>& windows(std::size_t l) const { return windows_[l]; }

  double c_scale() const { return c_scale_; }
  // A linear group's value per unit of x, which is also the floor its relative spread is taken
  // against: c's (max(c_prior, 1 mN m / I_w)) and the delay's (a tenth of the period).
  double scale_of(std::size_t g) const {
    return g == gi(Group::kC) ? c_scale_ : g == gi(Group::kDelay) ? 0.1 * prior_.hardware.timing.ts : 1.0;
  }

  // Back to the sensor model's weights (before reweight()).
  void reset_weights() {
    for (std::size_t l = 0; l < data_.size(); ++l)
      weight_[l] = {1.0 / data_[l].sigma_theta, 1.0 / data_[l].sigma_theta_dot, 1.0 / data_[l].sigma_phi};
  }

  // The weighted squared residuals at x (infinity where the model fails).
  double cost(const Eigen::VectorXd& x) const {
    Eigen::VectorXd r;
    return residuals(x, r) ? r.squaredNorm() : std::numeric_limits<double>::infinity();
  }

  // The parameters for the free groups `free` and every log's nuisance, and their start.
  void setup(const std::vector<std::size_t>& free) {
    params_.clear();
    x0_.clear();
    for (std::size_t g : free) {
      params_.push_back({Param::kGroup, g, 0, 0, scale_of(g)});
      x0_.push_back(0.0);
    }
    for (std::size_t l = 0; l < data_.size(); ++l) {
      const detail::LogData& d = data_[l];
      if (balance(l)) {
        add_windows(l);
        continue;
      }
      if (!d.clamped) {
        params_.push_back({Param::kTheta0, 0, l, 0, 1.0});
        x0_.push_back(d.theta[0]);
        params_.push_back({Param::kThetaDot0, 0, l, 0, 1.0});
        x0_.push_back(d.theta_dot[0]);
      }
      for (int s = 0; s < kSignals; ++s) {
        if (!uses(d, s)) continue;
        params_.push_back({Param::kOffset, 0, l, s, 1.0});
        // The encoder's floor: the count's angle is on average half a count below the wheel's.
        x0_.push_back(s == 2 ? d.phi[0] + 0.5 * 2.0 * 3.141592653589793 / prior_.hardware.sensors.encoder_cpr
                             : 0.0);
      }
    }
    rows_ = 0;
    row0_.assign(data_.size(), {0, 0, 0});
    for (std::size_t l = 0; l < data_.size(); ++l) {
      for (int s = 0; s < kSignals; ++s) {
        if (!uses(data_[l], s)) continue;
        row0_[l][static_cast<std::size_t>(s)] = rows_;
        rows_ += data_[l].n;
      }
    }
    // gamma's prior: one pseudo-measurement row, log(gamma / gamma_prior) / kGammaPriorSigma (not
    // with a balance log, which determines gamma itself).
    gamma_param_.reset();
    for (std::size_t i = 0; i < params_.size(); ++i)
      if (params_[i].kind == Param::kGroup && params_[i].group == gi(Group::kGamma) && !any_balance())
        gamma_param_ = i;
    if (gamma_param_) ++rows_;
  }

  // A balance log's nuisance: its IMU's offsets and each window's initial state, started from the
  // log's own readings (the encoder's origin is each window's wheel angle).
  void add_windows(std::size_t l) {
    const detail::LogData& d = data_[l];
    for (int s = 0; s < 2; ++s) {
      params_.push_back({Param::kOffset, 0, l, s, 1.0});
      x0_.push_back(0.0);
    }
    const double count_angle = 2.0 * 3.141592653589793 / prior_.hardware.sensors.encoder_cpr;
    for (std::size_t w = 0; w < windows_[l].size(); ++w) {
      robot::RobotState guess = detail::window_start_guess(d, windows_[l][w], count_angle);
      for (int c = 0; c < detail::kWindowStates; ++c) {
        params_.push_back({Param::kWindow, 0, l, c, 1.0, w});
        x0_.push_back(component(guess, c));
      }
    }
  }

  const std::vector<Param>& params() const { return params_; }
  const std::vector<double>& start() const { return x0_; }

  GroupValues groups(const Eigen::VectorXd& x) const {
    GroupValues g = g0_;
    for (std::size_t i = 0; i < params_.size(); ++i) {
      const Param& p = params_[i];
      if (p.kind != Param::kGroup) continue;
      // c is not clamped at 0: a clamp would leave a flat cost below it where the fit stalls (a
      // friction that starts at a prior of 0 never left it); a step to c < 0 is refused by
      // robot_with_groups, so Levenberg-Marquardt shortens it instead.
      g[p.group] = linear(p.group) ? g0_[p.group] + p.scale * x(static_cast<Eigen::Index>(i))
                                   : g0_[p.group] * std::exp(x(static_cast<Eigen::Index>(i)));
    }
    return g;
  }

  // The predicted outputs of log l at x (nullopt: no robot has these groups).
  std::optional<PredictedLog> predict(std::size_t l, const Eigen::VectorXd& x,
                                      std::optional<detail::DelayShift> shift = std::nullopt) const {
    double th0 = 0, thd0 = 0;
    for (std::size_t i = 0; i < params_.size(); ++i) {
      if (params_[i].log != l) continue;
      if (params_[i].kind == Param::kTheta0) th0 = x(static_cast<Eigen::Index>(i));
      if (params_[i].kind == Param::kThetaDot0) thd0 = x(static_cast<Eigen::Index>(i));
    }
    try {
      const GroupValues g = groups(x);
      const plant::RobotSource robot = robot_with_groups(prior_, g);
      if (balance(l)) return predict_windows(l, x, robot, g[gi(Group::kDelay)]);
      return detail::simulate(data_[l], robot, g[gi(Group::kDelay)], th0, thd0, o_.substeps, shift);
    } catch (const InvalidArgument&) {
      return std::nullopt;
    }
  }

  // The first parameter of balance log l's window w (its θ; the other components follow).
  std::size_t window_param(std::size_t l, std::size_t w) const {
    for (std::size_t i = 0; i < params_.size(); ++i)
      if (params_[i].kind == Param::kWindow && params_[i].log == l && params_[i].window == w) return i;
    throw NoSolution("identify: a balance window without its parameters");
  }

  robot::RobotState window_state(std::size_t l, std::size_t w, const Eigen::VectorXd& x) const {
    robot::RobotState s;
    const std::size_t i0 = window_param(l, w);
    for (int c = 0; c < detail::kWindowStates; ++c)
      component(s, c) = x(static_cast<Eigen::Index>(i0 + static_cast<std::size_t>(c)));
    return s;
  }

  // Balance log l's outputs, window by window, each from its own initial state in x.
  PredictedLog predict_windows(std::size_t l, const Eigen::VectorXd& x, const plant::RobotSource& robot,
                               double delay) const {
    const detail::LogData& d = data_[l];
    PredictedLog out{std::vector<double>(d.n), std::vector<double>(d.n), std::vector<double>(d.n)};
    const detail::WindowModel model(robot, delay, o_.substeps);
    for (std::size_t w = 0; w < windows_[l].size(); ++w)
      model.predict(d, windows_[l][w], window_state(l, w, x), out);
    return out;
  }

  double offset(std::size_t l, int s, const Eigen::VectorXd& x) const {
    for (std::size_t i = 0; i < params_.size(); ++i) {
      const Param& p = params_[i];
      if (p.kind == Param::kOffset && p.log == l && p.signal == s) return x(static_cast<Eigen::Index>(i));
    }
    return 0.0;
  }

  // Writes the weighted residuals of log l into r; false when the model cannot be simulated.
  bool residuals(std::size_t l, const Eigen::VectorXd& x, Eigen::VectorXd& r) const {
    const std::optional<PredictedLog> p = predict(l, x);
    if (!p) return false;
    const detail::LogData& d = data_[l];
    for (int s = 0; s < kSignals; ++s) {
      if (!uses(d, s)) continue;
      const std::vector<double>& meas = s == 0 ? d.theta : s == 1 ? d.theta_dot : d.phi;
      const std::vector<double>& pred = s == 0 ? p->theta : s == 1 ? p->theta_dot : p->phi;
      const double off = offset(l, s, x);
      const double w = weight_[l][static_cast<std::size_t>(s)];
      const Eigen::Index r0 = static_cast<Eigen::Index>(row0_[l][static_cast<std::size_t>(s)]);
      for (std::size_t k = 0; k < d.n; ++k)
        r(r0 + static_cast<Eigen::Index>(k)) = w * (meas[k] - pred[k] - off);
    }
    return true;
  }

  bool residuals(const Eigen::VectorXd& x, Eigen::VectorXd& r) const {
    r.resize(static_cast<Eigen::Index>(rows_));
    for (std::size_t l = 0; l < data_.size(); ++l) {
      if (!residuals(l, x, r)) return false;
    }
    if (gamma_param_) r(r.size() - 1) = x(static_cast<Eigen::Index>(*gamma_param_)) / kGammaPriorSigma;
    return true;
  }

  // Whether parameter i changes the outputs of log l.
  bool affects(const Param& p, std::size_t l) const {
    if (p.kind != Param::kGroup) return p.log == l;
    // A held frame does not see the lean's groups.
    return !(data_[l].clamped && (p.group == gi(Group::kAlpha) || p.group == gi(Group::kGamma)));
  }

  // The Jacobian of the residuals at x (r the residuals there): forward differences for the groups
  // and initial states, the known column for an offset. False when a perturbed model fails.
  // Column i of the Jacobian by the difference of step h; false when a log cannot be simulated there.
  bool difference(std::size_t i, const Eigen::VectorXd& x, const Eigen::VectorXd& r, double h,
                  Eigen::VectorXd& rp, Eigen::MatrixXd& J) const {
    const Param& p = params_[i];
    const auto col = static_cast<Eigen::Index>(i);
    Eigen::VectorXd xp = x;
    xp(col) += h;
    for (std::size_t l = 0; l < data_.size(); ++l) {
      if (!affects(p, l)) continue;
      if (!residuals(l, xp, rp)) return false;
      for (int s = 0; s < kSignals; ++s) {
        if (!uses(data_[l], s)) continue;
        const auto r0 = static_cast<Eigen::Index>(row0_[l][static_cast<std::size_t>(s)]);
        const auto n = static_cast<Eigen::Index>(data_[l].n);
        J.col(col).segment(r0, n) = (rp.segment(r0, n) - r.segment(r0, n)) / h;
      }
    }
    return true;
  }
  // Column i of a balance window's state: only that window's samples depend on it, so only that
  // window is simulated again (forward difference, steps of 1e-7 in the state's units).
  bool window_difference(std::size_t i, const Eigen::VectorXd& x, const Eigen::VectorXd& r,
                         Eigen::MatrixXd& J) const {
    const Param& p = params_[i];
    const detail::Window& win = windows_[p.log][p.window];
    const detail::LogData& d = data_[p.log];
    constexpr double h = 1e-7;
    robot::RobotState s = window_state(p.log, p.window, x);
    component(s, p.signal) += h;
    PredictedLog out{std::vector<double>(d.n), std::vector<double>(d.n), std::vector<double>(d.n)};
    try {
      const GroupValues g = groups(x);
      detail::WindowModel(robot_with_groups(prior_, g), g[gi(Group::kDelay)], o_.substeps)
          .predict(d, win, s, out);
    } catch (const InvalidArgument&) {
      return false;
    }
    for (int sig = 0; sig < kSignals; ++sig) {
      const std::vector<double>& meas = sig == 0 ? d.theta : sig == 1 ? d.theta_dot : d.phi;
      const std::vector<double>& pred = sig == 0 ? out.theta : sig == 1 ? out.theta_dot : out.phi;
      const double off = offset(p.log, sig, x), w = weight_[p.log][static_cast<std::size_t>(sig)];
      const auto r0 = static_cast<Eigen::Index>(row0_[p.log][static_cast<std::size_t>(sig)]);
      for (std::size_t k = win.first; k < win.first + win.count; ++k) {
        const Eigen::Index row = r0 + static_cast<Eigen::Index>(k);
        J(row, static_cast<Eigen::Index>(i)) = (w * (meas[k] - pred[k] - off) - r(row)) / h;
      }
    }
    return true;
  }

  bool jacobian(const Eigen::VectorXd& x, const Eigen::VectorXd& r, Eigen::MatrixXd& J) const {
    J.setZero(static_cast<Eigen::Index>(rows_), static_cast<Eigen::Index>(params_.size()));
    Eigen::VectorXd rp = r;
    for (std::size_t i = 0; i < params_.size(); ++i) {
      const Param& p = params_[i];
      const auto col = static_cast<Eigen::Index>(i);
      if (p.kind == Param::kOffset) {
        const Eigen::Index r0 = static_cast<Eigen::Index>(row0_[p.log][static_cast<std::size_t>(p.signal)]);
        J.col(col)
            .segment(r0, static_cast<Eigen::Index>(data_[p.log].n))
            .setConstant(-weight_[p.log][static_cast<std::size_t>(p.signal)]);
        continue;
      }
      if (p.kind == Param::kWindow) {
        if (!window_difference(i, x, r, J)) return false;
        continue;
      }
      // A forward difference; a backward one where the step forward leaves the model's domain (a
      // robot the groups cannot make, e.g. at the edge of a parameter's rule).
      if (!difference(i, x, r, p.kind == Param::kGroup ? 1e-6 : 1e-7, rp, J) &&
          !difference(i, x, r, p.kind == Param::kGroup ? -1e-6 : -1e-7, rp, J)) {
        return false;
      }
    }
    if (gamma_param_) J(J.rows() - 1, static_cast<Eigen::Index>(*gamma_param_)) = 1.0 / kGammaPriorSigma;
    return true;
  }

  // Levenberg-Marquardt from x (Marquardt's scaling by diag(JᵀJ)). Returns the iterations.
  int minimize(Eigen::VectorXd& x) const {
    Eigen::VectorXd r;
    if (!residuals(x, r))
      throw NoSolution("identify: the prior robot's model cannot be simulated on the logs");
    double cost = r.squaredNorm();
    Eigen::MatrixXd J;
    double lambda = 1e-3;
    int it = 0;
    for (; it < o_.max_iterations; ++it) {
      if (!jacobian(x, r, J)) throw NoSolution("identify: the model cannot be simulated near the estimate");
      const Eigen::MatrixXd A = any_balance() ? sparse_gram(J) : Eigen::MatrixXd(J.transpose() * J);
      const Eigen::VectorXd grad = J.transpose() * r;
      const Eigen::VectorXd D = A.diagonal().cwiseMax(1e-12 * A.diagonal().maxCoeff());
      bool accepted = false;
      double step = 0;
      for (int tries = 0; tries < 12 && !accepted; ++tries) {
        Eigen::MatrixXd M = A;
        M.diagonal() += lambda * D;
        const Eigen::VectorXd dx = -M.ldlt().solve(grad);
        const Eigen::VectorXd xn = x + dx;
        Eigen::VectorXd rn;
        if (residuals(xn, rn) && rn.squaredNorm() < cost) {
          step = (dx.cwiseProduct(D.cwiseSqrt())).norm();
          const double drop = cost - rn.squaredNorm();
          x = xn;
          r = rn;
          const double old = cost;
          cost = r.squaredNorm();
          lambda = std::max(lambda / 3.0, 1e-9);
          accepted = true;
          if (drop <= 1e-10 * old) return it + 1;
        } else {
          lambda *= 4.0;
        }
      }
      if (!accepted || step < 1e-8 * std::sqrt(cost)) return it + 1;
    }
    return it;
  }

  // Reweights each signal by its residuals' standard deviation at x (at least a tenth of the
  // expected one, so an exact fit does not divide by zero).
  void reweight(const Eigen::VectorXd& x) {
    Eigen::VectorXd r;
    if (!residuals(x, r)) return;
    const double dof = std::max(1.0, static_cast<double>(rows_) - static_cast<double>(params_.size()));
    const double f = static_cast<double>(rows_) / dof;
    for (std::size_t l = 0; l < data_.size(); ++l) {
      for (int s = 0; s < kSignals; ++s) {
        if (!uses(data_[l], s)) continue;
        const auto si = static_cast<std::size_t>(s);
        const auto n = static_cast<Eigen::Index>(data_[l].n);
        const double w = weight_[l][si];
        const double rms = r.segment(static_cast<Eigen::Index>(row0_[l][si]), n).norm() / w /
                           std::sqrt(static_cast<double>(n));
        const double expected = 1.0 / expected_weight(l, s);
        weight_[l][si] = 1.0 / std::max(rms * std::sqrt(f), 0.1 * expected);
      }
    }
  }

  double expected_weight(std::size_t l, int s) const {
    const detail::LogData& d = data_[l];
    return 1.0 / (s == 0 ? d.sigma_theta : s == 1 ? d.sigma_theta_dot : d.sigma_phi);
  }
  double weight(std::size_t l, int s) const { return weight_[l][static_cast<std::size_t>(s)]; }

  // Whether signal s's residuals are, by the sensor model, independent from tick to tick: the IMU's
  // (θ, θ̇) when each tick reads a fresh output (imu_period <= ts; a slower IMU is read twice) drawn
  // with a white noise of at least a third of its quantum, which dithers the quantization: the
  // rounding's mean error at a given reading is then below 0.04 of the quantum (its first harmonic
  // damped by exp(−2π² σ²/Δ²)), so two readings of alike leans have errors all but independent.
  // The encoder has no noise: its count's error stays while the wheel is within a count.
  bool white_noise(int s) const {
    if (s == 2) return false;
    const plant::SensorParameters& sp = prior_.hardware.sensors;
    if (!(sp.imu_period <= prior_.hardware.timing.ts * (1.0 + 1e-9))) return false;
    const double noise =
        s == 0 ? sp.tilt_noise_deg : sp.rate_noise_density_dps * std::sqrt(sp.rate_bandwidth_hz);
    const double quantum = s == 0 ? sp.tilt_resolution_deg : sp.rate_resolution_dps;
    return 3.0 * noise >= quantum;
  }

  // The scores' covariance that the delay's jitter adds: tick k's command applied δ_k late, δ_k
  // uniform over the prior's computation_jitter j (variance j²/12, independent from tick to tick),
  // moves the weighted residuals by s_k δ_k, s_k their sensitivity to that tick's instant (a
  // difference of the model; only ticks whose command changes have one). The scores then move by
  // Jᵀ s_k δ_k: S_jit = j²/12 Σ_k (Jᵀ s_k)(Jᵀ s_k)ᵀ. The residuals' Newey-West estimate misses it:
  // each late step persists in φ for the wheel's time constant, far beyond its lags.
  Eigen::MatrixXd jitter_scores(const Eigen::VectorXd& x, const Eigen::MatrixXd& J) const {
    const Eigen::Index p = J.cols();
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(p, p);
    const double j = prior_.hardware.timing.computation_jitter;
    const double delay = groups(x)[gi(Group::kDelay)];
    const double ts = prior_.hardware.timing.ts;
    // A forward difference (backward where the tick's end is too near): the instant enters smoothly.
    const double h = ts - delay >= 0.5 * j ? 0.5 * j : -std::min(0.5 * j, delay);
    if (!(j > 0) || h == 0) return S;
    for (std::size_t l = 0; l < data_.size(); ++l) {
      if (balance(l)) {
        S += window_jitter_scores(l, x, J, h);
        continue;
      }
      const detail::LogData& d = data_[l];
      const std::optional<PredictedLog> base = predict(l, x);
      for (std::size_t k = 0; k < d.n; ++k) {
        if (d.u[k] == (k == 0 ? 0.0 : d.u[k - 1])) continue;
        const std::optional<PredictedLog> up = predict(l, x, detail::DelayShift{k, h});
        if (!base || !up)
          throw NoSolution("identify: the model fails at the estimate with a shifted command");
        Eigen::VectorXd g = Eigen::VectorXd::Zero(p);
        for (int s = 0; s < kSignals; ++s) {
          if (!uses(d, s)) continue;
          const std::vector<double>& a = s == 0 ? up->theta : s == 1 ? up->theta_dot : up->phi;
          const std::vector<double>& b = s == 0 ? base->theta : s == 1 ? base->theta_dot : base->phi;
          const double w = weight_[l][static_cast<std::size_t>(s)];
          const auto r0 = static_cast<Eigen::Index>(row0_[l][static_cast<std::size_t>(s)]);
          // Only the ticks after k move.
          for (std::size_t i = k + 1; i < d.n; ++i) {
            const double sens = -w * (a[i] - b[i]) / h;
            g += J.row(r0 + static_cast<Eigen::Index>(i)).transpose() * sens;
          }
        }
        S += (j * j / 12.0) * g * g.transpose();
      }
    }
    return S;
  }

  // jitter_scores()'s share of balance log l (instants moved by h): a tick's instant moves the
  // samples after it of the windows whose simulation runs through the tick (one, the window leads
  // being a tick), so each command change costs a simulation of its window alone (from the window's
  // fitted start, which the sandwich's nuisance columns then let absorb part of the step).
  Eigen::MatrixXd window_jitter_scores(std::size_t l, const Eigen::VectorXd& x, const Eigen::MatrixXd& J,
                                       double h) const {
    const Eigen::Index p = J.cols();
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(p, p);
    const double j = prior_.hardware.timing.computation_jitter;
    const detail::LogData& d = data_[l];
    const std::vector<detail::Window>& win = windows_[l];
    const GroupValues g = groups(x);
    const detail::WindowModel model(robot_with_groups(prior_, g), g[gi(Group::kDelay)], o_.substeps);
    PredictedLog base{std::vector<double>(d.n), std::vector<double>(d.n), std::vector<double>(d.n)};
    for (std::size_t w = 0; w < win.size(); ++w) model.predict(d, win[w], window_state(l, w, x), base);
    PredictedLog up = base;
    for (std::size_t k = 0; k + 1 < d.n; ++k) {
      if (d.u[k] == (k == 0 ? 0.0 : d.u[k - 1])) continue;
      Eigen::VectorXd gk = Eigen::VectorXd::Zero(p);
      for (std::size_t w = 0; w < win.size(); ++w) {
        const std::size_t end = win[w].first + win[w].count;
        // The window integrates ticks start .. end − 2 (its last sample is read at its tick).
        if (k < win[w].start || k + 2 > end) continue;
        model.predict(d, win[w], window_state(l, w, x), up, detail::DelayShift{k, h});
        for (int s = 0; s < kSignals; ++s) {
          const std::vector<double>& a = s == 0 ? up.theta : s == 1 ? up.theta_dot : up.phi;
          const std::vector<double>& b = s == 0 ? base.theta : s == 1 ? base.theta_dot : base.phi;
          const double wt = weight_[l][static_cast<std::size_t>(s)];
          const auto r0 = static_cast<Eigen::Index>(row0_[l][static_cast<std::size_t>(s)]);
          for (std::size_t i = std::max(k + 1, win[w].first); i < end; ++i) {
            const double sens = -wt * (a[i] - b[i]) / h;
            if (sens != 0.0) gk += J.row(r0 + static_cast<Eigen::Index>(i)).transpose() * sens;
          }
        }
      }
      S += (j * j / 12.0) * gk * gk.transpose();
    }
    return S;
  }

  // The covariance of x at x. With white residuals it would be (JᵀJ)⁻¹ (the weights make each
  // signal's residual of unit variance); but the residuals are not white: the encoder's and the
  // IMU's quantization errors stay alike from tick to tick while a signal moves slowly, and the
  // delay's jitter is filtered by the plant. So the middle of the sandwich A⁻¹ S A⁻¹ (A = JᵀJ) is
  // the Newey-West estimate of the scores' covariance (Newey & West, Econometrica 55(3), 1987), the
  // scores g_t = J_tᵀ r_t correlated within each signal of each log up to kNeweyWestLags ticks with
  // Bartlett weights 1 − l/(L+1) (the quantization's short memory), plus the jitter's share
  // jitter_scores(), modelled rather than estimated (its memory is seconds long). An IMU signal whose
  // residuals the sensor model makes white (white_noise()) enters with its own information J_bᵀJ_b
  // instead of its residuals' estimate, which a short log's fit leaves too small. With `hac` false:
  // (JᵀJ)⁻¹ alone.
  Eigen::MatrixXd covariance(const Eigen::VectorXd& x, bool hac) const {
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    if (!residuals(x, r) || !jacobian(x, r, J)) throw NoSolution("identify: the model fails at the estimate");
    Eigen::MatrixXd A_inv = (J.transpose() * J).completeOrthogonalDecomposition().pseudoInverse();
    if (!hac) return A_inv;
    const Eigen::Index p = J.cols();
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(p, p);
    for (std::size_t l = 0; l < data_.size(); ++l) {
      for (int s = 0; s < kSignals; ++s) {
        if (!uses(data_[l], s)) continue;
        const auto r0 = static_cast<Eigen::Index>(row0_[l][static_cast<std::size_t>(s)]);
        const auto n = static_cast<Eigen::Index>(data_[l].n);
        if (white_noise(s)) {
          // Residuals that are the sensor's independent draws (white_noise()): the block's own
          // information, its residuals weighted to unit variance. Not the residuals' Newey-West
          // estimate: a release (20-50 ticks) is short against its 10 lags, and its fitted initial
          // state and offsets make the residuals orthogonal to the smooth responses that carry
          // alpha, so the estimate sums scores that cancel and falls short of their spread (alpha's
          // 1σ from a release with gamma known was 0.65 of this one, its spread over seeds 1.8
          // times the reported σ; with this one 1.09 times: docs/identification.md).
          const Eigen::MatrixXd Jb = J.middleRows(r0, n);
          S += Jb.transpose() * Jb;
          continue;
        }
        // The scores of the block, one column per tick.
        const Eigen::MatrixXd G = J.middleRows(r0, n).transpose() * r.segment(r0, n).asDiagonal();
        // The quantization's memory alone: the jitter's share, whose memory is longer, is modelled
        // (jitter_scores), for a balance log too.
        const Eigen::Index lags = std::min<Eigen::Index>(n - 1, static_cast<Eigen::Index>(kNeweyWestLags));
        S += bartlett_sum(G, lags);
      }
    }
    if (o_.jitter_covariance) S += jitter_scores(x, J);
    // The prior's information enters as it is (its row is not a residual of the logs).
    if (gamma_param_) {
      const auto gi_ = static_cast<Eigen::Index>(*gamma_param_);
      S(gi_, gi_) += 1.0 / (kGammaPriorSigma * kGammaPriorSigma);
    }
    return A_inv * S * A_inv;
  }

 private:
  const std::vector<detail::LogData>& data_;
  const plant::RobotSource& prior_;
  GroupValues g0_;
  IdentifyOptions o_;
  std::vector<std::array<double, 3>> weight_;
  std::vector<std::array<std::size_t, 3>> row0_;
  std::vector<Param> params_;
  std::vector<double> x0_;
  std::size_t rows_ = 0;
  std::optional<std::size_t> gamma_param_;            // the parameter of gamma, when it is fitted
  std::vector<std::vector<detail::Window>> windows_;  // a balance log's windows (none for the others)
  double c_scale_ = 1.0;
};

std::string not_informed_reason(Group g, bool have_wheel, bool have_release) {
  switch (g) {
    case Group::kGamma:
      return have_release
                 ? "needs a balance log: in a release the motor is at 0 V and its coupling gamma K_e omega "
                   "is far below the IMU's noise, and a held wheel does not move the frame"
                 : "needs a balance log (the only experiment in which the motor moves the frame)";
    case Group::kDelay:
      return "needs a balance log: only the closed loop's response is shaped by the command's delay within "
             "the tick";
    case Group::kAlpha:
      return "needs a release or balance log: a held frame does not lean";
    default:
      return have_wheel
                 ? ""
                 : "needs a wheel log: only with the frame held does the motor's voltage drive the wheel "
                   "alone";
  }
}

void check_inputs(const std::vector<ExperimentLog>& logs, const plant::RobotSource& prior,
                  const IdentifyOptions& o) {
  if (logs.empty()) throw InvalidArgument("identify: no log given");
  for (const ExperimentLog& log : logs) {
    if (log.kind == ExperimentKind::kNone) {
      throw InvalidArgument(
          fmt::format("{}: the log records no experiment (wheel, release or balance)", log.capture.name));
    }
    check_log(log, prior, o.catch_angle);
  }
}

}  // namespace

PredictedLog predict_log(const ExperimentLog& log, const plant::RobotSource& prior, const GroupValues& groups,
                         double theta0, double theta_dot0, const IdentifyOptions& options) {
  const detail::LogData d = detail::prepare(log, prior, options);
  return detail::simulate(d, robot_with_groups(prior, groups), groups[gi(Group::kDelay)], theta0, theta_dot0,
                          options.substeps);
}

namespace {

// The groups some log informs (free to fit); for the others, why none does.
std::vector<std::size_t> informed_groups(const std::vector<ExperimentLog>& logs, const IdentifyOptions& o,
                                         std::array<std::string, kGroups>& reason) {
  std::vector<std::size_t> free;
  bool have_wheel = false, have_release = false;
  for (const ExperimentLog& log : logs) {
    have_wheel = have_wheel || log.kind == ExperimentKind::kWheel;
    have_release = have_release || log.kind == ExperimentKind::kRelease;
  }
  for (std::size_t g = 0; g < kGroups; ++g) {
    bool informed = false;
    for (const ExperimentLog& log : logs) informed = informed || informs(log.kind, static_cast<Group>(g));
    const bool held = std::find(o.held.begin(), o.held.end(), static_cast<Group>(g)) != o.held.end();
    if (informed && held) {
      reason[g] = "held at the prior's value by the options";
    } else if (informed) {
      free.push_back(g);
    } else {
      reason[g] = not_informed_reason(static_cast<Group>(g), have_wheel, have_release);
    }
  }
  return free;
}

// The wheel's cost has local minima (below); the fit from several starts, the best kept.
Eigen::VectorXd best_of_starts(Fit& fit, const Eigen::VectorXd& start, const GroupValues& g0,
                               int& iterations) {
  Eigen::VectorXd x = start;
  // The wheel's cost has local minima where a too large friction makes up for a too small back-EMF
  // (from the kit's c = 0 the fit of a robot with little friction stopped at K_e 11 % low, the
  // encoder's residual 30 times its quantum: noise-free logs). So the first pass starts from three
  // frictions (0, 1 and 3 times c's scale) and keeps the best, under the sensor model's weights.
  std::optional<Eigen::Index> c_index;
  for (std::size_t i = 0; i < fit.params().size(); ++i)
    if (fit.params()[i].kind == Param::kGroup && fit.params()[i].group == gi(Group::kC))
      c_index = static_cast<Eigen::Index>(i);
  double best = std::numeric_limits<double>::infinity();
  for (const double c_start : {-1.0, 0.0, 1.0, 3.0}) {  // -1: the prior's own c
    Eigen::VectorXd xs = start;
    if (c_start >= 0) {
      if (!c_index) continue;
      xs(*c_index) = (c_start * fit.c_scale() - g0[gi(Group::kC)]) / fit.c_scale();
    }
    fit.reset_weights();
    try {
      iterations += fit.minimize(xs);
    } catch (const NoSolution&) {
      if (c_start < 0) throw;
      continue;
    }
    const double c = fit.cost(xs);
    if (c < best) {
      best = c;
      x = xs;
    }
  }
  return x;
}

// Each signal's fit: its residuals in its units, their spread against the sensor model's, and the
// share of the signal's variance the model explains.
std::vector<SignalFit> signal_fits(const Fit& fit, const std::vector<detail::LogData>& data,
                                   const std::vector<ExperimentLog>& logs, const Eigen::VectorXd& r) {
  std::vector<SignalFit> fits;
  std::size_t row = 0;
  for (std::size_t l = 0; l < data.size(); ++l) {
    for (int s = 0; s < kSignals; ++s) {
      if (!uses(data[l], s)) continue;
      const detail::LogData& d = data[l];
      SignalFit f;
      f.log = logs[l].capture.name;
      f.signal = signal_name(s);
      f.unit = signal_unit(s);
      f.samples = d.n;
      f.expected_sigma = 1.0 / fit.expected_weight(l, s);
      f.t = d.t;
      const std::vector<double>& meas = s == 0 ? d.theta : s == 1 ? d.theta_dot : d.phi;
      double mean = 0;
      for (double v : meas) mean += v;
      mean /= static_cast<double>(d.n);
      double var_meas = 0, var_res = 0, mean_res = 0;
      for (std::size_t k = 0; k < d.n; ++k) {
        const double e = r(static_cast<Eigen::Index>(row + k)) / fit.weight(l, s);
        f.residuals.push_back(e);
        mean_res += e;
        var_meas += (meas[k] - mean) * (meas[k] - mean);
        f.max_abs_residual = std::max(f.max_abs_residual, std::abs(e));
      }
      mean_res /= static_cast<double>(d.n);
      for (double e : f.residuals) var_res += (e - mean_res) * (e - mean_res);
      f.sigma = std::sqrt(var_res / static_cast<double>(d.n));
      f.variance_explained = var_meas > 0 ? 100.0 * (1.0 - var_res / var_meas) : 0.0;
      row += d.n;
      fits.push_back(std::move(f));
    }
  }
  return fits;
}

// The fitted group whose relative standard deviation exceeds `limit` the most, if any.
std::pair<std::optional<std::size_t>, double> least_determined(const Fit& fit, const Eigen::MatrixXd& cov,
                                                               const Eigen::VectorXd& x, double limit) {
  std::optional<std::size_t> worst;
  double worst_rel = limit;
  const GroupValues g = fit.groups(x);
  for (std::size_t i = 0; i < fit.params().size(); ++i) {
    const Param& p = fit.params()[i];
    // gamma stays free however poorly a release determines it: fixed at the prior it biases alpha
    // (through I_w / J, the share of the wheel's friction torque that turns the frame); free, its
    // uncertainty goes into alpha's. It is reported from the prior when undetermined.
    // With a balance log gamma is a group like the others.
    if (p.kind != Param::kGroup || (p.group == gi(Group::kGamma) && !fit.any_balance())) continue;
    const double sd = std::sqrt(cov(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)));
    const double rel = linear(p.group) ? sd * p.scale / std::max(g[p.group], p.scale) : sd;
    if (!(rel <= worst_rel)) {
      worst_rel = std::isfinite(rel) ? rel : std::numeric_limits<double>::max();
      worst = i;
    }
  }
  return {worst, worst_rel};
}

// A log's nuisance parameter as reported.
NuisanceEstimate nuisance_of(const Param& p, const std::vector<ExperimentLog>& logs, double value,
                             double sd) {
  NuisanceEstimate n;
  n.log = logs[p.log].capture.name;
  if (p.kind == Param::kTheta0) {
    n.key = "theta0";
    n.unit = "rad";
  } else if (p.kind == Param::kThetaDot0) {
    n.key = "theta_dot0";
    n.unit = "rad/s";
  } else if (p.kind == Param::kWindow) {
    constexpr std::array<const char*, detail::kWindowStates> keys{"window_theta", "window_theta_dot",
                                                                  "window_omega", "window_phi"};
    constexpr std::array<const char*, detail::kWindowStates> units{"rad", "rad/s", "rad/s", "rad"};
    n.key = keys[static_cast<std::size_t>(p.signal)];
    n.unit = units[static_cast<std::size_t>(p.signal)];
  } else {
    n.key = fmt::format("{}_offset", signal_name(p.signal));
    n.unit = signal_unit(p.signal);
  }
  n.value = value;
  n.sigma = sd;
  return n;
}

// The robot file's values beside the prior's, each marked identified when a group it carries is.
std::vector<ParameterValue> parameter_values(const Identification& out, const plant::RobotSource& prior) {
  std::vector<ParameterValue> parameters;
  const auto id = [&](Group k) { return out.groups[gi(k)].identified; };
  const bool body = id(Group::kAlpha) || id(Group::kGamma);
  for (const plant::ParameterInfo& info : plant::parameter_table()) {
    ParameterValue v{info.key, info.unit, (*out.robot.robot).*info.member, (*prior.robot).*info.member,
                     false};
    const std::string key = info.key;
    v.identified = (key == "K_e" && id(Group::kKe)) || (key == "I_w_C" && id(Group::kA)) ||
                   ((key == "m_r" || key == "l_AB" || key == "I_r_B") && body);
    parameters.push_back(v);
  }
  parameters.push_back({"coulomb_friction", "N m", out.robot.hardware.actuator.coulomb_friction,
                        prior.hardware.actuator.coulomb_friction, id(Group::kC)});
  parameters.push_back({"driver_current_limit", "A", out.robot.hardware.power.driver_current_limit,
                        prior.hardware.power.driver_current_limit, id(Group::kU)});
  parameters.push_back({"computation_delay", "s", out.robot.hardware.timing.computation_delay,
                        prior.hardware.timing.computation_delay, id(Group::kDelay)});
  return parameters;
}

// gamma's standard deviation when the logs determine it within o.max_relative_sigma; otherwise
// none, gamma set back to the prior's and the reason given.
std::optional<double> gamma_sigma_of(const Fit& fit, const Eigen::MatrixXd& cov, const GroupValues& g0,
                                     const IdentifyOptions& o, GroupValues& g,
                                     std::array<std::string, kGroups>& reason) {
  std::optional<double> gamma_sigma;
  for (std::size_t i = 0; i < fit.params().size(); ++i) {
    const Param& p = fit.params()[i];
    if (p.kind != Param::kGroup || p.group != gi(Group::kGamma)) continue;
    const double sd =
        std::sqrt(std::max(0.0, cov(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i))));
    if (sd <= o.max_relative_sigma) {
      gamma_sigma = sd * g[gi(Group::kGamma)];
    } else {
      reason[gi(Group::kGamma)] =
          fit.any_balance()
              ? fmt::format(
                    "the logs determine it only to {:.3g} % (more than the {:.3g} % the identification "
                    "accepts): kept from the prior",
                    100.0 * sd, 100.0 * o.max_relative_sigma)
              : fmt::format(
                    "the release determines it only to {:.3g} % (more than the {:.3g} % the "
                    "identification accepts): fitted beside alpha (it sets the share of the wheel's "
                    "friction that turns the frame), the prior's kept",
                    100.0 * sd, 100.0 * o.max_relative_sigma);
      g[gi(Group::kGamma)] = g0[gi(Group::kGamma)];
    }
  }
  return gamma_sigma;
}

}  // namespace

Identification identify(const std::vector<ExperimentLog>& logs, const plant::RobotSource& prior,
                        const IdentifyOptions& o) {
  const GroupValues g0 = groups_of(prior);
  check_inputs(logs, prior, o);
  std::vector<detail::LogData> data;
  data.reserve(logs.size());
  for (const ExperimentLog& log : logs) data.push_back(detail::prepare(log, prior, o));

  Identification out;
  std::array<std::string, kGroups> reason{};
  std::vector<std::size_t> free = informed_groups(logs, o, reason);

  Fit fit(data, prior, g0, o);
  Eigen::VectorXd x;
  Eigen::MatrixXd cov;
  for (;;) {
    fit.setup(free);
    const Eigen::VectorXd start =
        Eigen::Map<const Eigen::VectorXd>(fit.start().data(), static_cast<Eigen::Index>(fit.start().size()));
    x = best_of_starts(fit, start, g0, out.iterations);
    fit.reset_weights();
    fit.reweight(x);
    out.iterations += fit.minimize(x);
    cov = fit.covariance(x, o.correlated_residuals);
    // A group the logs barely determine is kept from the prior, and the rest fitted again without it.
    const auto [worst, worst_rel] = least_determined(fit, cov, x, o.max_relative_sigma);
    if (!worst) break;
    const std::size_t g_out = fit.params()[*worst].group;
    reason[g_out] = fmt::format(
        "the logs determine it only to {:.3g} % (more than the {:.3g} % the identification accepts): kept "
        "from the "
        "prior",
        100.0 * worst_rel, 100.0 * o.max_relative_sigma);
    free.erase(std::find(free.begin(), free.end(), g_out));
  }

  GroupValues g = fit.groups(x);
  // gamma's standard deviation: identified only within the same rule as the others.
  const std::optional<double> gamma_sigma = gamma_sigma_of(fit, cov, g0, o, g, reason);
  for (std::size_t k = 0; k < kGroups; ++k) {
    GroupEstimate e;
    e.key = group_table()[k].key;
    e.unit = group_table()[k].unit;
    e.prior = g0[k];
    e.value = g[k];
    e.reason = reason[k];
    for (const ExperimentLog& log : logs)
      if (informs(log.kind, static_cast<Group>(k))) e.logs.push_back(log.capture.name);
    out.groups.push_back(e);
  }
  for (std::size_t i = 0; i < fit.params().size(); ++i) {
    const Param& p = fit.params()[i];
    const auto ii = static_cast<Eigen::Index>(i);
    const double sd = std::sqrt(std::max(0.0, cov(ii, ii)));
    if (p.kind == Param::kGroup) {
      GroupEstimate& e = out.groups[p.group];
      if (p.group == gi(Group::kGamma) && !gamma_sigma) continue;
      e.identified = true;
      e.sigma = linear(p.group) ? sd * p.scale : sd * e.value;
      continue;
    }
    out.nuisance.push_back(nuisance_of(p, logs, x(ii), sd));
    if (p.kind == Param::kWindow) out.nuisance.back().t = data[p.log].t[fit.windows(p.log)[p.window].start];
  }

  Eigen::VectorXd r;
  if (!fit.residuals(x, r)) throw NoSolution("identify: the model fails at the estimate");
  out.fits = signal_fits(fit, data, logs, r);
  out.cost = r.squaredNorm();

  out.robot = robot_with_groups(prior, g);
  out.parameters = parameter_values(out, prior);
  return out;
}

}  // namespace motobalance::identify
