// Inversion of fitted micro-macro relations with NLopt: target macro properties -> flat-joint
// micro-parameters (k*, E*, t, c) for a fixed phi_b, and the thesis' sequential four-step
// procedure (k* from nu, E* from E, t from TS, c from UCS) as a special case.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace rockcal::regress {

struct Relation {
  std::string model;
  std::vector<double> coefficients;
  // The AAREP (fraction) of the fit that produced the coefficients, on its own data; NaN when the
  // file does not say. A fresh data set is predicted as well as this if the relation holds.
  double reported_aarep = std::numeric_limits<double>::quiet_NaN();
};

// The box of micro-parameters a set of relations was fitted on, {low, high} per parameter (NaN:
// not known, as for the thesis' coefficients). Outside it the relations extrapolate: the linear
// k* term of UCS/c, fitted on k* 1.2-4, took coal's calibration to k* 7.6 and carried its early
// specimens with a k* sensitivity its own runs did not show (docs/calibration.md).
struct DesignBox {
  static constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  std::array<double, 2> k_star{kUnknown, kUnknown}, E_star_GPa{kUnknown, kUnknown},
      t_MPa{kUnknown, kUnknown}, c_over_t{kUnknown, kUnknown}, phi_b_deg{kUnknown, kUnknown};
};

// nu = f(k*), E/E* = f(k*), TS/t = f(k*), UCS/c = f(k*, tan phi_b, E*/c, t/c); thesis units
// inside the relations: E* in GPa, c and t in MPa. `tensile` is direct tension's; `brazilian`
// (BTS/t = f(k*), empty model when a file has none: the thesis fitted none) is the Brazilian
// test's, which a calibration against a BTS target inverts in tensile's place.
struct Relations {
  Relation poisson, modulus, tensile, ucs, brazilian;
  std::string source;
  DesignBox design;
};

// The relations by their table in a coefficients file, in file order: what the reader, the
// writer and `rockcal regress` loop over.
struct RelationInfo {
  const char* table;   // poisson, modulus, tensile, ucs, brazilian
  const char* y_name;  // what it predicts: nu, E/E*, TS/t, UCS/c, BTS/t
  const char* model;   // the model `rockcal regress` fits
  Relation Relations::*member;
  bool required;  // every coefficients file holds it (brazilian only where a study ran discs)
};
inline constexpr RelationInfo kRelationTables[] = {
    {"poisson", "nu", "log_linear", &Relations::poisson, true},
    {"modulus", "E/E*", "log_linear", &Relations::modulus, true},
    {"tensile", "TS/t", "log_linear", &Relations::tensile, true},
    {"ucs", "UCS/c", "thesis_ucs", &Relations::ucs, true},
    {"brazilian", "BTS/t", "log_linear", &Relations::brazilian, false},
};

// The thesis' paper coefficients (eq. 3.15, 3.17, 3.19, 3.20), as shipped in data/.
Relations paper_relations();

struct MacroProperties {
  double ucs_MPa = 0, ts_MPa = 0, E_GPa = 0, nu = 0;
};
struct MicroParameters {
  double k_star = 0, E_star_GPa = 0, t_MPa = 0, c_MPa = 0;
};
struct MicroBounds {
  double k_star_min = 1.0, k_star_max = 20.0;
  double E_star_min = 0.01, E_star_max = 1000.0;  // GPa
  double t_min = 1e-3, t_max = 2000.0;            // MPa
  double c_min = 1e-3, c_max = 5000.0;            // MPa
};

MacroProperties predict(const Relations& r, const MicroParameters& micro,
                        double friction_angle_deg);

// Each micro-parameter that lies outside the relations' design box, as "k* = 7.58 (fitted on
// 1.2-4)"; empty inside the box or when the box is not known.
std::vector<std::string> outside_design(const Relations& r, const MicroParameters& micro,
                                        double friction_angle_deg);

struct InversionResult {
  MicroParameters micro;
  MacroProperties predicted;
  std::array<double, 4> relative_error{};  // (pred - target)/target for UCS, TS, E, nu
  bool reachable = true;  // false: target outside what the relations reach within the bounds
  std::string status;     // "ok" or "out_of_range"
  std::string message;
  std::string method;
  int evaluations = 0;
};

InversionResult invert_sequential(const Relations& r, const MacroProperties& target,
                                  double friction_angle_deg, const MicroBounds& bounds = {});
// Minimises the sum of squared relative errors over (ln k*, ln E*, ln t, ln c) within the bounds
// (NLopt BOBYQA), started from the sequential solution.
InversionResult invert_nlopt(const Relations& r, const MacroProperties& target,
                             double friction_angle_deg, const MicroBounds& bounds = {});

}  // namespace rockcal::regress
