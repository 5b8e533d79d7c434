// Central-difference integration with local damping, four particles at a time (AVX2), with the
// scalar code's operations in its order: the same bits as World::gather_and_integrate's scalar
// loop, which it replaces where intact_joint_kernel_enabled().
#pragma once

#include <cstddef>
#include <cstdint>

namespace rockcal::solver {

struct ParticleStepView {
  double *x, *y, *vx, *vy, *spin, *rotation;
  const double *fx, *fy, *moment, *inv_mass, *inv_inertia, *x_at_build, *y_at_build;
  const std::uint8_t* fixed;
  double timestep, local_damping;
};

// Integrates particles [begin, end) and returns the largest squared displacement since the last
// rebuild among them (0 for an empty range), as the scalar loop's running maximum gives it.
double integrate_particles(const ParticleStepView& v, std::size_t begin, std::size_t end);

}  // namespace rockcal::solver
