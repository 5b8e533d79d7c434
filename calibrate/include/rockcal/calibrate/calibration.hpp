// `rockcal calibrate`: flat-joint micro-parameters for a rock, proposed by inverting the
// micro-macro relations and verified (and corrected) by running the numerical lab tests.
//
// 0. Reachability: before any DEM run, the relations are inverted; a target they cannot reach
//    within the parameter bounds (UCS/TS or nu outside what the model produces) stops the
//    calibration with the nearest reachable point, unless forced.
// 1. Proposal: NLopt inversion of the relations (regress::invert_nlopt) at the rock's phi_b.
// 2. Verification: UCS and direct-tension tests on R random specimens (seeds 1..R), in parallel.
// 3. Correction: while a property's mean misses the tolerance and the budget allows, the targets
//    are divided by the measured/predicted ratio of each property (the relations corrected by the
//    residuals measured at the current proposal) and inverted again; the same seeds are used at
//    every iteration (common random numbers), so a step is not drowned in packing noise.
// 4. Held-out check: the final proposal on R fresh seeds it never saw, with a 95 % interval.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rockcal/calibrate/rock.hpp"
#include "rockcal/calibrate/scene.hpp"
#include "rockcal/regress/inversion.hpp"

namespace rockcal::calibrate {

// Property order everywhere: UCS, TS, E, nu.
constexpr std::array<const char*, 4> kPropertyNames = {"UCS", "TS", "E", "nu"};

struct PropertyStats {
  double target = 0.0;
  std::vector<double> values;  // one per realisation
  double mean = 0.0, cov = 0.0, relative_error = 0.0;
  double ci_low = 0.0, ci_high = 0.0;  // 95 % interval of the mean (Student t)
};

struct Verification {
  regress::MicroParameters micro;
  std::vector<std::uint64_t> seeds;
  std::array<PropertyStats, 4> properties;
  double largest_error = 0.0;  // max |relative error| over the four properties
  bool complete = false;       // every run completed (otherwise message says which failed)
  std::string message;
};

struct IterationRecord {
  int iteration = 0;
  Verification verification;
  regress::MacroProperties predicted;  // what the relations predicted for this proposal
  double cumulative_wall_seconds = 0.0;
  int cumulative_runs = 0;  // lab-test runs so far (a UCS or a tension test each)
};

// What the flat-joint model can produce at all, measured over k* 1-10, c/t 1-20, phi_b 0-60
// deg (docs/envelope.md, `rockcal envelope`, w/d 20). The relations extrapolate beyond it (the
// thesis' nu relation reaches 0.45 at k* 13, the solver 0.37 at k* 10), so both are asked.
struct Envelope {
  double ucs_over_ts_min = 2.6, ucs_over_ts_max = 33.0;
  double nu_min = 0.027, nu_max = 0.366;
  std::string source = "docs/envelope.md (rockcal envelope, w/d 20)";
};

// Before any DEM run: a target outside the envelope, or one the relations cannot reach within the
// parameter bounds, with the nearest reachable values.
struct Reachability {
  bool reachable = true;
  std::string message;
  double nearest_ucs_over_ts = 0.0, nearest_nu = 0.0;
};
Reachability check_envelope(const Rock& rock, const Envelope& envelope);

struct CalibrationRequest {
  Rock rock;
  regress::Relations relations;
  Envelope envelope;
  Scene base;              // loading, run control and genesis options; the rock sets the rest
  std::string store_path;  // empty: nothing stored, always compute
  int workers = 1;
  bool force = false;  // run even when the relations say a target is unreachable
  bool progress = true;
  std::function<void(const IterationRecord&)> on_iteration;  // e.g. print a line
};

struct CalibrationReport {
  // calibrated | tolerance_not_met | unreachable | runs_failed
  std::string status;
  std::string message;
  Reachability envelope;             // the envelope's verdict on the targets
  regress::InversionResult initial;  // the relations' proposal (and their reachability verdict)
  std::vector<IterationRecord> history;
  Verification verification;     // the accepted iteration, on the calibration seeds
  Verification held_out;         // the same micro-parameters on fresh seeds
  bool held_out_agrees = false;  // each verification mean inside the held-out 95 % interval
  // The spread of the proposal: for each verification realisation alone, the micro-parameters the
  // residual correction would give (its own measured/predicted ratios), so the mean and COV say
  // how far specimen-to-specimen scatter moves each parameter.
  std::vector<regress::MicroParameters> per_realisation;
  std::array<double, 4> micro_mean{}, micro_cov{};  // k*, E*, t, c
  int runs = 0;
  double wall_seconds = 0.0;
  std::string study;  // the study the runs were added to
};

// The scene the rock's structure and fixed parameters define, with micro-parameters and a seed.
Scene rock_scene(const Scene& base, const Rock& rock, const regress::MicroParameters& micro,
                 std::uint64_t seed);

// One correction step (step 3): the targets to invert next, per property, from what the relations
// predicted for the current proposal and what the DEM measured. The first step divides each
// target by the measured/predicted ratio (the relations corrected by the residual, assumed
// constant). From the second on, when the last two iterations moved a property measurably, the
// secant through them (the DEM's own slope of measured against predicted) replaces the ratio,
// its move kept within 0.2-2 times the ratio's: a ratio step overshoots where the DEM is more
// sensitive than the relations (UCS at high cohesion: twice), and oscillates around the target.
struct CorrectionPoint {
  std::array<double, 4> predicted, measured;
};
std::array<double, 4> corrected_targets(const std::array<double, 4>& target,
                                        const CorrectionPoint& now,
                                        const std::optional<CorrectionPoint>& before,
                                        double tolerance);

// A property already well inside the tolerance (|relative error| <= tolerance / 2) keeps the
// target its proposal was inverted for (`aimed`) instead of being corrected again: re-correcting
// it moves its micro-parameter by a fraction of a per cent, and through the coupling of the
// relations (k* enters every one) that moves the properties still missing by more than the step
// meant to fix them (Transjurane sandstone: a -0.8 % nu correction moved k* +2.3 % and cancelled a
// -5 % step in c). With nu, E and TS held, a UCS correction moves c alone.
std::array<double, 4> hold_settled(const std::array<double, 4>& corrected,
                                   const std::array<double, 4>& aimed,
                                   const std::array<double, 4>& relative_error, double tolerance);

// Mean, COV, relative error and 95 % interval of the mean.
PropertyStats property_stats(double target, const std::vector<double>& values);

CalibrationReport calibrate_rock(const CalibrationRequest& request);

// The report as JSON text (what `--json` prints and the store keeps).
std::string report_json(const CalibrationRequest& request, const CalibrationReport& report);

}  // namespace rockcal::calibrate
