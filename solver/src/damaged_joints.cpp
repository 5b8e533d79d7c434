#include "damaged_joints.hpp"

#include "avx2_lanes.hpp"
#include "flat_joint.hpp"

namespace rockcal::solver {
namespace {

using avx2::gather;
using avx2::Lanes;
using avx2::magnitude;

constexpr int kMaxElements = 32;  // FlatJointOptions' element_count range

// a ? x : y per lane.
ROCKCAL_AVX2 inline __m256d select(__m256d a, __m256d x, __m256d y) {
  return _mm256_blendv_pd(y, x, a);
}

// All ones in the lanes whose byte equals `value`.
ROCKCAL_AVX2 inline __m256d lanes_equal(std::uint8_t b0, std::uint8_t b1, std::uint8_t b2,
                                        std::uint8_t b3, std::uint8_t value) {
  return _mm256_castsi256_pd(
      _mm256_set_epi64x(-std::int64_t(b3 == value), -std::int64_t(b2 == value),
                        -std::int64_t(b1 == value), -std::int64_t(b0 == value)));
}

// Field f of the four lanes' kinematics.
ROCKCAL_AVX2 inline __m256d field(const double* const* q, int f) {
  return _mm256_set_pd(q[3][f], q[2][f], q[1][f], q[0][f]);
}

// One block of four listed joints; returns the lanes it advanced (the others are untouched).
ROCKCAL_AVX2 int damaged_block(const IntactJointsView& v, const std::int32_t* joint) {
  const std::size_t k[4] = {std::size_t(joint[0]), std::size_t(joint[1]), std::size_t(joint[2]),
                            std::size_t(joint[3])};
  int candidates = 0;
  for (int l = 0; l < 4; ++l) candidates |= (!v.intact[k[l]] && !v.removed[k[l]]) << l;
  const int ne = v.element_count;
  if (candidates == 0 || ne > kMaxElements) return 0;
  const Lanes j{joint};
  const __m256d zero = _mm256_setzero_pd(), sign = _mm256_set1_pd(-0.0);
  const __m256d half = _mm256_set1_pd(0.5), two = _mm256_set1_pd(2.0);
  const __m256d third = _mm256_set1_pd(1.0 / 3.0), twelfth = _mm256_set1_pd(1.0 / 12.0);
  const __m256d inv_n = _mm256_set1_pd(1.0 / ne), one = _mm256_set1_pd(1.0);
  const __m256d tan_phi = _mm256_set1_pd(v.tan_friction_angle);
  const __m256d minus_friction = _mm256_set1_pd(-v.friction);
  // World::JointKinematics of each lane: nx, ny, a1x, a1y, a2x, a2y, dUn, dUs, dtheta.
  const double* q[4] = {v.kinematics + 9 * k[0], v.kinematics + 9 * k[1], v.kinematics + 9 * k[2],
                        v.kinematics + 9 * k[3]};
  const __m256d nx = field(q, 0), ny = field(q, 1), a1x = field(q, 2), a1y = field(q, 3);
  const __m256d a2x = field(q, 4), a2y = field(q, 5), dUn = field(q, 6), dUs = field(q, 7);
  const __m256d dtheta = field(q, 8);
  const __m256d hl = gather(v.half_length, j), kn = gather(v.kn, j), ks = gather(v.ks, j);
  const __m256d tensile = v.uniform_strength ? _mm256_set1_pd(v.tensile[0]) : gather(v.tensile, j);
  const __m256d cohesion =
      v.uniform_strength ? _mm256_set1_pd(v.cohesion[0]) : gather(v.cohesion, j);
  // advance_interface, not intact: the gap and rotation first, then element by element.
  const __m256d g = _mm256_add_pd(gather(v.gap, j), dUn);
  const __m256d th = _mm256_add_pd(gather(v.rotation, j), dtheta);
  const __m256d length = _mm256_mul_pd(_mm256_mul_pd(two, hl), inv_n);
  const __m256d own_inertia = _mm256_mul_pd(_mm256_mul_pd(length, length), twelfth);
  const __m256d shear_increment = _mm256_mul_pd(ks, dUs);
  const __m256d inv_length = _mm256_div_pd(one, length);
  const __m256d minus_hl = _mm256_xor_pd(hl, sign);
  // element_normal's cases depend on the rotation only: theta == 0, theta > 0, otherwise.
  const __m256d th_zero = _mm256_cmp_pd(th, zero, _CMP_EQ_OQ);
  const __m256d th_positive = _mm256_cmp_pd(th, zero, _CMP_GT_OQ);
  const __m256d fully_open_if_level = _mm256_cmp_pd(g, zero, _CMP_GE_OQ);
  const __m256d zero_gap_xi = _mm256_div_pd(g, th);
  __m256d normal_force = zero, shear_force = zero, moment = zero, broke = zero;
  alignas(32) double tau_lane[kMaxElements][4];
  for (int e = 0; e < ne; ++e) {
    const __m256d a = _mm256_add_pd(minus_hl, _mm256_mul_pd(_mm256_set1_pd(double(e)), length));
    const __m256d centroid = _mm256_add_pd(a, _mm256_mul_pd(half, length));
    const std::size_t s0 = k[0] * ne + e, s1 = k[1] * ne + e, s2 = k[2] * ne + e,
                      s3 = k[3] * ne + e;
    const __m256d t =
        _mm256_sub_pd(_mm256_set_pd(v.tau[s3], v.tau[s2], v.tau[s1], v.tau[s0]), shear_increment);
    const __m256d bonded = lanes_equal(v.state[s0], v.state[s1], v.state[s2], v.state[s3], kBonded);
    // Bonded: the whole element loaded; it must not break (that lane goes to the scalar law).
    const __m256d sigma = _mm256_mul_pd(kn, _mm256_sub_pd(g, _mm256_mul_pd(th, centroid)));
    const __m256d fn_bonded = _mm256_mul_pd(sigma, length);
    const __m256d m_bonded = _mm256_mul_pd(
        _mm256_mul_pd(kn, length),
        _mm256_sub_pd(
            _mm256_mul_pd(g, centroid),
            _mm256_mul_pd(th, _mm256_add_pd(_mm256_mul_pd(centroid, centroid), own_inertia))));
    __m256d strength = _mm256_sub_pd(cohesion, _mm256_mul_pd(sigma, tan_phi));
    strength = select(_mm256_cmp_pd(strength, zero, _CMP_LT_OQ), zero, strength);
    const __m256d breaks =
        _mm256_or_pd(_mm256_cmp_pd(sigma, tensile, _CMP_GE_OQ),
                     _mm256_cmp_pd(magnitude(t, zero, sign), strength, _CMP_GE_OQ));
    broke = _mm256_or_pd(broke, _mm256_and_pd(bonded, breaks));
    // Broken: element_normal over the closed part [c, d] of [a, b], then the Coulomb cap.
    const __m256d b = _mm256_add_pd(a, length);
    const __m256d c_positive = select(_mm256_cmp_pd(a, zero_gap_xi, _CMP_GT_OQ), a, zero_gap_xi);
    const __m256d d_negative = select(_mm256_cmp_pd(b, zero_gap_xi, _CMP_LT_OQ), b, zero_gap_xi);
    const __m256d c =
        select(th_zero, select(fully_open_if_level, b, a), select(th_positive, c_positive, a));
    const __m256d d = select(_mm256_or_pd(th_zero, th_positive), b, d_negative);
    const __m256d open = _mm256_cmp_pd(c, d, _CMP_GE_OQ);
    const __m256d l1 = _mm256_sub_pd(d, c);
    const __m256d l2 = _mm256_mul_pd(half, _mm256_sub_pd(_mm256_mul_pd(d, d), _mm256_mul_pd(c, c)));
    const __m256d l3 = _mm256_mul_pd(
        _mm256_sub_pd(_mm256_mul_pd(_mm256_mul_pd(d, d), d), _mm256_mul_pd(_mm256_mul_pd(c, c), c)),
        third);
    const __m256d fn_broken = select(
        open, zero, _mm256_mul_pd(kn, _mm256_sub_pd(_mm256_mul_pd(g, l1), _mm256_mul_pd(th, l2))));
    const __m256d m_broken = select(
        open, zero, _mm256_mul_pd(kn, _mm256_sub_pd(_mm256_mul_pd(g, l2), _mm256_mul_pd(th, l3))));
    const __m256d limit = _mm256_mul_pd(_mm256_mul_pd(minus_friction, fn_broken), inv_length);
    const __m256d capped =
        select(_mm256_cmp_pd(magnitude(t, zero, sign), limit, _CMP_GT_OQ),
               select(_mm256_cmp_pd(t, zero, _CMP_LT_OQ), _mm256_xor_pd(limit, sign), limit), t);
    const __m256d fn = select(bonded, fn_bonded, fn_broken);
    const __m256d m = select(bonded, m_bonded, m_broken);
    const __m256d t_new = select(bonded, t, capped);
    normal_force = _mm256_add_pd(normal_force, fn);
    shear_force = _mm256_add_pd(shear_force, _mm256_mul_pd(t_new, length));
    moment = _mm256_add_pd(moment, m);
    _mm256_store_pd(tau_lane[e], t_new);
  }
  // Lanes that stay on the list: no element broke, and the gap is within 2R (a larger one asks
  // the scalar law's deletion check).
  const __m256d kept =
      _mm256_andnot_pd(broke, _mm256_cmp_pd(g, _mm256_mul_pd(two, hl), _CMP_LE_OQ));
  const int taken = candidates & _mm256_movemask_pd(kept);
  if (taken == 0) return 0;
  avx2::SlotLanes slot;
  avx2::slot_lanes(normal_force, shear_force, moment, nx, ny, a1x, a1y, a2x, a2y, slot);
  alignas(32) double g_lane[4], th_lane[4];
  _mm256_store_pd(g_lane, g);
  _mm256_store_pd(th_lane, th);
  for (int l = 0; l < 4; ++l) {
    if (!(taken >> l & 1)) continue;
    v.gap[k[l]] = g_lane[l];
    v.rotation[k[l]] = th_lane[l];
    for (int e = 0; e < ne; ++e) v.tau[k[l] * ne + e] = tau_lane[e][l];
    avx2::write_slot(v.entries, v.first_entry[k[l]], v.second_entry[k[l]], slot, l);
  }
  return taken;
}

}  // namespace

ROCKCAL_AVX2 void advance_damaged_joints(const IntactJointsView& v, const std::int32_t* joints,
                                         std::size_t count, std::vector<std::int32_t>& scalar) {
  std::size_t r = 0;
  for (; r + 4 <= count; r += 4) {
    const int taken = damaged_block(v, joints + r);
    for (int l = 0; l < 4; ++l)
      if (!(taken >> l & 1)) scalar.push_back(joints[r + l]);
  }
  for (; r < count; ++r) scalar.push_back(joints[r]);
}

}  // namespace rockcal::solver
