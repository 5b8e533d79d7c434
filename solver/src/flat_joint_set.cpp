// The flat-joint bond set (flat_joint_set.hpp): joints added at genesis, their kinematics and law
// each step (four at a time where every element is bonded and stays elastic, intact_joints.hpp;
// damaged joints whose elements keep their state, damaged_joints.hpp; the scalar law of
// flat_joint.hpp for the rest), their stiffness for the timestep, and their forces for output.
#include "flat_joint_set.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "damaged_joints.hpp"
#include "intact_joints.hpp"

namespace rockcal::solver {

void FlatJointSet::add(std::int32_t i, std::int32_t j, double r_i, double r_j,
                       const FlatJointOptions& o, double initial_gap, bool bonded) {
  if (i > j) std::swap(i, j), std::swap(r_i, r_j);
  // Element count and friction are set-wide (the element arrays are strided by element_count):
  // the first joint sets them, and a later joint may not silently change them for all others.
  if (first.empty()) {
    element_count = o.element_count;
    tan_friction_angle = std::tan(o.friction_angle);
    friction = o.friction;
  } else if (o.element_count != element_count || std::tan(o.friction_angle) != tan_friction_angle ||
             o.friction != friction) {
    throw std::invalid_argument(
        "FlatJointSet::add: element_count, friction_angle and friction are shared by every joint "
        "of a set");
  }
  first.push_back(i);
  second.push_back(j);
  half_length.push_back(o.radius_multiplier * std::min(r_i, r_j));
  const double k_normal = o.E_star / (r_i + r_j);  // deformability: kn = E*/L, L = R1 + R2
  kn.push_back(k_normal);
  ks.push_back(k_normal / o.stiffness_ratio);
  tensile.push_back(o.tensile_strength);
  cohesion.push_back(o.cohesion);
  uniform_strength =
      uniform_strength && tensile.back() == tensile.front() && cohesion.back() == cohesion.front();
  gap.push_back(initial_gap);
  rotation.push_back(0.0);
  for (int e = 0; e < element_count; ++e) {
    tau.push_back(0.0);
    state.push_back(bonded ? kBonded : kNeverBonded);
  }
  removed.push_back(0);
  intact.push_back(bonded ? 1 : 0);
}

FlatJointSet::Kinematics FlatJointSet::kinematics_of(std::size_t k, const Particles& p,
                                                     double dt) const {
  static_assert(sizeof(Kinematics) == 9 * sizeof(double),
                "the intact-joint kernel writes kinematics as 9 doubles per joint");
  return contact_kinematics(p, first[k], second[k], dt);
}

template <bool kLog>
void FlatJointSet::advance_joint(std::size_t k, const Kinematics& q, const BondStep& step, long& nt,
                                 long& ns, std::vector<CrackEvent>& log) {
  const int ne = element_count;
  if (removed[k]) {
    step.set_slot(k, 0.0, 0.0, 0.0, 0.0);
    return;
  }
  const double nx = q.nx, ny = q.ny, tx = -ny, ty = nx;
  // Built from loop-invariant locals: the uint8 state stores may alias any member.
  const InterfaceProperties props{half_length[k],     kn[k],    ks[k], tensile[k], cohesion[k],
                                  tan_friction_angle, friction, ne};
  bool is_intact = intact[k];
  InterfaceResultant r;
  if constexpr (kLog) {
    const double cx = step.particles.x[first[k]] + q.a1x;
    const double cy = step.particles.y[first[k]] + q.a1y;
    r = advance_interface(
        props, gap[k], rotation[k], &tau[k * ne], &state[k * ne], is_intact, q.dUn, q.dUs, q.dtheta,
        [&](int e, std::uint8_t mode) {
          const double le = 2.0 * props.half_length / ne;
          const double xi = -props.half_length + (e + 0.5) * le;
          double angle = std::atan2(ty, tx);
          if (angle < 0) angle += std::numbers::pi;
          if (angle >= std::numbers::pi) angle -= std::numbers::pi;
          log.push_back({cx + xi * tx, cy + xi * ty, angle, le, step.step_count,
                         static_cast<std::int32_t>(k), static_cast<std::int16_t>(e),
                         static_cast<CrackMode>(mode)});
        });
  } else {
    (void)log;
    r = advance_interface(props, gap[k], rotation[k], &tau[k * ne], &state[k * ne], is_intact,
                          q.dUn, q.dUs, q.dtheta);
  }
  intact[k] = is_intact;
  nt += r.tensile_breaks;
  ns += r.shear_breaks;
  // Force on piece 2: -F_n n + F_s t (F_n tension positive); moments r x F about each centre.
  const double fx = -r.normal_force * nx + r.shear_force * tx;
  const double fy = -r.normal_force * ny + r.shear_force * ty;
  step.set_slot(k, fx, fy, -r.moment + moment_of(q.a1x, q.a1y, -fx, -fy),
                r.moment + moment_of(q.a2x, q.a2y, fx, fy));
  // A fully broken interface whose faces separated by more than its length is deleted; the
  // pair then falls back to the linear model at the next rebuild (Potyondy 2012).
  if (r.tensile_breaks + r.shear_breaks > 0 || gap[k] > 2.0 * props.half_length) {
    bool any_bonded = false;
    for (int e = 0; e < ne; ++e) any_bonded |= state[k * ne + e] == kBonded;
    if (!any_bonded &&
        gap[k] - std::fabs(rotation[k]) * props.half_length > 2.0 * props.half_length)
      removed[k] = 1;
  }
}

void FlatJointSet::kinematics_pass(const BondStep& step) {
  // Pass 1 of the scalar flat-joint loop: contact frame, lever arms and relative increments.
  // Split from the law (pass 2) so each loop body is short enough for the processor to overlap
  // the sqrt/divide chains of several joints; the arithmetic, and so every bit, is unchanged.
  const std::size_t n = size();
  Kinematics* out = kinematics.data();
#pragma omp for schedule(static) nowait
  for (std::size_t k = 0; k < n; ++k) {
    if (removed[k]) continue;
    out[k] = kinematics_of(k, step.particles, step.timestep);
  }
}

template <bool kLog>
void FlatJointSet::forces_pass(const BondStep& step) {
  const std::size_t n = size();
  ThreadScratch& scratch = step.scratch[omp_get_thread_num()];
  const Kinematics* kin = kinematics.data();
  long nt = 0, ns = 0;
  // Orphaned worksharing: runs inside the step's parallel region. The static schedule gives each
  // thread the same joints as in flat_joint_kinematics, so it reads only what it wrote there.
#pragma omp for schedule(static) nowait
  for (std::size_t k = 0; k < n; ++k) advance_joint<kLog>(k, kin[k], step, nt, ns, scratch.cracks);
  scratch.tensile_breaks += nt;
  scratch.shear_breaks += ns;
}

template <bool kLog>
void FlatJointSet::by_block(const BondStep& step) {
  // The four-wide kernel takes the blocks of four joints that are intact and stay elastic; the
  // damaged-joint kernel and the scalar law take the rest of this thread's joints. Each thread
  // owns whole blocks, so it writes only its own joints' state and slots.
  ThreadScratch& scratch = step.scratch[omp_get_thread_num()];
  const std::size_t n = size();
  const auto [begin, end] = step.split->share(n, 4);
  const Particles& p = step.particles;
  const IntactJointsView view{
      p.x.data(),       p.y.data(),         p.vx.data(),
      p.vy.data(),      p.spin.data(),      p.radius.data(),
      first.data(),     second.data(),      half_length.data(),
      kn.data(),        ks.data(),          tensile.data(),
      cohesion.data(),  uniform_strength,   gap.data(),
      rotation.data(),  tau.data(),         intact.data(),
      state.data(),     removed.data(),     reinterpret_cast<double*>(step.contributions),
      step.first_entry, step.second_entry,  reinterpret_cast<double*>(kinematics.data()),
      step.timestep,    tan_friction_angle, friction,
      element_count};
  scratch.rest.clear();
  const std::size_t tail = advance_intact_joints(view, begin, end, scratch.rest);
  for (auto k = scratch.rest.rbegin(); k != scratch.rest.rend() && std::size_t(*k) >= tail; ++k)
    kinematics[*k] = kinematics_of(std::size_t(*k), p, step.timestep);
  // The damaged-joint kernel takes the joints handed back whose elements stay as they are this
  // step; the scalar law the others (intact ones that break, removed ones, breaks, deletions).
  // Each thread keeps its own: where damage gathers in one thread's part of the specimen, the
  // team split (team_shares.hpp) moves that thread's share, as it does for a slower core, and no
  // barrier is spent on sharing them out again.
  long nt = 0, ns = 0;
  scratch.scalar.clear();
  advance_damaged_joints(view, scratch.rest.data(), scratch.rest.size(), scratch.scalar);
  for (const std::int32_t k : scratch.scalar)
    advance_joint<kLog>(std::size_t(k), kinematics[std::size_t(k)], step, nt, ns, scratch.cracks);
  scratch.tensile_breaks += nt;
  scratch.shear_breaks += ns;
}

void FlatJointSet::advance(const BondStep& step) {
  if (step.vector_kernel) {
    if (step.record_cracks)
      by_block<true>(step);
    else
      by_block<false>(step);
  } else {
    kinematics_pass(step);
    if (step.record_cracks)
      forces_pass<true>(step);
    else
      forces_pass<false>(step);
  }
}

void FlatJointSet::add_stiffness(const Particles& p, std::vector<double>& k_tran,
                                 std::vector<double>& k_rot) const {
  for (std::size_t k = 0; k < size(); ++k) {
    if (removed[k]) continue;
    const std::int32_t i = first[k], j = second[k];
    const double area = 2.0 * half_length[k];
    const double Kn = kn[k] * area, Ks = ks[k] * area;
    const double Kt = kn[k] * 2.0 * std::pow(half_length[k], 3) / 3.0;
    k_tran[i] += Kn + Ks;
    k_tran[j] += Kn + Ks;
    k_rot[i] += Kt + Ks * p.radius[i] * p.radius[i];
    k_rot[j] += Kt + Ks * p.radius[j] * p.radius[j];
  }
}

double FlatJointSet::normal_force(std::size_t k) const {
  const int ne = element_count;
  return interface_resultant(properties(k), gap[k], rotation[k], &tau[k * ne], &state[k * ne])
      .normal_force;
}

double FlatJointSet::moment(std::size_t k) const {
  const int ne = element_count;
  return interface_resultant(properties(k), gap[k], rotation[k], &tau[k * ne], &state[k * ne])
      .moment;
}

}  // namespace rockcal::solver
