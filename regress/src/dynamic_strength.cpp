// Rate-dependent strength: the thesis' DIF law and its jointed extension (eq. 4.4, 4.8-4.12), the
// semi-empirical laws of Table 2.6 and Zhao's (2000) dynamic criteria of Table 2.7.
#include <cmath>

#include "rockcal/regress/rock_models.hpp"

namespace rockcal::regress {

double dynamic_increase_factor(double rate, const DynamicLaw& law) {
  return law.A * std::pow(rate / law.reference_rate, law.B) + law.C;
}

DynamicLaw jointed_dynamic_law(const DynamicLaw& intact, double beta, const Joint& joint,
                               double intact_ucs) {
  // The static Jaeger ratio J(beta) is assumed to hold at every rate (eq. 4.10-4.12).
  const double J = jaeger_normalised_ucs(beta, joint, intact_ucs);
  DynamicLaw law = intact;
  law.A = intact.A * J;
  law.C = intact.C * J;
  return law;
}

double jointed_normalised_dynamic_ucs(double rate, double beta, const DynamicLaw& intact,
                                      const Joint& joint, double intact_ucs) {
  return dynamic_increase_factor(rate, jointed_dynamic_law(intact, beta, joint, intact_ucs));
}

double masuda_strength(double rate, double sigma_us, double C) {
  return C * std::log10(rate) + sigma_us;
}

double zhao1999_strength(double rate, double sigma_us, double rsc, double static_rate) {
  return rsc * std::log10(rate / static_rate) + sigma_us;
}

double grady_lipkin_strength(double rate, double a, double n) { return a * std::pow(rate, n); }

double broken_power_law_dif(double rate, double reference, double low, double high,
                            double break_rate) {
  if (rate < break_rate) return std::pow(rate / reference, low);
  return std::pow(break_rate / reference, low) * std::pow(rate / break_rate, high);
}

double malvar_crawford_dif(double rate, double sigma_us_MPa) {
  // CEB-style law for concrete (Malvar & Crawford 1998), static rate 3e-5 1/s.
  const double static_rate = 3.0e-5;
  const double alpha = 1.0 / (5.0 + sigma_us_MPa / 10.0);
  const double gamma = std::pow(10.0, 6.156 * alpha - 2.0);
  if (rate < 30.0) return std::pow(rate / static_rate, 1.026 * alpha);
  return gamma * std::cbrt(rate / static_rate);
}

double zhao_dynamic_mohr_coulomb(double sigma3, double sigma_ud, double phi) {
  return sigma_ud + sigma3 * passive_coefficient(phi);
}

double zhao_dynamic_cohesion(double sigma_ud, double phi) {
  return sigma_ud * (1.0 - std::sin(phi)) / (2.0 * std::cos(phi));
}

double zhao_dynamic_hoek_brown(double sigma3, double sigma_ud, double m) {
  return sigma3 + sigma_ud * std::sqrt(m * sigma3 / sigma_ud + 1.0);
}

std::vector<RateLawCurve> rate_law_curves(double lo, double hi, int points, double sigma_us) {
  std::vector<RateLawCurve> curves = {{"thesis DIF (A=0.02, B=0.92, C=0.98)", {}, {}},
                                      {"Masuda 1987 (C=13 MPa/decade)", {}, {}},
                                      {"Zhao 1999 (RSC=11.9 MPa)", {}, {}},
                                      {"Lankford 1981 (n=130, break 1e2)", {}, {}},
                                      {"Green-Perkins 1968 (break 1e2)", {}, {}},
                                      {"Olsson 1991 (break 76)", {}, {}},
                                      {"Malvar-Crawford 1998", {}, {}}};
  const DynamicLaw law;
  const double ref = law.reference_rate;
  for (int i = 0; i < points; ++i) {
    const double r = lo * std::pow(hi / lo, double(i) / double(points - 1));
    const double values[] = {dynamic_increase_factor(r, law),
                             masuda_strength(r, sigma_us) / masuda_strength(ref, sigma_us),
                             zhao1999_strength(r, sigma_us) / zhao1999_strength(ref, sigma_us),
                             broken_power_law_dif(r, ref, 1.0 / 131.0, 0.3, 1e2),
                             broken_power_law_dif(r, ref, 1.0 / 144.0, 0.31, 1e2),
                             broken_power_law_dif(r, ref, 0.007, 0.35, 76.0),
                             malvar_crawford_dif(r, sigma_us) / malvar_crawford_dif(ref, sigma_us)};
    for (std::size_t c = 0; c < curves.size(); ++c) {
      curves[c].rate.push_back(r);
      curves[c].dif.push_back(values[c]);
    }
  }
  return curves;
}

}  // namespace rockcal::regress
