// `rockcal calibrate --rock FILE`: flat-joint micro-parameters for a rock, verified by DEM
// (calibrate/calibration.hpp does the work; this file parses flags and prints).
#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "commands.hpp"
#include "output_dir.hpp"
#include "plot.hpp"
#include "regress_files.hpp"
#include "rock_file.hpp"
#include "rockcal/calibrate/calibration.hpp"
#include "rockcal/db/run_store.hpp"
#include "scene_file.hpp"

namespace rockcal::cli {
namespace {

struct CalibrateArgs {
  std::string rock, coefficients, scene, db, out = "out/calibrate";
  bool no_db = false, json = false, no_progress = false, force = false;
  int threads = 0;
  std::optional<double> tol, budget_minutes, width_over_d;
  std::optional<int> realisations, budget_runs;
};

void check(bool ok, const std::string& message) {
  if (!ok) throw InputError(message);
}

const char* const kUnits[] = {"MPa", "MPa", "GPa", ""};

void print_table(const char* title, const calibrate::Verification& v) {
  std::cout << fmt::format("{} (seeds {}):\n", title, fmt::join(v.seeds, ", "));
  std::cout << "  property      target        mean     COV   rel. error   95 % interval\n";
  for (int k = 0; k < 4; ++k) {
    const auto& p = v.properties[k];
    std::cout << fmt::format(
        "  {:<4} {:>4}  {:>9.4g}  {:>10.4g}  {:5.1f} %   {:+7.2f} %   [{:.4g}, {:.4g}]\n",
        calibrate::kPropertyNames[k], kUnits[k], p.target, p.mean, 100 * p.cov,
        100 * p.relative_error, p.ci_low, p.ci_high);
  }
}

int execute(const CalibrateArgs& a) {
  calibrate::CalibrationRequest req;
  req.rock = read_rock(a.rock);
  calibrate::Rock& rock = req.rock;
  if (a.tol) {
    check(*a.tol >= 1e-4 && *a.tol <= 0.5,
          fmt::format("--tol = {} is outside the allowed range [0.0001, 0.5]", *a.tol));
    rock.tolerance = *a.tol;
  }
  if (a.realisations) {
    check(
        *a.realisations >= 1 && *a.realisations <= 100,
        fmt::format("--realisations = {} is outside the allowed range [1, 100]", *a.realisations));
    rock.realisations = *a.realisations;
  }
  if (a.budget_runs) {
    check(
        *a.budget_runs >= 2 && *a.budget_runs <= 100000,
        fmt::format("--budget-runs = {} is outside the allowed range [2, 100000]", *a.budget_runs));
    rock.budget_runs = *a.budget_runs;
  }
  if (a.budget_minutes) {
    check(*a.budget_minutes > 0 && *a.budget_minutes <= 1e5,
          fmt::format("--budget-minutes = {} is outside the allowed range (0, 100000]",
                      *a.budget_minutes));
    rock.budget_minutes = *a.budget_minutes;
  }
  if (a.width_over_d) {
    check(*a.width_over_d >= 2 && *a.width_over_d <= 500,
          fmt::format("--wd = {} is outside the allowed range [2, 500]", *a.width_over_d));
    rock.width_over_d = *a.width_over_d;
  }
  check(a.threads >= 0 && a.threads <= 1024, "--threads must be in [0, 1024] (0: one per core)");
  req.relations = a.coefficients.empty() ? default_relations() : read_relations(a.coefficients);
  req.base = a.scene.empty() ? Scene{} : read_scene(a.scene);
  {
    // The specimens the calibration will make must be valid before anything runs.
    Scene probe = calibrate::rock_scene(req.base, rock, {2.5, 10.0, 5.0, 20.0}, 1);
    probe.source = a.rock;
    validate_scene(probe);
  }
  prepare_output_dir("--out", a.out);
  req.store_path = a.no_db ? std::string() : (a.db.empty() ? db::RunStore::default_path() : a.db);
  if (!req.store_path.empty()) db::RunStore check_store(req.store_path);
  req.workers = a.threads > 0 ? a.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  req.force = a.force;
  req.progress = !a.no_progress && !a.json;
  const bool talk = !a.json;
  req.on_iteration = [&](const calibrate::IterationRecord& it) {
    if (!talk) return;
    const auto& v = it.verification;
    std::cout << fmt::format(
        "iteration {}: k* {:.4f}  E* {:.3f} GPa  t {:.3f} MPa  c {:.3f} MPa  ->", it.iteration,
        v.micro.k_star, v.micro.E_star_GPa, v.micro.t_MPa, v.micro.c_MPa);
    for (int k = 0; k < 4; ++k)
      std::cout << fmt::format("  {} {:+.2f} %", calibrate::kPropertyNames[k],
                               100 * v.properties[k].relative_error);
    std::cout << fmt::format("   ({} runs, {:.0f} s)\n", it.cumulative_runs,
                             it.cumulative_wall_seconds);
    std::cout.flush();
  };
  if (talk)
    std::cout
        << fmt::format(
               "{}: target UCS {:g} MPa, TS {:g} MPa, E {:g} GPa, nu {:g}; phi_b {:g} deg, w/d "
               "{:g}, "
               "{} realisations, tolerance {:g} %, budget {} runs / {:g} min; relations: {}\n",
               rock.name, rock.target.ucs_MPa, rock.target.ts_MPa, rock.target.E_GPa,
               rock.target.nu, rock.phi_b_deg, rock.width_over_d, rock.realisations,
               100 * rock.tolerance, rock.budget_runs, rock.budget_minutes, req.relations.source)
        << std::flush;
  const calibrate::CalibrationReport rep = calibrate::calibrate_rock(req);
  const std::string json = calibrate::report_json(req, rep);
  // An unreachable target ran nothing: it is reported on stdout and leaves --out as it was.
  if (rep.status != "unreachable") std::ofstream(a.out + "/calibration.json") << json << "\n";
  if (!rep.history.empty()) {
    std::ofstream csv(a.out + "/calibration_history.csv");
    csv << "iteration,cumulative_runs,cumulative_wall_seconds,largest_error,k_star,E_star_GPa,"
           "t_MPa,c_MPa,error_UCS,error_TS,error_E,error_nu\n";
    Series largest{"largest of the four", {}, {}, true};
    std::array<Series, 4> each;
    for (int k = 0; k < 4; ++k)
      each[k] = {std::string("|error| ") + calibrate::kPropertyNames[k], {}, {}, false};
    for (const auto& it : rep.history) {
      const auto& v = it.verification;
      csv << it.iteration << ',' << it.cumulative_runs << ',' << it.cumulative_wall_seconds << ','
          << v.largest_error << ',' << v.micro.k_star << ',' << v.micro.E_star_GPa << ','
          << v.micro.t_MPa << ',' << v.micro.c_MPa;
      for (int k = 0; k < 4; ++k) csv << ',' << v.properties[k].relative_error;
      csv << '\n';
      if (!std::isfinite(v.largest_error)) continue;
      largest.x.push_back(it.cumulative_wall_seconds);
      largest.y.push_back(100 * v.largest_error);
      for (int k = 0; k < 4; ++k) {
        each[k].x.push_back(it.cumulative_wall_seconds);
        each[k].y.push_back(100 * std::fabs(v.properties[k].relative_error));
      }
    }
    Series tol{fmt::format("tolerance {:g} %", 100 * rock.tolerance),
               {0.0, rep.wall_seconds},
               {100 * rock.tolerance, 100 * rock.tolerance},
               false};
    std::vector<Series> plot{largest, each[0], each[1], each[2], each[3], tol};
    write_svg_plot(a.out + "/calibration_error_vs_time.svg", plot,
                   {"Calibration of " + rock.name + ": error against run time",
                    "cumulative wall time [s]", "relative error of the mean [%]", false});
  }
  if (a.json) {
    std::cout << json << "\n";
  } else {
    if (rep.status == "unreachable") {
      const auto& p = rep.initial.predicted;
      std::cout << "unreachable: " << rep.message << "\n";
      if (rep.envelope.reachable)
        std::cout << fmt::format(
            "  nearest point of the relations: UCS {:.4g} MPa, TS {:.4g} MPa, E {:.4g} GPa, nu "
            "{:.4g} (UCS/TS {:.3g})\n",
            p.ucs_MPa, p.ts_MPa, p.E_GPa, p.nu, p.ucs_MPa / p.ts_MPa);
      std::cout << "  no DEM run was made; --force runs it anyway\n";
    } else if (!rep.history.empty()) {
      print_table("verification", rep.verification);
      print_table("held-out check", rep.held_out);
      const auto& m = rep.verification.micro;
      std::cout << fmt::format(
          "micro-parameters: k* = {:.4f}  E* = {:.4f} GPa  t = {:.4f} MPa  c = {:.4f} MPa  "
          "phi_b = {:g} deg  mu = {:g}  N_r = {}\n",
          m.k_star, m.E_star_GPa, m.t_MPa, m.c_MPa, rock.phi_b_deg, rock.friction,
          rock.element_count);
      if (!rep.per_realisation.empty())
        std::cout << fmt::format(
            "spread of the proposal over the {} realisations (each corrected alone): COV k* "
            "{:.1f} %  E* {:.1f} %  t {:.1f} %  c {:.1f} %\n",
            rep.per_realisation.size(), 100 * rep.micro_cov[0], 100 * rep.micro_cov[1],
            100 * rep.micro_cov[2], 100 * rep.micro_cov[3]);
      std::cout << fmt::format("held-out means {} the verification's within their 95 % interval\n",
                               rep.held_out_agrees ? "agree with" : "do NOT agree with");
    }
    std::cout << fmt::format("[{}] {} ({} runs, {:.0f} s)", rep.status, rep.message, rep.runs,
                             rep.wall_seconds);
    if (rep.status != "unreachable") std::cout << "; wrote " << a.out << "/calibration.json";
    if (!rep.history.empty())
      std::cout << ", calibration_history.csv, calibration_error_vs_time.svg";
    std::cout << "\n";
  }
  if (rep.status == "calibrated") return 0;
  if (rep.status == "unreachable") return 4;
  if (rep.status == "runs_failed") return 2;
  return 5;  // tolerance not met
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto a = std::make_shared<CalibrateArgs>();
  CLI::App* c = app.add_subcommand(
      "calibrate", "Flat-joint micro-parameters for a rock, verified by numerical lab tests");
  c->add_option("--rock", a->rock, "rock TOML (data/rocks/*.toml; format in docs/rocks.md)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--coefficients", a->coefficients,
                "relations TOML (default: rockcal's own, built in from "
                "data/coefficients/rockcal_wd45.toml; the thesis': data/coefficients/paper.toml)")
      ->check(CLI::ExistingFile);
  c->add_option("--scene", a->scene, "scene TOML for loading/run options (default: built-in)")
      ->check(CLI::ExistingFile);
  c->add_option("--tol", a->tol, "relative tolerance on each mean (default: rock file, 0.02)");
  c->add_option("--realisations", a->realisations, "specimens per verification (default 3)");
  c->add_option("--budget-runs", a->budget_runs, "lab-test runs allowed (default 30)");
  c->add_option("--budget-minutes", a->budget_minutes, "wall minutes allowed (default 10)");
  c->add_option("--wd", a->width_over_d, "override the rock's w/d (a quick check at small w/d)");
  c->add_option("--threads", a->threads, "parallel runs (default: one per core)");
  c->add_option("--out", a->out, "output folder (default out/calibrate)");
  c->add_option("--db", a->db, "run store (default $ROCKCAL_DB or ./rockcal.db)");
  c->add_flag("--no-db", a->no_db, "do not use the run store (always compute)");
  c->add_flag("--force", a->force, "run the DEM even if the relations say a target is unreachable");
  c->add_flag("--json", a->json, "print the report as JSON");
  c->add_flag("--no-progress", a->no_progress, "no progress line");
  c->callback([a] {
    const int rc = execute(*a);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace rockcal::cli
