// The data set the micro-macro relations are fitted to (`rockcal regress --study`): from every
// lab value of a stored study, each relation's inputs and output (nu against k*, E/E* against k*,
// TS/t and BTS/t against k*, UCS/c against k*, tan phi_b, E*/c and t/c), and the box the runs
// span in the micro-parameters (written as [design], so a calibration can say when it
// extrapolates). A disc that did not split along its loaded diameter is no Brazilian value.
#pragma once

#include <array>

#include "rockcal/db/run_store.hpp"
#include "rockcal/regress/fit.hpp"
#include "rockcal/regress/inversion.hpp"

namespace rockcal::calibrate {

struct RegressionData {
  // In the order of regress::kRelationTables: poisson (nu), modulus (E/E*), tensile (TS/t), ucs
  // (UCS/c), brazilian (BTS/t).
  std::array<regress::FitData, std::size(regress::kRelationTables)> relations;
  int lab_values = 0;  // runs used
  int skipped = 0;     // runs of the study that are not lab values
  // Per micro-parameter (k*, E* [GPa], t [MPa], c/t, phi_b [deg]): the smallest and largest value
  // of the runs used.
  std::array<std::array<double, 2>, 5> span;
};

// Each relation from the runs that measured its property, whichever test that was.
RegressionData regression_data(db::RunStore& store, long study_id);

}  // namespace rockcal::calibrate
