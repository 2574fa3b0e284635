// Output paths: files replaced atomically, devices and pipes written in place, folders replaced
// only when they are earlier outputs, nothing left behind on failure.
#include "motobalance/io/output.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "support/cli_runner.hpp"
#include "support/temp_dir_test.hpp"

namespace motobalance::io {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) { return motobalance::testing::read_text(p); }

void put(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// Names in `dir` (not recursive), sorted.
std::vector<std::string> names(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const OutputError& e) {
    return e.what();
  }
  return "";
}

class OutputTest : public motobalance::testing::TempDirTest {
 protected:
  OutputTest() : TempDirTest("io") {}
};

TEST_F(OutputTest, NewAndExistingRegularFilesAreReplacedWhole) {
  const fs::path p = dir_ / "a.json";
  OutputFile("--json", p).write("first");
  EXPECT_EQ(read(p), "first");
  ::chmod(p.c_str(), 0640);
  OutputFile("--json", p).write("second");
  EXPECT_EQ(read(p), "second");
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u) << "the permissions of the replaced file are kept";
  EXPECT_EQ(names(dir_), std::vector<std::string>{"a.json"}) << "no temporary file is left";
}

TEST_F(OutputTest, StagedFileIsInvisibleUntilCommittedAndRemovedWhenAbandoned) {
  const fs::path p = dir_ / "a.csv";
  put(p, "old");
  {
    PendingFile pending = OutputFile("--csv", p).stage("new");
    EXPECT_EQ(read(p), "old");
    EXPECT_EQ(names(dir_).size(), 2u) << "the temporary file sits beside the target";
  }
  EXPECT_EQ(read(p), "old");
  EXPECT_EQ(names(dir_), std::vector<std::string>{"a.csv"});
  // Two stagings of the same path (as two processes would) do not share a temporary name.
  PendingFile a = OutputFile("--csv", p).stage("A");
  PendingFile b = OutputFile("--csv", p).stage("B");
  EXPECT_EQ(names(dir_).size(), 3u);
  a.commit();
  b.commit();
  EXPECT_EQ(read(p), "B");
}

TEST_F(OutputTest, SymbolicLinkIsFollowedAndKept) {
  const fs::path real = dir_ / "real.csv", link = dir_ / "link.csv", chain = dir_ / "chain.csv";
  put(real, "old");
  fs::create_symlink("real.csv", link);
  fs::create_symlink(link, chain);
  OutputFile("--csv", chain).write("new");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_TRUE(fs::is_symlink(chain));
  EXPECT_EQ(read(real), "new");
  // A dangling link: the file it names is created, the link stays.
  const fs::path dangling = dir_ / "dangling.csv";
  fs::create_symlink("made.csv", dangling);
  OutputFile("--csv", dangling).write("made");
  EXPECT_TRUE(fs::is_symlink(dangling));
  EXPECT_EQ(read(dir_ / "made.csv"), "made");
}

TEST_F(OutputTest, FifoIsWrittenInPlace) {
  const fs::path fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] { got = read(fifo); });
  OutputFile("--csv", fifo).write("through the pipe");
  reader.join();
  EXPECT_EQ(got, "through the pipe");
  EXPECT_EQ(fs::status(fifo).type(), fs::file_type::fifo) << "the FIFO is still a FIFO";
}

TEST_F(OutputTest, CharacterDeviceIsWrittenInPlaceAndAFullOneIsAnError) {
  // /dev/null and /dev/full: a regression here would replace them, so use copies of the nodes
  // when the machine allows making them, and skip (saying why) when it does not.
  const fs::path null = dir_ / "null", full = dir_ / "full";
  if (::mknod(null.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0 ||
      ::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0) {
    GTEST_SKIP() << "cannot make device nodes here (mknod: " << std::strerror(errno) << ")";
  }
  OutputFile("--csv", null).write("gone");
  EXPECT_EQ(fs::status(null).type(), fs::file_type::character);
  const std::string e = error_of([&] { OutputFile("--csv", full).write("x"); });
  EXPECT_NE(e.find("--csv " + full.string() + ": cannot write (No space left on device)"), std::string::npos)
      << e;
  EXPECT_EQ(fs::status(full).type(), fs::file_type::character);
}

TEST_F(OutputTest, RefusedPathsNameTheOptionAndTheReason) {
  EXPECT_EQ(error_of([&] { OutputFile("--csv", ""); }), "--csv: the path is empty");
  EXPECT_EQ(error_of([&] { OutputFile("--json", dir_); }),
            "--json " + dir_.string() + ": is a folder, not a file");
  EXPECT_EQ(error_of([&] { OutputFile("--json", dir_ / "x" / ".."); }),
            "--json " + (dir_ / "x" / "..").string() + ": names a folder, not a file");
  EXPECT_EQ(error_of([&] { OutputFile("--json", dir_ / "no" / "a.json"); }),
            "--json " + (dir_ / "no" / "a.json").string() + ": the folder " + (dir_ / "no").string() +
                " does not exist");
  const fs::path loop = dir_ / "loop";
  fs::create_symlink("loop", loop);
  EXPECT_NE(error_of([&] { OutputFile("--json", loop); }).find("too many levels of symbolic links"),
            std::string::npos);
  EXPECT_EQ(names(dir_), std::vector<std::string>{"loop"});
}

TEST_F(OutputTest, FullDiskLeavesNothingBehind) {
  // A file-size limit makes write(2) fail with EFBIG, as a full disk fails with ENOSPC.
  const fs::path p = dir_ / "big.json";
  put(p, "precious");
  struct rlimit old {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old;
  small.rlim_cur = 1000;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string e = error_of([&] { OutputFile("--json", p).write(std::string(100000, 'x')); });
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(e.find("--json " + p.string() + ": cannot write (File too large)"), std::string::npos) << e;
  EXPECT_EQ(read(p), "precious");
  EXPECT_EQ(names(dir_), std::vector<std::string>{"big.json"});
}

TEST_F(OutputTest, FolderIsMadeWholeWithItsMarker) {
  const fs::path out = dir_ / "rep";
  const OutputFolder folder("--out",
                            fs::path(out.string() + "/"));  // a trailing separator is the same folder
  {
    OutputFolder::Staging s = folder.stage();
    s.write("report.md", "# one");
    s.write("figures/a.svg", "<svg/>");
    EXPECT_FALSE(fs::exists(out)) << "nothing is in place before commit";
    s.commit();
  }
  EXPECT_EQ(read(out / "report.md"), "# one");
  EXPECT_EQ(read(out / kFolderMarker).substr(0, 18), "motobalance output");
  EXPECT_NE(read(out / kFolderMarker).find("figures/a.svg\nreport.md\n"), std::string::npos);
  // An earlier output folder is replaced whole; an abandoned staging leaves it as it was.
  {
    OutputFolder::Staging s = OutputFolder("--out", out).stage();
    s.write("report.md", "# abandoned");
  }
  EXPECT_EQ(read(out / "report.md"), "# one");
  {
    OutputFolder::Staging s = OutputFolder("--out", out).stage();
    s.write("report.md", "# two");
    s.commit();
  }
  EXPECT_EQ(read(out / "report.md"), "# two");
  EXPECT_FALSE(fs::exists(out / "figures"));
  EXPECT_EQ(names(dir_), std::vector<std::string>{"rep"}) << "no temporary or old folder is left";
}

// A chapter written as an output folder of its own inside a report (report/real-robot/): the next
// run that writes the report replaces both; a foreign file inside the chapter still stops it.
TEST_F(OutputTest, AnOutputFolderInsideAnEarlierOneIsOurs) {
  const fs::path out = dir_ / "report";
  {
    OutputFolder::Staging s = OutputFolder("--out", out).stage();
    s.write("report.md", "# r");
    s.commit();
  }
  {
    OutputFolder::Staging s = OutputFolder("--out", out / "chapter").stage();
    s.write("verdict.md", "# v");
    s.write("figures/x.png", "png");
    s.commit();
  }
  {
    OutputFolder::Staging s = OutputFolder("--out", out).stage();
    s.write("report.md", "# r2");
    s.commit();
  }
  EXPECT_EQ(read(out / "report.md"), "# r2");
  EXPECT_FALSE(fs::exists(out / "chapter"));
  {
    OutputFolder::Staging s = OutputFolder("--out", out / "chapter").stage();
    s.write("verdict.md", "# v");
    s.commit();
  }
  put(out / "chapter" / "mine.txt", "mine");
  EXPECT_NE(error_of([&] { OutputFolder("--out", out); }).find("it holds chapter/mine.txt"),
            std::string::npos);
  EXPECT_EQ(read(out / "chapter" / "mine.txt"), "mine");
}

TEST_F(OutputTest, ForeignFoldersAndFilesAreRefusedUntouched) {
  // A file where the folder should go.
  put(dir_ / "rep", "precious");
  EXPECT_EQ(error_of([&] { OutputFolder("--out", dir_ / "rep"); }),
            "--out " + (dir_ / "rep").string() + ": exists and is not a folder; nothing was written");
  // A folder of someone else's.
  fs::create_directories(dir_ / "home");
  put(dir_ / "home" / "notes.txt", "mine");
  EXPECT_NE(
      error_of([&] { OutputFolder("--out", dir_ / "home"); }).find("is not a folder that motobalance wrote"),
      std::string::npos);
  // An earlier output folder into which the user put a file of their own.
  {
    OutputFolder::Staging s = OutputFolder("--out", dir_ / "done").stage();
    s.write("report.md", "# r");
    s.commit();
  }
  put(dir_ / "done" / "my-notes.md", "mine");
  EXPECT_NE(error_of([&] { OutputFolder("--out", dir_ / "done"); }).find("it holds my-notes.md"),
            std::string::npos);
  EXPECT_EQ(read(dir_ / "done" / "my-notes.md"), "mine");
  // The working folder and its ancestors.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_ / "home");
  EXPECT_NE(
      error_of([&] { OutputFolder("--out", "."); }).find("is the working folder or one of its ancestors"),
      std::string::npos);
  EXPECT_NE(error_of([&] { OutputFolder("--out", ".."); }).find("ancestors"), std::string::npos);
  EXPECT_NE(error_of([&] { OutputFolder("--out", "/"); }).find("ancestors"), std::string::npos);
  fs::current_path(cwd);
  EXPECT_EQ(error_of([&] { OutputFolder("--out", ""); }), "--out: the path is empty");
  EXPECT_EQ(read(dir_ / "rep"), "precious");
  EXPECT_EQ(read(dir_ / "home" / "notes.txt"), "mine");
}

TEST_F(OutputTest, EmptyFolderIsAcceptedAndAFolderWithoutMarkerIsNot) {
  fs::create_directories(dir_ / "empty");
  {
    OutputFolder::Staging s = OutputFolder("--out", dir_ / "empty").stage();
    s.write("report.md", "# e");
    s.commit();
  }
  EXPECT_EQ(read(dir_ / "empty" / "report.md"), "# e");
  // The names of a report (as a report made before the marker existed, or the user's own folder
  // called so): without the marker it is not ours, whatever it holds.
  fs::create_directories(dir_ / "report" / "figures");
  put(dir_ / "report" / "report.md", "my thesis notes");
  put(dir_ / "report" / "reproduction.json", "{\"mine\": 1}");
  for (const char* f : {"a.png", "a.svg", "a.gp", "a.dat", "a.log"}) put(dir_ / "report" / "figures" / f, f);
  const std::string e = error_of([&] { OutputFolder("--out", dir_ / "report"); });
  EXPECT_EQ(e, "--out " + (dir_ / "report").string() +
                   ": it is not empty and has no .motobalance-output marker, so it is not a folder that "
                   "motobalance wrote (a report made before the marker existed is one of them); nothing was "
                   "touched: remove it yourself or choose another folder");
  EXPECT_EQ(read(dir_ / "report" / "report.md"), "my thesis notes");
  EXPECT_EQ(names(dir_ / "report" / "figures"),
            (std::vector<std::string>{"a.dat", "a.gp", "a.log", "a.png", "a.svg"}));
  // Also at the swap: a folder that a staging found empty but that was filled meanwhile.
  fs::create_directories(dir_ / "late");
  {
    OutputFolder::Staging s = OutputFolder("--out", dir_ / "late").stage();
    s.write("report.md", "# new");
    put(dir_ / "late" / "report.md", "theirs");
    EXPECT_NE(error_of([&] { s.commit(); }).find("has no .motobalance-output marker"), std::string::npos);
  }
  EXPECT_EQ(read(dir_ / "late" / "report.md"), "theirs");
  EXPECT_EQ(names(dir_), (std::vector<std::string>{"empty", "late", "report"}));
}

// Names up to the file system's limit (255 bytes): the temporary and old siblings shorten the name
// instead of passing the limit.
TEST_F(OutputTest, NamesOfAnyLegalLengthCanBeWritten) {
  for (const size_t n : {250u, 255u}) {
    const fs::path p = dir_ / std::string(n, 'j');
    OutputFile("--json", p).write("first");
    OutputFile("--json", p).write("second");
    EXPECT_EQ(read(p), "second");
    const fs::path f = dir_ / std::string(n, 'r');
    for (const char* text : {"# one", "# two"}) {
      OutputFolder::Staging s = OutputFolder("--out", f).stage();
      s.write("report.md", text);
      s.commit();
    }
    EXPECT_EQ(read(f / "report.md"), "# two");
  }
  // 127 two-byte characters (254 bytes): the shortened name is still whole characters.
  std::string accents;
  for (int i = 0; i < 127; ++i) accents += "\xc3\xa9";
  PendingFile pending = OutputFile("--csv", dir_ / accents).stage("x");
  std::string temp;
  for (const auto& e : names(dir_))
    if (e.size() > 200 && e.front() == '.') temp = e;
  ASSERT_FALSE(temp.empty());
  EXPECT_LE(temp.size(), 255u);
  const std::string stem = temp.substr(1, temp.find('.', 1) - 1);
  EXPECT_EQ(stem.size() % 2, 0u) << temp;
  EXPECT_EQ(accents.compare(0, stem.size(), stem), 0) << temp;
  pending.commit();
  EXPECT_EQ(read(dir_ / accents), "x");
  EXPECT_EQ(names(dir_).size(), 5u) << "no temporary or old sibling is left";
}

TEST_F(OutputTest, AFolderThatCannotBeWrittenIsRefusedBeforeAnyWork) {
  // An immutable folder refuses new files even to root (chattr +i), as a read-only one does.
  const fs::path locked = dir_ / "locked";
  fs::create_directories(locked);
  put(locked / "a.csv", "old");
  if (std::system(("chattr +i " + locked.string() + " 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "chattr +i is not available here";
  struct Unlock {
    fs::path p;
    ~Unlock() { (void)std::system(("chattr -i " + p.string()).c_str()); }
  } unlock{locked};
  const std::string why = "cannot write in the folder " + locked.string() + " (Operation not permitted)";
  EXPECT_EQ(error_of([&] { OutputFile("--csv", locked / "new.csv"); }),
            "--csv " + (locked / "new.csv").string() + ": " + why);
  EXPECT_EQ(error_of([&] { OutputFile("--csv", locked / "a.csv"); }),
            "--csv " + (locked / "a.csv").string() + ": " + why);
  EXPECT_EQ(error_of([&] { OutputFolder("--out", locked / "rep"); }),
            "--out " + (locked / "rep").string() + ": " + why);
  EXPECT_EQ(read(locked / "a.csv"), "old");
}

TEST_F(OutputTest, AnOutputThatIsAnInputIsRefused) {
  const fs::path robot = dir_ / "robot.toml";
  put(robot, "[robot]");
  const std::string why = ": is the input --robot " + robot.string() +
                          "; writing it would replace what the command reads: write it elsewhere";
  EXPECT_EQ(error_of([&] { check_not_input(OutputFile("--csv", robot), "--robot", robot); }),
            "--csv " + robot.string() + why);
  // Through a symbolic link, a hard link, another spelling of the path.
  fs::create_symlink("robot.toml", dir_ / "link.csv");
  fs::create_hard_link(robot, dir_ / "hard.csv");
  for (const fs::path& out : {dir_ / "link.csv", dir_ / "hard.csv", dir_ / "." / "robot.toml"}) {
    EXPECT_EQ(error_of([&] { check_not_input(OutputFile("--json", out), "--robot", robot); }),
              "--json " + out.string() + why)
        << out;
  }
  // Another file, a new file, the built-in default (no path).
  put(dir_ / "other.csv", "x");
  EXPECT_EQ(error_of([&] { check_not_input(OutputFile("--csv", dir_ / "other.csv"), "--robot", robot); }),
            "");
  EXPECT_EQ(error_of([&] { check_not_input(OutputFile("--csv", dir_ / "new.csv"), "--robot", robot); }), "");
  EXPECT_EQ(error_of([&] { check_not_input(OutputFile("--csv", robot), "--robot", ""); }), "");
  EXPECT_EQ(read(robot), "[robot]");
}

TEST_F(OutputTest, AnOutputFolderHoldingAnInputIsRefused) {
  const fs::path rep = dir_ / "rep";
  {
    OutputFolder::Staging s = OutputFolder("--out", rep).stage();
    s.write("study.toml", "[study]");
    s.commit();
  }
  const std::string why = ", which replacing the folder would remove: choose another folder";
  // The input lies in the folder (listed by its marker, so the folder itself would be replaced).
  EXPECT_EQ(error_of([&] { check_not_input(OutputFolder("--out", rep), "--study", rep / "study.toml"); }),
            "--out " + rep.string() + ": holds the input --study " + (rep / "study.toml").string() + why);
  // Through a link to the folder, and a hard link to the input from outside.
  fs::create_symlink("rep", dir_ / "rep-link");
  EXPECT_NE(error_of([&] {
              check_not_input(OutputFolder("--out", rep), "--study", dir_ / "rep-link" / "study.toml");
            }).find("holds the input --study"),
            std::string::npos);
  fs::create_hard_link(rep / "study.toml", dir_ / "mine.toml");
  EXPECT_EQ(error_of([&] { check_not_input(OutputFolder("--out", rep), "--study", dir_ / "mine.toml"); }),
            "--out " + rep.string() + ": holds the input --study " + (dir_ / "mine.toml").string() + why);
  // An input elsewhere, a folder not yet made.
  put(dir_ / "robot.toml", "[robot]");
  EXPECT_EQ(error_of([&] { check_not_input(OutputFolder("--out", rep), "--robot", dir_ / "robot.toml"); }),
            "");
  EXPECT_EQ(
      error_of([&] { check_not_input(OutputFolder("--out", dir_ / "new"), "--robot", dir_ / "robot.toml"); }),
      "");
  EXPECT_EQ(read(rep / "study.toml"), "[study]");
}

TEST_F(OutputTest, FileInsideTheFolderCollides) {
  const OutputFolder folder("--out", dir_ / "rep");
  EXPECT_EQ(error_of([&] { check_apart(folder, OutputFile("--json", dir_ / "rep")); }),
            "--json " + (dir_ / "rep").string() + ": lies in --out " + (dir_ / "rep").string() +
                ", which is replaced whole; write it elsewhere");
  fs::create_directories(dir_ / "rep");
  EXPECT_NE(error_of([&] { check_apart(folder, OutputFile("--json", dir_ / "rep" / "x.json")); }), "");
  EXPECT_EQ(error_of([&] { check_apart(folder, OutputFile("--json", dir_ / "rep.json")); }), "");
}

TEST_F(OutputTest, SignalInsideAScopeIsDeferredToTheNextCheck) {
  const fs::path p = dir_ / "a.json";
  bool interrupted = false;
  try {
    PendingFile pending = OutputFile("--json", p).stage("x");
    ::raise(SIGTERM);  // recorded, not fatal, while a temporary file exists
    pending.commit();
  } catch (const Interrupted& e) {
    interrupted = true;
    EXPECT_EQ(e.signal(), SIGTERM);
    EXPECT_STREQ(e.what(), "interrupted by SIGTERM; nothing was written");
  }
  EXPECT_TRUE(interrupted);
  EXPECT_TRUE(names(dir_).empty()) << "the temporary file was removed";
}

TEST_F(OutputTest, ProgramRunsInTheFolderAsked) {
  const fs::path log = dir_ / "log";
  fs::create_directories(dir_ / "work");
  EXPECT_EQ(run_program({"sh", "-c", "pwd >&2; echo x > made"}, log, dir_ / "work").exit_status, 0);
  EXPECT_EQ(read(log), (dir_ / "work").string() + "\n");
  EXPECT_EQ(read(dir_ / "work" / "made"), "x\n");
}

TEST_F(OutputTest, ProgramRunReportsStatusAndAMissingProgram) {
  const fs::path log = dir_ / "log";
  EXPECT_EQ(run_program({"sh", "-c", "echo oops >&2; exit 3"}, log).exit_status, 3);
  EXPECT_EQ(read(log), "oops\n");
  const ProgramRun killed = run_program({"sh", "-c", "kill -9 $$"}, log);
  EXPECT_EQ(killed.exit_status, -1);
  EXPECT_EQ(killed.signal, 9);
  EXPECT_NE(error_of([&] {
              run_program({"motobalance-no-such-program"}, log);
            }).find("cannot run motobalance-no-such-program (No such file or directory)"),
            std::string::npos);
}

}  // namespace
}  // namespace motobalance::io
