#include "rockcal/calibrate/lab_values.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rockcal::calibrate {

Properties calibrated_properties(solver::LabTestKind tensile_test) {
  Properties out = kProperties;
  if (tensile_test == solver::LabTestKind::kBrazilian)
    out[1] = kBrazilianStrength;
  else if (tensile_test != solver::LabTestKind::kDirectTension)
    throw std::invalid_argument(std::string("a tensile strength is measured by direct tension or "
                                            "the Brazilian test, not by ") +
                                solver::lab_test(tensile_test).name);
  return out;
}

LabValues lab_values(const std::vector<LabRun>& runs, const Properties& properties) {
  LabValues out;
  for (const LabRun& run : runs) {
    if (!is_lab_value(run.record.status)) continue;
    for (int k = 0; k < kPropertyCount; ++k) {
      const PropertyInfo& p = properties[k];
      if (p.test != run.kind) continue;
      if (p.valid_when && stored_value(run.record, p.valid_when) != 1.0) continue;
      const std::optional<double> v = stored_value(run.record, p.result);
      if (v && std::isfinite(*v)) out[k] = *v;
    }
  }
  return out;
}

BatchTests property_tests(const Properties& properties) {
  BatchTests tests;
  for (const PropertyInfo& p : properties)
    if (std::find(tests.begin(), tests.end(), p.test) == tests.end()) tests.push_back(p.test);
  return tests;
}

}  // namespace rockcal::calibrate
