#include "linear_contacts.hpp"

#include "avx2_lanes.hpp"

namespace rockcal::solver {

using avx2::gather;
using avx2::Lanes;

ROCKCAL_AVX2 std::size_t advance_linear_contacts(const LinearContactsView& v, std::size_t begin,
                                                 std::size_t end) {
  const __m256d sign = _mm256_set1_pd(-0.0), zero = _mm256_setzero_pd();
  const __m256d half = _mm256_set1_pd(0.5), one = _mm256_set1_pd(1.0);
  const __m256d dt = _mm256_set1_pd(v.timestep);
  const __m256d inv_ratio = _mm256_set1_pd(v.inverse_stiffness_ratio);
  const __m256d mu = _mm256_set1_pd(v.friction);
  std::size_t k = begin;
  for (; k + 4 <= end; k += 4) {
    const Lanes i{v.first + k}, j{v.second + k};
    const __m256d xi = gather(v.x, i), yi = gather(v.y, i), xj = gather(v.x, j),
                  yj = gather(v.y, j);
    const __m256d ri = gather(v.radius, i), rj = gather(v.radius, j);
    const __m256d dx = _mm256_sub_pd(xj, xi), dy = _mm256_sub_pd(yj, yi);
    const __m256d dist2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
    const __m256d reach = _mm256_add_pd(ri, rj);
    // Separated: the history ends and the slot is zero (the scalar code's `continue`).
    const __m256d separated = _mm256_cmp_pd(dist2, _mm256_mul_pd(reach, reach), _CMP_GE_OQ);
    const __m256d dist = _mm256_sqrt_pd(dist2);
    const __m256d inv_dist = _mm256_div_pd(one, dist);
    const __m256d nx = _mm256_mul_pd(dx, inv_dist), ny = _mm256_mul_pd(dy, inv_dist);
    const __m256d tx = _mm256_xor_pd(ny, sign), ty = nx;
    const __m256d overlap = _mm256_sub_pd(reach, dist);
    const __m256d arm = _mm256_sub_pd(ri, _mm256_mul_pd(half, overlap));
    const __m256d cx = _mm256_add_pd(xi, _mm256_mul_pd(arm, nx));
    const __m256d cy = _mm256_add_pd(yi, _mm256_mul_pd(arm, ny));
    const __m256d kn = _mm256_loadu_pd(v.normal_stiffness + k);
    const __m256d ks = _mm256_mul_pd(kn, inv_ratio);
    const __m256d wi = gather(v.spin, i), wj = gather(v.spin, j);
    const __m256d a1x = _mm256_sub_pd(cx, xi), a1y = _mm256_sub_pd(cy, yi);
    const __m256d a2x = _mm256_sub_pd(cx, xj), a2y = _mm256_sub_pd(cy, yj);
    const __m256d v1x = _mm256_sub_pd(gather(v.vx, i), _mm256_mul_pd(wi, a1y));
    const __m256d v1y = _mm256_add_pd(gather(v.vy, i), _mm256_mul_pd(wi, a1x));
    const __m256d v2x = _mm256_sub_pd(gather(v.vx, j), _mm256_mul_pd(wj, a2y));
    const __m256d v2y = _mm256_add_pd(gather(v.vy, j), _mm256_mul_pd(wj, a2x));
    const __m256d dUs = _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(v2x, v1x), tx),
                                                    _mm256_mul_pd(_mm256_sub_pd(v2y, v1y), ty)),
                                      dt);
    const __m256d fn = _mm256_mul_pd(kn, overlap);
    __m256d fs = _mm256_sub_pd(_mm256_loadu_pd(v.shear_force + k), _mm256_mul_pd(ks, dUs));
    const __m256d limit = _mm256_mul_pd(mu, fn);
    // |fs| > limit: fs = copysign(limit, fs), bit for bit.
    const __m256d capped = _mm256_cmp_pd(_mm256_andnot_pd(sign, fs), limit, _CMP_GT_OQ);
    const __m256d signed_limit =
        _mm256_or_pd(_mm256_andnot_pd(sign, limit), _mm256_and_pd(fs, sign));
    fs = _mm256_blendv_pd(_mm256_blendv_pd(fs, signed_limit, capped), zero, separated);
    _mm256_storeu_pd(v.shear_force + k, fs);
    const __m256d fx = _mm256_add_pd(_mm256_mul_pd(fn, nx), _mm256_mul_pd(fs, tx));
    const __m256d fy = _mm256_add_pd(_mm256_mul_pd(fn, ny), _mm256_mul_pd(fs, ty));
    // moment_of(a, F) = ax Fy - ay Fx, with F = -(fx, fy) on the first particle.
    const __m256d m1 = _mm256_sub_pd(_mm256_mul_pd(a1x, _mm256_xor_pd(fy, sign)),
                                     _mm256_mul_pd(a1y, _mm256_xor_pd(fx, sign)));
    const __m256d m2 = _mm256_sub_pd(_mm256_mul_pd(a2x, fy), _mm256_mul_pd(a2y, fx));
    avx2::SlotLanes slot;
    _mm256_store_pd(slot.fx, _mm256_blendv_pd(fx, zero, separated));
    _mm256_store_pd(slot.fy, _mm256_blendv_pd(fy, zero, separated));
    _mm256_store_pd(slot.m1, _mm256_blendv_pd(m1, zero, separated));
    _mm256_store_pd(slot.m2, _mm256_blendv_pd(m2, zero, separated));
    for (int l = 0; l < 4; ++l)
      avx2::write_slot(v.entries, v.first_entry[k + l], v.second_entry[k + l], slot, l);
  }
  return k;
}

}  // namespace rockcal::solver
