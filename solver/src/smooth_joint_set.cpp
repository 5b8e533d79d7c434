// The smooth-joint bond set (smooth_joint_set.hpp): which contacts a joint takes, at genesis and
// at each rebuild, and their law each step.
#include "smooth_joint_set.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace rockcal::solver {
namespace {

// z component of (b - a) x (c - a): which side of the line a-b the point c lies on.
double side(double ax, double ay, double bx, double by, double cx, double cy) {
  return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

std::uint64_t pair_key(std::int32_t i, std::int32_t j) {
  return (std::uint64_t(i) << 32) | std::uint32_t(j);
}

}  // namespace

void SmoothJointSet::add_segment(const SmoothJointOptions& o, const JointLine& line) {
  segments.push_back({line.ax, line.ay, line.bx, line.by, -std::sin(o.angle), std::cos(o.angle), o,
                      std::tan(o.friction_angle), std::tan(o.dilation_angle)});
}

int SmoothJointSet::crossing(double xi, double yi, double xj, double yj) const {
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const JointSegment& g = segments[s];
    // The two centres on opposite sides of the joint's line (a centre on it counts as below),
    // and the segment's ends on opposite sides of the centre line, or on it.
    const bool i_above = side(g.ax, g.ay, g.bx, g.by, xi, yi) > 0.0;
    const bool j_above = side(g.ax, g.ay, g.bx, g.by, xj, yj) > 0.0;
    if (i_above == j_above) continue;
    const double ea = side(xi, yi, xj, yj, g.ax, g.ay), eb = side(xi, yi, xj, yj, g.bx, g.by);
    if ((ea > 0.0 && eb > 0.0) || (ea < 0.0 && eb < 0.0)) continue;
    return int(s);
  }
  return -1;
}

void SmoothJointSet::add(std::int32_t i, std::int32_t j, const Particles& p, int segment,
                         bool bonded, double initial_gap) {
  if (i > j) std::swap(i, j);
  const JointSegment& g = segments[std::size_t(segment)];
  const SmoothJointOptions& o = g.options;
  // n_j points into piece 2 (the second grain's side).
  const double sign = (p.x[j] - p.x[i]) * g.nx + (p.y[j] - p.y[i]) * g.ny >= 0.0 ? 1.0 : -1.0;
  const double a = g.area_scale * 2.0 * o.radius_multiplier * std::min(p.radius[i], p.radius[j]);
  first.push_back(i);
  second.push_back(j);
  joint.push_back(segment);
  nx.push_back(sign * g.nx);
  ny.push_back(sign * g.ny);
  normal_stiffness.push_back(o.normal_stiffness * a);
  shear_stiffness.push_back(o.shear_stiffness * a);
  area.push_back(a);
  gap.push_back(initial_gap);
  shear.push_back(0.0);
  slip.push_back(0.0);
  state.push_back(bonded && o.bonded ? kJointBonded : kJointNeverBonded);
}

void SmoothJointSet::tile_areas(const std::vector<double>& length) {
  std::vector<double> sum(segments.size(), 0.0);
  for (std::size_t k = 0; k < size(); ++k) sum[std::size_t(joint[k])] += area[k];
  for (std::size_t s = 0; s < segments.size(); ++s) {
    JointSegment& g = segments[s];
    g.area_scale = g.options.areas_tile_joint && sum[s] > 0.0 ? length[s] / sum[s] : 1.0;
  }
  for (std::size_t k = 0; k < size(); ++k) {
    const double f = segments[std::size_t(joint[k])].area_scale;
    area[k] *= f, normal_stiffness[k] *= f, shear_stiffness[k] *= f;
  }
}

void SmoothJointSet::claim(const Particles& p, const std::vector<std::int32_t>& pair_first,
                           const std::vector<std::int32_t>& pair_second) {
  if (segments.empty()) return;
  std::vector<std::uint64_t> listed(pair_first.size());
  for (std::size_t k = 0; k < listed.size(); ++k)
    listed[k] = pair_key(pair_first[k], pair_second[k]);
  // Unbonded contacts whose grains left each other's reach go (large-strain mode); the rest keep
  // their order, so the slots stay in a fixed order.
  std::size_t kept = 0;
  for (std::size_t k = 0; k < size(); ++k) {
    const bool listed_now =
        std::binary_search(listed.begin(), listed.end(), pair_key(first[k], second[k]));
    if (state[k] != kJointBonded && !listed_now) continue;
    if (kept != k) {
      first[kept] = first[k], second[kept] = second[k], joint[kept] = joint[k];
      nx[kept] = nx[k], ny[kept] = ny[k];
      normal_stiffness[kept] = normal_stiffness[k], shear_stiffness[kept] = shear_stiffness[k];
      area[kept] = area[k], gap[kept] = gap[k], shear[kept] = shear[k], slip[kept] = slip[k];
      state[kept] = state[k];
    }
    ++kept;
  }
  for (auto* v : {&first, &second, &joint}) v->resize(kept);
  for (auto* v : {&nx, &ny, &normal_stiffness, &shear_stiffness, &area, &gap, &shear, &slip})
    v->resize(kept);
  state.resize(kept);
  std::vector<std::uint64_t> held(kept);
  for (std::size_t k = 0; k < kept; ++k) held[k] = pair_key(first[k], second[k]);
  std::sort(held.begin(), held.end());
  for (std::size_t k = 0; k < listed.size(); ++k) {
    const std::int32_t i = pair_first[k], j = pair_second[k];
    if (std::binary_search(held.begin(), held.end(), listed[k])) continue;
    const int s = crossing(p.x[i], p.y[i], p.x[j], p.y[j]);
    if (s < 0) continue;
    // Not touching yet: the joint closes when the surfaces would, approached along the centre
    // line, i.e. at the surface gap's component along the joint normal.
    const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    const double dist = std::sqrt(dx * dx + dy * dy);
    const double surface_gap = dist - p.radius[i] - p.radius[j];
    const JointSegment& g = segments[std::size_t(s)];
    const double cosine = std::fabs(dx * g.nx + dy * g.ny) / dist;
    add(i, j, p, s, false, surface_gap * cosine);
  }
}

void SmoothJointSet::add_stiffness(const Particles& p, std::vector<double>& k_tran,
                                   std::vector<double>& k_rot) const {
  for (std::size_t k = 0; k < size(); ++k) {
    const std::int32_t i = first[k], j = second[k];
    const double Kn = normal_stiffness[k], Ks = shear_stiffness[k];
    const double K = std::max(Kn, Ks);
    k_tran[i] += Kn + Ks;
    k_tran[j] += Kn + Ks;
    k_rot[i] += K * p.radius[i] * p.radius[i];
    k_rot[j] += K * p.radius[j] * p.radius[j];
  }
}

SmoothJointProperties SmoothJointSet::properties(std::size_t k) const {
  const JointSegment& g = segments[std::size_t(joint[k])];
  return {normal_stiffness[k], shear_stiffness[k], area[k],       g.options.tensile_strength,
          g.options.cohesion,  g.tan_friction,     g.tan_dilation};
}

void SmoothJointSet::advance(const BondStep& step) {
  const Particles& p = step.particles;
  const std::size_t n = size();
  // Each contact writes only its own state and slots: any split over the threads gives the same
  // bits. The bond sets' loops end without a barrier; the linear contacts' closes them.
#pragma omp for schedule(static) nowait
  for (std::size_t k = 0; k < n; ++k) {
    const ContactKinematics q = contact_kinematics(p, first[k], second[k], step.timestep);
    // The contact point's relative displacement in world axes, then on the joint's axes.
    const double dux = q.dUn * q.nx - q.dUs * q.ny, duy = q.dUn * q.ny + q.dUs * q.nx;
    const double jx = nx[k], jy = ny[k], tx = -jy, ty = jx;
    const SmoothJointStep r = advance_smooth_joint(properties(k), state[k], gap[k], shear[k],
                                                   dux * jx + duy * jy, dux * tx + duy * ty);
    slip[k] += r.slip;
    if (r.broke && step.record_cracks) {
      // A crack along the joint at the contact point; bond_index -1 - slot keeps the events of
      // one step in one order whatever the thread count (the merge sorts by it).
      double angle = std::atan2(jx, -jy);  // of t_j = (-n_y, n_x)
      if (angle < 0) angle += std::numbers::pi;
      if (angle >= std::numbers::pi) angle -= std::numbers::pi;
      step.scratch[omp_get_thread_num()].cracks.push_back(
          {p.x[first[k]] + q.a1x, p.y[first[k]] + q.a1y, angle, area[k], step.step_count,
           std::int32_t(-1 - std::int64_t(k)), 0,
           r.broke == kJointBrokenInTension ? CrackMode::kJointTension : CrackMode::kJointShear});
    }
    // Force on piece 2: -F_n n_j + F_s t_j (F_n tension positive), at the contact point.
    const double fx = -r.normal_force * jx + r.shear_force * tx;
    const double fy = -r.normal_force * jy + r.shear_force * ty;
    step.set_slot(k, fx, fy, moment_of(q.a1x, q.a1y, -fx, -fy), moment_of(q.a2x, q.a2y, fx, fy));
  }
}

double SmoothJointSet::normal_force(std::size_t k) const {
  if (state[k] == kJointBonded) return normal_stiffness[k] * gap[k];
  return normal_stiffness[k] * std::min(gap[k], 0.0);
}

}  // namespace rockcal::solver
