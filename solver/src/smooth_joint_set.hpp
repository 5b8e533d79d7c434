// Smooth joints (Mas Ivars et al. 2008; formulation note section 5): the contacts of a jointed
// specimen whose centre line crosses one of its joint segments, with the law of smooth_joint.hpp
// in the joint's frame. A bond set (docs/contact_laws.md): an intact specimen has no segments and
// an empty set, and pays one empty loop per step for it.
#pragma once

#include <cstdint>
#include <vector>

#include "bond_step.hpp"
#include "rockcal/solver/options.hpp"
#include "rockcal/solver/specimen.hpp"
#include "smooth_joint.hpp"

namespace rockcal::solver {

// A joint segment in the world's coordinates: end points and unit normal (n = (-sin beta,
// cos beta) for a joint at beta from the horizontal), its options, and the tangents its law reads.
struct JointSegment {
  double ax, ay, bx, by, nx, ny;
  SmoothJointOptions options;
  double tan_friction, tan_dilation;
  // The factor on each contact's 2 lambda min(R1, R2) (SmoothJointOptions::areas_tile_joint):
  // set by tile_areas(), 1 until then and for a joint that keeps PFC2D's areas.
  double area_scale = 1.0;
};

struct SmoothJointSet {
  std::vector<JointSegment> segments;
  std::vector<std::int32_t> first, second;  // particle indices, first < second
  std::vector<std::int32_t> joint;          // the segment each contact belongs to
  std::vector<double> nx, ny;               // the joint's normal, pointing into piece 2
  std::vector<double> normal_stiffness, shear_stiffness, area;  // Kn = kn A, Ks = ks A, A
  std::vector<double> gap;          // normal displacement across the joint since installation
  std::vector<double> shear;        // F_s along t_j = z x n_j, on piece 2
  std::vector<double> slip;         // accumulated plastic slip [m]
  std::vector<std::uint8_t> state;  // SmoothJointState
  std::size_t size() const { return first.size(); }

  // Adds joint `o` on the segment `line` (joint_line(), specimen.hpp).
  void add_segment(const SmoothJointOptions& o, const JointLine& line);
  // The first segment the line between two grain centres crosses (lower index wins where
  // several do, as PFC's dominance), or -1.
  int crossing(double xi, double yi, double xj, double yj) const;
  // Scales the areas (and Kn, Ks) of the contacts installed on each joint that asks for it so
  // that they sum to `length[s]`, the joint's length inside the specimen; contacts that come in
  // later take the same factor. A joint that holds no contact keeps the factor 1.
  void tile_areas(const std::vector<double>& length);
  // A contact of segment `segment` between particles i and j, at joint gap `initial_gap`.
  void add(std::int32_t i, std::int32_t j, const Particles& p, int segment, bool bonded,
           double initial_gap = 0.0);

  // --- The bond-set interface (docs/contact_laws.md) ----------------------------------------
  // Every contact of the set holds its pair; an unbonded one leaves the set at the rebuild that
  // no longer finds its pair in the neighbour list (large-strain mode).
  bool holds(std::size_t) const { return true; }
  // At each neighbour-list rebuild, before the linear contacts are chosen (sorted pairs): drops
  // unbonded contacts whose grains moved apart, and takes every listed pair that crosses a joint
  // and has no contact yet (grains brought together by sliding), at the joint gap their surface
  // gap projects onto the joint normal.
  void claim(const Particles& p, const std::vector<std::int32_t>& pair_first,
             const std::vector<std::int32_t>& pair_second);
  void rebuilt() {}
  // Translational Kn + Ks and rotational max(Kn, Ks) r^2 of each contact (note 5.5: the joint's
  // frame is not the contact's, so the stiffer of the two acts in every direction).
  void add_stiffness(const Particles& p, std::vector<double>& k_tran,
                     std::vector<double>& k_rot) const;
  void advance(const BondStep& step);
  double normal_force(std::size_t k) const;  // tension positive, in the current state

 private:
  SmoothJointProperties properties(std::size_t k) const;
};

}  // namespace rockcal::solver
