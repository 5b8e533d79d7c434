#include "rockcal/calibrate/calibration.hpp"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "rockcal/calibrate/run_cache.hpp"
#include "rockcal/db/run_store.hpp"

namespace rockcal::calibrate {
namespace {

// Two-sided 95 % Student t quantiles for 1..30 degrees of freedom; 1.96 beyond.
double student_t95(int dof) {
  static const double t[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                             2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                             2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return std::numeric_limits<double>::infinity();
  return dof <= 30 ? t[dof - 1] : 1.96;
}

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

// Runs the UCS and tension tests of `micro` on the given seeds and summarises them.
Verification verify(const CalibrationRequest& req, const regress::MicroParameters& micro,
                    const std::vector<std::uint64_t>& seeds, const std::string& study,
                    const std::string& label) {
  std::vector<Scene> scenes;
  for (std::uint64_t seed : seeds) scenes.push_back(rock_scene(req.base, req.rock, micro, seed));
  const std::vector<SceneRuns> done =
      run_batch(scenes, req.store_path, req.workers, label, !req.progress, study);
  Verification v;
  v.micro = micro;
  v.seeds = seeds;
  std::array<std::vector<double>, 4> values;
  std::string failures;
  for (std::size_t j = 0; j < done.size(); ++j) {
    for (const LabRun& run : done[j].runs) {
      if (!is_lab_value(run.record.status)) {
        failures += fmt::format("{}seed {} {}: {} ({})", failures.empty() ? "" : "; ", seeds[j],
                                kind_name(run.kind), run.record.status, run.record.message);
        continue;
      }
      if (run.kind == solver::LabTestKind::kUniaxialCompression) {
        values[0].push_back(stored_value(run.record, "UCS_MPa").value_or(NAN));
        values[2].push_back(stored_value(run.record, "E_GPa").value_or(NAN));
        values[3].push_back(stored_value(run.record, "nu").value_or(NAN));
      } else {
        values[1].push_back(stored_value(run.record, "TS_MPa").value_or(NAN));
      }
    }
  }
  const auto target = as_array(req.rock.target);
  v.complete = failures.empty();
  v.message = failures;
  for (int k = 0; k < 4; ++k) {
    v.properties[k] = property_stats(target[k], values[k]);
    v.largest_error = std::max(v.largest_error, std::fabs(v.properties[k].relative_error));
  }
  if (!v.complete) v.largest_error = std::numeric_limits<double>::infinity();
  return v;
}

}  // namespace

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
                                        const CorrectionPoint& now,
                                        const std::optional<CorrectionPoint>& before,
                                        double tolerance) {
  std::array<double, 4> next{};
  for (int k = 0; k < 4; ++k) {
    const double u = now.predicted[k], m = now.measured[k];
    next[k] = target[k] * u / m;  // the ratio step
    if (!before) continue;
    const double du = u - before->predicted[k], dm = m - before->measured[k];
    // A secant needs a move it can see: the proposal changed and the measured mean moved by more
    // than a quarter of the tolerance (common seeds keep the packing noise below that).
    if (!(std::fabs(du) > 1e-3 * std::fabs(u) && std::fabs(dm) > 0.25 * tolerance * target[k] &&
          dm / du > 0))
      continue;
    const double ratio_move = next[k] - u;
    double move = (target[k] - m) * du / dm;
    if (ratio_move != 0 && move / ratio_move > 0)
      move = std::copysign(
          std::clamp(std::fabs(move), 0.2 * std::fabs(ratio_move), 2.0 * std::fabs(ratio_move)),
          ratio_move);
    else
      move = ratio_move;
    next[k] = u + move;
  }
  return next;
}

std::array<double, 4> hold_settled(const std::array<double, 4>& corrected,
                                   const std::array<double, 4>& aimed,
                                   const std::array<double, 4>& relative_error, double tolerance) {
  std::array<double, 4> next = corrected;
  for (int k = 0; k < 4; ++k)
    if (std::fabs(relative_error[k]) <= 0.5 * tolerance) next[k] = aimed[k];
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
  const double half = n > 1 ? student_t95(int(n) - 1) * sd / std::sqrt(double(n)) : 0.0;
  p.ci_low = p.mean - half;
  p.ci_high = p.mean + half;
  return p;
}

Reachability check_envelope(const Rock& rock, const Envelope& e) {
  Reachability r;
  const double ratio = rock.target.ucs_MPa / rock.target.ts_MPa;
  const double nu = rock.target.nu;
  r.nearest_ucs_over_ts = std::clamp(ratio, e.ucs_over_ts_min, e.ucs_over_ts_max);
  r.nearest_nu = std::clamp(nu, e.nu_min, e.nu_max);
  std::string why;
  if (r.nearest_ucs_over_ts != ratio)
    why = fmt::format(
        "UCS/TS = {:.3g} lies outside what the model produces [{:g}, {:g}] (nearest: "
        "{:g}, e.g. UCS {:.4g} MPa with TS {:g} MPa)",
        ratio, e.ucs_over_ts_min, e.ucs_over_ts_max, r.nearest_ucs_over_ts,
        r.nearest_ucs_over_ts * rock.target.ts_MPa, rock.target.ts_MPa);
  if (r.nearest_nu != nu)
    why += fmt::format(
        "{}2D nu = {:.3g} lies outside what the model produces [{:g}, {:g}] "
        "(nearest: {:g})",
        why.empty() ? "" : "; ", nu, e.nu_min, e.nu_max, r.nearest_nu);
  if (!why.empty()) {
    r.reachable = false;
    r.message = why + "; envelope: " + e.source;
  }
  return r;
}

CalibrationReport calibrate_rock(const CalibrationRequest& req) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const Rock& rock = req.rock;
  CalibrationReport rep;
  // 0 + 1: the relations' proposal, and whether they can reach the targets at all.
  rep.envelope = check_envelope(rock, req.envelope);
  rep.initial = regress::invert_nlopt(req.relations, rock.target, rock.phi_b_deg);
  if ((!rep.envelope.reachable || !rep.initial.reachable) && !req.force) {
    rep.status = "unreachable";
    rep.message = !rep.envelope.reachable
                      ? rep.envelope.message
                      : "the relations cannot reach the targets: " + rep.initial.message;
    return rep;
  }
  std::string study;
  if (!req.store_path.empty()) {
    study = "calibrate/" + rock.name + "/" + utc_stamp();
    db::RunStore store(req.store_path);
    nlohmann::json spec{
        {"rock", rock.name}, {"tolerance", rock.tolerance}, {"realisations", rock.realisations}};
    store.create_study(study, spec.dump());
    rep.study = study;
  }
  std::vector<std::uint64_t> seeds, fresh;
  for (int r = 0; r < rock.realisations; ++r) {
    seeds.push_back(std::uint64_t(r + 1));
    fresh.push_back(std::uint64_t(1001 + r));  // never used by the iterations
  }
  const int runs_per_verification = 2 * rock.realisations;
  const auto target = as_array(rock.target);
  regress::MicroParameters micro = rep.initial.micro;
  std::array<double, 4> aimed = target;  // what the current proposal was inverted for
  std::optional<std::size_t> best;
  double last_iteration_seconds = 0.0;
  for (int it = 1;; ++it) {
    // Budget: this verification and the held-out check must both fit.
    const bool runs_left = rep.runs + 2 * runs_per_verification <= rock.budget_runs;
    const bool time_left =
        it == 1 || elapsed() + 2.0 * last_iteration_seconds <= 60.0 * rock.budget_minutes;
    if (!runs_left || !time_left) break;
    const double t0 = elapsed();
    IterationRecord rec;
    rec.iteration = it;
    rec.predicted = regress::predict(req.relations, micro, rock.phi_b_deg);
    rec.verification = verify(req, micro, seeds, study, fmt::format("iteration {}", it));
    rep.runs += runs_per_verification;
    last_iteration_seconds = elapsed() - t0;
    rec.cumulative_wall_seconds = elapsed();
    rec.cumulative_runs = rep.runs;
    rep.history.push_back(rec);
    if (req.on_iteration) req.on_iteration(rec);
    const Verification& v = rec.verification;
    if (!v.complete) {
      if (!best) {
        rep.status = "runs_failed";
        rep.message = "the verification runs of the first proposal failed: " + v.message;
        rep.wall_seconds = elapsed();
        return rep;
      }
      break;  // keep the best complete iteration
    }
    if (!best || v.largest_error < rep.history[*best].verification.largest_error)
      best = rep.history.size() - 1;
    if (v.largest_error <= rock.tolerance) break;
    // 3: the relations corrected by the residuals measured at this proposal (ratio, then secant).
    const auto point = [](const IterationRecord& r) {
      CorrectionPoint p{as_array(r.predicted), {}};
      for (int k = 0; k < 4; ++k) p.measured[k] = r.verification.properties[k].mean;
      return p;
    };
    std::optional<CorrectionPoint> before;
    if (rep.history.size() >= 2 && rep.history[rep.history.size() - 2].verification.complete)
      before = point(rep.history[rep.history.size() - 2]);
    std::array<double, 4> error{};
    for (int k = 0; k < 4; ++k) error[k] = v.properties[k].relative_error;
    aimed = hold_settled(corrected_targets(target, point(rec), before, rock.tolerance), aimed,
                         error, rock.tolerance);
    const regress::InversionResult next =
        regress::invert_nlopt(req.relations, from_array(aimed), rock.phi_b_deg);
    micro = next.micro;
  }
  if (!best) {
    rep.status = "tolerance_not_met";
    rep.message = fmt::format("the budget ({} runs, {:g} min) allows no verification",
                              rock.budget_runs, rock.budget_minutes);
    rep.wall_seconds = elapsed();
    return rep;
  }
  rep.verification = rep.history[*best].verification;
  {
    const auto predicted = as_array(rep.history[*best].predicted);
    std::array<std::vector<double>, 4> samples;
    for (std::size_t i = 0; i < rep.verification.seeds.size(); ++i) {
      std::array<double, 4> corrected{};
      for (int k = 0; k < 4; ++k)
        corrected[k] = target[k] * predicted[k] / rep.verification.properties[k].values.at(i);
      const regress::MicroParameters m =
          regress::invert_nlopt(req.relations, from_array(corrected), rock.phi_b_deg).micro;
      rep.per_realisation.push_back(m);
      const double v[4] = {m.k_star, m.E_star_GPa, m.t_MPa, m.c_MPa};
      for (int k = 0; k < 4; ++k) samples[k].push_back(v[k]);
    }
    for (int k = 0; k < 4; ++k) {
      const PropertyStats st = property_stats(1.0, samples[k]);
      rep.micro_mean[k] = st.mean;
      rep.micro_cov[k] = st.cov;
    }
  }
  // 4: the accepted micro-parameters on realisations they never saw.
  rep.held_out = verify(req, rep.verification.micro, fresh, study, "held-out check");
  rep.runs += runs_per_verification;
  rep.held_out_agrees = rep.held_out.complete;
  for (int k = 0; k < 4 && rep.held_out_agrees; ++k) {
    const PropertyStats& h = rep.held_out.properties[k];
    const double m = rep.verification.properties[k].mean;
    rep.held_out_agrees = m >= h.ci_low && m <= h.ci_high;
  }
  int worst = 0;
  for (int k = 1; k < 4; ++k)
    if (std::fabs(rep.verification.properties[k].relative_error) >
        std::fabs(rep.verification.properties[worst].relative_error))
      worst = k;
  const double worst_error = rep.verification.properties[worst].relative_error;
  if (rep.verification.largest_error <= rock.tolerance) {
    rep.status = "calibrated";
    rep.message = fmt::format("all four properties within {:g} % after {} iteration(s)",
                              100 * rock.tolerance, rep.history.size());
  } else {
    rep.status = "tolerance_not_met";
    rep.message = fmt::format(
        "{} missed by {:+.2f} % (tolerance {:g} %) within the budget of {} runs / {:g} min",
        kPropertyNames[worst], 100 * worst_error, 100 * rock.tolerance, rock.budget_runs,
        rock.budget_minutes);
  }
  if (!rep.held_out.complete) rep.message += "; held-out runs failed: " + rep.held_out.message;
  rep.wall_seconds = elapsed();
  if (!req.store_path.empty()) {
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
  for (int k = 0; k < 4; ++k) {
    const PropertyStats& p = v.properties[k];
    const char* name = kPropertyNames[k];
    j["target"][name] = p.target;
    j["values"][name] = p.values;
    j["mean"][name] = number_or_null(p.mean);
    j["cov"][name] = number_or_null(p.cov);
    j["relative_error"][name] = number_or_null(p.relative_error);
    j["ci95"][name] = {number_or_null(p.ci_low), number_or_null(p.ci_high)};
  }
  return j;
}

}  // namespace

std::string report_json(const CalibrationRequest& req, const CalibrationReport& rep) {
  const Rock& rock = req.rock;
  nlohmann::json j;
  j["rock"] = rock.name;
  j["status"] = rep.status;
  j["message"] = rep.message;
  j["target"] = {{"UCS", rock.target.ucs_MPa},
                 {"TS", rock.target.ts_MPa},
                 {"E", rock.target.E_GPa},
                 {"nu", rock.target.nu},
                 {"units", {{"UCS", "MPa"}, {"TS", "MPa"}, {"E", "GPa"}, {"nu", "-"}}}};
  j["tolerance"] = rock.tolerance;
  j["relations"] = req.relations.source;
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
    j["verification"] = verification_json(rep.verification);
    j["held_out"] = verification_json(rep.held_out);
    j["held_out"]["agrees_within_95"] = rep.held_out_agrees;
    nlohmann::json spread{{"per_realisation", nlohmann::json::array()}};
    for (const regress::MicroParameters& m : rep.per_realisation)
      spread["per_realisation"].push_back(micro_json(m, rock));
    const char* names[] = {"k_star", "E_star_GPa", "t_MPa", "c_MPa"};
    for (int k = 0; k < 4; ++k) {
      spread["mean"][names[k]] = number_or_null(rep.micro_mean[k]);
      spread["cov"][names[k]] = number_or_null(rep.micro_cov[k]);
    }
    j["proposal_spread"] = spread;
  }
  nlohmann::json history = nlohmann::json::array();
  for (const IterationRecord& it : rep.history) {
    nlohmann::json h{{"iteration", it.iteration},
                     {"proposal", micro_json(it.verification.micro, rock)},
                     {"largest_error", number_or_null(it.verification.largest_error)},
                     {"cumulative_wall_seconds", it.cumulative_wall_seconds},
                     {"cumulative_runs", it.cumulative_runs}};
    for (int k = 0; k < 4; ++k) {
      h["mean"][kPropertyNames[k]] = number_or_null(it.verification.properties[k].mean);
      h["relative_error"][kPropertyNames[k]] =
          number_or_null(it.verification.properties[k].relative_error);
    }
    history.push_back(h);
  }
  j["history"] = history;
  j["runs"] = rep.runs;
  j["wall_seconds"] = rep.wall_seconds;
  if (!rep.study.empty()) j["study"] = rep.study;
  return j.dump(2);
}

}  // namespace rockcal::calibrate
