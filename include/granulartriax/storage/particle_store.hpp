// SPDX-License-Identifier: MIT
// Structure-of-arrays store of spherical particles: one aligned array per scalar field.
#pragma once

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
  group_glass = 1u << 0,     ///< a specimen grain
  group_membrane = 1u << 1,  ///< a particle of the bonded membrane
  group_fixed = 1u << 2,     ///< not integrated (its velocity is prescribed or zero)
  group_bottom_ring = 1u << 3, ///< membrane ring clamped to the bottom platen
  group_top_ring = 1u << 4,    ///< membrane ring clamped to the top platen
};

/// Three aligned arrays x, y, z holding one 3-vector field.
struct vec3_field {
  aligned_vector<real> x, y, z;

  [[nodiscard]] vec3 operator()(std::size_t i) const { return {x[i], y[i], z[i]}; }
  void set(std::size_t i, const vec3& v) { x[i] = v.x(); y[i] = v.y(); z[i] = v.z(); }
  void add(std::size_t i, const vec3& v) { x[i] += v.x(); y[i] += v.y(); z[i] += v.z(); }
  void push_back(const vec3& v) { x.push_back(v.x()); y.push_back(v.y()); z.push_back(v.z()); }
  void resize(std::size_t n) { x.resize(n); y.resize(n); z.resize(n); }
  void reserve(std::size_t n) { x.reserve(n); y.reserve(n); z.reserve(n); }
  void fill_zero() { std::fill(x.begin(), x.end(), 0.0); std::fill(y.begin(), y.end(), 0.0); std::fill(z.begin(), z.end(), 0.0); }
};

/// What a new particle is made of and where it starts.
struct particle_init {
  particle_id id = -1;            ///< stable user id; -1 means "next free id"
  vec3 position = vec3::Zero();   ///< [m]
  real radius = 0;                ///< [m]
  material::material_id material = 0;
  std::uint32_t groups = group_none;
  std::int32_t species = 0;       ///< user label written to snapshots (e.g. size class)
  vec3 velocity = vec3::Zero();   ///< [m/s]
  vec3 angular_velocity = vec3::Zero(); ///< [rad/s]
};

/// Structure-of-arrays store of spheres. Index i is the particle's current slot (it changes when
/// the store is re-sorted); `id[i]` is its stable user id.
class particle_store {
public:
  vec3_field position;          ///< [m]
  vec3_field velocity;          ///< [m/s]
  vec3_field angular_velocity;  ///< [rad/s]
  vec3_field force;             ///< [N], accumulated during a step
  vec3_field torque;            ///< [N m], accumulated during a step (rolling friction excluded)
  aligned_vector<real> rolling_torque; ///< magnitude [N m] of the rolling-friction torque, which acts along -omega_hat (eq. 5)
  aligned_vector<real> radius;       ///< [m]
  aligned_vector<real> inv_mass;     ///< 1/m [1/kg]
  aligned_vector<real> inv_inertia;  ///< 1/I [1/(kg m^2)], I = 2/5 m r^2 for a solid sphere
  aligned_vector<material::material_id> material;
  aligned_vector<std::uint32_t> groups;
  aligned_vector<std::int32_t> species;
  aligned_vector<particle_id> id;

  [[nodiscard]] std::size_t size() const noexcept { return radius.size(); }

  void reserve(std::size_t n) {
    for (vec3_field* f : vec3_fields()) f->reserve(n);
    rolling_torque.reserve(n); radius.reserve(n); inv_mass.reserve(n); inv_inertia.reserve(n);
    material.reserve(n); groups.reserve(n); species.reserve(n); id.reserve(n);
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

} // namespace granulartriax::storage
