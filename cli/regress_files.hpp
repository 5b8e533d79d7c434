// TOML files of the macro layer -> plain structs: fitted relations (data/coefficients/*.toml).
// Errors name the file, key and allowed range.
#pragma once

#include <string>

#include "rockcal/regress/inversion.hpp"

namespace rockcal::cli {

regress::Relations read_relations(const std::string& path);

}  // namespace rockcal::cli
