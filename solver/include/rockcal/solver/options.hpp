// Plain option structs for a numerical specimen and the lab tests run on it. All values SI
// (m, Pa, s, kg, rad) unless a name says otherwise; the TOML reader in cli/ converts thesis units
// (mm, MPa, GPa, deg) at the boundary. Each struct has one validator returning an error message
// (empty when valid), in the manner of ceres::Solver::Options::IsValid.
#pragma once

#include <cstdint>
#include <string>

namespace rockcal::solver {

// Geometry and microstructure of the bonded-particle specimen (thesis Table 3.3).
struct SpecimenOptions {
  double width = 0.054;        // w [m]
  double height = 0.108;       // l [m]
  double width_over_d = 45.0;  // w/d, d = median particle diameter
  double radius_ratio = 1.66;  // rmax/rmin, radii uniform in [rmin, rmax]
  double porosity = 0.16;      // target 2D porosity (void area / total area)
  double density = 2650.0;     // grain density [kg/m3], unit depth
  // Flat joints are installed at grain pairs whose surface gap is <= installation_gap_ratio * rmin
  // (thesis Table 4.4: g/rmin = 0.04).
  double installation_gap_ratio = 0.04;
  double seating_stress = 1.0e5;  // isotropic packing stress before bonding [Pa] (PFC4: ~0.1 MPa)
  int min_contacts = 3;           // floaters (fewer contacts) are removed before bonding
  std::uint64_t seed = 1;

  std::string validate() const;
};

// Flat-joint micro-parameters (Potyondy 2012; formulation note section 4) and the linear model
// used for grain contacts that are not flat-jointed (formed after genesis) and for walls.
struct FlatJointOptions {
  double E_star = 11.4e9;                     // effective modulus E* [Pa]
  double stiffness_ratio = 2.5;               // k* = kn/ks
  double tensile_strength = 7.1e6;            // t [Pa]
  double cohesion = 28.2e6;                   // c [Pa]
  double friction_angle = 0.436332312998582;  // phi_b [rad] (25 deg)
  double friction = 0.77;                     // residual friction coefficient mu
  int element_count = 3;                      // N_r
  double radius_multiplier = 1.0;             // lambda
  double wall_E_star = 0.0;                   // platen modulus [Pa]; 0 means "same as E_star"

  std::string validate() const;
};

// Time integration, parallelism and what is recorded.
struct RunControl {
  double local_damping = 0.7;    // Cundall local damping alpha
  double timestep_safety = 0.8;  // dt = safety * min_b sqrt(m_b / k_b)
  // Density (inertial-mass) scaling for quasi-static runs: when > 1, the timestep is this many
  // times the stable one and inertial masses are raised where needed to keep it stable.
  double density_scaling = 1.0;
  int threads = 1;
  bool record_cracks = false;  // keep every crack event (position, orientation, step)
  bool progress = false;       // print a progress line to stderr
  std::string validate() const;
};

enum class LabTestKind { kUniaxialCompression, kDirectTension };

struct LoadingOptions {
  LabTestKind kind = LabTestKind::kUniaxialCompression;
  double platen_velocity = 0.02;  // V [m/s] each platen/grip; ignored when strain_rate > 0
  double strain_rate = 0.0;       // [1/s] total; each platen/grip moves at strain_rate*l/2
  double stop_fraction = 0.8;     // stop when stress falls below this fraction of the peak
  double max_strain = 0.05;       // stop at this axial strain whatever happens
  double grip_fraction = 0.1;     // direct tension: grips are the particles within this*l of an end
  double sample_strain = 2.0e-5;  // record a curve point every this much axial strain
  // E and nu: least-squares tangent over the pre-peak points with stress in these fractions of
  // the peak (ISRM-style tangent around 50 %).
  double modulus_low = 0.4;
  double modulus_high = 0.6;
  std::string validate() const;
};

}  // namespace rockcal::solver
