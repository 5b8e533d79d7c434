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
//
// Sleeping: a thread about to sleep counts itself in sleepers_ and then looks at the generation
// again; the last thread to arrive moves the generation and then looks at sleepers_. Both pairs are
// sequentially consistent, so at least one of the two sees the other's write: the sleeper sees the
// new generation and does not sleep, or the waker sees the sleeper and wakes it (and a futex wait
// on a generation that has already moved returns at once). Before, the barrier slept and woke
// with std::atomic's wait/notify_all after a release store: two two-thread runs of 2026-12-24 hung
// for good with both threads asleep in it (gdb: one in linear_forces' barrier, one at the step's
// end), once in some 50 million barriers. libstdc++ 12's notify skips the wake when its waiter
// count reads zero, and a load after a release store may be ordered before it, which is the likely
// cause; the protocol here does not depend on it.
#pragma once

#include <strings.h>

#include <atomic>
#include <climits>
#include <cstdlib>

#if defined(__linux__)
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace rockcal::solver {

class TeamBarrier {
  static_assert(sizeof(std::atomic<unsigned>) == sizeof(unsigned) &&
                std::atomic<unsigned>::is_always_lock_free);  // the futex word is the atomic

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
      generation_.store(generation + 1, std::memory_order_seq_cst);
      if (sleepers_.load(std::memory_order_seq_cst) > 0) wake_all();  // no system call otherwise
      return;
    }
    for (int spins = 0, limit = spin_limit(); spins < limit; ++spins) {
      if (generation_.load(std::memory_order_acquire) != generation) return;
      relax();
    }
    sleepers_.fetch_add(1, std::memory_order_seq_cst);
    while (generation_.load(std::memory_order_seq_cst) == generation) sleep_while(generation);
    sleepers_.fetch_sub(1, std::memory_order_release);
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
  // Sleeps until woken, or returns at once when the generation is no longer `seen`.
  void sleep_while(unsigned seen) {
#if defined(__linux__)
    syscall(SYS_futex, reinterpret_cast<unsigned*>(&generation_), FUTEX_WAIT_PRIVATE, seen, nullptr,
            nullptr, 0);
#else
    generation_.wait(seen, std::memory_order_seq_cst);
#endif
  }
  void wake_all() {
#if defined(__linux__)
    syscall(SYS_futex, reinterpret_cast<unsigned*>(&generation_), FUTEX_WAKE_PRIVATE, INT_MAX,
            nullptr, nullptr, 0);
#else
    generation_.notify_all();
#endif
  }
  static void relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<unsigned> generation_{0};
  std::atomic<int> sleepers_{0};  // threads in sleep_while() or about to be
};

}  // namespace rockcal::solver
