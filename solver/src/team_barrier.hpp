// The barrier the step's team meets at twice a step (the end of the contact passes, the end of
// the step). OpenMP's own barrier costs ~1.3 us on the development VM with two threads arriving
// together (it also looks for queued tasks and keeps a futex protocol), this one ~0.45 us: at
// ~70 us a step that is 2 % of a two-thread step. A waiting thread spins for a few microseconds
// (a balanced step's wait), then sleeps on the generation (a futex), so a team that shares its
// processors with other work gives them up instead of spinning against them. OMP_WAIT_POLICY is
// honoured as OpenMP's own barrier honours it: `passive` sleeps at once (the test suite sets it,
// since its tests and MPI ranks share two processors), `active` keeps spinning.
//
// Memory: the last thread to arrive releases the generation every waiting thread acquires, so
// whatever any thread wrote before the barrier is visible to all after it, as after an OpenMP
// barrier.
#pragma once

#include <strings.h>

#include <atomic>
#include <cstdlib>

namespace rockcal::solver {

class TeamBarrier {
 public:
  TeamBarrier() = default;
  // A copy of a world starts with its own, unused barrier.
  TeamBarrier(const TeamBarrier&) {}
  TeamBarrier& operator=(const TeamBarrier&) { return *this; }

  // Called by every thread of a team of `team` (the same number in each); returns when all have
  // arrived. A team of one passes straight through.
  void wait(int team) {
    if (team < 2) return;
    // The generation cannot move before this thread has arrived, so this is the barrier's own.
    const unsigned generation = generation_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) == team - 1) {
      arrived_.store(0, std::memory_order_relaxed);
      generation_.store(generation + 1, std::memory_order_release);
      generation_.notify_all();  // no system call when nobody sleeps on it
      return;
    }
    for (int spins = 0, limit = spin_limit(); spins < limit; ++spins) {
      if (generation_.load(std::memory_order_acquire) != generation) return;
      relax();
    }
    while (generation_.load(std::memory_order_acquire) == generation)
      generation_.wait(generation, std::memory_order_acquire);
  }

 private:
  // Pauses before sleeping: ~10-20 us by default.
  static int spin_limit() {
    static const int limit = [] {
      const char* policy = std::getenv("OMP_WAIT_POLICY");
      if (policy && strcasecmp(policy, "passive") == 0) return 0;
      if (policy && strcasecmp(policy, "active") == 0) return 1 << 30;
      return 512;
    }();
    return limit;
  }
  static void relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<unsigned> generation_{0};
};

}  // namespace rockcal::solver
