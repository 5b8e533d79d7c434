// The biaxial (confined) test: the servo holds sigma_3, confinement strengthens, and unconfined it
// is the UCS test.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "rockcal/solver/lab_test.hpp"
#include "rockcal/solver/specimen.hpp"

namespace rockcal::solver {
namespace {

double extra(const LabResult& r, const char* name) {
  for (const auto& [n, v] : r.extra_results)
    if (std::string(n) == name) return v;
  return NAN;
}

LabResult biaxial(double wd, std::uint64_t seed, double sigma3) {
  SpecimenOptions o;
  o.width_over_d = wd;
  o.seed = seed;
  const FlatJointOptions c;
  LoadingOptions load;
  load.kind = LabTestKind::kBiaxial;
  load.confining_stress = sigma3;
  return run_lab_test(generate_specimen(o, c, {}), c, load, {});
}

TEST(Biaxial, ServoHoldsSigma3WithinOnePercentUpToThePeak) {
  // w/d 20 (~840 grains, ~45 on each side wall): measured 0.6 %.
  const LabResult r = biaxial(20, 1, 5e6);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
  EXPECT_LT(extra(r, "sigma3_max_deviation"), 0.01) << r.message;
  EXPECT_NEAR(extra(r, "sigma3_MPa"), 5.0, 0.05);
  EXPECT_EQ(extra(r, "isotropic_stage_held"), 1.0);  // all four walls at sigma_3 before loading
  EXPECT_GT(extra(r, "isotropic_stage_steps"), 0.0);
  EXPECT_EQ(r.message.find("isotropic stage"), std::string::npos) << r.message;
  // Confinement strengthens: Mohr-Coulomb puts sigma_1 near UCS + q sigma_3, q > 1.
  SpecimenOptions o;
  o.width_over_d = 20;
  o.seed = 1;
  const FlatJointOptions c;
  const LabResult ucs = run_lab_test(generate_specimen(o, c, {}), c, LoadingOptions{}, {});
  ASSERT_EQ(ucs.status, RunStatus::kCompleted) << ucs.message;
  EXPECT_GT(r.peak_stress, ucs.peak_stress + 5e6);
}

TEST(Biaxial, UnconfinedItIsTheUcsTest) {
  // sigma_3 = 0: the side walls follow the specimen out and carry nothing; measured 2.3 % and
  // 0.0 % from the UCS of seeds 1 and 2 at w/d 12.
  for (std::uint64_t seed : {1u, 2u}) {
    SpecimenOptions o;
    o.width_over_d = 12;
    o.seed = seed;
    const FlatJointOptions c;
    const LabResult ucs = run_lab_test(generate_specimen(o, c, {}), c, LoadingOptions{}, {});
    const LabResult r = biaxial(12, seed, 0.0);
    ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
    EXPECT_NEAR(r.peak_stress / ucs.peak_stress, 1.0, 0.05) << seed;
    EXPECT_EQ(extra(r, "sigma3_MPa"), 0.0);
  }
}

}  // namespace
}  // namespace rockcal::solver
