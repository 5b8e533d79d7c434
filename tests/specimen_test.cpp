// Genesis and small end-to-end lab tests (w/d 12): structure statistics, determinism of genesis,
// and the trends the flat-joint model must show (thesis paper 1): UCS/TS well above 4, nu rising
// with k*, E proportional to E*, TS proportional to t.
#include "rockcal/solver/specimen.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "rockcal/solver/lab_test.hpp"

namespace rockcal::solver {
namespace {

SpecimenOptions small(double wd = 12.0, std::uint64_t seed = 3) {
  SpecimenOptions o;
  o.width_over_d = wd;
  o.seed = seed;
  return o;
}

LabResult test(const Specimen& sp, const FlatJointOptions& fj, LabTestKind kind) {
  LoadingOptions load;
  load.kind = kind;
  return run_lab_test(sp, fj, load, RunControl{});
}

TEST(Genesis, SameSeedSameSpecimenBitForBit) {
  const FlatJointOptions fj;
  const Specimen a = generate_specimen(small(10, 5), fj, {});
  const Specimen b = generate_specimen(small(10, 5), fj, {});
  const Specimen c = generate_specimen(small(10, 6), fj, {});
  ASSERT_EQ(a.particles.size(), b.particles.size());
  EXPECT_EQ(a.particles.x, b.particles.x);
  EXPECT_EQ(a.particles.y, b.particles.y);
  EXPECT_EQ(a.bonds.first_index, b.bonds.first_index);
  EXPECT_NE(a.particles.x, c.particles.x);
}

TEST(Genesis, WellConnectedAssemblyAtTheTargetDensity) {
  const Specimen sp = generate_specimen(small(20), FlatJointOptions{}, {});
  const GenesisReport& r = sp.report;
  EXPECT_GT(r.coordination_number, 3.6);  // thesis: about 4.08
  EXPECT_LT(r.coordination_number, 4.6);
  EXPECT_GT(r.porosity, 0.14);
  EXPECT_LT(r.porosity, 0.24);
  EXPECT_LT(double(r.floaters_removed) / double(r.particle_count), 0.1);
  std::vector<int> bonds(sp.particles.size(), 0);
  for (std::size_t k = 0; k < sp.bonds.size(); ++k)
    ++bonds[sp.bonds.first_index[k]], ++bonds[sp.bonds.second_index[k]];
  // Interior grains carry >= 3 bonds; grains that touched the vessel may carry 2.
  EXPECT_GE(*std::min_element(bonds.begin(), bonds.end()), 2);
  const double rmin = 0.5 * 0.054 / 20 * 2 / 2.66;
  EXPECT_NEAR(r.rmin / rmin, 1.0, 0.05);
}

class SmallSpecimen : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    specimen_ = new Specimen(generate_specimen(small(), FlatJointOptions{}, {}));
  }
  static void TearDownTestSuite() { delete specimen_; }
  static Specimen* specimen_;
};
Specimen* SmallSpecimen::specimen_ = nullptr;

TEST_F(SmallSpecimen, UcsToTensileRatioIsRealistic) {
  const FlatJointOptions fj;
  const LabResult ucs = test(*specimen_, fj, LabTestKind::kUniaxialCompression);
  const LabResult ts = test(*specimen_, fj, LabTestKind::kDirectTension);
  ASSERT_EQ(ucs.status, RunStatus::kCompleted) << ucs.message;
  ASSERT_EQ(ts.status, RunStatus::kCompleted) << ts.message;
  EXPECT_GT(ucs.peak_stress / ts.peak_stress, 4.5);
  EXPECT_GT(ucs.young_modulus, 0.3 * fj.E_star);
  EXPECT_LT(ucs.young_modulus, 1.5 * fj.E_star);
  EXPECT_GT(ucs.poisson_ratio, 0.05);
  EXPECT_LT(ucs.poisson_ratio, 0.45);
  EXPECT_GT(ucs.tensile_cracks + ucs.shear_cracks, 20);
  EXPECT_GT(ts.tensile_cracks, ts.shear_cracks);  // tension fails in tension
}

TEST_F(SmallSpecimen, PoissonRatioRisesWithStiffnessRatio) {
  FlatJointOptions soft_shear, stiff_shear;
  soft_shear.stiffness_ratio = 3.6;
  stiff_shear.stiffness_ratio = 1.4;
  const LabResult a = test(*specimen_, stiff_shear, LabTestKind::kUniaxialCompression);
  const LabResult b = test(*specimen_, soft_shear, LabTestKind::kUniaxialCompression);
  ASSERT_TRUE(usable(a.status) && usable(b.status));
  EXPECT_GT(b.poisson_ratio, a.poisson_ratio + 0.05);
}

TEST_F(SmallSpecimen, YoungModulusScalesWithEffectiveModulus) {
  FlatJointOptions base, doubled;
  doubled.E_star = 2 * base.E_star;
  const LabResult a = test(*specimen_, base, LabTestKind::kUniaxialCompression);
  const LabResult b = test(*specimen_, doubled, LabTestKind::kUniaxialCompression);
  ASSERT_TRUE(usable(a.status) && usable(b.status));
  EXPECT_NEAR(b.young_modulus / a.young_modulus, 2.0, 0.1);
}

TEST_F(SmallSpecimen, TensileStrengthScalesWithBondTensileStrength) {
  FlatJointOptions base, half;
  half.tensile_strength = 0.5 * base.tensile_strength;
  const LabResult a = test(*specimen_, base, LabTestKind::kDirectTension);
  const LabResult b = test(*specimen_, half, LabTestKind::kDirectTension);
  ASSERT_TRUE(usable(a.status) && usable(b.status));
  EXPECT_NEAR(b.peak_stress / a.peak_stress, 0.5, 0.06);
}

}  // namespace
}  // namespace rockcal::solver
