// Scene TOML -> plain option structs. The only place that knows the file format; units in key
// names (mm, MPa, GPa, deg) are converted to SI here. Errors name the file, key and allowed range.
#pragma once

#include <stdexcept>
#include <string>

#include "rockcal/solver/options.hpp"

namespace rockcal::cli {

struct Scene {
  std::string source = "<defaults>";
  solver::SpecimenOptions specimen;
  solver::FlatJointOptions flat_joint;
  solver::LoadingOptions loading;
  solver::RunControl run;
};

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads and validates a scene file; throws InputError with "file: key ..." messages.
Scene read_scene(const std::string& path);
// Validates all option structs of a scene; throws InputError naming the source.
void validate_scene(const Scene& scene);
// The scene as TOML text in the same schema (round-trips through read_scene), for people.
std::string scene_to_toml(const Scene& scene);
// Every input that changes the numbers, in SI at full precision (17 digits), in a fixed order:
// the text a run's content key is hashed from. Thread count and progress are not in it.
std::string canonical_inputs(const Scene& scene);

}  // namespace rockcal::cli
