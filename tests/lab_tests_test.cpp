// The lab-test table and what is driven by it: names, keys, the batch order, and the one rule for
// which runs give lab values.
#include "rockcal/solver/lab_tests.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>

#include "../calibrate/src/batch_internal.hpp"
#include "rockcal/calibrate/calibration.hpp"
#include "rockcal/calibrate/lab_values.hpp"
#include "rockcal/calibrate/regression_data.hpp"
#include "rockcal/calibrate/run_cache.hpp"
#include "rockcal/calibrate/scene.hpp"
#include "rockcal/db/run_store.hpp"
#include "temporary_store.hpp"

namespace rockcal::calibrate {
namespace {

using solver::LabTestKind;

TEST(LabTests, EveryKindHasOneEntryWithAUniqueNameAndAProtocol) {
  std::set<std::string> names;
  std::set<int> kinds;
  for (const solver::LabTestInfo& t : solver::lab_tests()) {
    EXPECT_TRUE(names.insert(t.name).second) << t.name;
    EXPECT_TRUE(kinds.insert(int(t.kind)).second) << t.name;
    EXPECT_EQ(solver::find_lab_test(t.name), &t);
    EXPECT_EQ(&solver::lab_test(t.kind), &t);
    EXPECT_NE(t.make_protocol, nullptr);
    EXPECT_GT(t.relative_cost, 0.0);
    EXPECT_GT(t.quasi_static_ratio, 0.0);
  }
  EXPECT_EQ(solver::find_lab_test("shear"), nullptr);
  EXPECT_EQ(solver::lab_test_names(), "ucs, tension, brazilian, biaxial, direct_shear");
}

TEST(LabTests, TheRunKeyHashesTheTestsNameNotItsNumber) {
  // A stored run is found by its test's name, so reordering the enum cannot move a key.
  Scene s;
  for (const solver::LabTestInfo& t : solver::lab_tests()) {
    s.loading.kind = t.kind;
    const std::string text = canonical_inputs(s);
    EXPECT_NE(text.find("\ntest " + std::string(t.name) + " "), std::string::npos) << text;
  }
  EXPECT_NE(lab_run_key(s, LabTestKind::kUniaxialCompression),
            lab_run_key(s, LabTestKind::kDirectTension));
}

TEST(LabTests, ABatchHandsOutTheCostlyTestsFirstAndTheOddOnesAlone) {
  // 3 scenes of UCS + tension on 2 workers: UCS 0 and 1 first, then the three tension tests,
  // then UCS 2 alone on every core.
  const std::vector<BatchTests> tests(3, property_tests());
  const std::vector<detail::BatchJob> jobs = detail::batch_jobs(tests, 2);
  ASSERT_EQ(jobs.size(), 6u);
  const std::pair<std::size_t, LabTestKind> order[] = {
      {0, LabTestKind::kUniaxialCompression}, {1, LabTestKind::kUniaxialCompression},
      {0, LabTestKind::kDirectTension},       {1, LabTestKind::kDirectTension},
      {2, LabTestKind::kDirectTension},       {2, LabTestKind::kUniaxialCompression}};
  for (std::size_t n = 0; n < jobs.size(); ++n) {
    EXPECT_EQ(jobs[n].scene, order[n].first) << n;
    EXPECT_EQ(jobs[n].kind, order[n].second) << n;
    EXPECT_EQ(jobs[n].alone, n == 5) << n;
    EXPECT_EQ(tests[jobs[n].scene][jobs[n].test], jobs[n].kind) << n;
  }
  // Scenes that ask for one test each get only that one.
  const std::vector<BatchTests> tension_only(4, BatchTests{LabTestKind::kDirectTension});
  for (const detail::BatchJob& job : detail::batch_jobs(tension_only, 2)) EXPECT_FALSE(job.alone);
}

LabRun run_of(LabTestKind kind, const std::string& status,
              const std::map<std::string, double>& results) {
  LabRun r{kind, "", {}, false, false, {}, {}};
  r.record.status = status;
  r.record.results = results;
  return r;
}

TEST(LabTests, LabValuesCountQuasiStaticRunsOnly) {
  const LabValues both =
      lab_values({run_of(LabTestKind::kUniaxialCompression, "strain_limit",
                         {{"UCS_MPa", 50.0}, {"E_GPa", 20.0}, {"nu", 0.21}, {"TS_MPa", 99.0}}),
                  run_of(LabTestKind::kDirectTension, "completed", {{"TS_MPa", 5.0}})});
  ASSERT_TRUE(both[0] && both[1] && both[2] && both[3]);
  EXPECT_EQ(*both[0], 50.0);
  EXPECT_EQ(*both[1], 5.0);  // from the tension test, never a UCS run's stray number
  EXPECT_EQ(*both[3], 0.21);
  // A dynamic response is measured but is no lab value; a NaN is no number.
  const LabValues dynamic =
      lab_values({run_of(LabTestKind::kUniaxialCompression, "dynamic", {{"UCS_MPa", 60.0}}),
                  run_of(LabTestKind::kDirectTension, "completed", {{"TS_MPa", NAN}})});
  for (const auto& v : dynamic) EXPECT_FALSE(v.has_value());
}

TEST(LabTests, ABrazilianTargetReadsTheBtsOfDiscsThatSplitAlongTheirDiameter) {
  const Properties bts = calibrated_properties(LabTestKind::kBrazilian);
  EXPECT_STREQ(bts[1].name, "BTS");
  EXPECT_EQ(property_tests(bts),
            (BatchTests{LabTestKind::kUniaxialCompression, LabTestKind::kBrazilian}));
  const LabRun ucs = run_of(LabTestKind::kUniaxialCompression, "completed",
                            {{"UCS_MPa", 50.0}, {"E_GPa", 20.0}, {"nu", 0.21}});
  const LabRun tension = run_of(LabTestKind::kDirectTension, "completed", {{"TS_MPa", 5.0}});
  const LabRun split =
      run_of(LabTestKind::kBrazilian, "completed", {{"BTS_MPa", 3.5}, {"central_split", 1.0}});
  const LabRun chord =
      run_of(LabTestKind::kBrazilian, "completed", {{"BTS_MPa", 2.0}, {"central_split", 0.0}});
  const LabValues valid = lab_values({ucs, tension, split}, bts);
  ASSERT_TRUE(valid[1]);
  EXPECT_EQ(*valid[1], 3.5);  // the disc's, not direct tension's
  EXPECT_EQ(*valid[0], 50.0);
  EXPECT_FALSE(lab_values({ucs, chord}, bts)[1]);  // no central split: no BTS
  EXPECT_FALSE(lab_values({ucs, run_of(LabTestKind::kBrazilian, "completed", {{"BTS_MPa", 3.5}})},
                          bts)[1]);                       // a run that does not say where it split
  EXPECT_EQ(*lab_values({ucs, tension, split})[1], 5.0);  // by default TS is direct tension's
  EXPECT_THROW(calibrated_properties(LabTestKind::kBiaxial), std::invalid_argument);
}

TEST(LabTests, ACalibrationAgainstABtsInvertsTheBrazilianRelation) {
  regress::Relations r = regress::paper_relations();
  EXPECT_THROW(relations_for(r, LabTestKind::kBrazilian), std::invalid_argument);
  EXPECT_EQ(relations_for(r, LabTestKind::kDirectTension).tensile.coefficients,
            r.tensile.coefficients);
  r.brazilian = {"log_linear", {-0.16, 0.61}};
  const regress::Relations bts = relations_for(r, LabTestKind::kBrazilian);
  EXPECT_EQ(bts.tensile.coefficients, r.brazilian.coefficients);
  EXPECT_EQ(bts.ucs.coefficients, r.ucs.coefficients);
  // TS = t (a ln k* + b): the same micro-parameters predict the relation's BTS.
  const regress::MicroParameters m{2.0, 20.0, 10.0, 50.0};
  EXPECT_NEAR(regress::predict(bts, m, 35.0).ts_MPa, 10.0 * (-0.16 * std::log(2.0) + 0.61), 1e-12);
}

TEST(LabTests, RunsStoredBeforeTheTableAreReadAsBefore) {
  // A build before the lab-test table hashed the test's number into the key and wrote it into
  // the inputs ("test 0"); its kind column already held the word. Such runs keep their keys
  // (each holds its build's code version, so no other build looks one up), and what reads a
  // study's runs reads them by kind and results: the relations' data from a study of old runs
  // are those of the same runs stored by this build.
  rockcal::testing::TemporaryStore tmp("old_keys");
  db::RunStore store(tmp.path());
  const std::map<std::string, double> micro = {
      {"k_star", 2.5}, {"E_star_GPa", 11.4}, {"t_MPa", 7.1}, {"c_MPa", 28.2}, {"phi_b_deg", 25.0}};
  Scene scene;
  auto add = [&](long study, std::string key, LabTestKind kind, const std::string& inputs,
                 std::map<std::string, double> results) {
    db::RunRecord r;
    r.key = std::move(key);
    r.kind = solver::lab_test(kind).name;
    r.inputs = inputs;
    r.seed = 1;
    r.code_version = "0.1.0-old";
    r.host = "here";
    r.status = "completed";
    r.steps = 1000;
    r.results = micro;
    r.results.insert(results.begin(), results.end());
    ASSERT_TRUE(store.insert(r));
    store.add_to_study(study, r.key);
  };
  const std::map<std::string, double> ucs = {{"UCS_MPa", 50.2}, {"E_GPa", 11.0}, {"nu", 0.2}};
  const std::map<std::string, double> tension = {{"TS_MPa", 4.1}};
  const long old_study = store.create_study("sweep/old", "");
  add(old_study, "old-ucs", LabTestKind::kUniaxialCompression, "[test]\ntest 0\n", ucs);
  add(old_study, "old-tension", LabTestKind::kDirectTension, "[test]\ntest 1\n", tension);
  const long new_study = store.create_study("sweep/new", "");
  add(new_study, lab_run_key(scene, LabTestKind::kUniaxialCompression),
      LabTestKind::kUniaxialCompression, canonical_inputs(scene), ucs);
  add(new_study, lab_run_key(scene, LabTestKind::kDirectTension), LabTestKind::kDirectTension,
      canonical_inputs(scene), tension);
  EXPECT_NE(lab_run_key(scene, LabTestKind::kUniaxialCompression), "old-ucs");

  const RegressionData old_data = regression_data(store, old_study);
  const RegressionData new_data = regression_data(store, new_study);
  EXPECT_EQ(old_data.lab_values, 2);
  EXPECT_EQ(old_data.skipped, 0);
  for (std::size_t r = 0; r < old_data.relations.size(); ++r) {
    EXPECT_EQ(old_data.relations[r].x, new_data.relations[r].x) << "relation " << r;
    EXPECT_EQ(old_data.relations[r].y, new_data.relations[r].y) << "relation " << r;
  }
  ASSERT_EQ(old_data.relations[2].y.size(), 1u);  // TS/t from the old tension run
  EXPECT_DOUBLE_EQ(old_data.relations[2].y[0], 4.1 / 7.1);
  ASSERT_EQ(old_data.relations[3].y.size(), 1u);  // UCS/c from the old UCS run
  EXPECT_DOUBLE_EQ(old_data.relations[3].y[0], 50.2 / 28.2);
}

}  // namespace
}  // namespace rockcal::calibrate
