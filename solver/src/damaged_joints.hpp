// The flat joints the intact kernel hands back, four at a time: joints with a broken element
// whose elements all stay as they are this step. In a strong rock's UCS test these are most of
// the scalar law's work (Avro granite: elements break from 20 % of the peak on, and a quarter of
// them are broken at the peak), and their element loop branches per element on its state.
// Here both branches of advance_interface's element loop (bonded: the whole element loaded;
// broken: the closed part and the Coulomb cap) are evaluated for every lane and blended per
// element, in the scalar code's operation order, so every bit is the same as the scalar law's.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "intact_joints.hpp"

namespace rockcal::solver {

// Advances the joints listed in joints[0, count) whose kinematics are in v.kinematics (as the
// intact kernel hands them back) and appends to `scalar` every listed joint it leaves untouched:
// intact or removed ones, one whose bonded element breaks this step, one whose gap exceeds its
// length 2R (it may be deleted), and the last count % 4. Requires intact_joint_kernel_available().
void advance_damaged_joints(const IntactJointsView& v, const std::int32_t* joints,
                            std::size_t count, std::vector<std::int32_t>& scalar);

}  // namespace rockcal::solver
