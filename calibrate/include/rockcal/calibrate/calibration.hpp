// `rockcal calibrate`: flat-joint micro-parameters for a rock, proposed by inverting the
// micro-macro relations and verified (and corrected) by running the numerical lab tests. What is
// calibrated is the rock, the population of specimens, not a few seeds (docs/calibration.md):
//
// 0. Reachability: before any DEM run, the relations are inverted; a target they cannot reach
//    within the parameter bounds stops the calibration with the nearest reachable point.
// 1. Proposal: NLopt inversion of the relations (regress::invert_nlopt) at the rock's phi_b.
// 2. Batches on fresh seeds: every batch runs UCS and direct-tension tests on seeds no earlier
//    batch used, as many of each as the scatter and cost of the test ask for.
// 3. Population estimate: every specimen so far is pooled at the current proposal through the
//    local model of population.hpp (measured against the relations' prediction), with a 95 %
//    interval; a property off the target is corrected by the same model and the relations
//    inverted again; one on target but not pinned down gets more specimens.
// 4. Held-out check: each batch is predicted before it runs; the calibration ends calibrated only
//    when every interval is inside the tolerance and the last batch, run at the accepted
//    proposal, agreed with its prediction.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "rockcal/calibrate/lab_values.hpp"
#include "rockcal/calibrate/population.hpp"
#include "rockcal/calibrate/rock.hpp"
#include "rockcal/calibrate/scene.hpp"
#include "rockcal/regress/inversion.hpp"

namespace rockcal::calibrate {

// Property order everywhere: UCS, TS, E, nu (kProperties, lab_values.hpp).

struct PropertyStats {
  double target = 0.0;
  std::vector<double> values;  // one per specimen
  double mean = 0.0, cov = 0.0, relative_error = 0.0;
  double ci_low = 0.0, ci_high = 0.0;  // 95 % interval of the mean (Student t)
  int specimens = 0;
};

// One batch: the tests run at one proposal on fresh seeds, summarised on their own.
struct Verification {
  regress::MicroParameters micro;
  std::vector<std::uint64_t> seeds;         // every seed of the batch
  int ucs_tests = 0, tension_tests = 0;     // UCS tests on the first ucs_tests seeds
  std::array<PropertyStats, 4> properties;  // the batch's own means
  double largest_error = 0.0;               // max |relative error| over the four properties
  bool complete = false;  // every run completed (otherwise message says which failed)
  std::string message;
  double wall_seconds = 0.0;
  double ucs_run_seconds = 0.0, tension_run_seconds = 0.0;  // mean time of one run of each
  double genesis_seconds = 0.0;  // mean genesis time of a run's specimen (computed runs)
};

// The population estimate of the four properties at one proposal, and whether each is pinned
// down: its 95 % interval inside target x (1 -+ tolerance).
struct PopulationReport {
  std::array<PopulationEstimate, 4> estimate;
  std::array<double, 4> target{}, relative_error{};
  std::array<bool, 4> pinned{};
  double largest_error = 0.0;
  bool within = false;      // every |relative error| <= tolerance
  bool all_pinned = false;  // every interval inside the tolerance band
};

struct IterationRecord {
  int iteration = 0;
  Verification verification;           // this batch
  regress::MacroProperties predicted;  // what the relations predicted for this proposal
  // What the specimens before this batch predicted at its proposal (absent for the first), and
  // whether the batch's means agreed with it: each batch is a held-out check of the estimate.
  std::optional<PopulationReport> prediction;
  std::array<bool, 4> agrees{};
  bool check_agrees = false;
  PopulationReport estimate;  // all specimens so far, at this proposal
  std::string decision;       // what the loop did next: correct, add specimens, stop
  double cumulative_wall_seconds = 0.0;
  int cumulative_runs = 0;  // lab-test runs so far (a UCS or a tension test each)
};

// What the flat-joint model can produce at all, measured over k* 1-10, c/t 1-20, phi_b 0-60
// deg (docs/envelope.md, `rockcal envelope`, w/d 20). The relations extrapolate beyond it (the
// thesis' nu relation reaches 0.45 at k* 13, the solver 0.37 at k* 10), so both are asked.
struct Envelope {
  double ucs_over_ts_min = 2.6, ucs_over_ts_max = 33.0;
  double nu_min = 0.027, nu_max = 0.366;
  // A Brazilian target: UCS/BTS = (UCS/DT)(DT/BTS). DT/BTS is 1.22-1.48 on the thesis' five
  // rocks (docs/brazilian.md) and rises with k* (the TS/t and BTS/t relations: 1.16 at k* 1.2,
  // 1.49 at 4, 1.9 at 8 extrapolated), so the band is 1.1-1.9.
  double dt_over_bts_min = 1.1, dt_over_bts_max = 1.9;
  // A friction-angle target (friction.hpp): the Mohr-Coulomb angle rises with the residual
  // friction mu, from 40.8-42.3 deg at mu 0-0.1 to 65.9 deg at mu 2 (Transjurane sandstone, w/d
  // 20 and 45) and flattens; the band leaves ~3 deg below and ~2 above what was measured.
  double friction_angle_min_deg = 38.0, friction_angle_max_deg = 68.0;
  std::string friction_source = "mu 0-2 on Transjurane sandstone, docs/calibration.md";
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

// The relations a rock's calibration inverts: with a Brazilian TS target (Rock::ts_test), the
// BTS/t relation stands in TS/t's place. Throws std::invalid_argument when the relations have
// none.
regress::Relations relations_for(const regress::Relations& relations, solver::LabTestKind ts_test);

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

// How a calibration ended: the word printed and stored, and the exit status of `rockcal
// calibrate` (0 calibrated, 2 runs failed, 4 unreachable, 5 an estimate outside the tolerance,
// 6 every estimate inside but an interval wider than it, 7 pinned down but the fresh batch
// disagreed or there was none).
enum class CalibrationStatus {
  kCalibrated,
  kNotPinnedDown,
  kHeldOutDisagrees,
  kToleranceNotMet,
  kUnreachable,
  kRunsFailed,
};
const char* to_string(CalibrationStatus status);
int exit_code(CalibrationStatus status);

struct CalibrationReport {
  CalibrationStatus status = CalibrationStatus::kRunsFailed;
  std::string message;
  Reachability envelope;             // the envelope's verdict on the targets
  regress::InversionResult initial;  // the relations' proposal (and their reachability verdict)
  std::vector<IterationRecord> history;
  // The accepted proposal's population estimate over every specimen the calibration ran: per
  // property the pooled mean, its 95 % interval and the number of specimens (values: every
  // specimen's measurement, as measured).
  Verification verification;
  PopulationReport population;
  int ucs_tests = 0, tension_tests = 0;
  // The held-out check: the last batch, run at the accepted proposal on fresh seeds and
  // predicted before it ran.
  Verification held_out;
  std::optional<PopulationReport> held_out_prediction;
  bool held_out_agrees = false;
  int runs = 0;
  double wall_seconds = 0.0;
  std::string study;  // the study the runs were added to
  // The budget ended right after the estimate called for a correction: the reported proposal is
  // that corrected one (verification.micro), which ran no batch; its estimate is the pooled model
  // carried to it. last_run_micro is the proposal the last batch ran at.
  bool untested_correction = false;
  regress::MicroParameters last_run_micro;
};

// A new study in the request's store, named prefix/UTC-time (a suffix when that name is taken),
// with its settings as JSON; the same name on every MPI rank. Empty without a store.
std::string open_calibration_study(const CalibrationRequest& req, const std::string& prefix,
                                   const std::string& spec_json);

// The scene the rock's structure and fixed parameters define, with micro-parameters and a seed.
Scene rock_scene(const Scene& base, const Rock& rock, const regress::MicroParameters& micro,
                 std::uint64_t seed);

// One correction step: the targets to invert next, per property. A property already within half
// the tolerance keeps the target its proposal was inverted for (`aimed`): re-correcting it moves
// its micro-parameter by a fraction of a per cent, and through the coupling of the relations (k*
// enters every one) that moves the properties still missing by more than the step meant to fix
// them (Transjurane sandstone: a -0.8 % nu correction moved k* +2.3 % and cancelled a -5 % step
// in c). Any other property is aimed where the local model (population.hpp) puts the target:
// u_next = u_now (target / estimate)^(1 / b), b its fitted slope kept within [0.8, 2.5]. With
// b = 1 this is the ratio step (the relations corrected by the residual); where the proposals
// have shown the DEM's own sensitivity (UCS at high cohesion: twice the relations') it is the
// secant, fitted to every specimen instead of two means.
std::array<double, 4> corrected_targets(const std::array<double, 4>& target,
                                        const std::array<double, 4>& predicted_now,
                                        const std::array<PopulationEstimate, 4>& estimate,
                                        const std::array<double, 4>& aimed,
                                        const std::array<double, 4>& tolerance);

// Mean, COV, relative error and 95 % interval of the mean.
PropertyStats property_stats(double target, const std::vector<double>& values);

// Whether property k's proposal is corrected: its estimate is off by more than the tolerance, or
// by more than a quarter of it (kSettledShare) once it has an interval (3 specimens). The pooled
// estimate is the best guess of the population mean, significant or not: an offset left
// standing because its interval still held the target is carried into every specimen the user
// runs next (Avro granite ended at TS +1.43 % [-1.1, +4.0] % uncorrected, and fresh specimens
// then measured +4.8 %). A small step costs little precision: the specimens of the old proposal
// are carried by the local model over log(u_old / u_new) ~ the step.
inline constexpr double kSettledShare = 0.25;
bool needs_correction(const PopulationReport& r, int k, double tolerance);

// How many UCS and tension tests the next batch runs: the minimum of the rock (realisations),
// raised to what the estimate needs for every interval to fit inside the tolerance
// (population.hpp, more_specimens_needed) when the properties are on target; the minimum after a
// correction, whose new proposal must first be seen.
struct BatchPlan {
  int ucs = 0, tension = 0;
};
BatchPlan plan_batch(const PopulationReport& now, bool correcting,
                     const std::array<double, 4>& tolerance, const BatchPlan& minimum);
// The batch to run when `wanted` does not fit the budget (`fits`): of each UCS count from the
// wanted one down to the minimum, with as many tension tests as then fit (down to the minimum's,
// or fewer if fewer were wanted), the one whose widest interval after it, relative to the band
// plan_batch aims each property at, is narrowest. The minimum when nothing fits.
BatchPlan fit_batch(const PopulationReport& now, const std::array<double, 4>& tolerance,
                    const BatchPlan& wanted, const BatchPlan& minimum,
                    const std::function<bool(const BatchPlan&)>& fits);
// The minimum batch of a rock: `realisations` UCS tests (auto: one per core, at least 2), and
// `tension_per_ucs` times as many tension tests (rock.hpp).
BatchPlan minimum_batch(const Rock& rock, int workers);

CalibrationReport calibrate_rock(const CalibrationRequest& request);

// The report as JSON text (what `--json` prints and the store keeps).
std::string report_json(const CalibrationRequest& request, const CalibrationReport& report);

}  // namespace rockcal::calibrate
