// E and nu from a measured stress-strain curve: least-squares tangents over the pre-peak points
// whose stress lies within [low, high] x peak (ISRM-style tangent around 50 % of the peak).
#pragma once

#include <vector>

#include "rockcal/solver/lab_test.hpp"

namespace rockcal::solver {

struct ElasticConstants {
  double young_modulus = 0.0;
  double poisson_ratio = 0.0;
  int points = 0;
};

ElasticConstants tangent_elastic_constants(const std::vector<CurvePoint>& curve, double low,
                                           double high);

}  // namespace rockcal::solver
