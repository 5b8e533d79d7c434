// The common case of the flat-joint loop, four joints at a time: every element bonded and staying
// elastic this step (before crack initiation, every joint of a specimen). Kinematics and law in
// one straight pass, with the scalar code's operations in the scalar code's order, so every bit
// is the same as `advance_interface` gives (no fused multiply-add: -ffp-contract=off, and the
// AVX2 target does not enable FMA). A joint that is not intact, or that would break this step, is
// left untouched and handed back to the scalar law.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace rockcal::solver {

struct IntactJointsView {
  // Particles (hot state, indexed by particle).
  const double *x, *y, *vx, *vy, *spin, *radius;
  // Joints.
  const std::int32_t *first, *second;
  const double *half_length, *kn, *ks, *tensile, *cohesion;
  double *gap, *rotation, *tau;  // tau: element_count entries per joint
  const std::uint8_t* intact;
  double* slots;  // 4 per joint: force on the second particle (x, y), moment on each
  double timestep;
  double tan_friction_angle;
  int element_count;
};

// Whether this processor runs the four-wide kernel (AVX2); decided once. Tests can turn the
// kernel off to compare it with the scalar law bit for bit.
bool intact_joint_kernel_available();
void set_intact_joint_kernel_enabled(bool enabled);
bool intact_joint_kernel_enabled();

// Advances the joints of [begin, end) it can take and appends every other joint of the range to
// `rest`, in ascending order. Requires intact_joint_kernel_available().
void advance_intact_joints(const IntactJointsView& v, std::size_t begin, std::size_t end,
                           std::vector<std::int32_t>& rest);

}  // namespace rockcal::solver
