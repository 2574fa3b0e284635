// gnuplot rendering: the saved script names its files relative to its folder (it redraws the figure
// from there, wherever the report is moved), and a panel without series is still drawn.
#include "motobalance/report/plot.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/cli_runner.hpp"

namespace motobalance::report {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool have_gnuplot() { return std::system("gnuplot --version > /dev/null 2>&1") == 0; }

TEST(Plot, TheSavedScriptRedrawsTheFigureFromItsOwnFolder) {
  if (!have_gnuplot()) GTEST_SKIP() << "no gnuplot";
  const fs::path dir = motobalance::testing::fresh_temp_dir("plot", "relative");
  Plot p;
  p.stem = "line";
  p.title = "a line";
  Matrix xy(3, 2);
  xy << 0, 0, 1, 1, 2, 4;
  p.series.push_back({"y", xy, "lines", {}});
  {
    io::OutputFolder::Staging s = io::OutputFolder("--out", dir / "rep").stage();
    render(p, s, "figures");
    s.commit();
  }
  const fs::path figures = dir / "rep" / "figures";
  const std::string gp = read(figures / "line.gp");
  EXPECT_EQ(gp.find(dir.string()), std::string::npos) << gp;
  EXPECT_NE(gp.find("set output \"line.svg\""), std::string::npos) << gp;
  EXPECT_NE(gp.find("plot \"line.dat\" index 0"), std::string::npos) << gp;
  const std::string svg = read(figures / "line.svg");
  ASSERT_FALSE(svg.empty());
  // Moved elsewhere, the script redraws the same figure.
  fs::rename(dir / "rep", dir / "moved");
  fs::remove(dir / "moved" / "figures" / "line.svg");
  const std::string cmd = "cd '" + (dir / "moved" / "figures").string() + "' && gnuplot line.gp";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(read(dir / "moved" / "figures" / "line.svg"), svg);
  fs::remove_all(dir);
}

TEST(Plot, APanelWithoutSeriesIsDrawnEmpty) {
  if (!have_gnuplot()) GTEST_SKIP() << "no gnuplot";
  const fs::path dir = motobalance::testing::fresh_temp_dir("plot", "empty");
  Plot p;
  p.stem = "empty";
  p.xmin = 0;
  p.xmax = 2;
  p.below.push_back(Plot{});  // a second panel, empty too, with automatic ranges
  {
    io::OutputFolder::Staging s = io::OutputFolder("--out", dir / "rep").stage();
    render(p, s, "figures");
    s.commit();
  }
  EXPECT_FALSE(read(dir / "rep" / "figures" / "empty.svg").empty());
  EXPECT_NE(read(dir / "rep" / "figures" / "empty.gp").find("nothing to show"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace motobalance::report
