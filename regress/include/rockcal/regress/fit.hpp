// Micro-macro relations: a small model layer (a model is a named function of micro-parameter
// groups with coefficients) and least-squares fitting with Ceres Solver, reporting coefficients,
// standard errors (Ceres covariance scaled by the residual variance), R^2, AAREP and residuals.
#pragma once

#include <string>
#include <vector>

namespace rockcal::regress {

struct ModelInfo {
  std::string name;
  std::string formula;
  std::vector<std::string> variables;     // x columns, in order
  std::vector<std::string> coefficients;  // fitted, in order
};

// Models: log_linear (thesis 3.15, 3.17, 3.19), thesis_ucs (3.20), thesis_ucs_interaction
// (3.20 plus a k* t/c term), dif_power (DIF = A x^B + C, eq. 4.4).
const std::vector<ModelInfo>& models();
const ModelInfo& model_info(const std::string& name);  // throws std::invalid_argument
double evaluate(const std::string& model, const std::vector<double>& coefficients,
                const std::vector<double>& x);

struct FitData {
  std::vector<std::vector<double>> x;  // one row per observation
  std::vector<double> y;
};

struct FitOptions {
  std::string loss = "none";    // none, huber, cauchy (robust losses for outliers)
  double loss_scale = 1.0;      // in units of y
  std::vector<double> initial;  // default: model-specific
  int max_iterations = 200;
};

struct FitResult {
  std::string model;
  std::vector<double> coefficients, standard_errors;
  double r2 = 0.0, aarep = 0.0, rmse = 0.0;
  std::vector<double> predicted, residuals;  // residual = observed - predicted
  int observations = 0;
  bool converged = false;
  std::string message;  // Ceres' termination report
};

FitResult fit(const std::string& model, const FitData& data, const FitOptions& options = {});

// Discrepancy measures of the thesis: R^2 = 1 - SS_res/SS_tot, AAREP = mean |pred - obs|/obs.
double r_squared(const std::vector<double>& observed, const std::vector<double>& predicted);
double aarep(const std::vector<double>& observed, const std::vector<double>& predicted);

}  // namespace rockcal::regress
