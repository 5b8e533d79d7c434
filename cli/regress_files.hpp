// TOML files of the macro layer -> plain structs: fitted relations (data/coefficients/*.toml) and
// rock targets (data/rocks/*.toml). Errors name the file, key and allowed range.
#pragma once

#include <string>

#include "rockcal/regress/inversion.hpp"

namespace rockcal::cli {

regress::Relations read_relations(const std::string& path);

struct RockTargets {
  std::string name;
  regress::MacroProperties target;
  double friction_angle_deg = 35.0;
};
RockTargets read_rock(const std::string& path);

}  // namespace rockcal::cli
