// Google Benchmark kernels: the flat-joint interface law (intact fast path and element-by-element
// path for a damaged interface) and the cell-grid neighbour search. Whole-run throughput with a
// same-run 1-thread baseline is `rockcal bench`.
#include <benchmark/benchmark.h>

#include <vector>

#include "flat_joint.hpp"
#include "neighbor_list.hpp"
#include "rng.hpp"
#include "rockcal/solver/lab_test.hpp"
#include "rockcal/solver/specimen.hpp"

namespace rockcal::solver {
namespace {

void BM_FlatJointIntact(benchmark::State& state) {
  InterfaceProperties p{5e-4, 1e13, 4e12, 1e30, 1e30, 0.5, 0.7, 3};
  double gap = 0, rotation = 0, tau[3] = {0, 0, 0};
  std::uint8_t s[3] = {kBonded, kBonded, kBonded};
  bool intact = true;
  for (auto _ : state) {
    auto r = advance_interface(p, gap, rotation, tau, s, intact, 1e-12, -1e-12, 1e-10);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_FlatJointIntact);

void BM_FlatJointDamaged(benchmark::State& state) {
  InterfaceProperties p{5e-4, 1e13, 4e12, 1e30, 1e30, 0.5, 0.7, 3};
  double gap = -1e-7, rotation = 1e-4, tau[3] = {0, 0, 0};
  std::uint8_t s[3] = {kBrokenTension, kBonded, kBrokenShear};
  bool intact = false;
  for (auto _ : state) {
    auto r = advance_interface(p, gap, rotation, tau, s, intact, 1e-13, -1e-12, 1e-11);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_FlatJointDamaged);

void BM_NeighborSearch(benchmark::State& state) {
  const int n = int(state.range(0));
  Random rng(1);
  std::vector<double> x(n), y(n), r(n);
  const double side = std::sqrt(n * 3.14159 * 0.6e-3 * 0.6e-3 / 0.84);
  for (int i = 0; i < n; ++i)
    x[i] = rng.uniform(0, side), y[i] = rng.uniform(0, side), r[i] = rng.uniform(0.45e-3, 0.75e-3);
  std::vector<std::int32_t> a, b;
  for (auto _ : state) {
    find_neighbor_pairs(x, y, r, 0.18e-3, 0.75e-3, a, b);
    benchmark::DoNotOptimize(a.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_NeighborSearch)->Arg(4000)->Arg(16000);

// The first ~7 000 steps of the default UCS test at w/d 45 (bonds intact, loading elastic: the
// stage where most of a test's steps go), on one thread. Built against another commit's solver
// sources it is the A/B kernel comparison of docs/performance.md; whole tests are `rockcal bench`.
void BM_UcsElasticSteps(benchmark::State& state) {
  static const Specimen specimen = [] {
    SpecimenOptions o;
    o.width_over_d = 45.0;
    return generate_specimen(o, FlatJointOptions{}, RunControl{});
  }();
  LoadingOptions load;
  load.max_strain = 2.0e-4;
  RunControl control;
  control.threads = int(state.range(0));
  double particle_steps = 0.0;
  for (auto _ : state) {
    const LabResult r = run_lab_test(specimen, FlatJointOptions{}, load, control);
    particle_steps += double(r.steps) * double(r.particle_count);
    benchmark::DoNotOptimize(r.peak_stress);
  }
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(particle_steps, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_UcsElasticSteps)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace rockcal::solver

BENCHMARK_MAIN();
