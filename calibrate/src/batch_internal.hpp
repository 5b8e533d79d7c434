// Shared by the worker pool (run_cache.cpp) and the MPI batch (distributed_batch.cpp).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "rockcal/calibrate/run_cache.hpp"

namespace rockcal::calibrate::detail {

// The progress line of a batch: runs done, rate, time left (stderr, one line rewritten).
class BatchProgress {
 public:
  BatchProgress(std::string label, std::size_t total, bool quiet)
      : label_(std::move(label)), total_(total), quiet_(quiet) {}
  void finished_one() {
    ++done_;
    if (quiet_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = done_ / std::max(elapsed, 1e-9);
    std::fprintf(stderr, "\r[%s] %zu/%zu runs  %.2f runs/min  time left ~%.0f s   ", label_.c_str(),
                 done_, total_, 60.0 * rate, double(total_ - done_) / std::max(rate, 1e-12));
    std::fflush(stderr);
  }
  void end() const {
    if (!quiet_) std::fprintf(stderr, "\n");
  }

 private:
  std::string label_;
  std::size_t total_, done_ = 0;
  bool quiet_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// The lab tests of a batch in the order they are handed out. The UCS tests are the long ones, so
// they go first and the tension tests fill the gaps. With `workers` in a pool, the UCS tests of an
// incomplete last round (3 specimens on 2 workers: the third) are `alone`: they go last and run,
// one after the other, on every core once the other jobs have finished. Started beside a running
// job they would oversubscribe the cores, and a run whose threads meet at a barrier every step
// slows ~10-fold when one of them is descheduled (measured: a 2-thread UCS test beside a 1-thread
// one ran at 500 instead of 9000 steps/s).
inline constexpr solver::LabTestKind kBatchKinds[] = {solver::LabTestKind::kUniaxialCompression,
                                                      solver::LabTestKind::kDirectTension};
struct BatchJob {
  std::size_t scene;
  int kind;            // index into kBatchKinds
  bool alone = false;  // waits for the other jobs, then takes every core
};
inline std::vector<BatchJob> batch_jobs(std::size_t scenes, int workers = 1,
                                        const std::vector<BatchTests>& tests = {}) {
  const auto has = [&](std::size_t j, int kind) {
    return tests.empty() || (kind == 0 ? tests[j].ucs : tests[j].tension);
  };
  std::vector<std::size_t> ucs;
  for (std::size_t j = 0; j < scenes; ++j)
    if (has(j, 0)) ucs.push_back(j);
  const std::size_t w = std::size_t(std::max(1, workers));
  const std::size_t alone_from = w > 1 ? ucs.size() - ucs.size() % w : ucs.size();
  std::vector<BatchJob> jobs;
  for (std::size_t u = 0; u < alone_from; ++u) jobs.push_back({ucs[u], 0, false});
  for (std::size_t j = 0; j < scenes; ++j)
    if (has(j, 1)) jobs.push_back({j, 1, false});
  for (std::size_t u = alone_from; u < ucs.size(); ++u) jobs.push_back({ucs[u], 0, true});
  return jobs;
}

// Runs of a batch under MPI (rank 0 stores, the others compute): see run_batch. Workers return an
// empty vector.
std::vector<SceneRuns> run_batch_distributed(const std::vector<Scene>& scenes,
                                             const std::string& store_path,
                                             const std::string& label, bool quiet,
                                             const std::string& study,
                                             const std::vector<BatchTests>& tests);

}  // namespace rockcal::calibrate::detail
