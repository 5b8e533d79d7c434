// Helpers shared by the four-wide kernels (intact_joints.cpp, damaged_joints.cpp): the AVX2
// target attribute, lane loads from scattered indices and the scalar code's |t|, bit for bit.
// Only for translation units whose callers check intact_joint_kernel_available() first.
#pragma once

#include <immintrin.h>

#include <cstddef>
#include <cstdint>

#define ROCKCAL_AVX2 __attribute__((target("avx2")))

namespace rockcal::solver::avx2 {

// t < 0 ? -t : t, literally (the blend keeps the scalar code's result for -0.0 and NaN too).
ROCKCAL_AVX2 inline __m256d magnitude(__m256d t, __m256d zero, __m256d sign) {
  const __m256d negative = _mm256_cmp_pd(t, zero, _CMP_LT_OQ);
  return _mm256_blendv_pd(t, _mm256_xor_pd(t, sign), negative);
}

// Four indices; load(a) is a[i0..i3] in one vector, from scalar loads (faster than a hardware
// gather on the processors measured, docs/performance.md).
struct Lanes {
  std::int32_t i0, i1, i2, i3;
  explicit Lanes(const std::int32_t* p) : i0(p[0]), i1(p[1]), i2(p[2]), i3(p[3]) {}
};
ROCKCAL_AVX2 inline __m256d gather(const double* a, const Lanes& l) {
  return _mm256_set_pd(a[l.i3], a[l.i2], a[l.i1], a[l.i0]);
}

// The force on piece 2, -F_n n + F_s t, and the moments r x F about each centre (plus the
// interface moment), of four joints in lanes: World::advance_joint's slot, in its order.
struct SlotLanes {
  alignas(32) double fx[4], fy[4], m1[4], m2[4];
};
ROCKCAL_AVX2 inline void slot_lanes(__m256d normal, __m256d shear, __m256d moment, __m256d nx,
                                    __m256d ny, __m256d a1x, __m256d a1y, __m256d a2x, __m256d a2y,
                                    SlotLanes& out) {
  const __m256d sign = _mm256_set1_pd(-0.0);
  const __m256d tx = _mm256_xor_pd(ny, sign), ty = nx;
  const __m256d minus_fn = _mm256_xor_pd(normal, sign);
  const __m256d fx = _mm256_add_pd(_mm256_mul_pd(minus_fn, nx), _mm256_mul_pd(shear, tx));
  const __m256d fy = _mm256_add_pd(_mm256_mul_pd(minus_fn, ny), _mm256_mul_pd(shear, ty));
  _mm256_store_pd(out.fx, fx);
  _mm256_store_pd(out.fy, fy);
  _mm256_store_pd(out.m1,
                  _mm256_add_pd(_mm256_xor_pd(moment, sign),
                                _mm256_sub_pd(_mm256_mul_pd(a1x, _mm256_xor_pd(fy, sign)),
                                              _mm256_mul_pd(a1y, _mm256_xor_pd(fx, sign)))));
  _mm256_store_pd(
      out.m2, _mm256_add_pd(moment, _mm256_sub_pd(_mm256_mul_pd(a2x, fy), _mm256_mul_pd(a2y, fx))));
}

// Lane l's slot into its joint's two CSR entries (fx, fy, moment each): the first particle's
// gets the force negated.
inline void write_slot(double* entries, std::int32_t first_entry, std::int32_t second_entry,
                       const SlotLanes& s, int l) {
  double* a = entries + 3 * std::size_t(first_entry);
  double* b = entries + 3 * std::size_t(second_entry);
  a[0] = -s.fx[l];
  a[1] = -s.fy[l];
  a[2] = s.m1[l];
  b[0] = s.fx[l];
  b[1] = s.fy[l];
  b[2] = s.m2[l];
}

}  // namespace rockcal::solver::avx2
