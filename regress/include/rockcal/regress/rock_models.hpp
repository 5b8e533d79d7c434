// Closed-form rock models of the thesis (papers 2 and 3): Mohr-Coulomb and Hoek-Brown helpers,
// Jaeger's single plane of weakness, the dynamic strength model and the semi-empirical rate laws,
// and the Weibull statistical damage model for jointed rock. Stresses in any consistent unit
// (compression positive), angles in radians.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace rockcal::regress {

// --- Mohr-Coulomb and Hoek-Brown -----------------------------------------------------------------
// Passive coefficient Kp = (1 + sin phi)/(1 - sin phi).
double passive_coefficient(double friction_angle);
// sigma_1 = Kp sigma_3 + 2 c cos(phi)/(1 - sin phi).
double mohr_coulomb_sigma1(double sigma3, double cohesion, double friction_angle);
// UCS of Mohr-Coulomb: 2 c cos(phi)/(1 - sin phi).
double mohr_coulomb_ucs(double cohesion, double friction_angle);
// Generalised Hoek-Brown: sigma_1 = sigma_3 + sigma_ci (m_b sigma_3/sigma_ci + s)^a.
double hoek_brown_sigma1(double sigma3, double sigma_ci, double m_b, double s = 1.0,
                         double a = 0.5);

// Least-squares fits of peak strengths (sigma_3, sigma_1) from confined tests (rockcal confined).
// Mohr-Coulomb: sigma_1 = UCS + Kp sigma_3, a straight line, gives phi = asin((Kp-1)/(Kp+1)) and
// c = UCS (1 - sin phi) / (2 cos phi). Hoek-Brown (s = 1, a = 1/2): (sigma_1 - sigma_3)^2 =
// sigma_ci^2 + m_i sigma_ci sigma_3, a straight line in sigma_3. r2 is the coefficient of
// determination of sigma_1 in both. Needs at least two distinct sigma_3 (else points < 2 and
// the fit is NaN); a Hoek-Brown line with a non-positive intercept has no sigma_ci (NaN).
struct MohrCoulombFit {
  double cohesion, friction_angle, ucs, r2;
  int points;
};
MohrCoulombFit fit_mohr_coulomb(const std::vector<double>& sigma3,
                                const std::vector<double>& sigma1);
struct HoekBrownFit {
  double sigma_ci, m_i, r2;
  int points;
};
HoekBrownFit fit_hoek_brown(const std::vector<double>& sigma3, const std::vector<double>& sigma1);
// Coulomb's envelope of a joint's shear strength from direct shear tests (rockcal shear):
// tau = c + sigma_n tan(phi), a straight line in (sigma_n, tau); r2 of tau. NaN (points 0) with
// fewer than two distinct sigma_n or a negative slope.
struct ShearEnvelopeFit {
  double cohesion, friction_angle, r2;
  int points;
};
ShearEnvelopeFit fit_shear_envelope(const std::vector<double>& sigma_n,
                                    const std::vector<double>& tau);

// --- Jaeger's single plane of weakness (thesis eq. 4.1, 4.2, 5.17) ------------------------------
struct Joint {
  double cohesion;        // c_j
  double friction_angle;  // phi_j
};
struct IntactRock {
  double cohesion;        // c
  double friction_angle;  // phi
};
// Strength along the joint, sigma_3 + 2 (c_j + sigma_3 tan phi_j)/(sin 2b (1 - tan phi_j tan b));
// +infinity where sliding on the joint is impossible (beta <= phi_j, beta = 90 deg).
double jaeger_joint_sigma1(double sigma3, double beta, const Joint& joint);
// Strength of the jointed rock: the lower of sliding on the joint and failure of the intact rock.
double jaeger_sigma1(double sigma3, double beta, const Joint& joint, const IntactRock& intact);
// Same, with the intact strength given directly (uniaxial: sigma_3 = 0).
double jaeger_uniaxial(double beta, const Joint& joint, double intact_ucs);
// Normalised uniaxial strength J(beta) = sigma_1(beta)/sigma_us (eq. 4.2), capped at 1.
double jaeger_normalised_ucs(double beta, const Joint& joint, double intact_ucs);
// Angle of the weakest joint orientation, 45 deg + phi_j/2.
double jaeger_weakest_angle(const Joint& joint);

// --- Dynamic strength (thesis eq. 4.4, 4.8-4.12, Tables 2.6 and 2.7) -----------------------------
struct DynamicLaw {
  double A = 0.02, B = 0.92, C = 0.98;  // intact Hawkesbury fit
  double reference_rate = 0.1;          // eps_r [1/s]
};
// DIF = sigma_ud/sigma_us = A (rate/rate_r)^B + C.
double dynamic_increase_factor(double strain_rate, const DynamicLaw& law);
// The law fitted to measured (rate, DIF) points, DIF = A (rate/rate_r)^B + C, by least squares:
// for each B the best A and C are a straight line's, so B is searched on [0.05, 3] and refined
// (golden section). r2 of the DIF; NaN (points 0) with fewer than three distinct rates.
struct DynamicLawFit {
  DynamicLaw law;
  double r2;
  int points;
};
DynamicLawFit fit_dynamic_law(const std::vector<double>& strain_rates,
                              const std::vector<double>& dif, double reference_rate);
// Jointed: A = A_in J(beta), B = B_in, C = C_in J(beta).
DynamicLaw jointed_dynamic_law(const DynamicLaw& intact, double beta, const Joint& joint,
                               double intact_ucs);
// Jointed dynamic strength normalised by the intact static strength.
double jointed_normalised_dynamic_ucs(double strain_rate, double beta, const DynamicLaw& intact,
                                      const Joint& joint, double intact_ucs);

// Semi-empirical rate laws of Table 2.6, each as dynamic strength for a static strength sigma_us.
double masuda_strength(double strain_rate, double sigma_us, double C = 13.0);
double zhao1999_strength(double strain_rate, double sigma_us, double rsc = 11.9,
                         double static_rate = 1.0);
double grady_lipkin_strength(double strain_rate, double a, double n = 1.0 / 3.0);
// Power laws with a break (Lankford, Green-Perkins, Olsson): DIF relative to reference_rate,
// exponent low below break_rate and high above, continuous at the break.
double broken_power_law_dif(double strain_rate, double reference_rate, double low_exponent,
                            double high_exponent, double break_rate);
double malvar_crawford_dif(double strain_rate, double sigma_us_MPa);
// Zhao 2000 dynamic criteria.
double zhao_dynamic_mohr_coulomb(double sigma3, double sigma_ud, double friction_angle);
double zhao_dynamic_cohesion(double sigma_ud, double friction_angle);
double zhao_dynamic_hoek_brown(double sigma3, double sigma_ud, double m);

struct RateLawCurve {
  std::string name;
  std::vector<double> rate, dif;
};
// Comparison curves (normalised strength vs rate) of the reviewed laws over [lo, hi].
std::vector<RateLawCurve> rate_law_curves(double lo, double hi, int points, double sigma_us_MPa);

// --- Statistical damage model (thesis chapter 5)
// --------------------------------------------------
enum class DamageCriterion { kJaeger, kHoekBrown };
struct DamageInputs {
  double young_modulus = 11.0e3;  // E [MPa]
  double poisson_ratio = 0.2;     // nu
  double sigma3 = 0.0;            // confinement [MPa]
  double strain_parameter = 0.2;  // k: eps_1f = (1 + k) sigma_1f/E_beta
  double beta = 0.0;              // joint orientation [rad]
  DamageCriterion criterion = DamageCriterion::kJaeger;
  // Jaeger inputs. intact_ucs > 0 fixes the intact uniaxial strength directly (the thesis'
  // reference sigma_(90) = 46.88 MPa); otherwise it follows from intact cohesion/friction.
  Joint joint{6.0, 0.0};
  IntactRock intact{0.0, 0.0};
  double intact_ucs = 46.88;
  // Modified Hoek-Brown inputs (Saroglou & Tsiambaos 2008).
  double hb_sigma_c = 46.88, hb_mi = 10.0, hb_k_beta = 1.0;
  // Joint stiffness (Gao 2016); 0 = rigid joint. kn, ks [MPa/m], spacing [m].
  double joint_kn = 0.0, joint_ks = 0.0, joint_spacing = 1.0;
};
struct DamageParameters {
  double failure_stress;       // sigma_1f
  double failure_strain;       // eps_1f
  double deformation_modulus;  // E_beta
  double m, F0;                // Weibull shape and scale
};
struct DamagePoint {
  double strain, stress, damage, damage_rate;  // damage rate dD/d eps
};
// Deformation modulus with joint stiffness (eq. 5.23).
double deformation_modulus(const DamageInputs& in);
// Failure stress of the criterion, E_beta, eps_1f, m and F0 by the extremum method (5.15, 5.16).
DamageParameters damage_parameters(const DamageInputs& in);
// Element strength F (eq. 5.10) at a stress state on the curve.
double element_strength(const DamageInputs& in, double sigma1, double strain);
// One point of the curve at a strain (dD/d eps left 0).
DamagePoint damage_at(const DamageInputs& in, const DamageParameters& p, double strain);
// sigma_1 (solved where implicit), D and dD/d eps along the strain axis.
std::vector<DamagePoint> damage_curve(const DamageInputs& in, double max_strain, int points);

// --- The damage model against a measured curve (thesis Fig 5.6) ---------------------------------
// The points of a measured curve the model is held to: from the start until the stress, past its
// peak, has fallen to post_peak_fraction of it (all of them if it never does). Returns the count.
std::size_t curve_window(const std::vector<double>& stress, double post_peak_fraction = 0.8);
// The uniaxial curve's Weibull part fitted to a measured curve: m and F0 of
// sigma = E eps exp(-(E eps / F0)^m) (eq. 5.7 at sigma_3 = 0, where F = E eps) that minimise the
// squared stress misfit over curve_window(), with E the measured modulus. The strain parameter
// of the extremum method is then k = exp(1/m) - 1 (eq. 5.26). Stresses in any one unit.
struct WeibullFit {
  double m = 0.0, F0 = 0.0;
  double rms = 0.0;  // the fit's RMS stress misfit over the window
  int points = 0;
};
WeibullFit fit_weibull_curve(const std::vector<double>& strain, const std::vector<double>& stress,
                             double young_modulus, double post_peak_fraction = 0.8);
// A model curve held to a measured one over curve_window(): the RMS stress difference (the model
// interpolated at each measured strain; 0 past its last point is not assumed, the window is cut
// there) over the measured peak, and the model's peak strain against the measured one.
struct CurveScore {
  double rms_over_peak = 0.0;
  double peak_strain_error = 0.0;  // (model - measured) / measured
  int points = 0;
};
CurveScore score_curve(const std::vector<double>& model_strain,
                       const std::vector<double>& model_stress, const std::vector<double>& strain,
                       const std::vector<double>& stress, double post_peak_fraction = 0.8);

}  // namespace rockcal::regress
