// Flat-joint interface law: the fistPkg two-grain numbers (note 10.4), gapped joints, Coulomb
// slip, pure-shear failure, single-pair vs batch evaluation, and forces as the derivative of the
// stored energy.
#include "flat_joint.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "rng.hpp"
#include "world.hpp"

namespace rockcal::solver {
namespace {

constexpr double kR = 6.25e-3, kDensity = 2650.0;

// Two grains R = 6.25 mm at (0,0) and (0,12.5 mm), lambda 0.8, N_r 4, kn = 2.32e12 Pa/m,
// ks = 1.0087e12 Pa/m (E* = 29 GPa, k* = 2.3), both velocity- and spin-controlled, dt = 1e-6.
World two_grains(double tensile = 1e30, double cohesion = 1e30) {
  World w;
  w.particles.add(0.0, 0.0, kR, kDensity);
  w.particles.add(0.0, 2 * kR, kR, kDensity);
  w.particles.fixed[0] = w.particles.fixed[1] = 1;
  FlatJointOptions fj;
  fj.E_star = 2.32e12 * 2 * kR;
  fj.stiffness_ratio = 2.3;
  fj.radius_multiplier = 0.8;
  fj.element_count = 4;
  fj.tensile_strength = tensile;
  fj.cohesion = cohesion;
  fj.friction_angle = 0.0;
  fj.friction = 0.0;
  w.joints.add(0, 1, kR, kR, fj);
  w.fixed_timestep = 1e-6;
  w.control.local_damping = 0.7;
  return w;
}

// Shear resultant of bond 0 along the current contact tangent t = z x n (the force on piece 2 is
// -F_n n + F_s t).
double shear_resultant(const World& w) {
  const double dx = w.particles.x[1] - w.particles.x[0], dy = w.particles.y[1] - w.particles.y[0];
  const double d = std::hypot(dx, dy);
  return w.slot_fx(0) * (-dy / d) + w.slot_fy(0) * (dx / d);
}

void set_strengths(World& w, double value) { w.joints.set_strength(0, value, value); }

TEST(FlatJoint, ParametersFromDeformability) {
  World w = two_grains();
  EXPECT_NEAR(w.joints.kn[0], 2.32e12, 1e-6 * 2.32e12);
  EXPECT_NEAR(w.joints.ks[0], 1.0087e12, 1e-4 * 1.0087e12);
  EXPECT_DOUBLE_EQ(w.joints.half_length[0], 5e-3);
}

TEST(FlatJoint, TensionCaseAndItsBreakage) {
  World w = two_grains();
  w.particles.vy[1] = 0.05;
  ASSERT_TRUE(w.run(20000));
  EXPECT_NEAR(w.bond_normal_force(0), 2.32e7, 2.32e7 * 1e-3);  // kn A delta, tension
  EXPECT_NEAR(w.bond_moment(0), 0.0, 1.0);
  // Strengths to ~0 and one cycle with the grains at rest: every element breaks in tension.
  set_strengths(w, 1e-3);
  w.particles.vy[1] = 0.0;
  ASSERT_TRUE(w.run(1));
  EXPECT_EQ(w.tensile_breaks, 4);
  EXPECT_EQ(w.bond_normal_force(0), 0.0);
  EXPECT_EQ(w.slot_fy(0), 0.0);
}

TEST(FlatJoint, BendingCaseAndInterlockAfterBreakage) {
  World w = two_grains();
  w.particles.spin[0] = -10.0;
  w.particles.spin[1] = 10.0;
  ASSERT_TRUE(w.run(20000));
  EXPECT_NEAR(std::fabs(w.bond_moment(0)), 7.733e4, 7.733e4 * 1e-3);  // kn I theta
  EXPECT_NEAR(w.bond_normal_force(0), 0.0, 1.0);
  EXPECT_LT(w.bond_moment(0), 0.0);  // resists the positive relative rotation
  set_strengths(w, 1e-3);
  w.particles.spin[0] = w.particles.spin[1] = 0.0;
  ASSERT_TRUE(w.run(1));
  // The open half breaks in tension; the closed half is in compression (its shear strength c > 0
  // is not exceeded), and carries the same load bonded or not.
  EXPECT_EQ(w.tensile_breaks, 2);
  // The closed half still carries kn theta R^3/3 and a compression kn theta R^2/2.
  EXPECT_NEAR(std::fabs(w.bond_moment(0)), 3.867e4, 3.867e4 * 1e-3);
  EXPECT_NEAR(w.bond_normal_force(0), -1.16e7, 1.16e7 * 1e-3);
}

TEST(FlatJoint, PureBendingFirstBreakAtOuterCentroid) {
  // Bonded N_r = 4: the outer centroid sits at 3.75 mm, so the first tensile break occurs at
  // theta = sigma_c / (kn * 3.75 mm).
  const double sigma_c = 5e7;
  World w = two_grains(sigma_c, 1e30);
  w.particles.spin[0] = -0.5;
  w.particles.spin[1] = 0.5;
  double theta_at_break = -1;
  for (int s = 0; s < 100000 && theta_at_break < 0; ++s) {
    ASSERT_TRUE(w.run(1));
    if (w.tensile_breaks > 0) theta_at_break = w.joints.rotation[0];
  }
  const double expected = sigma_c / (2.32e12 * 3.75e-3);
  EXPECT_NEAR(std::fabs(theta_at_break), expected, 1.0e-6 + 1e-3 * expected);
  EXPECT_EQ(w.tensile_breaks, 1);
}

TEST(FlatJoint, GappedJointCarriesNothingUntilTheGapCloses) {
  World w = two_grains();
  w.joints.gap[0] = 1e-4;  // gapped: faces 0.1 mm apart, unbonded
  w.joints.unbond(0);
  w.particles.vy[1] = -0.05;  // approach: 5e-8 m per step
  ASSERT_TRUE(w.run(1999));
  EXPECT_EQ(w.bond_normal_force(0), 0.0);
  ASSERT_TRUE(w.run(2001));  // 4000 steps: closed by 1e-4 m
  const double closure = 4000 * 5e-8 - 1e-4;
  EXPECT_NEAR(w.bond_normal_force(0), -2.32e12 * 0.01 * closure, 2.32e7 * 1e-6);
}

TEST(FlatJoint, UnbondedInterfaceSlipsAtCoulombLimit) {
  World w = two_grains();
  w.joints.unbond(0);  // slit
  w.joints.friction = 0.5;
  w.particles.vy[1] = -0.01;
  ASSERT_TRUE(w.run(1000));  // closed by 1e-5 m
  ASSERT_LT(w.bond_normal_force(0), 0.0);
  w.particles.vy[1] = 0.0;
  w.particles.vx[1] = 0.05;  // shear
  ASSERT_TRUE(w.run(2000));
  const double normal = w.bond_normal_force(0);  // the normal tilts slightly while shearing
  // t = -x here (n = +y): a positive F_s pushes piece 2 back against its +x slip.
  const double shear = shear_resultant(w);
  EXPECT_NEAR(std::fabs(shear), 0.5 * std::fabs(normal), 1e-4 * std::fabs(normal));
  EXPECT_GT(shear, 0.0);
  EXPECT_LT(w.slot_fx(0), 0.0);
}

TEST(FlatJoint, PureShearFailureAtCohesionPlusFrictionTimesCompression) {
  const double c = 2e7, phi = 0.5;  // tan(phi) = 0.5463
  World w = two_grains(1e30, c);
  w.joints.tan_friction_angle = std::tan(phi);
  w.joints.friction = 0.3;
  w.particles.vy[1] = -0.01;
  ASSERT_TRUE(w.run(500));  // uniform compression sigma = -kn * 5e-6 m
  const double sigma = w.bond_normal_force(0) / 0.01;
  ASSERT_LT(sigma, 0.0);
  w.particles.vy[1] = 0.0;
  w.particles.vx[1] = 0.01;
  double peak = 0.0, sigma_at_break = sigma;
  long breaks_at = -1;
  for (int s = 0; s < 200000 && breaks_at < 0; ++s) {
    const double before = std::fabs(shear_resultant(w));
    const double sigma_before = w.bond_normal_force(0) / 0.01;
    ASSERT_TRUE(w.run(1));
    if (w.shear_breaks > 0) {
      breaks_at = s;
      peak = before;
      sigma_at_break = sigma_before;
    }
  }
  ASSERT_GE(breaks_at, 0);
  EXPECT_EQ(w.shear_breaks, 4);  // uniform shear: all elements fail together
  EXPECT_EQ(w.tensile_breaks, 0);
  const double strength = (c - sigma_at_break * std::tan(phi)) * 0.01;
  EXPECT_GT(strength, c * 0.01 * 1.2);  // compression raised the capacity
  EXPECT_NEAR(peak, strength, 2e-3 * strength);
  // Residual: Coulomb with mu on the compression.
  ASSERT_TRUE(w.run(2000));
  EXPECT_NEAR(std::fabs(shear_resultant(w)), 0.3 * std::fabs(w.bond_normal_force(0)),
              1e-6 * strength);
}

// Random interface states for the energy and batch checks.
struct RandomInterface {
  InterfaceProperties p{};
  double gap = 0, rotation = 0;
  double tau[4] = {0, 0, 0, 0};
  std::uint8_t state[4] = {kBonded, kBonded, kBonded, kBonded};
  bool intact = true;
};

RandomInterface random_interface(Random& rng, bool bonded) {
  RandomInterface r;
  r.p = {1e-3, 1e13, 4e12, 1e30, 1e30, 0.7, 0.5, 4};
  r.gap = rng.uniform(-2e-6, 2e-6);
  r.rotation = rng.uniform(-4e-3, 4e-3);
  for (int e = 0; e < 4; ++e) {
    r.tau[e] = rng.uniform(-1e6, 1e6);
    r.state[e] = bonded ? kBonded : (e % 2 ? kBrokenTension : kBrokenShear);
  }
  r.intact = bonded;
  if (bonded)  // an intact interface has one shear stress
    for (int e = 1; e < 4; ++e) r.tau[e] = r.tau[0];
  return r;
}

TEST(FlatJoint, ForcesAreDerivativesOfTheStoredEnergy) {
  Random rng(7);
  for (bool bonded : {true, false}) {
    for (int trial = 0; trial < 50; ++trial) {
      RandomInterface s = random_interface(rng, bonded);
      // Frictionless unbonded elements keep tau after a zero increment only if within limit:
      // use bonded tau for the shear check, unbonded for normal/moment.
      const double h = 1e-12, hr = 1e-9;
      auto energy = [&](double g, double th) {
        return interface_energy(s.p, g, th, s.tau, s.state);
      };
      RandomInterface c = s;
      const InterfaceResultant r =
          advance_interface(c.p, c.gap, c.rotation, c.tau, c.state, c.intact, 0.0, 0.0, 0.0);
      const double dEdg = (energy(s.gap + h, s.rotation) - energy(s.gap - h, s.rotation)) / (2 * h);
      const double dEdt =
          (energy(s.gap, s.rotation + hr) - energy(s.gap, s.rotation - hr)) / (2 * hr);
      const double scale = 1e13 * 2e-3 * 2e-6 + 1.0;
      EXPECT_NEAR(r.normal_force, dEdg, 1e-5 * scale) << "bonded " << bonded;
      EXPECT_NEAR(r.moment, -dEdt, 1e-5 * scale * 1e-3) << "bonded " << bonded;
      if (bonded) {
        // Shear: tau = -ks u_s, E = tau^2 A/(2 ks): dE/du_s = -F_s.
        RandomInterface a = s, b = s;
        const double du = 1e-12;
        advance_interface(a.p, a.gap, a.rotation, a.tau, a.state, a.intact, 0.0, du, 0.0);
        advance_interface(b.p, b.gap, b.rotation, b.tau, b.state, b.intact, 0.0, -du, 0.0);
        const double dEdu = (interface_energy(a.p, a.gap, a.rotation, a.tau, a.state) -
                             interface_energy(b.p, b.gap, b.rotation, b.tau, b.state)) /
                            (2 * du);
        EXPECT_NEAR(r.shear_force, -dEdu, 1e-6 * std::fabs(r.shear_force) + 1e-3);
      }
    }
  }
}

TEST(FlatJoint, IntactFastPathEqualsElementByElementSum) {
  // The closed-form path for fully bonded interfaces must agree with the element sum, and hand
  // over to it on the step of the first break.
  Random rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    RandomInterface fast = random_interface(rng, true);
    fast.p.tensile = rng.uniform(1e6, 4e7);
    fast.p.cohesion = rng.uniform(1e6, 4e7);
    RandomInterface slow = fast;
    slow.intact = false;
    const double dUn = rng.uniform(-1e-7, 1e-7), dUs = rng.uniform(-1e-7, 1e-7);
    const double dth = rng.uniform(-1e-4, 1e-4);
    const InterfaceResultant a = advance_interface(fast.p, fast.gap, fast.rotation, fast.tau,
                                                   fast.state, fast.intact, dUn, dUs, dth);
    const InterfaceResultant b = advance_interface(slow.p, slow.gap, slow.rotation, slow.tau,
                                                   slow.state, slow.intact, dUn, dUs, dth);
    const double scale = std::fabs(b.normal_force) + std::fabs(b.shear_force) + 1.0;
    EXPECT_NEAR(a.normal_force, b.normal_force, 1e-9 * scale);
    EXPECT_NEAR(a.shear_force, b.shear_force, 1e-9 * scale);
    EXPECT_NEAR(a.moment, b.moment, 1e-9 * scale * 1e-3);
    EXPECT_EQ(a.tensile_breaks, b.tensile_breaks);
    EXPECT_EQ(a.shear_breaks, b.shear_breaks);
    EXPECT_EQ(fast.intact, a.tensile_breaks + a.shear_breaks == 0);
    for (int e = 0; e < 4; ++e) EXPECT_EQ(fast.state[e], slow.state[e]);
  }
}

TEST(FlatJoint, BatchLoopAndGatherEqualSinglePairSums) {
  // A small random cluster with random velocities: every particle's gathered load equals the sum
  // of single-pair evaluations of its bonds on a copy of the state.
  Random rng(11);
  World w;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      w.particles.add(2e-3 * i + (j % 2) * 1e-3, 1.732e-3 * j, 1e-3, 2650);
  FlatJointOptions fj;
  fj.tensile_strength = fj.cohesion = 1e30;
  for (std::size_t a = 0; a < w.particles.size(); ++a)
    for (std::size_t b = a + 1; b < w.particles.size(); ++b) {
      const double d =
          std::hypot(w.particles.x[a] - w.particles.x[b], w.particles.y[a] - w.particles.y[b]);
      if (d < 2.01e-3) w.joints.add(int(a), int(b), 1e-3, 1e-3, fj);
    }
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    w.particles.vx[i] = rng.uniform(-0.1, 0.1);
    w.particles.vy[i] = rng.uniform(-0.1, 0.1);
    w.particles.spin[i] = rng.uniform(-50, 50);
  }
  w.linear = {fj.E_star, fj.stiffness_ratio, 0.0};
  w.control.threads = 2;
  ASSERT_TRUE(w.run(20));
  const World before = w;
  w.compute_loads();
  const std::size_t n = w.particles.size();
  std::vector<double> fx(n), fy(n), m(n);
  for (std::size_t k = 0; k < before.joints.size(); ++k) {
    World single = before;
    const int i = single.joints.first[k], j = single.joints.second[k];
    const auto& p = single.particles;
    const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dist = std::hypot(dx, dy);
    const double nx = dx / dist, ny = dy / dist, tx = -ny, ty = nx;
    const double arm = p.radius[i] + 0.5 * (dist - p.radius[i] - p.radius[j]);
    const double cx = p.x[i] + arm * nx, cy = p.y[i] + arm * ny;
    const double dvx =
        (p.vx[j] - p.spin[j] * (cy - p.y[j])) - (p.vx[i] - p.spin[i] * (cy - p.y[i]));
    const double dvy =
        (p.vy[j] + p.spin[j] * (cx - p.x[j])) - (p.vy[i] + p.spin[i] * (cx - p.x[i]));
    const double dt = before.timestep;
    const int ne = single.joints.element_count;
    bool intact = single.joints.intact[k];
    const InterfaceResultant r = advance_interface(
        single.joints.properties(k), single.joints.gap[k], single.joints.rotation[k],
        &single.joints.tau[k * ne], &single.joints.state[k * ne], intact,
        (dvx * nx + dvy * ny) * dt, (dvx * tx + dvy * ty) * dt, (p.spin[j] - p.spin[i]) * dt);
    const double f2x = -r.normal_force * nx + r.shear_force * tx;
    const double f2y = -r.normal_force * ny + r.shear_force * ty;
    fx[j] += f2x, fy[j] += f2y, fx[i] -= f2x, fy[i] -= f2y;
    m[j] += r.moment + (cx - p.x[j]) * f2y - (cy - p.y[j]) * f2x;
    m[i] += -r.moment + (cx - p.x[i]) * (-f2y) - (cy - p.y[i]) * (-f2x);
  }
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    const double scale = 1e-9 * (std::fabs(fx[i]) + std::fabs(fy[i])) + 1e-9;
    EXPECT_NEAR(w.particles.fx[i], fx[i], scale);
    EXPECT_NEAR(w.particles.fy[i], fy[i], scale);
    EXPECT_NEAR(w.particles.moment[i], m[i], scale * 1e-3 + 1e-12);
  }
}

}  // namespace
}  // namespace rockcal::solver

namespace rockcal::solver {
namespace {

TEST(FlatJointSet, SetWidePropertiesCannotBeChangedByALaterJoint) {
  // The element arrays are strided by element_count, and friction is shared: a second joint
  // with other values must be refused, not silently rewrite the first joint's.
  FlatJointSet set;
  FlatJointOptions a;
  set.add(0, 1, 1e-3, 1e-3, a);
  FlatJointOptions b = a;
  b.element_count = a.element_count + 1;
  EXPECT_THROW(set.add(1, 2, 1e-3, 1e-3, b), std::invalid_argument);
  FlatJointOptions c = a;
  c.friction = a.friction + 0.1;
  EXPECT_THROW(set.add(1, 2, 1e-3, 1e-3, c), std::invalid_argument);
  EXPECT_EQ(set.element_count, a.element_count);
  EXPECT_EQ(set.size(), 1u);
  FlatJointOptions stronger = a;  // per-joint values may differ
  stronger.tensile_strength = 2 * a.tensile_strength;
  set.add(1, 2, 1e-3, 1e-3, stronger);
  EXPECT_EQ(set.tensile[1], 2 * a.tensile_strength);
}

}  // namespace
}  // namespace rockcal::solver
