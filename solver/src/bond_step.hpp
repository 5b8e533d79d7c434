// The world's step as a bonded contact law sees it (bond_sets.hpp): the particles, the force
// slots each contact writes its action into, and the per-thread scratch its breaks go to. Every
// law writes only its own slots, so results do not depend on the thread count.
#pragma once

#include <omp.h>

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "rockcal/solver/lab_test.hpp"
#include "team_shares.hpp"

namespace rockcal::solver {

// Hot particle state in flat arrays, indexed by particle_index.
struct Particles {
  std::vector<double> x, y, vx, vy, spin, rotation;  // spin = omega [rad/s]
  std::vector<double> fx, fy, moment;                // unbalanced loads of the current step
  std::vector<double> radius, mass, inertia;         // gravitational (true) mass
  std::vector<double> inv_mass, inv_inertia;         // inertial (possibly density-scaled)
  std::vector<std::uint8_t> fixed;                   // velocity-controlled (grips, tests)
  std::vector<double> x_at_build, y_at_build;
  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  void add(double px, double py, double r, double density);
  void set_radius(std::size_t i, double r, double density);
};

// What each contact does to each of its particles, written by the contact straight into the
// particle's CSR entry: the force on the first particle is the negative of the force on the
// second. The gather then sums each particle's entries in CSR order (slot order), the same order
// whatever the thread count, reading them one after the other instead of through an index.
struct Contribution {
  double fx, fy, moment;
};

// Per-thread results of the parallel passes, merged serially in thread order.
struct alignas(64) ThreadScratch {
  long tensile_breaks = 0, shear_breaks = 0;
  double max_disp_sq = 0.0;
  std::vector<CrackEvent> cracks;
  std::vector<std::int32_t> rest;    // joints the intact kernel handed back
  std::vector<std::int32_t> scalar;  // of those, the ones left to the scalar law
};

// Moment about a particle centre of a force (fx, fy) applied at lever arm (ax, ay) from it:
// the z component of a x F.
inline double moment_of(double ax, double ay, double fx, double fy) { return ax * fy - ay * fx; }

// The frame of a bonded contact between particles i and j and what it moved in one step (note
// 1.2): n from i to j, t = z x n, the contact point in the middle of the gap between the two
// surfaces, lever arms x_c - x_i and x_c - x_j, and the relative increments of the contact
// point (normal, shear) and of the rotation over dt. Every bond law (flat joints, and the smooth
// joint to come) reads its contact through it; the four-wide kernels repeat its arithmetic lane
// by lane, bit for bit. The linear law of unbonded contacts keeps its own, pinned by its
// four-wide kernel (linear_contacts.hpp): the same rule, rounded in another order.
struct ContactKinematics {
  double nx, ny, a1x, a1y, a2x, a2y, dUn, dUs, dtheta;
};
inline ContactKinematics contact_kinematics(const Particles& p, std::int32_t i, std::int32_t j,
                                            double dt) {
  const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
  const double dist = std::sqrt(dx * dx + dy * dy);
  const double inv_dist = 1.0 / dist;
  const double nx = dx * inv_dist, ny = dy * inv_dist;  // n from piece 1 to piece 2
  const double tx = -ny, ty = nx;                       // t = z x n
  const double gc = dist - p.radius[i] - p.radius[j];
  const double arm = p.radius[i] + 0.5 * gc;
  const double cx = p.x[i] + arm * nx, cy = p.y[i] + arm * ny;
  const double a1x = cx - p.x[i], a1y = cy - p.y[i], a2x = cx - p.x[j], a2y = cy - p.y[j];
  // Contact-point velocities v + omega z x (x_c - x_b).
  const double v1x = p.vx[i] - p.spin[i] * a1y;
  const double v1y = p.vy[i] + p.spin[i] * a1x;
  const double v2x = p.vx[j] - p.spin[j] * a2y;
  const double v2y = p.vy[j] + p.spin[j] * a2x;
  const double dux = (v2x - v1x) * dt, duy = (v2y - v1y) * dt;
  return {nx,
          ny,
          a1x,
          a1y,
          a2x,
          a2y,
          dux * nx + duy * ny,
          dux * tx + duy * ty,
          (p.spin[j] - p.spin[i]) * dt};
}

// One step of one bond set, called by every thread of the step's parallel region.
struct BondStep {
  const Particles& particles;
  double timestep;
  long step_count;
  Contribution* contributions;
  // Per slot of this set (its first slot at 0): its two CSR entries.
  const std::int32_t* first_entry;
  const std::int32_t* second_entry;
  ThreadScratch* scratch;  // one per thread of the team
  TeamSplit* split;        // the four-wide passes' shares (team_shares.hpp)
  bool record_cracks;
  bool vector_kernel;  // the four-wide kernels (intact_joints.hpp), taken at the step's start
  void set_slot(std::size_t s, double fx, double fy, double moment_first,
                double moment_second) const {
    contributions[first_entry[s]] = {-fx, -fy, moment_first};
    contributions[second_entry[s]] = {fx, fy, moment_second};
  }
};

}  // namespace rockcal::solver
