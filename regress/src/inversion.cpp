// Inversion of micro-macro relations (thesis section 3.4 procedure, and a joint NLopt search).
#include "rockcal/regress/inversion.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <nlopt.hpp>
#include <numbers>
#include <sstream>

#include "rockcal/regress/fit.hpp"

namespace rockcal::regress {
namespace {

double tan_deg(double deg) { return std::tan(deg * std::numbers::pi / 180.0); }

double ucs_over_c(const Relations& r, const MicroParameters& m, double phi_deg) {
  return evaluate(r.ucs.model, r.ucs.coefficients,
                  {m.k_star, tan_deg(phi_deg), m.E_star_GPa / m.c_MPa, m.t_MPa / m.c_MPa});
}

// Root of f(x) = target on [lo, hi] for a monotone f, by bisection in log space (all the
// micro-parameters are positive). Returns false (and the nearer end) if target is not bracketed.
bool solve_monotone(const std::function<double(double)>& f, double target, double lo, double hi,
                    double& x) {
  double flo = f(lo) - target, fhi = f(hi) - target;
  if (flo == 0.0) return x = lo, true;
  if (fhi == 0.0) return x = hi, true;
  if ((flo > 0) == (fhi > 0)) {
    x = std::fabs(flo) < std::fabs(fhi) ? lo : hi;
    return false;
  }
  double a = std::log(lo), b = std::log(hi);
  for (int i = 0; i < 200 && b - a > 1e-15; ++i) {
    const double mid = 0.5 * (a + b);
    const double fm = f(std::exp(mid)) - target;
    if ((fm > 0) == (flo > 0)) {
      a = mid;
      flo = fm;
    } else {
      b = mid;
    }
  }
  x = std::exp(0.5 * (a + b));
  return true;
}

void finish(InversionResult& out, const Relations& r, const MacroProperties& target,
            double phi_deg) {
  out.predicted = predict(r, out.micro, phi_deg);
  const double t[4] = {target.ucs_MPa, target.ts_MPa, target.E_GPa, target.nu};
  const double p[4] = {out.predicted.ucs_MPa, out.predicted.ts_MPa, out.predicted.E_GPa,
                       out.predicted.nu};
  for (int i = 0; i < 4; ++i) out.relative_error[i] = (p[i] - t[i]) / t[i];
  out.status = out.reachable ? "ok" : "out_of_range";
}

}  // namespace

Relations paper_relations() {
  Relations r;
  r.poisson = {"log_linear", {0.155, 0.053}};
  r.modulus = {"log_linear", {-0.185, 1.151}};
  r.tensile = {"log_linear", {-0.035, 0.596}};
  r.ucs = {"thesis_ucs", {-0.056, 0.777, 0.1419, 2.126, 1.167}};
  r.source = "paper (thesis eq. 3.15, 3.17, 3.19, 3.20)";
  return r;
}

MacroProperties predict(const Relations& r, const MicroParameters& m, double phi_deg) {
  MacroProperties out;
  out.nu = evaluate(r.poisson.model, r.poisson.coefficients, {m.k_star});
  out.E_GPa = m.E_star_GPa * evaluate(r.modulus.model, r.modulus.coefficients, {m.k_star});
  out.ts_MPa = m.t_MPa * evaluate(r.tensile.model, r.tensile.coefficients, {m.k_star});
  out.ucs_MPa = m.c_MPa * ucs_over_c(r, m, phi_deg);
  return out;
}

std::vector<std::string> outside_design(const Relations& r, const MicroParameters& m,
                                        double phi_deg) {
  std::vector<std::string> out;
  const auto check = [&](const char* name, double v, const std::array<double, 2>& box) {
    // A relative slack of 1e-9 so that a point on the edge is inside.
    if (!std::isnan(box[0]) && !std::isnan(box[1]) &&
        (v < box[0] * (1 - 1e-9) || v > box[1] * (1 + 1e-9))) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "%s = %.4g (fitted on %.4g-%.4g)", name, v, box[0], box[1]);
      out.emplace_back(buf);
    }
  };
  const DesignBox& d = r.design;
  check("k*", m.k_star, d.k_star);
  check("E*", m.E_star_GPa, d.E_star_GPa);
  check("t", m.t_MPa, d.t_MPa);
  check("c/t", m.c_MPa / m.t_MPa, d.c_over_t);
  check("phi_b", phi_deg, d.phi_b_deg);
  return out;
}

InversionResult invert_sequential(const Relations& r, const MacroProperties& target, double phi_deg,
                                  const MicroBounds& b) {
  for (double v : {target.ucs_MPa, target.ts_MPa, target.E_GPa, target.nu})
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument("invert: targets UCS, TS, E and nu must be positive and finite");
  InversionResult out;
  out.method = "sequential";
  std::ostringstream why;
  MicroParameters& m = out.micro;
  // (1) k* from nu.
  auto nu_of = [&](double k) { return evaluate(r.poisson.model, r.poisson.coefficients, {k}); };
  if (!solve_monotone(nu_of, target.nu, b.k_star_min, b.k_star_max, m.k_star)) {
    out.reachable = false;
    why << "nu = " << target.nu << " is outside the range [" << nu_of(b.k_star_min) << ", "
        << nu_of(b.k_star_max) << "] the relation reaches for k* in [" << b.k_star_min << ", "
        << b.k_star_max << "]; nearest feasible k* = " << m.k_star << ". ";
  }
  // (2) E* from E, (3) t from TS: both proportional at fixed k*.
  const double e_ratio = evaluate(r.modulus.model, r.modulus.coefficients, {m.k_star});
  const double t_ratio = evaluate(r.tensile.model, r.tensile.coefficients, {m.k_star});
  if (!(e_ratio > 0) || !(t_ratio > 0)) {
    out.reachable = false;
    why << "E/E* or TS/t is not positive at k* = " << m.k_star << ". ";
  }
  m.E_star_GPa = std::clamp(target.E_GPa / e_ratio, b.E_star_min, b.E_star_max);
  m.t_MPa = std::clamp(target.ts_MPa / t_ratio, b.t_min, b.t_max);
  // (4) c from UCS (c appears only in the UCS relation).
  auto ucs_of = [&](double c) {
    MicroParameters trial = m;
    trial.c_MPa = c;
    return c * ucs_over_c(r, trial, phi_deg);
  };
  if (!solve_monotone(ucs_of, target.ucs_MPa, b.c_min, b.c_max, m.c_MPa)) {
    out.reachable = false;
    why << "UCS = " << target.ucs_MPa << " MPa cannot be reached with c in [" << b.c_min << ", "
        << b.c_max << "] MPa; nearest c = " << m.c_MPa << ". ";
  }
  out.message = why.str();
  finish(out, r, target, phi_deg);
  return out;
}

InversionResult invert_nlopt(const Relations& r, const MacroProperties& target, double phi_deg,
                             const MicroBounds& b) {
  const InversionResult start = invert_sequential(r, target, phi_deg, b);
  InversionResult out;
  out.method = "nlopt_bobyqa";
  struct Context {
    const Relations* r;
    const MacroProperties* target;
    double phi;
    int evaluations = 0;
  } ctx{&r, &target, phi_deg};
  auto objective = [](const std::vector<double>& x, std::vector<double>&, void* data) {
    auto* c = static_cast<Context*>(data);
    ++c->evaluations;
    const MicroParameters m{std::exp(x[0]), std::exp(x[1]), std::exp(x[2]), std::exp(x[3])};
    const MacroProperties p = predict(*c->r, m, c->phi);
    const double e[4] = {(p.ucs_MPa - c->target->ucs_MPa) / c->target->ucs_MPa,
                         (p.ts_MPa - c->target->ts_MPa) / c->target->ts_MPa,
                         (p.E_GPa - c->target->E_GPa) / c->target->E_GPa,
                         (p.nu - c->target->nu) / c->target->nu};
    double s = 0.0;
    for (double v : e) s += std::isfinite(v) ? v * v : 1e6;
    return s;
  };
  nlopt::opt opt(nlopt::LN_BOBYQA, 4);
  opt.set_lower_bounds(
      {std::log(b.k_star_min), std::log(b.E_star_min), std::log(b.t_min), std::log(b.c_min)});
  opt.set_upper_bounds(
      {std::log(b.k_star_max), std::log(b.E_star_max), std::log(b.t_max), std::log(b.c_max)});
  opt.set_min_objective(objective, &ctx);
  opt.set_xtol_rel(1e-12);
  opt.set_ftol_abs(1e-20);
  opt.set_maxeval(20000);
  std::vector<double> x = {std::log(start.micro.k_star), std::log(start.micro.E_star_GPa),
                           std::log(start.micro.t_MPa), std::log(start.micro.c_MPa)};
  for (int i = 0; i < 4; ++i)  // BOBYQA needs a start strictly inside the box
    x[i] = std::clamp(x[i], opt.get_lower_bounds()[i] + 1e-9, opt.get_upper_bounds()[i] - 1e-9);
  // Unreachable until an evaluation proves otherwise: a throw before (or during) the search
  // must not read as a met target, so the cost is re-evaluated at the point NLopt left.
  double best = HUGE_VAL;
  try {
    opt.optimize(x, best);
  } catch (const std::exception& e) {
    out.message = std::string("NLopt stopped: ") + e.what() + ". ";
    std::vector<double> no_gradient;
    best = HUGE_VAL;
    try {
      best = objective(x, no_gradient, &ctx);
    } catch (const std::exception&) {
    }
  }
  if (!std::isfinite(best)) best = HUGE_VAL;
  out.micro = {std::exp(x[0]), std::exp(x[1]), std::exp(x[2]), std::exp(x[3])};
  out.evaluations = ctx.evaluations;
  out.reachable = best < 1e-8;
  if (!out.reachable)
    out.message +=
        start.message.empty()
            ? "the targets cannot all be met within the bounds; this is the nearest point"
            : start.message + "This is the nearest feasible point.";
  finish(out, r, target, phi_deg);
  return out;
}

}  // namespace rockcal::regress
