// TOML files of the macro layer -> plain structs: fitted relations (data/coefficients/*.toml).
// Errors name the file, key and allowed range.
#pragma once

#include <string>

#include "rockcal/regress/inversion.hpp"

namespace rockcal::cli {

regress::Relations read_relations(const std::string& path);
// rockcal's own relations, built in from the shipped file named by kDefaultCoefficientsName
// (data/coefficients/): the default of calibrate and invert.
regress::Relations default_relations();

}  // namespace rockcal::cli
