// SPDX-License-Identifier: MIT
// Structure-of-arrays store of spherical particles: one aligned array per scalar field.
#pragma once

#include <granulartriax/core/binary_stream.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/storage/aligned_vector.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

namespace granulartriax::storage {

/// Bit flags classifying particles; a particle may carry several.
enum group : std::uint32_t {
  group_none = 0,
  group_glass = 1u << 0,        ///< a specimen grain
  group_membrane = 1u << 1,     ///< a particle of the bonded membrane
  group_fixed = 1u << 2,        ///< not integrated (its velocity is prescribed or zero)
  group_bottom_ring = 1u << 3,  ///< membrane ring clamped to the bottom platen
  group_top_ring = 1u << 4,     ///< membrane ring clamped to the top platen
};

/// Three aligned arrays x, y, z holding one 3-vector field.
struct vec3_field {
  aligned_vector<real> x, y, z;

  [[nodiscard]] vec3 operator()(std::size_t i) const { return {x[i], y[i], z[i]}; }
  void set(std::size_t i, const vec3& v) {
    x[i] = v.x();
    y[i] = v.y();
    z[i] = v.z();
  }
  void add(std::size_t i, const vec3& v) {
    x[i] += v.x();
    y[i] += v.y();
    z[i] += v.z();
  }
  void push_back(const vec3& v) {
    x.push_back(v.x());
    y.push_back(v.y());
    z.push_back(v.z());
  }
  void resize(std::size_t n) {
    x.resize(n);
    y.resize(n);
    z.resize(n);
  }
  void reserve(std::size_t n) {
    x.reserve(n);
    y.reserve(n);
    z.reserve(n);
  }
  void fill_zero() {
    std::fill(x.begin(), x.end(), 0.0);
    std::fill(y.begin(), y.end(), 0.0);
    std::fill(z.begin(), z.end(), 0.0);
  }
};

/// What a new particle is made of and where it starts.
struct particle_init {
  particle_id id = -1;           ///< stable user id; -1 means "next free id"
  vec3 position = vec3::Zero();  ///< [m]
  real radius = 0;               ///< [m]
  material::material_id material = 0;
  std::uint32_t groups = group_none;
  std::int32_t species = 0;              ///< user label written to snapshots (e.g. size class)
  vec3 velocity = vec3::Zero();          ///< [m/s]
  vec3 angular_velocity = vec3::Zero();  ///< [rad/s]
};

/// Structure-of-arrays store of spheres. Index i is the particle's current slot (it changes when
/// the store is re-sorted); `id[i]` is its stable user id.
class particle_store {
public:
  vec3_field position;                  ///< [m]
  vec3_field velocity;                  ///< [m/s]
  vec3_field angular_velocity;          ///< [rad/s]
  vec3_field force;                     ///< [N], accumulated during a step
  vec3_field torque;                    ///< [N m], accumulated during a step (rolling friction excluded)
  aligned_vector<real> rolling_torque;  ///< magnitude [N m] of the rolling-friction torque, which acts along
                                        ///< -omega_hat (eq. 5)
  aligned_vector<real> radius;          ///< [m]
  aligned_vector<real> inv_mass;        ///< 1/m [1/kg]
  aligned_vector<real> inv_inertia;     ///< 1/I [1/(kg m^2)], I = 2/5 m r^2 for a solid sphere
  aligned_vector<material::material_id> material;
  aligned_vector<std::uint32_t> groups;
  aligned_vector<std::int32_t> species;
  aligned_vector<particle_id> id;

  [[nodiscard]] std::size_t size() const noexcept { return radius.size(); }

  void reserve(std::size_t n) {
    for (vec3_field* f : vec3_fields()) f->reserve(n);
    rolling_torque.reserve(n);
    radius.reserve(n);
    inv_mass.reserve(n);
    inv_inertia.reserve(n);
    material.reserve(n);
    groups.reserve(n);
    species.reserve(n);
    id.reserve(n);
  }

  /// Adds a solid sphere of the given material's density. Throws config_error on a radius that
  /// is not positive, a non-finite position, or an unknown material.
  index_t add(const particle_init& p, const material::material_table& materials) {
    if (!(p.radius > 0) || !std::isfinite(p.radius))
      throw config_error("granulartriax::particle_store: radius of particle " + std::to_string(p.id) +
                         " must be positive, got " + std::to_string(p.radius) + " m");
    if (!p.position.allFinite() || !p.velocity.allFinite() || !p.angular_velocity.allFinite())
      throw config_error("granulartriax::particle_store: particle " + std::to_string(p.id) +
                         " has a non-finite position or velocity");
    if (p.material >= materials.size())
      throw config_error("granulartriax::particle_store: particle " + std::to_string(p.id) +
                         " refers to material " + std::to_string(p.material) + ", but only " +
                         std::to_string(materials.size()) + " are defined");
    const real volume = 4.0 / 3.0 * std::numbers::pi_v<real> * p.radius * p.radius * p.radius;
    const real mass = materials[p.material].density * volume;
    position.push_back(p.position);
    velocity.push_back(p.velocity);
    angular_velocity.push_back(p.angular_velocity);
    force.push_back(vec3::Zero());
    torque.push_back(vec3::Zero());
    rolling_torque.push_back(0);
    radius.push_back(p.radius);
    inv_mass.push_back(1 / mass);
    inv_inertia.push_back(1 / (0.4 * mass * p.radius * p.radius));
    material.push_back(p.material);
    groups.push_back(p.groups);
    species.push_back(p.species);
    const particle_id new_id = p.id >= 0 ? p.id : m_next_id;
    id.push_back(new_id);
    if (new_id >= m_next_id) m_next_id = new_id + 1;
    return static_cast<index_t>(size() - 1);
  }

  [[nodiscard]] real mass(std::size_t i) const { return 1 / inv_mass[i]; }

  /// Reorders every field by `new_to_old` (slot k of the result takes old slot new_to_old[k]).
  /// `scratch` is reused between calls so that a periodic re-sort does not allocate.
  void permute(const std::vector<index_t>& new_to_old, std::vector<unsigned char>& scratch) {
    for (vec3_field* f : vec3_fields()) {
      permute_one(f->x, new_to_old, scratch);
      permute_one(f->y, new_to_old, scratch);
      permute_one(f->z, new_to_old, scratch);
    }
    permute_one(rolling_torque, new_to_old, scratch);
    permute_one(radius, new_to_old, scratch);
    permute_one(inv_mass, new_to_old, scratch);
    permute_one(inv_inertia, new_to_old, scratch);
    permute_one(material, new_to_old, scratch);
    permute_one(groups, new_to_old, scratch);
    permute_one(species, new_to_old, scratch);
    permute_one(id, new_to_old, scratch);
  }

  /// Every 3-vector field, for code that treats them alike (permutation, checkpoints).
  [[nodiscard]] std::array<vec3_field*, 5> vec3_fields() {
    return {&position, &velocity, &angular_velocity, &force, &torque};
  }
  [[nodiscard]] std::array<const vec3_field*, 5> vec3_fields() const {
    return {&position, &velocity, &angular_velocity, &force, &torque};
  }

  /// Writes every field, forces included (velocity Verlet's next half kick uses them).
  void save(binary_writer& w) const {
    w.tag("PART");
    w.put<std::uint64_t>(size());
    w.put(m_next_id);
    for (const vec3_field* f : vec3_fields()) {
      w.put_array(f->x);
      w.put_array(f->y);
      w.put_array(f->z);
    }
    w.put_array(rolling_torque);
    w.put_array(radius);
    w.put_array(inv_mass);
    w.put_array(inv_inertia);
    w.put_array(material);
    w.put_array(groups);
    w.put_array(species);
    w.put_array(id);
  }

  /// Replaces the store by what save() wrote. Throws io_error naming the field on a stream that
  /// does not hold a store, and on values no store can hold (a radius or mass that is not
  /// positive, a material beyond `material_count`, an id seen twice).
  void load(binary_reader& r, std::size_t material_count) {
    r.expect_tag("PART");
    const auto n = static_cast<std::size_t>(r.get<std::uint64_t>("particle count"));
    if (n > (std::size_t(1) << 40)) r.fail("particle count", std::to_string(n) + " particles is implausible");
    particle_store s;
    s.m_next_id = r.get<particle_id>("next id");
    static constexpr const char* names[5] = {"position", "velocity", "angular velocity", "force", "torque"};
    for (std::size_t k = 0; k < 5; ++k) {
      vec3_field* f = s.vec3_fields()[k];
      r.get_array(f->x, names[k], n);
      r.get_array(f->y, names[k], n);
      r.get_array(f->z, names[k], n);
    }
    r.get_array(s.rolling_torque, "rolling torque", n);
    r.get_array(s.radius, "radius", n);
    r.get_array(s.inv_mass, "inverse mass", n);
    r.get_array(s.inv_inertia, "inverse inertia", n);
    r.get_array(s.material, "material", n);
    r.get_array(s.groups, "groups", n);
    r.get_array(s.species, "species", n);
    r.get_array(s.id, "id", n);
    std::vector<particle_id> ids(s.id.begin(), s.id.end());
    std::sort(ids.begin(), ids.end());
    if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
      r.fail("id",
             "particle id " + std::to_string(*std::adjacent_find(ids.begin(), ids.end())) + " appears twice");
    for (std::size_t i = 0; i < n; ++i) {
      if (!s.position(i).allFinite() || !s.velocity(i).allFinite() || !s.angular_velocity(i).allFinite() ||
          !s.force(i).allFinite() || !s.torque(i).allFinite() || !std::isfinite(s.rolling_torque[i]))
        r.fail("position",
               "particle " + std::to_string(s.id[i]) + " has a non-finite position, velocity or load");
      if (!(s.radius[i] > 0) || !(s.inv_mass[i] > 0) || !(s.inv_inertia[i] > 0) ||
          !std::isfinite(s.radius[i]) || !std::isfinite(s.inv_mass[i]) || !std::isfinite(s.inv_inertia[i]))
        r.fail("radius",
               "particle " + std::to_string(s.id[i]) + " has a radius, mass or inertia that is not positive");
      if (s.material[i] >= material_count)
        r.fail("material", "particle " + std::to_string(s.id[i]) + " refers to material " +
                               std::to_string(s.material[i]) + " of " + std::to_string(material_count));
      if (s.id[i] >= s.m_next_id)
        r.fail("next id", "particle id " + std::to_string(s.id[i]) + " is not below the next free id");
    }
    *this = std::move(s);
  }

private:
  template <class T>
  static void permute_one(aligned_vector<T>& v, const std::vector<index_t>& new_to_old,
                          std::vector<unsigned char>& scratch) {
    scratch.resize(v.size() * sizeof(T));
    T* tmp = reinterpret_cast<T*>(scratch.data());
    for (std::size_t k = 0; k < v.size(); ++k) tmp[k] = v[new_to_old[k]];
    std::copy(tmp, tmp + v.size(), v.begin());
  }

  particle_id m_next_id = 0;
};

}  // namespace granulartriax::storage
