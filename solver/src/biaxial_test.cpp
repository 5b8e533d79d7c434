// The biaxial (confined) test, the 2D triaxial: a rectangular specimen between frictionless rigid
// platens and two frictionless side walls. The side walls are servo-controlled to hold the
// confining stress sigma_3 (PFC's wall servo: each adjusts its velocity to close the stress error
// over the next interval, from the stiffness of the grains touching it), first with the platens
// (isotropic stage) and then while the platens load the specimen axially at V; the strength is
// the peak axial stress sigma_1.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>

#include "lab_protocol.hpp"

namespace rockcal::solver::detail {
namespace {

// Servo gains: the proportional share of the stress error each update closes (PFC's alpha 0.5:
// faster overshoots) and the integral gain (servo()). Measured at w/d 20, sigma_3 5 MPa: largest
// deviation before the peak 0.6 % (0.8 % with 0.8 and 1.0; 2.7 % with 0.5 and 0.1).
constexpr double kRelaxation = 0.5, kIntegralGain = 0.6;
// The isotropic stage ends when every wall holds sigma_3 within this, steadily (3 checks).
constexpr double kStageTolerance = 0.005;
constexpr long kStageCheck = 16, kStageStepLimit = 200000;
// sigma_3 is judged on the stress averaged over this many steps (under one curve-sample interval
// at the default rate): single steps swing a few % at crack bursts, as a lab cell's pressure does
// before its transducer's filter.
constexpr long kAveragedSteps = 128;

class BiaxialTest final : public LabProtocol {
 public:
  double boundary_velocity(const LoadingOptions& loading) const override {
    return loading.platen_velocity;
  }
  void setup(World& w, const Specimen& sp, const FlatJointOptions& c, const LoadingOptions& load,
             double velocity) override {
    const Particles& p = w.particles;
    const double wall_E = platen_modulus(c);
    sigma3_ = load.confining_stress;
    velocity_ = velocity;
    width0_ = sp.options.width;
    // Platens (walls 0, 1) and side walls (2, 3) where the vessel's walls were, each seated on
    // the grains it overlaps, so that each starts without force (as the UCS platens).
    w.walls = {
        make_wall(1, 0.0, 1.0, 0.0, wall_E), make_wall(1, sp.options.height, -1.0, 0.0, wall_E),
        make_wall(0, 0.0, 1.0, 0.0, wall_E), make_wall(0, sp.options.width, -1.0, 0.0, wall_E)};
    for (Wall& wall : w.walls) seat_on_grains(wall, p);
    gauge_.setup(p);
  }

  bool prepare(World& w, const LoadingOptions&) override {
    // Isotropic stage: all four walls to sigma_3 (nothing to do unconfined).
    if (sigma3_ > 0.0) {
      int steady = 0;
      for (long s = 0; s < kStageStepLimit && steady < 3; s += kStageCheck) {
        if (!w.run(kStageCheck)) return false;
        for (int k = 0; k < 4; ++k) servo(w, k, kStageCheck * w.timestep);
        bool held = true;
        for (int k = 0; k < 4; ++k)
          held = held && std::fabs(wall_stress(w, k) - sigma3_) <= kStageTolerance * sigma3_;
        steady = held ? steady + 1 : 0;
      }
      stage_steps_ = w.step_count;
      stage_held_ = steady >= 3;
    }
    w.walls[0].velocity = velocity_;
    w.walls[1].velocity = -velocity_;
    length0_ = w.walls[1].position - w.walls[0].position;
    return true;
  }

  // A servo update every 4 steps: every 16 lets sigma_3 stray 3-7 % at crack bursts (w/d 20,
  // sigma_3 5 MPa), every 4 keeps it within 1 %.
  long longest_chunk() const override { return 4; }
  void control(World& w, double elapsed) override {
    servo(w, 2, elapsed);
    servo(w, 3, elapsed);
    // The averaged sigma_3 and its largest deviation before the peak.
    const double s3 = 0.5 * (wall_stress(w, 2) + wall_stress(w, 3));
    recent_.push_back({s3, w.step_count});
    while (recent_.back().step - recent_.front().step > kAveragedSteps) recent_.pop_front();
    double mean = 0.0;
    for (const Sample& r : recent_) mean += r.sigma3;
    mean /= double(recent_.size());
    const double axial = axial_stress(w);
    if (axial > peak_axial_) {
      peak_axial_ = axial;
      deviation_at_peak_ = max_deviation_;
      sigma3_at_peak_ = mean;
    }
    if (sigma3_ > 0.0 && w.step_count - first_step_ >= kAveragedSteps) {
      max_deviation_ = std::max(max_deviation_, std::fabs(mean - sigma3_) / sigma3_);
    }
    if (first_step_ < 0) first_step_ = w.step_count;
  }

  Measurement measure(const World& w) const override {
    const double h = w.walls[1].position - w.walls[0].position;
    return {(length0_ - h) / length0_, axial_stress(w), gauge_.strain(w.particles)};
  }

  void finish(const World&, const LoadingOptions&, LabResult& res) const override {
    res.extra_results.push_back({"sigma3_MPa", sigma3_at_peak_ / 1e6});
    res.extra_results.push_back({"sigma3_target_MPa", sigma3_ / 1e6});
    res.extra_results.push_back({"sigma3_max_deviation", deviation_at_peak_});
    res.extra_results.push_back({"isotropic_stage_steps", double(stage_steps_)});
    if (sigma3_ > 0.0 && deviation_at_peak_ > 0.01) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "sigma_3 strayed %.2f %% from %.4g MPa before the peak (the servo holds it "
                    "within 1 %% at quasi-static rates): lower the loading rate",
                    100 * deviation_at_peak_, sigma3_ / 1e6);
      res.message = text;
    }
    if (!stage_held_) {
      // The loading went on (the side walls' servo keeps working, and the deviation at the peak
      // above says whether sigma_3 was held where it counts), but the start was not isotropic.
      char text[200];
      std::snprintf(text, sizeof text,
                    "%sthe isotropic stage did not hold every wall within %.0f %% of %.4g MPa in "
                    "%ld steps; axial loading started from an unequal confinement",
                    res.message.empty() ? "" : "; ", 100 * kStageTolerance, sigma3_ / 1e6,
                    kStageStepLimit);
      res.message += text;
    }
    res.extra_results.push_back({"isotropic_stage_held", stage_held_ ? 1.0 : 0.0});
  }

 private:
  // Axial stress over the initial width (as the UCS test), compression positive.
  double axial_stress(const World& w) const {
    return 0.5 * (w.walls[0].force + w.walls[1].force) / width0_;
  }
  // Normal stress on wall k: its force over the length of the face it presses (the distance
  // between the walls across it).
  double wall_stress(const World& w, int k) const {
    const bool side = w.walls[k].axis == 0;
    const double face = side ? w.walls[1].position - w.walls[0].position
                             : w.walls[3].position - w.walls[2].position;
    return w.walls[k].force / face;
  }
  // Sets wall k's velocity from its stress error: u = (sigma_3 - sigma) L / (k_n interval) would
  // close the whole error over the next interval if the specimen were as stiff as the grain-wall
  // contacts (k_n = 2 E* per grain touching it). It is softer, and it dilates while loaded, so a
  // proportional servo (PFC's v = alpha u) lags by a steady error (measured: 2.5 % in the elastic
  // stage, 20 % past crack initiation at sigma_3 = 5 MPa); the integral term removes it.
  void servo(World& w, int k, double interval) {
    Wall& wall = w.walls[k];
    const Particles& p = w.particles;
    const std::vector<double>& coord = wall.axis == 0 ? p.x : p.y;
    int touching = 0;
    for (std::int32_t i : wall.near)
      touching += p.radius[i] - wall.normal_sign * (coord[i] - wall.position) - wall.seat[i] > 0.0;
    const double stiffness = 2.0 * wall.E_star * std::max(touching, 1);
    const double face = wall.axis == 0 ? w.walls[1].position - w.walls[0].position
                                       : w.walls[3].position - w.walls[2].position;
    const double u = (sigma3_ - wall_stress(w, k)) * face / (stiffness * std::max(interval, 1e-30));
    // Never faster than the platens' loading by much, so a lost contact cannot fling a wall.
    const double cap = std::max(10.0 * velocity_, 1e-3);
    integral_[k] = std::clamp(integral_[k] + kIntegralGain * u, -cap, cap);
    wall.velocity = wall.normal_sign * std::clamp(kRelaxation * u + integral_[k], -cap, cap);
  }

  double sigma3_ = 0.0, velocity_ = 0.0, width0_ = 0.0, length0_ = 0.0;
  double peak_axial_ = 0.0, max_deviation_ = 0.0, deviation_at_peak_ = 0.0, sigma3_at_peak_ = 0.0;
  long stage_steps_ = 0, first_step_ = -1;
  bool stage_held_ = true;  // the isotropic stage reached sigma_3 (or there was none)
  double integral_[4] = {0, 0, 0, 0};
  struct Sample {
    double sigma3;
    long step;
  };
  std::deque<Sample> recent_;  // the last kAveragedSteps steps' side stresses
  LateralGauge gauge_;
};

}  // namespace

std::unique_ptr<LabProtocol> make_biaxial_protocol() { return std::make_unique<BiaxialTest>(); }

}  // namespace rockcal::solver::detail
