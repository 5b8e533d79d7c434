#include "rockcal/calibrate/cost_study.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "rockcal/calibrate/run_cache.hpp"
#include "rockcal/calibrate/studies.hpp"

namespace rockcal::calibrate {
namespace {

struct Knob {
  std::string name;
  std::vector<double> values;
  double reference;
  std::function<void(Scene&, double)> set;
};

// One setting's row from its realisations.
CostRow summarise(const std::string& knob, double value, const std::vector<const StudyRow*>& rows) {
  CostRow out;
  out.knob = knob;
  out.value = value;
  out.realisations = int(rows.size());
  std::map<std::string, int> other;
  for (int k = 0; k < 4; ++k) {
    double sum = 0;
    int n = 0;
    for (const StudyRow* r : rows)
      if (auto v = r->values[k]) sum += *v, ++n;
    if (n > 0) out.mean[k] = sum / n;
  }
  for (const StudyRow* r : rows) {
    out.cpu_seconds += r->wall_seconds;
    for (const auto& [kind, status] : r->statuses) {
      ++out.runs;
      if (is_lab_value(status))
        ++out.lab_values;
      else
        ++other[status];
    }
  }
  for (const auto& [status, n] : other)
    out.note += (out.note.empty() ? "" : ", ") + std::to_string(n) + " " + status;
  return out;
}

void set_deviations(std::vector<CostRow>& rows) {
  const auto ref =
      std::find_if(rows.begin(), rows.end(), [](const CostRow& r) { return r.reference; });
  if (ref == rows.end()) return;
  for (CostRow& r : rows) {
    for (int k = 0; k < 4; ++k)
      if (r.mean[k] && ref->mean[k] && *ref->mean[k] != 0)
        r.deviation_percent[k] = 100 * (*r.mean[k] - *ref->mean[k]) / std::abs(*ref->mean[k]);
    // The largest deviation is only meaningful when every property was measured.
    if (std::all_of(r.deviation_percent.begin(), r.deviation_percent.end(),
                    [](const auto& d) { return d.has_value(); })) {
      double m = 0;
      for (const auto& d : r.deviation_percent) m = std::max(m, std::abs(*d));
      r.max_abs_deviation_percent = m;
    }
  }
}

}  // namespace

std::vector<CostRow> run_cost_study(const std::string& name, const Scene& base,
                                    const CostOptions& options, const std::string& store_path,
                                    int workers, bool quiet) {
  const std::vector<Knob> knobs = {
      {"loading_velocity", options.velocity_factors,
       *std::min_element(options.velocity_factors.begin(), options.velocity_factors.end()),
       [](Scene& s, double f) {
         if (s.loading.strain_rate > 0)
           s.loading.strain_rate *= f;
         else
           s.loading.platen_velocity *= f, s.loading.grip_velocity *= f,
               s.loading.brazilian_velocity *= f;
       }},
      {"width_over_d", options.w_over_d,
       *std::max_element(options.w_over_d.begin(), options.w_over_d.end()),
       [](Scene& s, double wd) { s.specimen.width_over_d = wd; }},
      {"density_scaling", options.density_scaling,
       *std::min_element(options.density_scaling.begin(), options.density_scaling.end()),
       [](Scene& s, double f) { s.run.density_scaling = f; }},
  };
  // One batch for the three knobs (so both cores stay busy), each distinct scene once: the base
  // point is a setting of every knob.
  std::vector<StudyPoint> points;
  std::map<std::string, std::size_t> index_of;
  std::vector<std::vector<std::size_t>> knob_points(knobs.size());
  for (std::size_t k = 0; k < knobs.size(); ++k)
    for (double v : knobs[k].values) {
      StudyPoint p{{{knobs[k].name, v}}, base};
      knobs[k].set(p.scene, v);
      const auto [it, added] = index_of.emplace(canonical_inputs(p.scene), points.size());
      if (added) points.push_back(p);
      knob_points[k].push_back(it->second);
    }
  const std::vector<StudyRow> rows =
      run_study(name + "/settings", points, options.base_realisations, store_path, workers, quiet);
  std::vector<CostRow> out;
  for (std::size_t k = 0; k < knobs.size(); ++k) {
    std::vector<CostRow> part;
    for (std::size_t i = 0; i < knobs[k].values.size(); ++i) {
      std::vector<const StudyRow*> mine;
      for (const StudyRow& r : rows)
        if (r.point == knob_points[k][i]) mine.push_back(&r);
      part.push_back(summarise(knobs[k].name, knobs[k].values[i], mine));
      part.back().reference = knobs[k].values[i] == knobs[k].reference;
    }
    set_deviations(part);
    out.insert(out.end(), part.begin(), part.end());
  }
  // Realisations: the mean of seeds 1..R against the mean of all of them, at the base point.
  const int most = *std::max_element(options.realisations.begin(), options.realisations.end());
  const std::vector<StudyRow> seeds =
      run_study(name + "/realisations", {StudyPoint{{{"realisations", double(most)}}, base}}, most,
                store_path, workers, quiet);
  std::vector<CostRow> part;
  for (int r : options.realisations) {
    std::vector<const StudyRow*> mine;
    for (const StudyRow& row : seeds)
      if (row.seed <= std::uint64_t(r)) mine.push_back(&row);
    part.push_back(summarise("realisations", r, mine));
    part.back().reference = r == most;
  }
  set_deviations(part);
  out.insert(out.end(), part.begin(), part.end());
  return out;
}

}  // namespace rockcal::calibrate
