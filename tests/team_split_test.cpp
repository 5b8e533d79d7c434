// The step's team split (solver/src/team_shares.hpp): shares that tile each range, start on the
// alignment the four-wide passes need, and follow the threads' measured speed.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "team_shares.hpp"

namespace rockcal::solver {
namespace {

// Every thread's share, in team order, for `count` items.
std::vector<std::pair<std::size_t, std::size_t>> shares(const TeamSplit& split, std::size_t count,
                                                        std::size_t align, int team) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (int t = 0; t < team; ++t) out.push_back(split.share_of(count, align, t, team));
  return out;
}

// One window of steps in which thread t was busy busy[t] seconds.
void window(TeamSplit& split, const std::vector<double>& busy) {
  for (int t = 0; t < int(busy.size()); ++t) split.add_busy(t, busy[std::size_t(t)]);
  for (int s = 0; s < TeamSplit::kWindow; ++s) split.step_done();
}

TEST(TeamSplit, SharesTileTheRangeOnTheAlignment) {
  TeamSplit split;
  split.resize(3);
  window(split, {1.0, 0.7, 2.0});  // uneven fractions
  for (const std::size_t count : {0u, 1u, 5u, 10447u, 10448u}) {
    const auto s = shares(split, count, 4, 3);
    EXPECT_EQ(s.front().first, 0u);
    EXPECT_EQ(s.back().second, count);
    for (int t = 0; t < 3; ++t) {
      EXPECT_LE(s[t].first, s[t].second) << count;
      if (t > 0) {
        EXPECT_EQ(s[t].first, s[t - 1].second) << count;
      }
      if (s[t].first < count) {
        EXPECT_EQ(s[t].first % 4, 0u) << count;
      }
    }
  }
}

TEST(TeamSplit, AThreadTwiceAsFastGetsTwoThirdsOfTheWork) {
  TeamSplit split;
  split.resize(2);
  EXPECT_DOUBLE_EQ(split.fraction(0), 0.5);
  // Thread 0 is half as fast: with equal shares it is busy twice as long.
  window(split, {2.0, 1.0});
  // Half the way from 1/2 to 1/3 in one window.
  EXPECT_NEAR(split.fraction(0), 0.5 + 0.5 * (1.0 / 3.0 - 0.5), 1e-12);
  // Later windows measure the new shares at the same speeds and converge to 1/3.
  for (int w = 0; w < 30; ++w) {
    const double f0 = split.fraction(0), f1 = split.fraction(1);
    window(split, {f0 / 0.5, f1 / 1.0});
  }
  EXPECT_NEAR(split.fraction(0), 1.0 / 3.0, 1e-6);
  EXPECT_NEAR(split.fraction(1), 2.0 / 3.0, 1e-6);
  const auto s = shares(split, 3000, 1, 2);
  EXPECT_NEAR(double(s[0].second), 1000.0, 1.0);
}

TEST(TeamSplit, AStalledThreadIsNotStarvedOfWork) {
  TeamSplit split;
  split.resize(2);
  for (int w = 0; w < 20; ++w) window(split, {1000.0, 1e-3});
  EXPECT_NEAR(split.fraction(0), 0.25 / 2 / (0.25 / 2 + 1.0), 0.02);
  EXPECT_GT(split.fraction(0), 0.1);
}

TEST(TeamSplit, ATeamOfAnotherSizeGetsEvenShares) {
  TeamSplit split;
  split.resize(2);
  window(split, {3.0, 1.0});
  // A world stepped inside a caller's parallel region runs as a team of one, or a caller's team.
  EXPECT_EQ(split.share_of(100, 1, 0, 1), std::make_pair(std::size_t(0), std::size_t(100)));
  EXPECT_EQ(split.share_of(100, 4, 1, 4), std::make_pair(std::size_t(24), std::size_t(48)));
}

TEST(TeamBarrier, NoThreadPassesBeforeAllArriveAndEachSeesTheOthersWrites) {
  // Two threads meet 10 000 times (the test suite's OMP_WAIT_POLICY=passive makes each wait
  // sleep); between two meetings each writes its own round number with a plain store. After a
  // meeting every thread must read every other's number of that round: a thread that ran ahead
  // would have written the next one, a write not yet visible would show the previous one.
  constexpr int kTeam = 2, kRounds = 5000;
  TeamBarrier barrier;
  std::vector<long> round(kTeam * 16, -1);  // one cache line apart
  std::vector<int> wrong(kTeam, 0);
#pragma omp parallel num_threads(kTeam)
  {
    const int me = omp_get_thread_num(), team = omp_get_num_threads();
    for (long r = 0; r < kRounds; ++r) {
      round[std::size_t(me) * 16] = r;
      barrier.wait(team);
      for (int t = 0; t < team; ++t) wrong[std::size_t(me)] += round[std::size_t(t) * 16] != r;
      barrier.wait(team);
    }
  }
  for (int t = 0; t < kTeam; ++t) EXPECT_EQ(wrong[std::size_t(t)], 0) << "thread " << t;
}

TEST(TeamBarrier, NoWakeUpIsLostOverManyUnevenMeetings) {
  // Two threads meet 250 000 times after uneven work (a fixed pseudo-random count of pauses,
  // 0-255), so that each is by turns the one that sleeps (the suite's OMP_WAIT_POLICY=passive:
  // every wait sleeps, ~4 s) and the one that wakes. A lost wake-up leaves both asleep for good:
  // the watchdog then fails the test instead of letting it hang. The barrier before this one
  // (std::atomic wait/notify) lost one in a stand-alone build of this loop after 13.8 million
  // meetings with a second such loop beside it; this one ran 2 x 30 million without. So this test
  // catches a protocol that loses wake-ups often, not one that loses one in tens of millions.
  constexpr long kRounds = 250000;
  TeamBarrier barrier;
  std::atomic<long> done{0};
  std::atomic<bool> finished{false};
  std::thread watchdog([&] {
    long last = -1;
    for (int quiet = 0; !finished.load();
         std::this_thread::sleep_for(std::chrono::milliseconds(100))) {
      const long now = done.load();
      quiet = now == last ? quiet + 1 : 0;
      last = now;
      if (quiet >= 100) {  // 10 s without a meeting
        std::fprintf(stderr, "TeamBarrier: both threads asleep after %ld meetings\n", now);
        std::_Exit(1);
      }
    }
  });
#pragma omp parallel num_threads(2)
  {
    const int me = omp_get_thread_num(), team = omp_get_num_threads();
    std::uint32_t x = 12345u + std::uint32_t(me);
    for (long r = 0; r < kRounds; ++r) {
      x = x * 1664525u + 1013904223u;
      for (std::uint32_t k = 0; k < (x >> 24); ++k)
        std::atomic_signal_fence(std::memory_order_seq_cst);
      barrier.wait(team);
      if (me == 0) done.store(r + 1, std::memory_order_relaxed);
    }
  }
  finished = true;
  watchdog.join();
  EXPECT_EQ(done.load(), kRounds);
}

}  // namespace
}  // namespace rockcal::solver
