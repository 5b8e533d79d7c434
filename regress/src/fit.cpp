// Least-squares fitting of micro-macro relations with Ceres (autodiff residuals per model).
#include "rockcal/regress/fit.hpp"

#include <ceres/ceres.h>

#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>

namespace rockcal::regress {
namespace {

// Each model: its size and a templated evaluation, so Ceres can differentiate it exactly.
struct LogLinear {
  static constexpr int kVariables = 1, kCoefficients = 2;
  template <class T>
  static T eval(const T* c, const double* x) {
    return c[0] * std::log(x[0]) + c[1];
  }
};
struct ThesisUcs {
  static constexpr int kVariables = 4, kCoefficients = 5;
  template <class T>
  static T eval(const T* c, const double* x) {
    return c[0] * x[0] + c[1] * x[1] + c[2] * x[2] + c[3] * x[3] + c[4];
  }
};
struct ThesisUcsInteraction {
  static constexpr int kVariables = 4, kCoefficients = 6;
  template <class T>
  static T eval(const T* c, const double* x) {
    return c[0] * x[0] + c[1] * x[1] + c[2] * x[2] + c[3] * x[3] + c[4] + c[5] * x[0] * x[3];
  }
};
struct DifPower {
  static constexpr int kVariables = 1, kCoefficients = 3;
  template <class T>
  static T eval(const T* c, const double* x) {
    using ceres::pow;
    using std::pow;
    return c[0] * pow(T(x[0]), c[1]) + c[2];
  }
};

template <class M>
struct Residual {
  const double* x;
  double y;
  template <class T>
  bool operator()(const T* c, T* r) const {
    r[0] = M::eval(c, x) - T(y);
    return true;
  }
};

struct Entry {
  ModelInfo info;
  std::vector<double> initial;
  bool positive_x = false;  // ln x or x^B: every x must be > 0
  std::function<double(const double*, const double*)> evaluate;
  std::function<ceres::CostFunction*(const double*, double)> cost;
};

template <class M>
Entry entry(ModelInfo info, std::vector<double> initial, bool positive_x = false) {
  return {std::move(info), std::move(initial), positive_x,
          [](const double* c, const double* x) { return M::eval(c, x); },
          [](const double* x, double y) -> ceres::CostFunction* {
            return new ceres::AutoDiffCostFunction<Residual<M>, 1, M::kCoefficients>(
                new Residual<M>{x, y});
          }};
}

const std::vector<Entry>& registry() {
  static const std::vector<Entry> r = {
      entry<LogLinear>({"log_linear", "y = a ln(k_star) + b", {"k_star"}, {"a", "b"}}, {0.1, 0.1},
                       true),
      entry<ThesisUcs>({"thesis_ucs",
                        "UCS/c = a k* + b tan(phi_b) + c E*/c + d t/c + e (E* GPa, c and t MPa)",
                        {"k_star", "tan_phi_b", "E_star_over_c", "t_over_c"},
                        {"a", "b", "c", "d", "e"}},
                       {0, 0, 0, 0, 1}),
      entry<ThesisUcsInteraction>({"thesis_ucs_interaction",
                                   "UCS/c = a k* + b tan(phi_b) + c E*/c + d t/c + e + f k* t/c",
                                   {"k_star", "tan_phi_b", "E_star_over_c", "t_over_c"},
                                   {"a", "b", "c", "d", "e", "f"}},
                                  {0, 0, 0, 0, 1, 0}),
      entry<DifPower>(
          {"dif_power", "DIF = A (rate/rate_ref)^B + C", {"rate_over_reference"}, {"A", "B", "C"}},
          {0.02, 1.0, 1.0}, true),
  };
  return r;
}

const Entry& find(const std::string& name) {
  for (const Entry& e : registry())
    if (e.info.name == name) return e;
  std::string names;
  for (const Entry& e : registry()) names += (names.empty() ? "" : ", ") + e.info.name;
  throw std::invalid_argument("unknown model \"" + name + "\" (known: " + names + ")");
}

}  // namespace

const std::vector<ModelInfo>& models() {
  static const std::vector<ModelInfo> m = [] {
    std::vector<ModelInfo> v;
    for (const Entry& e : registry()) v.push_back(e.info);
    return v;
  }();
  return m;
}

const ModelInfo& model_info(const std::string& name) { return find(name).info; }

double evaluate(const std::string& model, const std::vector<double>& c,
                const std::vector<double>& x) {
  const Entry& e = find(model);
  if (c.size() != e.info.coefficients.size() || x.size() != e.info.variables.size())
    throw std::invalid_argument("model " + model + ": expected " +
                                std::to_string(e.info.coefficients.size()) + " coefficients and " +
                                std::to_string(e.info.variables.size()) + " variables");
  return e.evaluate(c.data(), x.data());
}

double r_squared(const std::vector<double>& obs, const std::vector<double>& pred) {
  double mean = 0.0;
  for (double o : obs) mean += o;
  mean /= double(obs.size());
  double res = 0.0, tot = 0.0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    res += (obs[i] - pred[i]) * (obs[i] - pred[i]);
    tot += (obs[i] - mean) * (obs[i] - mean);
  }
  return tot > 0.0 ? 1.0 - res / tot : (res == 0.0 ? 1.0 : 0.0);
}

double aarep(const std::vector<double>& obs, const std::vector<double>& pred) {
  double s = 0.0;
  for (std::size_t i = 0; i < obs.size(); ++i) s += std::fabs(pred[i] - obs[i]) / std::fabs(obs[i]);
  return obs.empty() ? 0.0 : s / double(obs.size());
}

FitResult fit(const std::string& model, const FitData& data, const FitOptions& options) {
  const Entry& e = find(model);
  const std::size_t p = e.info.coefficients.size(), n = data.y.size();
  if (data.x.size() != n) throw std::invalid_argument("fit: x and y have different lengths");
  if (n <= p)
    throw std::invalid_argument("fit: model " + model + " needs more than " + std::to_string(p) +
                                " observations, got " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i) {
    if (data.x[i].size() != e.info.variables.size())
      throw std::invalid_argument("fit: row " + std::to_string(i) + " has " +
                                  std::to_string(data.x[i].size()) + " variables, model " + model +
                                  " needs " + std::to_string(e.info.variables.size()));
    if (!std::isfinite(data.y[i]))
      throw std::invalid_argument("fit: observation " + std::to_string(i) + " is not finite");
    for (std::size_t v = 0; v < data.x[i].size(); ++v) {
      const double x = data.x[i][v];
      if (!std::isfinite(x) || (e.positive_x && !(x > 0.0)))
        throw std::invalid_argument("fit: " + e.info.variables[v] + " must be " +
                                    (e.positive_x ? "> 0 for " + model : "finite") + " (row " +
                                    std::to_string(i) + ": " + std::to_string(x) + ")");
    }
  }
  // A variable that never changes cannot separate its coefficient from the others: the
  // Jacobian is rank deficient and any "fit" just returns the initial guess.
  for (std::size_t v = 0; v < e.info.variables.size(); ++v) {
    bool varies = false;
    for (std::size_t i = 1; i < n && !varies; ++i) varies = data.x[i][v] != data.x[0][v];
    if (!varies)
      throw std::invalid_argument("fit: " + e.info.variables[v] + " is constant (" +
                                  std::to_string(data.x[0][v]) + ") in every row, so model " +
                                  model + " cannot be fitted; vary it in the data");
  }
  if (!std::isfinite(options.loss_scale) || !(options.loss_scale > 0.0))
    throw std::invalid_argument("fit: loss scale must be a finite number > 0");
  FitResult out;
  out.model = model;
  out.observations = int(n);
  std::vector<double> c = options.initial.empty() ? e.initial : options.initial;
  if (c.size() != p) throw std::invalid_argument("fit: wrong number of initial coefficients");
  ceres::Problem problem;
  for (std::size_t i = 0; i < n; ++i) {
    ceres::LossFunction* loss = nullptr;
    if (options.loss == "huber") {
      loss = new ceres::HuberLoss(options.loss_scale);
    } else if (options.loss == "cauchy") {
      loss = new ceres::CauchyLoss(options.loss_scale);
    } else if (options.loss != "none") {
      throw std::invalid_argument("fit: loss must be none, huber or cauchy");
    }
    problem.AddResidualBlock(e.cost(data.x[i].data(), data.y[i]), loss, c.data());
  }
  ceres::Solver::Options so;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.gradient_tolerance = 1e-16;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.converged = summary.IsSolutionUsable();
  out.message = summary.BriefReport();
  out.coefficients = c;
  for (std::size_t i = 0; i < n; ++i) {
    out.predicted.push_back(e.evaluate(c.data(), data.x[i].data()));
    out.residuals.push_back(data.y[i] - out.predicted.back());
  }
  double ss = 0.0;
  for (double r : out.residuals) ss += r * r;
  out.rmse = std::sqrt(ss / double(n));
  out.r2 = r_squared(data.y, out.predicted);
  out.aarep = aarep(data.y, out.predicted);
  // Ceres' covariance assumes unit-variance residuals: scale by s^2 = SS_res/(n - p).
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{c.data(), c.data()}};
  out.standard_errors.assign(p, std::numeric_limits<double>::quiet_NaN());
  if (covariance.Compute(blocks, &problem)) {
    std::vector<double> cov(p * p);
    covariance.GetCovarianceBlock(c.data(), c.data(), cov.data());
    const double s2 = ss / double(n - p);
    for (std::size_t k = 0; k < p; ++k) out.standard_errors[k] = std::sqrt(cov[k * p + k] * s2);
  }
  // A fit is converged only if Ceres found a usable solution and the coefficients are determined
  // (a rank-deficient problem has no covariance: its "solution" is arbitrary).
  bool determined = true;
  for (double se : out.standard_errors) determined &= std::isfinite(se);
  for (double v : out.coefficients) determined &= std::isfinite(v);
  if (out.converged && !determined) {
    out.converged = false;
    out.message =
        "the coefficients are not determined by the data (singular covariance); " + out.message;
  }
  return out;
}

}  // namespace rockcal::regress
