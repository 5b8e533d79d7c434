// Helpers shared by the four-wide kernels (intact_joints.cpp, damaged_joints.cpp): the AVX2
// target attribute, lane loads from scattered indices and the scalar code's |t|, bit for bit.
// Only for translation units whose callers check intact_joint_kernel_available() first.
#pragma once

#include <immintrin.h>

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

}  // namespace rockcal::solver::avx2
