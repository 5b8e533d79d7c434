// The Brazilian test: a disc packed in a circular vessel, its elastic stage against the closed-form
// stresses of an elastic disc under diametral load (Frocht; Timoshenko & Goodier 1970, sec. 41),
// and a split along the loaded diameter at failure.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "lab_protocol.hpp"
#include "rockcal/solver/lab_test.hpp"
#include "rockcal/solver/specimen.hpp"
#include "world.hpp"

namespace rockcal::solver {
namespace {

constexpr double kPi = std::numbers::pi;

SpecimenOptions disc(double wd, std::uint64_t seed) {
  SpecimenOptions o;
  o.shape = SpecimenShape::kDisc;
  o.width_over_d = wd;
  o.seed = seed;
  return o;
}

// Closed-form stress (tension +) at (x, y) from the centre of a disc of radius R under two
// opposite line loads P (per unit thickness) at (0, +-R): two Flamant solutions plus the uniform
// tension that frees the rim.
struct Stress {
  double xx, yy;
};
Stress elastic_disc(double x, double y, double R, double P) {
  const double D = 2 * R;
  const double a = R - y, b = R + y;
  const double r1 = x * x + a * a, r2 = x * x + b * b;
  const double f = 2 * P / kPi;
  return {-f * (a * x * x / (r1 * r1) + b * x * x / (r2 * r2) - 1 / D),
          -f * (a * a * a / (r1 * r1) + b * b * b / (r2 * r2) - 1 / D)};
}

TEST(Brazilian, GenesisPacksADiscInItsCircularVessel) {
  const SpecimenOptions o = disc(20, 4);
  const Specimen sp = generate_specimen(o, FlatJointOptions{}, {});
  const double R = 0.5 * o.width;
  double solid = 0.0, outside = 0.0;
  for (std::size_t i = 0; i < sp.particles.size(); ++i) {
    const double r = sp.particles.radius[i];
    solid += kPi * r * r;
    const double reach =
        std::hypot(sp.particles.x[i] - R, sp.particles.y[i] - R) + r - R;  // > 0: beyond the rim
    outside = std::max(outside, reach);
  }
  // Packed to P_m against the ring, every grain inside it up to its packing overlap with the ring
  // (~2 % of a radius on average at P_m / E_pack = 0.02, a few times that in a force chain), the
  // solid area (overlaps counted twice) a little above the cloud's.
  EXPECT_NEAR(sp.report.packing_stress / o.material_pressure, 1.0, o.genesis.pressure_tolerance);
  EXPECT_LT(outside, 0.2 * sp.report.rmin);
  EXPECT_GT(solid / o.vessel_area(), 1.0 - o.porosity);
  EXPECT_LT(solid / o.vessel_area(), 1.0 - o.porosity + 0.05);
  EXPECT_GT(sp.report.coordination_number, 4.0);
}

// Loads an unbreakable disc elastically between the platens and compares the mean stress of the
// grains near its centre (the contact-force formula sigma = -(1/A) sum f l over the contacts in
// a circle) with the closed form averaged over the same circle.
// The grains a platen touches at the start (at zero force): those of its loading arc.
std::vector<std::int32_t> touching(const Wall& wall, const Particles& p) {
  std::vector<std::int32_t> out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double overlap = p.radius[i] - wall.normal_sign * (p.y[i] - wall.position) -
                           (wall.seat.empty() ? 0.0 : wall.seat[i]);
    if (overlap > -1e-12 * p.radius[i]) out.push_back(std::int32_t(i));
  }
  return out;
}

TEST(Brazilian, EachPlatenSeatsOnTheRimGrainsOfItsLoadingArc) {
  // A flat platen on the outermost grain alone let a sandstone disc (w/d 45, seed 6) roll 1.6 deg
  // under the couple of two off-axis contacts and stop at 2.4 MPa, a third of its BTS.
  FlatJointOptions c;
  for (int seed = 1; seed <= 3; ++seed) {
    const SpecimenOptions o = disc(30, std::uint64_t(seed));
    const Specimen sp = generate_specimen(o, c, {});
    const double R = 0.5 * o.width;
    for (const double arc_deg : {0.0, 10.0, 20.0}) {
      World w;
      for (std::size_t i = 0; i < sp.particles.size(); ++i)
        w.particles.add(sp.particles.x[i], sp.particles.y[i], sp.particles.radius[i], o.density);
      LoadingOptions loading;
      loading.brazilian_arc = arc_deg * kPi / 180;
      detail::make_brazilian_protocol()->setup(w, sp, c, loading, 0.02);
      for (const Wall& wall : w.walls) {
        const std::vector<std::int32_t> seated = touching(wall, w.particles);
        if (arc_deg == 0.0) {
          EXPECT_EQ(seated.size(), 1u) << "seed " << seed;  // the outermost grain
          continue;
        }
        // 2 R sin(a) / d ~ 2.6 grain diameters at 10 deg, w/d 30: at least 2 grains, all on the
        // arc and on the platen's side.
        EXPECT_GE(seated.size(), arc_deg == 10.0 ? 2u : 4u) << "seed " << seed;
        for (std::int32_t i : seated) {
          const double dx = w.particles.x[i] - R, dy = w.particles.y[i] - R;
          EXPECT_LE(std::fabs(dx), R * std::sin(0.5 * arc_deg * kPi / 180) + 1e-12);
          EXPECT_LT(wall.normal_sign * dy, 0.0);
          EXPECT_GT(std::hypot(dx, dy) + w.particles.radius[i], 0.9 * R);
        }
      }
    }
  }
}

TEST(Brazilian, TheTestEndsWhenTheDiscHasSplitOpen) {
  // An elastic disc's horizontal diameter grows by ~0.15-0.2 of the platens' approach; a split
  // opens it past half of it (coal, w/d 45, seed 2: 0.19 before the split, 0.54 2000 steps after).
  const auto brazilian = detail::make_brazilian_protocol();
  EXPECT_FALSE(brazilian->failed({1e-3, 1e6, 0.19e-3}));
  EXPECT_TRUE(brazilian->failed({1e-3, 1e6, 0.54e-3}));
  EXPECT_FALSE(brazilian->failed({0.0, 0.0, 0.0}));  // before loading
  // The other tests end on their stress alone.
  EXPECT_FALSE(detail::make_ucs_protocol()->failed({1e-3, 1e6, 5e-3}));
}

TEST(Brazilian, ElasticStageCarriesTheClosedFormStressesOfADisc) {
  FlatJointOptions c;
  c.E_star = 10e9;
  c.stiffness_ratio = 2.0;
  c.tensile_strength = c.cohesion = 5e9;  // elastic throughout
  double ratio_xx = 0.0, ratio_yy = 0.0;
  const int seeds = 3;
  for (int seed = 1; seed <= seeds; ++seed) {
    const SpecimenOptions o = disc(30, std::uint64_t(seed));
    const Specimen sp = generate_specimen(o, c, {});
    World w;
    for (std::size_t i = 0; i < sp.particles.size(); ++i)
      w.particles.add(sp.particles.x[i], sp.particles.y[i], sp.particles.radius[i], o.density);
    for (std::size_t k = 0; k < sp.bonds.size(); ++k) {
      const auto i = sp.bonds.first_index[k], j = sp.bonds.second_index[k];
      w.joints.add(i, j, sp.particles.radius[i], sp.particles.radius[j], c);
    }
    w.linear = {c.E_star, c.stiffness_ratio, c.friction};
    w.skin = 0.4 * sp.report.rmin;
    auto brazilian = detail::make_brazilian_protocol();
    brazilian->setup(w, sp, c, LoadingOptions{}, 0.02);
    w.rebuild();
    // To an axial strain of 1e-3, well inside the elastic stage of a rock disc.
    while (brazilian->measure(w).strain < 1e-3) ASSERT_TRUE(w.run(16));
    const double P = 0.5 * (w.walls[0].force + w.walls[1].force);
    const double R = 0.5 * o.width, a = 0.25 * R;  // the circle: a quarter of the radius
    double sxx = 0.0, syy = 0.0;
    const Particles& p = w.particles;
    for (std::size_t k = 0; k < w.joints.size(); ++k) {
      const auto i = w.joints.first[k], j = w.joints.second[k];
      if (std::hypot(0.5 * (p.x[i] + p.x[j]) - R, 0.5 * (p.y[i] + p.y[j]) - R) > a) continue;
      sxx -= w.slot_fx(k) * (p.x[j] - p.x[i]);
      syy -= w.slot_fy(k) * (p.y[j] - p.y[i]);
    }
    sxx /= kPi * a * a;
    syy /= kPi * a * a;
    // The closed form averaged over the same circle (polar midpoint rule).
    double exx = 0.0, eyy = 0.0, area = 0.0;
    for (int ir = 0; ir < 40; ++ir)
      for (int it = 0; it < 80; ++it) {
        const double r = a * (ir + 0.5) / 40, t = 2 * kPi * (it + 0.5) / 80;
        const Stress s = elastic_disc(r * std::cos(t), r * std::sin(t), R, P);
        exx += s.xx * r, eyy += s.yy * r, area += r;
      }
    ratio_xx += sxx / (exx / area) / seeds;
    ratio_yy += syy / (eyy / area) / seeds;
  }
  // Tension across the loaded diameter, 2P/(pi D) at the centre, and three times that in
  // compression along it (measured: 1.007 and 0.985 of the closed form over seeds 1-3). The
  // platens spread each load over the grains of their 10 deg arc, which the closed form's line
  // loads do not; at the centre that lowers both by ~1 % (Hondros 1959: (sin 2a - a)/a = 0.990
  // for the tension at 2a = 10 deg).
  EXPECT_NEAR(ratio_xx, 1.0, 0.08);
  EXPECT_NEAR(ratio_yy, 1.0, 0.08);
}

TEST(Brazilian, ADiscSplitsAlongTheLoadedDiameterNearTheDirectTensionStrength) {
  // Seed 5 has a loose rim grain that slips under a platen before any bond breaks: the stop
  // waits for the first crack, so its BTS is the split's.
  const FlatJointOptions c;
  for (std::uint64_t seed : {2u, 5u}) {
    LoadingOptions load;
    load.kind = LabTestKind::kBrazilian;
    const LabResult r = run_lab_test(generate_specimen(disc(20, seed), c, {}), c, load, {});
    ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
    double share = -1.0;
    for (const auto& [name, value] : r.extra_results)
      if (std::string(name) == "central_crack_share") share = value;
    EXPECT_GT(share, 0.5) << seed << ": " << r.message;
    SpecimenOptions rectangle = disc(20, seed);
    rectangle.shape = SpecimenShape::kRectangle;
    load.kind = LabTestKind::kDirectTension;
    const LabResult dt = run_lab_test(generate_specimen(rectangle, c, {}), c, load, {});
    ASSERT_EQ(dt.status, RunStatus::kCompleted) << dt.message;
    // BTS = 2F/(pi D) at the peak, within the band rock and bonded-particle models give around
    // the direct tension strength (DT/BTS 0.7-1.4; docs/brazilian.md).
    EXPECT_GT(r.peak_stress / dt.peak_stress, 0.7) << seed;
    EXPECT_LT(r.peak_stress / dt.peak_stress, 1.4) << seed;
  }
}

}  // namespace
}  // namespace rockcal::solver
