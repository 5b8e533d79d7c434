// Studies: sets of runs stored together and resumable (every finished run is in the store at
// once; a rerun finds them and computes only what is missing). A study is a list of points, each
// a scene with the values of the swept parameters; run_study runs every point on R realisations
// through the worker pool and returns one row per (point, realisation).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rockcal/calibrate/scene.hpp"

namespace rockcal::calibrate {

struct StudyPoint {
  std::map<std::string, double> parameters;  // swept values, by name (k_star, w/d, ...)
  Scene scene;                               // the seed is set per realisation
};

struct StudyRow {
  std::size_t point = 0;
  std::uint64_t seed = 0;
  std::string ucs_status, tension_status;
  std::optional<double> ucs_MPa, ts_MPa, E_GPa, nu;  // absent unless the run is a lab value
  // What the realisation cost: both tests' wall times plus their specimens' genesis, as stored
  // (a reused run counts the time it took when it was computed).
  double wall_seconds = 0.0;
};

// The Table 3.4 base point of the thesis' sensitivity study: k* 2, E* 20 GPa, t 4 MPa, c 40 MPa,
// phi_b 35 deg on the default specimen.
Scene sensitivity_base();

// One-at-a-time sweeps around the base point: k* 1.4-3.6 (Table 3.4), E* 10-80 GPa, t 2-8 MPa,
// c 20-80 MPa, phi_b 15-55 deg, five values each (the base value among them).
std::vector<StudyPoint> sensitivity_points(const Scene& base);
// The same scene at each w/d.
std::vector<StudyPoint> resolution_points(const Scene& base, const std::vector<double>& w_over_d);
// The same scene with N_r = 1..6 (Table 3.2).
std::vector<StudyPoint> element_points(const Scene& base);
// A Latin hypercube of `count` points over k* [1.2, 4], E* [5, 100] GPa (log), t [1, 30] MPa
// (log), c/t [1, 20] (log) and phi_b [15, 55] deg; deterministic for a design seed.
std::vector<StudyPoint> design_points(const Scene& base, int count, std::uint64_t design_seed);

// Runs every point on seeds 1..realisations (UCS + direct tension), stored in `store_path` (empty:
// no store) under the study `name`. Progress line unless quiet.
std::vector<StudyRow> run_study(const std::string& name, const std::vector<StudyPoint>& points,
                                int realisations, const std::string& store_path, int workers,
                                bool quiet);

}  // namespace rockcal::calibrate
