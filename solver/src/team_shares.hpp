// How the step's four-wide passes (the joints' pass, the joints handed back, the linear
// contacts, the particles' gather and integration) split their ranges over the step's team: in
// contiguous shares, one per thread, whose widths follow each thread's measured speed.
//
// Why not the even split: the cores of a machine do not run this loop at one speed. On the 2-vCPU
// development VM one vCPU ran it 1.3-1.6x slower than the other for minutes at a time, and which
// one changes (`taskset -c 0` against `-c 1`, docs/performance.md), so with an even split the fast
// thread waits at every barrier for the slow one. Why not chunks handed out at run time (dynamic,
// guided, or taken from the back of another's share): the split point then moves from step to
// step and phase to phase, and the data near it changes core each time; measured, that cost more
// than the waiting it saved. Here every pass uses the same fractions, so a thread keeps the same
// grains and the same joints (sorted by their first grain) in every pass, and the fractions move
// slowly: every kWindow steps, by half the way to the shares that would have equalised the
// threads' busy times.
//
// Which thread runs a joint or a grain changes no bit: every contact writes only its own state and
// slots, every particle only its own state, and what the threads merge (break counts, the largest
// displacement, crack events sorted by bond) does not depend on the split.
#pragma once

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <utility>
#include <vector>

#include "team_barrier.hpp"

namespace rockcal::solver {

class TeamSplit {
 public:
  static constexpr int kWindow = 32;  // steps between rebalances

  // Even shares for a team of `team` (no change when it already has that size).
  void resize(int team) {
    if (int(busy_.size()) == team) return;
    edge_.resize(std::size_t(team) + 1);
    for (int t = 0; t <= team; ++t) edge_[t] = double(t) / team;
    busy_.assign(std::size_t(team), Busy{});
    steps_ = 0;
  }

  // This thread's share [begin, end) of `count` items, with shares starting at multiples of
  // `align` (inside the step's parallel region; the whole range for a team of one).
  std::pair<std::size_t, std::size_t> share(std::size_t count, std::size_t align = 1) const {
    return share_of(count, align, omp_get_thread_num(), omp_get_num_threads());
  }
  // The same for thread `me` of a team of `team` (a team of another size than the split's, such as
  // a world stepped inside a caller's parallel region, gets even shares).
  std::pair<std::size_t, std::size_t> share_of(std::size_t count, std::size_t align, int me,
                                               int team) const {
    if (team + 1 != int(edge_.size())) {
      const std::size_t units = (count + align - 1) / align;
      return {std::min(count, units * std::size_t(me) / std::size_t(team) * align),
              std::min(count, units * std::size_t(me + 1) / std::size_t(team) * align)};
    }
    return {cut(count, align, me), cut(count, align, me + 1)};
  }
  // Thread t's fraction of every range.
  double fraction(int t) const { return edge_[std::size_t(t) + 1] - edge_[std::size_t(t)]; }
  // Busy seconds of thread t in this window (measured by body_starts/body_ends/barrier; tests
  // add their own).
  void add_busy(int t, double seconds) { busy_[std::size_t(t)].seconds += seconds; }

  // The step's body of this thread starts / ends (its busy time is the time between, less its
  // waits at barrier()).
  void body_starts() {
    if (timing()) mine().since = Clock::now();
  }
  void body_ends() {
    if (!timing()) return;
    Busy& b = mine();
    b.seconds += std::chrono::duration<double>(Clock::now() - b.since).count();
  }
  // The team's barrier (team_barrier.hpp), whose wait does not count as busy.
  void barrier(TeamBarrier& team_barrier) {
    if (!timing()) {
      team_barrier.wait(omp_get_num_threads());
      return;
    }
    Busy& b = mine();
    const auto arrived = Clock::now();
    team_barrier.wait(omp_get_num_threads());
    b.seconds -= std::chrono::duration<double>(Clock::now() - arrived).count();
  }

  // Serial, after each step: every kWindow steps, moves the shares half the way towards those
  // that would have given every thread the same busy time.
  void step_done() {
    if (busy_.size() < 2 || ++steps_ < kWindow) return;
    steps_ = 0;
    rebalance();
  }
  // For a team that runs several steps in one region (World::run_in_team): the steps it may run
  // before the next rebalance is due; then rebalance() at each due step (serially, between two
  // barriers) and count_steps() for all it ran.
  int steps_before_rebalance() const { return kWindow - steps_; }
  void count_steps(long steps) { steps_ = int((steps_ + steps) % kWindow); }

  // Moves the shares half the way towards those that would have equalised the busy times of the
  // window just ended, and starts a new window.
  void rebalance() {
    const std::size_t team = busy_.size();
    if (team < 2) return;
    std::vector<double> speed(team);
    double total = 0.0;
    for (std::size_t t = 0; t < team; ++t) {
      const double width = edge_[t + 1] - edge_[t];
      speed[t] = busy_[t].seconds > 0.0 ? width / busy_[t].seconds : 0.0;
      total += speed[t];
      busy_[t].seconds = 0.0;
    }
    if (!(total > 0.0)) return;
    const double floor = 0.25 / double(team);  // no thread loses all its work to a bad window
    double sum = 0.0;
    std::vector<double> width(team);
    for (std::size_t t = 0; t < team; ++t) {
      const double now = edge_[t + 1] - edge_[t];
      width[t] = std::max(floor, now + 0.5 * (speed[t] / total - now));
      sum += width[t];
    }
    for (std::size_t t = 0; t < team; ++t) edge_[t + 1] = edge_[t] + width[t] / sum;
    edge_[team] = 1.0;
  }

 private:
  using Clock = std::chrono::steady_clock;
  struct alignas(64) Busy {
    double seconds = 0.0;
    Clock::time_point since{};
  };

  bool timing() const { return busy_.size() > 1 && omp_get_num_threads() == int(busy_.size()); }
  Busy& mine() { return busy_[std::size_t(omp_get_thread_num())]; }
  std::size_t cut(std::size_t count, std::size_t align, int t) const {
    const std::size_t units = (count + align - 1) / align;
    return std::min(count, std::size_t(edge_[std::size_t(t)] * double(units) + 0.5) * align);
  }

  std::vector<double> edge_{0.0, 1.0};  // team + 1 fractions, 0 to 1
  std::vector<Busy> busy_;
  int steps_ = 0;
};

}  // namespace rockcal::solver
