// The identification's validation on simulated logs, too long for the test suite (docs/identification.md):
//   motobalance_identify_validation accuracy [RUNS] [--balance]   eight robots unlike the kit, RUNS
//       seeded runs each (default 200): per group, the fraction within 2 % of the truth and the
//       fraction whose 1σ interval covers it, the mean and RMS of the error in units of the reported
//       σ (a mean far from 0 is a bias), and the cost of one identification; --balance: a balance log
//       beside the wheel's and the release's (testing::validation_balance_log, the robots' delays
//       unlike the kit's, as the accuracy test's balance table);
//   motobalance_identify_validation roa [N | A-B] [--full] [--balance]   for robots 1 to N or A to B (default
//   1-8;
//   --balance: a balance log beside the wheel's and the release's, so that gamma is identified):
//       identified from run 0's logs, the verdict (kit profile, the thesis study) on the identified
//       robot and on the true one; the identified robot's recommendation's region of attraction on
//       the true robot over the true robot's recommendation's (the criterion: >= 95 %); the same for
//       the identified robot with the truth's gamma (what a balance log would add: the wheel and the
//       release leave gamma at the prior's). Reduced options (5 s runs, 20 noise streams, a 0.02°
//       grid, no scenarios) unless --full.
//   motobalance_identify_validation alpha ROBOT [SEEDS] [CASES]   the controlled experiment of
//       docs/identification.md ("α's σ with a balance log"): robot ROBOT (1-8, its delay unlike the
//       kit's) over SEEDS runs (default 30), α's mean error, its spread over the runs, the mean
//       reported σ, the RMS of error / σ and the coverage, for each set of logs (CASES, e.g.
//       "[R][R gamma held]"; default all: R, R gamma held, WR, WRB, RB, RB gamma held, B, B gamma
//       held; W wheel, R release, B balance).
// The runs are those of tests/support/identify_runs.hpp and identified_choice.hpp (the tests' own).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "motobalance/study/reproduction.hpp"
#include "support/identified_choice.hpp"

namespace {

using namespace motobalance;
using namespace motobalance::identify;
using identify::testing::kDeg;

using testing::Tally;

int accuracy(int runs, bool balance) {
  std::array<Tally, kGroups> tally{};
  std::array<double, kGroups> z_sum{}, z_sq{};
  const IdentifyOptions options;
  const plant::RobotSource prior = plant::builtin_robot();
  const double c_floor = 1e-3 / prior.robot->I_w_C;  // as the accuracy test: 1 mN m of friction
  double seconds = 0.0;
  int n = 0;
  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t robot = 1; robot <= 8; ++robot) {
    const plant::RobotSource truth =
        balance ? testing::random_robot_with_delay(100 + robot) : testing::validation_robot(robot);
    const GroupValues want = groups_of(truth);
    for (int run = 0; run < runs; ++run) {
      std::vector<ExperimentLog> logs = testing::validation_logs(truth, robot, run);
      if (balance) logs.push_back(testing::validation_balance_log(truth, robot, run));
      const auto t0 = std::chrono::steady_clock::now();
      const Identification id = identify::identify(logs, prior, options);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++n;
      testing::count_run(id, want, c_floor, tally);
      for (std::size_t k = 0; k < kGroups; ++k) {
        const GroupEstimate& g = id.groups[k];
        if (!g.identified || !(g.sigma > 0)) continue;
        const double z = (g.value - want[k]) / g.sigma;
        z_sum[k] += z;
        z_sq[k] += z * z;
      }
    }
    fmt::print(stderr, "robot {}: {} runs done\n", robot, runs);
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fmt::print("{} identifications ({} per robot, 8 robots): {:.1f} s in all, {:.0f} ms per identification\n",
             n, runs, total, 1000.0 * seconds / n);
  fmt::print("{:<6} {:>6} {:>11} {:>11} {:>10} {:>11} {:>10}\n", "group", "runs", "identified", "within 2 %",
             "1σ covers", "mean err/σ", "rms err/σ");
  for (std::size_t k = 0; k < kGroups; ++k) {
    const Tally& t = tally[k];
    if (t.identified == 0) {
      fmt::print("{:<6} {:>6} {:>11} {:>11} {:>10}\n", group_table()[k].key, t.runs, 0, "-", "-");
      continue;
    }
    const double m = static_cast<double>(t.identified);
    fmt::print("{:<6} {:>6} {:>11} {:>10.1f}% {:>9.1f}% {:>11.2f} {:>10.2f}\n", group_table()[k].key, t.runs,
               t.identified, 100.0 * t.within / m, 100.0 * t.covered / m, z_sum[k] / m,
               std::sqrt(z_sq[k] / m));
  }
  return 0;
}

// The controlled experiment of docs/identification.md ("α's σ with a balance log"): one robot, many
// seeds, α's spread over the seeds against its mean reported σ for each combination of logs, with
// γ fitted or held at the truth. "truth prior": the kit with the truth's groups (the groups a log
// combination does not inform are then exact).
int alpha_experiment(std::uint64_t robot, int seeds, const std::string& only) {
  const plant::RobotSource truth = testing::random_robot_with_delay(100 + robot);
  const plant::RobotSource kit = plant::builtin_robot();
  const GroupValues want = groups_of(truth);
  const plant::RobotSource exact = robot_with_groups(kit, want);
  struct Case {
    const char* name;
    bool wheel, release, balance, truth_prior, hold_gamma;
  };
  const std::array<Case, 8> cases{{{"R", false, true, false, true, false},
                                   {"R gamma held", false, true, false, true, true},
                                   {"WR", true, true, false, false, false},
                                   {"WRB", true, true, true, false, false},
                                   {"RB", false, true, true, true, false},
                                   {"RB gamma held", false, true, true, true, true},
                                   {"B", false, false, true, true, false},
                                   {"B gamma held", false, false, true, true, true}}};
  const std::size_t ka = static_cast<std::size_t>(Group::kAlpha);
  fmt::print("robot {} (delay {:.3f} ms), alpha {:.5f}, {} seeds\n", robot,
             1e3 * truth.hardware.timing.computation_delay, want[ka], seeds);
  fmt::print("{:<14} {:>10} {:>10} {:>10} {:>10} {:>8} {:>8}\n", "logs", "mean err%", "spread%", "mean σ%",
             "spread/σ", "rms z", "covers");
  for (const Case& c : cases) {
    if (!only.empty() && only.find(std::string("[") + c.name + "]") == std::string::npos) continue;
    IdentifyOptions o;
    if (c.hold_gamma) o.held.push_back(Group::kGamma);
    double sum = 0, sq = 0, sig = 0, zsq = 0;
    int covered = 0, n = 0;
    for (int run = 0; run < seeds; ++run) {
      const std::vector<ExperimentLog> wr = testing::validation_logs(truth, robot, run);
      std::vector<ExperimentLog> logs;
      if (c.wheel) logs.push_back(wr[0]);
      if (c.release) logs.push_back(wr[1]);
      if (c.balance) logs.push_back(testing::validation_balance_log(truth, robot, run));
      const Identification id = identify::identify(logs, c.truth_prior ? exact : kit, o);
      const GroupEstimate& g = id.groups[ka];
      if (!g.identified) continue;
      const double e = (g.value - want[ka]) / want[ka];
      sum += e;
      sq += e * e;
      sig += g.sigma / want[ka];
      zsq += std::pow((g.value - want[ka]) / g.sigma, 2);
      if (std::abs(g.value - want[ka]) <= g.sigma) ++covered;
      ++n;
      fmt::print(stderr, "{} run {}: err {:+.4f} % sigma {:.4f} %\n", c.name, run, 100 * e,
                 100 * g.sigma / want[ka]);
    }
    if (n < 2) {
      fmt::print("{:<14} alpha identified in {} of {} runs\n", c.name, n, seeds);
      continue;
    }
    const double m = sum / n, sd = std::sqrt(std::max(0.0, sq / n - m * m) * n / std::max(1, n - 1));
    fmt::print("{:<14} {:>+10.4f} {:>10.4f} {:>10.4f} {:>10.2f} {:>8.2f} {:>7.1f}%\n", c.name, 100 * m,
               100 * sd, 100 * sig / n, sd / (sig / n), std::sqrt(zsq / n), 100.0 * covered / n);
    std::fflush(stdout);
  }
  return 0;
}

std::string variant(const std::string& id, study::Gains gains) {
  return id.empty() ? std::string("none") : id + " (" + study::to_string(gains) + ")";
}

std::string row(const testing::RoaCheck& c) {
  const std::string ratio = c.recommended ? fmt::format("{:.1f}%", 100.0 * c.ratio) : std::string("-");
  return fmt::format("{:<30} {:<30} {:>9.3f}° {:>9.3f}° {:>7} | {:<30} {:>9.3f}° {:>9.3f}° {:>6.1f}%",
                     variant(c.chosen, c.chosen_gains), variant(c.best, c.best_gains), c.roa_chosen / kDeg,
                     c.roa_best / kDeg, ratio, variant(c.widest_chosen, c.widest_chosen_gains),
                     c.roa_widest_chosen / kDeg, c.roa_widest / kDeg, 100.0 * c.ratio_widest);
}

int roa(int first, int last, bool full, bool balance) {
  study::VerdictOptions o;
  o.profile = "kit";
  o.scenarios = false;
  if (!full) {
    o.horizon = 5.0;
    o.seeds = 20;
    o.roa.resolution = 0.02 * kDeg;
  }
  const std::string_view study_text = study::builtin_thesis_study();
  fmt::print("kit profile, thesis study, {} s runs, {} noise streams, a {}° grid, no scenarios\n", o.horizon,
             o.seeds, o.roa.resolution / kDeg);
  fmt::print("{:<6} {:<10} {:<6} {:<30} {:<30} {:>10} {:>10} {:>7} | {:<30} {:>10} {:>10} {:>7} {:>6}\n",
             "robot", "robot", "gamma", "recommended", "recommended on the truth", "ROA chosen", "ROA best",
             "ratio", "widest ROA", "its ROA", "widest", "ratio", "s");
  fmt::print(
      "(ROA on the true robot; left: the verdict's recommendations; right: the widest region alone)\n");
  int failed = 0, failed_true_gamma = 0, failed_widest = 0;
  double seconds = 0.0;
  const int robots = last - first + 1;
  for (auto robot = static_cast<std::uint64_t>(first); robot <= static_cast<std::uint64_t>(last); ++robot) {
    const plant::RobotSource truth = testing::validation_robot(robot);
    const testing::RoaChecks c =
        testing::check_identified_choice(truth, robot, 0, study_text, o, true, balance);
    seconds += c.seconds;
    if (!c.identified.recommended || c.identified.ratio < 0.95) ++failed;
    if (!c.true_gamma->recommended || c.true_gamma->ratio < 0.95) ++failed_true_gamma;
    if (c.identified.ratio_widest < 0.95) ++failed_widest;
    fmt::print("{:<6} {:<10} {:<6} {} {:>6.1f}\n", robot, "identified",
               c.gamma_identified ? "fitted" : "prior", row(c.identified), c.seconds);
    fmt::print("{:<6} {:<10} {:<6} {}\n", robot, "true gamma", "truth", row(*c.true_gamma));
    std::fflush(stdout);  // a long run shows each robot as it is done
  }
  fmt::print(
      "below 95 % or without a recommendation: {} of {} identified robots, {} of {} with the truth's gamma; "
      "{:.0f} s "
      "in all\n",
      failed, robots, failed_true_gamma, robots, seconds);
  return failed == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string what = argc > 1 ? argv[1] : "";
    const int count = argc > 2 ? std::atoi(argv[2]) : 0;
    if (what == "accuracy") {
      bool balance = false;
      for (int i = 2; i < argc; ++i) {
        const std::string flag = argv[i];
        balance = balance || flag == "--balance";
      }
      return accuracy(count > 0 ? count : 200, balance);
    }
    if (what == "alpha") {
      // alpha ROBOT [SEEDS] [CASES]: CASES e.g. "[R][R gamma held]" (default all).
      const int seeds = argc > 3 ? std::atoi(argv[3]) : 30;
      if (count < 1 || count > 8 || seeds < 2) {
        fmt::print(stderr, "alpha: ROBOT is within 1-8 and SEEDS at least 2\n");
        return 2;
      }
      return alpha_experiment(static_cast<std::uint64_t>(count), seeds, argc > 4 ? argv[4] : "");
    }
    if (what == "roa") {
      // ROBOTS: N (robots 1 to N) or A-B (robots A to B), within 1-8.
      const std::string range = argc > 2 ? argv[2] : "8";
      const auto dash = range.find('-');
      const int first = dash == std::string::npos ? 1 : std::atoi(range.substr(0, dash).c_str());
      const int last = std::atoi(range.substr(dash == std::string::npos ? 0 : dash + 1).c_str());
      if (first < 1 || last > 8 || first > last) {
        fmt::print(stderr, "roa: ROBOTS is N or A-B within 1-8, not '{}'\n", range);
        return 2;
      }
      bool full = false, balance = false;
      for (int i = 3; i < argc; ++i) {
        const std::string flag = argv[i];
        full = full || flag == "--full";
        balance = balance || flag == "--balance";
      }
      return roa(first, last, full, balance);
    }
    fmt::print(stderr,
               "usage: {} accuracy [RUNS] [--balance] | roa [N | A-B] [--full] [--balance] | alpha ROBOT "
               "[SEEDS] [CASES]\n",
               argv[0]);
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
}
