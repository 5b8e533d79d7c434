// The four properties a calibration, a study, the envelope and the parity check read from lab
// runs (UCS, TS, E, nu: the property order everywhere), which test measures each, and the one
// rule for which runs count.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "rockcal/calibrate/run_cache.hpp"
#include "rockcal/solver/lab_tests.hpp"

namespace rockcal::calibrate {

inline constexpr int kPropertyCount = 4;

struct PropertyInfo {
  const char* name;    // "UCS": printed, and the key in JSON reports
  const char* unit;    // "MPa"; "" for nu
  const char* result;  // the stored result it is read from: "UCS_MPa"
  // The key in input files: a rock's [target], a scene's [reference], a parity case's [pfc2d].
  const char* key;
  solver::LabTestKind test;
  // A stored result that must be 1 for the run to measure the property (a Brazilian disc that
  // did not split along its loaded diameter is no BTS: ISRM 1978); nullptr: none.
  const char* valid_when = nullptr;
};
using Properties = std::array<PropertyInfo, kPropertyCount>;
inline constexpr Properties kProperties = {{
    {"UCS", "MPa", "UCS_MPa", "ucs_MPa", solver::LabTestKind::kUniaxialCompression},
    {"TS", "MPa", "TS_MPa", "ts_MPa", solver::LabTestKind::kDirectTension},
    {"E", "GPa", "E_GPa", "E_GPa", solver::LabTestKind::kUniaxialCompression},
    {"nu", "", "nu", "nu", solver::LabTestKind::kUniaxialCompression},
}};
// The tensile strength as the Brazilian test measures it.
inline constexpr PropertyInfo kBrazilianStrength = {
    "BTS", "MPa", "BTS_MPa", "ts_MPa", solver::LabTestKind::kBrazilian, "central_split"};

// The four properties with the tensile strength measured by `tensile_test` (direct tension or
// the Brazilian test; a rock's target.ts_test). Throws std::invalid_argument for another test.
Properties calibrated_properties(solver::LabTestKind tensile_test);
// The tensile strength's test as messages name it: "tension" or "Brazilian".
inline const char* tensile_test_noun(const Properties& properties) {
  return properties[1].test == solver::LabTestKind::kBrazilian ? "Brazilian" : "tension";
}

// One scene's properties, each absent when its test did not run or did not give a lab value.
using LabValues = std::array<std::optional<double>, kPropertyCount>;

// The lab values of one scene's runs. A property counts when the run of its test is a lab value
// (is_lab_value: completed or strain_limit, never a dynamic response), the stored number is
// finite and the run is valid for it (valid_when); the solver reports only physically possible
// numbers (E > 0, -1 < nu < 1).
LabValues lab_values(const std::vector<LabRun>& runs, const Properties& properties = kProperties);

// The tests the properties come from (each once, in property order): what a batch that wants
// every property runs.
BatchTests property_tests(const Properties& properties = kProperties);

}  // namespace rockcal::calibrate
