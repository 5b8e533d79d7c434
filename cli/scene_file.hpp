// Scene TOML -> plain option structs. The only place that knows the file format; units in key
// names (mm, MPa, GPa, deg) are converted to SI here. Errors name the file, key and allowed range.
#pragma once

#include <stdexcept>
#include <string>

#include "rockcal/calibrate/scene.hpp"

namespace rockcal::cli {

using calibrate::canonical_inputs;
using calibrate::Scene;
using calibrate::scene_to_toml;
using calibrate::SceneReference;

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads and validates a scene file; throws InputError with "file: key ..." messages.
Scene read_scene(const std::string& path);
// Validates all option structs of a scene; throws InputError naming the source.
void validate_scene(const Scene& scene);
}  // namespace rockcal::cli
