#include "rockcal/solver/options.hpp"

#include <cmath>
#include <sstream>

namespace rockcal::solver {
namespace {

// Returns "key = value is outside range" when value is not in [lo, hi] (or (lo, hi) if open).
std::string check(const char* key, double value, double lo, double hi, bool open = false) {
  const bool bad =
      !std::isfinite(value) || (open ? (value <= lo || value >= hi) : (value < lo || value > hi));
  if (!bad) return {};
  std::ostringstream s;
  s.precision(12);
  s << key << " = " << value << " is outside the allowed range " << (open ? "(" : "[") << lo << ", "
    << hi << (open ? ")" : "]");
  return s.str();
}

std::string first_error(std::initializer_list<std::string> errors) {
  for (const auto& e : errors)
    if (!e.empty()) return e;
  return {};
}

}  // namespace

std::string SpecimenOptions::validate() const {
  return first_error({check("specimen.width", width, 0.0, 100.0, true),
                      check("specimen.height", height, 0.0, 100.0, true),
                      check("specimen.width_over_d", width_over_d, 2.0, 500.0),
                      check("specimen.radius_ratio", radius_ratio, 1.0, 10.0),
                      check("specimen.porosity", porosity, 0.0, 0.5, true),
                      check("specimen.density", density, 0.0, 1e5, true),
                      check("specimen.installation_gap_ratio", installation_gap_ratio, 0.0, 1.0),
                      check("specimen.seating_stress", seating_stress, 0.0, 1e9, true),
                      check("specimen.min_contacts", min_contacts, 0, 6)});
}

std::string FlatJointOptions::validate() const {
  return first_error({check("flat_joint.E_star", E_star, 0.0, 1e13, true),
                      check("flat_joint.stiffness_ratio", stiffness_ratio, 0.1, 100.0),
                      check("flat_joint.tensile_strength", tensile_strength, 0.0, 1e10),
                      check("flat_joint.cohesion", cohesion, 0.0, 1e10),
                      check("flat_joint.friction_angle", friction_angle, 0.0,
                            89.0 * 3.14159265358979323846 / 180.0),
                      check("flat_joint.friction", friction, 0.0, 10.0),
                      check("flat_joint.element_count", element_count, 1, 32),
                      check("flat_joint.radius_multiplier", radius_multiplier, 1e-3, 1.0),
                      check("flat_joint.wall_E_star", wall_E_star, 0.0, 1e13)});
}

std::string RunControl::validate() const {
  return first_error({check("run.local_damping", local_damping, 0.0, 0.99),
                      check("run.timestep_safety", timestep_safety, 0.01, 1.0),
                      check("run.density_scaling", density_scaling, 1.0, 1e6),
                      check("run.threads", threads, 1, 1024)});
}

std::string LoadingOptions::validate() const {
  std::string e = first_error({check("test.platen_velocity", platen_velocity, 0.0, 100.0, true),
                               check("test.strain_rate", strain_rate, 0.0, 1e4),
                               check("test.stop_fraction", stop_fraction, 0.0, 1.0, true),
                               check("test.max_strain", max_strain, 0.0, 1.0, true),
                               check("test.grip_fraction", grip_fraction, 0.0, 0.45, true),
                               check("test.sample_strain", sample_strain, 0.0, 0.01, true),
                               check("test.modulus_low", modulus_low, 0.0, 1.0, true),
                               check("test.modulus_high", modulus_high, 0.0, 1.0, true)});
  if (e.empty() && modulus_low >= modulus_high)
    e = "test.modulus_low must be below test.modulus_high";
  return e;
}

}  // namespace rockcal::solver
