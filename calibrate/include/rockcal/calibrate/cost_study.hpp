// Error against run time: for each knob that trades accuracy for speed (loading velocity, w/d,
// number of realisations, density scaling), the deviation of each property's mean from the
// slowest, most accurate setting, beside what the setting cost. All runs are stored studies, so
// the study resumes and its points are shared with anything else that ran the same scenes.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "rockcal/calibrate/scene.hpp"

namespace rockcal::calibrate {

struct CostOptions {
  std::vector<double> velocity_factors = {0.5, 1, 2, 4};  // x the scene's platen/grip velocity
  std::vector<double> w_over_d = {10, 15, 20, 30, 45, 60};
  std::vector<int> realisations = {1, 2, 3, 5, 8};  // the mean of seeds 1..R
  std::vector<double> density_scaling = {1, 1.3, 2};
  int base_realisations = 3;  // seeds per setting for the other knobs
};

// Properties in a fixed order: UCS [MPa], TS [MPa], E [GPa], nu.
inline constexpr const char* kCostProperties[] = {"UCS", "TS", "E", "nu"};

struct CostRow {
  std::string knob;        // loading_velocity, width_over_d, realisations, density_scaling
  double value = 0;        // the knob's setting (velocity: factor on the scene's velocities)
  bool reference = false;  // the slowest, most accurate setting of its knob
  int realisations = 0;
  int lab_values = 0, runs = 0;                            // lab-value tests among the runs
  std::array<std::optional<double>, 4> mean;               // over the realisations' lab values
  std::array<std::optional<double>, 4> deviation_percent;  // from the knob's reference
  std::optional<double> max_abs_deviation_percent;
  double cpu_seconds = 0;  // sum of the runs' wall times (genesis included)
  std::string note;        // statuses other than a lab value, e.g. "3 dynamic"
};

// Runs every setting of every knob around `base` (the base point itself: velocity factor 1, the
// base w/d, no density scaling), stored under studies named `name`/<knob>.
std::vector<CostRow> run_cost_study(const std::string& name, const Scene& base,
                                    const CostOptions& options, const std::string& store_path,
                                    int workers, bool quiet);

}  // namespace rockcal::calibrate
