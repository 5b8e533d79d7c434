// Shared by the worker pool (run_cache.cpp) and the MPI batch (distributed_batch.cpp).
#pragma once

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

// Runs of a batch under MPI (rank 0 stores, the others compute): see run_batch. Workers return an
// empty vector.
std::vector<SceneRuns> run_batch_distributed(const std::vector<Scene>& scenes,
                                             const std::string& store_path,
                                             const std::string& label, bool quiet,
                                             const std::string& study);

}  // namespace rockcal::calibrate::detail
