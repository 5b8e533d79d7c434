// Mohr-Coulomb, Hoek-Brown and Jaeger's plane-of-weakness criteria (thesis eq. 4.1, 4.2, 5.17).
#include <cmath>
#include <limits>
#include <numbers>

#include "rockcal/regress/rock_models.hpp"

namespace rockcal::regress {

double passive_coefficient(double phi) { return (1.0 + std::sin(phi)) / (1.0 - std::sin(phi)); }

double mohr_coulomb_ucs(double c, double phi) {
  return 2.0 * c * std::cos(phi) / (1.0 - std::sin(phi));
}

double mohr_coulomb_sigma1(double sigma3, double c, double phi) {
  return passive_coefficient(phi) * sigma3 + mohr_coulomb_ucs(c, phi);
}

double hoek_brown_sigma1(double sigma3, double sigma_ci, double m_b, double s, double a) {
  return sigma3 + sigma_ci * std::pow(m_b * sigma3 / sigma_ci + s, a);
}

double jaeger_joint_sigma1(double sigma3, double beta, const Joint& j) {
  // Jaeger (1960) with beta the joint's angle from the plane normal to the load:
  //   sigma_1 = sigma_3 + 2 (c_j + sigma_3 tan phi_j) / (sin 2beta (1 - tan phi_j cot beta)).
  // The thesis prints (1 - tan phi_j tan beta) in eq. 4.1/4.2/5.17; with beta from the horizontal
  // that would put the weakest angle at 45 - phi_j/2 and allow sliding for beta < phi_j,
  // contradicting its own branch "intact when beta < phi_j", its weakest angle 45 + phi_j/2 and
  // Table 4.7 (minimum near 60 deg for phi_j = 32). The cot form satisfies all three.
  // Sliding needs phi_j < beta < 90 deg; elsewhere the denominator is <= 0 or sin 2beta = 0.
  const double denominator =
      std::sin(2.0 * beta) * (1.0 - std::tan(j.friction_angle) / std::tan(beta));
  if (!(beta > j.friction_angle) || !(beta < 0.5 * std::numbers::pi) || denominator <= 0.0)
    return std::numeric_limits<double>::infinity();
  return sigma3 + 2.0 * (j.cohesion + sigma3 * std::tan(j.friction_angle)) / denominator;
}

double jaeger_sigma1(double sigma3, double beta, const Joint& j, const IntactRock& intact) {
  return std::fmin(jaeger_joint_sigma1(sigma3, beta, j),
                   mohr_coulomb_sigma1(sigma3, intact.cohesion, intact.friction_angle));
}

double jaeger_uniaxial(double beta, const Joint& j, double intact_ucs) {
  return std::fmin(jaeger_joint_sigma1(0.0, beta, j), intact_ucs);
}

double jaeger_normalised_ucs(double beta, const Joint& j, double intact_ucs) {
  return jaeger_uniaxial(beta, j, intact_ucs) / intact_ucs;
}

double jaeger_weakest_angle(const Joint& j) {
  return 0.25 * std::numbers::pi + 0.5 * j.friction_angle;
}

}  // namespace rockcal::regress
