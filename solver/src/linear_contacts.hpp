// The unbonded linear contacts, four at a time: the loop of World::linear_forces with the scalar
// code's operations in its order (no fused multiply-add), so every bit is the same. They are few
// in a loaded specimen (466 pairs against 10 448 flat joints in Avro granite at w/d 45) but every
// contact of the packing during genesis, where this loop took three quarters of the steps' time.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rockcal::solver {

struct LinearContactsView {
  const double *x, *y, *vx, *vy, *spin, *radius;  // particles
  const std::int32_t *first, *second;             // the pair of each contact
  double* shear_force;                            // history, per contact
  const double* normal_stiffness;                 // Kn per contact
  // Per contact, its two CSR entries (fx, fy, moment each) in `entries`, as for the flat joints.
  double* entries;
  const std::int32_t *first_entry, *second_entry;
  double timestep, inverse_stiffness_ratio, friction;
};

// Advances contacts [begin, end) in blocks of four and returns where the blocks stopped: the
// caller's scalar law takes [returned, end). Requires intact_joint_kernel_available().
std::size_t advance_linear_contacts(const LinearContactsView& v, std::size_t begin,
                                    std::size_t end);

}  // namespace rockcal::solver
