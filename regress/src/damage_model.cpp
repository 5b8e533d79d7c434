// Weibull statistical damage model for rock with one persistent joint (thesis chapter 5).
//   D = 1 - exp(-(F/F0)^m),  sigma_1 = E eps_1 exp(-(F/F0)^m) + nu sigma_3       (5.7)
//   F = f(sigma) E eps_1 / (sigma_1 - nu sigma_3)                                  (5.10)
//   extremum method: m = 1/ln(E eps_1f/(sigma_1f - nu sigma_3)), F0 = m^(1/m) F_f (5.15, 5.16)
// E is the rock-mass deformation modulus E_beta (eq. 5.23), so that under uniaxial load
// eps_1f = (1 + k) sigma_1f/E_beta gives m = 1/ln(1 + k) (5.26).
//
// Why the curves for beta and 90 - beta coincide in the thesis' reference case (phi_j = 0, no
// joint stiffness): the joint branch of Jaeger's criterion is then sigma_3 + 2 c_j/sin 2beta and
// sin 2beta = sin 2(90 - beta); m depends only on k, F0 only on sigma_1f, and E_beta = E. For
// phi_j > 0 the factor (1 - tan phi_j cot beta) breaks the symmetry (the weakest angle moves to
// 45 + phi_j/2 and the sliding window to phi_j < beta < 90), and joint stiffness breaks it through
// E_beta, which depends on cos^2 beta alone.
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "rockcal/regress/rock_models.hpp"

namespace rockcal::regress {
namespace {

// Intact strength under sigma_3: the given uniaxial strength plus Kp sigma_3, or Mohr-Coulomb.
double intact_strength(const DamageInputs& in) {
  return in.intact_ucs > 0
             ? in.intact_ucs + passive_coefficient(in.intact.friction_angle) * in.sigma3
             : mohr_coulomb_sigma1(in.sigma3, in.intact.cohesion, in.intact.friction_angle);
}

// Whether the failure is by sliding on the joint (Jaeger's joint branch governs).
bool joint_governs(const DamageInputs& in) {
  return jaeger_joint_sigma1(in.sigma3, in.beta, in.joint) < intact_strength(in);
}

double failure_stress(const DamageInputs& in) {
  if (in.criterion == DamageCriterion::kHoekBrown)
    return in.sigma3 +
           in.hb_sigma_c * std::sqrt(in.hb_k_beta * in.hb_mi * in.sigma3 / in.hb_sigma_c + 1.0);
  return std::fmin(intact_strength(in), jaeger_joint_sigma1(in.sigma3, in.beta, in.joint));
}

}  // namespace

double deformation_modulus(const DamageInputs& in) {
  if (in.joint_kn <= 0.0 || in.joint_ks <= 0.0) return in.young_modulus;
  const double c2 = std::cos(in.beta) * std::cos(in.beta), s2 = 1.0 - c2;
  const double d = in.joint_spacing;
  return 1.0 / (1.0 / in.young_modulus + c2 * (c2 / (d * in.joint_kn) + s2 / (d * in.joint_ks)));
}

double element_strength(const DamageInputs& in, double sigma1, double strain) {
  const double E = deformation_modulus(in), s3 = in.sigma3;
  double f;
  if (in.criterion == DamageCriterion::kHoekBrown) {
    f = std::sqrt(std::fmax(
        0.0, (sigma1 - s3) * (sigma1 - s3) - in.hb_k_beta * in.hb_mi * in.hb_sigma_c * s3));
  } else if (joint_governs(in)) {
    const double tj = std::tan(in.joint.friction_angle);
    // eq. 5.18 with Jaeger's cot form (see strength_criteria.cpp)
    f = sigma1 - (1.0 + 2.0 * tj / (std::sin(2.0 * in.beta) * (1.0 - tj / std::tan(in.beta)))) * s3;
  } else {
    f = sigma1 - passive_coefficient(in.intact.friction_angle) * s3;
  }
  return std::fmax(0.0, f) * E * strain / (sigma1 - in.poisson_ratio * s3);
}

DamageParameters damage_parameters(const DamageInputs& in) {
  if (!(in.young_modulus > 0) || !(in.strain_parameter > 0) || in.sigma3 < 0)
    throw std::invalid_argument("damage model: E > 0, k > 0 and sigma_3 >= 0 are required");
  DamageParameters p;
  p.failure_stress = failure_stress(in);
  p.deformation_modulus = deformation_modulus(in);
  p.failure_strain = (1.0 + in.strain_parameter) * p.failure_stress / p.deformation_modulus;
  const double ratio =
      p.deformation_modulus * p.failure_strain / (p.failure_stress - in.poisson_ratio * in.sigma3);
  if (!(ratio > 1.0))
    throw std::invalid_argument("damage model: E eps_1f must exceed sigma_1f - nu sigma_3");
  p.m = 1.0 / std::log(ratio);
  const double Ff = element_strength(in, p.failure_stress, p.failure_strain);
  p.F0 = std::pow(p.m, 1.0 / p.m) * Ff;
  return p;
}

DamagePoint damage_at(const DamageInputs& in, const DamageParameters& par, double eps) {
  const double E = par.deformation_modulus, s3 = in.sigma3, nu = in.poisson_ratio;
  // sigma_1 is implicit when sigma_3 > 0: damped fixed-point iteration from the undamaged value
  // (the right-hand side varies slowly with sigma_1); explicit when sigma_3 = 0.
  double sigma = E * eps + nu * s3, damage = 0.0;
  for (int it = 0; it < 500; ++it) {
    const double F = element_strength(in, sigma, eps);
    damage = 1.0 - std::exp(-std::pow(F / par.F0, par.m));
    const double next = E * eps * (1.0 - damage) + nu * s3;
    const double change = std::fabs(next - sigma);
    if (s3 == 0.0 || change <= 1e-14 * std::fabs(next)) {
      sigma = next;
      break;
    }
    sigma = 0.5 * (sigma + next);
  }
  return {eps, sigma, damage, 0.0};
}

std::vector<DamagePoint> damage_curve(const DamageInputs& in, double max_strain, int points) {
  const DamageParameters par = damage_parameters(in);
  std::vector<DamagePoint> out;
  for (int i = 1; i <= points; ++i) out.push_back(damage_at(in, par, max_strain * i / points));
  for (std::size_t i = 0; i < out.size(); ++i) {  // dD/d eps by central differences
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 < out.size() ? i + 1 : i;
    out[i].damage_rate = (out[b].damage - out[a].damage) / (out[b].strain - out[a].strain);
  }
  return out;
}

}  // namespace rockcal::regress
