// Stiff and extreme inputs run without blow-up; a run that does go unstable stops with a status
// and a message instead of numbers; bad input is refused with a message naming the key.
#include <gtest/gtest.h>

#include <cmath>

#include "rockcal/solver/lab_test.hpp"
#include "rockcal/solver/specimen.hpp"
#include "world.hpp"

namespace rockcal::solver {
namespace {

struct Extreme {
  const char* name;
  double stiffness_ratio, E_star, radius_ratio, strain_rate;
};

class ExtremeInputs : public ::testing::TestWithParam<Extreme> {};

TEST_P(ExtremeInputs, UcsRunsStablyToAPeak) {
  const Extreme e = GetParam();
  SpecimenOptions so;
  so.width_over_d = 8;
  so.radius_ratio = e.radius_ratio;
  FlatJointOptions fj;
  fj.stiffness_ratio = e.stiffness_ratio;
  fj.E_star = e.E_star;
  const Specimen sp = generate_specimen(so, fj, {});
  LoadingOptions load;
  load.strain_rate = e.strain_rate;
  const LabResult r = run_lab_test(sp, fj, load, {});
  ASSERT_TRUE(usable(r.status)) << e.name << ": " << r.message;
  EXPECT_TRUE(std::isfinite(r.peak_stress) && r.peak_stress > 1e6) << e.name;
  EXPECT_TRUE(std::isfinite(r.young_modulus) && r.young_modulus > 0) << e.name;
}

INSTANTIATE_TEST_SUITE_P(Inputs, ExtremeInputs,
                         ::testing::Values(Extreme{"kstar1", 1.0, 11.4e9, 1.66, 0},
                                           Extreme{"kstar20", 20.0, 11.4e9, 1.66, 0},
                                           Extreme{"Estar1GPa", 2.5, 1e9, 1.66, 0},
                                           Extreme{"Estar200GPa", 2.5, 200e9, 1.66, 0},
                                           Extreme{"monodisperse", 2.5, 11.4e9, 1.0, 0},
                                           Extreme{"ratio3", 2.5, 11.4e9, 3.0, 0},
                                           Extreme{"rate100", 2.5, 11.4e9, 1.66, 100.0}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Instability, TooLargeATimestepStopsWithAReason) {
  World w;
  w.particles.add(0, 0, 1e-3, 2650);
  w.particles.add(2e-3, 0, 1e-3, 2650);
  FlatJointOptions fj;
  fj.tensile_strength = fj.cohesion = 1e30;
  w.joints.add(0, 1, 1e-3, 1e-3, fj);
  w.particles.vx[1] = 0.01;
  w.fixed_timestep = 1e-5;  // ~30x the stable step
  w.speed_limit = 100;
  const bool ok = w.run(20000);
  EXPECT_FALSE(ok);
  EXPECT_EQ(w.failure_status, RunStatus::kUnstable);
  EXPECT_NE(w.failure_message.find("instability"), std::string::npos) << w.failure_message;
}

TEST(BadInput, ClearErrorsNamingTheKey) {
  SpecimenOptions so;
  so.porosity = 0.6;
  EXPECT_NE(so.validate().find("specimen.porosity"), std::string::npos);
  so.porosity = 0.0;
  EXPECT_NE(so.validate().find("(0, 0.5)"), std::string::npos);
  FlatJointOptions fj;
  fj.element_count = 0;
  EXPECT_NE(fj.validate().find("flat_joint.element_count"), std::string::npos);
  SpecimenOptions neg;
  neg.width = -0.054;
  EXPECT_THROW(generate_specimen(neg, FlatJointOptions{}, {}), std::invalid_argument);
  Specimen sp;
  sp.particles.x = {0, 1e-3};
  sp.particles.y = {0, 0};
  sp.particles.radius = {5e-4, -5e-4};
  try {
    run_lab_test(sp, FlatJointOptions{}, LoadingOptions{}, RunControl{});
    FAIL() << "negative radius accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos);
  }
}

}  // namespace
}  // namespace rockcal::solver

namespace rockcal::solver {
namespace {

TEST(DensityScaling, QuasiStaticRunTakesFewerStepsForTheSameStrength) {
  // Inertial-mass scaling raises the step; in a quasi-static UCS test the peak must not move
  // much (note 9.4). Off by default.
  SpecimenOptions so;
  so.width_over_d = 10;
  const FlatJointOptions fj;
  const Specimen sp = generate_specimen(so, fj, {});
  RunControl plain, scaled;
  scaled.density_scaling = 3.0;
  LoadingOptions load;
  load.platen_velocity = 0.005;  // slower loading keeps the scaled run quasi-static
  const LabResult a = run_lab_test(sp, fj, load, plain);
  const LabResult b = run_lab_test(sp, fj, load, scaled);
  ASSERT_TRUE(usable(a.status) && usable(b.status)) << b.message;
  EXPECT_LT(double(b.steps), 0.5 * double(a.steps));
  EXPECT_NEAR(b.peak_stress / a.peak_stress, 1.0, 0.15);
  EXPECT_NEAR(b.young_modulus / a.young_modulus, 1.0, 0.1);
}

}  // namespace
}  // namespace rockcal::solver
