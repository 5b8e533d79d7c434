// The per-process specimen cache (run_cache.cpp): a lab test gets the specimen a fresh process
// would generate for its scene, whatever was generated before it.
#include <gtest/gtest.h>

#include "rockcal/calibrate/run_cache.hpp"
#include "rockcal/calibrate/studies.hpp"
#include "rockcal/solver/specimen.hpp"

namespace rockcal::calibrate {
namespace {

solver::Specimen cached(const Scene& s) {
  return *run_scene_tests(s, {solver::LabTestKind::kDirectTension}, nullptr).specimen;
}
solver::Specimen fresh(const Scene& s) {
  return solver::generate_specimen(s.specimen, s.flat_joint, s.run);
}

TEST(SpecimenCache, ATestGetsTheSpecimenAFreshProcessWouldGenerate) {
  Scene a = sensitivity_base();
  a.specimen.width_over_d = 6;
  a.specimen.seed = 7;
  Scene stiffer_steps = a;  // genesis steps its packing with the run's timestep safety
  stiffer_steps.run.timestep_safety = 0.5;
  Scene other_bonds = a;  // genesis does not read the bond strengths
  other_bonds.flat_joint.cohesion *= 2;

  const solver::Specimen first = cached(a);
  const solver::Specimen second = cached(stiffer_steps);
  const solver::Specimen third = cached(other_bonds);
  EXPECT_EQ(first.particles.x, fresh(a).particles.x);
  EXPECT_NE(second.particles.x, first.particles.x);  // the safety changes the packing ...
  EXPECT_EQ(second.particles.x, fresh(stiffer_steps).particles.x);  // ... and is in the key
  EXPECT_EQ(third.particles.x, first.particles.x);
  EXPECT_EQ(third.bonds.first_index, first.bonds.first_index);
}

}  // namespace
}  // namespace rockcal::calibrate
