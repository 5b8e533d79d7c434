// Specimen genesis (formulation note 6.2, the classical BPM procedure of Potyondy & Cundall 2004):
// radii for the target porosity -> random cloud at reduced size inside frictionless walls ->
// radius expansion -> radius adjustment to a small isotropic seating stress -> floater removal ->
// stress-free flat joints at pairs within the installation gap.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "neighbor_list.hpp"
#include "rng.hpp"
#include "rockcal/solver/specimen.hpp"
#include "world.hpp"

namespace rockcal::solver {
namespace {

double mean_wall_pressure(const World& w, double width, double height) {
  // walls: 0 left, 1 right, 2 bottom, 3 top
  const double sxx = 0.5 * (w.walls[0].force + w.walls[1].force) / height;
  const double syy = 0.5 * (w.walls[2].force + w.walls[3].force) / width;
  return 0.5 * (sxx + syy);
}

void scale_radii(World& w, const std::vector<double>& base, double scale, double density) {
  for (std::size_t i = 0; i < base.size(); ++i) w.particles.set_radius(i, base[i] * scale, density);
  w.rebuild();
}

// Runs until the mechanical ratio falls below `ratio` (checked every 100 steps) or `limit` steps.
void equilibrate(World& w, double ratio, long limit) {
  for (long s = 0; s < limit; s += 100) {
    if (!w.run(100)) throw std::runtime_error("specimen genesis failed: " + w.failure_message);
    if (w.mechanical_ratio() < ratio) return;
  }
}

}  // namespace

Specimen generate_specimen(const SpecimenOptions& o, const FlatJointOptions& contacts,
                           const RunControl& control) {
  for (const std::string& e : {o.validate(), contacts.validate(), control.validate()})
    if (!e.empty()) throw std::invalid_argument(e);
  const auto start = std::chrono::steady_clock::now();
  Random rng(o.seed);
  const double median_radius = 0.5 * o.width / o.width_over_d;
  const double rmin = 2.0 * median_radius / (1.0 + o.radius_ratio);
  const double rmax = o.radius_ratio * rmin;
  const double solid_area = (1.0 - o.porosity) * o.width * o.height;

  std::vector<double> radii;
  double area = 0.0;
  while (area < solid_area) {
    const double r = rng.uniform(rmin, rmax);
    radii.push_back(r);
    area += std::numbers::pi * r * r;
  }
  // Exact target porosity: scale all radii slightly (by less than one particle's share).
  const double fit = std::sqrt(solid_area / area);
  for (double& r : radii) r *= fit;
  if (radii.size() > 2'000'000) throw std::invalid_argument("specimen would exceed 2e6 particles");

  World w;
  w.control = control;
  w.control.record_cracks = false;
  w.control.progress = false;
  w.control.density_scaling = 1.0;
  w.linear = {contacts.E_star, contacts.stiffness_ratio, 0.0};  // frictionless packing
  const double wall_E = contacts.wall_E_star > 0 ? contacts.wall_E_star : contacts.E_star;
  const double initial_scale = 0.5;
  for (double r : radii) {
    const double rs = r * initial_scale;
    w.particles.add(rng.uniform(rs, o.width - rs), rng.uniform(rs, o.height - rs), rs, o.density);
  }
  w.walls = {make_wall(0, 0.0, 1.0, 0.0, wall_E), make_wall(0, o.width, -1.0, 0.0, wall_E),
             make_wall(1, 0.0, 1.0, 0.0, wall_E), make_wall(1, o.height, -1.0, 0.0, wall_E)};
  const double span = std::max(o.width, o.height);
  w.bound_xmin = -span;
  w.bound_xmax = o.width + span;
  w.bound_ymin = -span;
  w.bound_ymax = o.height + span;
  w.speed_limit = 1e4;
  w.skin = 0.4 * rmin;

  // Radius expansion in stages, zeroing velocities after each ("calm" cycling).
  const int stages = 30;
  for (int s = 1; s <= stages; ++s) {
    scale_radii(w, radii, initial_scale + (1.0 - initial_scale) * s / stages, o.density);
    if (!w.run(60)) throw std::runtime_error("specimen genesis failed: " + w.failure_message);
    std::fill(w.particles.vx.begin(), w.particles.vx.end(), 0.0);
    std::fill(w.particles.vy.begin(), w.particles.vy.end(), 0.0);
    std::fill(w.particles.spin.begin(), w.particles.spin.end(), 0.0);
  }
  equilibrate(w, 1e-2, 20000);

  // Uniform radius adjustment to the seating stress (cf. fistPkg grain scaling, note 6.1).
  double scale = 1.0;
  double pressure = mean_wall_pressure(w, o.width, o.height);
  for (int iteration = 0; iteration < 200; ++iteration) {
    pressure = mean_wall_pressure(w, o.width, o.height);
    spdlog::debug("genesis servo {}: pressure {:.4g} Pa ratio {:.3g} scale {:.5f}", iteration,
                  pressure, w.mechanical_ratio(), scale);
    const double error = (o.seating_stress - pressure) / o.seating_stress;
    if (std::fabs(error) < 0.25 && w.mechanical_ratio() < 2e-2) break;
    // P ~ E* dr/r near jamming; far from jamming (P ~ 0) grow by a fixed small step.
    double change = 0.5 * (o.seating_stress - pressure) / contacts.E_star;
    if (pressure < 0.05 * o.seating_stress) change = 5e-4;
    scale *= 1.0 + std::clamp(change, -2e-3, 2e-3);
    scale_radii(w, radii, scale, o.density);
    equilibrate(w, 2e-2, 2000);
  }
  // No further relaxation: a frictionless packing near jamming creeps towards zero pressure and
  // loses contacts; bonds are installed on the seated configuration.

  // Floater removal: particles with fewer than min_contacts grain contacts within the
  // installation gap are deleted, repeatedly, so every remaining grain is held by >= 3 bonds.
  const double installation_gap = o.installation_gap_ratio * rmin * scale;
  Specimen out;
  out.options = o;
  std::vector<double> x = w.particles.x, y = w.particles.y, r = w.particles.radius;
  std::vector<std::int32_t> first, second;
  std::size_t removed = 0;
  while (true) {
    double max_r = *std::max_element(r.begin(), r.end());
    find_neighbor_pairs(x, y, r, installation_gap, max_r, first, second);
    std::vector<int> count(x.size(), 0);
    for (std::size_t k = 0; k < first.size(); ++k) ++count[first[k]], ++count[second[k]];
    // A vessel wall counts as one contact: a boundary grain held by two grains and a wall is
    // not a floater (without this the removal cascades inwards from the walls), but a corner
    // grain held by one grain is.
    for (std::size_t i = 0; i < x.size(); ++i)
      count[i] += std::min(
          1, (x[i] - r[i] < installation_gap) + (o.width - x[i] - r[i] < installation_gap) +
                 (y[i] - r[i] < installation_gap) + (o.height - y[i] - r[i] < installation_gap));
    std::vector<double> nx, ny, nr;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (count[i] >= o.min_contacts) nx.push_back(x[i]), ny.push_back(y[i]), nr.push_back(r[i]);
    if (nx.size() == x.size()) break;
    spdlog::debug("floater pass: {} of {} particles removed", x.size() - nx.size(), x.size());
    removed += x.size() - nx.size();
    x.swap(nx), y.swap(ny), r.swap(nr);
    if (x.size() < 2)
      throw std::runtime_error("specimen genesis failed: every particle was a floater");
  }
  // Renumber particles in row-major cell order (cells of one largest diameter) so that contacting
  // particles are close in memory; bonds then come out sorted by (first, second).
  {
    const double cell = 2.0 * *std::max_element(r.begin(), r.end());
    const std::int64_t columns = std::int64_t(o.width / cell) + 2;
    std::vector<std::int64_t> key(x.size());
    for (std::size_t i = 0; i < x.size(); ++i)
      key[i] =
          std::int64_t(std::floor(y[i] / cell)) * columns + std::int64_t(std::floor(x[i] / cell));
    std::vector<std::size_t> order(x.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
    std::vector<double> sx(x.size()), sy(x.size()), sr(x.size());
    for (std::size_t i = 0; i < order.size(); ++i)
      sx[i] = x[order[i]], sy[i] = y[order[i]], sr[i] = r[order[i]];
    x.swap(sx), y.swap(sy), r.swap(sr);
    find_neighbor_pairs(x, y, r, installation_gap, *std::max_element(r.begin(), r.end()), first,
                        second);
  }
  out.particles.x = x;
  out.particles.y = y;
  out.particles.radius = r;
  out.bonds.first_index = first;
  out.bonds.second_index = second;

  double solid = 0.0;
  for (double ri : r) solid += std::numbers::pi * ri * ri;
  GenesisReport& rep = out.report;
  rep.particle_count = x.size();
  rep.floaters_removed = removed;
  rep.bond_count = first.size();
  rep.porosity = 1.0 - solid / (o.width * o.height);
  rep.coordination_number = 2.0 * double(first.size()) / double(x.size());
  rep.rmin = rmin * scale * fit;
  rep.rmax = rmax * scale * fit;
  rep.packing_stress = pressure;
  rep.steps = w.step_count;
  rep.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  spdlog::info(
      "genesis: {} particles ({} floaters removed), {} flat joints, porosity {:.4f}, "
      "coordination {:.2f}, seating stress {:.3f} MPa, {} steps, {:.2f} s",
      rep.particle_count, removed, rep.bond_count, rep.porosity, rep.coordination_number,
      pressure / 1e6, rep.steps, rep.wall_seconds);
  return out;
}

}  // namespace rockcal::solver
