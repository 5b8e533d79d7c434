// A measured number in a JSON report: the number, or null where it is not finite (no fit, no
// interval), so that a report never holds NaN or inf, which JSON cannot say.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>

namespace rockcal::cli {

inline nlohmann::json finite_json(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

}  // namespace rockcal::cli
