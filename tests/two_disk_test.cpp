// Two disks joined by a bonded flat joint act as a linear spring Kn = kn * 2R (note 10.1):
// period 2 pi sqrt(m*/Kn), bounded energy error without damping, and the local-damping kinetic
// energy ratio (1 - alpha)/(1 + alpha) per half cycle (note 9.2).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "world.hpp"

namespace rockcal::solver {
namespace {

constexpr double kRadius = 1e-3, kDensity = 2650.0;

// Disks at (0,0) and (2R,0), bonded, separating at v0 with the centre of mass at rest (local
// damping acts on absolute velocities, so a drifting pair would not be symmetric).
World two_disks(double damping, double v0) {
  World w;
  w.control.local_damping = damping;
  w.particles.add(0.0, 0.0, kRadius, kDensity);
  w.particles.add(2 * kRadius, 0.0, kRadius, kDensity);
  FlatJointOptions fj;
  fj.E_star = 10e9;
  fj.tensile_strength = fj.cohesion = 1e30;
  w.joints.add(0, 1, kRadius, kRadius, fj);
  w.particles.vx[0] = -0.5 * v0;
  w.particles.vx[1] = 0.5 * v0;
  w.linear = {fj.E_star, fj.stiffness_ratio, 0.0};
  return w;
}

double spring_stiffness(const World& w) { return w.joints.kn[0] * 2.0 * w.joints.half_length[0]; }
double reduced_mass(const World& w) { return 0.5 * w.particles.mass[0]; }

// Times (linear interpolation) at which the joint gap crosses zero.
std::vector<double> zero_crossings(World& w, long steps) {
  std::vector<double> t;
  double prev = 0.0, time = 0.0;
  for (long s = 0; s < steps; ++s) {
    w.step();
    const double dt = w.timestep;
    time += dt;
    const double g = w.particles.x[1] - w.particles.x[0] - 2 * kRadius;
    if (s > 0 && ((prev < 0) != (g < 0))) t.push_back(time - dt * g / (g - prev));
    prev = g;
  }
  return t;
}

// Mean period from the zero crossings (two per period).
double mean_period(const std::vector<double>& crossings) {
  return 2.0 * (crossings.back() - crossings.front()) / double(crossings.size() - 1);
}

TEST(TwoDisks, PeriodMatchesAnalyticWithSmallStep) {
  World w = two_disks(0.0, 0.01);
  const double T = 2 * std::numbers::pi * std::sqrt(reduced_mass(w) / spring_stiffness(w));
  w.fixed_timestep = T / 200;
  const auto t = zero_crossings(w, 4000);
  ASSERT_GE(t.size(), 30u);
  EXPECT_NEAR(mean_period(t) / T, 1.0, 0.005);
}

TEST(TwoDisks, PeriodFollowsDiscreteRecurrenceWithStableStep) {
  // With the solver's own (stiffness-based) step, the central-difference oscillator has the
  // exact discrete frequency (2/dt) asin(omega dt / 2).
  World w = two_disks(0.0, 0.01);
  w.rebuild();
  const double dt = w.timestep;
  const double omega = std::sqrt(spring_stiffness(w) / reduced_mass(w));
  ASSERT_LT(omega * dt, 2.0) << "stiffness-based timestep must be stable";
  const double discrete = 2.0 * std::numbers::pi / ((2.0 / dt) * std::asin(0.5 * omega * dt));
  const auto t = zero_crossings(w, 3000);
  ASSERT_GE(t.size(), 20u);
  EXPECT_NEAR(mean_period(t) / discrete, 1.0, 0.005);
}

TEST(TwoDisks, UndampedEnergyErrorIsBoundedNotSecular) {
  // Central difference conserves the shadow energy m v(n-1/2) v(n+1/2)/2 + K x(n)^2/2 of a
  // linear oscillator; x(n) is the joint's own (incremental) extension at step n.
  World w = two_disks(0.0, 0.01);
  const double T = 2 * std::numbers::pi * std::sqrt(reduced_mass(w) / spring_stiffness(w));
  w.fixed_timestep = T / 100;
  const double K = spring_stiffness(w), m = w.particles.mass[0];
  double e0 = 0.0, worst = 0.0, early = 0.0, late = 0.0, naive_worst = 0.0;
  const long steps = 100 * 100;
  for (long s = 0; s < steps; ++s) {
    const double u1 = w.particles.vx[0], u2 = w.particles.vx[1];
    w.step();
    const double v1 = w.particles.vx[0], v2 = w.particles.vx[1];
    const double x = w.joints.gap[0];
    const double e = 0.5 * m * (u1 * v1 + u2 * v2) + 0.5 * K * x * x;
    const double naive = 0.5 * m * (v1 * v1 + v2 * v2) + 0.5 * K * x * x;
    if (s == 0) e0 = e;
    worst = std::max(worst, std::fabs(e - e0) / e0);
    naive_worst = std::max(naive_worst, std::fabs(naive - e0) / e0);
    if (s < 10 * 100) early += e;
    if (s >= steps - 10 * 100) late += e;
  }
  EXPECT_LT(worst, 1e-6);                // shadow energy: conserved to round-off
  EXPECT_LT(naive_worst, 0.05);          // the plain energy oscillates by O(omega dt)
  EXPECT_NEAR(late / early, 1.0, 1e-6);  // and nothing drifts over 100 periods
}

TEST(TwoDisks, LocalDampingKineticEnergyRatioPerHalfCycle) {
  const double alpha = 0.3;
  World w = two_disks(alpha, 0.01);
  const double T = 2 * std::numbers::pi * std::sqrt(reduced_mass(w) / spring_stiffness(w));
  w.fixed_timestep = T / 2000;
  // Kinetic energy maxima occur at the passages through equilibrium.
  std::vector<double> maxima;
  double prev_g = 0.0, current_max = 0.0;
  for (long s = 0; s < 6000; ++s) {
    w.step();
    const double g = w.particles.x[1] - w.particles.x[0] - 2 * kRadius;
    const double v1 = w.particles.vx[0], v2 = w.particles.vx[1];
    const double ke = 0.5 * w.particles.mass[0] * (v1 * v1 + v2 * v2);
    current_max = std::max(current_max, ke);
    if (s > 0 && (prev_g < 0) != (g < 0)) {
      maxima.push_back(current_max);
      current_max = 0.0;
    }
    prev_g = g;
  }
  // maxima[0] is the initial kinetic energy's half cycle; compare successive passages.
  ASSERT_GE(maxima.size(), 4u);
  const double expected = (1 - alpha) / (1 + alpha);
  for (std::size_t k = 1; k + 1 < maxima.size(); ++k)
    EXPECT_NEAR(maxima[k + 1] / maxima[k], expected, 0.01 * expected) << "half cycle " << k;
}

}  // namespace
}  // namespace rockcal::solver
