#include "lab_runs.hpp"

#include <omp.h>

#include <chrono>
#include <cstdio>

#include "rockcal_version.h"

namespace rockcal::cli {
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

}  // namespace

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
    solver::LoadingOptions loading = scene.loading;
    loading.kind = kind;
    // The key covers everything that changes the numbers; thread count and logging do not.
    Scene keyed = scene;
    keyed.loading = loading;
    keyed.run.threads = 1;
    keyed.run.progress = false;
    keyed.run.record_cracks = false;
    const std::string inputs = scene_to_toml(keyed);
    LabRun run{kind,  db::run_key(canonical_inputs(keyed), scene.specimen.seed, ROCKCAL_VERSION),
               {},    false,
               false, {}};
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
                                 int workers, const std::string& label, bool quiet) {
  std::vector<SceneRuns> out(scenes.size());
  if (!store_path.empty()) db::RunStore check(store_path);  // refuse a bad store before any work
  const auto start = std::chrono::steady_clock::now();
  int finished = 0;
  const int threads = std::max(1, std::min<int>(workers, int(scenes.size())));
#pragma omp parallel num_threads(threads)
  {
    std::optional<db::RunStore> store;  // one connection per worker
    if (!store_path.empty()) store.emplace(store_path);
#pragma omp for schedule(dynamic, 1)
    for (std::size_t j = 0; j < scenes.size(); ++j) {
      Scene scene = scenes[j];
      scene.run.threads = 1;  // parallel across runs instead
      scene.run.progress = false;
      out[j] = run_scene_tests(
          scene, {solver::LabTestKind::kUniaxialCompression, solver::LabTestKind::kDirectTension},
          store ? &*store : nullptr);
#pragma omp critical(batch_progress)
      {
        ++finished;
        if (!quiet) {
          const double elapsed =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          const double rate = finished / std::max(elapsed, 1e-9);
          std::fprintf(stderr, "\r[%s] %d/%zu scenes  %.2f scenes/min  time left ~%.0f s   ",
                       label.c_str(), finished, scenes.size(), 60.0 * rate,
                       double(scenes.size() - finished) / std::max(rate, 1e-12));
          std::fflush(stderr);
        }
      }
    }
  }
  if (!quiet) std::fprintf(stderr, "\n");
  return out;
}

std::optional<double> stored_value(const db::RunRecord& record, const char* name) {
  auto it = record.results.find(name);
  if (it == record.results.end()) return std::nullopt;
  return it->second;
}

}  // namespace rockcal::cli
