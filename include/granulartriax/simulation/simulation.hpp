// SPDX-License-Identifier: MIT
// simulation<Policies>: owns the state and the policies and runs the DEM step, top down in
// advance(); its parts each own one job: the walls (wall_set), the split over threads
// (thread_plan), the force pass's buffers (force_buffers) and its code (detail/force_pass.hpp),
// the drift ahead (drift_ahead), the fault check, the time-step check and the spatial re-sort.
#pragma once

#include <granulartriax/contact/concepts.hpp>
#include <granulartriax/contact/pair_forces.hpp>
#include <granulartriax/contact/pair_history.hpp>
#include <granulartriax/core/assert.hpp>
#include <granulartriax/core/binary_stream.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/geometry/walls.hpp>
#include <granulartriax/integrate/concepts.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/neighbour/concepts.hpp>
#include <granulartriax/neighbour/verlet_list.hpp>
#include <granulartriax/simulation/contact_forces.hpp>
#include <granulartriax/simulation/diagnostics.hpp>
#include <granulartriax/simulation/drift_ahead.hpp>
#include <granulartriax/simulation/fault_check.hpp>
#include <granulartriax/simulation/force_buffers.hpp>
#include <granulartriax/simulation/params.hpp>
#include <granulartriax/simulation/policies.hpp>
#include <granulartriax/simulation/spatial_sort.hpp>
#include <granulartriax/simulation/step_profile.hpp>
#include <granulartriax/simulation/thread_plan.hpp>
#include <granulartriax/simulation/time_step_check.hpp>
#include <granulartriax/simulation/wall_set.hpp>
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
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace granulartriax::simulation {

/// A DEM simulation of spheres and walls, assembled from a policy bundle.
/// \tparam Policies a bundle with `contact_law` (a contact::ContactLaw), `integrator` (an
///         integrate::Integrator) and `neighbour_list` (a neighbour::NeighbourList); see
///         default_policies.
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
  using neighbour_list = typename Policies::neighbour_list;
  static_assert(contact::ContactLaw<contact_law>,
                "simulation: Policies::contact_law must model granulartriax::contact::ContactLaw");
  static_assert(integrate::Integrator<integrator>,
                "simulation: Policies::integrator must model granulartriax::integrate::Integrator");
  static_assert(neighbour::NeighbourList<neighbour_list>,
                "simulation: Policies::neighbour_list must model granulartriax::neighbour::NeighbourList");
  static constexpr std::size_t history_size = contact_law::history_size;
  /// Below this many particles the half kick and the drift that open a step run on one thread
  /// (simulation/drift_ahead.hpp).
  static constexpr std::size_t parallel_drift_threshold = granulartriax::simulation::parallel_drift_threshold;

  /// Called every step after gravity, before the contacts: adds body forces to the store.
  using force_hook = std::function<void(simulation&)>;
  /// Called after a step when step_count() is a multiple of its interval.
  using observer = std::function<void(const simulation&)>;
  /// Called after the store was re-sorted with the permutation new_to_old, so that state kept by
  /// index elsewhere (bonds, tied particles) can follow.
  using permute_hook = std::function<void(const std::vector<index_t>& new_to_old)>;

  simulation(material::material_table materials, simulation_params params, contact_law law = {},
             integrator integ = {})
      : m_materials(std::move(materials)), m_params(std::move(params)), m_law(std::move(law)),
        m_integrator(std::move(integ)) {
    if (!(m_params.time_step > 0) || !std::isfinite(m_params.time_step))
      throw config_error("granulartriax::simulation: time_step must be positive, got " +
                         std::to_string(m_params.time_step) + " s");
    if (m_params.skin < 0)
      throw config_error("granulartriax::simulation: skin must be >= 0, got " +
                         std::to_string(m_params.skin) + " m");
    if (!(m_params.max_time_step_fraction > 0))
      throw config_error("granulartriax::simulation: max_time_step_fraction must be positive");
    for (int a = 0; a < 3; ++a)
      if (!(m_params.domain_min[a] < m_params.domain_max[a]))
        throw config_error(
            "granulartriax::simulation: domain_min must lie below domain_max on every axis, got " +
            std::to_string(m_params.domain_min[a]) + " and " + std::to_string(m_params.domain_max[a]) +
            " m on axis " + std::to_string(a));
    if (!(m_params.max_speed > 0))
      throw config_error("granulartriax::simulation: max_speed must be positive, got " +
                         std::to_string(m_params.max_speed) + " m/s");
  }

  [[nodiscard]] storage::particle_store& particles() noexcept { return m_store; }
  [[nodiscard]] const storage::particle_store& particles() const noexcept { return m_store; }
  [[nodiscard]] const material::material_table& materials() const noexcept { return m_materials; }
  /// Replaces the contact properties of the material pair (a, b) from the next step on
  /// (material_table::set_pair; the kernels read the table every step): a pour with lowered
  /// friction restores Table 1 this way. Not part of save_state(): like a hook, whoever changes
  /// them changes them again before load_state().
  void set_pair_properties(material::material_id a, material::material_id b,
                           const material::pair_properties& p) {
    m_materials.set_pair(a, b, p);
  }
  [[nodiscard]] const simulation_params& params() const noexcept { return m_params; }
  [[nodiscard]] const contact_law& law() const noexcept { return m_law; }
  [[nodiscard]] const neighbour_list& neighbours() const noexcept { return m_list; }
  /// The contact history of the pairs of neighbours(), history_size reals per entry, laid out as
  /// its entries.
  [[nodiscard]] const contact::pair_history& contact_history() const noexcept { return m_pair_history; }

  /// Adds a particle (before or between runs; the neighbour list is rebuilt).
  index_t add_particle(const storage::particle_init& p) {
    m_prepared = false;
    return m_store.add(p, m_materials);
  }

  std::size_t add_plane(geometry::plane_wall w) {
    geometry::validate(w);
    check_material(w.material, "plane_wall '" + w.name + "'");
    m_walls.add_plane(std::move(w));
    m_prepared = false;
    return m_walls.planes() - 1;
  }
  std::size_t add_cylinder(geometry::cylinder_wall w) {
    geometry::validate(w);
    check_material(w.material, "cylinder_wall '" + w.name + "'");
    m_walls.add_cylinder(std::move(w));
    m_prepared = false;
    return m_walls.cylinders() - 1;
  }
  /// Removes every cylinder (the mould is taken away before the membrane is built).
  void remove_cylinders() { m_walls.remove_cylinders(); }
  [[nodiscard]] geometry::plane_wall& plane(std::size_t k) { return m_walls.plane(k); }
  [[nodiscard]] geometry::cylinder_wall& cylinder(std::size_t k) { return m_walls.cylinder(k); }
  [[nodiscard]] const geometry::plane_wall& plane(std::size_t k) const { return m_walls.plane(k); }
  [[nodiscard]] const geometry::cylinder_wall& cylinder(std::size_t k) const { return m_walls.cylinder(k); }
  [[nodiscard]] std::size_t planes() const noexcept { return m_walls.planes(); }
  [[nodiscard]] std::size_t cylinders() const noexcept { return m_walls.cylinders(); }
  /// The particles (store slots, ascending) that the wall kernels test against plane k or
  /// cylinder k: those near it when its list was last built (simulation_params::wall_lists).
  [[nodiscard]] std::span<const index_t> near_plane(std::size_t k) const { return m_walls.near_plane(k); }
  [[nodiscard]] std::span<const index_t> near_cylinder(std::size_t k) const {
    return m_walls.near_cylinder(k);
  }
  /// Force and torque the particles exerted on plane k during the last force evaluation.
  [[nodiscard]] const geometry::wall_load& plane_load(std::size_t k) const { return m_walls.plane_load(k); }
  [[nodiscard]] const geometry::wall_load& cylinder_load(std::size_t k) const {
    return m_walls.cylinder_load(k);
  }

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
  [[nodiscard]] int threads() const noexcept { return m_plan.threads(); }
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
  /// (simulation/time_step_check.hpp) [-].
  static constexpr real restitution_warning_fraction =
      granulartriax::simulation::restitution_warning_fraction;
  /// What prepare() found questionable but not wrong, each once, in the order found: today, a time
  /// step above restitution_warning_fraction of the Rayleigh step.
  [[nodiscard]] const std::vector<std::string>& warnings() const noexcept { return m_warnings; }

  /// Validates the set-up and evaluates the forces at the current time: throws config_error on a
  /// time step above the stability limit or on particles overlapping too much. Called by the
  /// first step(); call it yourself to see the initial forces.
  void prepare() {
    check_time_step(m_store, m_materials, m_params, m_warnings);
    m_skin = m_params.skin > 0 ? m_params.skin : 0.3 * smallest_radius();
    m_list = neighbour_list(m_skin);
    m_list.build(m_store);
    m_pair_history = contact::pair_history(history_size);
    m_pair_history.follow(m_list);
    m_rebuilds_since_sort = 0;
    m_walls.reset_histories(m_store.size());
    allocate_work_buffers();
    build_wall_lists();
    compute_forces();
    if (m_pair_stats.worst_overlap_ratio > m_params.max_initial_overlap ||
        m_wall_stats.worst_overlap_ratio > m_params.max_initial_overlap) {
      const bool pair = m_pair_stats.worst_overlap_ratio >= m_wall_stats.worst_overlap_ratio;
      const contact::kernel_stats& w = pair ? m_pair_stats : m_wall_stats;
      throw config_error("granulartriax::simulation: " + worst_contact_text(m_store, w, pair) +
                         " overlap by " + std::to_string(w.worst_overlap_ratio) +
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
    m_profile.threads.assign(static_cast<std::size_t>(m_plan.threads()), {});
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
  /// contact histories and loads, the neighbour list with the contact history of its pairs,
  /// time, step and the re-sort counter. Hooks and observers are code, not state: whoever
  /// installed them installs them again before load_state() (in the same order, for bitwise
  /// identity).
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
    m_walls.save(w);
    w.put(m_pair_stats);
    w.put(m_wall_stats);
    // Not prepared (particles or walls added since): the next step builds the list afresh.
    if (m_prepared) m_pair_history.save(w, m_list);
  }

  /// Replaces the state by what save_state() wrote; the next step() continues exactly as the
  /// saved run would have (bitwise, for the same thread count and the same hooks). The
  /// simulation must have been made with the same materials and time step. Throws io_error
  /// naming the field on a stream that does not fit.
  void load_state(binary_reader& r) {
    m_ahead.drifted = false;
    m_ahead.bound_valid = false;
    r.expect_tag("SIMU");
    const real dt = r.get<real>("time step");
    if (std::bit_cast<std::uint64_t>(dt) != std::bit_cast<std::uint64_t>(m_params.time_step))
      r.fail("time step", "the checkpoint was made with dt = " + format_real(dt) +
                              " s, this simulation has " + format_real(m_params.time_step) + " s");
    const auto materials = r.get<std::uint64_t>("material count");
    if (materials != m_materials.size())
      r.fail("material count", "the checkpoint has " + std::to_string(materials) +
                                   " materials, this simulation " + std::to_string(m_materials.size()));
    const real time = r.get<real>("time");
    const auto step = static_cast<std::size_t>(r.get<std::uint64_t>("step"));
    const auto since_sort = static_cast<std::size_t>(r.get<std::uint64_t>("rebuilds since re-sort"));
    const real skin = r.get<real>("skin");
    const auto prepared = r.get<std::uint8_t>("prepared");
    if (prepared > 1) r.fail("prepared", "neither 0 nor 1");
    storage::particle_store store;
    store.load(r, m_materials.size());
    const std::size_t wall_history = prepared ? store.size() * history_size : binary_reader::npos;
    wall_set walls = wall_set::load(r, history_size, wall_history, m_materials.size());
    const auto pair_stats = r.get<contact::kernel_stats>("pair statistics");
    const auto wall_stats = r.get<contact::kernel_stats>("wall statistics");
    neighbour_list list(skin);
    contact::pair_history history(history_size);
    if (prepared) history.load(r, store, list);
    // Everything read and checked: now replace the state.
    m_store = std::move(store);
    m_walls = std::move(walls);
    m_pair_stats = pair_stats;
    m_wall_stats = wall_stats;
    m_list = std::move(list);
    m_pair_history = std::move(history);
    m_time = time;
    m_step = step;
    m_rebuilds_since_sort = since_sort;
    m_skin = skin;
    m_prepared = false;
    m_warnings.clear();
    if (prepared == 1) {
      // The warnings the saved run's prepare() gave (it passed its checks).
      check_time_step(m_store, m_materials, m_params, m_warnings);
      allocate_work_buffers();
      build_wall_lists();
      m_prepared = true;
    }
  }

  /// Smallest Rayleigh step over the particles [s] (integrate::rayleigh_time_step).
  [[nodiscard]] real rayleigh_time_step() const {
    return granulartriax::simulation::rayleigh_time_step(m_store, m_materials);
  }

private:
  /// One time step, top down: the half kick and the drift (unless the step before did them),
  /// the walls move, the neighbour list (and the walls' lists) rebuilt where particles or walls
  /// moved skin/2, the force pass (gravity, hooks, pair and wall contacts, with each particle's
  /// second half kick and fault scan as its forces are final), the fault check, the observers.
  /// With `next_follows` (run(), run_until()) another step comes right after this one, with
  /// nothing in between that looks at the particles: the force pass then gives each particle,
  /// after its second half kick and fault scan, the next step's half kick and drift as well,
  /// while its lines are in cache, and counts the particles that moved skin/2 (drift_ahead). The
  /// next step skips its drift pass. The arithmetic per particle is the same, so the bits are
  /// those of step() after step(). Not when an observer is due at the end of this step. On a
  /// fault the step throws as step() does; the particles whose forces were finished by then
  /// already stand at the next step's positions.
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
    bool moved;
    if (m_ahead.drifted) {
      moved = m_ahead.beyond > 0;
      m_ahead.drifted = false;
      ++m_profile.drifted_ahead;
    } else {
      moved = drift_blocks(dt);
      m_ahead.bound_valid = false;  // the caller may have moved particles since the last step
    }
    m_walls.move(dt);
    const auto t1 = clock::now();
    if (moved) {
      rebuild();
      m_ahead.bound = 0;  // the list's build positions are the positions now
      m_ahead.bound_valid = true;
    } else if (m_walls.moved_since_lists(0.5 * m_skin))
      build_wall_lists();
    const auto t2 = clock::now();
    // The forces, then each thread's second half kick and fault scan of its own block, and with
    // `next_follows` the next step's half kick and drift when no observer looks at the step's
    // end; the times of those come from thread 0.
    bool observed = false;
    for (const auto& [every, o] : m_observers) observed = observed || (m_step + 1) % every == 0;
    const force_times f = compute_forces(true, next_follows && !observed && m_list.built_for(m_store));
    const auto t3 = clock::now();
    ++m_step;
    m_time += dt;
    check_faults(m_store, m_params, m_pair_stats, m_wall_stats, m_buffers.scans, m_step, m_time);
    // A fault scan that found something skipped the drift ahead, and check_faults() threw.
    GRANULARTRIAX_ASSERT(!f.drift_skipped, "a step drifted only part of the store ahead without a fault");
    m_ahead.drifted = f.drifted;
    m_peak_overlap = std::max(m_peak_overlap,
                              std::max(m_pair_stats.worst_overlap_ratio, m_wall_stats.worst_overlap_ratio));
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
    m_plan.plan(m_params.threads, m_store.size());
    const int threads = m_plan.threads();
    m_buffers.allocate(threads, m_store.size());
    m_plan.update(m_list, m_store.size());
    // The profile keeps what earlier thread counts measured; a new thread starts at zero.
    if (m_profile.threads.size() < static_cast<std::size_t>(threads))
      m_profile.threads.resize(static_cast<std::size_t>(threads));
    m_walls.allocate(threads, m_store.size());
  }

  static std::string format_real(real v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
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

  /// The neighbour list built again, after a spatial re-sort every resort_interval rebuilds; the
  /// contact history, the thread plan and the walls' lists follow.
  void rebuild() {
    if (m_params.resort_interval > 0 && ++m_rebuilds_since_sort >= m_params.resort_interval) {
      m_rebuilds_since_sort = 0;
      resort();
      m_list.build(m_store);
      m_pair_history.follow(m_list, &m_sort.permutation());
    } else {
      m_list.build(m_store);
      m_pair_history.follow(m_list);
    }
    m_plan.update(m_list, m_store.size());
    build_wall_lists();
  }

  /// Gap between a particle's surface and a wall's beyond which the particle is left out of the
  /// wall's list [m]: it cannot touch the wall before the list is built again. Since the build,
  /// a particle moved at most a skin (skin/2 since the neighbour list's build, which came no
  /// later, and skin/2 from there to the wall list's build); the wall at most skin/2
  /// (wall_set::moved_since_lists()).
  [[nodiscard]] real wall_list_margin() const { return 2 * m_skin; }

  /// Every wall's list of the particles near it; every particle when wall_lists is false.
  void build_wall_lists() {
    m_walls.build_lists(m_store,
                        m_params.wall_lists ? wall_list_margin() : std::numeric_limits<real>::infinity());
  }

  /// Re-sorts the store by cell of the grid built at the last rebuild (spatial_sort), so that
  /// neighbours sit close in memory; wall histories and hooks follow the permutation.
  void resort() {
    const std::vector<index_t>& new_to_old = m_sort.order(m_list.grid(), m_store.size());
    m_store.permute(new_to_old, m_scratch);
    m_walls.permute_histories(new_to_old, m_history_scratch);
    for (auto& hook : m_permute_hooks) hook(new_to_old);
  }

  // The force pass (simulation/detail/force_pass.hpp).
  bool drift_blocks(real dt);
  force_times compute_forces(bool finish_step = false, bool drift_ahead = false);
  [[nodiscard]] force_columns store_columns();
  void apply_gravity(std::size_t begin, std::size_t end, const force_columns& out);
  void apply_gravity(std::size_t begin, std::size_t end) { apply_gravity(begin, end, store_columns()); }
  void add_loads(int b, std::size_t lo, std::size_t hi);
  void finish_particles(const contact::load_ring& ring, std::size_t begin, std::size_t end, bool hooks,
                        const force_columns& out);
  void kick_and_scan(std::size_t begin, std::size_t end, bool bounds, ahead_mode ahead, fault_scan& scan,
                     double& kick_seconds, double& scan_seconds, const force_columns* columns = nullptr);
  void kick(real h, std::size_t begin, std::size_t end, const force_columns* columns);
  void copy_to_store(const force_columns& c, std::size_t begin, std::size_t end);

  material::material_table m_materials;
  simulation_params m_params;
  contact_law m_law;
  integrator m_integrator;
  storage::particle_store m_store;
  neighbour_list m_list;
  contact::pair_history m_pair_history{history_size};  // the contact history of m_list's pairs
  wall_set m_walls{history_size};
  thread_plan m_plan;
  force_buffers m_buffers;
  drift_ahead m_ahead;
  spatial_sort m_sort;
  std::vector<force_hook> m_force_hooks;
  std::vector<permute_hook> m_permute_hooks;
  std::vector<std::pair<std::size_t, observer>> m_observers;
  step_profile m_profile;
  contact::kernel_stats m_pair_stats, m_wall_stats;

  bool m_prepared = false;
  real m_peak_overlap = 0;  // peak_overlap_ratio()
  real m_skin = 0;
  real m_time = 0;
  std::size_t m_step = 0;
  std::size_t m_rebuilds_since_sort = 0;
  std::vector<unsigned char> m_scratch;  // the store's re-sort
  std::vector<real> m_history_scratch;   // the wall histories' re-sort
  std::vector<std::string> m_warnings;   // what prepare() found worth saying, each once
};

}  // namespace granulartriax::simulation

#include <granulartriax/simulation/detail/force_pass.hpp>
