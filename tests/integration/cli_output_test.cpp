// What the command line writes, as a user meets it: files, links, pipes, folders, collisions, a
// full standard output and signals. Nothing it did not make is ever destroyed, and a failed or
// interrupted run leaves nothing behind.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>

#include "support/cli_runner.hpp"
#include "support/oracle.hpp"
#include "support/studies.hpp"
#include "support/temp_dir_test.hpp"

namespace {

namespace fs = std::filesystem;
using motobalance::testing::CliRun;

CliRun run(const std::string& args) { return motobalance::testing::run_cli(args); }

std::string read(const fs::path& p) { return motobalance::testing::read_text(p); }

std::vector<std::string> names(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

class CliOutput : public motobalance::testing::TempDirTest {
 protected:
  CliOutput() : TempDirTest("cli_output") {}
  std::string at(const std::string& name) const { return (dir_ / name).string(); }
};

const std::string kLqr = "design lqr --Q 1,1,1 --R 0.01 ";

// A small study (one LQR), so that the commands that run a whole study are quick.
const std::string kStudy = motobalance::testing::lqr_case2_study("output test");

// Runs the CLI with its standard output on /dev/full; returns the status and the standard error.
CliRun run_to_full(const std::string& args) {
  return motobalance::testing::run_cli_redirected(args, "2>&1 >/dev/full");
}

// Every file under `dir` with its content, by relative path.
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[e.path().lexically_relative(dir).string()] = read(e.path());
  return out;
}

TEST_F(CliOutput, CsvThroughAFifoAndALinkLeavesThemInPlace) {
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = read(fifo); });
  const CliRun r = run(kLqr + "--csv " + fifo.string());
  reader.join();
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(got.substr(0, 2), "t,");
  EXPECT_EQ(fs::symlink_status(fifo).type(), fs::file_type::fifo);

  std::ofstream(dir_ / "real.csv") << "old";
  fs::create_symlink("real.csv", dir_ / "link.csv");
  ASSERT_EQ(run(kLqr + "--csv " + at("link.csv")).status, 0);
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.csv"));
  EXPECT_EQ(read(dir_ / "real.csv").substr(0, 2), "t,");
  EXPECT_EQ(names(dir_), (std::vector<std::string>{"link.csv", "pipe", "real.csv"}));
}

TEST_F(CliOutput, RefusedCsvPathsExitTwoBeforeAnyWork) {
  CliRun r = run(kLqr + "--csv " + dir_.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("motobalance: error: --csv " + dir_.string() + ": is a folder, not a file"),
            std::string::npos)
      << r.out;
  r = run(kLqr + "--csv ''");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("--csv: the path is empty"), std::string::npos) << r.out;
  r = run("simulate --K 1,2,3 --csv " + at("missing/x.csv"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("does not exist"), std::string::npos) << r.out;
  EXPECT_TRUE(names(dir_).empty());
}

TEST_F(CliOutput, FullStandardOutputIsAnError) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this machine";
  const std::string cmd = std::string(MOTOBALANCE_CLI) + " model --json 2>&1 >/dev/full";
  FILE* p = popen(cmd.c_str(), "r");
  std::string err;
  char buf[512];
  while (size_t n = fread(buf, 1, sizeof buf, p)) err.append(buf, n);
  const int rc = pclose(p);
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  EXPECT_NE(err.find("motobalance: error: standard output: cannot write (No space left on device)"),
            std::string::npos)
      << err;
}

TEST_F(CliOutput, ReproduceFolderAndJsonPaths) {
  // A trailing separator, a new folder, the JSON beside it: both written, nothing else left.
  CliRun r = run("reproduce --no-figures --out " + at("newrep/") + " --json " + at("j.json"));
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir_ / "newrep" / "report.md"));
  EXPECT_TRUE(fs::exists(dir_ / "newrep" / ".motobalance-output"));
  EXPECT_EQ(read(dir_ / "j.json"), read(dir_ / "newrep" / "reproduction.json"));
  // Run again: the earlier report is replaced.
  ASSERT_EQ(run("reproduce --no-figures --out " + at("newrep")).status, 0);
  EXPECT_EQ(names(dir_), (std::vector<std::string>{"j.json", "newrep"}));

  // A file where the folder should go, a foreign folder, a collision, a folder as --json.
  std::ofstream(dir_ / "precious") << "precious";
  fs::create_directories(dir_ / "home");
  std::ofstream(dir_ / "home" / "notes") << "mine";
  for (const std::string& args :
       {"--out " + at("precious"), "--out " + at("home"), "--out " + at("rep") + " --json " + at("rep"),
        "--out " + at("newrep") + " --json " + at("newrep/x.json"),
        "--out " + at("rep") + " --json " + at("home"), std::string("--out ''"),
        "--out " + at("rep") + " --json ''"}) {
    r = run("reproduce --no-figures " + args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find("motobalance: error: --"), std::string::npos) << args << "\n" << r.out;
  }
  EXPECT_EQ(read(dir_ / "precious"), "precious");
  EXPECT_EQ(names(dir_ / "home"), std::vector<std::string>{"notes"});
  EXPECT_EQ(names(dir_), (std::vector<std::string>{"home", "j.json", "newrep", "precious"}));
}

TEST_F(CliOutput, ReproduceRefusesTheWorkingFolder) {
  const CliRun r = run("reproduce --no-figures --out .");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("is the working folder or one of its ancestors"), std::string::npos) << r.out;
}

// Starts `reproduce` with figures in its own process group, waits until it is drawing them, and
// sends `sig` to the group (as Ctrl-C does) or to the process alone. Returns its wait status.
int interrupt_reproduce(const fs::path& dir, int sig, bool whole_group, std::string* err) {
  const fs::path log = dir / "stderr";
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    if (!freopen(log.c_str(), "w", stderr) || !freopen("/dev/null", "w", stdout)) _exit(99);
    execl(MOTOBALANCE_CLI, MOTOBALANCE_CLI, "reproduce", "--out", (dir / "rep").c_str(), "--json",
          (dir / "j.json").c_str(), static_cast<char*>(nullptr));
    _exit(98);
  }
  setpgid(pid, pid);
  // The staging folder appears beside rep/ once the study is computed; its figures/ once drawing.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  bool drawing = false;
  while (!drawing && std::chrono::steady_clock::now() < deadline) {
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().filename().string().rfind(".rep.tmp-", 0) == 0 && fs::exists(e.path() / "figures"))
        drawing = true;
    }
    if (!drawing) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(whole_group ? -pid : pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  *err = read(log);
  fs::remove(log);
  return drawing ? status : -1;
}

TEST_F(CliOutput, SignalsWhileWritingLeaveNothingBehind) {
  for (const bool group : {false, true}) {
    const int sig = group ? SIGINT : SIGTERM;
    std::string err;
    const int status = interrupt_reproduce(dir_, sig, group, &err);
    ASSERT_NE(status, -1) << "the report never started drawing figures";
    EXPECT_TRUE(WIFSIGNALED(status)) << "status " << status << ": " << err;
    if (WIFSIGNALED(status)) {
      EXPECT_EQ(WTERMSIG(status), sig);
    }
    EXPECT_NE(err.find("motobalance: interrupted by " + std::string(group ? "SIGINT" : "SIGTERM") +
                       "; nothing was written"),
              std::string::npos)
        << err;
    EXPECT_EQ(err.find("gnuplot"), std::string::npos) << err;
    EXPECT_TRUE(names(dir_).empty()) << "left behind: " << (names(dir_).empty() ? "" : names(dir_).front());
  }
}

// A folder of the user's that holds only the names of a report (report.md, reproduction.json,
// gnuplot's files in figures/) has no marker: it is refused whole, whatever its content.
TEST_F(CliOutput, AFolderWithAReportsNamesButNoMarkerIsRefusedUntouched) {
  const fs::path rep = dir_ / "report";
  fs::create_directories(rep / "figures");
  std::ofstream(rep / "report.md") << "my own report";
  std::ofstream(rep / "reproduction.json") << "{\"mine\": true}";
  for (const char* f : {"plot.png", "plot.svg", "plot.gp", "plot.dat", "plot.log"})
    std::ofstream(rep / "figures" / f) << "mine: " << f;
  const auto before = tree(rep);
  for (const std::string& cmd : {"reproduce --no-figures --out " + rep.string(),
                                 "verdict --horizon 1 --no-figures --out " + rep.string()}) {
    const CliRun r = run(cmd);
    EXPECT_EQ(r.status, 2) << cmd << "\n" << r.out;
    EXPECT_NE(r.out.find("motobalance: error: --out " + rep.string() +
                         ": it is not empty and has no .motobalance-output marker"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("remove it yourself or choose another folder"), std::string::npos) << r.out;
    EXPECT_EQ(tree(rep), before);
  }
  EXPECT_EQ(names(dir_), std::vector<std::string>{"report"});
}

// An output that would replace an input (the same file, through a symbolic or a hard link, or a
// folder holding it) is refused before any work, and the input is untouched.
TEST_F(CliOutput, AnOutputThatIsAnInputIsRefused) {
  const fs::path robot = dir_ / "robot.toml", study = dir_ / "study.toml";
  fs::copy_file(motobalance::testing::kSourceDir + "/robots/arduino-kit-rev2.toml", robot);
  std::ofstream(study) << kStudy;
  fs::create_symlink("robot.toml", dir_ / "robot-link.csv");
  fs::create_hard_link(study, dir_ / "study-hard.json");
  const std::string rep = at("rep");
  ASSERT_EQ(run("reproduce --no-figures --study " + study.string() + " --out " + rep).status, 0);
  fs::create_hard_link(dir_ / "rep" / "report.md", dir_ / "page.toml");
  const std::string R = robot.string(), S = study.string();
  const std::string robot_text = read(robot), rep_page = read(dir_ / "rep" / "report.md");
  const std::string is_robot = "is the input --robot " + R, is_study = "is the input --study " + S;
  const std::pair<std::string, std::string> cases[] = {
      {kLqr + "--robot " + R + " --csv " + R, "--csv " + R + ": " + is_robot},
      {"simulate --K 1,2,3 --robot " + R + " --csv " + at("robot-link.csv"),
       "--csv " + at("robot-link.csv") + ": " + is_robot},
      {"reproduce --no-figures --robot " + R + " --out " + at("new") + " --json " + R,
       "--json " + R + ": " + is_robot},
      {"reproduce --no-figures --study " + S + " --out " + at("new") + " --json " + at("study-hard.json"),
       "--json " + at("study-hard.json") + ": " + is_study},
      {"export --design lqr.case2 --robot " + R + " --out " + R, "--out " + R + ": " + is_robot},
      {"export --design lqr.case2 --study " + S + " --out " + at("study-hard.json"),
       "--out " + at("study-hard.json") + ": " + is_study},
      {"verdict --horizon 1 --study " + S + " --json " + S, "--json " + S + ": " + is_study},
      {"reproduce --no-figures --study " + rep + "/report.md --out " + rep,
       "--out " + rep + ": holds the input --study " + rep + "/report.md"},
      {"verdict --horizon 1 --no-figures --study " + at("page.toml") + " --out " + rep,
       "--out " + rep + ": holds the input --study " + at("page.toml")},
  };
  for (const auto& [args, message] : cases) {
    const CliRun r = run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find("motobalance: error: " + message), std::string::npos) << args << "\n" << r.out;
  }
  EXPECT_EQ(read(robot), robot_text);
  EXPECT_EQ(read(study), kStudy);
  EXPECT_EQ(read(dir_ / "rep" / "report.md"), rep_page);
  EXPECT_EQ(names(dir_), (std::vector<std::string>{"page.toml", "rep", "robot-link.csv", "robot.toml",
                                                   "study-hard.json", "study.toml"}));
}

// When the standard output cannot be written, the run fails (exit 2) before any file is put in
// place: an earlier report stays as it was and no file is created.
TEST_F(CliOutput, AFullStandardOutputWritesNoFile) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this machine";
  const fs::path study = dir_ / "study.toml";
  std::ofstream(study) << kStudy;
  const std::string S = " --study " + study.string();
  ASSERT_EQ(run("reproduce --no-figures" + S + " --out " + at("rep")).status, 0);
  std::ofstream(dir_ / "rep" / "report.md") << "the earlier report";
  const auto before = tree(dir_ / "rep");
  for (const std::string& args :
       {"reproduce --no-figures" + S + " --out " + at("rep") + " --json " + at("r.json"),
        "reproduce --no-figures" + S + " --out " + at("new"),
        "export --design lqr.case2" + S + " --out " + at("g.h"), kLqr + "--csv " + at("c.csv"),
        "simulate --K -6758.2,-698,-10 --csv " + at("s.csv"),
        "verdict --horizon 1 --no-figures" + S + " --json " + at("v.json"),
        "verdict --horizon 1 --no-figures" + S + " --out " + at("chapter")}) {
    const CliRun r = run_to_full(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find("motobalance: error: standard output: cannot write (No space left on device)"),
              std::string::npos)
        << args << "\n"
        << r.out;
    EXPECT_EQ(names(dir_), (std::vector<std::string>{"rep", "study.toml"})) << args;
  }
  EXPECT_EQ(tree(dir_ / "rep"), before);
}

// A closed pipe on the standard output (`| head`) stops the run like a full one: the staged files
// are removed (the process is not killed by SIGPIPE with them in place or left behind).
TEST_F(CliOutput, AClosedPipeOnTheStandardOutputWritesNoFile) {
  const std::string cmd = "( " + std::string(MOTOBALANCE_CLI) + " reproduce --no-figures --out " + at("rep") +
                          " --json " + at("r.json") + " 2>" + at("err") + "; echo $? >" + at("rc") +
                          " ) | true";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(read(dir_ / "rc"), "2\n") << read(dir_ / "err");
  EXPECT_NE(read(dir_ / "err").find("motobalance: error: standard output: cannot write (Broken pipe)"),
            std::string::npos)
      << read(dir_ / "err");
  EXPECT_EQ(names(dir_), (std::vector<std::string>{"err", "rc"}));
}

// /dev/stdout on a pipe is a link of /proc that names no path ("pipe:[N]"): it is written in place.
TEST_F(CliOutput, DevStdoutOnAPipeIsWrittenInPlace) {
  const CliRun r = motobalance::testing::run_cli(kLqr + "--csv /dev/stdout", true);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out.substr(0, 2), "t,") << r.out;
  const CliRun e = run("export --design lqr.case2 --out /dev/stdout");
  ASSERT_EQ(e.status, 0) << e.out;
  EXPECT_NE(e.out.find("#ifndef MOTOBALANCE_GAINS_H"), std::string::npos) << e.out;
}

// The saved gnuplot scripts name their data and figures relative to their folder: moved anywhere,
// `cd figures && gnuplot NAME.gp` redraws the same figure; no output names a path of this machine.
TEST_F(CliOutput, SavedFiguresRedrawAnywhereAndNoOutputNamesAMachinePath) {
  if (std::system("gnuplot --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no gnuplot";
  const fs::path study = dir_ / "study.toml";
  std::ofstream(study) << kStudy;
  const CliRun r = run("reproduce --study " + study.string() + " --out " + at("rep"));
  ASSERT_EQ(r.status, 0) << r.out;
  const CliRun v = run("verdict --horizon 1 --study " + study.string() + " --out " + at("rep/real-robot"));
  ASSERT_EQ(v.status, 0) << v.out;
  const auto written = tree(dir_ / "rep");
  size_t scripts = 0;
  for (const auto& [name, content] : written) {
    // The study's path as given on the command line is how the report names its input; any other
    // mention of this folder is a path of the machine.
    std::string text = content;
    for (size_t at = text.find(study.string()); at != std::string::npos; at = text.find(study.string()))
      text.erase(at, study.string().size());
    EXPECT_EQ(text.find(dir_.string()), std::string::npos) << name << " names " << dir_;
    EXPECT_EQ(text.find(".tmp-"), std::string::npos) << name << " names the temporary folder";
    if (fs::path(name).extension() == ".gp") ++scripts;
  }
  EXPECT_GE(scripts, 4u);
  // Move the report away from where it was drawn, remove two figures, redraw them from their scripts.
  fs::rename(dir_ / "rep", dir_ / "moved");
  for (const char* figures : {"moved/figures", "moved/real-robot/figures"}) {
    const fs::path f = dir_ / figures;
    std::string gp;
    for (const auto& e : fs::directory_iterator(f))
      if (e.path().extension() == ".gp") gp = e.path().stem().string();
    ASSERT_FALSE(gp.empty()) << figures;
    fs::remove(f / (gp + ".svg"));
    fs::remove(f / (gp + ".png"));
    const std::string cmd = "cd '" + f.string() + "' && gnuplot " + gp + ".gp 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const std::string sub = fs::path(figures).lexically_relative("moved").string();
    EXPECT_EQ(read(f / (gp + ".svg")), written.at(sub + "/" + gp + ".svg")) << gp;
    EXPECT_TRUE(fs::exists(f / (gp + ".png"))) << gp;
  }
}

// Names up to the file system's limit (255 bytes) work for every kind of output, also when an
// earlier output of that name is replaced.
TEST_F(CliOutput, OutputNamesOfAnyLegalLengthWork) {
  const fs::path study = dir_ / "study.toml";
  std::ofstream(study) << kStudy;
  const std::string csv = at(std::string(250, 'c')), json = at(std::string(255, 'j')),
                    rep = at(std::string(250, 'r')), header = at(std::string(255, 'h'));
  for (int round = 0; round < 2; ++round) {
    CliRun r = run(kLqr + "--csv " + csv);
    EXPECT_EQ(r.status, 0) << r.out;
    r = run("reproduce --no-figures --study " + study.string() + " --out " + rep + " --json " + json);
    EXPECT_EQ(r.status, 0) << r.out;
    r = run("export --design lqr.case2 --study " + study.string() + " --out " + header);
    EXPECT_EQ(r.status, 0) << r.out;
  }
  EXPECT_EQ(read(csv).substr(0, 2), "t,");
  EXPECT_EQ(read(json), read(fs::path(rep) / "reproduction.json"));
  EXPECT_NE(read(header).find("#ifndef MOTOBALANCE_GAINS_H"), std::string::npos);
  EXPECT_EQ(names(dir_).size(), 5u) << "no temporary or old sibling is left";
}

}  // namespace
