// Fits on synthetic data with known coefficients (Ceres system-test style): the coefficients are
// recovered within their standard errors and the residual measures are right.
#include "rockcal/regress/fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace rockcal::regress {
namespace {

// Deterministic Gaussian noise (Box-Muller on a fixed LCG, independent of the library).
struct Noise {
  std::uint64_t s;
  double uniform() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return (double(s >> 11) + 0.5) * 0x1.0p-53;
  }
  double gauss() {
    return std::sqrt(-2 * std::log(uniform())) * std::cos(6.283185307179586 * uniform());
  }
};

void expect_recovered(const FitResult& r, const std::vector<double>& truth) {
  ASSERT_TRUE(r.converged) << r.message;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    ASSERT_TRUE(std::isfinite(r.standard_errors[k]));
    EXPECT_GT(r.standard_errors[k], 0.0);
    EXPECT_NEAR(r.coefficients[k], truth[k], 3.0 * r.standard_errors[k]) << "coefficient " << k;
  }
}

TEST(Fit, LogLinearRecoversPoissonRelation) {
  Noise noise{1};
  FitData d;
  for (int i = 0; i < 40; ++i) {
    const double k = 1.4 + 2.2 * i / 39.0;
    d.x.push_back({k});
    d.y.push_back(0.155 * std::log(k) + 0.053 + 0.004 * noise.gauss());
  }
  const FitResult r = fit("log_linear", d);
  expect_recovered(r, {0.155, 0.053});
  EXPECT_LT(r.standard_errors[0], 0.01);
  EXPECT_GT(r.r2, 0.95);
  EXPECT_NEAR(r.rmse, 0.004, 0.0015);
}

TEST(Fit, ThesisUcsRelationFrom85Sets) {
  Noise noise{2};
  const std::vector<double> truth = {-0.056, 0.777, 0.1419, 2.126, 1.167};
  FitData d;
  for (int i = 0; i < 85; ++i) {
    const double k = 1.4 + 2.2 * noise.uniform(),
                 tanphi = std::tan((15 + 30 * noise.uniform()) * 0.0174533);
    const double c = 20 + 60 * noise.uniform(), E = 10 + 50 * noise.uniform(),
                 t = 2 + 20 * noise.uniform();
    d.x.push_back({k, tanphi, E / c, t / c});
    const double y =
        truth[0] * k + truth[1] * tanphi + truth[2] * E / c + truth[3] * t / c + truth[4];
    d.y.push_back(y * (1 + 0.02 * noise.gauss()));
  }
  const FitResult r = fit("thesis_ucs", d);
  expect_recovered(r, truth);
  EXPECT_GT(r.r2, 0.9);
  EXPECT_LT(r.aarep, 0.03);
}

TEST(Fit, DynamicIncreaseFactorLaw) {
  Noise noise{3};
  FitData d;
  for (int i = 0; i < 30; ++i) {
    const double rate = std::pow(10.0, -3.0 + 5.0 * i / 29.0);
    d.x.push_back({rate / 0.1});
    d.y.push_back((0.02 * std::pow(rate / 0.1, 0.92) + 0.98) * (1 + 0.01 * noise.gauss()));
  }
  const FitResult r = fit("dif_power", d);
  expect_recovered(r, {0.02, 0.92, 0.98});
}

TEST(Fit, RobustLossResistsOutliers) {
  Noise noise{4};
  FitData d;
  for (int i = 0; i < 40; ++i) {
    const double k = 1.4 + 2.2 * i / 39.0;
    d.x.push_back({k});
    d.y.push_back(0.155 * std::log(k) + 0.053 + 0.002 * noise.gauss() + (i % 10 == 3 ? 0.3 : 0.0));
  }
  FitOptions robust;
  robust.loss = "cauchy";
  robust.loss_scale = 0.01;
  const FitResult plain = fit("log_linear", d), r = fit("log_linear", d, robust);
  EXPECT_LT(std::fabs(r.coefficients[1] - 0.053), 0.01);
  EXPECT_GT(std::fabs(plain.coefficients[1] - 0.053), 3 * std::fabs(r.coefficients[1] - 0.053));
}

TEST(Fit, DiscrepancyMeasuresByHand) {
  EXPECT_NEAR(r_squared({1, 2, 3}, {1, 2, 4}), 1.0 - 1.0 / 2.0, 1e-12);
  EXPECT_NEAR(aarep({1, 2, 4}, {1.1, 2, 3}), (0.1 + 0 + 0.25) / 3.0, 1e-12);
}

TEST(Fit, BadInputIsRefused) {
  FitData d{{{1.0}, {2.0}}, {0.1, 0.2}};
  EXPECT_THROW(fit("log_linear", d), std::invalid_argument);  // n <= p
  EXPECT_THROW(fit("no_such_model", d), std::invalid_argument);
  FitData nan{{{1.0}, {2.0}, {3.0}}, {0.1, NAN, 0.3}};
  EXPECT_THROW(fit("log_linear", nan), std::invalid_argument);
}

}  // namespace
}  // namespace rockcal::regress

namespace rockcal::regress {
namespace {

TEST(Fit, ConstantVariableIsRefusedNotReportedConverged) {
  // All k* equal: ln k* carries no information, the Jacobian is rank deficient; the old code
  // returned the initial guess as "converged" with NaN standard errors.
  FitData d{{{2.0}, {2.0}, {2.0}, {2.0}}, {0.12, 0.16, 0.2, 0.22}};
  try {
    fit("log_linear", d);
    FAIL() << "accepted a constant k_star";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("k_star is constant"), std::string::npos) << e.what();
  }
}

TEST(Fit, RefusesXOutsideTheModelsDomainInsteadOfCrashing) {
  // ln(k*) of a k* <= 0 used to reach the covariance step as NaN and crash there.
  FitData d{{{1.5}, {2.0}, {-1.0}, {3.0}}, {0.12, 0.16, 0.2, 0.22}};
  try {
    fit("log_linear", d);
    FAIL() << "accepted k_star = -1";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("k_star must be > 0 for log_linear"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("row 2: -1"), std::string::npos) << e.what();
  }
  FitData ok{{{1.5}, {2.0}, {2.5}, {3.0}}, {0.12, 0.16, 0.2, 0.22}};
  FitOptions bad_scale;
  bad_scale.loss = "huber";
  bad_scale.loss_scale = -1.0;
  EXPECT_THROW(fit("log_linear", ok, bad_scale), std::invalid_argument);
  bad_scale.loss_scale = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fit("log_linear", ok, bad_scale), std::invalid_argument);
}

}  // namespace
}  // namespace rockcal::regress
