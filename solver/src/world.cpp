#include "world.hpp"

#include <omp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "intact_joints.hpp"
#include "integrate_particles.hpp"
#include "linear_contacts.hpp"
#include "neighbor_list.hpp"

namespace rockcal::solver {

void Particles::resize(std::size_t n) {
  for (auto* v : {&x, &y, &vx, &vy, &spin, &rotation, &fx, &fy, &moment, &radius, &mass, &inertia,
                  &inv_mass, &inv_inertia, &x_at_build, &y_at_build})
    v->resize(n, 0.0);
  fixed.resize(n, 0);
}

void Particles::set_radius(std::size_t i, double r, double density) {
  radius[i] = r;
  mass[i] = density * std::numbers::pi * r * r;  // unit depth
  inertia[i] = 0.5 * mass[i] * r * r;
  inv_mass[i] = 1.0 / mass[i];
  inv_inertia[i] = 1.0 / inertia[i];
}

void Particles::add(double px, double py, double r, double density) {
  const std::size_t i = size();
  resize(i + 1);
  x[i] = px;
  y[i] = py;
  set_radius(i, r, density);
}

void World::finish_contacts() {
  // Serial: per-thread break counts and crack events merged in a fixed order. A team that runs
  // several steps in one region (run_in_team) merges them at its end, so the events are ordered
  // by step first, then by bond and element: the order of a merge after every step.
  std::size_t before = cracks.size();
  for (ThreadScratch& t : scratch_) {
    tensile_breaks += t.tensile_breaks;
    shear_breaks += t.shear_breaks;
    t.tensile_breaks = t.shear_breaks = 0;
    if (!t.cracks.empty()) {
      cracks.insert(cracks.end(), t.cracks.begin(), t.cracks.end());
      t.cracks.clear();
    }
  }
  if (cracks.size() > before)
    std::sort(cracks.begin() + before, cracks.end(), [](const CrackEvent& a, const CrackEvent& b) {
      if (a.step != b.step) return a.step < b.step;
      return a.bond_index != b.bond_index ? a.bond_index < b.bond_index : a.element < b.element;
    });
}

// Calls f on every bond set (bond_sets()), in slot order.
template <typename Sets, typename F>
void for_each_set(Sets&& sets, F&& f) {
  std::apply([&](auto&... set) { (f(set), ...); }, sets);
}

void World::linear_forces() {
  const std::size_t offset = bond_slots_;
  const std::size_t n = contacts.size();
  const double dt = timestep;
  const Particles& p = particles;
  const double inv_ratio = 1.0 / linear.stiffness_ratio;
  const double mu = linear.friction;
  const auto advance = [&](std::size_t k) {
    const std::size_t s = offset + k;
    const std::int32_t i = contacts.first[k], j = contacts.second[k];
    const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    const double ri = p.radius[i], rj = p.radius[j];
    const double dist2 = dx * dx + dy * dy;
    const double reach = ri + rj;
    if (dist2 >= reach * reach) {
      contacts.shear_force[k] = 0.0;  // separated: history ends
      set_slot(s, 0.0, 0.0, 0.0, 0.0);
      return;
    }
    const double dist = std::sqrt(dist2);
    const double inv_dist = 1.0 / dist;
    const double nx = dx * inv_dist, ny = dy * inv_dist, tx = -ny, ty = nx;
    const double overlap = reach - dist;
    const double arm = ri - 0.5 * overlap;
    const double cx = p.x[i] + arm * nx, cy = p.y[i] + arm * ny;
    const double Kn = contacts.normal_stiffness[k];  // set at the rebuild
    const double Ks = Kn * inv_ratio;
    const double v1x = p.vx[i] - p.spin[i] * (cy - p.y[i]);
    const double v1y = p.vy[i] + p.spin[i] * (cx - p.x[i]);
    const double v2x = p.vx[j] - p.spin[j] * (cy - p.y[j]);
    const double v2y = p.vy[j] + p.spin[j] * (cx - p.x[j]);
    const double dUs = ((v2x - v1x) * tx + (v2y - v1y) * ty) * dt;
    const double fn = Kn * overlap;  // compression
    double fs = contacts.shear_force[k] - Ks * dUs;
    const double limit = mu * fn;
    if (std::fabs(fs) > limit) fs = std::copysign(limit, fs);
    contacts.shear_force[k] = fs;
    const double fx = fn * nx + fs * tx, fy = fn * ny + fs * ty;  // on piece 2
    set_slot(s, fx, fy, moment_of(cx - p.x[i], cy - p.y[i], -fx, -fy),
             moment_of(cx - p.x[j], cy - p.y[j], fx, fy));
  };
  if (vector_kernel_) {
    // Four at a time (linear_contacts.hpp), the scalar law for this thread's last few; each
    // contact writes only its own history and slots, so the split changes no bit.
    const LinearContactsView view{p.x.data(),
                                  p.y.data(),
                                  p.vx.data(),
                                  p.vy.data(),
                                  p.spin.data(),
                                  p.radius.data(),
                                  contacts.first.data(),
                                  contacts.second.data(),
                                  contacts.shear_force.data(),
                                  contacts.normal_stiffness.data(),
                                  reinterpret_cast<double*>(contributions_.data()),
                                  first_entry_.data() + offset,
                                  second_entry_.data() + offset,
                                  dt,
                                  inv_ratio,
                                  mu};
    const auto [begin, end] = split_.share(n);
    for (std::size_t k = advance_linear_contacts(view, begin, end); k < end; ++k) advance(k);
    split_.barrier(team_barrier_);
    return;
  }
#pragma omp for schedule(static)
  for (std::size_t k = 0; k < n; ++k) advance(k);
}

void World::wall_forces() {
  // Serial over the short near-lists, so each wall's total is summed in a fixed order; the
  // particle side goes to wall_fx_/wall_fy_, read by the gather.
  Particles& p = particles;
  for (Wall& w : walls) {
    double total = 0.0;
    const double* coord = w.axis == 0 ? p.x.data() : p.y.data();
    double* force = w.axis == 0 ? wall_fx_.data() : wall_fy_.data();
    for (std::int32_t i : w.near) {
      const double seat = w.seat.empty() ? 0.0 : w.seat[i];
      const double overlap = p.radius[i] - w.normal_sign * (coord[i] - w.position) - seat;
      if (overlap <= 0.0) continue;
      const double f = 2.0 * w.E_star * overlap;  // Kn = A E*/L with A = 2R, L = R
      force[i] += w.normal_sign * f;
      total += f;
    }
    w.force = total;
  }
  for (RingWall& ring : rings) {
    double total = 0.0;
    for (std::int32_t i : ring.near) {
      const double dx = p.x[i] - ring.cx, dy = p.y[i] - ring.cy;
      const double dist = std::sqrt(dx * dx + dy * dy);
      const double overlap = dist + p.radius[i] - ring.radius;
      if (overlap <= 0.0 || dist <= 0.0) continue;
      const double f = 2.0 * ring.E_star * overlap;
      wall_fx_[i] -= f * dx / dist;
      wall_fy_[i] -= f * dy / dist;
      total += f;
    }
    ring.force = total;
  }
}

template <bool kIntegrate>
void World::gather_and_integrate() {
  Particles& p = particles;
  const std::size_t n = p.size();
  const double dt = timestep, alpha = control.local_damping;
  const std::int32_t* offset = incident_offset_.data();
  const Contribution* entries = contributions_.data();
  // Sum of a particle's entries in CSR order: the same order whatever the thread count.
  const auto gather = [&](std::size_t i) {
    double fx = wall_fx_[i], fy = wall_fy_[i], m = 0.0;
    for (std::int32_t e = offset[i]; e < offset[i + 1]; ++e) {
      fx += entries[e].fx;
      fy += entries[e].fy;
      m += entries[e].moment;
    }
    p.fx[i] = fx;
    p.fy[i] = fy;
    p.moment[i] = m;
  };
  const ParticleStepView view{p.x.data(),
                              p.y.data(),
                              p.vx.data(),
                              p.vy.data(),
                              p.spin.data(),
                              p.rotation.data(),
                              p.fx.data(),
                              p.fy.data(),
                              p.moment.data(),
                              p.inv_mass.data(),
                              p.inv_inertia.data(),
                              p.x_at_build.data(),
                              p.y_at_build.data(),
                              p.fixed.data(),
                              dt,
                              alpha};
  double max_sq = 0.0;
  if (kIntegrate && vector_kernel_) {
    // The gather, then the four-wide integration (integrate_particles.hpp) of this thread's
    // particles.
    const auto [begin, end] = split_.share(n, 4);
    for (std::size_t i = begin; i < end; ++i) gather(i);
    max_sq = integrate_particles(view, begin, end);
  } else {
#pragma omp for schedule(static) nowait
    for (std::size_t i = 0; i < n; ++i) {
      gather(i);
      if constexpr (kIntegrate) {
        const double d2 = integrate_particle(view, i);
        max_sq = max_sq > d2 ? max_sq : d2;
      }
    }
  }
  // Read by finish_step after the parallel region has joined.
  scratch_[omp_get_thread_num()].max_disp_sq = max_sq;
}

void World::clear_wall_loads() {
  for (const Wall& w : walls)
    for (std::int32_t i : w.near) wall_fx_[i] = wall_fy_[i] = 0.0;
  for (const RingWall& ring : rings)
    for (std::int32_t i : ring.near) wall_fx_[i] = wall_fy_[i] = 0.0;
}

double World::team_max_disp_sq(int team) const {
  double max_sq = 0.0;
  for (int t = 0; t < team; ++t) max_sq = std::max(max_sq, scratch_[std::size_t(t)].max_disp_sq);
  return max_sq;
}

void World::advance_clock() {
  time += timestep;
  for (Wall& w : walls) {
    w.position += w.velocity * timestep;
    w.moved_since_build += std::fabs(w.velocity * timestep);
  }
}

void World::take_max_disp_sq() {
  max_disp_sq_ = team_max_disp_sq(int(scratch_.size()));
  // Zeroed after reading: a team smaller than scratch_ (nested parallelism disabled) leaves no
  // stale maximum behind.
  for (ThreadScratch& t : scratch_) t.max_disp_sq = 0.0;
}

void World::finish_step(bool integrated) {
  clear_wall_loads();
  if (!integrated) return;
  take_max_disp_sq();
  advance_clock();
}

template <bool kIntegrate>
void World::step_body(long step_no) {
  // Called by every thread of the step's parallel region (or once, serially). Two
  // synchronisations: the end of the contact loops and the end of the step (the region's join,
  // or run_in_team's barrier).
  std::size_t offset = 0;
  for_each_set(bond_sets(), [&](auto& set) {
    set.advance(BondStep{particles, timestep, step_no, contributions_.data(),
                         first_entry_.data() + offset, second_entry_.data() + offset,
                         scratch_.data(), &split_, control.record_cracks, vector_kernel_});
    offset += set.size();
  });
  linear_forces();  // its implicit barrier also closes the bond sets' nowait loops
  gather_and_integrate<kIntegrate>();
}

void World::start_team(int threads) {
  if (int(scratch_.size()) != threads) scratch_.resize(threads);
  split_.resize(threads);
  vector_kernel_ = intact_joint_kernel_enabled();
}

template <bool kIntegrate>
void World::run_step_body() {
  start_team(control.threads);
  wall_forces();  // serial and cheap; depends on positions only
  // Always open the step's own region, even for one thread (the if clause then makes it a team of
  // one at almost no cost): the orphaned worksharing loops bind to the innermost region, so
  // without it a world stepped inside a caller's parallel region (a worker pool) would split its
  // loops across the caller's threads and index scratch_ past its end.
#pragma omp parallel num_threads(control.threads) if (control.threads > 1)
  {
    split_.body_starts();
    step_body<kIntegrate>(step_count);
    split_.body_ends();
  }
  split_.step_done();
  finish_contacts();
  finish_step(kIntegrate);
}

bool World::run_in_team(long n) {
  // n steps in one parallel region: each step's fork and join become one barrier, and the serial
  // bookkeeping between steps (the walls' loads and motion, the clock) goes to thread 0 inside
  // its timed body, where the team split (team_shares.hpp) gives it fewer grains and joints for
  // it. Every thread decides from the same numbers whether the step ends in a serial section
  // (a neighbour-list rebuild, the health check every 64 steps, the split's rebalance), so all
  // take the same branch. Break counts and crack events are merged at the end (finish_contacts).
  // Each thread writes the same state as in step(): the results are the same bit for bit.
  const int threads = control.threads;
  start_team(threads);
  const long first_step = step_count;
  const int rebalance_in = split_.steps_before_rebalance();
  bool failed = false;
  // The walls' largest move since the build, as thread 0 left it before the step's last barrier:
  // read by every thread for the rebuild decision, which a rebuild in the serial section resets.
  double wall_move = 0.0;
#pragma omp parallel num_threads(threads)
  {
    const int me = omp_get_thread_num(), team = omp_get_num_threads();
    for (long s = 0; s < n; ++s) {
      split_.body_starts();
      if (me == 0) {
        // The last step's wall loads (all zero after a rebuild), then this step's: read by the
        // gather, after the contact loops' barrier.
        if (s > 0) clear_wall_loads();
        wall_forces();
      }
      step_body<true>(first_step + s);
      if (me == 0) {
        advance_clock();
        ++step_count;
        wall_move = largest_wall_move();
      }
      split_.body_ends();
      team_barrier_.wait(team);
      const double max_sq = team_max_disp_sq(team);
      const bool rebuild_due = s + 1 < n && needs_rebuild(max_sq, wall_move);
      const bool health_due = ((first_step + s + 1) & 63) == 0;
      const bool rebalance_due =
          (s + 1 - rebalance_in) % TeamSplit::kWindow == 0 && s + 1 >= rebalance_in;
      if (rebuild_due || health_due || rebalance_due) {
#pragma omp single
        {
          max_disp_sq_ = max_sq;
          if (health_due && !healthy()) failed = true;
          if (!failed && rebuild_due) failed = !prepare();
          if (rebalance_due) split_.rebalance();
        }
        if (failed) break;
      }
    }
  }
  clear_wall_loads();
  take_max_disp_sq();
  split_.count_steps(step_count - first_step);
  finish_contacts();
  return !failed;
}

double World::largest_wall_move() const {
  double wall_move = 0.0;
  for (const Wall& w : walls) wall_move = std::max(wall_move, w.moved_since_build);
  return wall_move;
}

bool World::needs_rebuild(double max_disp_sq, double wall_move) const {
  if (!built_) return true;
  // A pair missing from the list was at least `skin` apart at the build; two particles each
  // moving d close that by 2d, a wall moving m and a particle moving d by m + d. Rebuild before
  // either can reach the skin.
  return std::sqrt(max_disp_sq) + wall_move > 0.5 * skin;
}

void World::rebuild() {
  Particles& p = particles;
  const std::size_t n = p.size();
  max_radius_ = 0.0;
  double min_radius = 1e300;
  for (std::size_t i = 0; i < n; ++i) {
    max_radius_ = std::max(max_radius_, p.radius[i]);
    min_radius = std::min(min_radius, p.radius[i]);
  }
  if (skin <= 0.0) skin = 0.4 * min_radius;
  std::vector<std::int32_t> first, second;
  find_neighbor_pairs(p.x, p.y, p.radius, skin, max_radius_, first, second);
  // A set may take listed pairs (a joint the grains slid across) and let go of others.
  for_each_set(bond_sets(), [&](auto& set) { set.claim(p, first, second); });
  // Pairs a bond still holds are not linear contacts.
  std::vector<std::uint64_t> bonded_pairs;
  for_each_set(bond_sets(), [&](const auto& set) {
    for (std::size_t k = 0; k < set.size(); ++k)
      if (set.holds(k))
        bonded_pairs.push_back((std::uint64_t(set.first[k]) << 32) | std::uint32_t(set.second[k]));
  });
  std::sort(bonded_pairs.begin(), bonded_pairs.end());
  // Keep the pairs that are not bonded, carrying shear history over by pair key (both lists are
  // sorted by (first, second)).
  LinearContacts next;
  next.first.reserve(first.size());
  std::size_t old = 0;
  for (std::size_t k = 0; k < first.size(); ++k) {
    const std::uint64_t key = (std::uint64_t(first[k]) << 32) | std::uint32_t(second[k]);
    if (std::binary_search(bonded_pairs.begin(), bonded_pairs.end(), key)) continue;
    double history = 0.0;
    while (old < contacts.size()) {
      const std::uint64_t ok =
          (std::uint64_t(contacts.first[old]) << 32) | std::uint32_t(contacts.second[old]);
      if (ok < key) {
        ++old;
        continue;
      }
      if (ok == key) history = contacts.shear_force[old];
      break;
    }
    next.first.push_back(first[k]);
    next.second.push_back(second[k]);
    next.shear_force.push_back(history);
    // Deformability method: Kn = A E*/L, A = 2 min(R1,R2), L = R1 + R2 (Ks = Kn/k*).
    const double ri = p.radius[first[k]], rj = p.radius[second[k]];
    next.normal_stiffness.push_back(2.0 * std::min(ri, rj) * linear.E_star / (ri + rj));
  }
  contacts = std::move(next);
  spdlog::debug("neighbour list rebuilt at step {}: {} bonds held, {} linear pairs", step_count,
                bonded_pairs.size(), contacts.size());

  // CSR of incident slots per particle, in slot order (the fixed summation order).
  std::vector<std::int32_t> slot_first, slot_second;
  for_each_set(bond_sets(), [&](auto& set) {
    slot_first.insert(slot_first.end(), set.first.begin(), set.first.end());
    slot_second.insert(slot_second.end(), set.second.begin(), set.second.end());
    set.rebuilt();
  });
  bond_slots_ = slot_first.size();
  slot_first.insert(slot_first.end(), contacts.first.begin(), contacts.first.end());
  slot_second.insert(slot_second.end(), contacts.second.begin(), contacts.second.end());
  const std::size_t slots = slot_first.size();
  incident_offset_.assign(n + 1, 0);
  wall_fx_.assign(n, 0.0);
  wall_fy_.assign(n, 0.0);
  auto pair_of = [&](std::size_t s, std::int32_t& a, std::int32_t& b) {
    a = slot_first[s];
    b = slot_second[s];
  };
  for (std::size_t s = 0; s < slots; ++s) {
    std::int32_t a, b;
    pair_of(s, a, b);
    ++incident_offset_[a + 1];
    ++incident_offset_[b + 1];
  }
  for (std::size_t i = 0; i < n; ++i) incident_offset_[i + 1] += incident_offset_[i];
  contributions_.assign(std::size_t(incident_offset_[n]), Contribution{0.0, 0.0, 0.0});
  first_entry_.resize(slots);
  second_entry_.resize(slots);
  std::vector<std::int32_t> fill(incident_offset_.begin(), incident_offset_.end() - 1);
  for (std::size_t s = 0; s < slots; ++s) {
    std::int32_t a, b;
    pair_of(s, a, b);
    first_entry_[s] = fill[a]++;
    second_entry_[s] = fill[b]++;
  }

  for (Wall& w : walls) {
    w.near.clear();
    const std::vector<double>& coord = w.axis == 0 ? p.x : p.y;
    // A grain seated at a gap (negative seat) is in reach from that gap on.
    for (std::size_t i = 0; i < n; ++i) {
      const double gap = w.seat.empty() ? 0.0 : -std::min(0.0, w.seat[i]);
      if (w.normal_sign * (coord[i] - w.position) < p.radius[i] + gap + skin)
        w.near.push_back(std::int32_t(i));
    }
    w.moved_since_build = 0.0;
  }
  for (RingWall& ring : rings) {
    ring.near.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (std::hypot(p.x[i] - ring.cx, p.y[i] - ring.cy) + p.radius[i] + skin > ring.radius)
        ring.near.push_back(std::int32_t(i));
  }
  p.x_at_build = p.x;
  p.y_at_build = p.y;
  max_disp_sq_ = 0.0;
  built_ = true;
  timestep = compute_stable_timestep();
}

double World::compute_stable_timestep() {
  // Stiffness constraint (note 9.3): per body k_tran = sum (Kn + Ks), k_rot = sum (K_theta +
  // Ks r^2); dt = safety * min_b min(sqrt(m/k_tran), sqrt(I/k_rot)). Every pair in the neighbour
  // list counts as if touching, so the step stays stable until the next rebuild.
  Particles& p = particles;
  const std::size_t n = p.size();
  std::vector<double> k_tran(n, 0.0), k_rot(n, 0.0);
  for_each_set(bond_sets(), [&](const auto& set) { set.add_stiffness(p, k_tran, k_rot); });
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const std::int32_t i = contacts.first[k], j = contacts.second[k];
    const double Kn =
        2.0 * std::min(p.radius[i], p.radius[j]) * linear.E_star / (p.radius[i] + p.radius[j]);
    const double Ks = Kn / linear.stiffness_ratio;
    k_tran[i] += Kn + Ks;
    k_tran[j] += Kn + Ks;
    k_rot[i] += Ks * p.radius[i] * p.radius[i];
    k_rot[j] += Ks * p.radius[j] * p.radius[j];
  }
  for (const Wall& w : walls)
    for (std::int32_t i : w.near) k_tran[i] += 2.0 * w.E_star;
  for (const RingWall& ring : rings)
    for (std::int32_t i : ring.near) k_tran[i] += 2.0 * ring.E_star;
  double dt = 1e300;
  for (std::size_t i = 0; i < n; ++i) {
    if (k_tran[i] > 0.0) dt = std::min(dt, std::sqrt(p.mass[i] / k_tran[i]));
    if (k_rot[i] > 0.0) dt = std::min(dt, std::sqrt(p.inertia[i] / k_rot[i]));
  }
  if (dt == 1e300) dt = 1e-6;  // nothing touches anything
  dt *= control.timestep_safety;
  if (fixed_timestep > 0.0) dt = fixed_timestep;
  const double scale = control.density_scaling;
  if (scale > 1.0 && fixed_timestep <= 0.0) {
    // Raise the inertial mass of each body whose own limit is below the scaled step.
    dt *= scale;
    const double f2 = (dt / control.timestep_safety) * (dt / control.timestep_safety);
    for (std::size_t i = 0; i < n; ++i) {
      p.inv_mass[i] = 1.0 / std::max(p.mass[i], k_tran[i] * f2);
      p.inv_inertia[i] = 1.0 / std::max(p.inertia[i], k_rot[i] * f2);
    }
  }
  return dt;
}

bool World::prepare() {
  if (needs_rebuild(max_disp_sq_, largest_wall_move())) {
    // Something moved far: make sure it is not a blow-up before building on it.
    if (built_ && !healthy()) return false;
    rebuild();
  }
  return true;
}

void World::compute_loads() {
  if (prepare()) run_step_body<false>();
}

void World::step() {
  if (!prepare()) return;
  run_step_body<true>();
  ++step_count;
}

bool World::healthy() {
  const Particles& p = particles;
  const double limit2 = speed_limit * speed_limit;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i];
    if (!std::isfinite(v2) || !std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) ||
        !std::isfinite(p.spin[i])) {
      failure_status = RunStatus::kUnstable;
      failure_message = "numerical instability: non-finite state of particle " + std::to_string(i) +
                        " at step " + std::to_string(step_count) +
                        "; lower RunControl::timestep_safety or density_scaling";
      return false;
    }
    if (v2 > limit2) {
      failure_status = RunStatus::kUnstable;
      failure_message = "numerical instability: particle " + std::to_string(i) + " speed " +
                        std::to_string(std::sqrt(v2)) + " m/s exceeds " +
                        std::to_string(speed_limit) + " m/s at step " + std::to_string(step_count) +
                        " (energy blow-up); lower the timestep safety factor or the loading rate";
      return false;
    }
    if (p.x[i] < bound_xmin || p.x[i] > bound_xmax || p.y[i] < bound_ymin || p.y[i] > bound_ymax) {
      failure_status = RunStatus::kParticleEscape;
      failure_message = "particle " + std::to_string(i) + " escaped the domain at step " +
                        std::to_string(step_count) + "; check the loading and stiffness inputs";
      return false;
    }
  }
  return true;
}

bool World::run(long n) {
  if (n <= 0) return true;
  // Several threads (not inside a caller's parallel region, which would make them a team of
  // one): the whole run in one region.
  if (control.threads > 1 && !omp_in_parallel() && failure_status == RunStatus::kCompleted) {
    if (!prepare()) return false;
    return run_in_team(n);
  }
  for (long s = 0; s < n; ++s) {
    step();
    if (failure_status != RunStatus::kCompleted) return false;
    if ((step_count & 63) == 0 && !healthy()) return false;
  }
  return true;
}

double World::mechanical_ratio() const {
  const Particles& p = particles;
  double unbalanced = 0.0, applied = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) unbalanced += std::hypot(p.fx[i], p.fy[i]);
  for (std::size_t s = 0; s < second_entry_.size(); ++s)
    applied += std::hypot(slot_fx(s), slot_fy(s));
  for (const Wall& w : walls) applied += w.force;
  for (const RingWall& ring : rings) applied += ring.force;
  return applied > 0.0 ? unbalanced / applied : 0.0;
}

double World::mean_contacts_per_particle() const {
  const Particles& p = particles;
  long touching = 0;
  for_each_set(bond_sets(), [&](const auto& set) {
    for (std::size_t k = 0; k < set.size(); ++k) touching += set.holds(k);
  });
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const std::int32_t i = contacts.first[k], j = contacts.second[k];
    const double r = p.radius[i] + p.radius[j];
    const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    touching += dx * dx + dy * dy < r * r;
  }
  return p.size() ? 2.0 * double(touching) / double(p.size()) : 0.0;
}

double World::bond_normal_force(std::size_t k) const { return joints.normal_force(k); }

double World::bond_moment(std::size_t k) const { return joints.moment(k); }

}  // namespace rockcal::solver
