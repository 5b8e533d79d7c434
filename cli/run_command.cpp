// `rockcal run`: one lab test (or a UCS and a direct-tension test on the same specimen) from a
// scene file and/or flags; prints the measured properties and writes curve CSV/SVG and VTK.
#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "rockcal/solver/lab_test.hpp"
#include "rockcal/solver/output.hpp"
#include "rockcal/solver/specimen.hpp"
#include "scene_file.hpp"

namespace rockcal::cli {
namespace {

struct RunArgs {
  std::string scene_path;
  std::string test = "";  // ucs, tension, both; empty = the scene's kind
  std::string out_dir = "out";
  std::string name;
  bool json = false;
  bool no_progress = false;
  std::optional<std::uint64_t> seed;
  std::optional<double> width_over_d;
  std::optional<int> threads;
  std::optional<bool> record_cracks;
};

nlohmann::json to_json(const solver::LabResult& r) {
  nlohmann::json j;
  j["status"] = solver::to_string(r.status);
  if (!r.message.empty()) j["message"] = r.message;
  if (r.kind == solver::LabTestKind::kUniaxialCompression) {
    j["UCS_MPa"] = r.peak_stress / 1e6;
    j["E_GPa"] = r.young_modulus / 1e9;
    j["nu"] = r.poisson_ratio;
  } else {
    j["TS_MPa"] = r.peak_stress / 1e6;
  }
  j["peak_strain"] = r.peak_strain;
  j["tensile_cracks"] = r.tensile_cracks;
  j["shear_cracks"] = r.shear_cracks;
  j["steps"] = r.steps;
  j["timestep_s"] = r.timestep;
  j["wall_seconds"] = r.wall_seconds;
  j["particles"] = r.particle_count;
  return j;
}

int execute(const RunArgs& a) {
  Scene scene = a.scene_path.empty() ? Scene{} : read_scene(a.scene_path);
  if (a.seed) scene.specimen.seed = *a.seed;
  if (a.width_over_d) scene.specimen.width_over_d = *a.width_over_d;
  if (a.threads) scene.run.threads = *a.threads;
  if (a.record_cracks) scene.run.record_cracks = *a.record_cracks;
  scene.run.progress = !a.no_progress && !a.json;
  validate_scene(scene);
  std::vector<solver::LabTestKind> kinds;
  const std::string test =
      a.test.empty()
          ? (scene.loading.kind == solver::LabTestKind::kDirectTension ? "tension" : "ucs")
          : a.test;
  if (test == "ucs" || test == "both") kinds.push_back(solver::LabTestKind::kUniaxialCompression);
  if (test == "tension" || test == "both") kinds.push_back(solver::LabTestKind::kDirectTension);

  const solver::Specimen specimen =
      solver::generate_specimen(scene.specimen, scene.flat_joint, scene.run);
  std::filesystem::create_directories(a.out_dir);
  const std::string base =
      a.name.empty() ? (a.scene_path.empty() ? std::string("rockcal")
                                             : std::filesystem::path(a.scene_path).stem().string())
                     : a.name;
  nlohmann::json report;
  report["scene"] = scene.source;
  report["seed"] = scene.specimen.seed;
  report["specimen"] = {{"particles", specimen.report.particle_count},
                        {"flat_joints", specimen.report.bond_count},
                        {"porosity", specimen.report.porosity},
                        {"coordination_number", specimen.report.coordination_number},
                        {"floaters_removed", specimen.report.floaters_removed},
                        {"genesis_seconds", specimen.report.wall_seconds}};
  int rc = 0;
  for (auto kind : kinds) {
    solver::LoadingOptions loading = scene.loading;
    loading.kind = kind;
    const solver::LabResult r =
        solver::run_lab_test(specimen, scene.flat_joint, loading, scene.run);
    const bool ucs = kind == solver::LabTestKind::kUniaxialCompression;
    const std::string stem = a.out_dir + "/" + base + (ucs ? "_ucs" : "_tension");
    report[ucs ? "ucs" : "tension"] = to_json(r);
    if (!solver::usable(r.status)) {
      spdlog::error("{} test {}: {}", ucs ? "UCS" : "tension", solver::to_string(r.status),
                    r.message);
      rc = 2;
      continue;
    }
    solver::write_curve_csv(r, stem + "_curve.csv");
    solver::write_curve_svg(r, stem + "_curve.svg");
    solver::write_specimen_vtk(specimen, r, stem + "_specimen.vtk");
    if (scene.run.record_cracks) solver::write_cracks_vtk(r, stem + "_cracks.vtk");
    if (!a.json) {
      if (ucs) {
        std::cout << fmt::format(
            "UCS  = {:8.2f} MPa   E = {:7.2f} GPa   nu = {:.3f}   (2D values; tangent 40-60% of "
            "peak)   cracks {} tensile / {} shear   {} steps in {:.1f} s  [{}]\n",
            r.peak_stress / 1e6, r.young_modulus / 1e9, r.poisson_ratio, r.tensile_cracks,
            r.shear_cracks, r.steps, r.wall_seconds, solver::to_string(r.status));
      } else {
        std::cout << fmt::format(
            "TS   = {:8.2f} MPa   cracks {} tensile / {} shear   {} steps in {:.1f} s  [{}]\n",
            r.peak_stress / 1e6, r.tensile_cracks, r.shear_cracks, r.steps, r.wall_seconds,
            solver::to_string(r.status));
      }
      std::cout << "     curve: " << stem << "_curve.csv (.svg), specimen: " << stem
                << "_specimen.vtk\n";
    }
  }
  if (report.contains("ucs") && report.contains("tension") && report["tension"]["TS_MPa"] > 0)
    report["UCS_over_TS"] =
        report["ucs"]["UCS_MPa"].get<double>() / report["tension"]["TS_MPa"].get<double>();
  if (a.json) {
    std::cout << report.dump(2) << "\n";
  } else {
    std::cout << fmt::format(
        "specimen: {} particles, {} flat joints, porosity {:.3f}, coordination {:.2f}\n",
        specimen.report.particle_count, specimen.report.bond_count, specimen.report.porosity,
        specimen.report.coordination_number);
  }
  std::ofstream(a.out_dir + "/" + base + "_result.json") << report.dump(2) << "\n";
  return rc;
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run",
                                     "Run a lab test (UCS, direct tension or both) on a "
                                     "freshly generated specimen");
  cmd->add_option("--scene", args->scene_path, "scene TOML file (see README); defaults if absent")
      ->check(CLI::ExistingFile);
  cmd->add_option("--test", args->test, "ucs, tension or both (default: the scene's test.kind)")
      ->check(CLI::IsMember({"ucs", "tension", "both"}));
  cmd->add_option("--out", args->out_dir, "output directory for CSV/SVG/VTK/JSON");
  cmd->add_option("--name", args->name, "base name of output files (default: scene file stem)");
  cmd->add_option("--seed", args->seed, "specimen seed (overrides specimen.seed)");
  cmd->add_option("--wd", args->width_over_d, "width over median diameter (overrides)");
  cmd->add_option("--threads", args->threads, "threads inside the run");
  cmd->add_option("--cracks", args->record_cracks, "record every crack event (true/false)");
  cmd->add_flag("--json", args->json, "print the result as JSON");
  cmd->add_flag("--no-progress", args->no_progress, "no progress line");
  cmd->callback([args]() {
    const int rc = execute(*args);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace rockcal::cli
