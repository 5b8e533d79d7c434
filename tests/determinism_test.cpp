// Same inputs and seed give the same numbers for 1 and 2 threads and on repetition (Box2D
// test_determinism style): the final state hash is pinned.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "intact_joints.hpp"
#include "rng.hpp"
#include "rockcal/solver/lab_test.hpp"
#include "rockcal/solver/specimen.hpp"
#include "world.hpp"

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

// The specimen the thread-count tests share: w/d 8 (~130 grains), seed 42.
SpecimenOptions small_specimen() {
  SpecimenOptions so;
  so.width_over_d = 8;
  so.seed = 42;
  return so;
}

TEST(Determinism, ThreadCountAndRepetitionDoNotChangeTheResult) {
  const SpecimenOptions so = small_specimen();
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
  const SpecimenOptions so = small_specimen();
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

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same_cracks(const std::vector<CrackEvent>& a, const std::vector<CrackEvent>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].step != b[k].step || a[k].bond_index != b[k].bond_index ||
        a[k].element != b[k].element || a[k].mode != b[k].mode || !same_bits(a[k].x, b[k].x) ||
        !same_bits(a[k].y, b[k].y) || !same_bits(a[k].angle, b[k].angle))
      return false;
  return true;
}

TEST(Determinism, ATeamOfTwoLogsOneThreadsCracksInTheSameOrder) {
  // Two threads run a test's steps in one parallel region and merge the breaks at its end
  // (World::run_in_team): the crack log is the one-thread log, event for event and bit for bit,
  // and the curve counts the same cracks at every point.
  const SpecimenOptions so = small_specimen();
  const FlatJointOptions fj;
  RunControl control;
  control.record_cracks = true;
  const Specimen sp = generate_specimen(so, fj, control);
  for (const LabTestKind kind : {LabTestKind::kUniaxialCompression, LabTestKind::kDirectTension}) {
    LoadingOptions load;
    load.kind = kind;
    control.threads = 1;
    const LabResult one = run_lab_test(sp, fj, load, control);
    control.threads = 2;
    const LabResult two = run_lab_test(sp, fj, load, control);
    ASSERT_TRUE(usable(one.status)) << one.message;
    ASSERT_GT(one.cracks.size(), 10u) << "the test must reach damage";
    EXPECT_TRUE(same_cracks(one.cracks, two.cracks)) << int(kind);
    ASSERT_EQ(one.curve.size(), two.curve.size());
    for (std::size_t k = 0; k < one.curve.size(); ++k)
      EXPECT_EQ(one.curve[k].broken_elements, two.curve[k].broken_elements) << k;
    EXPECT_EQ(hash(one), hash(two));
  }
}

// A bonded cluster of 64 grains with random velocities between a fixed wall and a moving one:
// weak bonds break, the grains move far enough for several neighbour-list rebuilds.
World shaken_cluster(int threads) {
  Random rng(5);
  World w;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      w.particles.add(2e-3 * i + (j % 2) * 1e-3, 1.8e-3 * j + 1e-3, 1e-3, 2650);
  FlatJointOptions fj;
  fj.tensile_strength = 2e5;
  fj.cohesion = 4e5;
  for (std::size_t a = 0; a < w.particles.size(); ++a)
    for (std::size_t b = a + 1; b < w.particles.size(); ++b) {
      const double d =
          std::hypot(w.particles.x[a] - w.particles.x[b], w.particles.y[a] - w.particles.y[b]);
      if (d < 2.1e-3) w.joints.add(int(a), int(b), 1e-3, 1e-3, fj);
    }
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    w.particles.vx[i] = rng.uniform(-2.0, 2.0);
    w.particles.vy[i] = rng.uniform(-2.0, 2.0);
    w.particles.spin[i] = rng.uniform(-500, 500);
  }
  w.linear = {fj.E_star, fj.stiffness_ratio, 0.5};
  w.walls.push_back(make_wall(1, 0.0, 1.0, 0.0, fj.E_star));
  w.walls.push_back(make_wall(1, 1.8e-3 * 7 + 2e-3, -1.0, -1.0, fj.E_star));
  w.control.threads = threads;
  w.control.record_cracks = true;
  return w;
}

TEST(Determinism, StepsRunInOneTeamAreTheStepsOfOneThreadOneByOne) {
  // One thread stepping one by one; two threads in runs of uneven length (each run one parallel
  // region, with its rebuilds, health checks and rebalances inside); two threads one step per
  // region: the same state, clock, walls and crack log, bit for bit.
  World one = shaken_cluster(1), team = shaken_cluster(2), stepped = shaken_cluster(2);
  constexpr long kSteps = 700;
  for (long s = 0; s < kSteps; ++s) one.step();
  for (long done = 0, run = 1; done < kSteps; run = run * 3 % 61 + 1) {
    const long n = std::min(run, kSteps - done);
    ASSERT_TRUE(team.run(n)) << team.failure_message;
    done += n;
  }
  for (long s = 0; s < kSteps; ++s) stepped.step();
  ASSERT_EQ(one.failure_status, RunStatus::kCompleted) << one.failure_message;
  // The run must have rebuilt the list after the first build and broken bonds to test anything.
  EXPECT_GT(one.tensile_breaks + one.shear_breaks, 20);
  bool rebuilt = false;
  World fresh = shaken_cluster(1);
  fresh.step();
  for (std::size_t i = 0; i < one.particles.size(); ++i)
    rebuilt |= !same_bits(one.particles.x_at_build[i], fresh.particles.x_at_build[i]);
  EXPECT_TRUE(rebuilt);
  for (const World* w : {&team, &stepped}) {
    EXPECT_EQ(w->step_count, one.step_count);
    EXPECT_TRUE(same_bits(w->time, one.time));
    EXPECT_EQ(w->tensile_breaks, one.tensile_breaks);
    EXPECT_EQ(w->shear_breaks, one.shear_breaks);
    EXPECT_TRUE(same_cracks(w->cracks, one.cracks));
    EXPECT_TRUE(same_bits(w->walls[1].position, one.walls[1].position));
    EXPECT_TRUE(same_bits(w->walls[1].force, one.walls[1].force));
    bool same = true;
    for (std::size_t i = 0; i < one.particles.size(); ++i)
      same &= same_bits(w->particles.x[i], one.particles.x[i]) &&
              same_bits(w->particles.y[i], one.particles.y[i]) &&
              same_bits(w->particles.vx[i], one.particles.vx[i]) &&
              same_bits(w->particles.spin[i], one.particles.spin[i]) &&
              same_bits(w->particles.x_at_build[i], one.particles.x_at_build[i]);
    EXPECT_TRUE(same);
  }
}

}  // namespace
}  // namespace rockcal::solver
