// `rockcal bench`: the default UCS test at w/d = 45 (about 4000 particles), timed. Reports
// particle-steps per second for 1 thread (the baseline, measured in the same run) and for
// --threads N, their ratio, contacts per particle, steps to failure and wall time, and appends
// a row to a per-machine CSV.
#include <spdlog/fmt/fmt.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "flags.hpp"
#include "output_dir.hpp"
#include "rockcal/solver/lab_test.hpp"
#include "rockcal/solver/specimen.hpp"
#include "rockcal_version.h"
#include "scene_file.hpp"

namespace rockcal::cli {
namespace {

struct BenchArgs {
  int threads = 2;
  double width_over_d = 45.0;
  std::string csv_dir = "bench/results";
  std::string scene_path;
  bool skip_baseline = false;
  int repeat = 3;
};

struct Timing {
  int threads;
  double rate;  // particle-steps per second
  solver::LabResult result;
};

Timing time_run(const solver::Specimen& sp, const Scene& scene, int threads) {
  solver::RunControl rc = scene.run;
  rc.threads = threads;
  rc.progress = false;
  solver::LoadingOptions load = scene.loading;
  load.kind = solver::LabTestKind::kUniaxialCompression;
  Timing t{threads, 0.0, solver::run_lab_test(sp, scene.flat_joint, load, rc)};
  t.rate = double(t.result.steps) * double(t.result.particle_count) / t.result.wall_seconds;
  return t;
}

int execute(const BenchArgs& a) {
  if (!(a.width_over_d >= 2 && a.width_over_d <= 500))
    throw InputError(
        fmt::format("--wd = {} is outside the allowed range [2, 500]", a.width_over_d));
  Scene scene = a.scene_path.empty() ? Scene{} : read_scene(a.scene_path);
  scene.specimen.width_over_d = a.width_over_d;
  check_output_dir("--csv-dir", a.csv_dir);
  validate_scene(scene);
  const auto g0 = std::chrono::steady_clock::now();
  const solver::Specimen sp =
      solver::generate_specimen(scene.specimen, scene.flat_joint, scene.run);
  const double genesis =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - g0).count();
  // Interleaved repeats, best of each: a shared machine's noise only ever slows a run down.
  std::vector<Timing> timings;
  for (int r = 0; r < a.repeat; ++r) {
    std::vector<int> counts;
    if (!a.skip_baseline || a.threads == 1) counts.push_back(1);
    if (a.threads != 1) counts.push_back(a.threads);
    for (std::size_t c = 0; c < counts.size(); ++c) {
      Timing t = time_run(sp, scene, counts[c]);
      std::cerr << fmt::format("bench: repeat {} threads {}: {:.3g} particle-steps/s\n", r + 1,
                               counts[c], t.rate);
      if (timings.size() <= c) {
        timings.push_back(std::move(t));
      } else if (t.rate > timings[c].rate) {
        timings[c] = std::move(t);
      }
    }
  }
  char host[256] = "unknown";
  gethostname(host, sizeof host);
  make_output_dir(a.csv_dir);
  const std::string csv = a.csv_dir + "/" + host + ".csv";
  const bool fresh = !std::filesystem::exists(csv);
  std::ofstream out(csv, std::ios::app);
  if (!out) throw OutputError("cannot append to " + csv);
  if (fresh)
    out << "date,version,repeats,width_over_d,particles,threads,particle_steps_per_s,speedup_vs_1,"
           "contacts_per_particle,steps,test_seconds,genesis_seconds,UCS_MPa\n";
  const double base = timings.front().rate;
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%S", std::gmtime(&now));
  for (const Timing& t : timings) {
    const auto& r = t.result;
    std::cout << fmt::format(
        "bench: threads {}  {:.3g} particle-steps/s  ({:.2f}x vs 1 thread)  particles {}  "
        "contacts/particle {:.2f}  steps to failure {}  test {:.2f} s  genesis {:.2f} s  "
        "UCS {:.2f} MPa [{}]\n",
        t.threads, t.rate, t.rate / base, r.particle_count, r.contacts_per_particle, r.steps,
        r.wall_seconds, genesis, r.peak_stress / 1e6, solver::to_string(r.status));
    out << date << ',' << ROCKCAL_VERSION << ',' << a.repeat << ',' << a.width_over_d << ','
        << r.particle_count << ',' << t.threads << ',' << t.rate << ',' << t.rate / base << ','
        << r.contacts_per_particle << ',' << r.steps << ',' << r.wall_seconds << ',' << genesis
        << ',' << r.peak_stress / 1e6 << '\n';
  }
  out.close();
  if (out.fail()) throw OutputError("appending to " + csv + " failed (disk full or I/O error)");
  std::cout << "bench: results appended to " << csv << "\n";
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench",
                                     "Time the default UCS test (1 thread baseline and "
                                     "--threads N in the same run)");
  cmd->add_option("--threads", args->threads, "threads for the measured run")
      ->check(integer_in(1, 256));
  cmd->add_option("--wd", args->width_over_d, "width over median diameter");
  cmd->add_option("--scene", args->scene_path, "scene TOML (default: built-in Hawkesbury)");
  cmd->add_option("--csv-dir", args->csv_dir, "where the per-machine CSV goes");
  cmd->add_flag("--skip-baseline", args->skip_baseline, "do not run the 1-thread baseline");
  cmd->add_option("--repeat", args->repeat, "interleaved repeats; the best of each is reported")
      ->check(integer_in(1, 100));
  cmd->callback([args]() { execute(*args); });
}

}  // namespace rockcal::cli
