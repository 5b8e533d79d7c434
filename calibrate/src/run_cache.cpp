#include "rockcal/calibrate/run_cache.hpp"

#include <omp.h>

#include <array>
#include <chrono>
#include <cstdio>

#include "batch_internal.hpp"
#include "rockcal/calibrate/cluster.hpp"
#include "rockcal_version.h"

namespace rockcal::calibrate {
namespace {

// The stored form of one lab test: scalar results, the curve, and what it ran on.
db::RunRecord to_record(const solver::LabResult& r, const solver::Specimen& sp, const Scene& scene,
                        const std::string& inputs) {
  db::RunRecord rec;
  rec.kind = kind_name(r.kind);
  rec.inputs = inputs;
  rec.seed = scene.specimen.seed;
  rec.code_version = ROCKCAL_VERSION;
  rec.status = solver::to_string(r.status);
  rec.wall_seconds = r.wall_seconds;  // the shared specimen's genesis is recorded separately
  rec.steps = r.steps;
  auto& v = rec.results;
  if (solver::measured(r.status)) {
    if (r.kind == solver::LabTestKind::kUniaxialCompression &&
        r.status == solver::RunStatus::kDynamic) {
      v["UCS_MPa"] = r.peak_stress / 1e6;  // the dynamic strength; E and nu are not measured
    } else if (r.kind == solver::LabTestKind::kUniaxialCompression) {
      v["UCS_MPa"] = r.peak_stress / 1e6;
      v["E_GPa"] = r.young_modulus / 1e9;
      v["nu"] = r.poisson_ratio;
      v["elastic_points"] = double(r.elastic_points);
      v["elastic_upper_stress_MPa"] = r.elastic_upper_stress / 1e6;
      v["E_isrm_tangent_GPa"] = r.young_modulus_isrm / 1e9;
      v["nu_isrm_tangent"] = r.poisson_ratio_isrm;
    } else {
      v["TS_MPa"] = r.peak_stress / 1e6;
    }
    v["peak_strain"] = r.peak_strain;
    v["transit_ratio"] = r.transit_ratio;
  }
  v["strain_rate_per_s"] = r.strain_rate;
  v["tensile_cracks"] = double(r.tensile_cracks);
  v["shear_cracks"] = double(r.shear_cracks);
  v["particles"] = double(sp.report.particle_count);
  v["flat_joints"] = double(sp.report.bond_count);
  v["porosity"] = sp.report.porosity;
  v["rattlers"] = double(sp.report.rattler_count);
  v["packing_stress_MPa"] = sp.report.packing_stress / 1e6;
  v["coordination_number"] = sp.report.coordination_number;
  v["timestep_s"] = r.timestep;
  v["genesis_seconds"] = sp.report.wall_seconds;
  // Inputs as columns too, so stored runs can be fitted directly (rockcal fit --study).
  v["k_star"] = scene.flat_joint.stiffness_ratio;
  v["E_star_GPa"] = scene.flat_joint.E_star / 1e9;
  v["t_MPa"] = scene.flat_joint.tensile_strength / 1e6;
  v["c_MPa"] = scene.flat_joint.cohesion / 1e6;
  v["phi_b_deg"] = scene.flat_joint.friction_angle * 180.0 / 3.141592653589793;
  v["width_over_d"] = scene.specimen.width_over_d;
  db::Curve c{"stress_strain",
              {"step", "axial_strain", "axial_stress_MPa", "lateral_strain", "broken_elements"},
              {}};
  for (const auto& p : r.curve)
    c.values.insert(c.values.end(), {double(p.step), p.axial_strain, p.axial_stress / 1e6,
                                     p.lateral_strain, double(p.broken_elements)});
  rec.curves.push_back(std::move(c));
  rec.message = r.message;
  return rec;
}

// The scene as one lab test of `kind` keys it: thread count and logging do not change the numbers,
// so they are not in the key.
Scene keyed_scene(const Scene& scene, solver::LabTestKind kind) {
  Scene keyed = scene;
  keyed.loading.kind = kind;
  keyed.run.threads = 1;
  keyed.run.progress = false;
  keyed.run.record_cracks = false;
  return keyed;
}

}  // namespace

std::string lab_run_key(const Scene& scene, solver::LabTestKind kind) {
  return db::run_key(canonical_inputs(keyed_scene(scene, kind)), scene.specimen.seed,
                     ROCKCAL_VERSION);
}

const char* kind_name(solver::LabTestKind k) {
  return k == solver::LabTestKind::kUniaxialCompression ? "ucs" : "tension";
}

SceneRuns run_scene_tests(const Scene& scene, const std::vector<solver::LabTestKind>& kinds,
                          db::RunStore* store) {
  SceneRuns out;
  auto specimen = [&]() -> const solver::Specimen& {
    if (!out.specimen)
      out.specimen = solver::generate_specimen(scene.specimen, scene.flat_joint, scene.run);
    return *out.specimen;
  };
  for (auto kind : kinds) {
    const Scene keyed = keyed_scene(scene, kind);
    const solver::LoadingOptions& loading = keyed.loading;
    const std::string inputs = scene_to_toml(keyed);
    LabRun run{kind, lab_run_key(scene, kind), {}, false, false, {}};
    auto compute = [&] {
      run.fresh = solver::run_lab_test(specimen(), scene.flat_joint, loading, scene.run);
      return to_record(*run.fresh, *out.specimen, scene, inputs);
    };
    try {
      run.record =
          store ? store->fetch_or_run(run.key, compute, &run.reused, &run.raced) : compute();
    } catch (const solver::GenesisError& e) {
      // No specimen, so no test: reported with its status, never stored as a run.
      run.record = {};
      run.record.kind = kind_name(kind);
      run.record.seed = scene.specimen.seed;
      run.record.status = "genesis_failed";
      run.record.message = e.what();
    }
    if (!store || run.record.status == "genesis_failed") run.record.key = run.key;
    out.runs.push_back(std::move(run));
  }
  return out;
}

std::vector<SceneRuns> run_batch(const std::vector<Scene>& scenes, const std::string& store_path,
                                 int workers, const std::string& label, bool quiet,
                                 const std::string& study) {
  if (Cluster::get().distributed())
    return detail::run_batch_distributed(scenes, store_path, label, quiet, study);
  // One job per lab test, UCS tests first: they are the long ones, so the tension tests fill the
  // gaps (3 specimens on 2 cores finish in ~2 UCS times instead of 2 UCS + 2 tension times). Each
  // job makes its own specimen (genesis is ~5 % of a UCS test).
  const solver::LabTestKind kinds[] = {solver::LabTestKind::kUniaxialCompression,
                                       solver::LabTestKind::kDirectTension};
  std::vector<std::pair<std::size_t, int>> jobs;
  for (int k = 0; k < 2; ++k)
    for (std::size_t j = 0; j < scenes.size(); ++j) jobs.emplace_back(j, k);
  std::vector<std::array<std::optional<SceneRuns>, 2>> parts(scenes.size());
  if (!store_path.empty()) {
    db::RunStore check(store_path);  // refuse a bad store before any work
    if (!study.empty()) check.create_study(study, "{}");
  }
  detail::BatchProgress progress(label, jobs.size(), quiet);
  const int threads = std::max(1, std::min<int>(workers, int(jobs.size())));
  // The UCS tests of the last round (3 specimens on 2 workers: the third) would run alone on one
  // core while the other finishes the short tension tests and then idles: give them every core
  // (results do not depend on the thread count, so the store key does not either).
  const std::size_t ucs_jobs = scenes.size();
  const std::size_t tail_from = ucs_jobs - ucs_jobs % std::size_t(threads);
  if (tail_from < ucs_jobs) omp_set_max_active_levels(2);
#pragma omp parallel num_threads(threads)
  {
    std::optional<db::RunStore> store;  // one connection per worker
    if (!store_path.empty()) store.emplace(store_path);
    const std::optional<long> study_id =
        store && !study.empty() ? store->find_study(study) : std::nullopt;
#pragma omp for schedule(dynamic, 1)
    for (std::size_t n = 0; n < jobs.size(); ++n) {
      const auto [j, k] = jobs[n];
      Scene scene = scenes[j];
      scene.run.threads = n >= tail_from && n < ucs_jobs ? threads : 1;  // else parallel runs
      scene.run.progress = false;
      SceneRuns part = run_scene_tests(scene, {kinds[k]}, store ? &*store : nullptr);
      if (study_id && part.runs.front().record.status != "genesis_failed")
        store->add_to_study(*study_id, part.runs.front().key);
      parts[j][k] = std::move(part);
#pragma omp critical(batch_progress)
      progress.finished_one();
    }
  }
  progress.end();
  std::vector<SceneRuns> out(scenes.size());
  for (std::size_t j = 0; j < scenes.size(); ++j) {
    for (auto& part : parts[j]) {
      if (!out[j].specimen && part->specimen) out[j].specimen = std::move(part->specimen);
      out[j].runs.push_back(std::move(part->runs.front()));
    }
  }
  return out;
}

bool is_lab_value(const std::string& status) {
  return status == solver::to_string(solver::RunStatus::kCompleted) ||
         status == solver::to_string(solver::RunStatus::kStrainLimit);
}

std::optional<double> stored_value(const db::RunRecord& record, const char* name) {
  auto it = record.results.find(name);
  if (it == record.results.end()) return std::nullopt;
  return it->second;
}

}  // namespace rockcal::calibrate
