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
  bool uniform_strength;         // every joint has tensile[0] and cohesion[0]
  double *gap, *rotation, *tau;  // tau: element_count entries per joint
  const std::uint8_t* intact;
  // For the damaged-joint kernel (damaged_joints.hpp): element states (element_count per
  // joint, ElementState) and the removed flags.
  const std::uint8_t *state, *removed;
  // Per joint, its two CSR entries (fx, fy, moment: 3 doubles each) in `entries`: the first
  // particle's gets (-fx, -fy, its moment), the second's (fx, fy, its moment).
  double* entries;
  const std::int32_t *first_entry, *second_entry;
  // 9 per joint (World::JointKinematics): written for each joint handed back to the scalar law.
  double* kinematics;
  double timestep;
  double tan_friction_angle;
  double friction;  // mu of broken elements
  int element_count;
};

// Whether this processor runs the four-wide kernel (AVX2); decided once. Tests can turn the
// kernel off to compare it with the scalar law bit for bit.
bool intact_joint_kernel_available();
void set_intact_joint_kernel_enabled(bool enabled);
bool intact_joint_kernel_enabled();

// Advances the joints of [begin, end) it can take and appends every other joint of the range to
// `rest`, in ascending order, with its kinematics in `kinematics`, except for the last few joints
// that fill no block of four: returns where they start (their kinematics are not computed).
// Requires intact_joint_kernel_available().
std::size_t advance_intact_joints(const IntactJointsView& v, std::size_t begin, std::size_t end,
                                  std::vector<std::int32_t>& rest);

}  // namespace rockcal::solver
