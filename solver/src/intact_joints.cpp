#include "intact_joints.hpp"

#include <algorithm>
#include <atomic>

#include "avx2_lanes.hpp"

namespace rockcal::solver {
namespace {

using avx2::gather;
using avx2::Lanes;
using avx2::magnitude;

std::atomic<bool> enabled{true};

}  // namespace

bool intact_joint_kernel_available() {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2;
}
void set_intact_joint_kernel_enabled(bool on) { enabled = on; }
bool intact_joint_kernel_enabled() { return enabled && intact_joint_kernel_available(); }

namespace {

// Pass 1 of a chunk: the contact frame, lever arms and increments of four joints, stored in
// `out` (one vector each). Blocks are independent, so the processor overlaps the square root and
// division chains of several of them (one block's chain is longer than its share of the
// reorder window: a single pass was latency-bound).
struct BlockKinematics {
  __m256d nx, ny, a1x, a1y, a2x, a2y, dUn, dUs, dtheta;
};
static_assert(sizeof(BlockKinematics) == 9 * sizeof(__m256d), "hand_back reads it as an array");

ROCKCAL_AVX2 inline void block_kinematics(const IntactJointsView& v, std::size_t k,
                                          BlockKinematics& out) {
  const __m256d sign = _mm256_set1_pd(-0.0), half = _mm256_set1_pd(0.5);
  const __m256d one = _mm256_set1_pd(1.0), dt = _mm256_set1_pd(v.timestep);
  const Lanes i{v.first + k}, j{v.second + k};
  const __m256d xi = gather(v.x, i), yi = gather(v.y, i), xj = gather(v.x, j), yj = gather(v.y, j);
  const __m256d ri = gather(v.radius, i), rj = gather(v.radius, j);
  const __m256d dx = _mm256_sub_pd(xj, xi), dy = _mm256_sub_pd(yj, yi);
  const __m256d dist = _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)));
  const __m256d inv_dist = _mm256_div_pd(one, dist);
  const __m256d nx = _mm256_mul_pd(dx, inv_dist), ny = _mm256_mul_pd(dy, inv_dist);
  const __m256d gc = _mm256_sub_pd(_mm256_sub_pd(dist, ri), rj);
  const __m256d arm = _mm256_add_pd(ri, _mm256_mul_pd(half, gc));
  const __m256d cx = _mm256_add_pd(xi, _mm256_mul_pd(arm, nx));
  const __m256d cy = _mm256_add_pd(yi, _mm256_mul_pd(arm, ny));
  const __m256d a1x = _mm256_sub_pd(cx, xi), a1y = _mm256_sub_pd(cy, yi);
  const __m256d a2x = _mm256_sub_pd(cx, xj), a2y = _mm256_sub_pd(cy, yj);
  const __m256d wi = gather(v.spin, i), wj = gather(v.spin, j);
  const __m256d v1x = _mm256_sub_pd(gather(v.vx, i), _mm256_mul_pd(wi, a1y));
  const __m256d v1y = _mm256_add_pd(gather(v.vy, i), _mm256_mul_pd(wi, a1x));
  const __m256d v2x = _mm256_sub_pd(gather(v.vx, j), _mm256_mul_pd(wj, a2y));
  const __m256d v2y = _mm256_add_pd(gather(v.vy, j), _mm256_mul_pd(wj, a2x));
  const __m256d dux = _mm256_mul_pd(_mm256_sub_pd(v2x, v1x), dt);
  const __m256d duy = _mm256_mul_pd(_mm256_sub_pd(v2y, v1y), dt);
  const __m256d tx = _mm256_xor_pd(ny, sign), ty = nx;
  out.nx = nx;
  out.ny = ny;
  out.a1x = a1x;
  out.a1y = a1y;
  out.a2x = a2x;
  out.a2y = a2y;
  out.dUn = _mm256_add_pd(_mm256_mul_pd(dux, nx), _mm256_mul_pd(duy, ny));
  out.dUs = _mm256_add_pd(_mm256_mul_pd(dux, tx), _mm256_mul_pd(duy, ty));
  out.dtheta = _mm256_mul_pd(_mm256_sub_pd(wj, wi), dt);
}

// Hands lanes back to the scalar law with their kinematics (the same bits kinematics_of gives), so
// the scalar law does not recompute them.
ROCKCAL_AVX2 inline void hand_back(const IntactJointsView& v, std::size_t k, int lanes,
                                   const BlockKinematics& q, std::vector<std::int32_t>& rest) {
  alignas(32) double lane[9][4];
  const __m256d* field = &q.nx;
  for (int f = 0; f < 9; ++f) _mm256_store_pd(lane[f], field[f]);
  for (int l = 0; l < 4; ++l) {
    if (!(lanes >> l & 1)) continue;
    double* out = v.kinematics + 9 * (k + l);
    for (int f = 0; f < 9; ++f) out[f] = lane[f][l];
    rest.push_back(std::int32_t(k + l));
  }
}

// Pass 2: the intact fast path of advance_interface and the slot of World::flat_joint_forces
// for the lanes that are intact and stay elastic; the other lanes go to `rest`.
ROCKCAL_AVX2 inline void block_law(const IntactJointsView& v, std::size_t k,
                                   const BlockKinematics& q, std::vector<std::int32_t>& rest) {
  const int ne = v.element_count;
  std::uint32_t flags;
  __builtin_memcpy(&flags, v.intact + k, 4);
  if (flags == 0) {
    hand_back(v, k, 0xf, q, rest);
    return;
  }
  int intact_lanes = 0;
  for (int l = 0; l < 4; ++l) intact_lanes |= (v.intact[k + l] != 0) << l;
  const __m256d zero = _mm256_setzero_pd(), sign = _mm256_set1_pd(-0.0);
  const __m256d half = _mm256_set1_pd(0.5), two = _mm256_set1_pd(2.0);
  const __m256d third = _mm256_set1_pd(1.0 / 3.0), inv_n = _mm256_set1_pd(1.0 / ne);
  const __m256d tan_phi = _mm256_set1_pd(v.tan_friction_angle);
  const __m256d hl = _mm256_loadu_pd(v.half_length + k), kn = _mm256_loadu_pd(v.kn + k);
  const __m256d g = _mm256_add_pd(_mm256_loadu_pd(v.gap + k), q.dUn);
  const __m256d th = _mm256_add_pd(_mm256_loadu_pd(v.rotation + k), q.dtheta);
  const double* tau = v.tau + k * std::size_t(ne);
  const __m256d t = _mm256_sub_pd(_mm256_set_pd(tau[3 * ne], tau[2 * ne], tau[ne], tau[0]),
                                  _mm256_mul_pd(_mm256_loadu_pd(v.ks + k), q.dUs));
  const __m256d length = _mm256_mul_pd(_mm256_mul_pd(two, hl), inv_n);
  const __m256d outer = _mm256_sub_pd(hl, _mm256_mul_pd(half, length));
  const __m256d sigma_max =
      _mm256_mul_pd(kn, _mm256_add_pd(g, _mm256_mul_pd(magnitude(th, zero, sign), outer)));
  __m256d strength = _mm256_sub_pd(
      v.uniform_strength ? _mm256_set1_pd(v.cohesion[0]) : _mm256_loadu_pd(v.cohesion + k),
      _mm256_mul_pd(sigma_max, tan_phi));
  strength = _mm256_blendv_pd(strength, zero, _mm256_cmp_pd(strength, zero, _CMP_LT_OQ));
  const __m256d elastic =
      _mm256_and_pd(_mm256_cmp_pd(sigma_max,
                                  v.uniform_strength ? _mm256_set1_pd(v.tensile[0])
                                                     : _mm256_loadu_pd(v.tensile + k),
                                  _CMP_LT_OQ),
                    _mm256_cmp_pd(magnitude(t, zero, sign), strength, _CMP_LT_OQ));
  // Lanes the kernel takes: intact and staying elastic. A lane that is not intact was computed
  // on state it does not stand for and is simply not used.
  const int taken = intact_lanes & _mm256_movemask_pd(elastic);
  if (taken == 0) {
    hand_back(v, k, 0xf, q, rest);
    return;
  }
  const __m256d area = _mm256_mul_pd(two, hl);
  const __m256d fn = _mm256_mul_pd(_mm256_mul_pd(kn, area), g);
  const __m256d fs = _mm256_mul_pd(t, area);
  const __m256d moment = _mm256_mul_pd(
      _mm256_mul_pd(
          _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(_mm256_xor_pd(kn, sign), th), area), hl), hl),
      third);
  avx2::SlotLanes slot;
  avx2::slot_lanes(fn, fs, moment, q.nx, q.ny, q.a1x, q.a1y, q.a2x, q.a2y, slot);
  alignas(32) double t_lane[4];
  _mm256_store_pd(t_lane, t);
  const auto write_entries = [&](int l) {
    avx2::write_slot(v.entries, v.first_entry[k + l], v.second_entry[k + l], slot, l);
  };
  if (taken == 0xf) {
    _mm256_storeu_pd(v.gap + k, g);
    _mm256_storeu_pd(v.rotation + k, th);
    for (int l = 0; l < 4; ++l) {
      for (int e = 0; e < ne; ++e) v.tau[(k + l) * ne + e] = t_lane[l];
      write_entries(l);
    }
    return;
  }
  alignas(32) double g_lane[4], th_lane[4];
  _mm256_store_pd(g_lane, g);
  _mm256_store_pd(th_lane, th);
  hand_back(v, k, ~taken & 0xf, q, rest);
  for (int l = 0; l < 4; ++l) {
    if (!(taken >> l & 1)) continue;
    v.gap[k + l] = g_lane[l];
    v.rotation[k + l] = th_lane[l];
    for (int e = 0; e < ne; ++e) v.tau[(k + l) * ne + e] = t_lane[l];
    write_entries(l);
  }
}

}  // namespace

ROCKCAL_AVX2 std::size_t advance_intact_joints(const IntactJointsView& v, std::size_t begin,
                                               std::size_t end, std::vector<std::int32_t>& rest) {
  // Chunks of kChunk blocks: the kinematics of all, then the law of all (an L1-sized buffer).
  constexpr std::size_t kChunk = 8;
  BlockKinematics kin[kChunk];
  std::size_t k = begin;
  while (k + 4 <= end) {
    const std::size_t blocks = std::min(kChunk, (end - k) / 4);
    for (std::size_t b = 0; b < blocks; ++b) block_kinematics(v, k + 4 * b, kin[b]);
    for (std::size_t b = 0; b < blocks; ++b) block_law(v, k + 4 * b, kin[b], rest);
    k += 4 * blocks;
  }
  const std::size_t tail = k;
  for (; k < end; ++k) rest.push_back(std::int32_t(k));
  return tail;
}

}  // namespace rockcal::solver
