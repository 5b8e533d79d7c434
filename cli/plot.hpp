// A small SVG line-plot writer for the curves people look at (no plotting dependency needed).
#pragma once

#include <string>
#include <vector>

namespace rockcal::cli {

struct Series {
  std::string label;
  std::vector<double> x, y;
  bool markers = false;  // points instead of a line (observations)
};

struct PlotOptions {
  std::string title, x_label, y_label;
  bool log_x = false;
};

// Writes the series as an SVG file; throws std::runtime_error if the file cannot be written.
void write_svg_plot(const std::string& path, const std::vector<Series>& series,
                    const PlotOptions& options);

}  // namespace rockcal::cli
