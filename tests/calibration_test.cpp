// The calibration loop on tiny specimens: it must find micro-parameters that reproduce a target
// the solver itself produced (so the answer exists), within its tolerance and budget, and say
// when it cannot.
#include "rockcal/calibrate/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "rockcal/calibrate/run_cache.hpp"
#include "rockcal/db/run_store.hpp"
#include "temporary_store.hpp"

namespace rockcal::calibrate {
namespace {

Rock tiny_rock() {
  Rock r;
  r.name = "synthetic";
  r.width_over_d = 8;
  r.realisations = 2;
  r.tolerance = 0.03;
  r.budget_runs = 40;
  r.budget_minutes = 10;
  r.phi_b_deg = 35;
  return r;
}

// The mean UCS, TS, E, nu the solver gives for `micro` on the rock's calibration seeds.
regress::MacroProperties solver_target(const Rock& rock, const regress::MicroParameters& micro) {
  std::vector<Scene> scenes;
  for (int s = 1; s <= rock.realisations; ++s)
    scenes.push_back(rock_scene(Scene{}, rock, micro, std::uint64_t(s)));
  const auto done = run_batch(scenes, "", 2, "target", true);
  regress::MacroProperties m;
  for (const SceneRuns& sr : done) {
    m.ucs_MPa += *stored_value(sr.runs[0].record, "UCS_MPa") / double(done.size());
    m.E_GPa += *stored_value(sr.runs[0].record, "E_GPa") / double(done.size());
    m.nu += *stored_value(sr.runs[0].record, "nu") / double(done.size());
    m.ts_MPa += *stored_value(sr.runs[1].record, "TS_MPa") / double(done.size());
  }
  return m;
}

TEST(Calibration, ConvergesOnATargetTheSolverMade) {
  Rock rock = tiny_rock();
  const regress::MicroParameters truth{3.0, 30.0, 10.0, 40.0};
  rock.target = solver_target(rock, truth);
  CalibrationRequest req;
  req.rock = rock;
  req.relations = regress::paper_relations();
  req.workers = 2;
  req.progress = false;
  const rockcal::testing::TemporaryStore store_file("calibration");
  const std::string& db = store_file.path();
  req.store_path = db;
  const CalibrationReport rep = calibrate_rock(req);
  ASSERT_EQ(rep.status, "calibrated") << rep.message;
  for (int k = 0; k < 4; ++k)
    EXPECT_LE(std::fabs(rep.verification.properties[k].relative_error), rock.tolerance)
        << kPropertyNames[k];
  EXPECT_LE(rep.runs, rock.budget_runs);
  EXPECT_GE(rep.history.size(), 1u);
  // The proposal's spread: one corrected proposal per realisation. The realisations differ, so
  // they spread; the accepted proposal met the mean, so it lies between them (within a 10 % slack:
  // the four parameters are inverted together).
  ASSERT_EQ(rep.per_realisation.size(), std::size_t(rock.realisations));
  const auto param = [](const regress::MicroParameters& m, int k) {
    return k == 0 ? m.k_star : k == 1 ? m.E_star_GPa : k == 2 ? m.t_MPa : m.c_MPa;
  };
  for (int k = 0; k < 4; ++k) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& m : rep.per_realisation)
      lo = std::min(lo, param(m, k)), hi = std::max(hi, param(m, k));
    const double accepted = param(rep.verification.micro, k);
    EXPECT_GT(rep.micro_cov[k], 0.0) << k;
    EXPECT_GE(accepted, 0.9 * lo) << k;
    EXPECT_LE(accepted, 1.1 * hi) << k;
  }
  {
    // Every run is in the store and in the calibration's study; the held-out seeds are fresh.
    db::RunStore store(db);
    const auto study = store.find_study(rep.study);
    ASSERT_TRUE(study.has_value());
    EXPECT_EQ(long(store.study_runs(*study).size()), store.run_count());
    for (auto s : rep.held_out.seeds)
      for (auto v : rep.verification.seeds) EXPECT_NE(s, v);
    // The same request again reuses every run: same answer, nothing recomputed.
    const long runs = store.run_count();
    const CalibrationReport again = calibrate_rock(req);
    EXPECT_EQ(store.run_count(), runs);
    EXPECT_EQ(again.verification.micro.c_MPa, rep.verification.micro.c_MPa);
  }  // the store closes before store_file removes its files
}

TEST(Calibration, SecantStepLandsWhereTheRatioStepOscillates) {
  // A DEM twice as sensitive as the relations: measured = T + 2 (predicted - 0.99 T). The ratio
  // step from (T, 1.02 T) goes to 0.980 T, measures -1.9 %, and the next ratio step overshoots to
  // +1.9 %; the secant through both lands on 0.99 T, where the measured value is the target.
  const std::array<double, 4> target{100, 10, 50, 0.2};
  const auto dem = [&](double u, int k) { return target[k] + 2 * (u - 0.99 * target[k]); };
  CorrectionPoint first{target, {}};
  for (int k = 0; k < 4; ++k) first.measured[k] = dem(first.predicted[k], k);
  const auto step1 = corrected_targets(target, first, std::nullopt, 0.02);
  CorrectionPoint second{step1, {}};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(step1[k], target[k] / 1.02, 1e-12);  // the ratio step
    second.measured[k] = dem(step1[k], k);
    EXPECT_NEAR(second.measured[k] / target[k] - 1, -0.0192, 1e-3);
  }
  const auto ratio_only = corrected_targets(target, second, std::nullopt, 0.02);
  const auto secant = corrected_targets(target, second, first, 0.02);
  for (int k = 0; k < 4; ++k) {
    EXPECT_GT(std::fabs(dem(ratio_only[k], k) / target[k] - 1), 0.018);  // oscillates
    EXPECT_NEAR(secant[k], 0.99 * target[k], 1e-9 * target[k]);
    EXPECT_NEAR(dem(secant[k], k), target[k], 1e-9 * target[k]);
  }
  // A move the seeds cannot resolve (below a quarter of the tolerance) keeps the ratio step.
  CorrectionPoint flat = second;
  for (int k = 0; k < 4; ++k) flat.measured[k] = first.measured[k] * (1 - 0.001);
  const auto kept = corrected_targets(target, flat, first, 0.02);
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(kept[k], target[k] * flat.predicted[k] / flat.measured[k], 1e-12 * target[k]);
}

TEST(Calibration, SettledPropertiesKeepTheirAimAndOnlyTheMissIsCorrected) {
  // UCS misses by +2.6 %; nu (-0.8 %), E and TS are within half the 2 % tolerance: they keep the
  // targets the proposal was inverted for, so the inversion moves c alone.
  const std::array<double, 4> aimed{40.0, 2.8, 12.5, 0.30}, corrected{39.0, 2.79, 12.49, 0.302};
  const std::array<double, 4> error{0.026, 0.001, 0.002, -0.008};
  const auto next = hold_settled(corrected, aimed, error, 0.02);
  EXPECT_DOUBLE_EQ(next[0], 39.0);
  for (int k = 1; k < 4; ++k) EXPECT_DOUBLE_EQ(next[k], aimed[k]);
  // Between half the tolerance and the tolerance a property is still corrected.
  EXPECT_DOUBLE_EQ(hold_settled(corrected, aimed, {0.026, 0.001, 0.002, -0.015}, 0.02)[3], 0.302);
  // With the relations, holding nu, E and TS keeps k*, E* and t where they were.
  const regress::Relations rel = regress::paper_relations();
  const regress::MacroProperties held{next[0], next[1], next[2], next[3]};
  const regress::MacroProperties before{aimed[0], aimed[1], aimed[2], aimed[3]};
  const auto a = regress::invert_nlopt(rel, before, 35.0).micro;
  const auto b = regress::invert_nlopt(rel, held, 35.0).micro;
  EXPECT_NEAR(b.k_star / a.k_star, 1.0, 1e-6);
  EXPECT_NEAR(b.E_star_GPa / a.E_star_GPa, 1.0, 1e-6);
  EXPECT_NEAR(b.t_MPa / a.t_MPa, 1.0, 1e-6);
  EXPECT_LT(b.c_MPa / a.c_MPa, 0.99);  // the UCS correction moved c
}

TEST(Calibration, UnreachableTargetStopsBeforeAnyRun) {
  Rock rock = tiny_rock();
  rock.target = {200.0, 1.0, 30.0, 0.45};  // UCS/TS 200 and nu 0.45: beyond the relations
  CalibrationRequest req;
  req.rock = rock;
  req.relations = regress::paper_relations();
  req.progress = false;
  const CalibrationReport rep = calibrate_rock(req);
  EXPECT_EQ(rep.status, "unreachable");
  EXPECT_TRUE(rep.history.empty());
  EXPECT_EQ(rep.runs, 0);
  EXPECT_FALSE(rep.message.empty());
}

TEST(Calibration, BudgetThatAllowsOneIterationReportsTheMiss) {
  Rock rock = tiny_rock();
  rock.target = {60.0, 5.0, 20.0, 0.2};
  rock.tolerance = 1e-4;  // unreachable precision with two realisations
  rock.budget_runs = 8;   // one verification (4 runs) + the held-out check (4 runs)
  CalibrationRequest req;
  req.rock = rock;
  req.relations = regress::paper_relations();
  req.workers = 2;
  req.progress = false;
  const CalibrationReport rep = calibrate_rock(req);
  EXPECT_EQ(rep.status, "tolerance_not_met");
  EXPECT_EQ(rep.history.size(), 1u);
  EXPECT_EQ(rep.runs, 8);
  EXPECT_NE(rep.message.find("missed by"), std::string::npos) << rep.message;
}

TEST(Calibration, PropertyStatsUseStudentT) {
  const PropertyStats p = property_stats(10.0, {9.0, 10.0, 11.0});
  EXPECT_DOUBLE_EQ(p.mean, 10.0);
  EXPECT_NEAR(p.cov, 0.1, 1e-12);
  EXPECT_NEAR(p.ci_high - p.mean, 4.303 * 1.0 / std::sqrt(3.0), 1e-9);
  EXPECT_DOUBLE_EQ(p.relative_error, 0.0);
}

}  // namespace
}  // namespace rockcal::calibrate
