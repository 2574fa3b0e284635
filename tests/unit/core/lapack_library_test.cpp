// lapack_library / blas_library: the process loads the BLAS/LAPACK the build chose
// (MOTOBALANCE_LAPACK, cmake/Dependencies.cmake), or the one a test run chose with LD_LIBRARY_PATH
// (tests/CMakeLists.txt); the CLI reports the same in --version.
#include "motobalance/core/lapack_library.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"

namespace motobalance {
namespace {

namespace fs = std::filesystem;

// The folders the libraries must come from: those of LD_LIBRARY_PATH that hold a BLAS or LAPACK
// (a run's choice, which the dynamic linker searches before the programs' RUNPATH), else the
// build's (empty for MOTOBALANCE_LAPACK=system, where any implementation is right).
std::vector<fs::path> expected_folders() {
  std::vector<fs::path> out;
  auto add = [&](const std::string& list, bool only_with_lapack) {
    std::istringstream in(list);
    for (std::string f; std::getline(in, f, ':');) {
      if (f.empty()) continue;
      if (only_with_lapack && !fs::exists(fs::path(f) / "liblapack.so.3") &&
          !fs::exists(fs::path(f) / "libblas.so.3"))
        continue;
      out.push_back(fs::canonical(f));
    }
  };
  if (const char* env = std::getenv("LD_LIBRARY_PATH")) add(env, true);
  if (out.empty()) add(MOTOBALANCE_LAPACK_FOLDERS, false);
  return out;
}

bool in_one_of(const std::string& file, const std::vector<fs::path>& folders) {
  for (const fs::path& f : folders)
    if (fs::path(file).parent_path() == f) return true;
  return false;
}

TEST(LapackInUse, IsTheChosenImplementation) {
  const std::string lapack = lapack_library(), blas = blas_library();
  ASSERT_FALSE(lapack.empty()) << "no loaded object defines dgees_";
  ASSERT_FALSE(blas.empty()) << "no loaded object defines dgemm_";
  const std::vector<fs::path> folders = expected_folders();
  if (folders.empty()) GTEST_SKIP() << "MOTOBALANCE_LAPACK=system: " << lapack;
  EXPECT_TRUE(in_one_of(lapack, folders)) << "LAPACK from " << lapack;
  EXPECT_TRUE(in_one_of(blas, folders)) << "BLAS from " << blas;
}

TEST(LapackInUse, TheCliReportsTheSameLibraries) {
  const testing::CliRun r = testing::run_cli("--version");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("LAPACK: " + lapack_library() + "\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("BLAS:   " + blas_library() + "\n"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace motobalance
