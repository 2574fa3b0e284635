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
#include <sstream>
#include <string>
#include <thread>

#include "support/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using motobalance::testing::CliRun;

CliRun run(const std::string& args) { return motobalance::testing::run_cli(args); }

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> names(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

class CliOutput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = motobalance::testing::fresh_temp_dir(
        "cli_output", ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string at(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

const std::string kLqr = "design lqr --Q 1,1,1 --R 0.01 ";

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

}  // namespace
