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
}  // namespace

ElasticConstants tangent_elastic_constants(const std::vector<CurvePoint>& curve, double low,
                                           double high) {
  ElasticConstants out;
  if (curve.size() < 3) return out;
  std::size_t peak = 0;
  for (std::size_t i = 0; i < curve.size(); ++i)
    if (curve[i].axial_stress > curve[peak].axial_stress) peak = i;
  const double top = curve[peak].axial_stress;
  std::vector<double> strain, stress, lateral;
  for (std::size_t i = 0; i <= peak; ++i) {
    const double s = curve[i].axial_stress;
    if (s >= low * top && s <= high * top) {
      strain.push_back(curve[i].axial_strain);
      stress.push_back(s);
      lateral.push_back(curve[i].lateral_strain);
    }
  }
  if (strain.size() < 3) {  // too coarse a curve: fall back to every pre-peak point below high
    strain.clear(), stress.clear(), lateral.clear();
    for (std::size_t i = 0; i <= peak; ++i)
      if (curve[i].axial_stress <= high * top) {
        strain.push_back(curve[i].axial_strain);
        stress.push_back(curve[i].axial_stress);
        lateral.push_back(curve[i].lateral_strain);
      }
  }
  if (strain.size() < 2) return out;
  out.points = int(strain.size());
  out.young_modulus = slope(strain, stress);
  out.poisson_ratio = slope(strain, lateral);  // lateral extension per unit axial shortening
  return out;
}

}  // namespace rockcal::solver
