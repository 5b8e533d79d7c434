// Regular hexagonal packing of equal bonded disks under a homogeneous strain: rotations stay zero
// by symmetry, so the affine solution is exact (note 10.2):
//   E_2D = 2 sqrt(3) Kn (Kn + Ks)/(3 Kn + Ks),  nu_2D = (Kn - Ks)/(3 Kn + Ks).
// This checks the flat-joint normal and shear stiffness together with the Love-Weber stress.
#include <gtest/gtest.h>

#include <cmath>

#include "world.hpp"

namespace rockcal::solver {
namespace {

struct Moduli {
  double E, nu;
};

Moduli measure(double stiffness_ratio) {
  const double R = 1e-3;
  const int nx = 14, ny = 14;
  World w;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      w.particles.add(2 * R * i + (j % 2) * R, std::sqrt(3.0) * R * j, R, 2650.0);
  FlatJointOptions fj;
  fj.E_star = 20e9;
  fj.stiffness_ratio = stiffness_ratio;
  fj.tensile_strength = fj.cohesion = 1e30;
  for (std::size_t a = 0; a < w.particles.size(); ++a)
    for (std::size_t b = a + 1; b < w.particles.size(); ++b)
      if (std::hypot(w.particles.x[a] - w.particles.x[b], w.particles.y[a] - w.particles.y[b]) <
          2.001 * R)
        w.joints.add(int(a), int(b), R, R, fj);
  w.linear = {fj.E_star, fj.stiffness_ratio, 0.0};
  // Uniaxial strain eps_yy imposed in one step through prescribed velocities (no rotation).
  const double strain = 1e-6, dt = 1e-7;
  w.fixed_timestep = dt;
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    w.particles.fixed[i] = 1;
    w.particles.vy[i] = strain / dt * w.particles.y[i];
  }
  // One evaluation: the joints take the increment v dt (the leapfrog velocity that brought the
  // configuration here), so they carry exactly the imposed strain.
  w.compute_loads();
  // Love-Weber stress, tension positive: sigma = -(1/A) sum f_on_second (x) branch. Each disk
  // owns one bond of each of the three lattice directions and an area 2 sqrt(3) R^2, so the
  // stress is the sum over directions of the mean -f (x) l of interior bonds (2 rows from the
  // edges) in that direction, over the cell area.
  auto interior = [&](int p) {
    const int i = p % nx, j = p / nx;
    return i >= 2 && i < nx - 2 && j >= 2 && j < ny - 2;
  };
  double sum_xx[3] = {0, 0, 0}, sum_yy[3] = {0, 0, 0};
  long count[3] = {0, 0, 0};
  for (std::size_t k = 0; k < w.joints.size(); ++k) {
    const int a = w.joints.first[k], b = w.joints.second[k];
    if (!interior(a) || !interior(b)) continue;
    const double lx = w.particles.x[b] - w.particles.x[a];
    const double ly = w.particles.y[b] - w.particles.y[a];
    const int direction = std::fabs(ly) < 0.5 * R ? 0 : (lx * ly > 0 ? 1 : 2);
    sum_xx[direction] -= w.slot_fx(k) * lx;
    sum_yy[direction] -= w.slot_fy(k) * ly;
    ++count[direction];
  }
  const double area = 2.0 * std::sqrt(3.0) * R * R;
  double sxx = 0, syy = 0;
  for (int d = 0; d < 3; ++d) {
    sxx += sum_xx[d] / double(count[d]) / area;
    syy += sum_yy[d] / double(count[d]) / area;
  }
  // sigma_yy = (lambda + 2 mu) eps, sigma_xx = lambda eps.
  const double lambda = sxx / strain, modulus = syy / strain, mu = 0.5 * (modulus - lambda);
  return {4 * mu * (lambda + mu) / (lambda + 2 * mu), lambda / (lambda + 2 * mu)};
}

class HexagonalPacking : public ::testing::TestWithParam<double> {};

TEST_P(HexagonalPacking, MatchesAffineClosedForm) {
  const double k_star = GetParam();
  const double Kn = 20e9;  // kn * 2R with lambda = 1 and equal disks: Kn = E* (unit depth)
  const double Ks = Kn / k_star;
  const double E = 2 * std::sqrt(3.0) * Kn * (Kn + Ks) / (3 * Kn + Ks);
  const double nu = (Kn - Ks) / (3 * Kn + Ks);
  const Moduli m = measure(k_star);
  EXPECT_NEAR(m.E / E, 1.0, 0.01) << "k* = " << k_star;
  if (k_star == 1.0) {
    EXPECT_NEAR(m.nu, 0.0, 0.01);
  } else {
    EXPECT_NEAR(m.nu / nu, 1.0, 0.01) << "k* = " << k_star;
  }
}

INSTANTIATE_TEST_SUITE_P(StiffnessRatios, HexagonalPacking, ::testing::Values(1.0, 2.0, 4.0));

}  // namespace
}  // namespace rockcal::solver
