#include "neighbor_list.hpp"

#include <algorithm>
#include <cmath>

namespace rockcal::solver {

void find_neighbor_pairs(const std::vector<double>& x, const std::vector<double>& y,
                         const std::vector<double>& radius, double skin, double max_radius,
                         std::vector<std::int32_t>& first, std::vector<std::int32_t>& second) {
  first.clear();
  second.clear();
  const std::size_t n = x.size();
  if (n < 2) return;
  const auto [xmin_it, xmax_it] = std::minmax_element(x.begin(), x.end());
  const auto [ymin_it, ymax_it] = std::minmax_element(y.begin(), y.end());
  const double xmin = *xmin_it, ymin = *ymin_it;
  // Cells no smaller than the largest pair reach; enlarged if the extent would need more than
  // ~4 cells per particle (a scattered or exploding assembly must not allocate a huge grid).
  const double extent_x = *xmax_it - xmin, extent_y = *ymax_it - ymin;
  double cell = 2.0 * max_radius + skin;
  const double cells_wanted = 4.0 * double(n) + 16.0;
  if ((extent_x / cell + 1) * (extent_y / cell + 1) > cells_wanted)
    cell = std::max(cell, std::sqrt((extent_x + cell) * (extent_y + cell) / cells_wanted) * 1.01);
  const int nx = std::max(1, int(extent_x / cell) + 1);
  const int ny = std::max(1, int(extent_y / cell) + 1);
  // Counting sort of particles into cells (stable, so the order within a cell is by index).
  std::vector<std::int32_t> cell_of(n), start(std::size_t(nx) * ny + 1, 0), sorted(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = std::min(nx - 1, int((x[i] - xmin) / cell));
    const int cy = std::min(ny - 1, int((y[i] - ymin) / cell));
    cell_of[i] = cy * nx + cx;
    ++start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c + 1 < start.size(); ++c) start[c + 1] += start[c];
  std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted[fill[cell_of[i]]++] = std::int32_t(i);

  std::vector<std::int32_t> partners;
  for (std::size_t i = 0; i < n; ++i) {
    partners.clear();
    const int cx = cell_of[i] % nx, cy = cell_of[i] / nx;
    for (int oy = std::max(0, cy - 1); oy <= std::min(ny - 1, cy + 1); ++oy)
      for (int ox = std::max(0, cx - 1); ox <= std::min(nx - 1, cx + 1); ++ox) {
        const int c = oy * nx + ox;
        for (std::int32_t s = start[c]; s < start[c + 1]; ++s) {
          const std::int32_t j = sorted[s];
          if (std::size_t(j) <= i) continue;
          const double dx = x[j] - x[i], dy = y[j] - y[i];
          const double reach = radius[i] + radius[j] + skin;
          if (dx * dx + dy * dy < reach * reach) partners.push_back(j);
        }
      }
    std::sort(partners.begin(), partners.end());
    for (std::int32_t j : partners) {
      first.push_back(std::int32_t(i));
      second.push_back(j);
    }
  }
}

}  // namespace rockcal::solver
