// SPDX-License-Identifier: MIT
// Membrane-pressure reconstruction (paper §3.4): a quad mesh on the contact points, force / area.
#pragma once

#include <granulartriax/analysis/specimen_axis.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace granulartriax::analysis {

/// How the membrane is tiled. The tiling is a regular grid in (theta, z) about `axis`.
struct membrane_pressure_options {
  std::size_t theta_bins = 24;  ///< N: rectangles around the membrane, >= 3
  std::size_t z_bins = 12;      ///< M: rectangles along the axis, >= 2
  specimen_axis axis{};         ///< the specimen axis [m]
  real theta_origin = 0;        ///< azimuth of the lower theta edge of the first rectangle column [rad]
  std::optional<real> z_min;    ///< lower end of the tiled height [m]; default: lowest contact point
  std::optional<real> z_max;    ///< upper end [m]; default: highest contact point
};

/// The reconstructed membrane surface and its pressure (see docs/pressure.md for the one
/// definition of the surface used everywhere).
///
/// Rectangles (the mesh nodes) are numbered row by row, node (iz, jt) = iz N + jt, with iz in
/// [0, M) along z and jt in [0, N) along theta. Elements join the centres of four neighbouring
/// rectangles: element (iz, jt) = iz N + jt for iz in [0, M - 1), jt in [0, N), with the nodes
/// (iz, jt), (iz, jt + 1), (iz + 1, jt + 1), (iz + 1, jt) (jt + 1 taken modulo N: the mesh is
/// periodic in theta), counter-clockwise seen from outside, so the area vector points outwards.
struct membrane_pressure {
  std::size_t theta_bins = 0;  ///< N
  std::size_t z_bins = 0;      ///< M
  specimen_axis axis{};        ///< [m]
  real theta_origin = 0;       ///< [rad]
  real z_min = 0, z_max = 0;   ///< the tiled height [m]

  std::vector<vec3> node;                    ///< rectangle centre on the contact-point surface [m]
  std::vector<real> node_radius;             ///< its distance from the axis [m]
  std::vector<std::uint32_t> node_contacts;  ///< contact points in the rectangle; 0: radius interpolated

  std::vector<std::array<index_t, 4>> quad;  ///< the four nodes of each element
  std::vector<vec3> area_vector;             ///< S_e = 1/2 (c - a) x (d - b), outward [m^2]
  std::vector<real> area;                    ///< A_e = |S_e| [m^2]
  std::vector<vec3> force;                   ///< F_e: sum of the forces on the membrane of its contacts [N]
  std::vector<std::uint32_t> contacts;       ///< number of contacts inside the element
  std::vector<real> pressure;  ///< p_e = F_e . S_e / A_e^2 [Pa], > 0 when the membrane is pushed out

  std::size_t contacts_total = 0;          ///< contacts given
  std::size_t contacts_in_elements = 0;    ///< contacts that lie inside an element
  std::size_t contacts_in_end_strips = 0;  ///< in the tiled height but in the end half rows, outside the mesh
  std::size_t contacts_out_of_range = 0;   ///< below z_min or above z_max
  std::size_t empty_rectangles = 0;        ///< rectangles without a contact point (radius interpolated)

  real mean_pressure = 0;           ///< the paper's average: mean of p_e over the elements [Pa]
  real area_weighted_pressure = 0;  ///< sum_e F_e . S_e / A_e over sum_e A_e [Pa]
  /// For comparison only, not the definition: the outward radial force of the contacts inside
  /// the mesh over the lateral area 2 pi r_mean h of the smooth cylinder with the mean node
  /// radius and the mesh height h = (M - 1) dz [Pa].
  real smooth_cylinder_pressure = 0;
  real mesh_area = 0;             ///< sum_e A_e [m^2]
  real smooth_cylinder_area = 0;  ///< 2 pi r_mean h [m^2]

  [[nodiscard]] std::size_t num_nodes() const noexcept { return node.size(); }
  [[nodiscard]] std::size_t num_elements() const noexcept { return quad.size(); }
  /// Angular width of a rectangle, 2 pi / N [rad].
  [[nodiscard]] real theta_width() const {
    return 2 * std::numbers::pi_v<real> / static_cast<real>(theta_bins);
  }
  /// Height of a rectangle, (z_max - z_min) / M [m].
  [[nodiscard]] real z_height() const { return (z_max - z_min) / static_cast<real>(z_bins); }
  /// Azimuth of the centre of rectangle column jt [rad].
  [[nodiscard]] real node_theta(std::size_t jt) const {
    return theta_origin + (static_cast<real>(jt) + real(0.5)) * theta_width();
  }
  /// Height of the centre of rectangle row iz [m].
  [[nodiscard]] real node_z(std::size_t iz) const {
    return z_min + (static_cast<real>(iz) + real(0.5)) * z_height();
  }
  /// Azimuth of the middle of element column jt, between node columns jt and jt + 1 [rad].
  [[nodiscard]] real element_theta(std::size_t jt) const {
    return theta_origin + static_cast<real>(jt + 1) * theta_width();
  }
  /// Height of the middle of element row iz, between node rows iz and iz + 1 [m].
  [[nodiscard]] real element_z(std::size_t iz) const {
    return z_min + static_cast<real>(iz + 1) * z_height();
  }
};

namespace detail {

/// Fills the radius of the empty rectangles: within a row, linearly in theta between the
/// nearest non-empty rectangles on either side (periodic); a row without any contact takes, per
/// column, the linear interpolation in z between the nearest non-empty rows (or the nearest one).
inline void fill_empty_rectangles(std::vector<real>& r, const std::vector<std::uint32_t>& count,
                                  std::size_t n, std::size_t m) {
  std::vector<bool> row_full(m, false);
  for (std::size_t iz = 0; iz < m; ++iz) {
    const std::size_t base = iz * n;
    std::vector<std::size_t> filled;
    for (std::size_t j = 0; j < n; ++j)
      if (count[base + j] > 0) filled.push_back(j);
    if (filled.empty()) continue;
    row_full[iz] = true;
    for (std::size_t k = 0; k < filled.size(); ++k) {
      const std::size_t p = filled[k], q = filled[(k + 1) % filled.size()];
      const std::size_t gap = (q + n - p) % n == 0 ? n : (q + n - p) % n;  // columns from p to q
      for (std::size_t s = 1; s < gap; ++s) {
        const real t = static_cast<real>(s) / static_cast<real>(gap);
        r[base + (p + s) % n] = (1 - t) * r[base + p] + t * r[base + q];
      }
    }
  }
  for (std::size_t iz = 0; iz < m; ++iz) {
    if (row_full[iz]) continue;
    std::size_t below = m, above = m;
    for (std::size_t k = iz; k-- > 0;)
      if (row_full[k]) {
        below = k;
        break;
      }
    for (std::size_t k = iz + 1; k < m; ++k)
      if (row_full[k]) {
        above = k;
        break;
      }
    for (std::size_t j = 0; j < n; ++j) {
      if (below < m && above < m) {
        const real t = static_cast<real>(iz - below) / static_cast<real>(above - below);
        r[iz * n + j] = (1 - t) * r[below * n + j] + t * r[above * n + j];
      } else {
        r[iz * n + j] = r[(below < m ? below : above) * n + j];
      }
    }
  }
}

}  // namespace detail

/// Reconstructs the membrane and its pressure from the membrane–specimen contacts of one
/// snapshot (paper §3.4): `points[k]` the contact point [m], `forces[k]` the force that the
/// specimen particle exerts on the membrane particle [N] (the opposite of the force on the
/// specimen; see select_membrane_contacts for the contact dump's convention).
///
///  1. The height [z_min, z_max] and the full turn are tiled with M x N rectangles in (z, theta).
///  2. Each rectangle gets the mean distance from the axis of the contact points inside it (a
///     rectangle without any gets it interpolated from its neighbours, see empty_rectangles);
///     its centre, at that radius, the rectangle's mid azimuth and mid height, is a node.
///  3. The nodes are joined into (M - 1) x N quadrilaterals, periodic in theta; a contact lies in
///     the element whose node azimuths and heights bracket its own (the contacts of the end half
///     rows, below the first or above the last row of nodes, lie in none).
///  4. p_e = F_e . S_e / |S_e|^2 with F_e the sum of the element's contact forces and S_e its
///     area vector: the force component along the area vector divided by the area.
///
/// Throws config_error when the sizes differ, a value is not finite, theta_bins < 3,
/// z_bins < 2, the tiled height is empty or holds no contact point.
[[nodiscard]] inline membrane_pressure
reconstruct_membrane_pressure(std::span<const vec3> points, std::span<const vec3> forces,
                              const membrane_pressure_options& options = {}) {
  const std::string who = "granulartriax::analysis::reconstruct_membrane_pressure: ";
  if (points.size() != forces.size())
    throw config_error(who + std::to_string(points.size()) + " contact points but " +
                       std::to_string(forces.size()) + " forces");
  if (options.theta_bins < 3)
    throw config_error(who + "theta_bins must be at least 3, got " + std::to_string(options.theta_bins));
  if (options.z_bins < 2)
    throw config_error(who + "z_bins must be at least 2, got " + std::to_string(options.z_bins));
  if (options.theta_bins * options.z_bins > std::numeric_limits<index_t>::max())
    throw config_error(who + "too many rectangles for a 32-bit node index");
  if (!std::isfinite(options.axis.x) || !std::isfinite(options.axis.y) ||
      !std::isfinite(options.theta_origin))
    throw config_error(who + "the axis and theta_origin must be finite");
  for (std::size_t k = 0; k < points.size(); ++k)
    if (!points[k].allFinite() || !forces[k].allFinite())
      throw config_error(who + "contact " + std::to_string(k) + " has a non-finite point or force");

  membrane_pressure out;
  const std::size_t n = options.theta_bins, m = options.z_bins;
  out.theta_bins = n;
  out.z_bins = m;
  out.axis = options.axis;
  out.theta_origin = options.theta_origin;
  out.contacts_total = points.size();
  {
    real lo = std::numeric_limits<real>::infinity(), hi = -lo;
    for (const auto& p : points) {
      lo = std::min(lo, p.z());
      hi = std::max(hi, p.z());
    }
    out.z_min = options.z_min.value_or(lo);
    out.z_max = options.z_max.value_or(hi);
  }
  if (!(out.z_max > out.z_min) || !std::isfinite(out.z_min) || !std::isfinite(out.z_max))
    throw config_error(who + "the tiled height [" + std::to_string(out.z_min) + ", " +
                       std::to_string(out.z_max) +
                       "] m is empty (no contact points, or all at one height: give z_min and z_max)");

  constexpr real two_pi = 2 * std::numbers::pi_v<real>;
  const real dz = out.z_height(), dtheta = out.theta_width();
  // Azimuth measured from theta_origin, in [0, 2 pi).
  auto local_theta = [&](const vec3& p) {
    real t = std::fmod(options.axis.azimuth(p) - options.theta_origin, two_pi);
    if (t < 0) t += two_pi;
    return t >= two_pi ? real(0) : t;
  };
  auto clamp_index = [](real u, std::size_t size) {
    const auto k = static_cast<std::size_t>(std::max(real(0), std::floor(u)));
    return std::min(k, size - 1);
  };

  // 1-2. Rectangles: mean radius of their contact points.
  std::vector<real> radius_sum(n * m, 0);
  out.node_contacts.assign(n * m, 0);
  std::size_t in_range = 0;
  for (const auto& p : points) {
    if (p.z() < out.z_min || p.z() > out.z_max) continue;
    ++in_range;
    const std::size_t iz = clamp_index((p.z() - out.z_min) / dz, m);
    const std::size_t jt = clamp_index(local_theta(p) / dtheta, n);
    radius_sum[iz * n + jt] += options.axis.radius(p);
    ++out.node_contacts[iz * n + jt];
  }
  out.contacts_out_of_range = points.size() - in_range;
  if (in_range == 0)
    throw config_error(who + "no contact point lies in the tiled height [" + std::to_string(out.z_min) +
                       ", " + std::to_string(out.z_max) + "] m");
  out.node_radius.assign(n * m, 0);
  for (std::size_t k = 0; k < n * m; ++k) {
    if (out.node_contacts[k] > 0)
      out.node_radius[k] = radius_sum[k] / out.node_contacts[k];
    else
      ++out.empty_rectangles;
  }
  if (out.empty_rectangles > 0) detail::fill_empty_rectangles(out.node_radius, out.node_contacts, n, m);
  out.node.resize(n * m);
  for (std::size_t iz = 0; iz < m; ++iz)
    for (std::size_t jt = 0; jt < n; ++jt) {
      const real t = out.node_theta(jt), r = out.node_radius[iz * n + jt];
      out.node[iz * n + jt] =
          vec3{options.axis.x + r * std::cos(t), options.axis.y + r * std::sin(t), out.node_z(iz)};
    }

  // 3. Elements and their area vectors.
  const std::size_t ne = (m - 1) * n;
  out.quad.resize(ne);
  out.area_vector.resize(ne);
  out.area.resize(ne);
  for (std::size_t iz = 0; iz + 1 < m; ++iz)
    for (std::size_t jt = 0; jt < n; ++jt) {
      const std::size_t e = iz * n + jt, jn = (jt + 1) % n;
      const std::array<index_t, 4> q{static_cast<index_t>(iz * n + jt), static_cast<index_t>(iz * n + jn),
                                     static_cast<index_t>((iz + 1) * n + jn),
                                     static_cast<index_t>((iz + 1) * n + jt)};
      out.quad[e] = q;
      const vec3 s = 0.5 * (out.node[q[2]] - out.node[q[0]]).cross(out.node[q[3]] - out.node[q[1]]);
      out.area_vector[e] = s;
      out.area[e] = s.norm();
    }

  // 3-4. Contacts into elements, forces summed, pressure.
  out.force.assign(ne, vec3::Zero());
  out.contacts.assign(ne, 0);
  real radial_inside = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const vec3& p = points[k];
    if (p.z() < out.z_min || p.z() > out.z_max) continue;
    const real u = (p.z() - out.z_min) / dz - real(0.5);  // in node-row units
    if (u < 0 || u > static_cast<real>(m - 1)) {
      ++out.contacts_in_end_strips;
      continue;
    }
    const std::size_t iz = clamp_index(u, m - 1);
    real v = local_theta(p) / dtheta - real(0.5);
    if (v < 0) v += static_cast<real>(n);
    const std::size_t jt = clamp_index(v, n);
    out.force[iz * n + jt] += forces[k];
    ++out.contacts[iz * n + jt];
    ++out.contacts_in_elements;
    radial_inside += forces[k].dot(options.axis.radial_unit(p));
  }
  out.pressure.resize(ne);
  real sum_p = 0, sum_normal_force = 0, sum_area = 0;
  for (std::size_t e = 0; e < ne; ++e) {
    if (!(out.area[e] > 0))
      throw config_error(who + "element " + std::to_string(e) + " has no area (all its nodes on the axis?)");
    const real fn = out.force[e].dot(out.area_vector[e]) / out.area[e];
    out.pressure[e] = fn / out.area[e];
    sum_p += out.pressure[e];
    sum_normal_force += fn;
    sum_area += out.area[e];
  }
  out.mean_pressure = sum_p / static_cast<real>(ne);
  out.area_weighted_pressure = sum_normal_force / sum_area;
  out.mesh_area = sum_area;
  real mean_radius = 0;
  for (const real r : out.node_radius) mean_radius += r;
  mean_radius /= static_cast<real>(out.node_radius.size());
  out.smooth_cylinder_area = two_pi * mean_radius * static_cast<real>(m - 1) * dz;
  out.smooth_cylinder_pressure = radial_inside / out.smooth_cylinder_area;
  return out;
}

}  // namespace granulartriax::analysis
