// Flat-joint interface law, 2D (Potyondy 2012; formulation note section 4).
//
// Life of one element (design note, cf. SQLite's numbered invariants):
//  1. Installed bonded (state kBonded), stress-free: gap g_s = 0, bend rotation theta_b = 0.
//  2. Each step: g_s += dU_n, theta_b += dtheta, tau -= ks dU_s. The gap is linear along the
//     interface, g(xi) = g_s - theta_b xi, xi in [-R, R] along t = z x n.
//  3. Bonded: normal traction kn g(xi) everywhere (tension allowed). Break in tension when the
//     centroid stress sigma_e >= t (state kTension), else in shear when |tau| >= c - sigma_e tan
//     phi_b (state kShear). On break tau drops to zero (PFC fj_resmode 0) and the element is
//     recomputed as unbonded in the same step.
//  4. Unbonded: traction kn g(xi) only where g(xi) < 0 (exact partial closure), so a broken
//     interface still resists rotation; shear capped at mu |F_n,e| (Coulomb).
//  Invariant: an element never returns to kBonded.
#pragma once

#include <cmath>
#include <cstdint>

namespace rockcal::solver {

enum ElementState : std::uint8_t {
  kNeverBonded = 0,
  kBrokenTension = 1,
  kBrokenShear = 2,
  kBonded = 3,
};

// Properties of one interface (per-area stiffnesses kn, ks in Pa/m; unit depth).
struct InterfaceProperties {
  double half_length;         // R = lambda min(R1, R2)
  double kn, ks;              // kn = E*/(R1+R2), ks = kn/k*
  double tensile;             // sigma_c [Pa]
  double cohesion;            // c [Pa]
  double tan_friction_angle;  // tan phi_b
  double friction;            // mu
  int element_count;          // N_r
};

struct InterfaceResultant {
  double normal_force;  // F_n, tension positive
  double shear_force;   // F_s along t
  double moment;        // on piece 2 about the contact point
  int tensile_breaks;
  int shear_breaks;
};

// Normal force and moment (about the interface centre) of the traction kn g(xi) integrated over
// the closed part [c, d] of element [a, b]; for a bonded element the whole element.
inline void element_normal(double kn, double gap, double rotation, double a, double b, bool bonded,
                           double& force, double& moment) {
  double c = a, d = b;
  if (!bonded) {
    if (rotation == 0.0) {
      if (gap >= 0.0) c = d;  // fully open
    } else {
      const double zero_gap_xi = gap / rotation;
      if (rotation > 0.0) {
        c = a > zero_gap_xi ? a : zero_gap_xi;
      } else {
        d = b < zero_gap_xi ? b : zero_gap_xi;
      }
    }
    if (c >= d) {
      force = 0.0;
      moment = 0.0;
      return;
    }
  }
  // F = kn [g (d-c) - theta (d^2-c^2)/2],  M = kn [g (d^2-c^2)/2 - theta (d^3-c^3)/3]  (note 4.7)
  const double l1 = d - c;
  const double l2 = 0.5 * (d * d - c * c);
  const double l3 = (d * d * d - c * c * c) * (1.0 / 3.0);
  force = kn * (gap * l1 - rotation * l2);
  moment = kn * (gap * l2 - rotation * l3);
}

// Callback-free break sink: the caller passes a functor receiving (element, mode).
struct NoBreakLog {
  void operator()(int, std::uint8_t) const {}
};

// Advances one interface by the relative increments of piece 2 w.r.t. piece 1 and returns the
// resultants. tau[] and state[] hold element_count entries; `intact` is true while every element
// is still bonded (set it from the states; the function clears it at the first break).
template <class BreakLog = NoBreakLog>
inline InterfaceResultant advance_interface(const InterfaceProperties& p, double& gap,
                                            double& rotation, double* tau, std::uint8_t* state,
                                            bool& intact, double dUn, double dUs, double dtheta,
                                            BreakLog&& log = BreakLog{}) {
  gap += dUn;
  rotation += dtheta;
  const double g = gap, th = rotation;
  InterfaceResultant r{0.0, 0.0, 0.0, 0, 0};
  const int n = p.element_count;
  // 1/n and the other constant factors are multiplications, so the compiler can hoist them: a
  // division per contact and step is a measurable share of the kernel.
  const double length = 2.0 * p.half_length * (1.0 / n);
  if (intact) {
    // Fast path, exact while every element is bonded: all elements have seen the same shear
    // increments, so they share one tau; the weakest element (highest centroid stress, which
    // also has the lowest shear strength) is an outer one. Resultants are the parallel-bond
    // closed forms F = kn A g, M = -kn I theta (note 4.7).
    const double t = tau[0] - p.ks * dUs;
    const double outer = p.half_length - 0.5 * length;
    const double sigma_max = p.kn * (g + (th < 0.0 ? -th : th) * outer);
    double strength = p.cohesion - sigma_max * p.tan_friction_angle;
    if (strength < 0.0) strength = 0.0;
    if (sigma_max < p.tensile && (t < 0.0 ? -t : t) < strength) {
      for (int e = 0; e < n; ++e) tau[e] = t;
      const double area = 2.0 * p.half_length;
      r.normal_force = p.kn * area * g;
      r.shear_force = t * area;
      r.moment = -p.kn * th * area * p.half_length * p.half_length * (1.0 / 3.0);
      return r;
    }
    intact = false;  // something breaks this step: evaluate element by element
  }
  const double own_inertia = length * length * (1.0 / 12.0);  // I_e / A_e about the centroid
  const double shear_increment = p.ks * dUs;
  const double inv_length = 1.0 / length;
  for (int e = 0; e < n; ++e) {
    const double a = -p.half_length + e * length;
    const double centroid = a + 0.5 * length;
    double t = tau[e] - shear_increment;
    double fn, m;
    if (state[e] == kBonded) {
      // Whole element loaded: F = kn A_e g_e, M = kn A_e (g xi_e - theta (xi_e^2 + L_e^2/12)).
      const double sigma = p.kn * (g - th * centroid);  // centroid stress (tension +)
      fn = sigma * length;
      m = p.kn * length * (g * centroid - th * (centroid * centroid + own_inertia));
      std::uint8_t broke = 0;
      if (sigma >= p.tensile) {
        broke = kBrokenTension;
      } else {
        double strength = p.cohesion - sigma * p.tan_friction_angle;
        if (strength < 0.0) strength = 0.0;
        if ((t < 0.0 ? -t : t) >= strength) broke = kBrokenShear;
      }
      if (!broke) {
        tau[e] = t;
        r.normal_force += fn;
        r.shear_force += t * length;
        r.moment += m;
        continue;
      }
      state[e] = broke;
      t = 0.0;  // fj_resmode 0: the shear stress drops to zero
      if (broke == kBrokenTension) {
        ++r.tensile_breaks;
      } else {
        ++r.shear_breaks;
      }
      log(e, broke);
    }
    element_normal(p.kn, g, th, a, a + length, false, fn, m);
    const double limit = -p.friction * fn * inv_length;  // fn <= 0 when unbonded
    if ((t < 0.0 ? -t : t) > limit) t = t < 0.0 ? -limit : limit;
    tau[e] = t;
    r.normal_force += fn;
    r.shear_force += t * length;
    r.moment += m;
  }
  return r;
}

// Resultants of the current interface state without advancing it (for output and tests).
inline InterfaceResultant interface_resultant(const InterfaceProperties& p, double gap,
                                              double rotation, const double* tau,
                                              const std::uint8_t* state) {
  InterfaceResultant r{0.0, 0.0, 0.0, 0, 0};
  const double length = 2.0 * p.half_length / p.element_count;
  for (int e = 0; e < p.element_count; ++e) {
    const double a = -p.half_length + e * length;
    double fn, m;
    element_normal(p.kn, gap, rotation, a, a + length, state[e] == kBonded, fn, m);
    r.normal_force += fn;
    r.moment += m;
    r.shear_force += tau[e] * length;
  }
  return r;
}

// Elastic energy stored in the interface: integral of kn g^2/2 over the loaded part plus
// tau^2 A_e/(2 ks) per element. Used by the finite-difference test of the forces.
inline double interface_energy(const InterfaceProperties& p, double gap, double rotation,
                               const double* tau, const std::uint8_t* state) {
  const int n = p.element_count;
  const double length = 2.0 * p.half_length / n;
  double energy = 0.0;
  for (int e = 0; e < n; ++e) {
    double a = -p.half_length + e * length, b = a + length;
    if (state[e] != kBonded) {
      if (rotation == 0.0) {
        if (gap >= 0.0) a = b;
      } else if (rotation > 0.0) {
        a = std::fmax(a, gap / rotation);
      } else {
        b = std::fmin(b, gap / rotation);
      }
    }
    if (b > a) {
      // integral of (g - theta xi)^2 = [-(g - theta xi)^3 / (3 theta)] or g^2 (b-a) if theta = 0
      if (rotation == 0.0) {
        energy += 0.5 * p.kn * gap * gap * (b - a);
      } else {
        const double ga = gap - rotation * a, gb = gap - rotation * b;
        energy += 0.5 * p.kn * (ga * ga * ga - gb * gb * gb) / (3.0 * rotation);
      }
    }
    if (p.ks > 0.0) energy += 0.5 * tau[e] * tau[e] * length / p.ks;
  }
  return energy;
}

}  // namespace rockcal::solver
