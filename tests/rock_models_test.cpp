// Closed-form rock models against hand values and the thesis' findings (chapters 4 and 5).
#include "rockcal/regress/rock_models.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>
#include <vector>

namespace rockcal::regress {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(MohrCoulomb, HandValues) {
  EXPECT_NEAR(passive_coefficient(30 * kDeg), 3.0, 1e-12);
  EXPECT_NEAR(mohr_coulomb_ucs(10.0, 30 * kDeg), 34.641016, 1e-5);
  EXPECT_NEAR(mohr_coulomb_sigma1(5.0, 10.0, 30 * kDeg), 15.0 + 34.641016, 1e-5);
}

TEST(HoekBrown, HandValues) {
  EXPECT_NEAR(hoek_brown_sigma1(10.0, 100.0, 10.0), 10.0 + 100.0 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(hoek_brown_sigma1(0.0, 100.0, 10.0, 0.04, 0.5), 20.0, 1e-9);  // sqrt(s) sigma_ci
}

TEST(StrengthFits, RecoverMohrCoulombAndHoekBrownFromTheirOwnCurves) {
  // Noise-free points of each criterion give its parameters back, with R^2 = 1.
  const std::vector<double> s3 = {0.0, 2.0, 5.0, 10.0};
  std::vector<double> mc, hb;
  for (double x : s3) {
    mc.push_back(mohr_coulomb_sigma1(x, 12.0, 38 * kDeg));
    hb.push_back(hoek_brown_sigma1(x, 80.0, 14.0));
  }
  const MohrCoulombFit m = fit_mohr_coulomb(s3, mc);
  EXPECT_NEAR(m.cohesion, 12.0, 1e-9);
  EXPECT_NEAR(m.friction_angle, 38 * kDeg, 1e-12);
  EXPECT_NEAR(m.r2, 1.0, 1e-12);
  const HoekBrownFit h = fit_hoek_brown(s3, hb);
  EXPECT_NEAR(h.sigma_ci, 80.0, 1e-9);
  EXPECT_NEAR(h.m_i, 14.0, 1e-9);
  EXPECT_NEAR(h.r2, 1.0, 1e-12);
  // A Hoek-Brown rock fitted with Mohr-Coulomb: a straight line through a concave curve, so
  // R^2 < 1 and the UCS intercept above 80.
  const MohrCoulombFit through = fit_mohr_coulomb(s3, hb);
  EXPECT_LT(through.r2, 0.9999);
  EXPECT_GT(through.ucs, 80.0);
  // One sigma_3 only: nothing to fit.
  EXPECT_TRUE(std::isnan(fit_mohr_coulomb({5, 5}, {60, 62}).cohesion));
}

TEST(Jaeger, HandValueAndLimits) {
  const Joint j{6.0, 20 * kDeg};
  // beta = 45: sin 90 = 1, 1 - tan 20 tan 45 = 0.636030
  EXPECT_NEAR(jaeger_joint_sigma1(0.0, 45 * kDeg, j), 12.0 / (1.0 - std::tan(20 * kDeg)), 1e-9);
  EXPECT_NEAR(jaeger_joint_sigma1(0.0, 45 * kDeg, j), 18.8670, 1e-3);
  EXPECT_TRUE(std::isinf(jaeger_joint_sigma1(0.0, 15 * kDeg, j)));  // beta < phi_j: no sliding
  EXPECT_TRUE(std::isinf(jaeger_joint_sigma1(0.0, 90 * kDeg, j)));  // parallel to the load
  EXPECT_NEAR(jaeger_joint_sigma1(0.0, 75 * kDeg, j),
              12.0 / (std::sin(150 * kDeg) * (1.0 - std::tan(20 * kDeg) / std::tan(75 * kDeg))),
              1e-9);
  EXPECT_DOUBLE_EQ(jaeger_normalised_ucs(10 * kDeg, j, 50.0), 1.0);
  EXPECT_DOUBLE_EQ(jaeger_normalised_ucs(90 * kDeg, j, 50.0), 1.0);
  EXPECT_NEAR(jaeger_normalised_ucs(45 * kDeg, j, 50.0), 18.8670 / 50.0, 1e-4);
  // Confinement adds sigma_3 (1 + 2 tan phi_j/(sin 2b (1 - tan phi_j tan b))).
  const double s3 = 4.0;
  EXPECT_NEAR(jaeger_joint_sigma1(s3, 45 * kDeg, j) - jaeger_joint_sigma1(0.0, 45 * kDeg, j),
              s3 * (1.0 + 2.0 * std::tan(20 * kDeg) / (1.0 - std::tan(20 * kDeg))), 1e-9);
  const IntactRock rock{10.0, 30 * kDeg};
  EXPECT_NEAR(jaeger_sigma1(0.0, 10 * kDeg, j, rock), mohr_coulomb_ucs(10.0, 30 * kDeg), 1e-9);
}

TEST(Jaeger, WeakestAngleIs45PlusHalfFriction) {
  for (double phi : {0.0, 10.0, 25.0, 32.0, 40.0}) {
    const Joint j{2.2, phi * kDeg};
    double best = 1e300, best_beta = 0.0;
    for (double b = 0.01; b < 90.0; b += 0.01) {
      const double s = jaeger_joint_sigma1(0.0, b * kDeg, j);
      if (s < best) best = s, best_beta = b;
    }
    EXPECT_NEAR(best_beta, 45.0 + phi / 2.0, 0.011) << "phi_j = " << phi;
    EXPECT_NEAR(jaeger_weakest_angle(j) / kDeg, 45.0 + phi / 2.0, 1e-12);
  }
}

TEST(DynamicStrength, ThesisLawAndJointedScaling) {
  const DynamicLaw law;
  EXPECT_NEAR(dynamic_increase_factor(0.1, law), 1.0, 1e-12);  // A + C at the reference rate
  EXPECT_NEAR(dynamic_increase_factor(10.0, law), 0.02 * std::pow(100.0, 0.92) + 0.98, 1e-12);
  const Joint j{2.2, 32 * kDeg};
  const double J = jaeger_normalised_ucs(45 * kDeg, j, 50.17);
  const DynamicLaw jl = jointed_dynamic_law(law, 45 * kDeg, j, 50.17);
  EXPECT_NEAR(jl.A, 0.02 * J, 1e-12);
  EXPECT_NEAR(jl.C, 0.98 * J, 1e-12);
  EXPECT_DOUBLE_EQ(jl.B, 0.92);
  EXPECT_NEAR(jointed_normalised_dynamic_ucs(0.1, 45 * kDeg, law, j, 50.17), J, 1e-12);
}

TEST(DynamicStrength, TheFitRecoversTheThesisLawFromItsOwnPointsAndRefusesTwoRates) {
  // The thesis' intact law (A 0.02, B 0.92, C 0.98 at 0.1 1/s) sampled at 0.1-100 1/s, with
  // +-0.5 % alternating noise: the fit returns it.
  const DynamicLaw thesis;
  std::vector<double> rates{0.1, 0.3, 1, 3, 10, 30, 100}, dif;
  for (std::size_t i = 0; i < rates.size(); ++i)
    dif.push_back(dynamic_increase_factor(rates[i], thesis) * (i % 2 ? 1.005 : 0.995));
  const DynamicLawFit f = fit_dynamic_law(rates, dif, 0.1);
  EXPECT_EQ(f.points, 7);
  EXPECT_NEAR(f.law.B, 0.92, 0.03);
  EXPECT_NEAR(f.law.A, 0.02, 0.003);
  EXPECT_NEAR(f.law.C, 0.98, 0.02);
  EXPECT_GT(f.r2, 0.999);
  EXPECT_EQ(fit_dynamic_law({0.1, 1, 0.1}, {1, 1.1, 1}, 0.1).points, 0);
}

TEST(DynamicStrength, RateLawsOfTable26) {
  EXPECT_NEAR(masuda_strength(1.0, 170.0), 170.0, 1e-12);
  EXPECT_NEAR(masuda_strength(10.0, 170.0), 183.0, 1e-12);
  EXPECT_NEAR(zhao1999_strength(10.0, 170.0, 11.9, 1.0), 181.9, 1e-12);
  EXPECT_NEAR(grady_lipkin_strength(8.0, 2.0), 4.0, 1e-12);
  // Malvar-Crawford is continuous at 30 1/s by construction of gamma_s.
  EXPECT_NEAR(malvar_crawford_dif(30.0 - 1e-9, 40.0), malvar_crawford_dif(30.0, 40.0), 1e-6);
  EXPECT_NEAR(broken_power_law_dif(1e2 - 1e-9, 0.1, 0.007, 0.35, 1e2),
              broken_power_law_dif(1e2, 0.1, 0.007, 0.35, 1e2), 1e-9);
  const auto curves = rate_law_curves(1e-3, 1e2, 21, 50.0);
  EXPECT_EQ(curves.size(), 7u);
  EXPECT_NEAR(curves[0].dif.front(), dynamic_increase_factor(1e-3, DynamicLaw{}), 1e-12);
}

TEST(DynamicStrength, ZhaoCriteria) {
  EXPECT_NEAR(zhao_dynamic_mohr_coulomb(0.0, 120.0, 30 * kDeg), 120.0, 1e-12);
  EXPECT_NEAR(zhao_dynamic_mohr_coulomb(10.0, 120.0, 30 * kDeg), 150.0, 1e-9);
  EXPECT_NEAR(mohr_coulomb_ucs(zhao_dynamic_cohesion(120.0, 30 * kDeg), 30 * kDeg), 120.0, 1e-9);
  EXPECT_NEAR(zhao_dynamic_hoek_brown(10.0, 100.0, 10.0), 10.0 + 100.0 * std::sqrt(2.0), 1e-9);
}

// Reference parameters of the thesis' sensitivity study (chapter 5, section 4).
DamageInputs reference(double beta_deg, double phi_j_deg = 0.0) {
  DamageInputs in;
  in.young_modulus = 11.0e3;
  in.intact_ucs = 46.88;
  in.sigma3 = 0.0;
  in.poisson_ratio = 0.2;
  in.strain_parameter = 0.2;
  in.joint = {6.0, phi_j_deg * kDeg};
  in.beta = beta_deg * kDeg;
  return in;
}

TEST(DamageModel, UniaxialShapeParameterIsOneOverLnOnePlusK) {
  for (double k : {0.1, 0.2, 0.5, 1.0}) {
    DamageInputs in = reference(30);
    in.strain_parameter = k;
    EXPECT_NEAR(damage_parameters(in).m, 1.0 / std::log(1.0 + k), 1e-12);
  }
}

TEST(DamageModel, PeakEqualsCriterionStrength) {
  for (double beta : {0.0, 30.0, 45.0, 60.0, 90.0}) {
    for (auto criterion : {DamageCriterion::kJaeger, DamageCriterion::kHoekBrown}) {
      DamageInputs in = reference(beta, 20.0);
      in.criterion = criterion;
      const DamageParameters p = damage_parameters(in);
      const double expected = criterion == DamageCriterion::kJaeger
                                  ? jaeger_uniaxial(in.beta, in.joint, in.intact_ucs)
                                  : in.hb_sigma_c;
      EXPECT_NEAR(p.failure_stress, expected, 1e-12);
      EXPECT_NEAR(damage_at(in, p, p.failure_strain).stress, expected, 1e-9 * expected);
      // and it is the maximum of the curve
      double top = 0.0;
      for (const DamagePoint& q : damage_curve(in, 3 * p.failure_strain, 3000))
        top = std::max(top, q.stress);
      EXPECT_LE(top, expected * (1 + 1e-12));
      EXPECT_NEAR(top, expected, 1e-5 * expected) << "beta " << beta;
    }
  }
}

TEST(DamageModel, ConfinedCurvePassesThroughTheCriterionPeak) {
  DamageInputs in = reference(45.0, 20.0);
  in.sigma3 = 5.0;
  in.intact.friction_angle = 30 * kDeg;
  const DamageParameters p = damage_parameters(in);
  EXPECT_NEAR(p.failure_stress, jaeger_joint_sigma1(5.0, 45 * kDeg, in.joint), 1e-9);
  EXPECT_NEAR(damage_at(in, p, p.failure_strain).stress, p.failure_stress, 1e-6 * p.failure_stress);
  const auto curve = damage_curve(in, 2.5 * p.failure_strain, 500);
  for (const DamagePoint& q : curve) {
    EXPECT_GE(q.damage, 0.0);
    EXPECT_LE(q.damage, 1.0);
  }
  EXPECT_GT(curve.back().damage, 0.9);
}

TEST(DamageModel, ScaleParameterIsUShapedWithMinimumAt45PlusHalfPhi) {
  for (double phi : {0.0, 20.0, 30.0}) {
    double best = 1e300, best_beta = -1;
    std::vector<double> F0;
    for (double b = 0.0; b <= 90.0; b += 0.5) {
      F0.push_back(damage_parameters(reference(b, phi)).F0);
      if (F0.back() < best) best = F0.back(), best_beta = b;
    }
    EXPECT_NEAR(best_beta, 45.0 + phi / 2.0, 0.5) << "phi_j " << phi;
    EXPECT_GT(F0.front(), 1.5 * best);  // the arms of the U
    EXPECT_GT(F0.back(), 1.5 * best);
  }
}

TEST(DamageModel, CurvesForBetaAnd90MinusBetaCoincideWithoutJointStiffness) {
  for (double beta : {0.0, 10.0, 20.0, 30.0, 40.0}) {
    const DamageInputs a = reference(beta), b = reference(90.0 - beta);
    const auto ca = damage_curve(a, 0.01, 200), cb = damage_curve(b, 0.01, 200);
    for (std::size_t i = 0; i < ca.size(); ++i)
      ASSERT_NEAR(ca[i].stress, cb[i].stress, 1e-9 * (1 + ca[i].stress)) << beta;
  }
  // With phi_j > 0 or with joint stiffness the symmetry is broken (see damage_model.cpp).
  EXPECT_GT(std::fabs(damage_parameters(reference(30, 20)).failure_stress -
                      damage_parameters(reference(60, 20)).failure_stress),
            1.0);
  DamageInputs stiff30 = reference(30), stiff60 = reference(60);
  stiff30.joint_kn = stiff60.joint_kn = 50e3;  // 50 GPa/m in MPa/m
  stiff30.joint_ks = stiff60.joint_ks = 20e3;
  EXPECT_GT(std::fabs(deformation_modulus(stiff30) - deformation_modulus(stiff60)), 10.0);
  EXPECT_LT(deformation_modulus(stiff30), 11.0e3);
}

}  // namespace
}  // namespace rockcal::regress

namespace rockcal::regress {
namespace {

// sigma = E eps exp(-(E eps / F0)^m): the uniaxial damage curve of chosen m and F0.
std::vector<double> weibull_curve(const std::vector<double>& strain, double E, double m,
                                  double F0) {
  std::vector<double> s;
  for (double e : strain) s.push_back(E * e * std::exp(-std::pow(E * e / F0, m)));
  return s;
}

TEST(DamageFit, TheWeibullPartIsRecoveredFromACurveOfChosenMAndF0) {
  const double E = 11000.0;  // MPa
  std::vector<double> strain;
  for (int i = 1; i <= 800; ++i) strain.push_back(1e-5 * i);
  for (const auto& [m, F0] : {std::pair{4.0, 45.0}, std::pair{5.48, 60.0}, std::pair{2.0, 30.0}}) {
    const std::vector<double> stress = weibull_curve(strain, E, m, F0);
    const WeibullFit f = fit_weibull_curve(strain, stress, E);
    EXPECT_NEAR(f.m / m, 1.0, 1e-3) << m;
    EXPECT_NEAR(f.F0 / F0, 1.0, 1e-3) << m;
    EXPECT_LT(f.rms, 1e-3 * *std::max_element(stress.begin(), stress.end())) << m;
    // The window ends where the stress past the peak has fallen to 80 % of it.
    const std::size_t n = curve_window(stress);
    EXPECT_LT(stress[n - 1], 0.8 * *std::max_element(stress.begin(), stress.end()));
    EXPECT_GE(stress[n - 2], 0.8 * *std::max_element(stress.begin(), stress.end()));
    // Scatter of +-2 % of the peak (a fixed sequence): still within a few per cent.
    std::vector<double> noisy = stress;
    const double peak = *std::max_element(stress.begin(), stress.end());
    std::uint32_t state = 12345;
    for (double& s : noisy) {
      state = state * 1664525u + 1013904223u;
      s += 0.02 * peak * (double(state >> 8) / double(1u << 24) * 2.0 - 1.0);
    }
    const WeibullFit g = fit_weibull_curve(strain, noisy, E);
    EXPECT_NEAR(g.m / m, 1.0, 0.08) << m;
    EXPECT_NEAR(g.F0 / F0, 1.0, 0.02) << m;
  }
}

TEST(DamageFit, TheModelsOwnUniaxialCurveGivesBackItsMAndF0) {
  DamageInputs in;  // the thesis' reference case: E 11 GPa, k 0.2, c_j 6 MPa
  for (const double beta : {0.0, 50.0, 90.0}) {
    in.beta = beta * std::numbers::pi / 180.0;
    const DamageParameters p = damage_parameters(in);
    std::vector<double> strain, stress;
    for (const DamagePoint& q : damage_curve(in, 2.5 * p.failure_strain, 600))
      strain.push_back(q.strain), stress.push_back(q.stress);
    const WeibullFit f = fit_weibull_curve(strain, stress, p.deformation_modulus);
    EXPECT_NEAR(f.m, 1.0 / std::log(1.0 + in.strain_parameter), 1e-3 * f.m) << beta;
    EXPECT_NEAR(f.F0 / p.F0, 1.0, 1e-3) << beta;
  }
}

TEST(DamageFit, TheCurveScoreSeesAWrongShapeAndAWrongPeakStrain) {
  const double E = 11000.0;
  std::vector<double> strain;
  for (int i = 1; i <= 800; ++i) strain.push_back(1e-5 * i);
  const std::vector<double> measured = weibull_curve(strain, E, 4.0, 45.0);
  std::vector<double> grid;
  for (int i = 1; i <= 400; ++i) grid.push_back(2e-5 * i);
  const CurveScore same = score_curve(grid, weibull_curve(grid, E, 4.0, 45.0), strain, measured);
  EXPECT_LT(same.rms_over_peak, 1e-3);
  EXPECT_NEAR(same.peak_strain_error, 0.0, 0.01);
  // A steeper turn-over (m 6) of the same F0: the peak strain F0 m^(-1/m) / E is
  // (6^(-1/6) / 4^(-1/4)) - 1 = 4.95 % later, and the curve misses by several per cent of the peak.
  const CurveScore steep = score_curve(grid, weibull_curve(grid, E, 6.0, 45.0), strain, measured);
  EXPECT_GT(steep.rms_over_peak, 0.03);
  EXPECT_NEAR(steep.peak_strain_error, std::pow(6.0, -1.0 / 6) / std::pow(4.0, -0.25) - 1, 0.01);
}

}  // namespace
}  // namespace rockcal::regress
