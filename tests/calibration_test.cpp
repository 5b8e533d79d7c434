// The calibration loop on tiny specimens: it must find micro-parameters that reproduce a target
// the solver itself produced (so the answer exists), within its tolerance and budget, and say
// when it cannot.
#include "rockcal/calibrate/calibration.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "rockcal/calibrate/run_cache.hpp"
#include "rockcal/db/run_store.hpp"
#include "temporary_store.hpp"

namespace rockcal::calibrate {
namespace {

Rock tiny_rock() {
  Rock r;
  r.name = "synthetic";
  r.width_over_d = 8;
  r.realisations = 2;  // minimum batch: 2 UCS + 10 tension tests
  r.tolerance = 0.03;
  r.budget_runs = 40;
  r.budget_minutes = 10;
  r.phi_b_deg = 35;
  return r;
}

// A calibration of `rock` with the thesis' relations on the 2-worker pool, quiet, no store.
CalibrationRequest tiny_request(const Rock& rock) {
  CalibrationRequest req;
  req.rock = rock;
  req.relations = regress::paper_relations();
  req.workers = 2;
  req.progress = false;
  return req;
}

// The mean UCS, TS, E, nu the solver gives for `micro` on `count` seeds from `first`.
regress::MacroProperties solver_mean(const Rock& rock, const regress::MicroParameters& micro,
                                     std::uint64_t first, int count,
                                     std::array<std::vector<double>, 4>* values = nullptr) {
  std::vector<Scene> scenes;
  for (int s = 0; s < count; ++s)
    scenes.push_back(rock_scene(Scene{}, rock, micro, first + std::uint64_t(s)));
  const auto done = run_batch(scenes, "", 2, "target", true);
  regress::MacroProperties m;
  for (const SceneRuns& sr : done) {
    m.ucs_MPa += *stored_value(sr.runs[0].record, "UCS_MPa") / double(done.size());
    m.E_GPa += *stored_value(sr.runs[0].record, "E_GPa") / double(done.size());
    m.nu += *stored_value(sr.runs[0].record, "nu") / double(done.size());
    m.ts_MPa += *stored_value(sr.runs[1].record, "TS_MPa") / double(done.size());
    if (values) {
      (*values)[0].push_back(*stored_value(sr.runs[0].record, "UCS_MPa"));
      (*values)[1].push_back(*stored_value(sr.runs[1].record, "TS_MPa"));
      (*values)[2].push_back(*stored_value(sr.runs[0].record, "E_GPa"));
      (*values)[3].push_back(*stored_value(sr.runs[0].record, "nu"));
    }
  }
  return m;
}

std::array<double, 4> as_array(const regress::MacroProperties& m) {
  return {m.ucs_MPa, m.ts_MPa, m.E_GPa, m.nu};
}

TEST(Calibration, IntervalHoldsThePopulationMeanOfSpecimensItNeverRan) {
  // A synthetic rock: the solver's own mean on seeds 7001-7012 (never run by the calibration,
  // whose batches count up from 1). After the calibration, the accepted micro-parameters on 20
  // more seeds (8001-8020) give the population mean its 95 % interval must hold.
  Rock rock = tiny_rock();
  rock.tolerance = 0.1;
  rock.budget_runs = 400;
  // The minutes must not bind: a batch shrunk to fit the time left (a loaded machine) would not
  // be shrunk on the rerun below, whose runs are all reused.
  rock.budget_minutes = 120;
  const regress::MicroParameters truth{3.0, 30.0, 10.0, 40.0};
  rock.target = solver_mean(rock, truth, 7001, 12);
  CalibrationRequest req = tiny_request(rock);
  const rockcal::testing::TemporaryStore store_file("calibration");
  const std::string& db = store_file.path();
  req.store_path = db;
  const CalibrationReport rep = calibrate_rock(req);
  ASSERT_EQ(rep.status, CalibrationStatus::kCalibrated) << rep.message;
  ASSERT_GE(rep.history.size(), 2u);  // a fresh batch checked the estimate
  EXPECT_TRUE(rep.held_out_agrees);
  // Fresh seeds at every batch, none used twice.
  std::vector<std::uint64_t> seeds;
  for (const auto& it : rep.history)
    seeds.insert(seeds.end(), it.verification.seeds.begin(), it.verification.seeds.end());
  std::sort(seeds.begin(), seeds.end());
  EXPECT_EQ(std::adjacent_find(seeds.begin(), seeds.end()), seeds.end());
  std::array<std::vector<double>, 4> fresh_values;
  const auto fresh = as_array(solver_mean(rock, rep.verification.micro, 8001, 20, &fresh_values));
  for (int k = 0; k < 4; ++k) {
    const PopulationEstimate& e = rep.population.estimate[k];
    // The 20-seed mean is itself an estimate of the population mean (its standard error is as
    // large as the calibration's at w/d 8), so it must lie inside the calibration's interval
    // widened by its own: the interval of the difference of the two means.
    const PropertyStats f = property_stats(1.0, fresh_values[k]);
    const double fresh_half = f.ci_high - f.mean;
    const double half = std::hypot(e.ci_high - e.mean, fresh_half);
    EXPECT_GE(fresh[k], e.mean - half) << kProperties[k].name;
    EXPECT_LE(fresh[k], e.mean + half) << kProperties[k].name;
    // Pinned down: the calibration's interval lies inside the tolerance band.
    const double t = as_array(rock.target)[k];
    EXPECT_GE(e.ci_low, t * (1 - rock.tolerance)) << kProperties[k].name;
    EXPECT_LE(e.ci_high, t * (1 + rock.tolerance)) << kProperties[k].name;
    // The estimate pools every specimen of its test from the batch it starts at (best_pool: the
    // suffix of batches with the narrowest interval), and the interval is inside the tolerance.
    int pooled = 0;
    for (const auto& it : rep.history)
      if (it.iteration >= e.first_batch) pooled += it.verification.properties[k].specimens;
    EXPECT_EQ(e.specimens, pooled) << kProperties[k].name;
    EXPECT_GE(e.specimens, (k == 1 ? rep.tension_tests : rep.ucs_tests) -
                               rep.history.front().verification.properties[k].specimens)
        << kProperties[k].name;
    EXPECT_TRUE(rep.population.pinned[k]) << kProperties[k].name;
  }
  {
    // Every run is in the store and in the calibration's study.
    db::RunStore store(db);
    const auto study = store.find_study(rep.study);
    ASSERT_TRUE(study.has_value());
    EXPECT_EQ(long(store.study_runs(*study).size()), store.run_count());
    EXPECT_EQ(store.run_count(), long(rep.runs));
    // The same request again reuses every run: same answer, nothing recomputed.
    const long runs = store.run_count();
    const CalibrationReport again = calibrate_rock(req);
    EXPECT_EQ(store.run_count(), runs);
    EXPECT_EQ(again.verification.micro.c_MPa, rep.verification.micro.c_MPa);
  }  // the store closes before store_file removes its files
}

TEST(Calibration, ABudgetThatCannotPinAPropertyDownSaysSo) {
  // One batch of 2 UCS tests on w/d 10 specimens (UCS scatters ~15 %): the estimates fall inside
  // a 50 % tolerance, the UCS interval (t quantile 12.7 for one degree of freedom) does not.
  Rock rock = tiny_rock();
  rock.tolerance = 0.5;
  rock.width_over_d = 10;
  rock.budget_runs = 12;  // one batch: 2 UCS + 10 tension tests
  rock.target = solver_mean(rock, {3.0, 30.0, 10.0, 40.0}, 7001, 6);
  CalibrationRequest req = tiny_request(rock);
  const CalibrationReport rep = calibrate_rock(req);
  EXPECT_EQ(rep.status, CalibrationStatus::kNotPinnedDown) << rep.message;
  EXPECT_EQ(rep.history.size(), 1u);
  EXPECT_EQ(rep.runs, 12);
  EXPECT_TRUE(rep.population.within);
  EXPECT_FALSE(rep.population.pinned[0]);
  // The message names the property and the interval it reached.
  EXPECT_NE(rep.message.find("UCS estimate"), std::string::npos) << rep.message;
  EXPECT_NE(rep.message.find("95 % interval"), std::string::npos) << rep.message;
}

TEST(Calibration, TheCorrectionLandsWhereTheDemIsTwiceAsSensitive) {
  // A DEM twice as sensitive as the relations: measured = T + 2 (predicted - 0.99 T), with
  // +-0.2 % specimen scatter. Specimens at two proposals (predicted T and 0.9 T) give the local
  // model's slope (about 2), and the correction from the second lands within 0.3 % of 0.99 T,
  // where the DEM meets the target; the ratio step (slope 1) would overshoot.
  const std::array<double, 4> target{100, 10, 50, 0.2};
  const double scatter[] = {-0.002, 0.0, 0.002};
  std::array<PopulationEstimate, 4> estimate;
  std::array<double, 4> now{};
  for (int k = 0; k < 4; ++k) {
    const auto dem = [&](double u) { return target[k] + 2 * (u - 0.99 * target[k]); };
    std::vector<Observation> obs;
    for (double u : {target[k], 0.9 * target[k]})
      for (double e : scatter) obs.push_back({u, dem(u) * (1 + e)});
    now[k] = 0.9 * target[k];
    estimate[k] = pooled_estimate(obs, now[k]);
    EXPECT_NEAR(estimate[k].slope, 2.07, 0.1) << k;  // log(1.02 / 0.82) / log(1 / 0.9)
    // (The log-linear model carries a linear DEM with a curvature error of ~0.4 % over 10 %.)
    EXPECT_NEAR(estimate[k].mean / dem(now[k]), 1.0, 5e-3) << k;
  }
  const auto next = corrected_targets(target, now, estimate, target, {0.02, 0.02, 0.02, 0.02});
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(next[k] / (0.99 * target[k]), 1.0, 3e-3) << k;
  // A property within a quarter of the tolerance keeps the target its proposal was aimed at.
  std::array<PopulationEstimate, 4> settled = estimate;
  settled[3].mean = target[3] * 1.004;
  const std::array<double, 4> aimed{1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(corrected_targets(target, now, settled, aimed, {0.02, 0.02, 0.02, 0.02})[3],
                   4.0);
}

TEST(Calibration, PooledEstimateAtOneProposalIsTheStudentTMean) {
  const std::vector<Observation> obs{{5.0, 9.0}, {5.0, 10.0}, {5.0, 11.0}};
  const PopulationEstimate e = pooled_estimate(obs, 5.0);
  EXPECT_DOUBLE_EQ(e.mean, 10.0);
  EXPECT_NEAR(e.sd, 1.0, 1e-12);
  // On the log scale: mean exp(+-t se / mean), t = 4.303 at 2 dof, se = 1 / sqrt(3).
  EXPECT_NEAR(e.ci_high, 10.0 * std::exp(4.303 / std::sqrt(3.0) / 10.0), 1e-9);
  EXPECT_NEAR(e.ci_low, 10.0 * std::exp(-4.303 / std::sqrt(3.0) / 10.0), 1e-9);
  EXPECT_EQ(e.specimens, 3);
  // At another proposal, the same specimens carried by the ratio model (slope prior 1) and a
  // wider interval (the slope's uncertainty).
  const PopulationEstimate moved = pooled_estimate(obs, 5.5);
  EXPECT_NEAR(moved.mean, 11.0, 1e-9);
  EXPECT_GT(moved.ci_high - moved.mean, 1.1 * (e.ci_high - e.mean));
  // Specimens needed for a +-2 % interval at 10 % scatter: (t 0.1 / 0.02)^2, about 98.
  const int n = specimens_needed(0.10, 0.02, 2);
  EXPECT_GE(n, 97);
  EXPECT_LE(n, 100);
  // Specimens carried from another proposal: more are needed than the plain COV says, since the
  // slope's share of the error only dilutes.
  PopulationEstimate carried = e;
  carried.standard_error = 2 * e.standard_error;
  EXPECT_GT(more_specimens_needed(carried, 0.05), more_specimens_needed(e, 0.05));
  EXPECT_EQ(more_specimens_needed(e, 1.0), 0);
  // The plan asks for more of the test whose property is not pinned down.
  PopulationReport r;
  r.estimate[1].mean = 10, r.estimate[1].sd = 1.0;  // TS: 10 % scatter, on target
  r.estimate[1].specimens = 12, r.estimate[1].standard_error = 1.0 / std::sqrt(12.0);
  for (int k : {0, 2, 3}) r.pinned[k] = true;
  const BatchPlan plan = plan_batch(r, false, {0.02, 0.02, 0.02, 0.02}, {2, 6});
  EXPECT_EQ(plan.ucs, 2);
  EXPECT_GE(plan.tension, 80);
  EXPECT_EQ(plan_batch(r, true, {0.02, 0.02, 0.02, 0.02}, {2, 6}).tension, 6);
}

TEST(Calibration, APinnedTensileStrengthKeepsOnlyTheHeldOutShareOfTensionTests) {
  // UCS at 8 % scatter on 6 specimens is far from a +-2 % interval; TS is pinned and on target:
  // the batch asks for UCS tests and one tension test per minimum UCS test (the held-out check),
  // not the minimum's five per UCS test.
  PopulationReport r;
  r.estimate[0].mean = 100, r.estimate[0].sd = 8.0, r.estimate[0].specimens = 6;
  r.estimate[0].standard_error = 8.0 / std::sqrt(6.0);
  r.estimate[1].mean = 10, r.estimate[1].sd = 0.5, r.estimate[1].specimens = 60;
  r.estimate[1].standard_error = 0.5 / std::sqrt(60.0);
  r.estimate[1].ci_low = 9.87, r.estimate[1].ci_high = 10.13;
  r.relative_error = {0.0, 0.001, 0.0, 0.0};
  for (int k : {1, 2, 3}) r.pinned[k] = true;
  const BatchPlan plan = plan_batch(r, false, {0.02, 0.02, 0.02, 0.02}, {2, 10});
  EXPECT_GT(plan.ucs, 30);
  EXPECT_EQ(plan.tension, 2);
  // An offset beyond a quarter of the tolerance is corrected, so the tension tests come back.
  r.relative_error[1] = 0.008;
  EXPECT_EQ(plan_batch(r, false, {0.02, 0.02, 0.02, 0.02}, {2, 10}).tension, 10);
}

TEST(Calibration, ABatchThatDoesNotFitIsCutWhereItNarrowsTheWidestInterval) {
  // A cost model of 40 s per UCS test and 5 s per tension test, 200 s available.
  const auto fits = [](const BatchPlan& p) { return 40.0 * p.ucs + 5.0 * p.tension <= 200.0; };
  const auto estimate = [](double cov, int n) {
    PopulationEstimate e;
    e.mean = 100, e.sd = 100 * cov, e.specimens = n;
    e.standard_error = e.sd / std::sqrt(double(n));
    return e;
  };
  const std::array<double, 4> tol{0.03, 0.03, 0.03, 0.03};
  const BatchPlan minimum{2, 10};
  PopulationReport r;
  // UCS binds (6 specimens at 7 %), TS pinned: the time goes to UCS tests.
  r.estimate = {estimate(0.07, 6), estimate(0.07, 60), estimate(0.01, 6), estimate(0.02, 6)};
  const BatchPlan ucs_bound = fit_batch(r, tol, {20, 2}, minimum, fits);
  EXPECT_EQ(ucs_bound.ucs, 4);
  EXPECT_EQ(ucs_bound.tension, 2);
  // TS binds (10 specimens), UCS, E and nu pinned: the minimum's UCS tests, the rest tension.
  r.estimate = {estimate(0.02, 40), estimate(0.07, 10), estimate(0.01, 40), estimate(0.01, 40)};
  const BatchPlan ts_bound = fit_batch(r, tol, {2, 80}, minimum, fits);
  EXPECT_EQ(ts_bound.ucs, 2);
  EXPECT_EQ(ts_bound.tension, 24);
  // Both wide: neither extreme. Shrinking the UCS tests first gave 2 + 24 here.
  r.estimate = {estimate(0.07, 4), estimate(0.07, 20), estimate(0.01, 4), estimate(0.02, 4)};
  const BatchPlan both = fit_batch(r, tol, {39, 94}, minimum, fits);
  EXPECT_TRUE(fits(both));
  EXPECT_GT(both.ucs, 2);
  EXPECT_GE(both.tension, 10);
  // Nothing above the minimum fits: the minimum.
  const auto tight = [](const BatchPlan& p) { return p.ucs <= 2 && p.tension <= 10; };
  const BatchPlan least = fit_batch(r, tol, {39, 94}, minimum, tight);
  EXPECT_EQ(least.ucs, 2);
  EXPECT_EQ(least.tension, 10);
}

TEST(Calibration, AnOffsetAboveAQuarterOfTheToleranceIsCorrectedOnceItHasAnInterval) {
  // The pooled estimate is the best guess whether or not its interval still holds the target:
  // +0.6 % with an interval of [-1.1, +2.3] % is corrected at a 2 % tolerance, +0.4 % is not, and
  // without an interval (2 specimens) only an offset beyond the tolerance is.
  PopulationReport r;
  r.target = {100, 10, 50, 0.25};
  const auto set = [&](double error, double low, double high) {
    r.relative_error[1] = error;
    r.estimate[1].ci_low = 10 * (1 + low);
    r.estimate[1].ci_high = 10 * (1 + high);
  };
  set(0.006, -0.011, 0.023);
  EXPECT_TRUE(needs_correction(r, 1, 0.02));
  set(0.004, -0.013, 0.021);
  EXPECT_FALSE(needs_correction(r, 1, 0.02));
  set(0.015, NAN, NAN);
  EXPECT_FALSE(needs_correction(r, 1, 0.02));
  set(0.025, NAN, NAN);
  EXPECT_TRUE(needs_correction(r, 1, 0.02));
  set(-0.006, -0.023, 0.011);
  EXPECT_TRUE(needs_correction(r, 1, 0.02));
}

TEST(Calibration, ThePoolIsNotChosenByItsOwnLuckyScatter) {
  // Six batches of 10 at one proposal (nothing carried) scattering 5 %, then a batch of 10 that
  // scatters 0.5 % around +2 %: judged by its own scatter the last batch alone has the narrower
  // interval, but at the pool's scatter 70 specimens beat 10, so every one is kept.
  std::vector<Observation> obs;
  for (int b = 1; b <= 6; ++b)
    for (int i = 0; i < 10; ++i)
      obs.push_back({10.0, 10.0 * (1.0 + 0.05 * ((i % 5) - 2) / 1.58), b});
  for (int i = 0; i < 10; ++i)
    obs.push_back({10.0, 10.2 * (1.0 + 0.005 * ((i % 5) - 2) / 1.58), 7});
  const std::vector<Observation> last(obs.end() - 10, obs.end());
  const PopulationEstimate alone = pooled_estimate(last, 10.0, 0.3);
  const PopulationEstimate all = pooled_estimate(obs, 10.0, 0.3);
  ASSERT_LT(alone.ci_high - alone.ci_low, all.ci_high - all.ci_low);  // the trap is set
  const PopulationEstimate chosen = best_pool(obs, 10.0, 0.3);
  EXPECT_EQ(chosen.specimens, 70);
  EXPECT_EQ(chosen.first_batch, 1);
  EXPECT_NEAR(chosen.mean, all.mean, 1e-12);
  // Specimens carried from far proposals (x = log 2) with a loose slope are still dropped once
  // enough ran near the current one.
  std::vector<Observation> far;
  for (int i = 0; i < 20; ++i) far.push_back({20.0, 10.0 * (1.0 + 0.05 * ((i % 5) - 2) / 1.58), 1});
  for (int i = 0; i < 40; ++i) far.push_back({10.0, 10.0 * (1.0 + 0.05 * ((i % 5) - 2) / 1.58), 2});
  EXPECT_EQ(best_pool(far, 10.0, 0.5).first_batch, 2);
}

TEST(Calibration, UnreachableTargetStopsBeforeAnyRun) {
  Rock rock = tiny_rock();
  rock.target = {200.0, 1.0, 30.0, 0.45};  // UCS/TS 200 and nu 0.45: beyond the relations
  CalibrationRequest req;
  req.rock = rock;
  req.relations = regress::paper_relations();
  req.progress = false;
  const CalibrationReport rep = calibrate_rock(req);
  EXPECT_EQ(rep.status, CalibrationStatus::kUnreachable);
  EXPECT_TRUE(rep.history.empty());
  EXPECT_EQ(rep.runs, 0);
  EXPECT_FALSE(rep.message.empty());
  // No proposal ran: nothing is said to extrapolate.
  req.relations.design.k_star = {1.2, 1.3};
  EXPECT_TRUE(nlohmann::json::parse(report_json(req, rep))["relations_extrapolate"].empty());
  // The rock's laboratory Mohr-Coulomb parameters are reported when given, never invented.
  EXPECT_FALSE(nlohmann::json::parse(report_json(req, rep)).contains("laboratory"));
  req.rock.cohesion_MPa = 30.0;
  req.rock.friction_angle_deg = 50.0;
  const nlohmann::json lab = nlohmann::json::parse(report_json(req, rep))["laboratory"];
  EXPECT_EQ(lab["cohesion_MPa"], 30.0);
  EXPECT_EQ(lab["friction_angle_deg"], 50.0);
}

TEST(Calibration, ABudgetEndingOnACorrectionGivesTheCorrectedProposalUntested) {
  // A synthetic target (the solver's mean at `truth` on seeds 7001-7012) and a budget of one
  // batch: the relations' first proposal misses it, the estimate calls for a correction, and the
  // budget ends. The reported proposal is the corrected one, said to be untested, never
  // `calibrated`; run on fresh seeds it lands nearer the target than the proposal the batch ran.
  Rock rock = tiny_rock();
  const regress::MicroParameters truth{3.0, 30.0, 10.0, 40.0};
  rock.target = solver_mean(rock, truth, 7001, 12);
  rock.budget_runs = 12;  // one batch
  CalibrationRequest req = tiny_request(rock);
  // A box its k* lies above (the paper relations carry none): the report lists it. The box
  // decides no step, so the calibration is the one it would be without it.
  req.relations.design.k_star = {1.2, 2.0};
  const CalibrationReport rep = calibrate_rock(req);
  ASSERT_EQ(rep.history.size(), 1u);
  ASSERT_TRUE(rep.untested_correction) << rep.history.front().decision;
  const nlohmann::json report = nlohmann::json::parse(report_json(req, rep));
  ASSERT_EQ(report["relations_extrapolate"].size(), 1u) << report["relations_extrapolate"];
  EXPECT_EQ(report["relations_extrapolate"][0].get<std::string>().rfind("k* = ", 0), 0u);
  EXPECT_EQ(rep.status, CalibrationStatus::kNotPinnedDown) << rep.message;
  EXPECT_NE(rep.message.find("ran no batch"), std::string::npos) << rep.message;
  EXPECT_FALSE(rep.last_run_micro.c_MPa == rep.verification.micro.c_MPa &&
               rep.last_run_micro.t_MPa == rep.verification.micro.t_MPa &&
               rep.last_run_micro.k_star == rep.verification.micro.k_star &&
               rep.last_run_micro.E_star_GPa == rep.verification.micro.E_star_GPa);
  EXPECT_EQ(rep.history.front().verification.micro.c_MPa, rep.last_run_micro.c_MPa);
  // The worst property of the batch, on 12 fresh seeds at each proposal.
  const auto& batch = rep.history.front().estimate;
  int worst = 0;
  for (int k = 1; k < 4; ++k)
    if (std::fabs(batch.relative_error[k]) > std::fabs(batch.relative_error[worst])) worst = k;
  ASSERT_GT(std::fabs(batch.relative_error[worst]), rock.tolerance) << "nothing to correct";
  const auto target = as_array(rock.target);
  const double before =
      as_array(solver_mean(rock, rep.last_run_micro, 9001, 12))[worst] / target[worst] - 1;
  const double after =
      as_array(solver_mean(rock, rep.verification.micro, 9001, 12))[worst] / target[worst] - 1;
  std::printf(
      "property %d: batch %+.2f %%, fresh at the run proposal %+.2f %%, at the corrected "
      "one %+.2f %%\n",
      worst, 100 * batch.relative_error[worst], 100 * before, 100 * after);
  EXPECT_LT(std::fabs(after), 0.5 * std::fabs(before));
}

TEST(Calibration, PropertyStatsUseStudentT) {
  const PropertyStats p = property_stats(10.0, {9.0, 10.0, 11.0});
  EXPECT_DOUBLE_EQ(p.mean, 10.0);
  EXPECT_NEAR(p.cov, 0.1, 1e-12);
  EXPECT_NEAR(p.ci_high, 10.0 * std::exp(4.303 / std::sqrt(3.0) / 10.0), 1e-9);
  EXPECT_DOUBLE_EQ(p.relative_error, 0.0);
}

TEST(Calibration, NoIntervalFromFewerThanThreeSpecimensAndNoneBelowZero) {
  // Two specimens: the t quantile is 12.7 and the scatter one difference; one has no scatter.
  for (const std::vector<double>& v : {std::vector<double>{9.0, 11.0}, std::vector<double>{9.0}}) {
    const PropertyStats p = property_stats(10.0, v);
    EXPECT_TRUE(std::isnan(p.ci_low) && std::isnan(p.ci_high)) << v.size();
    EXPECT_EQ(relative_interval_text(p.ci_low, p.ci_high, 10.0, p.specimens),
              "no interval (" + std::to_string(v.size()) + " specimen" +
                  (v.size() == 1 ? "" : "s") + ", 3 needed)");
  }
  const PopulationEstimate two = pooled_estimate({{5.0, 9.0}, {5.0, 11.0}}, 5.0);
  EXPECT_TRUE(std::isnan(two.ci_low));
  // A wide scatter: the symmetric Student t interval would reach -12.4 MPa; the log-scale one
  // stays positive and still holds the mean.
  const PropertyStats wide = property_stats(10.0, {1.0, 10.0, 19.0});
  EXPECT_NEAR(wide.mean - 4.303 * 9.0 / std::sqrt(3.0), -12.36, 0.01);
  EXPECT_GT(wide.ci_low, 0.0);
  EXPECT_NEAR(wide.ci_low, 10.0 * std::exp(-4.303 * 9.0 / std::sqrt(3.0) / 10.0), 1e-9);
  EXPECT_LT(wide.ci_low, wide.mean);
  EXPECT_GT(wide.ci_high, wide.mean);
}

}  // namespace
}  // namespace rockcal::calibrate
