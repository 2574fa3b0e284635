// `motobalance identify`: a robot identified from its experiments' logs (docs/identification.md):
// the groups the logs determine with their standard deviations, the fit per signal, and the robot
// file with every value marked identified or prior.
#include "motobalance/identify/identify.hpp"

#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "motobalance/core/error.hpp"
#include "motobalance/identify/robot_file.hpp"
#include "motobalance/io/output.hpp"

namespace motobalance::cli {

namespace {

std::string today() {
  const auto now = std::chrono::floor<std::chrono::days>(std::chrono::system_clock::now());
  const std::chrono::year_month_day d{now};
  return fmt::format("{:04d}-{:02d}-{:02d}", static_cast<int>(d.year()), static_cast<unsigned>(d.month()),
                     static_cast<unsigned>(d.day()));
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(fmt::format("{}: cannot be read", path));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string text_of(const identify::Identification& id, const std::vector<identify::LogSource>& logs) {
  std::string out = "Identification from";
  for (const auto& l : logs) out += fmt::format(" {} ({})", l.name, l.checksum);
  out += fmt::format("\n\n{:<7} {:>14} {:>12} {:>14}  {:<10} {}\n", "group", "estimate", "1 sigma", "prior",
                     "status", "unit");
  for (const identify::GroupEstimate& g : id.groups) {
    out += fmt::format("{:<7} {:>14.6g} {:>12} {:>14.6g}  {:<10} {}\n", g.key, g.value,
                       g.identified ? fmt::format("{:.3g}", g.sigma) : "-", g.prior,
                       g.identified ? "identified" : "prior", g.unit);
  }
  for (const identify::GroupEstimate& g : id.groups)
    if (!g.identified) out += fmt::format("  {}: {}\n", g.key, g.reason);
  out += fmt::format("\n{:<16} {:<10} {:>7} {:>12} {:>12} {:>12}\n", "log", "signal", "samples",
                     "residual sd", "expected sd", "explained %");
  for (const identify::SignalFit& f : id.fits) {
    out += fmt::format("{:<16} {:<10} {:>7} {:>12.3g} {:>12.3g} {:>12.6f}\n", f.log, f.signal, f.samples,
                       f.sigma, f.expected_sigma, f.variance_explained);
  }
  out += "\nrobot file values:\n";
  for (const identify::ParameterValue& v : id.parameters) {
    out += fmt::format("  {:<22} {:>14.6g} {:<12} {}\n", v.key, v.value, v.unit,
                       v.identified ? "identified" : "prior");
  }
  return out;
}

nlohmann::ordered_json json_of(const identify::Identification& id,
                               const std::vector<identify::LogSource>& logs, const std::string& out_path,
                               const std::string& date) {
  nlohmann::ordered_json j;
  j["schema"] = "motobalance.identify/1";
  j["date"] = date;
  j["robot_file"] = out_path;
  j["logs"] = nlohmann::ordered_json::array();
  for (const auto& l : logs) j["logs"].push_back({{"name", l.name}, {"checksum", l.checksum}});
  j["groups"] = nlohmann::ordered_json::array();
  for (const identify::GroupEstimate& g : id.groups) {
    nlohmann::ordered_json e{{"key", g.key},
                             {"unit", g.unit},
                             {"value", g.value},
                             {"prior", g.prior},
                             {"identified", g.identified},
                             {"logs", g.logs}};
    e["sigma"] = g.identified ? nlohmann::ordered_json(g.sigma) : nlohmann::ordered_json(nullptr);
    if (!g.identified) e["reason"] = g.reason;
    j["groups"].push_back(e);
  }
  j["nuisance"] = nlohmann::ordered_json::array();
  for (const identify::NuisanceEstimate& n : id.nuisance) {
    nlohmann::ordered_json e{
        {"log", n.log}, {"key", n.key}, {"unit", n.unit}, {"value", n.value}, {"sigma", n.sigma}};
    if (n.key.rfind("window_", 0) == 0) e["t"] = n.t;  // a balance window's state: its instant
    j["nuisance"].push_back(e);
  }
  j["fits"] = nlohmann::ordered_json::array();
  for (const identify::SignalFit& f : id.fits) {
    j["fits"].push_back({{"log", f.log},
                         {"signal", f.signal},
                         {"unit", f.unit},
                         {"samples", f.samples},
                         {"residual_sigma", f.sigma},
                         {"expected_sigma", f.expected_sigma},
                         {"max_abs_residual", f.max_abs_residual},
                         {"variance_explained_percent", f.variance_explained}});
  }
  j["parameters"] = nlohmann::ordered_json::array();
  for (const identify::ParameterValue& v : id.parameters) {
    j["parameters"].push_back({{"key", v.key},
                               {"unit", v.unit},
                               {"value", v.value},
                               {"prior", v.prior},
                               {"status", v.identified ? "identified" : "prior"}});
  }
  j["iterations"] = id.iterations;
  return j;
}

}  // namespace

void add_identify_command(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("identify",
                         "identify a robot from the logs of its experiments (wheel, release, balance): the "
                         "parameter groups with their standard deviations, and a robot file");
  cmd->footer(
      "The logs are the firmware's identification telemetry (docs/firmware.md), one experiment each;\n"
      "Each log names its experiment on its scales line (experiment=wheel|release|balance); --experiment\n"
      "is for a capture that does not (one kind for all, or one per log, in order) and must agree with\n"
      "a log that does.\n"
      "What the logs cannot determine is kept from the prior robot and marked so (docs/identification.md).\n"
      "Examples:\n"
      "  motobalance identify wheel.txt release.txt balance.txt --prior robots/arduino-kit-rev2.toml \\\n"
      "      --out kit-identified.toml\n"
      "  motobalance identify wheel.txt --out kit-identified.toml --json");
  struct Options {
    std::vector<std::string> logs, experiments;
    std::string prior, out, date;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("LOG", o->logs, "the experiments' logs (text captures of the serial output)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option(
      "--prior", o->prior,
      "the prior robot file: what the logs do not determine is kept from it (default: the built-in "
      "kit robot)");
  cmd->add_option("--out", o->out, "write the identified robot file here")->required();
  cmd->add_option(
      "--experiment", o->experiments,
      "the experiment of logs whose scales line does not name one: wheel, release or balance (once "
      "for all logs, or once per log)");
  cmd->add_option("--date", o->date, "the date the robot file records (default: today, UTC), YYYY-MM-DD");
  cmd->add_flag("--json", o->json, "print JSON (schema motobalance.identify/1) instead of text");
  cmd->callback([o] {
    if (!o->experiments.empty() && o->experiments.size() != 1 && o->experiments.size() != o->logs.size()) {
      throw InvalidArgument(
          fmt::format("--experiment: given {} times for {} logs: give it once for all or once per log",
                      o->experiments.size(), o->logs.size()));
    }
    const io::OutputFile out("--out", o->out);
    std::vector<Input> inputs{{"--prior", o->prior}};
    for (const std::string& l : o->logs) inputs.push_back({"LOG", l});
    check_not_inputs(out, inputs);
    const plant::RobotSource prior = load_robot(o->prior);
    const std::string date = o->date.empty() ? today() : o->date;
    std::vector<identify::ExperimentLog> logs;
    std::vector<identify::LogSource> sources;
    for (std::size_t i = 0; i < o->logs.size(); ++i) {
      const std::string& path = o->logs[i];
      const std::string text = read_text(path);
      plant::TelemetryCapture capture = plant::read_telemetry(text, path);
      const std::string& named = capture.scales.experiment;  // "none": a plain capture
      std::string word = named;
      if (!o->experiments.empty()) {
        word = o->experiments[o->experiments.size() == 1 ? 0 : i];
        if (named != "none" && word != named) {
          throw InvalidArgument(
              fmt::format("{}: its scales line says experiment={}, --experiment says {}", path, named, word));
        }
      } else if (named == "none") {
        throw InvalidArgument(fmt::format(
            "{}: its scales line names no experiment (a plain capture): say which with --experiment", path));
      }
      const auto kind = identify::parse_experiment(word, "--experiment");
      logs.push_back({std::move(capture), kind});
      sources.push_back({path, identify::log_checksum(text)});
    }
    const identify::Identification id = identify::identify(logs, prior);
    const std::string file = identify::robot_file_text(id, prior, sources, date);
    // The file must read back as a robot file before it replaces anything.
    (void)plant::parse_robot_file(file, o->out);
    const std::string shown =
        o->json ? json_of(id, sources, o->out, date).dump(2) + "\n" : text_of(id, sources);
    io::PendingFile staged = out.stage(file);
    io::finish(shown, {&staged});
  });
}

}  // namespace motobalance::cli
