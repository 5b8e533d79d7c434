// The damaged-joint kernel (damaged_joints.hpp) against the scalar law it stands in for: on
// joints with random element states, gaps (open, closed, partly closed, level), rotations (zero
// included) and shear stresses, every joint it takes gets the bits advance_interface and
// World::advance_joint give, every joint it leaves is untouched, and it leaves exactly those the
// scalar law must see (intact, removed, breaking, possibly deleted) plus the last count % 4.
#include "damaged_joints.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "flat_joint.hpp"

namespace rockcal::solver {
namespace {

struct Joints {
  int ne = 3;
  std::vector<double> half_length, kn, ks, tensile, cohesion, gap, rotation, tau, entries,
      kinematics;
  std::vector<std::uint8_t> intact, state, removed;
  std::vector<std::int32_t> first_entry, second_entry, ends;
  double tan_phi = 0.7, friction = 0.77;

  IntactJointsView view(bool uniform) {
    return IntactJointsView{nullptr,
                            nullptr,
                            nullptr,
                            nullptr,
                            nullptr,
                            nullptr,
                            ends.data(),
                            ends.data(),
                            half_length.data(),
                            kn.data(),
                            ks.data(),
                            tensile.data(),
                            cohesion.data(),
                            uniform,
                            gap.data(),
                            rotation.data(),
                            tau.data(),
                            intact.data(),
                            state.data(),
                            removed.data(),
                            entries.data(),
                            first_entry.data(),
                            second_entry.data(),
                            kinematics.data(),
                            1e-7,
                            tan_phi,
                            friction,
                            ne};
  }
};

Joints random_joints(std::size_t n, bool uniform, std::uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Joints j;
  j.ends.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const double hl = 1e-4 * (1.0 + 0.5 * u(rng));
    const double kn = 1e14 * (1.0 + 0.3 * u(rng));
    j.half_length.push_back(hl);
    j.kn.push_back(kn);
    j.ks.push_back(kn / 2.5);
    j.tensile.push_back(uniform ? 2e7 : 2e7 * (1.0 + 0.2 * u(rng)));
    j.cohesion.push_back(uniform ? 6e7 : 6e7 * (1.0 + 0.2 * u(rng)));
    // Gaps about the strength's strain, some far open (beyond 2R: deletion check), rotations
    // that close part of an element, some exactly level.
    const int kind = int(rng() % 8);
    double g = 2e-7 * u(rng);
    if (kind == 0) g = 3.0 * hl;
    double th = kind == 1 ? 0.0 : 4e-3 * u(rng);
    if (kind == 2) g = 0.0, th = 0.0;
    j.gap.push_back(g);
    j.rotation.push_back(th);
    bool all_bonded = true;
    for (int e = 0; e < j.ne; ++e) {
      const std::uint8_t s = rng() % 3 == 0 ? std::uint8_t(kBonded) : std::uint8_t(1 + rng() % 2);
      j.state.push_back(s);
      all_bonded = all_bonded && s == kBonded;
      j.tau.push_back(4e7 * u(rng));
    }
    j.intact.push_back(all_bonded || rng() % 10 == 0);
    j.removed.push_back(rng() % 12 == 0);
    j.first_entry.push_back(std::int32_t(2 * k));
    j.second_entry.push_back(std::int32_t(2 * k + 1));
    const double angle = 3.1 * u(rng);
    const double kin[9] = {std::cos(angle), std::sin(angle), 1e-4 * u(rng),
                           1e-4 * u(rng),   1e-4 * u(rng),   1e-4 * u(rng),
                           1e-8 * u(rng),   1e-8 * u(rng),   1e-5 * u(rng)};
    j.kinematics.insert(j.kinematics.end(), kin, kin + 9);
  }
  j.entries.assign(6 * n, -1.0);
  return j;
}

TEST(DamagedJoints, TakenJointsGetTheScalarLawsBitsAndTheOthersAreLeftToIt) {
  if (!intact_joint_kernel_available()) GTEST_SKIP() << "no AVX2 on this processor";
  for (const bool uniform : {false, true}) {
    const std::size_t n = 4003;  // 1000 blocks and a remainder of 3
    Joints wide = random_joints(n, uniform, uniform ? 11 : 12);
    const Joints before = wide;
    std::vector<std::int32_t> list(n), scalar;
    for (std::size_t k = 0; k < n; ++k) list[k] = std::int32_t((k * 7919) % n);  // any order
    advance_damaged_joints(wide.view(uniform), list.data(), n, scalar);
    std::vector<char> left(n, 0);
    for (std::int32_t k : scalar) left[std::size_t(k)] = 1;
    std::size_t taken = 0, open_elements = 0, capped = 0;
    for (std::size_t r = 0; r < n; ++r) {
      const std::size_t k = std::size_t(list[r]);
      const int ne = before.ne;
      // The scalar law on a copy of the joint's state.
      double gap = before.gap[k], rotation = before.rotation[k];
      std::vector<double> tau(before.tau.begin() + k * ne, before.tau.begin() + (k + 1) * ne);
      std::vector<std::uint8_t> state(before.state.begin() + k * ne,
                                      before.state.begin() + (k + 1) * ne);
      bool intact = before.intact[k];
      const double* q = &before.kinematics[9 * k];
      const InterfaceProperties props{before.half_length[k],
                                      before.kn[k],
                                      before.ks[k],
                                      uniform ? before.tensile[0] : before.tensile[k],
                                      uniform ? before.cohesion[0] : before.cohesion[k],
                                      before.tan_phi,
                                      before.friction,
                                      ne};
      const InterfaceResultant res = advance_interface(props, gap, rotation, tau.data(),
                                                       state.data(), intact, q[6], q[7], q[8]);
      const bool must_be_scalar = before.intact[k] || before.removed[k] ||
                                  res.tensile_breaks + res.shear_breaks > 0 ||
                                  gap > 2.0 * props.half_length || r >= n - n % 4;
      EXPECT_EQ(bool(left[k]), must_be_scalar) << "joint " << k;
      if (left[k]) {
        EXPECT_EQ(wide.gap[k], before.gap[k]);
        EXPECT_EQ(wide.entries[6 * k], -1.0);
        continue;
      }
      ++taken;
      for (int e = 0; e < ne; ++e) {
        open_elements += state[e] != kBonded;
        capped += state[e] != kBonded && tau[e] != before.tau[k * ne + e] - props.ks * q[7];
      }
      const double nx = q[0], ny = q[1], tx = -ny, ty = nx;
      const double fx = -res.normal_force * nx + res.shear_force * tx;
      const double fy = -res.normal_force * ny + res.shear_force * ty;
      const double m1 = -res.moment + (q[2] * -fy - q[3] * -fx);
      const double m2 = res.moment + (q[4] * fy - q[5] * fx);
      const double expected[6] = {-fx, -fy, m1, fx, fy, m2};
      EXPECT_EQ(std::memcmp(&wide.entries[6 * k], expected, sizeof expected), 0) << "joint " << k;
      EXPECT_EQ(std::memcmp(&wide.gap[k], &gap, sizeof gap), 0);
      EXPECT_EQ(std::memcmp(&wide.rotation[k], &rotation, sizeof rotation), 0);
      EXPECT_EQ(std::memcmp(&wide.tau[k * ne], tau.data(), ne * sizeof(double)), 0) << k;
      EXPECT_EQ(std::memcmp(&wide.state[k * ne], state.data(), ne), 0);
    }
    // The draw covers what it must: many joints taken, broken elements closed and open, the
    // Coulomb cap acting.
    EXPECT_GT(taken, n / 4);
    EXPECT_GT(open_elements, n / 4);
    EXPECT_GT(capped, 50u);
  }
}

}  // namespace
}  // namespace rockcal::solver
