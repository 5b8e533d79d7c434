#include "integrate_particles.hpp"

#include <immintrin.h>

namespace rockcal::solver {
namespace {

#define ROCKCAL_AVX2 __attribute__((target("avx2")))

// (v > 0) - (v < 0) as a double, as the scalar code's int converts.
ROCKCAL_AVX2 inline __m256d sign_of(__m256d v, __m256d zero, __m256d one) {
  const __m256d positive = _mm256_and_pd(_mm256_cmp_pd(v, zero, _CMP_GT_OQ), one);
  const __m256d negative = _mm256_and_pd(_mm256_cmp_pd(v, zero, _CMP_LT_OQ), one);
  return _mm256_sub_pd(positive, negative);
}

// F - alpha |F| sign(v) (Cundall local damping), per degree of freedom.
ROCKCAL_AVX2 inline __m256d damped(__m256d f, __m256d velocity, __m256d alpha,
                                   __m256d magnitude_mask, __m256d zero, __m256d one) {
  return _mm256_sub_pd(f, _mm256_mul_pd(_mm256_mul_pd(alpha, _mm256_and_pd(f, magnitude_mask)),
                                        sign_of(velocity, zero, one)));
}

}  // namespace

ROCKCAL_AVX2 double integrate_particles(const ParticleStepView& v, std::size_t begin,
                                        std::size_t end) {
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  const __m256d dt = _mm256_set1_pd(v.timestep), alpha = _mm256_set1_pd(v.local_damping);
  const __m256d magnitude_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffll));
  __m256d lane_max = zero, unordered = zero;
  std::size_t i = begin;
  for (; i + 4 <= end; i += 4) {
    // Fixed particles (grips) keep their prescribed velocity.
    std::uint32_t fixed;
    __builtin_memcpy(&fixed, v.fixed + i, 4);
    const __m256d free = _mm256_castsi256_pd(_mm256_cmpeq_epi64(
        _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(int(fixed))), _mm256_setzero_si256()));
    const __m256d fx = _mm256_loadu_pd(v.fx + i), fy = _mm256_loadu_pd(v.fy + i);
    const __m256d m = _mm256_loadu_pd(v.moment + i);
    const __m256d vx = _mm256_loadu_pd(v.vx + i), vy = _mm256_loadu_pd(v.vy + i);
    const __m256d w = _mm256_loadu_pd(v.spin + i);
    const __m256d inv_mass = _mm256_loadu_pd(v.inv_mass + i);
    const __m256d new_vx = _mm256_add_pd(
        vx, _mm256_mul_pd(_mm256_mul_pd(damped(fx, vx, alpha, magnitude_mask, zero, one), inv_mass),
                          dt));
    const __m256d new_vy = _mm256_add_pd(
        vy, _mm256_mul_pd(_mm256_mul_pd(damped(fy, vy, alpha, magnitude_mask, zero, one), inv_mass),
                          dt));
    const __m256d new_w =
        _mm256_add_pd(w, _mm256_mul_pd(_mm256_mul_pd(damped(m, w, alpha, magnitude_mask, zero, one),
                                                     _mm256_loadu_pd(v.inv_inertia + i)),
                                       dt));
    const __m256d vx1 = _mm256_blendv_pd(vx, new_vx, free);
    const __m256d vy1 = _mm256_blendv_pd(vy, new_vy, free);
    const __m256d w1 = _mm256_blendv_pd(w, new_w, free);
    _mm256_storeu_pd(v.vx + i, vx1);
    _mm256_storeu_pd(v.vy + i, vy1);
    _mm256_storeu_pd(v.spin + i, w1);
    const __m256d x = _mm256_add_pd(_mm256_loadu_pd(v.x + i), _mm256_mul_pd(vx1, dt));
    const __m256d y = _mm256_add_pd(_mm256_loadu_pd(v.y + i), _mm256_mul_pd(vy1, dt));
    _mm256_storeu_pd(v.x + i, x);
    _mm256_storeu_pd(v.y + i, y);
    _mm256_storeu_pd(v.rotation + i,
                     _mm256_add_pd(_mm256_loadu_pd(v.rotation + i), _mm256_mul_pd(w1, dt)));
    const __m256d ddx = _mm256_sub_pd(x, _mm256_loadu_pd(v.x_at_build + i));
    const __m256d ddy = _mm256_sub_pd(y, _mm256_loadu_pd(v.y_at_build + i));
    const __m256d d2 = _mm256_add_pd(_mm256_mul_pd(ddx, ddx), _mm256_mul_pd(ddy, ddy));
    unordered = _mm256_or_pd(unordered, _mm256_cmp_pd(d2, d2, _CMP_UNORD_Q));
    lane_max = _mm256_max_pd(lane_max, d2);
  }
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, lane_max);
  double max_sq = 0.0;
  for (double d : lanes) max_sq = max_sq > d ? max_sq : d;
  for (; i < end; ++i) {
    const double d2 = integrate_particle(v, i);
    max_sq = max_sq > d2 ? max_sq : d2;
  }
  if (_mm256_movemask_pd(unordered) != 0) {
    // A NaN (a blown-up particle): the running maximum's result then depends on the order, so
    // it is taken again in the scalar loop's order from the stored positions.
    max_sq = 0.0;
    for (std::size_t q = begin; q < end; ++q) {
      const double d2 = displacement_sq(v, q);
      max_sq = max_sq > d2 ? max_sq : d2;
    }
  }
  return max_sq;
}

}  // namespace rockcal::solver
