// The scene fields (option_schema.hpp). Ranges: what a lab sample and the solver can take; each
// bound says why where it is not plain.
#include "rockcal/solver/option_schema.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace rockcal::solver {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = std::numbers::pi / 180.0;

template <typename O>
OptionField<O> real(const char* s, const char* n, const char* k, double unit, double lo, double hi,
                    bool open, double O::*m) {
  OptionField<O> f{s, n, k, unit, lo, hi, open, true};
  f.real = m;
  return f;
}
template <typename O>
OptionField<O> integer(const char* s, const char* n, const char* k, double lo, double hi, int O::*m,
                       bool keyed = true) {
  OptionField<O> f{s, n, k, 1.0, lo, hi, false, keyed};
  f.integer = m;
  return f;
}

using S = SpecimenOptions;
using F = FlatJointOptions;
using L = LoadingOptions;
using R = RunControl;
using J = SmoothJointOptions;

const OptionField<S> kSpecimen[] = {
    real<S>("specimen", "width", "width_mm", 1e-3, 0.0, 100.0, true, &S::width),
    real<S>("specimen", "height", "height_mm", 1e-3, 0.0, 100.0, true, &S::height),
    real<S>("specimen", "width_over_d", "width_over_d", 1.0, 2.0, 500.0, false, &S::width_over_d),
    real<S>("specimen", "radius_ratio", "radius_ratio", 1.0, 1.0, 10.0, false, &S::radius_ratio),
    real<S>("specimen", "porosity", "porosity", 1.0, 0.0, 0.5, true, &S::porosity),
    real<S>("specimen", "density", "density_kg_m3", 1.0, 0.0, 1e5, true, &S::density),
    real<S>("specimen", "material_pressure", "material_pressure_MPa", 1e6, 0.0, 1e9, true,
            &S::material_pressure),
    real<S>("specimen", "packing_modulus", "packing_modulus_GPa", 1e9, 1e6, 1e12, false,
            &S::packing_modulus),
    real<S>("specimen", "installation_gap_ratio", "installation_gap_ratio", 1.0, 0.0, 1.0, false,
            &S::installation_gap_ratio),
    // At most 0.1 x width, checked in validate().
    real<S>("specimen", "installation_gap", "installation_gap_mm", 1e-3, 0.0, kInf, false,
            &S::installation_gap),
    [] {
      OptionField<S> f{"specimen", "seed", "seed", 1.0, 0.0, 1.8446744073709552e19, false, true};
      f.count = &S::seed;
      return f;
    }(),
};

// E* above 500 GPa (stiffer than any mineral; tungsten carbide is ~600) is a unit slip.
const OptionField<F> kFlatJoint[] = {
    real<F>("flat_joint", "E_star", "E_star_GPa", 1e9, 0.0, 5e11, true, &F::E_star),
    real<F>("flat_joint", "stiffness_ratio", "stiffness_ratio", 1.0, 0.1, 100.0, false,
            &F::stiffness_ratio),
    real<F>("flat_joint", "tensile_strength", "tensile_strength_MPa", 1e6, 0.0, 1e10, true,
            &F::tensile_strength),
    real<F>("flat_joint", "cohesion", "cohesion_MPa", 1e6, 0.0, 1e10, true, &F::cohesion),
    real<F>("flat_joint", "friction_angle", "friction_angle_deg", kDeg, 0.0, 89.0 * kDeg, false,
            &F::friction_angle),
    real<F>("flat_joint", "friction", "friction", 1.0, 0.0, 10.0, false, &F::friction),
    integer<F>("flat_joint", "element_count", "element_count", 1, 32, &F::element_count),
    real<F>("flat_joint", "radius_multiplier", "radius_multiplier", 1.0, 1e-3, 1.0, false,
            &F::radius_multiplier),
    real<F>("flat_joint", "wall_E_star", "wall_E_star_GPa", 1e9, 0.0, 5e11, false, &F::wall_E_star),
};

// One [[joint]] table. A joint's centre may lie anywhere a specimen can reach (widths up to 100 m).
const OptionField<J> kJoint[] = {
    real<J>("joint", "angle", "angle_deg", kDeg, 0.0, 180.0 * kDeg, false, &J::angle),
    real<J>("joint", "x", "x_mm", 1e-3, -100.0, 100.0, false, &J::x),
    real<J>("joint", "y", "y_mm", 1e-3, -100.0, 100.0, false, &J::y),
    real<J>("joint", "length", "length_mm", 1e-3, 0.0, 1000.0, false, &J::length),
    real<J>("joint", "normal_stiffness", "normal_stiffness_GPa_m", 1e9, 0.0, 1e16, true,
            &J::normal_stiffness),
    real<J>("joint", "shear_stiffness", "shear_stiffness_GPa_m", 1e9, 0.0, 1e16, true,
            &J::shear_stiffness),
    real<J>("joint", "friction_angle", "friction_angle_deg", kDeg, 0.0, 89.0 * kDeg, false,
            &J::friction_angle),
    real<J>("joint", "dilation_angle", "dilation_angle_deg", kDeg, 0.0, 60.0 * kDeg, false,
            &J::dilation_angle),
    real<J>("joint", "cohesion", "cohesion_MPa", 1e6, 0.0, 1e10, false, &J::cohesion),
    real<J>("joint", "tensile_strength", "tensile_strength_MPa", 1e6, 0.0, 1e10, false,
            &J::tensile_strength),
    [] {
      OptionField<J> f{"joint", "bonded", "bonded", 1.0, 0.0, 1.0, false, true};
      f.flag = &J::bonded;
      return f;
    }(),
    real<J>("joint", "radius_multiplier", "radius_multiplier", 1.0, 1e-3, 1.0, false,
            &J::radius_multiplier),
    [] {
      OptionField<J> f{"joint", "areas_tile_joint", "areas_tile_joint", 1.0, 0.0, 1.0, false, true};
      f.flag = &J::areas_tile_joint;
      return f;
    }(),
};

const OptionField<L> kLoading[] = {
    real<L>("test", "platen_velocity", "platen_velocity_m_s", 1.0, 0.0, 100.0, true,
            &L::platen_velocity),
    real<L>("test", "grip_velocity", "grip_velocity_m_s", 1.0, 0.0, 100.0, true, &L::grip_velocity),
    real<L>("test", "brazilian_velocity", "brazilian_velocity_m_s", 1.0, 0.0, 100.0, true,
            &L::brazilian_velocity),
    real<L>("test", "brazilian_arc", "brazilian_arc_deg", kDeg, 0.0, 60.0 * kDeg, false,
            &L::brazilian_arc),
    real<L>("test", "confining_stress", "confining_stress_MPa", 1e6, 0.0, 1e9, false,
            &L::confining_stress),
    real<L>("test", "strain_rate", "strain_rate_per_s", 1.0, 0.0, 1e4, false, &L::strain_rate),
    real<L>("test", "stop_fraction", "stop_fraction", 1.0, 0.0, 1.0, true, &L::stop_fraction),
    real<L>("test", "max_strain", "max_strain", 1.0, 0.0, 1.0, true, &L::max_strain),
    real<L>("test", "grip_fraction", "grip_fraction", 1.0, 0.0, 0.45, true, &L::grip_fraction),
    real<L>("test", "sample_strain", "sample_strain", 1.0, 0.0, 0.01, true, &L::sample_strain),
    real<L>("test", "elastic_low", "elastic_low", 1.0, 0.0, 1.0, false, &L::elastic_low),
    real<L>("test", "elastic_high", "elastic_high", 1.0, 0.0, 1.0, true, &L::elastic_high),
    real<L>("test", "crack_initiation_fraction", "crack_initiation_fraction", 1.0, 0.0, 1.0, false,
            &L::crack_initiation_fraction),
    integer<L>("test", "elastic_min_points", "elastic_min_points", 2, 100000,
               &L::elastic_min_points),
    real<L>("test", "isrm_low", "isrm_low", 1.0, 0.0, 1.0, true, &L::isrm_low),
    real<L>("test", "isrm_high", "isrm_high", 1.0, 0.0, 1.0, true, &L::isrm_high),
    real<L>("test", "quasi_static_ratio", "quasi_static_ratio", 1.0, 0.0, 1.0, false,
            &L::quasi_static_ratio),
};

const OptionField<R> kRun[] = {
    real<R>("run", "local_damping", "local_damping", 1.0, 0.0, 0.99, false, &R::local_damping),
    real<R>("run", "timestep_safety", "timestep_safety", 1.0, 0.01, 1.0, false,
            &R::timestep_safety),
    real<R>("run", "density_scaling", "density_scaling", 1.0, 1.0, 1e6, false, &R::density_scaling),
    // Results do not depend on the thread count, so it is not in the run key.
    integer<R>("run", "threads", "threads", 1, 1024, &R::threads, false),
    [] {
      OptionField<R> f{"run", "record_cracks", "record_cracks", 1.0, 0.0, 1.0, false, true};
      f.flag = &R::record_cracks;
      return f;
    }(),
};

}  // namespace

std::span<const OptionField<SpecimenOptions>> specimen_fields() { return kSpecimen; }
std::span<const OptionField<FlatJointOptions>> flat_joint_fields() { return kFlatJoint; }
std::span<const OptionField<LoadingOptions>> loading_fields() { return kLoading; }
std::span<const OptionField<RunControl>> run_fields() { return kRun; }
std::span<const OptionField<SmoothJointOptions>> joint_fields() { return kJoint; }

template <typename Options>
std::string range_error(std::span<const OptionField<Options>> fields, const Options& o) {
  for (const OptionField<Options>& f : fields) {
    const double v = f.value(o);
    const bool bad =
        !std::isfinite(v) || (f.open ? (v <= f.lo || v >= f.hi) : (v < f.lo || v > f.hi));
    if (!bad) continue;
    std::ostringstream s;
    s.precision(12);
    s << f.section << '.' << f.name << " = " << v << " is outside the allowed range "
      << (f.open ? "(" : "[") << f.lo << ", " << f.hi << (f.open ? ")" : "]");
    return s.str();
  }
  return {};
}

template std::string range_error(std::span<const OptionField<SpecimenOptions>>,
                                 const SpecimenOptions&);
template std::string range_error(std::span<const OptionField<FlatJointOptions>>,
                                 const FlatJointOptions&);
template std::string range_error(std::span<const OptionField<LoadingOptions>>,
                                 const LoadingOptions&);
template std::string range_error(std::span<const OptionField<RunControl>>, const RunControl&);
template std::string range_error(std::span<const OptionField<SmoothJointOptions>>,
                                 const SmoothJointOptions&);

}  // namespace rockcal::solver
