#include "rockcal/calibrate/regression_data.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "rockcal/calibrate/lab_values.hpp"
#include "rockcal/calibrate/run_cache.hpp"

namespace rockcal::calibrate {

RegressionData regression_data(db::RunStore& store, long study_id) {
  RegressionData d;
  d.span.fill({INFINITY, -INFINITY});
  for (const std::string& key : store.study_runs(study_id)) {
    const auto run = store.find(key);
    if (!run) continue;
    if (!is_lab_value(run->status)) {
      ++d.skipped;  // only quasi-static lab values are data
      continue;
    }
    const auto& v = run->results;
    auto get = [&](const char* n) { return v.count(n) ? v.at(n) : NAN; };
    const double k = get("k_star"), E = get("E_star_GPa"), t = get("t_MPa"), c = get("c_MPa"),
                 phi = get("phi_b_deg") * std::numbers::pi / 180.0;
    ++d.lab_values;
    const double point[5] = {k, E, t, c / t, get("phi_b_deg")};
    for (int p = 0; p < 5; ++p)
      d.span[p] = {std::min(d.span[p][0], point[p]), std::max(d.span[p][1], point[p])};
    auto& rel = d.relations;  // kRelationTables' order
    if (v.count("nu")) {
      rel[0].x.push_back({k});
      rel[0].y.push_back(get("nu"));
    }
    if (v.count("E_GPa")) {
      rel[1].x.push_back({k});
      rel[1].y.push_back(get("E_GPa") / E);
    }
    if (v.count("TS_MPa")) {
      rel[2].x.push_back({k});
      rel[2].y.push_back(get("TS_MPa") / t);
    }
    if (v.count(kBrazilianStrength.result) && get(kBrazilianStrength.valid_when) == 1.0) {
      rel[4].x.push_back({k});
      rel[4].y.push_back(get(kBrazilianStrength.result) / t);
    }
    if (v.count("UCS_MPa")) {
      rel[3].x.push_back({k, std::tan(phi), E / c, t / c});
      rel[3].y.push_back(get("UCS_MPa") / c);
    }
  }
  return d;
}

}  // namespace rockcal::calibrate
