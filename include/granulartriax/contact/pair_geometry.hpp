// SPDX-License-Identifier: MIT
// The geometry of a contact between two particles (docs/contact-model.md, "Geometry of one
// contact"), written once on real and vec3 or on lane and lane3: the kernels and the diagnostics
// all compute it here.
#pragma once

#include <granulartriax/contact/contact_lanes.hpp>
#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/contact/kernel_particles.hpp>
#include <granulartriax/core/lanes.hpp>
#include <granulartriax/core/types.hpp>

#include <cmath>
#include <concepts>

namespace granulartriax::contact {

namespace detail {
/// The geometry of one contact (contact_geometry) or of lane_width of them (geometry_lanes).
template <class S>
struct geometry_of;
template <>
struct geometry_of<real> {
  using type = contact_geometry;
};
template <>
struct geometry_of<lane> {
  using type = geometry_lanes;
};

/// a x b: Eigen's cross product of 3-vectors, or lanes.hpp's, component for component the same.
[[nodiscard, gnu::always_inline]] inline vec3 cross_of(const vec3& a, const vec3& b) { return a.cross(b); }
[[nodiscard, gnu::always_inline]] inline lane3 cross_of(const lane3& a, const lane3& b) {
  return cross(a, b);
}
}  // namespace detail

/// The pair kernels' distance test: whether a and b touch, with dx = x_a - x_b [m],
/// d2 = |dx|^2 [m^2] and sum = r_a + r_b [m] for the contact that follows.
[[gnu::always_inline]] inline bool touching(const kernel_particle& a, const kernel_particle& b, vec3& dx,
                                            real& d2, real& sum) {
  dx = a.position - b.position;
  d2 = dx.squaredNorm();
  sum = a.radius + b.radius;
  return !(d2 >= sum * sum);  // a NaN distance goes on to the law, and to the fault check
}

/// The geometry of the touching pair i-j (normal from j to i, overlap, R*, m*, levers) and sets
/// `v_rel`, the velocity of i relative to j at the contact point,
/// v_i - v_j - (l_i omega_i + l_j omega_j) x n [m/s]. On real and vec3 for one contact, on lane
/// and lane3 for lane_width of them: each lane performs the scalar form's operations in the same
/// order, so the two agree bit for bit where no multiply-add is fused.
/// \param dx x_i - x_j [m] \param d2 |dx|^2 [m^2] \param sum r_i + r_j [m]
/// \param radius_i r_i [m] \param radius_j r_j [m] \param inv_mass_sum 1/m_i + 1/m_j [1/kg]
/// \param dv v_i - v_j [m/s] \param omega_i, omega_j the spins [rad/s]
template <class V, class S>
requires(std::same_as<V, vec3>&& std::same_as<S, real>) || (std::same_as<V, lane3> && std::same_as<S, lane>)
                                                               [[nodiscard, gnu::always_inline]] inline
    typename detail::geometry_of<S>::type
    pair_geometry(const V& dx, const S& d2, const S& sum, const S& radius_i, const S& radius_j,
                  const S& inv_mass_sum, const V& dv, const V& omega_i, const V& omega_j, V& v_rel) {
  using std::sqrt;
  const S d = sqrt(d2);
  // One division for three reciprocals: 1/d, 1/(r_i + r_j) and 1/(1/m_i + 1/m_j).
  const S inv = S(1) / (d * sum * inv_mass_sum);
  typename detail::geometry_of<S>::type g;
  g.normal = dx * (sum * inv_mass_sum * inv);
  g.overlap = sum - d;
  g.radius = radius_i * radius_j * (d * inv_mass_sum * inv);  // R* = r_i r_j / (r_i + r_j)
  g.mass = d * sum * inv;                                     // m* = 1 / (1/m_i + 1/m_j)
  g.lever_i = radius_i - S(0.5) * g.overlap;
  g.lever_j = radius_j - S(0.5) * g.overlap;
  const V spin_at_contact = g.lever_i * omega_i + g.lever_j * omega_j;
  v_rel = dv - detail::cross_of(spin_at_contact, g.normal);
  return g;
}

/// pair_geometry() of particles a = p[i] and b = p[j], given the distance test's dx, d2 and sum
/// (touching()).
[[nodiscard, gnu::always_inline]] inline contact_geometry pair_geometry(const kernel_particle& a,
                                                                        const kernel_particle& b,
                                                                        const vec3& dx, real d2, real sum,
                                                                        vec3& v_rel) {
  const vec3 dv = a.velocity - b.velocity;
  return pair_geometry(dx, d2, sum, a.radius, b.radius, a.inv_mass + b.inv_mass, dv, a.angular_velocity,
                       b.angular_velocity, v_rel);
}

/// The contact point of the contact `g` of body i, whose centre is at `position_i` [m]: at
/// lever_i from the centre along -n [m].
[[nodiscard, gnu::always_inline]] inline vec3 contact_point(const vec3& position_i,
                                                            const contact_geometry& g) {
  return position_i - g.lever_i * g.normal;
}

}  // namespace granulartriax::contact
