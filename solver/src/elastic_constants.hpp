// E and nu from a measured stress-strain curve (formulation note 7.2).
//
// Elastic regime (the calibration values): least-squares slopes of stress and of lateral strain
// against axial strain over the pre-peak points with stress >= low x peak (past the start-up of
// loading) that come before crack initiation and below high x peak. Crack initiation is the first
// point at which the broken flat-joint elements exceed crack_fraction of all elements. The
// thesis reads E and nu "in the elastic regime where no failure occurs", which is why they
// depend on E* and k* only (its eq. 3.15, 3.17), not on the strengths.
//
// ISRM tangent (extra output): the same slopes over the pre-peak points within [low, high] x
// peak of the ISRM-style window around 50 % of the peak, cracks or not.
#pragma once

#include <vector>

#include "rockcal/solver/lab_test.hpp"

namespace rockcal::solver {

struct ElasticConstants {
  double young_modulus = 0.0;
  double poisson_ratio = 0.0;
  int points = 0;             // curve points in the window
  double upper_stress = 0.0;  // stress at the window's top [Pa]
};

ElasticConstants elastic_regime_constants(const std::vector<CurvePoint>& curve, double low,
                                          double high, long crack_initiation_count);
ElasticConstants tangent_elastic_constants(const std::vector<CurvePoint>& curve, double low,
                                           double high);

}  // namespace rockcal::solver
