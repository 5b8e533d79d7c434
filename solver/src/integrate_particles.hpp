// Central-difference integration with local damping, four particles at a time (AVX2), with the
// scalar code's operations in its order: the same bits as World::gather_and_integrate's scalar
// loop, which it replaces where intact_joint_kernel_enabled().
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace rockcal::solver {

struct ParticleStepView {
  double *x, *y, *vx, *vy, *spin, *rotation;
  const double *fx, *fy, *moment, *inv_mass, *inv_inertia, *x_at_build, *y_at_build;
  const std::uint8_t* fixed;
  double timestep, local_damping;
};

// Squared displacement of particle i since the last rebuild.
inline double displacement_sq(const ParticleStepView& v, std::size_t i) {
  const double ddx = v.x[i] - v.x_at_build[i], ddy = v.y[i] - v.y_at_build[i];
  return ddx * ddx + ddy * ddy;
}

// One particle's step, the scalar reference (the loop of a processor without AVX2, and the
// particles that fill no block of four); returns its displacement_sq.
inline double integrate_particle(const ParticleStepView& v, std::size_t i) {
  const double dt = v.timestep, alpha = v.local_damping;
  if (!v.fixed[i]) {
    // Local damping (Cundall 1987): F_d = -alpha |F| sign(v), per degree of freedom.
    const double fx = v.fx[i], fy = v.fy[i], m = v.moment[i];
    const double vx = v.vx[i], vy = v.vy[i], w = v.spin[i];
    const double dfx = fx - alpha * std::fabs(fx) * ((vx > 0) - (vx < 0));
    const double dfy = fy - alpha * std::fabs(fy) * ((vy > 0) - (vy < 0));
    const double dm = m - alpha * std::fabs(m) * ((w > 0) - (w < 0));
    v.vx[i] = vx + dfx * v.inv_mass[i] * dt;
    v.vy[i] = vy + dfy * v.inv_mass[i] * dt;
    v.spin[i] = w + dm * v.inv_inertia[i] * dt;
  }
  v.x[i] += v.vx[i] * dt;
  v.y[i] += v.vy[i] * dt;
  v.rotation[i] += v.spin[i] * dt;
  return displacement_sq(v, i);
}

// Integrates particles [begin, end) and returns the largest squared displacement since the last
// rebuild among them (0 for an empty range), as the scalar loop's running maximum gives it.
double integrate_particles(const ParticleStepView& v, std::size_t begin, std::size_t end);

}  // namespace rockcal::solver
