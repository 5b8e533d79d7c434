// Running across machines under MPI (`mpirun -np N rockcal sweep ...`): rank 0 owns the SQLite
// store and hands out runs, the other ranks compute them and send the records back. Without
// mpirun (or with one rank) nothing here does anything and the worker pool runs alone.
#pragma once

#include <stdexcept>
#include <string>

namespace rockcal::calibrate {

// A worker rank was told by rank 0 to stop before any run (rank 0 refused its input or store):
// exit with `code` without printing (rank 0 printed the reason).
struct ClusterStopped : std::runtime_error {
  int code;
  explicit ClusterStopped(int c) : std::runtime_error("stopped by rank 0"), code(c) {}
};

class Cluster {
 public:
  // Initialises MPI when the process was started by mpirun/mpiexec (their environment says so);
  // a plain start never touches MPI. Throws std::runtime_error when started under mpirun with
  // several ranks by a build without MPI.
  static void start(int& argc, char**& argv);
  // MPI_Finalize when started. exit_code != 0 on rank 0 before the batch began (after
  // expect_batch) releases the waiting workers with that code first.
  static void finish(int exit_code);
  static Cluster& get();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }
  bool coordinator() const { return rank_ == 0; }
  // Threads each computing rank gives one run: the cores of its node over the computing ranks on
  // that node (rank 0 only coordinates, so it does not count).
  int threads_per_rank() const { return threads_per_rank_; }

  // Every rank has validated the same input and will enter the distributed batch. From here until
  // the batch starts, a failure on rank 0 alone must release the workers (see stop_workers).
  void expect_batch() { batch_expected_ = true; }
  // Called once by rank 0 at the start of the batch (code 0) or by main when rank 0 failed after
  // expect_batch (code != 0): broadcasts the go/stop word the workers wait for. Idempotent.
  void broadcast_start(int code);
  // Worker side of broadcast_start: returns when rank 0 says go, throws ClusterStopped otherwise.
  // Only the first batch of a process waits: later batches (a calibration runs several) start
  // when rank 0 hands out their runs.
  void wait_start();
  // Rank 0's bytes to every rank (collective: every rank calls it at the same point).
  void broadcast_bytes(std::string& bytes);
  // Rank 0's value to every rank (collective), e.g. its clock, so that decisions taken on it
  // (a calibration's time budget) are the same on every rank. Returns `value` when not distributed.
  double agree(double value);
  [[noreturn]] void abort(int code);

 private:
  int rank_ = 0, size_ = 1, threads_per_rank_ = 1;
  bool started_ = false, batch_expected_ = false, start_sent_ = false, start_waited_ = false;
};

}  // namespace rockcal::calibrate
