// `motobalance design hinfsyn` (a generalized plant file) and `design mixsyn` (the robot with
// weights): H∞ synthesis on the command line.
#include "motobalance/report/hinf.hpp"

#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/design/hinfsyn.hpp"
#include "motobalance/plant/generalized_plant.hpp"
#include "motobalance/report/json.hpp"
#include "motobalance/study/model_analysis.hpp"
#include "options.hpp"

namespace motobalance::cli {
namespace {

struct HinfOptions {
  std::string plant, robot, w1, w2, w3, tolerance = "1e-6", gamma, gamma_max = "1e8";
  bool json = false;
};

design::HinfsynOptions search_options(const HinfOptions& o) {
  design::HinfsynOptions s;
  s.tolerance = parse_number("--tolerance", o.tolerance);
  if (!(s.tolerance >= 1e-12 && s.tolerance <= 0.5)) {
    throw InvalidArgument(fmt::format("--tolerance is {}: it must lie in [1e-12, 0.5]", s.tolerance));
  }
  s.gamma_max = parse_number("--gamma-max", o.gamma_max);
  require_positive("--gamma-max", s.gamma_max);
  return s;
}

void print(const HinfOptions& o, const report::HinfProblem& problem, const design::HinfsynResult& r) {
  std::cout << (o.json ? report::dump(report::hinfsyn_json(problem, r)) : report::hinfsyn_text(problem, r));
}

void run_hinfsyn(const HinfOptions& o) {
  std::ifstream in(o.plant, std::ios::binary);
  if (!in) throw ParseError(fmt::format("{}: cannot open the plant file", o.plant));
  std::ostringstream text;
  text << in.rdbuf();
  const plant::GeneralizedPlant g = plant::read_generalized_plant(text.str(), o.plant);
  const design::HinfsynOptions s = search_options(o);
  const std::string context = fmt::format("design hinfsyn --plant {}", o.plant);
  const design::HinfsynResult r = in_context(context, [&] {
    if (!o.gamma.empty()) {
      const double gamma = parse_number("--gamma", o.gamma);
      require_positive("--gamma", gamma);
      return design::hinfsyn_at(g.P, g.nmeas, g.ncon, gamma);
    }
    return design::hinfsyn(g.P, g.nmeas, g.ncon, s);
  });
  print(o, {"hinfsyn", g.name, g.nmeas, g.ncon, o.gamma.empty() ? s.tolerance : 0.0, nullptr}, r);
}

// A weight: "GAIN" (static) or "DC,WC,HF" (makeweight).
std::optional<lti::StateSpace> weight(const char* option, const std::string& text, nlohmann::json& shown) {
  if (text.empty()) return std::nullopt;
  const Vector v = parse_numbers(option, text);
  if (v.size() == 1) {
    shown[option + 2] = {{"gain", v(0)}};
    return lti::StateSpace(Matrix(0, 0), Matrix(0, 1), Matrix(1, 0), Matrix::Constant(1, 1, v(0)));
  }
  if (v.size() != 3) {
    throw InvalidArgument(fmt::format("{} has {} numbers: give GAIN or DC,WC,HF", option, v.size()));
  }
  shown[option + 2] = {{"dc", v(0)}, {"wc", v(1)}, {"hf", v(2)}};
  return in_context(option, [&] { return design::makeweight(v(0), v(1), v(2)); });
}

void run_mixsyn(const HinfOptions& o) {
  const study::ModelAnalysis model = study::analyze_model(load_robot(o.robot), study::RootLocusPolicy::kSkip);
  nlohmann::json shown = nlohmann::json::object();
  const std::optional<lti::StateSpace> W1 = weight("--w1", o.w1, shown), W2 = weight("--w2", o.w2, shown),
                                       W3 = weight("--w3", o.w3, shown);
  if (!W1 && !W2 && !W3) throw InvalidArgument("design mixsyn: give at least one of --w1, --w2, --w3");
  const design::HinfsynOptions s = search_options(o);
  const design::HinfsynResult r = in_context("design mixsyn", [&] {
    if (o.gamma.empty()) return design::mixsyn(model.sys, W1, W2, W3, s);
    const double gamma = parse_number("--gamma", o.gamma);
    require_positive("--gamma", gamma);
    return design::hinfsyn_at(design::augw(model.sys, W1, W2, W3), model.sys.ny(), model.sys.nu(), gamma);
  });
  print(o,
        {"mixsyn", model.source.name, model.sys.ny(), model.sys.nu(), o.gamma.empty() ? s.tolerance : 0.0,
         shown},
        r);
}

void add_search_options(CLI::App* cmd, HinfOptions& o) {
  cmd->add_option("--tolerance", o.tolerance, "relative width of gamma's final bracket, in [1e-12, 0.5]")
      ->type_name("NUMBER")
      ->capture_default_str();
  cmd->add_option("--gamma-max", o.gamma_max, "the largest level tried")
      ->type_name("NUMBER")
      ->capture_default_str();
  cmd->add_flag("--json", o.json, "print JSON (schema motobalance.hinfsyn/1) instead of text");
}

}  // namespace

void add_hinf_commands(CLI::App* design) {
  auto o = std::make_shared<HinfOptions>();
  auto* h = design->add_subcommand("hinfsyn", "H-infinity controller of a generalized plant given in a file");
  h->add_option("--plant", o->plant, "generalized plant file (TOML, [plant] A B C D nmeas ncon ts)")
      ->required()
      ->check(CLI::ExistingFile);
  h->add_option("--gamma", o->gamma, "the central controller at this level instead of the optimum")
      ->type_name("NUMBER");
  add_search_options(h, *o);
  h->footer(
      "Examples:\n"
      "  motobalance design hinfsyn --plant plant.toml\n"
      "  motobalance design hinfsyn --plant plant.toml --tolerance 1e-9 --json > hinf.json\n");
  h->callback([o] { run_hinfsyn(*o); });

  auto m = std::make_shared<HinfOptions>();
  auto* x = design->add_subcommand("mixsyn",
                                   "Mixed-sensitivity H-infinity controller u = K (r - theta) for the robot: "
                                   "min ||[W1 S; W2 K S; W3 T]||");
  x->add_option("--robot", m->robot, "robot file (TOML); default: the kit's robot")->check(CLI::ExistingFile);
  for (auto [name, field, what] : {std::tuple{"--w1", &HinfOptions::w1, "on S"},
                                   {"--w2", &HinfOptions::w2, "on K S"},
                                   {"--w3", &HinfOptions::w3, "on T"}}) {
    x->add_option(
         name, (*m).*field,
         fmt::format("weight {}: GAIN, or DC,WC,HF (first order: |W(0)| = DC, |W(j WC)| = 1, |W(inf)| = HF)",
                     what))
        ->type_name("LIST");
  }
  x->add_option(
       "--gamma", m->gamma,
       "the central controller at this level instead of the optimum (a few percent above it keeps the "
       "controller's poles near the loop's)")
      ->type_name("NUMBER");
  add_search_options(x, *m);
  x->footer(
      "Examples:\n"
      "  motobalance design mixsyn --w1 0.5,20,2 --w2 0.05\n"
      "  motobalance design mixsyn --w1 0.5,20,2 --w2 0.05 --w3 0.1,100,10 --json\n"
      "  motobalance design mixsyn --w1 0.5,20,2 --w2 0.05 --gamma 21     # 4 % above the optimum\n");
  x->callback([m] { run_mixsyn(*m); });
}

}  // namespace motobalance::cli
