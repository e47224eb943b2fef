// SPDX-License-Identifier: MIT
// wall_set: a simulation's planes and cylinders, with each wall's contact history, load, list of
// the particles near it and the per-thread loads the force pass sums.
#pragma once

#include <granulartriax/core/binary_stream.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/geometry/walls.hpp>
#include <granulartriax/material/material.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace granulartriax::simulation {

/// The walls of a simulation and what is kept per wall. A wall's contact history holds
/// history_size reals per particle slot; its list names the particles (slots, ascending) that may
/// touch it until the list is built again (build_lists()).
class wall_set {
public:
  explicit wall_set(std::size_t history_size) : m_history_size(history_size) {}

  void add_plane(geometry::plane_wall w) {
    m_planes.push_back(std::move(w));
    m_plane_loads.emplace_back();
    m_plane_history.emplace_back();
  }
  void add_cylinder(geometry::cylinder_wall w) {
    m_cylinders.push_back(std::move(w));
    m_cylinder_loads.emplace_back();
    m_cylinder_history.emplace_back();
  }
  /// Removes every cylinder (the mould is taken away before the membrane is built).
  void remove_cylinders() {
    m_cylinders.clear();
    m_cylinder_loads.clear();
    m_cylinder_history.clear();
    m_cylinder_near.clear();
    m_cylinders_at_build.clear();
  }

  [[nodiscard]] std::size_t planes() const noexcept { return m_planes.size(); }
  [[nodiscard]] std::size_t cylinders() const noexcept { return m_cylinders.size(); }
  [[nodiscard]] geometry::plane_wall& plane(std::size_t k) { return m_planes.at(k); }
  [[nodiscard]] geometry::cylinder_wall& cylinder(std::size_t k) { return m_cylinders.at(k); }
  [[nodiscard]] const geometry::plane_wall& plane(std::size_t k) const { return m_planes.at(k); }
  [[nodiscard]] const geometry::cylinder_wall& cylinder(std::size_t k) const { return m_cylinders.at(k); }
  /// Without the bounds check, for the force pass.
  [[nodiscard]] const geometry::plane_wall& plane_unchecked(std::size_t k) const { return m_planes[k]; }
  [[nodiscard]] const geometry::cylinder_wall& cylinder_unchecked(std::size_t k) const {
    return m_cylinders[k];
  }
  [[nodiscard]] std::span<const index_t> near_plane(std::size_t k) const { return m_plane_near.at(k); }
  [[nodiscard]] std::span<const index_t> near_cylinder(std::size_t k) const { return m_cylinder_near.at(k); }
  [[nodiscard]] const std::vector<index_t>& plane_list(std::size_t k) const { return m_plane_near[k]; }
  [[nodiscard]] const std::vector<index_t>& cylinder_list(std::size_t k) const { return m_cylinder_near[k]; }
  [[nodiscard]] const geometry::wall_load& plane_load(std::size_t k) const { return m_plane_loads.at(k); }
  [[nodiscard]] const geometry::wall_load& cylinder_load(std::size_t k) const {
    return m_cylinder_loads.at(k);
  }
  [[nodiscard]] real* plane_history(std::size_t k) { return m_plane_history[k].data(); }
  [[nodiscard]] real* cylinder_history(std::size_t k) { return m_cylinder_history[k].data(); }

  /// Every wall's contact history cleared for a store of `particles` slots.
  void reset_histories(std::size_t particles) {
    for (auto& h : m_plane_history) h.assign(particles * m_history_size, 0.0);
    for (auto& h : m_cylinder_history) h.assign(particles * m_history_size, 0.0);
  }

  /// The lists reserved for `particles` (they never grow past the store, so a step does not
  /// allocate) and a load per wall for each of `threads` threads.
  void allocate(int threads, std::size_t particles) {
    m_plane_near.assign(m_planes.size(), {});
    m_cylinder_near.assign(m_cylinders.size(), {});
    for (auto& near : m_plane_near) near.reserve(particles);
    for (auto& near : m_cylinder_near) near.reserve(particles);
    m_thread_plane_loads.assign(static_cast<std::size_t>(threads) * m_planes.size(), {});
    m_thread_cylinder_loads.assign(static_cast<std::size_t>(threads) * m_cylinders.size(), {});
  }

  /// The walls moved by one step of dt [s]: planes at their velocity, cylinders' radii at theirs.
  void move(real dt) {
    for (auto& w : m_planes) w.point += dt * w.velocity;
    for (auto& w : m_cylinders) w.radius += dt * w.radial_velocity;
  }

  /// The particles near each wall, in slot order, from the present positions and walls: those
  /// whose surface lies less than `margin` [m] from it (every particle for an infinite margin).
  /// The others' histories are reset: they touch no wall now, so the kernels would have reset
  /// them.
  void build_lists(const storage::particle_store& store, real margin) {
    const std::size_t n = store.size();
    const auto build = [&](std::vector<index_t>& near, std::vector<real>& history, auto gap) {
      near.clear();
      for (std::size_t i = 0; i < n; ++i) {
        if (!(gap(store.position(i)) - store.radius[i] >= margin)) {  // a NaN gap is near
          near.push_back(static_cast<index_t>(i));
        } else {
          for (std::size_t c = 0; c < m_history_size; ++c) history[i * m_history_size + c] = 0;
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
    for (const auto& w : m_cylinders)
      m_cylinders_at_build.push_back({w.centre_x, w.centre_y, w.radius, w.side});
  }

  /// Whether a wall moved more than `limit` [m] towards some particle since the lists were built
  /// (or turned, changed side, or a wall came or went).
  [[nodiscard]] bool moved_since_lists(real limit) const {
    if (m_planes_at_build.size() != m_planes.size() || m_cylinders_at_build.size() != m_cylinders.size())
      return true;
    for (std::size_t w = 0; w < m_planes.size(); ++w) {
      const geometry::plane_wall& now = m_planes[w];
      const plane_at_build& then = m_planes_at_build[w];
      if (now.normal != then.normal || !(std::abs((now.point - then.point).dot(now.normal)) <= limit))
        return true;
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

  /// The histories follow a re-sort of the store (new_to_old[k]: the old slot of new slot k);
  /// `scratch` is reused between calls.
  void permute_histories(const std::vector<index_t>& new_to_old, std::vector<real>& scratch) {
    if (m_history_size == 0) return;
    const auto permute = [&](std::vector<real>& h) {
      scratch.resize(h.size());
      for (std::size_t k = 0; k < new_to_old.size(); ++k)
        for (std::size_t c = 0; c < m_history_size; ++c)
          scratch[k * m_history_size + c] = h[new_to_old[k] * m_history_size + c];
      std::swap(h, scratch);
    };
    for (auto& h : m_plane_history) permute(h);
    for (auto& h : m_cylinder_history) permute(h);
  }

  /// Thread t's load on plane w or cylinder w in the present force pass.
  [[nodiscard]] geometry::wall_load& thread_plane_load(std::size_t t, std::size_t w) {
    return m_thread_plane_loads[t * m_planes.size() + w];
  }
  [[nodiscard]] geometry::wall_load& thread_cylinder_load(std::size_t t, std::size_t w) {
    return m_thread_cylinder_loads[t * m_cylinders.size() + w];
  }
  void clear_thread_loads() {
    for (auto& l : m_thread_plane_loads) l = {};
    for (auto& l : m_thread_cylinder_loads) l = {};
  }
  /// Each wall's load: the threads' loads summed in thread order.
  void sum_thread_loads(int threads) {
    const auto sum = [threads](geometry::wall_load& total, const std::vector<geometry::wall_load>& per_thread,
                               std::size_t w, std::size_t walls) {
      total = {};
      for (int t = 0; t < threads; ++t) {
        const auto& l = per_thread[static_cast<std::size_t>(t) * walls + w];
        total.force += l.force;
        total.torque += l.torque;
        total.normal_force += l.normal_force;
        total.contacts += l.contacts;
      }
    };
    for (std::size_t w = 0; w < m_planes.size(); ++w)
      sum(m_plane_loads[w], m_thread_plane_loads, w, m_planes.size());
    for (std::size_t w = 0; w < m_cylinders.size(); ++w)
      sum(m_cylinder_loads[w], m_thread_cylinder_loads, w, m_cylinders.size());
  }

  /// The walls with their loads and histories (the part "WALL" of a simulation's state).
  void save(binary_writer& w) const {
    w.tag("WALL");
    w.put<std::uint64_t>(m_planes.size());
    for (std::size_t k = 0; k < m_planes.size(); ++k) {
      const auto& p = m_planes[k];
      w.put_string(p.name);
      w.put_vec3(p.point);
      w.put_vec3(p.normal);
      w.put_vec3(p.velocity);
      w.put(p.material);
      put_load(w, m_plane_loads[k]);
      w.put_array(m_plane_history[k]);
    }
    w.put<std::uint64_t>(m_cylinders.size());
    for (std::size_t k = 0; k < m_cylinders.size(); ++k) {
      const auto& c = m_cylinders[k];
      w.put_string(c.name);
      w.put(c.centre_x);
      w.put(c.centre_y);
      w.put(c.radius);
      w.put(c.z_min);
      w.put(c.z_max);
      w.put(c.radial_velocity);
      w.put(c.material);
      w.put(c.side);
      put_load(w, m_cylinder_loads[k]);
      w.put_array(m_cylinder_history[k]);
    }
  }

  /// What save() wrote, as a new wall set: each history of `history_length` reals (npos: any),
  /// each wall's material below `materials`. Throws io_error naming the field on a stream that
  /// does not fit. The lists are not built.
  [[nodiscard]] static wall_set load(binary_reader& r, std::size_t history_size, std::size_t history_length,
                                     std::size_t materials) {
    wall_set s(history_size);
    r.expect_tag("WALL");
    const auto np = r.get<std::uint64_t>("plane count");
    if (np > 1024) r.fail("plane count", std::to_string(np) + " planes is implausible");
    for (std::uint64_t k = 0; k < np; ++k) {
      geometry::plane_wall p;
      p.name = r.get_string("plane name", 4096);
      p.point = r.get_vec3("plane point");
      p.normal = r.get_vec3("plane normal");
      p.velocity = r.get_vec3("plane velocity");
      p.material = r.get<material::material_id>("plane material");
      check_loaded_material(r, p.material, p.name, materials);
      validate_loaded(r, p, "plane");
      s.m_plane_loads.push_back(get_load(r, "plane load"));
      r.get_array(s.m_plane_history.emplace_back(), "plane contact history", history_length);
      s.m_planes.push_back(std::move(p));
    }
    const auto nc = r.get<std::uint64_t>("cylinder count");
    if (nc > 1024) r.fail("cylinder count", std::to_string(nc) + " cylinders is implausible");
    for (std::uint64_t k = 0; k < nc; ++k) {
      geometry::cylinder_wall c;
      c.name = r.get_string("cylinder name", 4096);
      c.centre_x = r.get<real>("cylinder axis");
      c.centre_y = r.get<real>("cylinder axis");
      c.radius = r.get<real>("cylinder radius");
      c.z_min = r.get<real>("cylinder z_min");
      c.z_max = r.get<real>("cylinder z_max");
      c.radial_velocity = r.get<real>("cylinder radial velocity");
      c.material = r.get<material::material_id>("cylinder material");
      c.side = r.get<geometry::cylinder_side>("cylinder side");
      if (c.side != geometry::cylinder_side::inside && c.side != geometry::cylinder_side::outside)
        r.fail("cylinder side", "neither inside nor outside");
      check_loaded_material(r, c.material, c.name, materials);
      validate_loaded(r, c, "cylinder");
      s.m_cylinder_loads.push_back(get_load(r, "cylinder load"));
      r.get_array(s.m_cylinder_history.emplace_back(), "cylinder contact history", history_length);
      s.m_cylinders.push_back(std::move(c));
    }
    return s;
  }

private:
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
  template <class Wall>
  static void validate_loaded(const binary_reader& r, const Wall& w, const char* field) {
    try {
      geometry::validate(w);
    } catch (const config_error& e) {
      r.fail(field, e.what());
    }
  }
  static void check_loaded_material(const binary_reader& r, material::material_id m, const std::string& wall,
                                    std::size_t materials) {
    if (m >= materials)
      r.fail("wall material", "wall '" + wall + "' refers to material " + std::to_string(m) + " of " +
                                  std::to_string(materials));
  }

  struct plane_at_build {
    vec3 point, normal;
  };
  struct cylinder_at_build {
    real centre_x, centre_y, radius;
    geometry::cylinder_side side;
  };

  std::size_t m_history_size;
  std::vector<geometry::plane_wall> m_planes;
  std::vector<geometry::cylinder_wall> m_cylinders;
  std::vector<geometry::wall_load> m_plane_loads, m_cylinder_loads;
  std::vector<std::vector<real>> m_plane_history, m_cylinder_history;
  std::vector<std::vector<index_t>> m_plane_near, m_cylinder_near;
  // The walls as they were when the lists were built (moved_since_lists()).
  std::vector<plane_at_build> m_planes_at_build;
  std::vector<cylinder_at_build> m_cylinders_at_build;
  // Each thread's load on each wall in the present force pass, thread-major.
  std::vector<geometry::wall_load> m_thread_plane_loads, m_thread_cylinder_loads;
};

}  // namespace granulartriax::simulation
