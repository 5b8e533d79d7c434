// `rockcal parity`: runs the thesis' published flat-joint cases (its micro-parameters) on rockcal's
// own specimens and sets each measured property beside the PFC2D value the thesis reports: mean
// and COV over --seeds realisations, relative error, wall time. It is how a PFC user finds out
// whether published micro-parameters transfer. Cases come from a TOML file (default
// data/parity/thesis.toml); every run goes through the run store, so a repeat costs nothing.
#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "batch_flags.hpp"
#include "commands.hpp"
#include "flags.hpp"
#include "json_number.hpp"
#include "lab_runs.hpp"
#include "output_dir.hpp"
#include "parity_cases.hpp"
#include "plot.hpp"
#include "rockcal/calibrate/calibration.hpp"
#include "rockcal/calibrate/parity.hpp"
#include "rockcal_version.h"
#include "scene_file.hpp"

namespace rockcal::cli {
namespace {

struct ParityArgs : BatchFlags {
  ParityArgs() { out = "out"; }
  std::string cases_path = "data/parity/thesis.toml";
  int seeds = 3;
  bool quick = false;
  double quick_width_over_d = 20.0;
};

int execute(const ParityArgs& a) {
  if (!(a.quick_width_over_d >= 2 && a.quick_width_over_d <= 500))
    throw InputError(
        fmt::format("--quick-wd = {} is outside the allowed range [2, 500]", a.quick_width_over_d));
  std::vector<ParityCase> cases = read_parity_cases(a.cases_path);
  check_output_dir("--out", a.out);
  for (ParityCase& c : cases) {
    if (a.quick) c.scene.specimen.width_over_d = a.quick_width_over_d;
    validate_scene(c.scene);
  }
  std::vector<Scene> scenes;
  std::vector<std::array<double, kPropertyCount>> references;
  for (const ParityCase& c : cases) {
    scenes.push_back(c.scene);
    references.push_back({c.reference[0], c.reference[1], c.reference[2], c.reference[3]});
  }
  const int workers = a.workers();
  spdlog::info("parity: {} cases x {} seeds = {} scenes (UCS + tension) on {} workers{}",
               cases.size(), a.seeds, cases.size() * std::size_t(a.seeds), workers,
               a.quick ? " (quick)" : "");
  const auto start = std::chrono::steady_clock::now();
  const std::vector<calibrate::ParityResult> results =
      calibrate::run_parity(scenes, references, a.seeds, a.store_path(), workers, a.quiet());
  const double total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json report;
  report["cases_file"] = a.cases_path;
  report["seeds"] = a.seeds;
  report["quick"] = a.quick;
  report["code_version"] = ROCKCAL_VERSION;
  report["wall_seconds"] = total_seconds;
  OutputFile csv(a.out + "/parity.csv");
  csv << "case,width_over_d,property,pfc2d,rockcal_mean,rockcal_cov,relative_error,runs,"
         "compute_seconds\n";
  std::vector<Series> plot(kPropertyCount);
  int misses = 0, failures = 0;
  std::string table;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const ParityCase& c = cases[i];
    const calibrate::ParityResult& r = results[i];
    const double compute = r.compute_seconds;
    const std::vector<std::string>& problems = r.problems;
    failures += int(problems.size());
    nlohmann::json jc;
    jc["name"] = c.name;
    jc["source"] = c.source;
    jc["width_over_d"] = c.scene.specimen.width_over_d;
    jc["compute_seconds"] = compute;
    jc["problems"] = problems;
    table += fmt::format("\n{} (w/d {:g}; {}), {:.0f} s of compute\n", c.name,
                         c.scene.specimen.width_over_d, c.source, compute);
    table += fmt::format("  {:<10} {:>10} {:>10} {:>7} {:>9}\n", "property", "PFC2D", "rockcal",
                         "COV", "error");
    for (int k = 0; k < kPropertyCount; ++k) {
      const std::string label =
          *kProperties[k].unit ? fmt::format("{} [{}]", kProperties[k].name, kProperties[k].unit)
                               : std::string(kProperties[k].name);
      const calibrate::ParityProperty& s = r.properties[k];
      const bool miss = !s.within;
      misses += miss;
      table += fmt::format("  {:<10} {:>10.4g} {:>10.4g} {:>6.1f}% {:>+8.1f}%{}\n", label,
                           c.reference[k], s.mean, 100 * s.cov, 100 * s.relative_error,
                           miss ? "  > 10 %" : "");
      csv << '"' << c.name << "\"," << c.scene.specimen.width_over_d << ',' << kProperties[k].result
          << ',' << c.reference[k] << ',';
      if (!s.values.empty())
        csv << s.mean << ',' << s.cov << ',' << s.relative_error;
      else
        csv << ",,";
      csv << ',' << s.values.size() << ',' << compute << '\n';
      jc[kProperties[k].result] = {{"pfc2d", c.reference[k]},
                                   {"mean", finite_json(s.mean)},
                                   {"cov", finite_json(s.cov)},
                                   {"relative_error", finite_json(s.relative_error)},
                                   {"values", s.values}};
      plot[k].label = label;
      plot[k].markers = true;
      if (!s.values.empty()) {
        plot[k].x.push_back(double(i + 1));
        plot[k].y.push_back(100 * s.relative_error);
      }
    }
    for (const std::string& p : problems) table += "  ! " + p + "\n";
    report["cases"].push_back(jc);
  }
  report["properties_outside_10_percent"] = misses;
  report["runs_not_completed"] = failures;
  std::string names;
  for (std::size_t i = 0; i < cases.size(); ++i)
    names += fmt::format("{}{} = {}", i ? ", " : "", i + 1, cases[i].name);
  plot.push_back({"+10 %", {0.5, cases.size() + 0.5}, {10.0, 10.0}, false});
  plot.push_back({"-10 %", {0.5, cases.size() + 0.5}, {-10.0, -10.0}, false});
  write_svg_plot(a.out + "/parity.svg", plot,
                 {"rockcal vs PFC2D (thesis): relative error of the mean", "case (" + names + ")",
                  "(rockcal - PFC2D) / PFC2D [%]", false});
  write_output_file(a.out + "/parity.json", report.dump(2) + "\n");
  if (a.json) {
    std::cout << report.dump(2) << "\n";
  } else {
    std::cout << fmt::format(
        "rockcal parity: thesis PFC2D results vs rockcal ({} seeds each, 2D E and nu in the "
        "elastic regime){}",
        a.seeds, a.quick ? fmt::format(", QUICK at w/d {:g}", a.quick_width_over_d) : "");
    std::cout << table;
    std::cout << fmt::format(
        "\n{} of {} properties within 10 % of PFC2D; {} runs not completed; {:.0f} s wall. "
        "Written: {}/parity.csv, parity.json, parity.svg\n",
        int(cases.size()) * kPropertyCount - misses, int(cases.size()) * kPropertyCount, failures,
        total_seconds, a.out);
  }
  return failures ? 2 : 0;
}

}  // namespace

void add_parity_command(CLI::App& app) {
  auto args = std::make_shared<ParityArgs>();
  CLI::App* cmd = app.add_subcommand(
      "parity", "Run the thesis' published flat-joint cases and compare with its PFC2D results");
  cmd->add_option("--cases", args->cases_path, "case file (default data/parity/thesis.toml)")
      ->check(existing_input_file());
  cmd->add_option("--seeds", args->seeds, "random realisations per case (default 3)")
      ->check(integer_in(1, 1000));
  cmd->add_flag("--quick", args->quick, "run at a small w/d (a check in minutes)");
  cmd->add_option("--quick-wd", args->quick_width_over_d, "w/d used by --quick (default 20)");
  add_batch_flags(cmd, *args, "output directory for parity.csv/.json/.svg (default out)");
  cmd->callback([args]() {
    const int rc = execute(*args);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace rockcal::cli
