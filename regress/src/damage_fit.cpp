// The damage model against a measured stress-strain curve (rock_models.hpp): the Weibull part of
// the uniaxial curve fitted to it, and a model curve scored against it over the same window.
//
// Under uniaxial load F = E eps (eq. 5.10 with f = sigma_1), so the curve is
// E eps exp(-(E eps / F0)^m): m sets how sharply it turns over and F0 where. For a fixed m the
// misfit has one minimum in ln F0, and over m (on a log scale) it is smooth, so a scan of each
// followed by a golden-section refinement finds the least-squares pair without a starting guess.
#include <algorithm>
#include <cmath>
#include <limits>

#include "rockcal/regress/rock_models.hpp"

namespace rockcal::regress {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Minimum of f on [lo, hi]: a scan of `samples` points, then golden sections around the best.
template <typename F>
std::pair<double, double> minimise(F f, double lo, double hi, int samples) {
  double best_x = lo, best = kInf;
  const double step = (hi - lo) / (samples - 1);
  for (int i = 0; i < samples; ++i) {
    const double x = lo + step * i, v = f(x);
    if (v < best) best = v, best_x = x;
  }
  double a = std::max(lo, best_x - step), b = std::min(hi, best_x + step);
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - r * (b - a), d = a + r * (b - a), fc = f(c), fd = f(d);
  for (int it = 0; it < 60; ++it) {
    if (fc < fd)
      b = d, d = c, fd = fc, c = b - r * (b - a), fc = f(c);
    else
      a = c, c = d, fc = fd, d = a + r * (b - a), fd = f(d);
  }
  const double x = 0.5 * (a + b), v = f(x);
  return v < best ? std::pair{x, v} : std::pair{best_x, best};
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  const auto it = std::upper_bound(x.begin(), x.end(), at);
  if (it == x.begin()) return y.front() * at / x.front();  // the model starts from the origin
  if (it == x.end()) return y.back();
  const std::size_t i = std::size_t(it - x.begin());
  const double t = (at - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + t * (y[i] - y[i - 1]);
}

std::size_t peak_index(const std::vector<double>& stress) {
  return std::size_t(std::max_element(stress.begin(), stress.end()) - stress.begin());
}

}  // namespace

std::size_t curve_window(const std::vector<double>& stress, double post_peak_fraction) {
  if (stress.empty()) return 0;
  const std::size_t peak = peak_index(stress);
  for (std::size_t i = peak; i < stress.size(); ++i)
    if (stress[i] < post_peak_fraction * stress[peak]) return i + 1;
  return stress.size();
}

WeibullFit fit_weibull_curve(const std::vector<double>& strain, const std::vector<double>& stress,
                             double E, double post_peak_fraction) {
  WeibullFit out;
  const std::size_t n = std::min(curve_window(stress, post_peak_fraction), strain.size());
  if (n < 4 || !(E > 0.0)) return out;
  const double peak = *std::max_element(stress.begin(), stress.begin() + long(n));
  const double top = E * *std::max_element(strain.begin(), strain.begin() + long(n));
  if (!(peak > 0.0) || !(top > 0.0)) return out;
  const auto sse = [&](double m, double F0) {
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double F = E * strain[i];
      const double model = F > 0.0 ? F * std::exp(-std::pow(F / F0, m)) : 0.0;
      sum += (model - stress[i]) * (model - stress[i]);
    }
    return sum;
  };
  // F0 between the peak stress over 10 and ten times the largest E eps; m from 0.3 to 300.
  const double lo_F = std::log(0.1 * peak), hi_F = std::log(10.0 * top);
  const auto best_F0 = [&](double log_m) {
    return minimise([&](double log_F) { return sse(std::exp(log_m), std::exp(log_F)); }, lo_F, hi_F,
                    64);
  };
  const auto [log_m, value] = minimise([&](double log_m) { return best_F0(log_m).second; },
                                       std::log(0.3), std::log(300.0), 48);
  out.m = std::exp(log_m);
  out.F0 = std::exp(best_F0(log_m).first);
  out.rms = std::sqrt(value / double(n));
  out.points = int(n);
  return out;
}

CurveScore score_curve(const std::vector<double>& model_strain,
                       const std::vector<double>& model_stress, const std::vector<double>& strain,
                       const std::vector<double>& stress, double post_peak_fraction) {
  CurveScore out;
  if (model_strain.empty() || stress.empty()) return out;
  const std::size_t n = std::min(curve_window(stress, post_peak_fraction), strain.size());
  const std::size_t peak = peak_index(stress);
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (strain[i] > model_strain.back()) break;
    const double d = interpolate(model_strain, model_stress, strain[i]) - stress[i];
    sum += d * d;
    ++count;
  }
  out.points = count;
  out.rms_over_peak = count ? std::sqrt(sum / count) / stress[peak] : kInf;
  out.peak_strain_error = (model_strain[peak_index(model_stress)] - strain[peak]) / strain[peak];
  return out;
}

}  // namespace rockcal::regress
