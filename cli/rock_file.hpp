// Rock TOML (data/rocks/*.toml, format in docs/rocks.md) -> calibrate::Rock. Errors name the
// file, key and allowed range; unknown keys and wrong types are refused.
#pragma once

#include <string>

#include "rockcal/calibrate/rock.hpp"

namespace rockcal::cli {

calibrate::Rock read_rock(const std::string& path);

}  // namespace rockcal::cli
