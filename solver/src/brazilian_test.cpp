// The Brazilian test (ISRM 1978; formulation note 7): a disc of diameter D, packed in a circular
// vessel, compressed between two flat frictionless rigid platens along a diameter. An elastic
// disc under a diametral line load F (per unit thickness) carries a uniform tension
// sigma_xx = 2F / (pi D) across the loaded diameter; BTS is that stress at the peak force. The
// valid failure is a split along the loaded diameter, which the test checks from where the
// broken elements lie.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "lab_protocol.hpp"

namespace rockcal::solver::detail {
namespace {

// A split counts as central when at least this share of the broken elements between the loading
// zones lie in the middle third of the disc (|x - x_c| < D/6); a disc that fails by a chord or by
// shear wedges puts less than half there.
constexpr double kCentralShare = 0.5;
// Broken elements closer than (0.5 - kLoadingZone) D to a platen are the loading zones'.
constexpr double kLoadingZone = 0.35;
// The disc has split open when its horizontal diameter has grown by this share of the platens'
// approach: an elastic disc stays near 0.15-0.2 (coal, nu 0.29), and the split opens it past 0.5
// within a few thousand steps.
constexpr double kSplitOpening = 0.5;

// Seats a platen on the rim grains within half_arc of the loaded diameter on its side of the disc
// (centre cx, cy; the vessel's radius): each touches it at zero force (a negative seat, its gap),
// so the load enters over the arc from the first step. A rim grain lines the vessel's circle to
// within half its radius (genesis packs the disc against the ring). The outermost grain has gap
// zero whatever the arc.
void seat_on_arc(Wall& wall, const Particles& p, double cx, double cy, double radius,
                 double half_arc) {
  const double half_width = radius * std::sin(half_arc);
  wall.seat.assign(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = p.x[i] - cx, dy = p.y[i] - cy;
    const bool this_side = wall.normal_sign * dy < 0.0;  // the bottom platen seats the lower rim
    const bool rim = std::hypot(dx, dy) + 1.5 * p.radius[i] >= radius;
    if (!this_side || !rim || std::fabs(dx) > half_width) continue;
    wall.seat[i] = std::min(0.0, p.radius[i] - wall.normal_sign * (p.y[i] - wall.position));
  }
}

class BrazilianTest final : public LabProtocol {
 public:
  double loaded_length(const SpecimenOptions& specimen) const override { return specimen.width; }
  // The disc touches each platen at one or two grains: a loose rim grain slipping under a platen
  // drops the force by more than the stop's 20 % before any bond breaks (measured: seed 5 at
  // w/d 20 stopped at 1.35 MPa, its BTS is 3.88).
  bool stop_waits_for_a_crack() const override { return true; }
  // Split open: the peak so far is the BTS. The halves of a weak disc seated on the loading arc
  // can carry more load as they crush (coal, w/d 45, seed 2: the split at 0.64 MPa, then a rise
  // to 1.41 MPa over 2000 more broken elements, which the 20 % drop never stopped).
  bool failed(const Measurement& m) const override {
    return m.strain > 0.0 && m.lateral >= kSplitOpening * m.strain;
  }
  double boundary_velocity(const LoadingOptions& loading) const override {
    return loading.brazilian_velocity;
  }
  void setup(World& w, const Specimen& sp, const FlatJointOptions& c, const LoadingOptions& loading,
             double velocity) override {
    const Particles& p = w.particles;
    const double wall_E = platen_modulus(c);
    diameter_ = sp.options.width;
    centre_x_ = centre_y_ = 0.5 * sp.options.width;
    // Each platen is put at the outermost grain and seated on the rim grains of its loading arc.
    double bottom = 1e300, top = -1e300;
    for (std::size_t i = 0; i < p.size(); ++i) {
      bottom = std::min(bottom, p.y[i] - p.radius[i]);
      top = std::max(top, p.y[i] + p.radius[i]);
    }
    gap0_ = top - bottom;
    w.walls = {make_wall(1, bottom, 1.0, velocity, wall_E),
               make_wall(1, top, -1.0, -velocity, wall_E)};
    for (Wall& wall : w.walls)
      seat_on_arc(wall, p, centre_x_, centre_y_, 0.5 * diameter_, 0.5 * loading.brazilian_arc);
    gauge_.setup(p);
  }
  Measurement measure(const World& w) const override {
    const double gap = w.walls[1].position - w.walls[0].position;
    const double force = 0.5 * (w.walls[0].force + w.walls[1].force);
    return {(gap0_ - gap) / gap0_, 2.0 * force / (std::numbers::pi * diameter_),
            gauge_.strain(w.particles)};
  }
  void finish(const World& w, const LoadingOptions&, LabResult& res) const override {
    const FlatJointSet& j = w.joints;
    const Particles& p = w.particles;
    const int ne = j.element_count;
    long broken = 0, central = 0;
    for (std::size_t k = 0; k < j.size(); ++k)
      for (int e = 0; e < ne; ++e) {
        const auto state = j.state[k * ne + e];
        if (state != kBrokenTension && state != kBrokenShear) continue;
        const double x = 0.5 * (p.x[j.first[k]] + p.x[j.second[k]]);
        const double y = 0.5 * (p.y[j.first[k]] + p.y[j.second[k]]);
        // Crushing under the platens is not the split: only the disc between them counts.
        if (std::fabs(y - centre_y_) > kLoadingZone * diameter_) continue;
        ++broken;
        central += std::fabs(x - centre_x_) < diameter_ / 6.0;
      }
    const double share = broken > 0 ? double(central) / double(broken) : 0.0;
    res.extra_results.push_back({"central_crack_share", share});
    res.extra_results.push_back({"central_split", share >= kCentralShare ? 1.0 : 0.0});
    if (share < kCentralShare) {
      char text[256];
      std::snprintf(text, sizeof text,
                    "the disc did not split along the loaded diameter: %.0f %% of the %ld broken "
                    "elements between the platens' zones lie in its middle third (a central "
                    "split puts >= %.0f %% there); "
                    "the BTS is measured but is not a valid Brazilian value",
                    100 * share, broken, 100 * kCentralShare);
      res.message = text;
    }
  }

 private:
  double diameter_ = 0.0, centre_x_ = 0.0, centre_y_ = 0.0, gap0_ = 0.0;
  LateralGauge gauge_;
};

}  // namespace

std::unique_ptr<LabProtocol> make_brazilian_protocol() { return std::make_unique<BrazilianTest>(); }

}  // namespace rockcal::solver::detail
