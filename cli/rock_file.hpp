// Rock TOML (data/rocks/*.toml, format in docs/rocks.md) -> calibrate::Rock. Errors name the
// file, key and allowed range; unknown keys and wrong types are refused.
#pragma once

#include <optional>
#include <string>

#include "rockcal/calibrate/rock.hpp"

namespace rockcal::cli {

calibrate::Rock read_rock(const std::string& path);

// `rockcal calibrate`'s flags that override a rock file's keys (--tol: calibration.tolerance, ...).
struct RockFlags {
  std::optional<double> tol, ucs_tol, budget_minutes, width_over_d;
  std::optional<int> realisations, budget_runs;
};
// Sets each given flag on the rock, checked against the range of the key it overrides (the one
// range read_rock applies): an error names the flag and the range.
void apply_rock_flags(calibrate::Rock& rock, const RockFlags& flags);

}  // namespace rockcal::cli
