#include "rockcal/calibrate/calibration.hpp"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "rockcal/calibrate/cluster.hpp"
#include "rockcal/calibrate/run_cache.hpp"
#include "rockcal/db/run_store.hpp"

namespace rockcal::calibrate {

namespace {
struct StatusInfo {
  CalibrationStatus status;
  const char* name;
  int exit_code;
};
constexpr StatusInfo kStatuses[] = {
    {CalibrationStatus::kCalibrated, "calibrated", 0},
    {CalibrationStatus::kRunsFailed, "runs_failed", 2},
    {CalibrationStatus::kUnreachable, "unreachable", 4},
    {CalibrationStatus::kToleranceNotMet, "tolerance_not_met", 5},
    {CalibrationStatus::kNotPinnedDown, "not_pinned_down", 6},
    {CalibrationStatus::kHeldOutDisagrees, "held_out_disagrees", 7},
};
const StatusInfo& info(CalibrationStatus status) {
  for (const StatusInfo& s : kStatuses)
    if (s.status == status) return s;
  return kStatuses[1];
}
}  // namespace

const char* to_string(CalibrationStatus status) { return info(status).name; }
int exit_code(CalibrationStatus status) { return info(status).exit_code; }
namespace {

std::array<double, 4> as_array(const regress::MacroProperties& m) {
  return {m.ucs_MPa, m.ts_MPa, m.E_GPa, m.nu};
}
regress::MacroProperties from_array(const std::array<double, 4>& a) {
  return {a[0], a[1], a[2], a[3]};
}

std::string utc_stamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Runs `plan.ucs` UCS tests and `plan.tension` tension tests of `micro` on fresh seeds from
// `first_seed` (the UCS tests on the first seeds, sharing their specimens with the tension tests)
// and summarises them; `observations` gets every measured value with the relations' prediction.
Verification run_batch_at(const CalibrationRequest& req, const regress::MicroParameters& micro,
                          const BatchPlan& plan, std::uint64_t first_seed,
                          const std::array<double, 4>& predicted, const std::string& study,
                          const std::string& label, int batch,
                          std::array<std::vector<Observation>, 4>& observations) {
  const auto t0 = std::chrono::steady_clock::now();
  const int n = std::max(plan.ucs, plan.tension);
  std::vector<Scene> scenes;
  std::vector<BatchTests> tests;
  Verification v;
  v.micro = micro;
  v.ucs_tests = plan.ucs;
  v.tension_tests = plan.tension;
  // The test of the UCS and of the TS (direct tension or Brazilian, the rock's ts_test): UCS
  // tests on the first plan.ucs seeds, tension tests on the first plan.tension.
  const Properties properties = calibrated_properties(req.rock.ts_test);
  const solver::LabTestKind compression = properties[0].test, tensile = properties[1].test;
  for (int j = 0; j < n; ++j) {
    const std::uint64_t seed = first_seed + std::uint64_t(j);
    v.seeds.push_back(seed);
    scenes.push_back(rock_scene(req.base, req.rock, micro, seed));
    tests.emplace_back();
    if (j < plan.ucs) tests.back().push_back(compression);
    if (j < plan.tension) tests.back().push_back(tensile);
  }
  const std::vector<SceneRuns> done =
      run_batch(scenes, req.store_path, req.workers, label, !req.progress, study, tests);
  std::array<std::vector<double>, 4> values;
  std::string failures, invalid;
  std::vector<double> seconds(solver::lab_tests().size(), 0.0);
  std::vector<int> timed(solver::lab_tests().size(), 0);
  double genesis = 0.0;
  int generated = 0;
  for (std::size_t j = 0; j < done.size(); ++j) {
    for (const LabRun& run : done[j].runs) {
      if (!is_lab_value(run.record.status)) {
        failures += fmt::format("{}seed {} {}: {} ({})", failures.empty() ? "" : "; ", v.seeds[j],
                                kind_name(run.kind), run.record.status, run.record.message);
        continue;
      }
      if (!run.reused) {
        seconds[std::size_t(run.kind)] += run.record.wall_seconds;
        ++timed[std::size_t(run.kind)];
        genesis += stored_value(run.record, "genesis_seconds").value_or(0.0);
        ++generated;
      }
    }
    const LabValues measured = lab_values(done[j].runs, properties);
    for (int k = 0; k < 4; ++k) {
      if (!measured[k]) {
        // A run that is a lab value yet does not measure its property: a disc that did not split
        // along its diameter. It is no specimen of the estimate; the batch says so.
        const LabRun* run = find_run(done[j], properties[k].test);
        if (run && is_lab_value(run->record.status) && properties[k].valid_when)
          invalid += fmt::format("{}seed {}", invalid.empty() ? "" : ", ", v.seeds[j]);
        continue;
      }
      values[k].push_back(*measured[k]);
      observations[k].push_back({predicted[k], *measured[k], batch});
    }
  }
  const auto target = as_array(req.rock.target);
  v.complete = failures.empty();
  v.message = failures;
  if (!invalid.empty())
    v.message += fmt::format("{}no {} from {} ({} is not 1)", v.message.empty() ? "" : "; ",
                             properties[1].name, invalid, properties[1].valid_when);
  for (int k = 0; k < 4; ++k) {
    v.properties[k] = property_stats(target[k], values[k]);
    v.largest_error = std::max(v.largest_error, std::fabs(v.properties[k].relative_error));
  }
  if (!v.complete) v.largest_error = std::numeric_limits<double>::infinity();
  const auto mean_seconds = [&](solver::LabTestKind kind) {
    const std::size_t i = std::size_t(kind);
    return timed[i] > 0 ? seconds[i] / timed[i] : 0.0;
  };
  v.ucs_run_seconds = mean_seconds(compression);
  v.tension_run_seconds = mean_seconds(tensile);
  if (generated > 0) v.genesis_seconds = genesis / generated;
  v.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return v;
}

PopulationReport population_at(const std::array<std::vector<Observation>, 4>& observations,
                               const std::array<double, 4>& predicted,
                               const std::array<double, 4>& target,
                               const std::array<double, 4>& tolerance) {
  PopulationReport r;
  r.target = target;
  r.within = r.all_pinned = true;
  for (int k = 0; k < 4; ++k) {
    const PopulationEstimate& e = r.estimate[k] =
        best_pool(observations[k], predicted[k], kCalibrationSlopePriorSd[k]);
    r.relative_error[k] = (e.mean - target[k]) / target[k];
    r.pinned[k] = e.specimens >= 2 && e.ci_low >= target[k] * (1 - tolerance[k]) &&
                  e.ci_high <= target[k] * (1 + tolerance[k]);
    const double err = std::isfinite(r.relative_error[k]) ? std::fabs(r.relative_error[k])
                                                          : std::numeric_limits<double>::infinity();
    r.largest_error = std::max(r.largest_error, err);
    r.within = r.within && err <= tolerance[k];
    r.all_pinned = r.all_pinned && r.pinned[k];
  }
  return r;
}

// The batch's mean of each property against what the earlier specimens predicted at its
// proposal. They agree when the difference is inside the interval of a difference of two
// independent means: the prediction's standard error and the batch's, its scatter taken from the
// pooled estimate (more specimens than the batch alone). The four properties are checked together
// at 95 %: each at 98.75 % (Bonferroni), or a sound estimate would fail one of four checks one
// time in five.
std::array<bool, 4> check_against(const PopulationReport& prediction, const Verification& batch,
                                  const PopulationReport& pooled) {
  std::array<bool, 4> agrees{};
  for (int k = 0; k < 4; ++k) {
    const PopulationEstimate& p = prediction.estimate[k];
    const PropertyStats& b = batch.properties[k];
    if (b.specimens == 0 || !std::isfinite(p.mean)) continue;
    const double sd = pooled.estimate[k].sd;
    const double se =
        std::sqrt(p.standard_error * p.standard_error + sd * sd / double(b.specimens));
    const int dof = std::max(1, pooled.estimate[k].specimens - 1);
    const double quantile = student_t95(dof) * (2.498 / 1.960);  // two-sided 98.75 %
    agrees[k] = std::fabs(b.mean - p.mean) <= quantile * se;
  }
  return agrees;
}

}  // namespace

std::string open_calibration_study(const CalibrationRequest& req, const std::string& prefix,
                                   const std::string& spec_json) {
  if (req.store_path.empty()) return {};
  Cluster& cluster = Cluster::get();
  std::string study = prefix + "/" + utc_stamp();
  if (cluster.coordinator()) {
    db::RunStore store(req.store_path);
    // Two calibrations of one rock started in the same second get two studies, not one.
    study = store.create_new_study(study, spec_json).second;
  }
  if (cluster.distributed()) cluster.broadcast_bytes(study);
  return study;
}

Scene rock_scene(const Scene& base, const Rock& rock, const regress::MicroParameters& micro,
                 std::uint64_t seed) {
  Scene s = base;
  s.source = "calibration of " + rock.name;
  s.reference = {};
  auto& sp = s.specimen;
  sp.width = rock.width_mm * 1e-3;
  sp.height = rock.height_mm * 1e-3;
  sp.width_over_d = rock.width_over_d;
  sp.radius_ratio = rock.radius_ratio;
  sp.porosity = rock.porosity;
  sp.seed = seed;
  auto& fj = s.flat_joint;
  fj.stiffness_ratio = micro.k_star;
  fj.E_star = micro.E_star_GPa * 1e9;
  fj.tensile_strength = micro.t_MPa * 1e6;
  fj.cohesion = micro.c_MPa * 1e6;
  fj.friction_angle = rock.phi_b_deg * std::numbers::pi / 180.0;
  fj.friction = rock.friction;
  fj.element_count = rock.element_count;
  return s;
}

std::array<double, 4> corrected_targets(const std::array<double, 4>& target,
                                        const std::array<double, 4>& predicted_now,
                                        const std::array<PopulationEstimate, 4>& estimate,
                                        const std::array<double, 4>& aimed,
                                        const std::array<double, 4>& tolerance) {
  std::array<double, 4> next = aimed;
  for (int k = 0; k < 4; ++k) {
    const PopulationEstimate& e = estimate[k];
    if (!(e.mean > 0.0) || std::fabs(e.mean / target[k] - 1) <= kSettledShare * tolerance[k])
      continue;
    // A slope below 1 would lengthen the step (1 / b > 1); noise in a weakly determined slope
    // then makes the step overshoot (granite's nu: +2.4, +1.3, -2.3 % with b ~ 0.6), so a step
    // is lengthened by at most 1.25.
    const double b = std::clamp(e.slope, 0.8, 2.5);
    next[k] = predicted_now[k] * std::pow(target[k] / e.mean, 1.0 / b);
  }
  return next;
}

PropertyStats property_stats(double target, const std::vector<double>& values) {
  PropertyStats p;
  p.target = target;
  p.values = values;
  const std::size_t n = values.size();
  if (n == 0) {
    p.mean = p.cov = p.relative_error = p.ci_low = p.ci_high = NAN;
    return p;
  }
  double sum = 0.0;
  for (double v : values) sum += v;
  p.mean = sum / double(n);
  double ss = 0.0;
  for (double v : values) ss += (v - p.mean) * (v - p.mean);
  const double sd = n > 1 ? std::sqrt(ss / double(n - 1)) : 0.0;
  p.cov = sd / std::fabs(p.mean);
  p.relative_error = (p.mean - target) / target;
  p.specimens = int(n);
  interval95(p.mean, sd / std::sqrt(double(n)), int(n), p.ci_low, p.ci_high);
  return p;
}

bool needs_correction(const PopulationReport& r, int k, double tolerance) {
  const double err = std::fabs(r.relative_error[k]);
  const PopulationEstimate& e = r.estimate[k];
  // No interval yet (fewer than 3 specimens): only an offset beyond the tolerance is acted on.
  const bool has_interval = std::isfinite(e.ci_low) && std::isfinite(e.ci_high);
  return err > tolerance || (err > kSettledShare * tolerance && has_interval);
}

BatchPlan minimum_batch(const Rock& rock, int workers) {
  const int ucs = rock.realisations > 0 ? rock.realisations : std::max(2, workers);
  return {ucs, rock.tension_per_ucs * ucs};
}

// What is left of a property's band once the estimate's own offset is taken out (at least a
// quarter of it: an estimate near the edge is not chased to an interval of zero width).
double aimed_half_width(const PopulationReport& r, int k, double tolerance) {
  return std::max(tolerance - std::fabs(r.relative_error[k]), 0.25 * tolerance);
}

// TS pinned down and within a quarter of its tolerance: its tension tests only keep the
// held-out check.
bool tensile_settled(const PopulationReport& r, double tolerance) {
  return r.pinned[1] && !needs_correction(r, 1, tolerance);
}

BatchPlan plan_batch(const PopulationReport& now, bool correcting,
                     const std::array<double, 4>& tolerance, const BatchPlan& minimum) {
  if (correcting) return minimum;
  BatchPlan plan = minimum;
  // With TS pinned down, tension tests only keep the held-out check (one per UCS test): at the
  // end of a strong rock's calibration UCS binds, and the minimum's five tension tests per UCS
  // test took a sixth of each batch (granite, w/d 45: 10 x 4.9 s beside 2 x 41 s).
  if (tensile_settled(now, tolerance[1])) plan.tension = std::min(minimum.tension, minimum.ucs);
  for (int k = 0; k < 4; ++k) {
    if (now.pinned[k]) continue;
    const double half = aimed_half_width(now, k, tolerance[k]);
    const int more = more_specimens_needed(now.estimate[k], half);
    if (k == 1)
      plan.tension = std::max(plan.tension, more);
    else
      plan.ucs = std::max(plan.ucs, more);
  }
  return plan;
}

BatchPlan fit_batch(const PopulationReport& now, const std::array<double, 4>& tolerance,
                    const BatchPlan& wanted, const BatchPlan& minimum,
                    const std::function<bool(const BatchPlan&)>& fits) {
  // Each property's interval after the batch, over the band plan_batch aims it at; UCS tests
  // narrow UCS, E and nu, tension tests TS. Shrinking the UCS tests first had starved UCS where it
  // bound (granite: 2 UCS + 57 tension tests, 208 of its 600 s, for a UCS interval of +-4 %), and
  // shrinking both alike had starved the cheap tension tests where UCS wanted hundreds (sandstone:
  // 2 + 6 of 432 + 429).
  const auto widest = [&](const BatchPlan& p) {
    double worst = 0.0;
    for (int k = 0; k < 4; ++k) {
      const double band = aimed_half_width(now, k, tolerance[k]);
      worst = std::max(worst, half_width_after(now.estimate[k], k == 1 ? p.tension : p.ucs) / band);
    }
    return worst;
  };
  const int fewest_tension = std::min(minimum.tension, wanted.tension);
  BatchPlan best = minimum;
  double best_width = std::numeric_limits<double>::infinity();
  bool found = false;
  for (int ucs = std::max(wanted.ucs, minimum.ucs); ucs >= minimum.ucs; --ucs) {
    int tension = std::max(wanted.tension, fewest_tension);
    while (tension > fewest_tension && !fits({ucs, tension})) --tension;
    const BatchPlan p{ucs, tension};
    if (!fits(p)) continue;
    const double w = widest(p);
    // The first (most UCS tests) wins a tie: a UCS test narrows three properties.
    if (!found || w < best_width) best = p, best_width = w, found = true;
  }
  return best;
}

Reachability check_envelope(const Rock& rock, const Envelope& e) {
  Reachability r;
  const double ratio = rock.target.ucs_MPa / rock.target.ts_MPa;
  const double nu = rock.target.nu;
  const bool bts = rock.ts_test == solver::LabTestKind::kBrazilian;
  const double lo = e.ucs_over_ts_min * (bts ? e.dt_over_bts_min : 1.0);
  const double hi = e.ucs_over_ts_max * (bts ? e.dt_over_bts_max : 1.0);
  const char* ts = calibrated_properties(rock.ts_test)[1].name;
  r.nearest_ucs_over_ts = std::clamp(ratio, lo, hi);
  r.nearest_nu = std::clamp(nu, e.nu_min, e.nu_max);
  std::string why;
  if (r.nearest_ucs_over_ts != ratio)
    why = fmt::format(
        "UCS/{} = {:.3g} lies outside what the model produces [{:.3g}, {:.3g}] (nearest: "
        "{:.3g}, e.g. UCS {:.4g} MPa with {} {:g} MPa)",
        ts, ratio, lo, hi, r.nearest_ucs_over_ts, r.nearest_ucs_over_ts * rock.target.ts_MPa, ts,
        rock.target.ts_MPa);
  if (r.nearest_nu != nu)
    why += fmt::format(
        "{}2D nu = {:.3g} lies outside what the model produces [{:g}, {:g}] "
        "(nearest: {:g})",
        why.empty() ? "" : "; ", nu, e.nu_min, e.nu_max, r.nearest_nu);
  if (rock.friction_angle_deg && (*rock.friction_angle_deg < e.friction_angle_min_deg ||
                                  *rock.friction_angle_deg > e.friction_angle_max_deg))
    why += fmt::format(
        "{}friction angle {:g} deg lies outside what the model produces [{:g}, {:g}] deg ({})",
        why.empty() ? "" : "; ", *rock.friction_angle_deg, e.friction_angle_min_deg,
        e.friction_angle_max_deg, e.friction_source);
  if (!why.empty()) {
    r.reachable = false;
    r.message = why + "; envelope: " + e.source;
  }
  return r;
}

regress::Relations relations_for(const regress::Relations& relations, solver::LabTestKind ts_test) {
  regress::Relations out = relations;
  if (ts_test != solver::LabTestKind::kBrazilian) return out;
  if (relations.brazilian.model.empty())
    throw std::invalid_argument("the relations (" + relations.source +
                                ") have no BTS/t relation ([brazilian])");
  out.tensile = relations.brazilian;
  return out;
}

CalibrationReport calibrate_rock(const CalibrationRequest& req) {
  Cluster& cluster = Cluster::get();
  const auto start = std::chrono::steady_clock::now();
  // Rank 0's clock on every rank (collective: every rank reaches the same calls), so that time
  // decisions are taken alike under MPI.
  auto elapsed = [&] {
    return cluster.agree(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  };
  const Rock& rock = req.rock;
  const regress::Relations relations = relations_for(req.relations, rock.ts_test);
  const Properties properties = calibrated_properties(rock.ts_test);  // their names in messages
  const char* tensile = tensile_test_noun(properties);
  CalibrationReport rep;
  // 0 + 1: the relations' proposal, and whether they can reach the targets at all.
  rep.envelope = check_envelope(rock, req.envelope);
  rep.initial = regress::invert_nlopt(relations, rock.target, rock.phi_b_deg);
  if ((!rep.envelope.reachable || !rep.initial.reachable) && !req.force) {
    rep.status = CalibrationStatus::kUnreachable;
    rep.message = !rep.envelope.reachable
                      ? rep.envelope.message
                      : "the relations cannot reach the targets: " + rep.initial.message;
    return rep;
  }
  const std::string study =
      open_calibration_study(req, "calibrate/" + rock.name,
                             nlohmann::json{{"rock", rock.name},
                                            {"tolerance", rock.tolerance},
                                            {"realisations", rock.realisations},
                                            {"tension_per_ucs", rock.tension_per_ucs},
                                            {"first_seed", rock.first_seed}}
                                 .dump());
  rep.study = study;
  const BatchPlan minimum = minimum_batch(rock, req.workers);
  const auto target = as_array(rock.target);
  const std::array<double, 4> tol = rock.tolerances();
  const double budget_seconds = 60.0 * rock.budget_minutes;
  regress::MicroParameters micro = rep.initial.micro;
  std::array<double, 4> aimed = target;  // what the current proposal was inverted for
  std::array<std::vector<Observation>, 4> observations;
  std::uint64_t next_seed = rock.first_seed;
  BatchPlan plan = minimum;
  bool correction_pending = false;  // the last decision moved the proposal; no batch ran at it
  // Cost model of a batch in core-seconds: a UCS test, a tension test and a specimen's genesis
  // (one per seed: a tension test on a seed of its own pays it alone; at w/d 45 it costs as much
  // as the tension test) from the runs' own times, spread over the cores, times the ratio of the
  // last batch's wall time to what the model said of it (packing losses, the odd UCS test).
  double ucs_seconds = 0.0, tension_seconds = 0.0, genesis_seconds = 0.0, overhead = 1.0;
  const double workers = std::max(1, req.workers);
  const auto raw_cost = [&](const BatchPlan& p) {
    return (ucs_seconds * p.ucs + tension_seconds * p.tension +
            genesis_seconds * std::max(p.ucs, p.tension)) /
           workers;
  };
  const auto cost = [&](const BatchPlan& p) { return overhead * raw_cost(p); };
  for (int it = 1;; ++it) {
    if (it > 1) {
      // (No clock before the first batch: under MPI its start is the workers' first collective.)
      const double now = elapsed();
      // Fit the batch in what is left of the budget: shrunk towards the minimum, or none.
      // A batch larger than the minimum takes at most half the time left, so that another batch
      // can still correct or check what it found.
      const auto fits = [&](const BatchPlan& p) {
        const bool is_minimum = p.ucs <= minimum.ucs && p.tension <= minimum.tension;
        const double allowed = is_minimum ? budget_seconds - now : 0.5 * (budget_seconds - now);
        // 15 % over the model: a batch's wall time scatters around its prediction (coal's last
        // batch, predicted within the 51 s left, took 55 s and ended the calibration at 605 s).
        return 1.15 * cost(p) <= allowed && rep.runs + p.ucs + p.tension <= rock.budget_runs;
      };
      if (!fits(minimum)) break;
      // A batch that does not fit is cut to the one whose widest interval comes out narrowest.
      if (!fits(plan))
        plan = fit_batch(population_at(observations,
                                       as_array(regress::predict(relations, micro, rock.phi_b_deg)),
                                       target, tol),
                         tol, plan, minimum, fits);
    }
    IterationRecord rec;
    rec.iteration = it;
    rec.predicted = regress::predict(relations, micro, rock.phi_b_deg);
    const auto predicted = as_array(rec.predicted);
    if (it > 1) rec.prediction = population_at(observations, predicted, target, tol);
    rec.verification = run_batch_at(req, micro, plan, next_seed, predicted, study,
                                    fmt::format("iteration {}", it), it, observations);
    const Verification& v = rec.verification;
    next_seed += std::uint64_t(std::max(plan.ucs, plan.tension));
    rep.runs += plan.ucs + plan.tension;
    rep.ucs_tests += plan.ucs;
    rep.tension_tests += plan.tension;
    {
      // The cost model from this batch (a kind the batch did not compute keeps its last value).
      if (v.ucs_run_seconds > 0) ucs_seconds = v.ucs_run_seconds;
      if (v.tension_run_seconds > 0) tension_seconds = v.tension_run_seconds;
      if (v.genesis_seconds > 0) genesis_seconds = v.genesis_seconds;
      const double raw = raw_cost(plan);
      if (raw > 0) overhead = std::clamp(v.wall_seconds / raw, 1.0, 4.0);
    }
    rec.estimate = population_at(observations, predicted, target, tol);
    if (rec.prediction) {
      rec.agrees = check_against(*rec.prediction, v, rec.estimate);
      rec.check_agrees = v.complete;
      for (bool a : rec.agrees) rec.check_agrees = rec.check_agrees && a;
    }
    rec.cumulative_wall_seconds = elapsed();
    rec.cumulative_runs = rep.runs;
    bool usable = true;
    for (int k = 0; k < 4; ++k) usable = usable && !observations[k].empty();
    if (!usable) {
      rep.history.push_back(rec);
      if (req.on_iteration) req.on_iteration(rep.history.back());
      rep.status = CalibrationStatus::kRunsFailed;
      rep.message = "the verification runs of the first proposal failed: " + v.message;
      rep.wall_seconds = elapsed();
      return rep;
    }
    bool correcting = false;
    for (int k = 0; k < 4; ++k)
      correcting = correcting || needs_correction(rec.estimate, k, tol[k]);
    correction_pending = false;
    if (rec.estimate.all_pinned && rec.check_agrees) {
      rec.decision = "stop: every interval inside the tolerance, the fresh batch agreed";
    } else {
      const BatchPlan wanted = plan_batch(rec.estimate, false, tol, minimum);
      if (correcting) {
        std::array<double, 4> next =
            corrected_targets(target, predicted, rec.estimate.estimate, aimed, tol);
        for (int k = 0; k < 4; ++k)
          if (!needs_correction(rec.estimate, k, tol[k])) next[k] = aimed[k];
        aimed = next;
        micro = regress::invert_nlopt(relations, from_array(aimed), rock.phi_b_deg).micro;
        correction_pending = true;
        // A small correction (every estimate within the tolerance) lands near: half of what the
        // estimate still needs goes to the new proposal, so that the accepted proposal's
        // estimate rests on specimens run at it, not only on specimens carried to it. A large
        // one is first seen with the minimum batch.
        // A pinned, settled TS keeps plan_batch's held-out share of tension tests.
        const bool ts_settled = tensile_settled(rec.estimate, tol[1]);
        plan = rec.estimate.within
                   ? BatchPlan{std::max(minimum.ucs, wanted.ucs / 2),
                               ts_settled ? wanted.tension
                                          : std::max(minimum.tension, wanted.tension / 2)}
                   : minimum;
        rec.decision = fmt::format("correct the proposal; next batch {} UCS, {} {}", plan.ucs,
                                   plan.tension, tensile);
      } else {
        plan = wanted;
        rec.decision =
            fmt::format("add specimens ({} UCS, {} {})", plan.ucs, plan.tension, tensile);
      }
    }
    rep.history.push_back(rec);
    if (req.on_iteration) req.on_iteration(rep.history.back());
    if (rec.estimate.all_pinned && rec.check_agrees) break;
  }
  // The accepted proposal is the last one run: the estimate is at it, and its batch (fresh seeds,
  // predicted before it ran) is the held-out check. If the budget ended right after the estimate
  // called for a correction, the last one run is known to be off (beyond the tolerance, or
  // significantly beyond half of it): the corrected proposal is the better answer, so it is the
  // one reported, with the estimate the pooled model carries to it, and it is never `calibrated`
  // (no batch ran at it).
  const IterationRecord& last = rep.history.back();
  rep.last_run_micro = last.verification.micro;
  rep.untested_correction = correction_pending;
  PopulationReport accepted = last.estimate;
  if (correction_pending)
    accepted = population_at(
        observations, as_array(regress::predict(relations, micro, rock.phi_b_deg)), target, tol);
  rep.population = accepted;
  rep.verification.micro = correction_pending ? micro : last.verification.micro;
  rep.verification.ucs_tests = rep.ucs_tests;
  rep.verification.tension_tests = rep.tension_tests;
  rep.verification.complete = true;
  for (const IterationRecord& r : rep.history) {
    rep.verification.seeds.insert(rep.verification.seeds.end(), r.verification.seeds.begin(),
                                  r.verification.seeds.end());
    rep.verification.complete = rep.verification.complete && r.verification.complete;
    if (!r.verification.message.empty())
      rep.verification.message +=
          (rep.verification.message.empty() ? "" : "; ") + r.verification.message;
  }
  for (int k = 0; k < 4; ++k) {
    PropertyStats& p = rep.verification.properties[k];
    const PopulationEstimate& e = accepted.estimate[k];
    p.target = target[k];
    for (const Observation& o : observations[k]) p.values.push_back(o.measured);
    p.mean = e.mean;
    p.cov = e.cov();
    p.relative_error = accepted.relative_error[k];
    p.ci_low = e.ci_low;
    p.ci_high = e.ci_high;
    p.specimens = e.specimens;
  }
  rep.verification.largest_error = accepted.largest_error;
  rep.held_out = last.verification;
  rep.held_out_prediction = last.prediction;
  rep.held_out_agrees = last.prediction.has_value() && last.check_agrees;
  int worst = 0;  // the property furthest outside its tolerance
  for (int k = 1; k < 4; ++k)
    if (std::fabs(accepted.relative_error[k]) / tol[k] >
        std::fabs(accepted.relative_error[worst]) / tol[worst])
      worst = k;
  const std::string tolerance_text = rock.tolerance_text();
  const auto interval = [&](int k) {
    const PopulationEstimate& e = accepted.estimate[k];
    return fmt::format(
        "estimate {:+.2f} %, 95 % interval {} on {} specimens", 100 * accepted.relative_error[k],
        relative_interval_text(e.ci_low, e.ci_high, target[k], e.specimens), e.specimens);
  };
  const std::string spent = fmt::format("{} UCS and {} {} tests in {} batch(es)", rep.ucs_tests,
                                        rep.tension_tests, tensile, rep.history.size());
  if (!accepted.within) {
    rep.status = CalibrationStatus::kToleranceNotMet;
    rep.message = fmt::format(
        "{} missed: {} (tolerance {:g} %) within the budget of {} runs / {:g} "
        "min; {}",
        properties[worst].name, interval(worst), 100 * tol[worst], rock.budget_runs,
        rock.budget_minutes, spent);
  } else if (correction_pending) {
    std::string intervals;
    for (int k = 0; k < 4; ++k)
      intervals +=
          fmt::format("{}{} {}", intervals.empty() ? "" : "; ", properties[k].name, interval(k));
    rep.status = CalibrationStatus::kNotPinnedDown;
    rep.message = fmt::format(
        "the budget ({} runs / {:g} min) ended after {}, right after the estimate called for a "
        "correction: the proposal given is the corrected one, which ran no batch; its estimates "
        "are the specimens of the earlier proposals carried to it by the local model ({}); "
        "check it on fresh specimens (scripts/fresh_check.sh) or give a larger budget",
        rock.budget_runs, rock.budget_minutes, spent, intervals);
  } else if (!accepted.all_pinned) {
    std::string which;
    for (int k = 0; k < 4; ++k)
      if (!accepted.pinned[k])
        which += fmt::format("{}{} {}", which.empty() ? "" : "; ", properties[k].name, interval(k));
    rep.status = CalibrationStatus::kNotPinnedDown;
    rep.message = fmt::format(
        "every estimate is within {}, but not every 95 % interval is inside it: {}; the "
        "budget ({} runs / {:g} min) ended after {}",
        tolerance_text, which, rock.budget_runs, rock.budget_minutes, spent);
  } else if (!rep.held_out_agrees) {
    rep.status = CalibrationStatus::kHeldOutDisagrees;
    rep.message = last.prediction
                      ? fmt::format(
                            "every interval is inside {}, but the last batch of fresh "
                            "specimens disagreed with the estimate the earlier ones predicted; {}",
                            tolerance_text, spent)
                      : fmt::format(
                            "every interval is inside {} after one batch, and the budget left "
                            "no fresh batch to check it; {}",
                            tolerance_text, spent);
  } else {
    rep.status = CalibrationStatus::kCalibrated;
    rep.message = fmt::format(
        "all four population estimates within {}, each 95 % interval inside it, and the last "
        "batch of fresh specimens agreed with its prediction; {}",
        tolerance_text, spent);
  }
  if (!rep.verification.complete) rep.message += "; some runs failed: " + rep.verification.message;
  rep.wall_seconds = elapsed();
  if (!req.store_path.empty() && cluster.coordinator()) {
    db::RunStore store(req.store_path);
    const nlohmann::json j = nlohmann::json::parse(report_json(req, rep));
    store.save_calibration(
        {0, j["target"].dump(), j["proposal"].dump(), j["verification"].dump(),
         nlohmann::json{
             {"history", j["history"]}, {"held_out", j["held_out"]}, {"status", j["status"]}}
             .dump()});
  }
  return rep;
}

namespace {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

nlohmann::json micro_json(const regress::MicroParameters& m, const Rock& rock) {
  return {{"k_star", m.k_star},
          {"E_star_GPa", m.E_star_GPa},
          {"t_MPa", m.t_MPa},
          {"c_MPa", m.c_MPa},
          {"phi_b_deg", rock.phi_b_deg},
          {"friction", rock.friction},
          {"element_count", rock.element_count}};
}

nlohmann::json verification_json(const Verification& v) {
  nlohmann::json j{{"seeds", v.seeds}, {"complete", v.complete}};
  if (!v.message.empty()) j["message"] = v.message;
  j["largest_error"] = number_or_null(v.largest_error);
  j["tests"] = {{"ucs", v.ucs_tests}, {"tension", v.tension_tests}};
  for (int k = 0; k < 4; ++k) {
    const PropertyStats& p = v.properties[k];
    const char* name = kProperties[k].name;
    j["target"][name] = p.target;
    j["values"][name] = p.values;
    j["mean"][name] = number_or_null(p.mean);
    j["cov"][name] = number_or_null(p.cov);
    j["relative_error"][name] = number_or_null(p.relative_error);
    j["ci95"][name] = {number_or_null(p.ci_low), number_or_null(p.ci_high)};
    j["specimens"][name] = p.specimens;
  }
  return j;
}

nlohmann::json population_json(const PopulationReport& r) {
  nlohmann::json j;
  for (int k = 0; k < 4; ++k) {
    const PopulationEstimate& e = r.estimate[k];
    const char* name = kProperties[k].name;
    j["mean"][name] = number_or_null(e.mean);
    j["ci95"][name] = {number_or_null(e.ci_low), number_or_null(e.ci_high)};
    j["relative_error"][name] = number_or_null(r.relative_error[k]);
    j["standard_error"][name] = number_or_null(e.standard_error);
    j["cov"][name] = number_or_null(e.cov());
    j["specimens"][name] = e.specimens;
    j["slope"][name] = number_or_null(e.slope);
    j["slope_sd"][name] = number_or_null(e.slope_sd);
    j["first_batch"][name] = e.first_batch;
    j["pinned"][name] = r.pinned[k];
  }
  j["within_tolerance"] = r.within;
  j["all_pinned"] = r.all_pinned;
  return j;
}

}  // namespace

std::string report_json(const CalibrationRequest& req, const CalibrationReport& rep) {
  const Rock& rock = req.rock;
  nlohmann::json j;
  j["rock"] = rock.name;
  j["status"] = to_string(rep.status);
  j["message"] = rep.message;
  j["target"] = {{"UCS", rock.target.ucs_MPa},
                 {"TS", rock.target.ts_MPa},
                 {"E", rock.target.E_GPa},
                 {"nu", rock.target.nu},
                 {"units", {{"UCS", "MPa"}, {"TS", "MPa"}, {"E", "GPa"}, {"nu", "-"}}}};
  // The report's keys name the four properties as kProperties does whatever the tensile test;
  // ts_test says which test the TS target and every TS value are of.
  j["ts_test"] = solver::lab_test(rock.ts_test).name;
  // The rock's laboratory Mohr-Coulomb parameters, when its file gives them: reported beside the
  // calibration, not fitted (the friction angle barely follows phi_b, README "rockcal confined").
  if (rock.cohesion_MPa) j["laboratory"]["cohesion_MPa"] = *rock.cohesion_MPa;
  if (rock.friction_angle_deg) j["laboratory"]["friction_angle_deg"] = *rock.friction_angle_deg;
  j["tolerance"] = rock.tolerance;
  for (int k = 0; k < 4; ++k) j["tolerances"][kProperties[k].name] = rock.tolerances()[k];
  j["relations"] = req.relations.source;
  // Where the proposal leaves the box the relations were fitted on, their carrying of earlier
  // specimens extrapolates: the fresh check (scripts/fresh_check.sh) is the judge there.
  j["relations_extrapolate"] =
      rep.history.empty()
          ? std::vector<std::string>{}
          : regress::outside_design(req.relations, rep.verification.micro, rock.phi_b_deg);
  j["envelope"] = {{"reachable", rep.envelope.reachable},
                   {"message", rep.envelope.message},
                   {"target_ucs_over_ts", rock.target.ucs_MPa / rock.target.ts_MPa},
                   {"nearest_ucs_over_ts", rep.envelope.nearest_ucs_over_ts},
                   {"nearest_nu", rep.envelope.nearest_nu},
                   {"source", req.envelope.source}};
  j["reachability"] = {{"reachable", rep.initial.reachable},
                       {"status", rep.initial.status},
                       {"message", rep.initial.message},
                       {"nearest",
                        {{"UCS", rep.initial.predicted.ucs_MPa},
                         {"TS", rep.initial.predicted.ts_MPa},
                         {"E", rep.initial.predicted.E_GPa},
                         {"nu", rep.initial.predicted.nu}}}};
  j["initial_proposal"] = micro_json(rep.initial.micro, rock);
  if (!rep.history.empty()) {
    j["proposal"] = micro_json(rep.verification.micro, rock);
    // true: the budget ended right after a correction, and `proposal` is that corrected, untested
    // proposal; `last_run_proposal` is the one the last batch ran at.
    j["untested_correction"] = rep.untested_correction;
    j["last_run_proposal"] = micro_json(rep.last_run_micro, rock);
    // The population estimate at the accepted proposal over every specimen run (values: each
    // specimen as measured, before the local model carried it to the accepted proposal).
    j["verification"] = verification_json(rep.verification);
    j["verification"]["population"] = population_json(rep.population);
    j["held_out"] = verification_json(rep.held_out);
    j["held_out"]["agrees_within_95"] = rep.held_out_agrees;
    if (rep.held_out_prediction)
      j["held_out"]["predicted"] = population_json(*rep.held_out_prediction);
    const IterationRecord& last = rep.history.back();
    for (int k = 0; k < 4; ++k) j["held_out"]["agrees"][kProperties[k].name] = last.agrees[k];
  }
  nlohmann::json history = nlohmann::json::array();
  for (const IterationRecord& it : rep.history) {
    nlohmann::json h{
        {"iteration", it.iteration},
        {"proposal", micro_json(it.verification.micro, rock)},
        {"tests", {{"ucs", it.verification.ucs_tests}, {"tension", it.verification.tension_tests}}},
        {"seeds", it.verification.seeds},
        {"largest_error", number_or_null(it.estimate.largest_error)},
        {"decision", it.decision},
        {"batch_wall_seconds", it.verification.wall_seconds},
        {"cumulative_wall_seconds", it.cumulative_wall_seconds},
        {"cumulative_runs", it.cumulative_runs}};
    for (int k = 0; k < 4; ++k) {
      const char* name = kProperties[k].name;
      h["mean"][name] = number_or_null(it.estimate.estimate[k].mean);
      h["relative_error"][name] = number_or_null(it.estimate.relative_error[k]);
      h["ci95"][name] = {number_or_null(it.estimate.estimate[k].ci_low),
                         number_or_null(it.estimate.estimate[k].ci_high)};
      h["batch_mean"][name] = number_or_null(it.verification.properties[k].mean);
    }
    h["estimate"] = population_json(it.estimate);
    if (it.prediction) {
      h["prediction"] = population_json(*it.prediction);
      h["check_agrees"] = it.check_agrees;
    }
    history.push_back(h);
  }
  j["history"] = history;
  j["runs"] = rep.runs;
  j["tests"] = {{"ucs", rep.ucs_tests}, {"tension", rep.tension_tests}};
  j["wall_seconds"] = rep.wall_seconds;
  if (!rep.study.empty()) j["study"] = rep.study;
  return j.dump(2);
}

}  // namespace rockcal::calibrate
