#include "elastic_constants.hpp"

#include <algorithm>

namespace rockcal::solver {

namespace {
// Slope of the least-squares line through (x, y).
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  const double d = n * sxx - sx * sx;
  return d != 0.0 ? (n * sxy - sx * sy) / d : 0.0;
}

std::size_t peak_index(const std::vector<CurvePoint>& curve) {
  std::size_t peak = 0;
  for (std::size_t i = 0; i < curve.size(); ++i)
    if (curve[i].axial_stress > curve[peak].axial_stress) peak = i;
  return peak;
}

// Slopes over the points [begin, end) whose stress is at least `floor`.
ElasticConstants fit(const std::vector<CurvePoint>& curve, std::size_t begin, std::size_t end,
                     double floor, double ceiling) {
  std::vector<double> strain, stress, lateral;
  for (std::size_t i = begin; i < end; ++i) {
    const double s = curve[i].axial_stress;
    if (s < floor || s > ceiling) continue;
    strain.push_back(curve[i].axial_strain);
    stress.push_back(s);
    lateral.push_back(curve[i].lateral_strain);
  }
  ElasticConstants out;
  out.points = int(strain.size());
  if (out.points < 2) return out;
  out.young_modulus = slope(strain, stress);
  out.poisson_ratio = slope(strain, lateral);  // lateral extension per unit axial shortening
  out.upper_stress = *std::max_element(stress.begin(), stress.end());
  return out;
}
}  // namespace

ElasticConstants elastic_regime_constants(const std::vector<CurvePoint>& curve, double low,
                                          double high, long crack_initiation_count) {
  if (curve.size() < 3) return {};
  const std::size_t peak = peak_index(curve);
  const double top = curve[peak].axial_stress;
  std::size_t end = peak + 1;
  for (std::size_t i = 0; i <= peak; ++i)
    if (curve[i].broken_elements > crack_initiation_count || curve[i].axial_stress > high * top) {
      end = i;
      break;
    }
  return fit(curve, 0, end, low * top, high * top);
}

ElasticConstants tangent_elastic_constants(const std::vector<CurvePoint>& curve, double low,
                                           double high) {
  if (curve.size() < 3) return {};
  const std::size_t peak = peak_index(curve);
  const double top = curve[peak].axial_stress;
  return fit(curve, 0, peak + 1, low * top, high * top);
}

}  // namespace rockcal::solver
