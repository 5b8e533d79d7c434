// The simulated world: particles, bond sets (flat joints: flat_joint_set.hpp; smooth joints:
// smooth_joint_set.hpp), linear contacts,
// walls, and one explicit step.
//
// Flow of a step: (rebuild the neighbour list when a particle moved more than half the skin) ->
// contact laws, each contact writing only its own force slot (parallel) -> per-particle gather of
// slots in a fixed CSR order (parallel) -> walls (serial) -> central-difference integration with
// local damping (parallel). Slots + fixed-order gather make results independent of the thread
// count. Bond breaks are collected per thread and sorted by (step, bond, element) before logging.
// run(n) with several threads runs the n steps in one parallel region (run_in_team), with the
// serial part of each step inside it.
#pragma once

#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include "bond_step.hpp"
#include "flat_joint_set.hpp"
#include "rockcal/solver/lab_test.hpp"
#include "rockcal/solver/options.hpp"
#include "smooth_joint_set.hpp"

namespace rockcal::solver {

// Linear model (deformability method, note section 2) for unbonded grain contacts. Contacts come
// from the neighbour list; the shear force is history keyed by the particle pair.
struct LinearContactModel {
  double E_star = 1e9, stiffness_ratio = 2.0, friction = 0.0;
};
struct LinearContacts {
  std::vector<std::int32_t> first, second;
  std::vector<double> shear_force;
  std::vector<double> normal_stiffness;  // Kn per pair, from the radii at the rebuild
  std::size_t size() const { return first.size(); }
};

// An axis-aligned frictionless rigid wall (platen, vessel side). normal_sign = +1: particles on
// the positive side of the wall.
struct Wall {
  int axis = 1;  // 0: x = position, 1: y = position
  double position = 0.0;
  double normal_sign = 1.0;
  double velocity = 0.0;  // along the axis
  double E_star = 1e9;    // Kn = 2 E* (A = 2R, L = R)
  double force = 0.0;     // total normal force pushed onto the wall by particles this step (>= 0)
  double moved_since_build = 0.0;
  std::vector<std::int32_t> near;  // particles within reach since the last rebuild
  // Per particle: the overlap at which its contact with this wall carries no force. A platen put
  // where the vessel wall was starts touching every boundary grain without force, as fistPkg
  // does by removing grain-wall overlaps after bonding; a negative one is a gap at which a grain
  // short of the wall already touches it (a Brazilian platen's loading arc). Empty: no offsets.
  std::vector<double> seat;
};
inline Wall make_wall(int axis, double position, double normal_sign, double velocity,
                      double E_star) {
  Wall w;
  w.axis = axis;
  w.position = position;
  w.normal_sign = normal_sign;
  w.velocity = velocity;
  w.E_star = E_star;
  return w;
}

// The inside of a fixed frictionless circle (centre, radius): the vessel genesis packs a disc
// specimen in (Brazilian test). Particles are inside; the wall pushes each one it overlaps
// towards the centre.
struct RingWall {
  double cx = 0.0, cy = 0.0, radius = 0.0;
  double E_star = 1e9;  // Kn = 2 E* (A = 2R, L = R), as a plane wall
  double force = 0.0;   // total normal force pushed onto the wall this step (>= 0)
  std::vector<std::int32_t> near;
};

class World {
 public:
  Particles particles;
  // The bonded contact laws (bond_sets(); a law is one header with its set and one entry there).
  FlatJointSet joints;
  SmoothJointSet smooth_joints;  // a jointed specimen's joint contacts; empty when intact
  LinearContacts contacts;
  LinearContactModel linear;
  std::vector<Wall> walls;
  std::vector<RingWall> rings;
  RunControl control;
  double timestep = 0.0;
  double fixed_timestep = 0.0;  // > 0: use this instead of the stiffness-based one (tests)
  long step_count = 0;
  double time = 0.0;  // simulated time [s]
  long tensile_breaks = 0, shear_breaks = 0;
  std::vector<CrackEvent> cracks;
  double skin = 0.0;  // neighbour-list skin [m]; set from the radii when 0

  // Runs n steps; returns false and fills failure when the run went unstable.
  bool run(long n);
  void step();
  void rebuild();                    // neighbour list, CSR, wall near-lists, timestep
  double compute_stable_timestep();  // and applies density scaling
  // Mechanical ratio: mean unbalanced force over mean contact force (note 9.5).
  double mechanical_ratio() const;
  double mean_contacts_per_particle() const;
  // Checks for NaN, blow-up and escape; fills failure_status/message when bad.
  bool healthy();
  RunStatus failure_status = RunStatus::kCompleted;
  std::string failure_message;
  // Domain the particles must stay in (escape check).
  double bound_xmin = -1e9, bound_xmax = 1e9, bound_ymin = -1e9, bound_ymax = 1e9;
  double speed_limit = 1e9;

  // Contact forces, gather and walls for the current configuration (a step without integration).
  void compute_loads();
  // Force of contact `slot` (bond sets first, then linear pairs) on its second particle.
  double slot_fx(std::size_t slot) const { return contributions_[second_entry_[slot]].fx; }
  double slot_fy(std::size_t slot) const { return contributions_[second_entry_[slot]].fy; }
  // Normal force (tension +) of bond k in its current state, and its moment on piece 2.
  double bond_normal_force(std::size_t k) const;
  double bond_moment(std::size_t k) const;

 private:
  // Every bond set, in slot order (each set's slots follow the previous set's; the linear pairs
  // come last). The step, the neighbour list, the timestep and the CSR go through this list and
  // no law's name: a new law adds its member above and its entry here.
  auto bond_sets() { return std::tie(joints, smooth_joints); }
  auto bond_sets() const { return std::tie(joints, smooth_joints); }
  void linear_forces();
  void wall_forces();
  void finish_contacts();
  void finish_step(bool integrated);
  void clear_wall_loads();  // zeroes wall_fx_/wall_fy_ on the near-lists
  void advance_clock();     // time and the walls' positions, one step on
  double team_max_disp_sq(int team) const;
  void take_max_disp_sq();  // max_disp_sq_ from the threads' scratch, which it zeroes
  void start_team(int threads);
  bool run_in_team(long n);  // run(n) with a team of control.threads > 1
  bool prepare();            // rebuild if needed; false on blow-up
  template <bool kIntegrate>
  void gather_and_integrate();
  template <bool kIntegrate>
  void step_body(long step_no);
  template <bool kIntegrate>
  void run_step_body();

  std::vector<ThreadScratch> scratch_{1};
  TeamSplit split_;                  // the four-wide passes' shares of the team
  TeamBarrier team_barrier_;         // where the team meets twice a step
  double largest_wall_move() const;  // since the build
  bool needs_rebuild(double max_disp_sq, double wall_move) const;

  // What each contact (bond sets first, then linear pairs) does to each of its particles
  // (Contribution, bond_step.hpp).
  std::vector<Contribution> contributions_;               // CSR order
  std::vector<std::int32_t> first_entry_, second_entry_;  // per slot: its two CSR entries
  void set_slot(std::size_t s, double fx, double fy, double moment_first, double moment_second) {
    contributions_[first_entry_[s]] = {-fx, -fy, moment_first};
    contributions_[second_entry_[s]] = {fx, fy, moment_second};
  }
  std::vector<double> wall_fx_, wall_fy_;      // wall loads on particles, zero outside near-lists
  std::vector<std::int32_t> incident_offset_;  // CSR: each particle's first entry
  double max_disp_sq_ = 0.0;
  double max_radius_ = 0.0;
  bool built_ = false;
  bool vector_kernel_ = false;  // intact_joints.hpp: taken at each step's start
  std::size_t bond_slots_ = 0;  // slots of every bond set, before the linear pairs
};

}  // namespace rockcal::solver
