// Options shared by `motobalance design` and `motobalance simulate`, turned into study inputs.
#include "design_options.hpp"

#include <fmt/format.h>

#include <map>

#include "options.hpp"

namespace motobalance::cli {

void add_common(CLI::App* cmd, Common& c, bool responses) {
  cmd->add_option("--robot", c.robot,
                  "robot file (TOML: [robot] parameters or [model] matrices); default: the kit (Table 2.1)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", c.json, "print JSON instead of text");
  if (!responses) return;
  cmd->add_option("--window", c.window, "response window, s")->type_name("SECONDS")->capture_default_str();
  cmd->add_option("--dt", c.dt, "grid step of the responses, s")->type_name("SECONDS")->capture_default_str();
  c.csv_option =
      cmd->add_option("--csv", c.csv,
                      "also write the response traces to this CSV file (t and one column each): a file is "
                      "replaced whole, a device or pipe written in place, a folder refused")
          ->type_name("FILE");
  cmd->add_option("--ts", c.ts,
                  "also run the design as a digital controller at this sampling period, s, in [1e-6, 1]: "
                  "sampled-data loop with and without one sample of delay, Ts_max, discrete redesign")
      ->type_name("SECONDS");
}

std::optional<io::OutputFile> csv_output(const Common& c) {
  if (c.csv_option == nullptr || c.csv_option->count() == 0) return std::nullopt;
  io::OutputFile csv("--csv", c.csv);
  io::check_not_input(csv, "--robot", c.robot);
  return csv;
}

Grid parse_grid(const Common& c) {
  const Grid g{parse_number("--window", c.window), parse_number("--dt", c.dt)};
  check_grid(g.window, g.dt);
  return g;
}

void add_pid_options(CLI::App* cmd, PidOptions& o) {
  cmd->add_option("--Kp", o.Kp, "proportional gain (negative for the motorcycle, V/rad)")
      ->type_name("NUMBER");
  cmd->add_option("--Ki", o.Ki, "integral gain, V/(rad s)")->type_name("NUMBER");
  cmd->add_option("--Kd", o.Kd, "derivative gain, V s/rad")->type_name("NUMBER");
  cmd->add_option("--Tf", o.Tf, "derivative filter time constant, s (default 0: ideal derivative)")
      ->type_name("NUMBER");
}

design::Pid parse_pid(const PidOptions& o) {
  if (o.Kp.empty() && o.Ki.empty() && o.Kd.empty()) {
    throw InvalidArgument("--Kp, --Ki, --Kd: give at least one gain");
  }
  design::Pid c;
  if (!o.Kp.empty()) c.Kp = parse_number("--Kp", o.Kp);
  if (!o.Ki.empty()) c.Ki = parse_number("--Ki", o.Ki);
  if (!o.Kd.empty()) c.Kd = parse_number("--Kd", o.Kd);
  if (!o.Tf.empty()) c.Tf = parse_number("--Tf", o.Tf);
  if (c.Tf < 0) throw InvalidArgument(fmt::format("--Tf is {}: it must be >= 0", c.Tf));
  return c;
}

void add_weight_options(CLI::App* cmd, WeightOptions& o, const std::string& prefix) {
  cmd->add_option("--Q", o.Q, prefix + "state weight Q = diag(LIST), n values >= 0")->type_name("LIST");
  cmd->add_option("--R", o.R, prefix + "input weight R = diag(LIST), m values > 0 (overrides Bryson's R)")
      ->type_name("LIST");
  cmd->add_option(
         "--bryson-x-max", o.bryson_x_max,
         prefix + "Bryson's rule: Q = diag(1/x_max^2) from the largest acceptable |x_i| (eq. (4.24))")
      ->type_name("LIST");
  cmd->add_option("--bryson-u-max", o.bryson_u_max,
                  prefix + "Bryson's rule: R = diag(1/u_max^2) from the largest acceptable |u_j|, V")
      ->type_name("LIST");
}

study::DesignSpec lqr_spec(const WeightOptions& o, Eigen::Index n, Eigen::Index m) {
  study::LqrSpec s;
  if (!o.Q.empty() && !o.bryson_x_max.empty()) {
    throw InvalidArgument("--Q, --bryson-x-max: give one of them, not both");
  }
  if (o.Q.empty() && o.bryson_x_max.empty()) throw InvalidArgument("--Q or --bryson-x-max is required");
  if (!o.R.empty() && !o.bryson_u_max.empty()) {
    throw InvalidArgument("--R, --bryson-u-max: give one of them, not both");
  }
  if (o.R.empty() && o.bryson_u_max.empty()) throw InvalidArgument("--R or --bryson-u-max is required");
  if (!o.bryson_u_max.empty() && o.bryson_x_max.empty()) {
    throw InvalidArgument("--bryson-u-max: only with --bryson-x-max (with --Q give --R)");
  }
  if (!o.Q.empty()) {
    const Vector q = parse_numbers("--Q", o.Q, n);
    require_positive("--Q", q, false);
    s.Q = diagonal_matrix(q);
  }
  if (!o.R.empty()) {
    const Vector r = parse_numbers("--R", o.R, m);
    require_positive("--R", r, true);
    s.R = diagonal_matrix(r);
  }
  if (!o.bryson_x_max.empty()) {
    const Vector x_max = parse_numbers("--bryson-x-max", o.bryson_x_max, n);
    require_positive("--bryson-x-max", x_max, true);
    // Bryson's rule gives Q, and R when --bryson-u-max is given (study::lqr_weights applies it,
    // as for a study file's `bryson`).
    s.bryson_x_max = x_max;
    if (!o.bryson_u_max.empty()) {
      s.bryson_u_max = parse_numbers("--bryson-u-max", o.bryson_u_max, m);
      require_positive("--bryson-u-max", s.bryson_u_max, true);
    }
  }
  study::DesignSpec spec;
  spec.id = "lqr";
  spec.parameters = std::move(s);
  return spec;
}

study::DesignResult state_feedback(const std::string& K_text, const std::string& poles_text,
                                   const WeightOptions& weights, const study::ModelAnalysis& model,
                                   const Grid& grid) {
  const int sources = int(!K_text.empty()) + int(!poles_text.empty()) + int(weights.any());
  if (sources != 1) {
    throw InvalidArgument(fmt::format(
        "--K, --controller-poles, --Q/--R: give the state feedback in exactly one way ({} given)", sources));
  }
  const Matrix& A = model.sys.A();
  const Matrix& B = model.sys.B();
  const Eigen::Index n = A.rows(), m = B.cols();
  if (!K_text.empty()) {
    if (m != 1) throw InvalidArgument(fmt::format("--K: takes a 1 x n gain, the model has {} inputs", m));
    const Matrix K = parse_numbers("--K", K_text, n).transpose();
    return in_context("--K", [&] { return study::given_gain(K, model, grid.window, grid.dt); });
  }
  study::DesignSpec s;
  if (!poles_text.empty()) {
    s.id = "place";
    s.parameters = study::PlaceSpec{parse_complex_numbers("--controller-poles", poles_text, n)};
  } else {
    s = lqr_spec(weights, n, m);
  }
  s.window = grid.window;
  const std::string context = poles_text.empty() ? "controller lqr --Q/--R" : "--controller-poles";
  return in_context(context, [&] { return study::run_design(s, model, {}, grid.dt); });
}

void add_noise_options(CLI::App* cmd, std::string& Qn, std::string& Rn) {
  cmd->add_option("--Qn", Qn, "process noise intensity Qn = diag(LIST), n values >= 0 (noise on every state)")
      ->type_name("LIST")
      ->required();
  cmd->add_option("--Rn", Rn, "measurement noise intensity Rn = diag(LIST), p values > 0")
      ->type_name("LIST")
      ->required();
}

std::optional<study::DigitalResult> digital_of(const Common& c, const study::DesignResult& d,
                                               const study::DesignResult* controller,
                                               const study::ModelAnalysis& model,
                                               const std::string& context) {
  if (c.ts.empty()) return std::nullopt;
  const double Ts = parse_number("--ts", c.ts);
  study::check_sampling_period("--ts", Ts);
  return in_context(context + " --ts", [&] {
    std::map<std::string, study::DigitalResult> before;
    if (controller != nullptr)
      before.emplace(controller->spec.id, study::digital_implementation(*controller, model, {}, Ts));
    return study::digital_implementation(d, model, before, Ts);
  });
}

}  // namespace motobalance::cli
