// Studies: sets of runs stored together and resumable (every finished run is in the store at
// once; a rerun finds them and computes only what is missing). A study is a list of points, each
// a scene with the values of the swept parameters; run_study runs every point on R realisations
// through the worker pool and returns one row per (point, realisation).
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rockcal/calibrate/lab_values.hpp"
#include "rockcal/calibrate/scene.hpp"

namespace rockcal::calibrate {

struct StudyPoint {
  std::map<std::string, double> parameters;  // swept values, by name (k_star, w/d, ...)
  Scene scene;                               // the seed is set per realisation
  // A one-at-a-time sweep's value of its parameter at the base point (what it is normalised by);
  // NaN for other studies.
  double base_value = std::numeric_limits<double>::quiet_NaN();
};

struct StudyRow {
  std::size_t point = 0;
  std::uint64_t seed = 0;
  // Each test the study ran on this realisation, in its order, with its stored status.
  std::vector<std::pair<solver::LabTestKind, std::string>> statuses;
  LabValues values;  // UCS, TS, E, nu (kProperties): absent unless its run is a lab value
  // The Brazilian test's BTS, when the study ran it and the disc split along its diameter.
  std::optional<double> bts_MPa;
  // What the realisation cost: its tests' wall times plus their specimens' genesis, as stored
  // (a reused run counts the time it took when it was computed).
  double wall_seconds = 0.0;
};

// The Table 3.4 base point of the thesis' sensitivity study: k* 2, E* 20 GPa, t 4 MPa, c 40 MPa,
// phi_b 35 deg on the default specimen.
Scene sensitivity_base();

// One-at-a-time sweeps around the base point, five values each with the base value among them,
// in the thesis' steps (Table 3.4): k* x 0.7, 1, 1.25, 1.5, 1.8; E* x 0.5, 1, 2, 3, 4; t and c
// x 0.5, 0.75, 1, 1.5, 2; phi_b -20, -10, 0, +10, +20 deg. At sensitivity_base() these are the
// thesis' values (k* 1.4-3.6, E* 10-80 GPa, t 2-8 MPa, c 20-80 MPa, phi_b 15-55 deg); at another
// scene, the same steps around its own values.
std::vector<StudyPoint> sensitivity_points(const Scene& base);
// The same scene at each w/d.
std::vector<StudyPoint> resolution_points(const Scene& base, const std::vector<double>& w_over_d);
// The same scene with N_r = 1..6 (Table 3.2).
std::vector<StudyPoint> element_points(const Scene& base);
// The box a design samples. The defaults span the thesis' rocks of low Poisson's ratio; a rock
// with nu above ~0.27 needs k* beyond 4 (coal calibrates near 7.6), where relations fitted on
// the default box extrapolate.
struct DesignRange {
  const char* name;  // the flag's name: k_star, E_star_GPa, t_MPa, c_over_t, phi_b_deg
  double low, high;
  bool log_scale;
  double allowed_low, allowed_high;  // what the solver's scene validation accepts
};
struct DesignRanges {
  DesignRange k_star{"k_star", 1.2, 4.0, false, 0.5, 20.0};
  DesignRange E_star_GPa{"E_star_GPa", 5.0, 100.0, true, 0.5, 500.0};
  DesignRange t_MPa{"t_MPa", 1.0, 30.0, true, 0.01, 1000.0};
  DesignRange c_over_t{"c_over_t", 1.0, 20.0, true, 0.1, 100.0};
  DesignRange phi_b_deg{"phi_b_deg", 15.0, 55.0, false, 0.0, 80.0};
  DesignRange* find(const std::string& name);
  // "/k_star1.2-8" for each range that differs from the default, for the study's name.
  std::string name_suffix() const;
};
// A Latin hypercube of `count` points over the ranges (k* and phi_b linear, the others log);
// deterministic for a design seed.
std::vector<StudyPoint> design_points(const Scene& base, int count, std::uint64_t design_seed,
                                      const DesignRanges& ranges = {});

// A sweep (`rockcal sweep KIND`): which study it is, its points and the name its runs are stored
// under, decided here so that every front end names one sweep alike.
struct SweepSpec {
  std::string kind;                    // sensitivity, resolution, elements, design
  std::optional<double> width_over_d;  // default: 45 for resolution's base, else 20
  int realisations = 0;                // 0: the kind's default (3, 5, 3, 1)
  int count = 85;                      // design points
  std::uint64_t design_seed = 1;
  DesignRanges ranges;
  std::vector<double> w_over_d = {5, 10, 15, 20, 30, 45, 60};  // resolution
  BatchTests tests = property_tests();
  std::string scene_label;  // the scene file that set the base, as named in the study; empty: none
};
struct SweepPlan {
  std::vector<StudyPoint> points;
  int realisations = 0;
  // "sweep/KIND/wdW/RN", then what sets two sweeps of one kind apart: the design's count, seed
  // and box ("/n85/seed1/c_over_t2-20"), resolution's w/d list, tests other than UCS and direct
  // tension ("/tests_brazilian"), the scene.
  std::string name;
};
// The plan of a sweep around `base` (its w/d is set from the spec). Throws std::invalid_argument
// for an unknown kind.
SweepPlan plan_sweep(const SweepSpec& spec, Scene base);

// Runs every point on seeds 1..realisations (the tests: by default UCS and direct tension, the
// tests of the four properties), stored in `store_path` (empty: no store) under the study `name`.
// Progress line unless quiet.
std::vector<StudyRow> run_study(const std::string& name, const std::vector<StudyPoint>& points,
                                int realisations, const std::string& store_path, int workers,
                                bool quiet, const BatchTests& tests = property_tests());

}  // namespace rockcal::calibrate
