// Candidate contact pairs from a uniform cell grid (cell = 2 rmax + skin). Verlet-style: the list
// holds every pair within R1 + R2 + skin, so it is rebuilt only when something has moved far.
#pragma once

#include <cstdint>
#include <vector>

namespace rockcal::solver {

// Pairs (first < second) whose surface gap is below `skin`, sorted by (first, second).
void find_neighbor_pairs(const std::vector<double>& x, const std::vector<double>& y,
                         const std::vector<double>& radius, double skin, double max_radius,
                         std::vector<std::int32_t>& first, std::vector<std::int32_t>& second);

}  // namespace rockcal::solver
