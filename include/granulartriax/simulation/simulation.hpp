// SPDX-License-Identifier: MIT
// simulation<Policies>: owns the state and the policies and runs the DEM step (also the
// umbrella of the simulation module).
#pragma once

#include <granulartriax/contact/concepts.hpp>
#include <granulartriax/core/assert.hpp>
#include <granulartriax/core/binary_stream.hpp>
#include <granulartriax/contact/pair_forces.hpp>
#include <granulartriax/core/engineering.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/lanes.hpp>
#include <granulartriax/core/threads.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/geometry/walls.hpp>
#include <granulartriax/integrate/concepts.hpp>
#include <granulartriax/integrate/time_step.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/neighbour/verlet_list.hpp>
#include <granulartriax/simulation/contact_forces.hpp>
#include <granulartriax/simulation/diagnostics.hpp>
#include <granulartriax/simulation/policies.hpp>
#include <granulartriax/simulation/step_profile.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace granulartriax::simulation {

/// Parameters of a simulation; every quantity in SI units.
struct simulation_params {
  real time_step = 0;                     ///< dt [s]; must not exceed max_time_step_fraction of the Rayleigh step
  vec3 gravity = vec3(0, 0, -9.81);       ///< [m/s^2]
  real skin = 0;                          ///< Verlet skin [m]; 0 means 0.3 x the smallest radius
  real max_time_step_fraction = 0.5;      ///< dt / (smallest Rayleigh step) allowed [-]
  real max_initial_overlap = 0.05;        ///< overlap / smaller radius allowed when the run starts [-]
  real max_overlap = 0.2;                 ///< overlap / smaller radius that stops a run as unstable [-]
  std::size_t resort_interval = 20;       ///< neighbour rebuilds between spatial re-sorts (0: never)
  int threads = 0;                        ///< OpenMP threads; 0: the OpenMP default, or 1 below 2,000 particles
  bool check_finite = true;               ///< stop at the first step that produces a NaN or infinity
  /// The domain [m]: a particle whose centre leaves the box [domain_min, domain_max] stops the run
  /// at that step (infinite bounds: no check).
  vec3 domain_min = vec3::Constant(-std::numeric_limits<real>::infinity());
  vec3 domain_max = vec3::Constant(std::numeric_limits<real>::infinity());
  /// A particle faster than this stops the run at that step: a velocity that exploded [m/s].
  real max_speed = std::numeric_limits<real>::infinity();
  /// Keep a list of the particles near each wall (rebuilt with the neighbour list, or when a
  /// wall moved skin/2), so the wall kernels test only those; false tests every particle against
  /// every wall every step. The results are the same either way, bit for bit.
  bool wall_lists = true;
};

/// A DEM simulation of spheres and walls, assembled from a policy bundle.
/// \tparam Policies a bundle with `contact_law` (a contact::ContactLaw) and `integrator`
///         (an integrate::Integrator); see default_policies.
///
/// One step, in this order: half kick; drift; walls move; neighbour rebuild if a particle moved
/// more than skin/2 (with a spatial re-sort every resort_interval rebuilds), with the walls'
/// lists of the particles near them (also rebuilt when a wall moved skin/2); forces are cleared,
/// gravity and the force hooks (body forces such as confinement, bonds) are added; pair
/// contacts; wall contacts; half kick; fault checks; observers. Nothing allocates in a step once
/// the neighbour list has reached its working size.
template <class Policies = default_policies>
class simulation {
public:
  using contact_law = typename Policies::contact_law;
  using integrator = typename Policies::integrator;
  static_assert(contact::ContactLaw<contact_law>,
                "simulation: Policies::contact_law must model granulartriax::contact::ContactLaw");
  static_assert(integrate::Integrator<integrator>,
                "simulation: Policies::integrator must model granulartriax::integrate::Integrator");
  static constexpr std::size_t history_size = contact_law::history_size;
  /// Below this many particles the half kick and the drift that open a step run on one thread:
  /// a parallel region costs more. On this 2-core machine kick, drift, kick on 2 threads took
  /// 15 ns per particle against 12.5 on one at 2,000 particles, and 8.8 against 10.3 at 5,000
  /// (bench/README.md, "What paid"). The second half kick and the fault scans share the
  /// contacts' parallel region, so they use every thread at any size.
  static constexpr std::size_t parallel_drift_threshold = 4096;

  /// Called every step after gravity, before the contacts: adds body forces to the store.
  using force_hook = std::function<void(simulation&)>;
  /// Called after a step when step_count() is a multiple of its interval.
  using observer = std::function<void(const simulation&)>;
  /// Called after the store was re-sorted with the permutation new_to_old, so that state kept by
  /// index elsewhere (bonds, tied particles) can follow.
  using permute_hook = std::function<void(const std::vector<index_t>& new_to_old)>;

  simulation(material::material_table materials, simulation_params params,
             contact_law law = {}, integrator integ = {})
      : m_materials(std::move(materials)), m_params(std::move(params)), m_law(std::move(law)),
        m_integrator(std::move(integ)) {
    if (!(m_params.time_step > 0) || !std::isfinite(m_params.time_step))
      throw config_error("granulartriax::simulation: time_step must be positive, got " +
                         std::to_string(m_params.time_step) + " s");
    if (m_params.skin < 0)
      throw config_error("granulartriax::simulation: skin must be >= 0, got " + std::to_string(m_params.skin) + " m");
    if (!(m_params.max_time_step_fraction > 0))
      throw config_error("granulartriax::simulation: max_time_step_fraction must be positive");
    for (int a = 0; a < 3; ++a)
      if (!(m_params.domain_min[a] < m_params.domain_max[a]))
        throw config_error("granulartriax::simulation: domain_min must lie below domain_max on every axis, got " +
                           std::to_string(m_params.domain_min[a]) + " and " + std::to_string(m_params.domain_max[a]) +
                           " m on axis " + std::to_string(a));
    if (!(m_params.max_speed > 0))
      throw config_error("granulartriax::simulation: max_speed must be positive, got " + std::to_string(m_params.max_speed) + " m/s");
  }

  [[nodiscard]] storage::particle_store& particles() noexcept { return m_store; }
  [[nodiscard]] const storage::particle_store& particles() const noexcept { return m_store; }
  [[nodiscard]] const material::material_table& materials() const noexcept { return m_materials; }
  [[nodiscard]] const simulation_params& params() const noexcept { return m_params; }
  [[nodiscard]] const contact_law& law() const noexcept { return m_law; }
  [[nodiscard]] const neighbour::verlet_list& neighbours() const noexcept { return m_list; }

  /// Adds a particle (before or between runs; the neighbour list is rebuilt).
  index_t add_particle(const storage::particle_init& p) {
    m_prepared = false;
    return m_store.add(p, m_materials);
  }

  std::size_t add_plane(geometry::plane_wall w) {
    geometry::validate(w);
    check_material(w.material, "plane_wall '" + w.name + "'");
    m_planes.push_back(std::move(w));
    m_plane_loads.emplace_back();
    m_plane_history.emplace_back();
    m_prepared = false;
    return m_planes.size() - 1;
  }
  std::size_t add_cylinder(geometry::cylinder_wall w) {
    geometry::validate(w);
    check_material(w.material, "cylinder_wall '" + w.name + "'");
    m_cylinders.push_back(std::move(w));
    m_cylinder_loads.emplace_back();
    m_cylinder_history.emplace_back();
    m_prepared = false;
    return m_cylinders.size() - 1;
  }
  /// Removes every cylinder (the mould is taken away before the membrane is built).
  void remove_cylinders() {
    m_cylinders.clear();
    m_cylinder_loads.clear();
    m_cylinder_history.clear();
    m_cylinder_near.clear();
    m_cylinders_at_build.clear();
  }
  [[nodiscard]] geometry::plane_wall& plane(std::size_t k) { return m_planes.at(k); }
  [[nodiscard]] geometry::cylinder_wall& cylinder(std::size_t k) { return m_cylinders.at(k); }
  [[nodiscard]] const geometry::plane_wall& plane(std::size_t k) const { return m_planes.at(k); }
  [[nodiscard]] const geometry::cylinder_wall& cylinder(std::size_t k) const { return m_cylinders.at(k); }
  [[nodiscard]] std::size_t planes() const noexcept { return m_planes.size(); }
  [[nodiscard]] std::size_t cylinders() const noexcept { return m_cylinders.size(); }
  /// The particles (store slots, ascending) that the wall kernels test against plane k or
  /// cylinder k: those near it when its list was last built (simulation_params::wall_lists).
  [[nodiscard]] std::span<const index_t> near_plane(std::size_t k) const { return m_plane_near.at(k); }
  [[nodiscard]] std::span<const index_t> near_cylinder(std::size_t k) const { return m_cylinder_near.at(k); }
  /// Force and torque the particles exerted on plane k during the last force evaluation.
  [[nodiscard]] const geometry::wall_load& plane_load(std::size_t k) const { return m_plane_loads.at(k); }
  [[nodiscard]] const geometry::wall_load& cylinder_load(std::size_t k) const { return m_cylinder_loads.at(k); }

  /// Adds a force hook; `name` labels its share of the wall time in profile().
  void add_force_hook(force_hook h, std::string name = "force hook") {
    // Both vectors grow together or not at all: compute_forces indexes one by the other.
    m_force_hooks.reserve(m_force_hooks.size() + 1);
    m_profile.hooks.reserve(m_profile.hooks.size() + 1);
    m_force_hooks.push_back(std::move(h));
    m_profile.hooks.push_back({std::move(name), 0.0});
  }
  void add_permute_hook(permute_hook h) { m_permute_hooks.push_back(std::move(h)); }
  void add_observer(std::size_t every, observer o) {
    if (every == 0) throw config_error("granulartriax::simulation: observer interval must be >= 1 step");
    m_observers.emplace_back(every, std::move(o));
  }

  [[nodiscard]] real time() const noexcept { return m_time; }
  [[nodiscard]] real time_step() const noexcept { return m_params.time_step; }
  [[nodiscard]] std::size_t step_count() const noexcept { return m_step; }
  [[nodiscard]] int threads() const noexcept { return m_threads; }
  /// Whether the set-up is validated and the neighbour list built (false after adding particles
  /// or walls until the next step or prepare()).
  [[nodiscard]] bool prepared() const noexcept { return m_prepared; }
  /// Pair-contact statistics of the last force evaluation.
  [[nodiscard]] const contact::kernel_stats& pair_stats() const noexcept { return m_pair_stats; }
  /// Particle-wall contact statistics of the last force evaluation.
  [[nodiscard]] const contact::kernel_stats& wall_stats() const noexcept { return m_wall_stats; }
  /// The largest overlap / smaller radius of any contact, pair or wall, at the end of any step
  /// since the simulation was made or reset_peak_overlap() [-]: what the steps inside a run()
  /// reached, which pair_stats() and wall_stats() show for the last step only.
  [[nodiscard]] real peak_overlap_ratio() const noexcept { return m_peak_overlap; }
  void reset_peak_overlap() noexcept { m_peak_overlap = 0; }

  /// Above this fraction of the smallest Rayleigh step, prepare() warns that the restitution is off
  /// (the largest error measured by integrate::restitution_error: about 1 % for glass at e = 0.7,
  /// 2.5 % at e = 0.5, 5 % at e = 0.3 there) [-].
  static constexpr real restitution_warning_fraction = 0.3;
  /// What prepare() found questionable but not wrong, each once, in the order found: today, a time
  /// step above restitution_warning_fraction of the Rayleigh step.
  [[nodiscard]] const std::vector<std::string>& warnings() const noexcept { return m_warnings; }

  /// Validates the set-up and evaluates the forces at the current time: throws config_error on a
  /// time step above the stability limit or on particles overlapping too much. Called by the
  /// first step(); call it yourself to see the initial forces.
  void prepare() {
    check_time_step();
    m_skin = m_params.skin > 0 ? m_params.skin : 0.3 * smallest_radius();
    m_list = neighbour::verlet_list(m_skin, history_size);
    m_list.build(m_store);
    m_rebuilds_since_sort = 0;
    for (auto& h : m_plane_history) h.assign(m_store.size() * history_size, 0.0);
    for (auto& h : m_cylinder_history) h.assign(m_store.size() * history_size, 0.0);
    allocate_work_buffers();
    build_wall_lists();
    compute_forces();
    if (m_pair_stats.worst_overlap_ratio > m_params.max_initial_overlap ||
        m_wall_stats.worst_overlap_ratio > m_params.max_initial_overlap) {
      const bool pair = m_pair_stats.worst_overlap_ratio >= m_wall_stats.worst_overlap_ratio;
      const contact::kernel_stats& w = pair ? m_pair_stats : m_wall_stats;
      throw config_error("granulartriax::simulation: " + worst_contact_text(w, pair) + " overlap by " + std::to_string(w.worst_overlap_ratio) +
                         " of the smaller radius at the start, above max_initial_overlap = " +
                         std::to_string(m_params.max_initial_overlap));
    }
    m_prepared = true;
  }

  /// Advances by one time step.
  void step() { advance(false); }

  /// Where the wall time of the steps went since the simulation was made or reset_profile().
  [[nodiscard]] const step_profile& profile() const noexcept { return m_profile; }
  void reset_profile() {
    std::vector<step_profile::hook_time> hooks = std::move(m_profile.hooks);
    for (auto& h : hooks) h.seconds = 0;
    m_profile = {};
    m_profile.hooks = std::move(hooks);
    m_profile.threads.assign(static_cast<std::size_t>(m_threads), {});
  }

  /// Advances by `steps` time steps: bitwise the same as calling step() `steps` times, and
  /// faster. Between two steps that no observer or caller can look at, the next step's half kick
  /// and drift run in the step before, as each particle gets its second half kick (advance()).
  /// If a step throws instability_error, the particles it had finished stand at the next step's
  /// positions (the one it names does not): repeat with step() to see the failed step whole.
  void run(std::size_t steps) {
    for (std::size_t s = 0; s < steps; ++s) advance(s + 1 < steps);
  }

  /// Steps until `stop(*this)` returns true (checked every `check_every` steps) or `max_steps`
  /// were done. Returns whether the condition was met. Bitwise the same as step() in a loop, and
  /// as fast as run() between the checks.
  template <class Stop>
  bool run_until(Stop&& stop, std::size_t max_steps, std::size_t check_every = 1) {
    for (std::size_t s = 0; s < max_steps; ++s) {
      const bool check = (s + 1) % check_every == 0;
      advance(!check && s + 1 < max_steps);
      if (check && stop(static_cast<const simulation&>(*this))) return true;
    }
    return false;
  }

  /// Writes the whole dynamic state to `w`: particles (forces included), walls with their
  /// contact histories and loads, the neighbour list with its contact history, time, step and
  /// the re-sort counter. Hooks and observers are code, not state: whoever installed them
  /// installs them again before load_state() (in the same order, for bitwise identity).
  void save_state(binary_writer& w) const {
    w.tag("SIMU");
    w.put(m_params.time_step);
    w.put<std::uint64_t>(m_materials.size());
    w.put(m_time);
    w.put<std::uint64_t>(m_step);
    w.put<std::uint64_t>(m_rebuilds_since_sort);
    w.put(m_skin);
    w.put<std::uint8_t>(m_prepared ? 1 : 0);
    m_store.save(w);
    w.tag("WALL");
    w.put<std::uint64_t>(m_planes.size());
    for (std::size_t k = 0; k < m_planes.size(); ++k) {
      const auto& p = m_planes[k];
      w.put_string(p.name);
      w.put_vec3(p.point); w.put_vec3(p.normal); w.put_vec3(p.velocity); w.put(p.material);
      put_load(w, m_plane_loads[k]);
      w.put_array(m_plane_history[k]);
    }
    w.put<std::uint64_t>(m_cylinders.size());
    for (std::size_t k = 0; k < m_cylinders.size(); ++k) {
      const auto& c = m_cylinders[k];
      w.put_string(c.name);
      w.put(c.centre_x); w.put(c.centre_y); w.put(c.radius); w.put(c.z_min); w.put(c.z_max);
      w.put(c.radial_velocity); w.put(c.material); w.put(c.side);
      put_load(w, m_cylinder_loads[k]);
      w.put_array(m_cylinder_history[k]);
    }
    w.put(m_pair_stats);
    w.put(m_wall_stats);
    // Not prepared (particles or walls added since): the next step builds the list afresh.
    if (m_prepared) m_list.save(w);
  }

  /// Replaces the state by what save_state() wrote; the next step() continues exactly as the
  /// saved run would have (bitwise, for the same thread count and the same hooks). The
  /// simulation must have been made with the same materials and time step. Throws io_error
  /// naming the field on a stream that does not fit.
  void load_state(binary_reader& r) {
    m_drifted = false;
    m_move_bound_valid = false;
    r.expect_tag("SIMU");
    const real dt = r.get<real>("time step");
    if (std::bit_cast<std::uint64_t>(dt) != std::bit_cast<std::uint64_t>(m_params.time_step))
      r.fail("time step", "the checkpoint was made with dt = " + format_real(dt) + " s, this simulation has " +
                              format_real(m_params.time_step) + " s");
    const auto materials = r.get<std::uint64_t>("material count");
    if (materials != m_materials.size())
      r.fail("material count", "the checkpoint has " + std::to_string(materials) + " materials, this simulation " +
                                   std::to_string(m_materials.size()));
    const real time = r.get<real>("time");
    const auto step = static_cast<std::size_t>(r.get<std::uint64_t>("step"));
    const auto since_sort = static_cast<std::size_t>(r.get<std::uint64_t>("rebuilds since re-sort"));
    const real skin = r.get<real>("skin");
    const auto prepared = r.get<std::uint8_t>("prepared");
    if (prepared > 1) r.fail("prepared", "neither 0 nor 1");
    storage::particle_store store;
    store.load(r, m_materials.size());
    r.expect_tag("WALL");
    std::vector<geometry::plane_wall> planes;
    std::vector<geometry::cylinder_wall> cylinders;
    std::vector<geometry::wall_load> plane_loads, cylinder_loads;
    std::vector<std::vector<real>> plane_history, cylinder_history;
    const std::size_t wall_history = prepared ? store.size() * history_size : binary_reader::npos;
    const auto np = r.get<std::uint64_t>("plane count");
    if (np > 1024) r.fail("plane count", std::to_string(np) + " planes is implausible");
    for (std::uint64_t k = 0; k < np; ++k) {
      geometry::plane_wall p;
      p.name = r.get_string("plane name", 4096);
      p.point = r.get_vec3("plane point"); p.normal = r.get_vec3("plane normal");
      p.velocity = r.get_vec3("plane velocity"); p.material = r.get<material::material_id>("plane material");
      check_loaded_wall_material(r, p.material, p.name);
      validate_loaded_wall(r, p, "plane");
      plane_loads.push_back(get_load(r, "plane load"));
      r.get_array(plane_history.emplace_back(), "plane contact history", wall_history);
      planes.push_back(std::move(p));
    }
    const auto nc = r.get<std::uint64_t>("cylinder count");
    if (nc > 1024) r.fail("cylinder count", std::to_string(nc) + " cylinders is implausible");
    for (std::uint64_t k = 0; k < nc; ++k) {
      geometry::cylinder_wall c;
      c.name = r.get_string("cylinder name", 4096);
      c.centre_x = r.get<real>("cylinder axis"); c.centre_y = r.get<real>("cylinder axis");
      c.radius = r.get<real>("cylinder radius"); c.z_min = r.get<real>("cylinder z_min"); c.z_max = r.get<real>("cylinder z_max");
      c.radial_velocity = r.get<real>("cylinder radial velocity");
      c.material = r.get<material::material_id>("cylinder material");
      c.side = r.get<geometry::cylinder_side>("cylinder side");
      if (c.side != geometry::cylinder_side::inside && c.side != geometry::cylinder_side::outside)
        r.fail("cylinder side", "neither inside nor outside");
      check_loaded_wall_material(r, c.material, c.name);
      validate_loaded_wall(r, c, "cylinder");
      cylinder_loads.push_back(get_load(r, "cylinder load"));
      r.get_array(cylinder_history.emplace_back(), "cylinder contact history", wall_history);
      cylinders.push_back(std::move(c));
    }
    const auto pair_stats = r.get<contact::kernel_stats>("pair statistics");
    const auto wall_stats = r.get<contact::kernel_stats>("wall statistics");
    neighbour::verlet_list list(skin, history_size);
    if (prepared) list.load(r, store);
    // Everything read and checked: now replace the state.
    m_store = std::move(store);
    m_planes = std::move(planes);
    m_cylinders = std::move(cylinders);
    m_plane_loads = std::move(plane_loads);
    m_cylinder_loads = std::move(cylinder_loads);
    m_plane_history = std::move(plane_history);
    m_cylinder_history = std::move(cylinder_history);
    m_pair_stats = pair_stats;
    m_wall_stats = wall_stats;
    m_list = std::move(list);
    m_time = time;
    m_step = step;
    m_rebuilds_since_sort = since_sort;
    m_skin = skin;
    m_prepared = false;
    m_warnings.clear();
    if (prepared == 1) {
      check_time_step();  // the warnings the saved run's prepare() gave (it passed its checks)
      allocate_work_buffers();
      build_wall_lists();
      m_prepared = true;
    }
  }

  /// Smallest Rayleigh step over the particles [s] (integrate::rayleigh_time_step).
  [[nodiscard]] real rayleigh_time_step() const {
    real best = std::numeric_limits<real>::infinity();
    for (std::size_t i = 0; i < m_store.size(); ++i) {
      const auto& m = m_materials[m_store.material[i]];
      best = std::min(best, integrate::rayleigh_time_step(m_store.radius[i], m.youngs_modulus, m.poisson_ratio, m.density));
    }
    return best;
  }

private:
  /// Advances by one time step. With `next_follows` (run(), run_until()) another step comes
  /// right after this one, with nothing in between that looks at the particles: the forces pass
  /// then gives each particle, after its second half kick and fault scan, the next step's half
  /// kick and drift as well, while its lines are in cache, and counts the particles that moved
  /// skin/2 (m_drifted, m_drifted_beyond). The next step skips its drift pass. The arithmetic per
  /// particle is the same, so the bits are those of step() after step(). Not when an observer
  /// is due at the end of this step. On a fault the step throws as step() does; the particles
  /// whose forces were finished by then already stand at the next step's positions.
  void advance(bool next_follows) {
    using clock = std::chrono::steady_clock;
    if (!m_prepared) {
      // The preparation (list built, first forces) counts as neighbours, its hooks as hooks.
      const double hooks_before = m_profile.hook_seconds();
      const auto t = clock::now();
      prepare();
      m_profile.neighbours += seconds_between(t, clock::now()) - (m_profile.hook_seconds() - hooks_before);
    }
    const real dt = m_params.time_step;
    const auto t0 = clock::now();
    // The half kick and the drift, with the count of particles that moved skin/2 since the list
    // was built: one pass over each thread's block, a chunk at a time (drift_blocks()), unless
    // the step before did them.
    bool moved;
    if (m_drifted) {
      moved = m_drifted_beyond > 0;
      m_drifted = false;
      ++m_profile.drifted_ahead;
    } else {
      moved = drift_blocks(dt);
      m_move_bound_valid = false;  // the caller may have moved particles since the last step
    }
    for (auto& w : m_planes) w.point += dt * w.velocity;
    for (auto& w : m_cylinders) w.radius += dt * w.radial_velocity;
    const auto t1 = clock::now();
    if (moved) {
      rebuild();
      m_move_bound = 0;  // the list's build positions are the positions now
      m_move_bound_valid = true;
    } else if (walls_moved())
      build_wall_lists();
    const auto t2 = clock::now();
    // The forces, then each thread's second half kick and fault scan of its own block
    // (compute_forces(true)), and with `next_follows` the next step's half kick and drift when
    // no observer looks at the step's end; the times of those come from thread 0.
    bool observed = false;
    for (const auto& [every, o] : m_observers) observed = observed || (m_step + 1) % every == 0;
    const force_times f = compute_forces(true, next_follows && !observed && m_list.built_for(m_store));
    const auto t3 = clock::now();
    ++m_step;
    m_time += dt;
    check_faults();
    // A fault scan that found something skipped the drift ahead, and check_faults() threw.
    GRANULARTRIAX_ASSERT(!f.drift_skipped, "a step drifted only part of the store ahead without a fault");
    m_drifted = f.drifted;
    m_peak_overlap = std::max(m_peak_overlap, std::max(m_pair_stats.worst_overlap_ratio, m_wall_stats.worst_overlap_ratio));
    const auto t4 = clock::now();
    for (auto& [every, o] : m_observers)
      if (m_step % every == 0) o(*this);
    const auto t5 = clock::now();
    ++m_profile.steps;
    m_profile.integrate += seconds_between(t0, t1) + f.kick;
    m_profile.neighbours += seconds_between(t1, t2);
    m_profile.contacts += seconds_between(t2, t3) - f.hooks - f.kick - f.scan;
    m_profile.checks += f.scan + seconds_between(t3, t4);
    m_profile.observers += seconds_between(t4, t5);
  }

  /// The thread count and the buffers sized by it and by the store (prepare, load_state).
  void allocate_work_buffers() {
#ifdef _OPENMP
    m_threads = m_params.threads > 0 ? m_params.threads
                : (m_store.size() < 2000 ? 1 : omp_get_max_threads());
#else
    m_threads = 1;
#endif
    // The side buffers hold only what another thread also adds to: with one thread, nothing.
    m_loads.assign(static_cast<std::size_t>(m_threads),
                   storage::aligned_vector<contact::kernel_load>(m_threads > 1 ? m_store.size() : 0));
    m_rings.assign(static_cast<std::size_t>(m_threads), {});
    m_ring_slots = 0;
    m_load_rings.assign(static_cast<std::size_t>(m_threads), {});
    m_finish_columns.assign(static_cast<std::size_t>(m_threads), {});
    m_load_slots = 0;
    m_touched.assign(static_cast<std::size_t>(m_threads), {});
    m_exclusive.assign(static_cast<std::size_t>(m_threads), {});
    update_touched();
    m_thread_stats.assign(static_cast<std::size_t>(m_threads), {});
    m_thread_wall_stats.assign(static_cast<std::size_t>(m_threads), {});
    m_thread_scans.assign(static_cast<std::size_t>(m_threads), {});
    m_thread_times.assign(static_cast<std::size_t>(m_threads), {});
    // The profile keeps what earlier thread counts measured; a new thread starts at zero.
    if (m_profile.threads.size() < static_cast<std::size_t>(m_threads)) m_profile.threads.resize(static_cast<std::size_t>(m_threads));
    // The wall lists never grow past the store: reserved here, a step does not allocate.
    m_plane_near.assign(m_planes.size(), {});
    m_cylinder_near.assign(m_cylinders.size(), {});
    for (auto& near : m_plane_near) near.reserve(m_store.size());
    for (auto& near : m_cylinder_near) near.reserve(m_store.size());
    m_thread_plane_loads.assign(static_cast<std::size_t>(m_threads) * m_planes.size(), {});
    m_thread_cylinder_loads.assign(static_cast<std::size_t>(m_threads) * m_cylinders.size(), {});
  }

  static void put_load(binary_writer& w, const geometry::wall_load& l) {
    w.put_vec3(l.force);
    w.put_vec3(l.torque);
    w.put(l.normal_force);
    w.put<std::uint64_t>(l.contacts);
  }
  static geometry::wall_load get_load(binary_reader& r, const char* field) {
    geometry::wall_load l;
    l.force = r.get_vec3(field);
    l.torque = r.get_vec3(field);
    l.normal_force = r.get<real>(field);
    l.contacts = static_cast<std::size_t>(r.get<std::uint64_t>(field));
    return l;
  }

  static std::string format_real(real v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
  }

  template <class Wall>
  static void validate_loaded_wall(const binary_reader& r, const Wall& w, const char* field) {
    try {
      geometry::validate(w);
    } catch (const config_error& e) {
      r.fail(field, e.what());
    }
  }

  void check_loaded_wall_material(const binary_reader& r, material::material_id m, const std::string& wall) const {
    if (m >= m_materials.size())
      r.fail("wall material", "wall '" + wall + "' refers to material " + std::to_string(m) + " of " +
                                  std::to_string(m_materials.size()));
  }

  void check_material(material::material_id m, const std::string& who) const {
    if (m >= m_materials.size())
      throw config_error("granulartriax::simulation: " + who + " refers to material " + std::to_string(m) +
                         ", but only " + std::to_string(m_materials.size()) + " are defined");
  }

  [[nodiscard]] real smallest_radius() const {
    real r = std::numeric_limits<real>::infinity();
    for (real x : m_store.radius) r = std::min(r, x);
    return std::isfinite(r) ? r : 1e-3;
  }

  /// Refuses a time step above max_time_step_fraction of the smallest Rayleigh step, and warns
  /// (warnings()) above restitution_warning_fraction of it with how far off the restitution is:
  /// integrate::restitution_error for every pair of materials present whose restitution is set
  /// below 1, for the smallest particle of each, the worst of them quoted (docs/contact-model.md).
  void check_time_step() {
    std::size_t worst = 0;
    real best = std::numeric_limits<real>::infinity();
    const std::size_t materials = m_materials.size();
    std::vector<std::size_t> smallest(materials, m_store.size());  // per material, its smallest particle
    for (std::size_t i = 0; i < m_store.size(); ++i) {
      const auto k = m_store.material[i];
      const auto& m = m_materials[k];
      const real t = integrate::rayleigh_time_step(m_store.radius[i], m.youngs_modulus, m.poisson_ratio, m.density);
      // Ties to the smallest id, so that the particle named does not depend on the store's order.
      if (t < best || (t == best && m_store.id[i] < m_store.id[worst])) { best = t; worst = i; }
      if (smallest[k] == m_store.size() || m_store.radius[i] < m_store.radius[smallest[k]]) smallest[k] = i;
    }
    if (m_store.size() == 0) return;
    const real dt = m_params.time_step;
    // Enough digits to tell the fraction from a limit it is close to.
    const auto fraction_text = [&](real limit) {
      const real f = dt / best;
      int digits = 3;
      while (digits < 12 && significant(f, digits) == significant(limit, digits)) ++digits;
      return significant(f, digits);
    };
    const auto& material = m_materials[m_store.material[worst]];
    const std::string of = " of the Rayleigh step " + engineering(best, "s") + " of particle " +
                           std::to_string(m_store.id[worst]) + " (radius " + engineering(m_store.radius[worst], "m") +
                           ", material '" + material.name + "')";
    if (dt > m_params.max_time_step_fraction * best)
      throw config_error("granulartriax::simulation: time_step " + engineering(dt, "s") + " is " +
                         fraction_text(m_params.max_time_step_fraction) + of + ", above max_time_step_fraction = " +
                         significant(m_params.max_time_step_fraction, 3));
    if (!(dt > restitution_warning_fraction * best)) return;
    real error = 0;
    std::string pair_name;
    for (std::size_t a = 0; a < materials; ++a) {
      for (std::size_t b = a; b < materials; ++b) {
        if (smallest[a] == m_store.size() || smallest[b] == m_store.size()) continue;
        const auto ma = static_cast<material::material_id>(a), mb = static_cast<material::material_id>(b);
        const auto& pair = m_materials.constants(ma, mb);
        if (!m_materials.pair_is_set(ma, mb) || !(pair.restitution < 1)) continue;
        const std::size_t i = smallest[a], j = smallest[b];
        const real inverse = m_store.inv_mass[i] + m_store.inv_mass[j];  // 1/m* (0 for a fixed particle)
        const real ri = m_store.radius[i], rj = m_store.radius[j];
        if (!(inverse > 0)) continue;
        const real e =
            integrate::restitution_error(1 / inverse, ri * rj / (ri + rj), pair.effective_youngs, pair.restitution, dt);
        if (e > error) {
          error = e;
          pair_name = "'" + m_materials[ma].name + "'-'" + m_materials[mb].name + "' (input restitution " +
                      significant(pair.restitution, 3) + ")";
        }
      }
    }
    if (pair_name.empty()) return;
    std::string text = "time_step " + engineering(dt, "s") + " is " + fraction_text(restitution_warning_fraction) + of +
                       ", above " + significant(restitution_warning_fraction, 3) +
                       " of it: the restitution is off there; a head-on impact of the smallest particles of the pair " +
                       pair_name + " at 0.1-1 m/s rebounds up to " + significant(100 * error, 2) + " % off";
    if (std::find(m_warnings.begin(), m_warnings.end(), text) == m_warnings.end()) m_warnings.push_back(std::move(text));
  }

  void rebuild() {
    if (m_params.resort_interval > 0 && ++m_rebuilds_since_sort >= m_params.resort_interval) {
      m_rebuilds_since_sort = 0;
      resort();
      m_list.build(m_store, &m_permutation);
    } else {
      m_list.build(m_store);
    }
    update_touched();
    build_wall_lists();
  }

  /// Gap between a particle's surface and a wall's beyond which the particle is left out of the
  /// wall's list [m]: it cannot touch the wall before the list is built again. Since the build,
  /// a particle moved at most a skin (skin/2 since the neighbour list's build, which came no later,
  /// and skin/2 from there to the wall list's build); the wall at most skin/2 (walls_moved()).
  [[nodiscard]] real wall_list_margin() const { return 2 * m_skin; }

  /// The particles near each wall (wall_list_margin()), in slot order, from the present
  /// positions and walls; the others' wall histories are reset (they touch no wall now, so the
  /// kernels would have reset them). Every particle when wall_lists is false.
  void build_wall_lists() {
    const std::size_t n = m_store.size();
    const real margin = m_params.wall_lists ? wall_list_margin() : std::numeric_limits<real>::infinity();
    const auto build = [&](std::vector<index_t>& near, std::vector<real>& history, auto gap) {
      near.clear();
      for (std::size_t i = 0; i < n; ++i) {
        if (!(gap(m_store.position(i)) - m_store.radius[i] >= margin)) {  // a NaN gap is near
          near.push_back(static_cast<index_t>(i));
        } else {
          for (std::size_t c = 0; c < history_size; ++c) history[i * history_size + c] = 0;
        }
      }
    };
    m_plane_near.resize(m_planes.size());
    m_cylinder_near.resize(m_cylinders.size());
    for (std::size_t w = 0; w < m_planes.size(); ++w) {
      const geometry::plane_wall& wall = m_planes[w];
      build(m_plane_near[w], m_plane_history[w], [&](const vec3& x) { return wall.distance(x); });
    }
    for (std::size_t w = 0; w < m_cylinders.size(); ++w) {
      const geometry::cylinder_wall& wall = m_cylinders[w];
      const real side = wall.side == geometry::cylinder_side::inside ? 1 : -1;
      // Over the whole height: a change of z_min or z_max then needs no new list.
      build(m_cylinder_near[w], m_cylinder_history[w], [&](const vec3& x) {
        return side * (wall.radius - std::hypot(x.x() - wall.centre_x, x.y() - wall.centre_y));
      });
    }
    m_planes_at_build.clear();
    for (const auto& w : m_planes) m_planes_at_build.push_back({w.point, w.normal});
    m_cylinders_at_build.clear();
    for (const auto& w : m_cylinders) m_cylinders_at_build.push_back({w.centre_x, w.centre_y, w.radius, w.side});
  }

  /// Whether a wall moved more than skin/2 towards some particle since its list was built (or
  /// turned, changed side, or a wall came or went).
  [[nodiscard]] bool walls_moved() const {
    if (m_planes_at_build.size() != m_planes.size() || m_cylinders_at_build.size() != m_cylinders.size()) return true;
    const real limit = 0.5 * m_skin;
    for (std::size_t w = 0; w < m_planes.size(); ++w) {
      const geometry::plane_wall& now = m_planes[w];
      const plane_at_build& then = m_planes_at_build[w];
      if (now.normal != then.normal || !(std::abs((now.point - then.point).dot(now.normal)) <= limit)) return true;
    }
    for (std::size_t w = 0; w < m_cylinders.size(); ++w) {
      const geometry::cylinder_wall& now = m_cylinders[w];
      const cylinder_at_build& then = m_cylinders_at_build[w];
      const real shift = std::hypot(now.centre_x - then.centre_x, now.centre_y - then.centre_y) +
                         std::abs(now.radius - then.radius);
      if (now.side != then.side || !(shift <= limit)) return true;
    }
    return false;
  }

  /// The first particle of thread t's block of rows [lo, hi) (the same split as compute_forces).
  [[nodiscard]] std::size_t block_begin(int t) const {
    return m_store.size() * static_cast<std::size_t>(t) / static_cast<std::size_t>(m_threads);
  }

  /// The particles each thread's kernels write to: its rows and their neighbours. With a half
  /// list in cell order that is its own block and a little beyond, so the other threads need
  /// only add that part of its side buffer.
  void update_touched() {
    for (int t = 0; t < m_threads; ++t) {
      std::size_t lo = block_begin(t), hi = block_begin(t + 1);
      for (std::size_t i = block_begin(t); i < block_begin(t + 1); ++i) {
        const index_t b = m_list.offsets[i], e = m_list.offsets[i + 1];
        if (b == e) continue;
        // Rows are sorted: the first and last entries are the smallest and largest j.
        lo = std::min<std::size_t>(lo, m_list.neighbours[b]);
        hi = std::max<std::size_t>(hi, m_list.neighbours[e - 1] + std::size_t(1));
      }
      m_touched[static_cast<std::size_t>(t)] = {lo, hi};
    }
    // Each block's particles no other thread writes to: the block less the other threads'
    // touched ranges, which reach into it from below or from above. Its bounds are whole
    // groups of lane_width from the block's start (or its end): the kick runs on the groups
    // it ran on when the whole block was kicked after the kernels, so the bits stay the same.
    for (int t = 0; t < m_threads; ++t) {
      const std::size_t lo = block_begin(t), hi = block_begin(t + 1);
      std::size_t ex_lo = lo, ex_hi = hi;
      for (int k = 0; k < m_threads; ++k) {
        const auto [tlo, thi] = m_touched[static_cast<std::size_t>(k)];
        if (k < t) ex_lo = std::max(ex_lo, std::min(hi, thi));
        if (k > t) ex_hi = std::min(ex_hi, std::max(lo, tlo));
      }
      ex_lo = std::min(hi, lo + (ex_lo - lo + lane_width - 1) / lane_width * lane_width);
      if (ex_hi < hi) ex_hi = lo + (ex_hi - lo) / lane_width * lane_width;
      m_exclusive[static_cast<std::size_t>(t)] = {ex_lo, std::max(ex_lo, ex_hi)};
    }
  }

  /// Re-sorts the store by cell of the grid built at the last rebuild (counting sorts), so that
  /// neighbours sit close in memory; wall histories and hooks follow the permutation.
  /// The order: by (size class, cell) within each horizontal layer of the coarsest class's
  /// cells, layer after layer. With one size class that is the cell order. With several (beads
  /// in a membrane of small particles), a bead and the membrane particles it touches are at most
  /// a layer apart in the store, and each thread's block of the store holds both classes. Sorted
  /// by (size class, cell) alone, every bead-membrane contact joined the two ends of the store,
  /// one thread got nearly all of those contacts, every load buffer was written over the whole
  /// store, and 2 threads ran the confined specimen slower than 1; sorted by the coarsest class's
  /// cell first, one thread ran 9 % slower than with either (bench/README.md, "What paid").
  void resort() {
    const neighbour::cell_grid& grid = m_list.grid();
    const std::size_t n = m_store.size();
    // Pass 1, key (level, cell): each size class contiguous and ordered in space.
    m_sort_keys.resize(n);
    std::size_t key_count = 0;
    std::array<std::size_t, neighbour::cell_grid::max_levels> base{};
    for (int k = 0; k < grid.levels(); ++k) {
      base[k] = key_count;
      key_count += static_cast<std::size_t>(grid.level(k).cell_count());
    }
    for (std::size_t i = 0; i < n; ++i)
      m_sort_keys[i] = base[grid.level_of(static_cast<index_t>(i))] + grid.cell_of(static_cast<index_t>(i));
    m_sort_order.resize(n);
    for (std::size_t i = 0; i < n; ++i) m_sort_order[i] = static_cast<index_t>(i);
    counting_sort(m_sort_order, key_count, m_permutation);
    // Pass 2 (several size classes), stable, key the layer of the coarsest class's cells.
    if (grid.levels() > 1) {
      for (std::size_t i = 0; i < n; ++i) m_sort_keys[i] = grid.coarse_layer_of(static_cast<index_t>(i));
      m_sort_order.swap(m_permutation);
      counting_sort(m_sort_order, static_cast<std::size_t>(grid.level(grid.levels() - 1).dims[2]), m_permutation);
    }
    m_store.permute(m_permutation, m_scratch);
    for (auto& h : m_plane_history) permute_history(h);
    for (auto& h : m_cylinder_history) permute_history(h);
    for (auto& hook : m_permute_hooks) hook(m_permutation);
  }

  /// The slots `order` stably sorted by m_sort_keys (each below key_count), into `sorted`.
  void counting_sort(const std::vector<index_t>& order, std::size_t key_count, std::vector<index_t>& sorted) {
    m_sort_count.assign(key_count + 1, 0);
    for (const index_t i : order) ++m_sort_count[m_sort_keys[i] + 1];
    for (std::size_t c = 1; c <= key_count; ++c) m_sort_count[c] += m_sort_count[c - 1];
    sorted.resize(order.size());
    for (const index_t i : order) sorted[m_sort_count[m_sort_keys[i]]++] = i;
  }

  void permute_history(std::vector<real>& h) {
    if constexpr (history_size > 0) {
      m_history_scratch.resize(h.size());
      for (std::size_t k = 0; k < m_permutation.size(); ++k)
        for (std::size_t c = 0; c < history_size; ++c)
          m_history_scratch[k * history_size + c] = h[m_permutation[k] * history_size + c];
      std::swap(h, m_history_scratch);
    }
  }

  /// Where finish_particles() puts the forces [N], torques [N m] and rolling-torque magnitudes
  /// [N m] of particles [first, ...): particle i's at element i - first. The store's own arrays
  /// (first = 0), or a thread's columns (m_finish_columns) when nobody reads them in the store.
  struct force_columns {
    real *fx, *fy, *fz, *tx, *ty, *tz, *rolling;
    std::size_t first;
    [[nodiscard]] integrate::load_columns from(std::size_t begin) const {
      const std::size_t k = begin - first;
      return {fx + k, fy + k, fz + k, tx + k, ty + k, tz + k, rolling + k};
    }
  };
  [[nodiscard]] force_columns store_columns() {
    return {m_store.force.x.data(), m_store.force.y.data(), m_store.force.z.data(), m_store.torque.x.data(),
            m_store.torque.y.data(), m_store.torque.z.data(), m_store.rolling_torque.data(), 0};
  }

  /// Gravity on the particles [begin, end) that are not fixed, into `out` (the store's arrays
  /// by default); torques and rolling torques are cleared.
  void apply_gravity(std::size_t begin, std::size_t end, const force_columns& out) {
    const vec3 g = m_params.gravity;
    const std::size_t o = out.first;
    for (std::size_t i = begin; i < end; ++i) {
      const real m = (m_store.groups[i] & storage::group_fixed) ? real(0) : 1 / m_store.inv_mass[i];
      out.fx[i - o] = m * g.x();
      out.fy[i - o] = m * g.y();
      out.fz[i - o] = m * g.z();
      out.tx[i - o] = 0;
      out.ty[i - o] = 0;
      out.tz[i - o] = 0;
      out.rolling[i - o] = 0;
    }
  }
  void apply_gravity(std::size_t begin, std::size_t end) { apply_gravity(begin, end, store_columns()); }

  /// The particles of a wall list `near` in slots [lo, hi).
  [[nodiscard]] static std::span<const index_t> rows_of(const std::vector<index_t>& near, std::size_t lo,
                                                        std::size_t hi) {
    const auto first = std::lower_bound(near.begin(), near.end(), static_cast<index_t>(lo));
    const auto last = std::lower_bound(first, near.end(), static_cast<index_t>(hi));
    return {near.data() + (first - near.begin()), static_cast<std::size_t>(last - first)};
  }

  /// Adds side buffer b's share of particles [lo, hi) to the store and clears it.
  void add_loads(int b, std::size_t lo, std::size_t hi) {
    contact::kernel_load* l = m_loads[static_cast<std::size_t>(b)].data();
    const auto [touched_lo, touched_hi] = m_touched[static_cast<std::size_t>(b)];
    for (std::size_t i = std::max(lo, touched_lo); i < std::min(hi, touched_hi); ++i) {
      m_store.force.add(i, l[i].force);
      m_store.torque.add(i, l[i].torque);
      m_store.rolling_torque[i] += l[i].rolling;
      l[i] = {};
    }
  }

  /// The forces of particles [begin, end), which only this thread's kernels added to: their
  /// lines of `ring` added to what the hooks left in the store (`hooks`) or to gravity, and
  /// cleared, into `out`. On one thread without hooks, m g + the load in one expression, as the
  /// one pass over the store that did it before; else gravity (or the hooks'
  /// forces), then the load, in two loops, as the two passes did: each rounds as it did.
  void finish_particles(const contact::load_ring& ring, std::size_t begin, std::size_t end, bool hooks,
                        const force_columns& out) {
    const std::size_t o = out.first;
    const bool in_store = out.fx == m_store.force.x.data();
    if (!hooks && m_threads == 1) {
      const vec3 g = m_params.gravity;
      for (std::size_t i = begin; i < end; ++i) {
        contact::kernel_load& l = ring[i];
        const real m = (m_store.groups[i] & storage::group_fixed) ? real(0) : 1 / m_store.inv_mass[i];
        out.fx[i - o] = m * g.x() + l.force.x();
        out.fy[i - o] = m * g.y() + l.force.y();
        out.fz[i - o] = m * g.z() + l.force.z();
        out.tx[i - o] = 0 + l.torque.x();
        out.ty[i - o] = 0 + l.torque.y();
        out.tz[i - o] = 0 + l.torque.z();
        out.rolling[i - o] = 0 + l.rolling;
        l = {};
      }
      return;
    }
    if (!hooks) {
      apply_gravity(begin, end, out);
    } else if (!in_store) {
      for (std::size_t i = begin; i < end; ++i) {
        out.fx[i - o] = m_store.force.x[i];
        out.fy[i - o] = m_store.force.y[i];
        out.fz[i - o] = m_store.force.z[i];
        out.tx[i - o] = m_store.torque.x[i];
        out.ty[i - o] = m_store.torque.y[i];
        out.tz[i - o] = m_store.torque.z[i];
        out.rolling[i - o] = m_store.rolling_torque[i];
      }
    }
    for (std::size_t i = begin; i < end; ++i) {
      contact::kernel_load& l = ring[i];
      out.fx[i - o] += l.force.x();
      out.fy[i - o] += l.force.y();
      out.fz[i - o] += l.force.z();
      out.tx[i - o] += l.torque.x();
      out.ty[i - o] += l.torque.y();
      out.tz[i - o] += l.torque.z();
      out.rolling[i - o] += l.rolling;
      l = {};
    }
  }

  /// The particles of a block per chunk of the integrator's passes: the drift finds the
  /// velocities the kick wrote, and the rebuild check the positions the drift wrote, in L1.
  static constexpr std::size_t integrate_chunk = 1024;

  /// The half kick by dt/2 and the drift by dt of every particle, each thread on its block of the
  /// store, chunk by chunk; whether some particle moved more than skin/2 since the neighbour list
  /// was built. The first pass of a step: its own parallel region, on one thread below
  /// parallel_drift_threshold particles.
  bool drift_blocks(real dt) {
    const std::size_t n = m_store.size();
    if (!m_list.built_for(m_store)) {
      m_integrator.kick(m_store, 0.5 * dt, 0, n);
      m_integrator.drift(m_store, dt, 0, n);
      return true;
    }
    std::size_t beyond = 0;
#pragma omp parallel num_threads(m_threads) reduction(+ : beyond) if (m_threads > 1 && n >= parallel_drift_threshold)
    {
      const team_place place = this_team_place();
      const int t = place.thread, team = place.size;
      // By the blocks of the forces pass, even on fewer threads: the kick's lanes then start where
      // they start when that pass kicks a block, or drifts it ahead inside run() (with fused
      // multiply-adds, a particle's bits depend on whether it is in a lane group or the rest).
      for (int block = t; block < m_threads; block += team) {
        const std::size_t lo = block_begin(block), hi = block_begin(block + 1);
        for (std::size_t b = lo; b < hi; b += integrate_chunk) {
          const std::size_t e = std::min(hi, b + integrate_chunk);
          m_integrator.kick(m_store, 0.5 * dt, b, e);
          m_integrator.drift(m_store, dt, b, e);
          beyond += m_list.moved_beyond_half_skin(m_store, b, e);
        }
      }
    }
    return beyond > 0;
  }

  /// Each thread's packing ring (contact::packing_window) at least as large as the list's
  /// window span, in slots a power of 2: grown after a rebuild that needs more, never shrunk.
  void size_rings() {
    const std::size_t slots = std::bit_ceil(std::max<std::size_t>(m_list.window_span(), 64));
    if (slots <= m_ring_slots) return;
    m_ring_slots = slots;
    // x, y, z, r (4 reals) then r, v, 1/m, omega (8 reals) per slot: the second part starts on
    // a 64-byte line, as 4 x (at least 64) reals are a multiple of 8.
    for (auto& ring : m_rings) ring.assign(12 * slots, real(0));
  }

  /// Each thread's load ring (contact::load_ring) large enough for the pair kernel's windows
  /// (contact::pair_forces(): window_span() for a law in lane form, two chunks' windows for
  /// another), plus the lane_width particles a finish may hold back (finish_particles()); in
  /// lines a power of 2, grown after a rebuild that needs more, never shrunk. A ring that grows
  /// starts cleared: it grows only between steps, when every line has been finished.
  void size_load_rings() {
    std::size_t span = m_list.window_span();
    if constexpr (!contact::LaneContactLaw<contact_law>) {
      const auto& lo = m_list.window_lo;
      const auto& hi = m_list.window_hi;
      for (std::size_t c = 0; c < lo.size(); ++c)
        span = std::max<std::size_t>(span, hi[std::min(c + 1, hi.size() - 1)] - lo[c]);
    }
    const std::size_t slots = std::bit_ceil(std::max<std::size_t>(span + lane_width, 64));
    if (slots <= m_load_slots) return;
    m_load_slots = slots;
    for (auto& ring : m_load_rings) ring.assign(slots, contact::kernel_load{});
    for (auto& c : m_finish_columns) c.assign(7 * slots, real(0));
  }

  /// Wall times of compute_forces() [s]: the force hooks, and thread 0's second half kick and
  /// fault scan.
  struct force_times {
    double hooks = 0, kick = 0, scan = 0;
    bool drifted = false;        // every particle got the next step's half kick and drift
    bool drift_skipped = false;  // a fault scan found something: some did not
  };

  /// Gravity, the force hooks, then the contacts. The contact kernels read the store in place
  /// (contact::store_particles) and each thread adds into a ring of load lines of its own
  /// (contact::load_ring). As the pair kernel passes particles of its block, it hands them back
  /// (`on_final`): the thread adds their wall contacts, sets their force (gravity, or what the
  /// hooks left, plus the load) and, with `finish_step`, gives them the step's second half kick
  /// and scans them for faults (m_thread_scans, for check_faults()), while their lines are in
  /// L2. Particles another thread also adds to go to the thread's side buffer instead
  /// (m_loads); after a barrier each thread adds every buffer's share of those of its block in
  /// thread order, then kicks and scans them. A given thread count gives bitwise the same result,
  /// and the same as adding whole load buffers after the kernels.
  /// With `drift_ahead` (and `finish_step`), each particle then also gets the next step's half
  /// kick and drift (advance()).
  force_times compute_forces(bool finish_step = false, bool drift_ahead = false) {
    using clock = std::chrono::steady_clock;
    const std::size_t n = m_store.size();
    const real dt = m_params.time_step;
    // Hooks are user code: they run alone, after gravity and before the contacts.
    const bool hooks = !m_force_hooks.empty();
    force_times times;
    if (hooks) {
      apply_gravity(0, n);
      auto t = clock::now();
      for (std::size_t k = 0; k < m_force_hooks.size(); ++k) {
        m_force_hooks[k](*this);
        const auto t_next = clock::now();
        const double dt_hook = seconds_between(t, t_next);
        m_profile.hooks[k].seconds += dt_hook;
        times.hooks += dt_hook;
        t = t_next;
      }
    }

    const std::size_t np = m_planes.size(), nc = m_cylinders.size();
    for (auto& l : m_thread_plane_loads) l = {};
    for (auto& l : m_thread_cylinder_loads) l = {};
    const bool bounds = bounds_active();
    // Inside run(), with an integrator that kicks from columns, the particles the kernels finish
    // keep their forces out of the store: the next step overwrites them before anyone reads them.
    // (Not with hooks: they wrote the store's forces already, and the columns would only copy them.)
    const bool columns_ahead = finish_step && drift_ahead && !hooks && integrate::ColumnKickIntegrator<integrator>;
    // How the drift ahead tells whether a particle moved skin/2: from the bound on every
    // particle's move (move_bound_limit()) when it holds, else from the build positions.
    // With hooks, which may move particles, only the build positions (and no bound is kept).
    const ahead_mode ahead = !(finish_step && drift_ahead) ? ahead_mode::none
                             : hooks ? ahead_mode::exact_only
                             : m_move_bound_valid && m_move_bound + 2 * m_move_step < move_bound_limit()
                                 ? ahead_mode::bound
                                 : ahead_mode::exact;
    for (auto& slot : m_thread_times) slot.time = {};
    if constexpr (contact::packed_kernels) size_rings();
    size_load_rings();
#pragma omp parallel num_threads(m_threads) if (m_threads > 1)
    {
      const team_place place = this_team_place();
      const int t = place.thread, team = place.size;
      // Static blocks of rows: the same split for the same thread count. A team smaller than
      // asked (step() called inside the caller's own parallel region, a thread limit) still
      // does every block: thread t takes blocks t, t + team, ..., each into its own buffers, so
      // the result is the same bits as with a thread per block.
      const auto t_start = clock::now();
      // With the vector kernels, each thread's pair kernel packs the particles it reads into the
      // thread's own ring as it walks the list (after the hooks, which may move particles).
      contact::store_particles p(m_store);
      if constexpr (contact::packed_kernels) {
        real* ring = m_rings[static_cast<std::size_t>(t)].data();
        p.window = {ring, ring + 4 * m_ring_slots, m_ring_slots};
      }
      const contact::load_ring ring{m_load_rings[static_cast<std::size_t>(t)].data(), m_load_slots - 1};
      real* const columns = m_finish_columns[static_cast<std::size_t>(t)].data();
      // Thread t's columns, for pieces that start at particle `first` (at most m_load_slots).
      const auto thread_columns = [&](std::size_t first) {
        const std::size_t c = m_load_slots;
        return force_columns{columns, columns + c, columns + 2 * c, columns + 3 * c, columns + 4 * c, columns + 5 * c,
                             columns + 6 * c, first};
      };
      double kick_seconds = 0, scan_seconds = 0;
      for (int block = t; block < m_threads; block += team) {
        const auto k = static_cast<std::size_t>(block);
        const std::size_t lo = block_begin(block), hi = block_begin(block + 1);
        // (Plain names, not structured bindings: clang 14 does not capture those in lambdas.)
        const std::size_t touched_lo = m_touched[k].first, touched_hi = m_touched[k].second;
        const std::size_t ex_lo = m_exclusive[k].first, ex_hi = m_exclusive[k].second;
        if constexpr (contact::packed_kernels) {
          p.window.first = touched_lo;
          p.window.last = touched_hi;
        }
        contact::kernel_load* side = m_loads[k].data();
        contact::kernel_stats pair_stats, wall_stats;
        fault_scan scan;
        // Particles [touched_lo, finished) are done with: handed back by the pair kernel, their
        // walls added, finished or moved to the side buffer, their lines cleared.
        std::size_t finished = touched_lo;
        // The particles [a, b) (b - a at most the ring's lines, so that none shares a line with
        // a particle still open): their walls, then their forces.
        const auto finish_piece = [&](std::size_t a, std::size_t b) {
          // The walls after the pairs, wall after wall, as the loads were always summed.
          const std::size_t wa = std::max(a, lo), wb = std::min(b, hi);
          if (wa < wb) {
            for (std::size_t w = 0; w < np; ++w)
              contact::plane_forces(p, m_planes[w], m_materials, m_law, dt, m_plane_history[w].data(),
                                    rows_of(m_plane_near[w], wa, wb), ring, m_thread_plane_loads[k * np + w], wall_stats);
            for (std::size_t w = 0; w < nc; ++w)
              contact::cylinder_forces(p, m_cylinders[w], m_materials, m_law, dt, m_cylinder_history[w].data(),
                                       rows_of(m_cylinder_near[w], wa, wb), ring, m_thread_cylinder_loads[k * nc + w],
                                       wall_stats);
          }
          const auto to_side = [&](std::size_t from, std::size_t to) {
            for (std::size_t q = from; q < to; ++q) {
              side[q] = ring[q];
              ring[q] = {};
            }
          };
          const std::size_t ea = std::max(a, ex_lo), eb = std::min(b, ex_hi);
          if (ea >= eb) {
            to_side(a, b);
            return;
          }
          to_side(a, ea);
          to_side(eb, b);
          // Inside run() (drift_ahead), forces nobody reads in the store stay in the thread's
          // columns: the kicks read them from there.
          if (columns_ahead) {
            const force_columns out = thread_columns(ea);
            finish_particles(ring, ea, eb, hooks, out);
            kick_and_scan(ea, eb, bounds, ahead, scan, kick_seconds, scan_seconds, &out);
          } else {
            finish_particles(ring, ea, eb, hooks, store_columns());
            if (finish_step) kick_and_scan(ea, eb, bounds, ahead, scan, kick_seconds, scan_seconds);
          }
        };
        // Short of the end, bounds are whole groups of lane_width from the block's start
        // (update_touched()).
        const auto aligned = [&](std::size_t q) { return q >= touched_hi || q <= lo ? q : lo + (q - lo) / lane_width * lane_width; };
        const auto finish_below = [&](std::size_t bound) {
          bound = aligned(std::min(bound, touched_hi));
          while (finished < bound) {
            const std::size_t b = std::max(finished + 1, aligned(std::min(bound, finished + m_load_slots)));
            finish_piece(finished, b);
            finished = b;
          }
        };
        contact::pair_forces(p, m_list, m_materials, m_law, dt, lo, hi, ring, pair_stats, finish_below);
        finish_below(touched_hi);
        m_thread_stats[k] = pair_stats;
        m_thread_wall_stats[k] = wall_stats;
        m_thread_scans[k] = scan;
      }
      const auto t_kernels = clock::now();
      if (team > 1) {
#pragma omp barrier
      }
      const auto t_barrier = clock::now();
      // The particles of each block that other threads also add to, [lo, ex_lo) and [ex_hi, hi):
      // every buffer's share, in buffer order, added to gravity's (set here when no hook ran),
      // then with finish_step the second half kick and the fault scan, chunk by chunk, so that
      // the kick finds the forces, and the scan the velocities, it reads in L1.
      for (int block = t; block < m_threads; block += team) {
        const auto k = static_cast<std::size_t>(block);
        const std::size_t lo = block_begin(block), hi = block_begin(block + 1);
        const auto [ex_lo, ex_hi] = m_exclusive[k];
        fault_scan scan = m_thread_scans[k];
        for (const auto& [from, to] : {std::pair{lo, ex_lo}, std::pair{ex_hi, hi}})
          for (std::size_t b = from; b < to; b += integrate_chunk) {
            const std::size_t e = std::min(to, b + integrate_chunk);
            if (!hooks) apply_gravity(b, e);
            for (int j = 0; j < m_threads; ++j) add_loads(j, b, e);
            if (finish_step) kick_and_scan(b, e, bounds, ahead, scan, kick_seconds, scan_seconds);
          }
        m_thread_scans[k] = scan;
      }
      step_profile::thread_time& own = m_thread_times[static_cast<std::size_t>(t)].time;
      own.kernels = seconds_between(t_start, t_kernels);
      own.waiting = seconds_between(t_kernels, t_barrier);
      own.finishing = seconds_between(t_barrier, clock::now());
      if (t == 0) {
        times.kick = kick_seconds;
        times.scan = scan_seconds;
      }
    }
    // A step's contacts phase only (not the forces of prepare()), as step() counts `contacts`.
    for (int t = 0; finish_step && t < m_threads; ++t) {
      const step_profile::thread_time& own = m_thread_times[static_cast<std::size_t>(t)].time;
      step_profile::thread_time& sum = m_profile.threads[static_cast<std::size_t>(t)];
      sum.kernels += own.kernels;
      sum.waiting += own.waiting;
      sum.finishing += own.finishing;
    }
    if (ahead != ahead_mode::none) {
      std::size_t beyond = 0;
      real speed2 = 0, move2 = 0;
      for (const fault_scan& f : m_thread_scans) {
        beyond += f.drifted_beyond;
        speed2 = std::max(speed2, f.largest_speed2);
        move2 = std::max(move2, f.largest_move2);
        times.drift_skipped = times.drift_skipped || f.drift_skipped;
      }
      times.drifted = !times.drift_skipped;
      // The drift moved no particle by more than dt |v| and the rounding of its position.
      m_move_step = dt * std::sqrt(speed2) * (1 + 1e-12) + position_rounding();
      bool from_bound = ahead == ahead_mode::bound;
      if (from_bound && m_move_bound + m_move_step >= move_bound_limit()) {
        // The bound no longer proves it: the build positions decide, and give a new bound.
        const auto moves = exact_moves();
        beyond = moves.first;
        move2 = moves.second;
        from_bound = false;
      }
      m_move_bound = from_bound ? m_move_bound + m_move_step : std::sqrt(move2) * (1 + 1e-12) + position_rounding();
      m_drifted_beyond = beyond;
      m_move_bound_valid = !hooks;  // a hook may move particles before the next drift
    }
    m_pair_stats = {};
    m_wall_stats = {};
    for (int t = 0; t < m_threads; ++t) {
      m_pair_stats.merge(m_thread_stats[static_cast<std::size_t>(t)]);
      m_wall_stats.merge(m_thread_wall_stats[static_cast<std::size_t>(t)]);
    }
    for (std::size_t w = 0; w < np; ++w) {
      m_plane_loads[w] = {};
      for (int t = 0; t < m_threads; ++t) {
        const auto& l = m_thread_plane_loads[static_cast<std::size_t>(t) * np + w];
        m_plane_loads[w].force += l.force;
        m_plane_loads[w].torque += l.torque;
        m_plane_loads[w].normal_force += l.normal_force;
        m_plane_loads[w].contacts += l.contacts;
      }
    }
    for (std::size_t w = 0; w < nc; ++w) {
      m_cylinder_loads[w] = {};
      for (int t = 0; t < m_threads; ++t) {
        const auto& l = m_thread_cylinder_loads[static_cast<std::size_t>(t) * nc + w];
        m_cylinder_loads[w].force += l.force;
        m_cylinder_loads[w].torque += l.torque;
        m_cylinder_loads[w].normal_force += l.normal_force;
        m_cylinder_loads[w].contacts += l.contacts;
      }
    }
    return times;
  }

  /// "particle A and particle B" (user ids, the smaller first: which of the two owns the
  /// neighbour-list entry is not the user's business) or "particle A and a wall".
  [[nodiscard]] std::string worst_contact_text(const contact::kernel_stats& w, bool pair) const {
    const particle_id a = m_store.id[w.worst_i];
    if (!pair) return "particle " + std::to_string(a) + " and a wall";
    const particle_id b = m_store.id[w.worst_j];
    return "particle " + std::to_string(std::min(a, b)) + " and particle " + std::to_string(std::max(a, b));
  }

  void check_faults() const {
    const bool pair = m_pair_stats.worst_overlap_ratio >= m_wall_stats.worst_overlap_ratio;
    const contact::kernel_stats& w = pair ? m_pair_stats : m_wall_stats;
    if (w.worst_overlap_ratio > m_params.max_overlap)
      throw instability_error("granulartriax::simulation: at step " + std::to_string(m_step) + " (t = " +
                              std::to_string(m_time) + " s) " + worst_contact_text(w, pair) + " overlap by " + std::to_string(w.worst_overlap_ratio) +
                              " of the smaller radius, above max_overlap = " + std::to_string(m_params.max_overlap) +
                              "; a time step too large or a velocity that exploded does this, and so does a load that the"
                              " contact's stiffness carries only at a larger overlap (a soft particle pinched against a fixed one)");
    fault_scan found;
    for (const fault_scan& f : m_thread_scans) {
      found.non_finite_bits |= f.non_finite_bits;
      found.beyond += f.beyond;
    }
    if (found.beyond > 0) throw_out_of_bounds();
    if (found.non_finite_bits != 0)
      for (std::size_t i = 0; i < m_store.size(); ++i)
        if (!m_store.position(i).allFinite() || !m_store.velocity(i).allFinite() || !m_store.angular_velocity(i).allFinite())
          throw instability_error("granulartriax::simulation: at step " + std::to_string(m_step) +
                                  " particle " + std::to_string(m_store.id[i]) +
                                  " has a non-finite position or velocity");
  }

  /// What the fault scan of a block found: the OR of the bit patterns of x - x over positions,
  /// velocities and spins (zero only if every value is finite), and how many particles are beyond
  /// the domain or max_speed.
  struct fault_scan {
    std::uint64_t non_finite_bits = 0;
    std::size_t beyond = 0;
    // With a drift ahead (advance()): the particles that then stood skin/2 or more from where
    // the list was built, and whether a fault kept some from drifting.
    std::size_t drifted_beyond = 0;
    bool drift_skipped = false;
    // ... the largest |v|^2 after the drift's kick [m^2/s^2], and with ahead_mode::exact the
    // largest squared move since the list was built [m^2].
    real largest_speed2 = 0, largest_move2 = 0;
  };

  /// Whether a step drifts ahead (advance()), and how it then tells that a particle moved skin/2:
  /// `exact` from the list's build positions, as drift_blocks() does; `bound` from a bound on
  /// every particle's move since the build (m_move_bound), which grows by dt max |v| a step, and
  /// needs no build positions while it stays below move_bound_limit(); `exact_only` as `exact`
  /// without keeping the bound (force hooks, which may move particles, ran). Each gives the same
  /// answer: the bound only ever proves that none moved.
  enum class ahead_mode { none, exact_only, exact, bound };

  /// Whether a domain bound or max_speed is set (simulation_params).
  [[nodiscard]] bool bounds_active() const {
    return m_params.domain_min.array().isFinite().any() || m_params.domain_max.array().isFinite().any() ||
           std::isfinite(m_params.max_speed);
  }

  /// The fault scan of particles [begin, end): loops without a branch, which the compiler
  /// vectorises; the culprit is looked up (check_faults()) only when they found one.
  [[nodiscard]] fault_scan scan_faults(std::size_t begin, std::size_t end, bool bounds) const {
    fault_scan f;
    if (bounds) {
      const vec3 lo = m_params.domain_min, hi = m_params.domain_max;
      const real v2 = m_params.max_speed * m_params.max_speed;
      const real *x = m_store.position.x.data(), *y = m_store.position.y.data(), *z = m_store.position.z.data();
      const real *vx = m_store.velocity.x.data(), *vy = m_store.velocity.y.data(), *vz = m_store.velocity.z.data();
      std::size_t beyond = 0;
      for (std::size_t i = begin; i < end; ++i)
        // Integer ORs, not ||: no branch, so the loop vectorises.
        beyond += static_cast<std::size_t>(int(x[i] < lo.x()) | int(x[i] > hi.x()) | int(y[i] < lo.y()) |
                                           int(y[i] > hi.y()) | int(z[i] < lo.z()) | int(z[i] > hi.z()) |
                                           int(vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i] > v2));
      f.beyond = beyond;
    }
    if (m_params.check_finite) {
      // x - x is +0 for a finite x and NaN otherwise.
      const real* v[9] = {m_store.position.x.data(), m_store.position.y.data(), m_store.position.z.data(),
                          m_store.velocity.x.data(), m_store.velocity.y.data(), m_store.velocity.z.data(),
                          m_store.angular_velocity.x.data(), m_store.angular_velocity.y.data(),
                          m_store.angular_velocity.z.data()};
      std::uint64_t bits = 0;
      for (std::size_t i = begin; i < end; ++i)
        for (const real* a : v) bits |= std::bit_cast<std::uint64_t>(a[i] - a[i]);
      f.non_finite_bits = bits;
    }
    return f;
  }

  /// The step's second half kick of particles [begin, end), whose forces are final, then their
  /// fault scan, added to `scan`; with `drift_ahead`, if the scan found nothing, the next step's
  /// half kick and drift, which drift_blocks() would do, and the count of those that moved
  /// skin/2. The wall time of the kicks added to `kick_seconds`, of the scan to `scan_seconds`
  /// [s].
  void kick_and_scan(std::size_t begin, std::size_t end, bool bounds, ahead_mode ahead, fault_scan& scan,
                     double& kick_seconds, double& scan_seconds, const force_columns* columns = nullptr) {
    using clock = std::chrono::steady_clock;
    const real dt = m_params.time_step;
    const auto t_loads = clock::now();
    kick(0.5 * dt, begin, end, columns);
    const auto t_kick = clock::now();
    const fault_scan found = scan_faults(begin, end, bounds);
    scan.non_finite_bits |= found.non_finite_bits;
    scan.beyond += found.beyond;
    const auto t_scan = clock::now();
    kick_seconds += seconds_between(t_loads, t_kick);
    scan_seconds += seconds_between(t_kick, t_scan);
    if (ahead == ahead_mode::none) return;
    // A particle the scan caught keeps this step's state, for check_faults() to name it.
    if (found.non_finite_bits != 0 || found.beyond != 0) {
      scan.drift_skipped = true;
      if (columns) copy_to_store(*columns, begin, end);  // the step's forces, as step() leaves them
      return;
    }
    kick(0.5 * dt, begin, end, columns);
    m_integrator.drift(m_store, dt, begin, end);
    if (ahead != ahead_mode::exact_only) scan.largest_speed2 = std::max(scan.largest_speed2, largest_speed2(begin, end));
    if (ahead != ahead_mode::bound) scan.drifted_beyond += m_list.moved_beyond_half_skin(m_store, begin, end);
    if (ahead == ahead_mode::exact)
      scan.largest_move2 = std::max(scan.largest_move2, m_list.largest_move2(m_store, begin, end));
    kick_seconds += seconds_between(t_scan, clock::now());
  }

  /// The largest |v|^2 [m^2/s^2] of particles [begin, end).
  [[nodiscard]] real largest_speed2(std::size_t begin, std::size_t end) const {
    return largest_norm2(m_store.velocity.x.data(), m_store.velocity.y.data(), m_store.velocity.z.data(), nullptr,
                         nullptr, nullptr, begin, end);
  }

  /// How far below skin/2 the bound on every particle's move since the list was built must stay
  /// to prove that none moved skin/2 [m]: 1 % below, far more than the rounding of the squared
  /// distances the build positions would give (a few units in the last place).
  [[nodiscard]] real move_bound_limit() const { return 0.99 * 0.5 * m_skin; }

  /// What a drift's rounding may add to a particle's move, beyond dt |v| [m]: a few units in the
  /// last place of its coordinates (at most the largest at the build plus skin/2), with room.
  [[nodiscard]] real position_rounding() const { return 1e-14 * (m_list.largest_coordinate() + m_skin); }

  /// Over the whole store, from the build positions: how many particles moved more than skin/2,
  /// and the largest squared move [m^2]; by blocks, as drift_blocks() splits the store.
  [[nodiscard]] std::pair<std::size_t, real> exact_moves() const {
    const std::size_t n = m_store.size();
    std::size_t beyond = 0;
    real move2 = 0;
#pragma omp parallel num_threads(m_threads) reduction(+ : beyond) reduction(max : move2) if (m_threads > 1 && n >= parallel_drift_threshold)
    {
      const team_place place = this_team_place();
      const int t = place.thread, threads = place.size;
      for (int block = t; block < m_threads; block += threads) {
        const std::size_t lo = block_begin(block), hi = block_begin(block + 1);
        beyond += m_list.moved_beyond_half_skin(m_store, lo, hi);
        move2 = std::max(move2, m_list.largest_move2(m_store, lo, hi));
      }
    }
    return {beyond, move2};
  }

  /// The integrator's half kick by h of particles [begin, end), from the store's forces or from
  /// `columns`.
  void kick(real h, std::size_t begin, std::size_t end, const force_columns* columns) {
    if constexpr (integrate::ColumnKickIntegrator<integrator>) {
      if (columns) {
        m_integrator.kick(m_store, h, begin, end, columns->from(begin));
        return;
      }
    }
    m_integrator.kick(m_store, h, begin, end);
  }

  /// Particles [begin, end)'s forces and torques from `columns` into the store.
  void copy_to_store(const force_columns& c, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const std::size_t k = i - c.first;
      m_store.force.x[i] = c.fx[k];
      m_store.force.y[i] = c.fy[k];
      m_store.force.z[i] = c.fz[k];
      m_store.torque.x[i] = c.tx[k];
      m_store.torque.y[i] = c.ty[k];
      m_store.torque.z[i] = c.tz[k];
      m_store.rolling_torque[i] = c.rolling[k];
    }
  }

  /// Throws for the first particle beyond the domain or max_speed (the scan counted one).
  void throw_out_of_bounds() const {
    const vec3 lo = m_params.domain_min, hi = m_params.domain_max;
    const real v2 = m_params.max_speed * m_params.max_speed;
    for (std::size_t i = 0; i < m_store.size(); ++i) {
      const vec3 p = m_store.position(i), v = m_store.velocity(i);
      const std::string at = "granulartriax::simulation: at step " + std::to_string(m_step) + " (t = " +
                             std::to_string(m_time) + " s) particle " + std::to_string(m_store.id[i]);
      if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any())
        throw instability_error(at + " left the domain: at (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) +
                                ", " + std::to_string(p.z()) + ") m");
      if (v.squaredNorm() > v2)
        throw instability_error(at + " moves at " + std::to_string(v.norm()) + " m/s, above max_speed = " +
                                std::to_string(m_params.max_speed) + " m/s: the velocities exploded (time step too large?)");
    }
  }

  material::material_table m_materials;
  simulation_params m_params;
  contact_law m_law;
  integrator m_integrator;
  storage::particle_store m_store;
  neighbour::verlet_list m_list;
  std::vector<geometry::plane_wall> m_planes;
  std::vector<geometry::cylinder_wall> m_cylinders;
  std::vector<geometry::wall_load> m_plane_loads, m_cylinder_loads;
  std::vector<std::vector<real>> m_plane_history, m_cylinder_history;
  // Each wall's list: the particles that may touch it until the next build_wall_lists(), and the
  // walls as they were then.
  std::vector<std::vector<index_t>> m_plane_near, m_cylinder_near;
  struct plane_at_build {
    vec3 point, normal;
  };
  struct cylinder_at_build {
    real centre_x, centre_y, radius;
    geometry::cylinder_side side;
  };
  std::vector<plane_at_build> m_planes_at_build;
  std::vector<cylinder_at_build> m_cylinders_at_build;
  std::vector<force_hook> m_force_hooks;
  std::vector<permute_hook> m_permute_hooks;
  std::vector<std::pair<std::size_t, observer>> m_observers;
  step_profile m_profile;

  bool m_prepared = false;
  // The last step did the next one's half kick and drift (advance()); how many particles then
  // stood skin/2 or more from where the list was built.
  bool m_drifted = false;
  std::size_t m_drifted_beyond = 0;
  // A bound on how far any particle moved since the list was built [m], valid when nothing but
  // the drift moved them since it was computed (ahead_mode::bound), and the last drift's
  // contribution to it [m].
  bool m_move_bound_valid = false;
  real m_peak_overlap = 0;  // peak_overlap_ratio()
  real m_move_bound = 0, m_move_step = 0;
  real m_skin = 0;
  real m_time = 0;
  std::size_t m_step = 0;
  std::size_t m_rebuilds_since_sort = 0;
  int m_threads = 1;
  std::vector<storage::aligned_vector<contact::kernel_load>> m_loads;  // per thread: what it adds to particles another also adds to
  // Each thread's ring of particles packed for the vector kernels (contact::packing_window, in
  // builds with contact::packed_kernels), m_ring_slots slots each.
  std::vector<storage::aligned_vector<real>> m_rings;
  std::size_t m_ring_slots = 0;
  // Each thread's load ring (contact::load_ring), m_load_slots lines each.
  std::vector<storage::aligned_vector<contact::kernel_load>> m_load_rings;
  std::size_t m_load_slots = 0;
  // Each thread's forces, torques and rolling torques of a piece it finishes inside run()
  // (force_columns), 7 columns of m_load_slots reals.
  std::vector<storage::aligned_vector<real>> m_finish_columns;
  std::vector<std::pair<std::size_t, std::size_t>> m_touched;         // [lo, hi) each thread writes to
  std::vector<std::pair<std::size_t, std::size_t>> m_exclusive;       // each block's particles only its thread writes to
  std::vector<contact::kernel_stats> m_thread_stats, m_thread_wall_stats;
  std::vector<fault_scan> m_thread_scans;                             // each thread's block, last step
  // Each thread's times in the contacts phase, on a cache line of its own (summed every step).
  struct alignas(64) padded_thread_time {
    step_profile::thread_time time;
  };
  std::vector<padded_thread_time> m_thread_times;
  std::vector<geometry::wall_load> m_thread_plane_loads, m_thread_cylinder_loads;
  contact::kernel_stats m_pair_stats, m_wall_stats;
  std::vector<std::size_t> m_sort_keys, m_sort_count;
  std::vector<index_t> m_sort_order;  // the re-sort's first pass
  std::vector<index_t> m_permutation;
  std::vector<unsigned char> m_scratch;
  std::vector<real> m_history_scratch;
  std::vector<std::string> m_warnings;  // what prepare() found worth saying, each once
};

} // namespace granulartriax::simulation
