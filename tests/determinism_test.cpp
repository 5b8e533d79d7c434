// Same inputs and seed give the same numbers for 1 and 2 threads and on repetition (Box2D
// test_determinism style): the final state hash is pinned.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "intact_joints.hpp"
#include "rockcal/solver/lab_test.hpp"
#include "rockcal/solver/specimen.hpp"

namespace rockcal::solver {
namespace {

std::uint64_t hash(const LabResult& r) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i)
      h = (h ^ static_cast<const unsigned char*>(p)[i]) * 1099511628211ull;
  };
  mix(r.final_particles.x.data(), r.final_particles.x.size() * sizeof(double));
  mix(r.final_particles.y.data(), r.final_particles.y.size() * sizeof(double));
  mix(r.final_rotation.data(), r.final_rotation.size() * sizeof(double));
  for (const CurvePoint& p : r.curve) mix(&p.axial_stress, sizeof(double));
  mix(&r.tensile_cracks, sizeof r.tensile_cracks);
  mix(&r.shear_cracks, sizeof r.shear_cracks);
  return h;
}

TEST(Determinism, ThreadCountAndRepetitionDoNotChangeTheResult) {
  SpecimenOptions so;
  so.width_over_d = 8;
  so.seed = 42;
  const FlatJointOptions fj;
  RunControl one, two;
  two.threads = 2;
  const Specimen sp = generate_specimen(so, fj, one);
  const Specimen sp2 = generate_specimen(so, fj, two);  // genesis is threaded too
  ASSERT_EQ(sp.particles.x, sp2.particles.x);
  ASSERT_EQ(sp.bonds.first_index, sp2.bonds.first_index);
  LoadingOptions load;
  two.record_cracks = true;  // crack logging must not change the physics either
  const LabResult a = run_lab_test(sp, fj, load, one);
  const LabResult b = run_lab_test(sp, fj, load, two);
  const LabResult c = run_lab_test(sp, fj, load, one);
  ASSERT_TRUE(usable(a.status)) << a.message;
  EXPECT_EQ(hash(a), hash(b));
  EXPECT_EQ(hash(a), hash(c));
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(b.cracks.size(), std::size_t(b.tensile_cracks + b.shear_cracks));
  // Pinned: a change of this value means the numbers changed (say why in the commit). Re-pinned
  // once for the fistPkg-style genesis and platen seating.
  EXPECT_EQ(hash(a), 14021959979945669882ull) << "pinned hash; update deliberately";
}

TEST(Determinism, OneThreadWorldsInsideACallersParallelRegionAreUnchanged) {
  // A worker pool runs independent one-thread worlds inside its own parallel region; the step's
  // worksharing loops must bind to the world's own region, not split across the pool.
  SpecimenOptions so;
  so.width_over_d = 8;
  so.seed = 42;
  const FlatJointOptions fj;
  const RunControl one;
  const Specimen sp = generate_specimen(so, fj, one);
  const LoadingOptions load;
  const std::uint64_t alone = hash(run_lab_test(sp, fj, load, one));
  std::vector<std::uint64_t> pooled(2, 0);
#pragma omp parallel for num_threads(2) schedule(static, 1)
  for (int k = 0; k < 2; ++k) pooled[k] = hash(run_lab_test(sp, fj, load, one));
  EXPECT_EQ(pooled[0], alone);
  EXPECT_EQ(pooled[1], alone);
}

TEST(Determinism, FourWideKernelGivesTheScalarLawsBits) {
  // The intact-joint kernel (intact_joints.hpp) takes most joint-steps of a test; the scalar law
  // takes the rest. Both tests to failure, with the kernel and without it, 1 and 2 threads, cracks
  // recorded: every bit the same (the hash covers positions, rotations, the curve, the cracks).
  if (!intact_joint_kernel_available()) GTEST_SKIP() << "no AVX2 on this processor";
  SpecimenOptions so;
  so.width_over_d = 12;
  so.seed = 7;
  const FlatJointOptions fj;
  RunControl control;
  control.record_cracks = true;
  const Specimen sp = generate_specimen(so, fj, control);
  for (const LabTestKind kind : {LabTestKind::kUniaxialCompression, LabTestKind::kDirectTension}) {
    LoadingOptions load;
    load.kind = kind;
    std::uint64_t expected = 0;
    for (const int threads : {1, 2}) {
      control.threads = threads;
      set_intact_joint_kernel_enabled(false);
      const LabResult scalar = run_lab_test(sp, fj, load, control);
      set_intact_joint_kernel_enabled(true);
      const LabResult wide = run_lab_test(sp, fj, load, control);
      ASSERT_TRUE(usable(scalar.status)) << scalar.message;
      ASSERT_GT(scalar.tensile_cracks + scalar.shear_cracks, 10) << "the test must reach damage";
      EXPECT_EQ(hash(wide), hash(scalar)) << int(kind) << " threads " << threads;
      EXPECT_EQ(wide.steps, scalar.steps);
      EXPECT_EQ(wide.cracks.size(), scalar.cracks.size());
      if (threads == 1) expected = hash(scalar);
      EXPECT_EQ(hash(wide), expected);
    }
  }
}

TEST(Determinism, GenesisWithTheFourWideLinearContactsGivesTheScalarBits) {
  // Genesis steps a packing of unbonded linear contacts only (linear_contacts.hpp takes them four
  // at a time): the specimen, particle for particle and joint for joint, is the scalar loop's,
  // on 1 and 2 threads.
  if (!intact_joint_kernel_available()) GTEST_SKIP() << "no AVX2 on this processor";
  SpecimenOptions so;
  so.width_over_d = 10;
  so.seed = 11;
  const FlatJointOptions fj;
  for (const int threads : {1, 2}) {
    RunControl control;
    control.threads = threads;
    set_intact_joint_kernel_enabled(false);
    const Specimen scalar = generate_specimen(so, fj, control);
    set_intact_joint_kernel_enabled(true);
    const Specimen wide = generate_specimen(so, fj, control);
    ASSERT_GT(scalar.particles.size(), 50u);
    ASSERT_EQ(wide.particles.size(), scalar.particles.size());
    EXPECT_EQ(wide.report.steps, scalar.report.steps) << threads;
    bool same = true;
    for (std::size_t i = 0; i < scalar.particles.size(); ++i)
      same &=
          std::memcmp(&wide.particles.x[i], &scalar.particles.x[i], sizeof(double)) == 0 &&
          std::memcmp(&wide.particles.y[i], &scalar.particles.y[i], sizeof(double)) == 0 &&
          std::memcmp(&wide.particles.radius[i], &scalar.particles.radius[i], sizeof(double)) == 0;
    EXPECT_TRUE(same) << "threads " << threads;
    EXPECT_EQ(wide.bonds.first_index, scalar.bonds.first_index);
    EXPECT_EQ(wide.bonds.second_index, scalar.bonds.second_index);
  }
}

}  // namespace
}  // namespace rockcal::solver
