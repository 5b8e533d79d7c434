// The error-against-run-time study on tiny specimens: each knob's reference is its slowest
// setting, every deviation is the one its runs give, the base point is run once for all knobs.
#include "rockcal/calibrate/cost_study.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "rockcal/calibrate/run_cache.hpp"
#include "rockcal/calibrate/studies.hpp"
#include "rockcal/db/run_store.hpp"
#include "temporary_store.hpp"

namespace rockcal::calibrate {
namespace {

TEST(CostStudy, DeviationsAreFromEachKnobsSlowestSettingAndTheBasePointRunsOnce) {
  const rockcal::testing::TemporaryStore db("cost");
  Scene base = sensitivity_base();
  base.specimen.width_over_d = 6;
  CostOptions o;
  o.velocity_factors = {1, 2};
  o.w_over_d = {5, 6};
  o.realisations = {1, 2};
  o.density_scaling = {1, 4};
  o.base_realisations = 2;
  const std::vector<CostRow> rows = run_cost_study("cost", base, o, db.path(), 2, true);
  ASSERT_EQ(rows.size(), 8u);
  // Distinct scenes: base, 2x velocity, w/d 5, density 4: 4 x 2 seeds x 2 tests; the realisation
  // knob reuses the base point's two seeds.
  EXPECT_EQ(db::RunStore(db.path()).run_count(), 16);

  // The reference of each knob deviates by nothing; the knob's settings are its own runs.
  const auto row = [&](const std::string& knob, double value) -> const CostRow& {
    for (const CostRow& r : rows)
      if (r.knob == knob && r.value == value) return r;
    throw std::runtime_error("no row " + knob);
  };
  EXPECT_TRUE(row("loading_velocity", 1).reference);
  EXPECT_TRUE(row("width_over_d", 6).reference);
  EXPECT_TRUE(row("density_scaling", 1).reference);
  EXPECT_TRUE(row("realisations", 2).reference);
  for (const CostRow& r : rows)
    if (r.reference) {
      ASSERT_TRUE(r.max_abs_deviation_percent.has_value()) << r.knob;
      EXPECT_EQ(*r.max_abs_deviation_percent, 0.0) << r.knob;
    }
  // The base point is the same runs under every knob.
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(row("loading_velocity", 1).mean[k].has_value());
    EXPECT_EQ(*row("loading_velocity", 1).mean[k], *row("width_over_d", 6).mean[k]);
    EXPECT_EQ(*row("loading_velocity", 1).mean[k], *row("realisations", 2).mean[k]);
  }
  // A deviation is the setting's mean against the reference's, recomputed from its own runs:
  // the UCS of seed 1 alone against the mean of seeds 1 and 2.
  std::vector<Scene> seeds(2, base);
  seeds[0].specimen.seed = 1;
  seeds[1].specimen.seed = 2;
  const auto done = run_batch(seeds, "", 2, "check", true);
  const double ucs1 = *stored_value(done[0].runs[0].record, "UCS_MPa");
  const double ucs2 = *stored_value(done[1].runs[0].record, "UCS_MPa");
  ASSERT_TRUE(row("realisations", 1).deviation_percent[0].has_value());
  EXPECT_NEAR(*row("realisations", 1).deviation_percent[0],
              100 * (ucs1 - (ucs1 + ucs2) / 2) / ((ucs1 + ucs2) / 2), 1e-9);
  EXPECT_GT(std::abs(*row("realisations", 1).deviation_percent[0]), 1e-6);  // seeds differ
  // Faster loading moves the UCS (a rate effect) and costs fewer steps, so less time; each
  // setting's time is what its 2 x 2 runs took.
  ASSERT_TRUE(row("loading_velocity", 2).deviation_percent[0].has_value());
  EXPECT_GT(std::abs(*row("loading_velocity", 2).deviation_percent[0]), 0.1);
  for (const CostRow& r : rows) {
    EXPECT_GT(r.cpu_seconds, 0.0) << r.knob;
    EXPECT_EQ(r.runs, 2 * r.realisations) << r.knob;
  }
}

}  // namespace
}  // namespace rockcal::calibrate

namespace rockcal::calibrate {
namespace {

TEST(Design, ALatinHypercubeFillsTheBoxItIsGivenOnePointPerStratum) {
  DesignRanges wide;
  wide.k_star.low = 1.2;
  wide.k_star.high = 8.0;
  const int count = 40;
  const std::vector<StudyPoint> points = design_points(sensitivity_base(), count, 7, wide);
  ASSERT_EQ(points.size(), std::size_t(count));
  // k* is linear over [1.2, 8]: each of the 40 strata holds exactly one point.
  std::vector<int> strata(count, 0);
  for (const StudyPoint& p : points) {
    const double k = p.scene.flat_joint.stiffness_ratio;
    ASSERT_GE(k, 1.2);
    ASSERT_LT(k, 8.0);
    ++strata[int((k - 1.2) / (8.0 - 1.2) * count)];
    // The other sides are the defaults, c/t on its log scale.
    const double ct = p.scene.flat_joint.cohesion / p.scene.flat_joint.tensile_strength;
    EXPECT_GE(ct, 1.0 - 1e-12);
    EXPECT_LE(ct, 20.0 + 1e-12);
  }
  EXPECT_EQ(std::count(strata.begin(), strata.end(), 1), count);
  // The default box names nothing; a moved side is in the study's name.
  EXPECT_EQ(DesignRanges{}.name_suffix(), "");
  EXPECT_EQ(wide.name_suffix(), "/k_star1.2-8");
  // The same seed and box give the same points; the default box is the one the shipped relations
  // were fitted on (k* 1.2-4).
  const std::vector<StudyPoint> again = design_points(sensitivity_base(), count, 7, wide);
  for (int i = 0; i < count; ++i)
    EXPECT_EQ(again[i].scene.flat_joint.stiffness_ratio,
              points[i].scene.flat_joint.stiffness_ratio);
  for (const StudyPoint& p : design_points(sensitivity_base(), count, 7)) {
    EXPECT_GE(p.scene.flat_joint.stiffness_ratio, 1.2);
    EXPECT_LT(p.scene.flat_joint.stiffness_ratio, 4.0);
  }
}

}  // namespace
}  // namespace rockcal::calibrate
