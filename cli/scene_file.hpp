// Scene TOML -> plain option structs. The only place that knows the file format; units in key
// names (mm, MPa, GPa, deg) are converted to SI here. Errors name the file, key and allowed range.
#pragma once

#include <stdexcept>
#include <string>

#include "rockcal/solver/options.hpp"

namespace rockcal::cli {

// Published results for the scene's micro-parameters (optional [reference] table), printed beside
// rockcal's so a user sees at once whether they transfer. Not an input: never in the run key.
struct SceneReference {
  std::string source;                                 // e.g. "PFC2D, thesis Table 4.3"
  double ucs_MPa = 0, ts_MPa = 0, E_GPa = 0, nu = 0;  // 0: not given
};

struct Scene {
  std::string source = "<defaults>";
  SceneReference reference;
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
