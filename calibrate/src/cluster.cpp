#include "rockcal/calibrate/cluster.hpp"

#include <algorithm>
#include <cstdlib>
#include <string>
#include <thread>

#ifdef ROCKCAL_HAVE_MPI
#include <mpi.h>
#endif

namespace rockcal::calibrate {
namespace {

// Ranks in the job as the launcher tells them (Open MPI, PMIx, MPICH/Hydra), 0 when not launched.
int launcher_world_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE"})
    if (const char* v = std::getenv(name)) return std::atoi(v);
  return std::getenv("PMIX_RANK") || std::getenv("PMI_RANK") ? 1 : 0;
}

}  // namespace

Cluster& Cluster::get() {
  static Cluster cluster;
  return cluster;
}

void Cluster::start(int& argc, char**& argv) {
  Cluster& c = get();
  const int launched = launcher_world_size();
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  c.threads_per_rank_ = cores;
  if (launched == 0) return;
#ifdef ROCKCAL_HAVE_MPI
  int provided = 0;
  // Only the main thread talks MPI; the solver's OpenMP threads never do.
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  c.started_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &c.rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &c.size_);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int node_ranks = 1, node_has_coordinator = 0, is_coordinator = c.rank_ == 0;
  MPI_Comm_size(node, &node_ranks);
  MPI_Allreduce(&is_coordinator, &node_has_coordinator, 1, MPI_INT, MPI_MAX, node);
  MPI_Comm_free(&node);
  const int computing = std::max(1, node_ranks - (c.size_ > 1 ? node_has_coordinator : 0));
  c.threads_per_rank_ = std::max(1, cores / computing);
#else
  (void)argc;
  (void)argv;
  if (launched > 1)
    throw std::runtime_error(
        "this rockcal was built without MPI (install libopenmpi-dev and rebuild: "
        "scripts/setup.sh), so it cannot run under mpirun with several ranks");
#endif
}

void Cluster::finish(int exit_code) {
  (void)exit_code;
#ifdef ROCKCAL_HAVE_MPI
  Cluster& c = get();
  if (c.started_) {
    // A rank 0 that failed after every rank validated its input must still release the workers.
    if (c.coordinator() && c.batch_expected_ && !c.start_sent_)
      c.broadcast_start(exit_code != 0 ? exit_code : 1);
    MPI_Finalize();
    c.started_ = false;
  }
#endif
}

void Cluster::broadcast_start(int code) {
  if (!distributed() || start_sent_) return;
  start_sent_ = true;
#ifdef ROCKCAL_HAVE_MPI
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
}

void Cluster::wait_start() {
  if (start_waited_) return;
  start_waited_ = true;
  int code = 0;
#ifdef ROCKCAL_HAVE_MPI
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
  start_sent_ = true;
  if (code != 0) throw ClusterStopped(code);
}

void Cluster::broadcast_bytes(std::string& bytes) {
  if (!distributed()) return;
#ifdef ROCKCAL_HAVE_MPI
  unsigned long long size = bytes.size();
  MPI_Bcast(&size, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  bytes.resize(std::size_t(size));
  // In pieces below INT_MAX bytes (MPI counts are int).
  for (std::size_t at = 0; at < bytes.size(); at += std::size_t(1) << 30) {
    const int n = int(std::min<std::size_t>(bytes.size() - at, std::size_t(1) << 30));
    MPI_Bcast(bytes.data() + at, n, MPI_BYTE, 0, MPI_COMM_WORLD);
  }
#endif
}

double Cluster::agree(double value) {
  if (!distributed()) return value;
#ifdef ROCKCAL_HAVE_MPI
  MPI_Bcast(&value, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
#endif
  return value;
}

void Cluster::abort(int code) {
#ifdef ROCKCAL_HAVE_MPI
  if (started_) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

}  // namespace rockcal::calibrate
