// Figures drawn by gnuplot: a small declarative plot description rendered to SVG and PNG.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "motobalance/core/types.hpp"
#include "motobalance/io/output.hpp"

namespace motobalance::report {

/// One data series: columns of `data` are x, y (and for "labels" a third column holds the
/// index into `labels`).
struct Series {
  std::string title;                ///< legend entry ("" for none)
  Matrix data;                      ///< N x 2
  std::string style = "lines";      ///< gnuplot "with" clause, e.g. "lines lw 2", "points pt 2 ps 2"
  std::vector<std::string> labels;  ///< for style "labels": one text per row
};

/// A 2-D figure. Axis ranges are automatic unless set (xmin < xmax).
struct Plot {
  std::string stem;  ///< file name without extension
  std::string title;
  std::string xlabel, ylabel;
  std::vector<Series> series;
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
  bool equal_axes = false;                ///< same scale on both axes (pole-zero maps)
  bool unit_circle = false;               ///< draw |z| = 1 (discrete pole-zero maps)
  bool zero_axes = true;                  ///< draw the x = 0 and y = 0 axes
  bool logx = false;                      ///< logarithmic x axis (x values must be > 0)
  std::string key = "outside right top";  ///< gnuplot legend placement ("inside right bottom", ...)
  int panel_height = 330;  ///< pixels per panel when the figure has panels `below` (set on the first)
  double xtic_step = 0;    ///< x tic spacing from xmin (0, or no x range: automatic)
  /// Further panels stacked below this one in the same figure (their `stem` is ignored).
  std::vector<Plot> below;
};

/// Writes `<subdir>/<stem>.dat` and `.gp` into the staging folder `out`, and runs gnuplot on them to
/// produce `.svg` and `.png` (1000 px wide) beside them; gnuplot's messages go to `.log`, removed
/// when empty. The script names its data and its figures relative to its own folder (gnuplot runs
/// there), so `cd figures && gnuplot <stem>.gp` redraws the figure wherever the report lies. Throws
/// io::OutputError when gnuplot cannot be run or fails (with the first lines of its messages),
/// io::Interrupted on SIGINT/SIGTERM.
void render(const Plot& plot, const io::OutputFolder::Staging& out, const std::filesystem::path& subdir);

}  // namespace motobalance::report
