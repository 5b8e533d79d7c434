// Plain option structs for a numerical specimen and the lab tests run on it. All values SI
// (m, Pa, s, kg, rad) unless a name says otherwise; the TOML reader in cli/ converts thesis units
// (mm, MPa, GPa, deg) at the boundary. Each struct has one validator returning an error message
// (empty when valid), in the manner of ceres::Solver::Options::IsValid.
#pragma once

#include <cstdint>
#include <string>

#include "rockcal/solver/lab_tests.hpp"

namespace rockcal::solver {

// Tuning constants of the genesis procedure (how hard it works, not what it builds). Each
// default is justified where it is declared; none changes the material, only how closely and how
// fast genesis reaches the state SpecimenOptions asks for.
struct GenesisOptions {
  // The random cloud is placed at this fraction of the final radii, so grains start almost
  // without overlap and no start-up explosion throws grains through the vessel.
  double cloud_radius_fraction = 0.5;
  // Radius growth to full size in this many stages, velocities zeroed after each ("calm"
  // cycling, fistPkg packing step 2); 30 stages keep each stage's overlap below ~2 % of a radius.
  int expansion_stages = 30;
  // Steps per expansion stage: about two wave transits across a grain cluster, enough for the
  // new overlaps to push grains apart before the next growth.
  int stage_steps = 60;
  // Frictionless rearrangement ends at this mechanical ratio (fistPkg pk_ARatLimit 8e-3) or
  // after rearrangement_step_limit steps.
  double rearrangement_ratio = 1e-2;
  long rearrangement_step_limit = 8000;
  // Packing is accepted when the wall pressure is within pressure_tolerance of P_m (fistPkg
  // pk_PTol = 1e-2) and the mechanical ratio is below packing_ratio.
  double pressure_tolerance = 0.02;
  double packing_ratio = 1e-2;
  // Grain-scaling servo (fistPkg procedure 1): at most this many radius updates, each followed
  // by up to servo_steps of cycling; a single update never changes radii by more than
  // servo_max_scale_step (a larger jump overshoots P_m because the affine estimate of the
  // pressure change ignores non-affine relaxation).
  int servo_iteration_limit = 60;
  long servo_steps = 1500;
  double servo_max_scale_step = 2.5e-3;
  // Genesis cycles with its own local damping (PFC's default, 0.7), whatever the lab test uses:
  // packing is a quasi-static procedure, and an undamped packing never settles.
  double local_damping = 0.7;
  std::string validate() const;
};

// Geometry and microstructure of the bonded-particle specimen (thesis Table 3.3) and the
// material-genesis parameters of PFC's material-modelling support (fistPkg; formulation note 6.1).
struct SpecimenOptions {
  double width = 0.054;   // w [m]; a disc's diameter
  double height = 0.108;  // l [m]; not used by a disc
  // Set from the lab test the specimen is for (LabTestInfo::shape), never read from a scene.
  SpecimenShape shape = SpecimenShape::kRectangle;
  double width_over_d = 45.0;  // w/d, d = median particle diameter
  double radius_ratio = 1.66;  // rmax/rmin, radii uniform in [rmin, rmax]
  // 2D porosity of the grain cloud (void area / vessel area, overlaps ignored): it fixes the
  // number of grains. The porosity after packing to P_m is reported, not forced.
  double porosity = 0.16;
  double density = 2650.0;  // grain density [kg/m3], unit depth
  // Packing: frictionless linear grain contacts of modulus packing_modulus (the vessel walls
  // too) are squeezed by uniform grain scaling to the material pressure P_m (fistPkg examples:
  // 30 MPa with 1.5 GPa). The overlaps this locks in decide the contact network.
  double material_pressure = 30e6;  // P_m [Pa]
  double packing_modulus = 1.5e9;   // E* of the packing contacts [Pa]
  // Flat joints are installed stress-free at every grain pair whose surface gap is <= g_i:
  // g_i = installation_gap [m] when it is > 0, else installation_gap_ratio * rmin. Default: the
  // thesis' Table 3.3 g0 = 1e-4 in the unit its Table 3.1 gives (m), i.e. 0.1 mm, 0.22 rmin at
  // w/d 45 (the Table 4.4 reading g/rmin = 0.04 was measured to miss PFC2D's UCS by 28 %).
  double installation_gap_ratio = 0.0;
  double installation_gap = 1e-4;
  std::uint64_t seed = 1;
  GenesisOptions genesis;

  // The vessel's area [m2] (unit depth): w l, or pi w^2 / 4 for a disc.
  double vessel_area() const;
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

// One straight joint of a jointed specimen and its smooth-joint properties (Mas Ivars et al.
// 2008; formulation note section 5). Every grain pair whose centre line crosses the segment is a
// smooth-joint contact instead of a flat joint or a linear contact, including pairs that come
// within reach later as the joint slides. Defaults: the thesis' Hawkesbury joint (Table 4.6).
struct SmoothJointOptions {
  double angle = 0.0;  // beta [rad]: the joint's angle from the horizontal, anticlockwise, [0, pi)
  // The segment's centre relative to the specimen's centre [m], and its length [m]; length 0 is a
  // persistent joint, a line across the whole specimen.
  double x = 0.0, y = 0.0, length = 0.0;
  double normal_stiffness = 800e9;  // kn [Pa/m], per unit area
  double shear_stiffness = 200e9;   // ks [Pa/m], per unit area
  // phi_j [rad]: the friction angle of the bonded shear strength c - sigma tan(phi_j) (sigma
  // tension positive) and of sliding, mu = tan(phi_j).
  double friction_angle = 0.5585053606381855;  // 32 deg
  double dilation_angle = 0.0;                 // psi [rad]
  double cohesion = 2.2e6;                     // c_j [Pa] of a bonded joint
  double tensile_strength = 1.0e6;             // sigma_c [Pa] of a bonded joint
  bool bonded = true;                          // false: a clean joint, frictional from the start
  // lambda: the contact's area is 2 lambda min(R1, R2) per unit depth (PFC2D's smooth joint).
  double radius_multiplier = 1.0;
  // true: the contacts' areas scaled, one factor per joint, so that those installed on it sum to
  // its length inside the specimen, and kn, ks, c_j and sigma_c are per unit area of the joint.
  // PFC2D's 2 lambda min(R1, R2) of the pairs that cross a joint sum to 1.75-1.82 times its
  // length (measured at w/d 30-60, docs/joints.md), so with them (false, the default, as PFC2D)
  // c_j and the joint's stiffness count that many times over in the joint's envelope.
  bool areas_tile_joint = false;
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

struct LoadingOptions {
  LabTestKind kind = LabTestKind::kUniaxialCompression;
  double platen_velocity = 0.02;  // V [m/s] each UCS platen; ignored when strain_rate > 0
  // V [m/s] each direct-tension grip; ignored when strain_rate > 0. Slower than the platens: a
  // tension peak comes at a strain ~10x smaller, so at 0.02 m/s a weak rock (coal) fails after
  // ~4 wave transits and fails the quasi-static check; 0.005 m/s keeps >= 10
  // (docs/quasi_static.md).
  double grip_velocity = 0.005;
  // V [m/s] of each Brazilian platen; ignored when strain_rate > 0. A disc peaks at a strain like
  // direct tension's, and at 0.02 m/s coal's disc fails the quasi-static check (R 0.12 > 0.1).
  double brazilian_velocity = 0.005;
  // 2 alpha [rad]: each Brazilian platen touches, at zero force, every rim grain within alpha of
  // the loaded diameter, as ISRM's curved jaws do over ~10 deg at failure (a flattened disc, Wang
  // et al. 2004). A flat platen on the outermost grain alone lets a frictionless disc roll under
  // an off-axis couple and crushes the rim first (docs/brazilian.md). 0: the outermost grain only.
  double brazilian_arc = 10.0 * 3.14159265358979323846 / 180.0;
  // sigma_3 [Pa] the biaxial test's side walls hold (servo-controlled, biaxial_test.cpp).
  double confining_stress = 0.0;
  double strain_rate = 0.0;    // [1/s] total; each platen/grip moves at strain_rate*l/2
  double stop_fraction = 0.8;  // stop when stress falls below this fraction of the peak
  double max_strain = 0.05;    // stop at this axial strain whatever happens
  double grip_fraction = 0.1;  // direct tension: grips are the particles within this*l of an end
  // Record a curve point every this much axial strain; fine enough for >= 20 points in the
  // elastic window of a weak-bonded rock (coal: crack initiation at 14 % of the peak).
  double sample_strain = 5.0e-6;
  // E and nu (the calibration values) in the elastic regime: pre-peak points with stress from
  // elastic_low x peak (past the start-up of loading) up to crack initiation (broken elements
  // above crack_initiation_fraction of all elements), and at most elastic_high x peak.
  double elastic_low = 0.05;
  double elastic_high = 0.5;
  double crack_initiation_fraction = 0.002;
  int elastic_min_points = 5;  // fewer points in the window: E and nu are not measured
  // ISRM-style tangent over [isrm_low, isrm_high] x peak, reported as extra outputs.
  double isrm_low = 0.4;
  double isrm_high = 0.6;
  // Quasi-static check: a P wave crosses the specimen in transit_ratio x the time to the peak
  // (lab_test.hpp). Above quasi_static_ratio the inertia of the specimen is part of its peak and
  // the run is reported "dynamic"; above 1 the peak came before the load had crossed the
  // specimen once, and is not a peak of the material ("peak_in_transient").
  // 0 picks the measured default of the test (LabTestInfo::quasi_static_ratio: 0.02 for UCS,
  // 0.1 for direct tension).
  double quasi_static_ratio = 0.0;
  double quasi_static_limit() const {
    return quasi_static_ratio > 0.0 ? quasi_static_ratio : lab_test(kind).quasi_static_ratio;
  }
  std::string validate() const;
};

}  // namespace rockcal::solver
