// SPDX-License-Identifier: MIT
// Per-particle values interpolated on a y-normal plane, barycentrically inside the reference tetrahedra.
#pragma once

#ifndef GRANULARTRIAX_HAS_CGAL
#error "granulartriax/strain needs CGAL: link granulartriax::strain"
#endif

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/strain/delaunay_mesh.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace granulartriax::strain {

/// A regular grid of sample points on the plane y = `y` (the plane with normal e_y), in the
/// reference configuration: x_i = x_min + i (x_max - x_min) / (nx - 1), i in [0, nx), and
/// likewise z_k for k in [0, nz), both ends included.
struct slice_grid {
  real y = 0;                      ///< position of the plane [m]
  real x_min = 0, x_max = 0;       ///< [m]
  real z_min = 0, z_max = 0;       ///< [m]
  std::size_t nx = 101, nz = 101;  ///< points along x and z, each >= 2

  [[nodiscard]] real x(std::size_t i) const {
    return i + 1 == nx ? x_max : x_min + static_cast<real>(i) * (x_max - x_min) / static_cast<real>(nx - 1);
  }
  [[nodiscard]] real z(std::size_t k) const {
    return k + 1 == nz ? z_max : z_min + static_cast<real>(k) * (z_max - z_min) / static_cast<real>(nz - 1);
  }
  /// Number of points, nx nz.
  [[nodiscard]] std::size_t size() const noexcept { return nx * nz; }
};

/// The grid of `nx` x `nz` points on the y-normal plane through the specimen axis, taken as the
/// middle of the reference bounding box in y, spanning the bounding box in x and z.
[[nodiscard]] inline slice_grid slice_through_axis(const delaunay_mesh& mesh, std::size_t nx = 101,
                                                   std::size_t nz = 101) {
  const auto x = mesh.reference();
  vec3 lo = x[0], hi = x[0];
  for (const auto& p : x) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {(lo.y() + hi.y()) / 2, lo.x(), hi.x(), lo.z(), hi.z(), nx, nz};
}

/// Values sampled on a slice_grid. Point (i, k) is entry k nx + i (x runs fastest).
struct slice_samples {
  slice_grid grid;
  /// Interpolated value, NaN at a point outside every kept element (outside the hull of the
  /// particles, or in a dropped sliver).
  std::vector<real> value;
  /// The kept element the point was found in, or delaunay_mesh::num_elements() when none.
  std::vector<std::size_t> element;

  /// The marker in `element` for "no element": the mesh's num_elements().
  std::size_t no_element = 0;

  /// True when point p lies in a kept element.
  [[nodiscard]] bool inside(std::size_t p) const { return element[p] != no_element; }
  /// Number of points inside a kept element.
  [[nodiscard]] std::size_t num_inside() const {
    std::size_t n = 0;
    for (const auto e : element) n += e != no_element ? 1 : 0;
    return n;
  }
};

/// Interpolates `node_values` (one per node of `mesh`, in node order, e.g. one component of a
/// particle_strain's green) at the points of `grid`: inside a kept element of the reference
/// mesh, value = sum_a lambda_a v_a with lambda the barycentric coordinates of the point
/// (linear inside each tetrahedron, continuous across shared faces, exact for a linear field).
/// A point on a face shared by two elements takes the first one found; a point within a
/// relative 1e-10 of an element counts as inside it. Cost: one pass over the elements that the
/// plane crosses, each visiting the grid points of its bounding box.
/// Throws config_error when the sizes differ, nx or nz is below 2, or the grid is not finite or
/// has an empty range.
[[nodiscard]] inline slice_samples sample_slice(const delaunay_mesh& mesh, std::span<const real> node_values,
                                                const slice_grid& grid) {
  const std::string who = "granulartriax::strain::sample_slice: ";
  if (node_values.size() != mesh.num_nodes())
    throw config_error(who + std::to_string(node_values.size()) + " values for a mesh of " +
                       std::to_string(mesh.num_nodes()) + " nodes");
  if (grid.nx < 2 || grid.nz < 2)
    throw config_error(who + "the grid needs at least 2 points along x and z, got " +
                       std::to_string(grid.nx) + " x " + std::to_string(grid.nz));
  if (!std::isfinite(grid.y) || !std::isfinite(grid.x_min) || !std::isfinite(grid.x_max) ||
      !std::isfinite(grid.z_min) || !std::isfinite(grid.z_max) || !(grid.x_max > grid.x_min) ||
      !(grid.z_max > grid.z_min))
    throw config_error(who + "the grid must be finite with x_max > x_min and z_max > z_min");

  const std::size_t none = mesh.num_elements();
  slice_samples out;
  out.grid = grid;
  out.no_element = none;
  out.value.assign(grid.size(), std::numeric_limits<real>::quiet_NaN());
  out.element.assign(grid.size(), none);
  const auto x = mesh.reference();
  const real dx = (grid.x_max - grid.x_min) / static_cast<real>(grid.nx - 1);
  const real dz = (grid.z_max - grid.z_min) / static_cast<real>(grid.nz - 1);
  constexpr real tolerance = 1e-10;
  // The grid indices of [lo, hi] along one axis, clamped to [0, n).
  auto index_range = [](real lo, real hi, real origin, real step, std::size_t n, std::size_t& first,
                        std::size_t& last) {
    const real a = std::ceil((lo - origin) / step - tolerance),
               b = std::floor((hi - origin) / step + tolerance);
    if (b < 0 || a > static_cast<real>(n - 1) || a > b) return false;
    first = static_cast<std::size_t>(std::max(real(0), a));
    last = static_cast<std::size_t>(std::min(static_cast<real>(n - 1), b));
    return true;
  };
  for (std::size_t e = 0; e < mesh.num_elements(); ++e) {
    const auto& nd = mesh.nodes(e);
    vec3 lo = x[nd[0]], hi = x[nd[0]];
    for (int a = 1; a < 4; ++a) {
      lo = lo.cwiseMin(x[nd[a]]);
      hi = hi.cwiseMax(x[nd[a]]);
    }
    const real size = (hi - lo).maxCoeff();
    if (grid.y < lo.y() - tolerance * size || grid.y > hi.y() + tolerance * size) continue;
    std::size_t i0 = 0, i1 = 0, k0 = 0, k1 = 0;
    if (!index_range(lo.x() - tolerance * size, hi.x() + tolerance * size, grid.x_min, dx, grid.nx, i0, i1) ||
        !index_range(lo.z() - tolerance * size, hi.z() + tolerance * size, grid.z_min, dz, grid.nz, k0, k1))
      continue;
    mat3 dm;
    dm.col(0) = x[nd[1]] - x[nd[0]];
    dm.col(1) = x[nd[2]] - x[nd[0]];
    dm.col(2) = x[nd[3]] - x[nd[0]];
    const mat3 inv = dm.inverse();
    for (std::size_t k = k0; k <= k1; ++k)
      for (std::size_t i = i0; i <= i1; ++i) {
        const std::size_t p = k * grid.nx + i;
        if (out.element[p] != none) continue;
        const vec3 l = inv * (vec3{grid.x(i), grid.y, grid.z(k)} - x[nd[0]]);
        const real l0 = 1 - l.sum();
        if (l0 < -tolerance || l.minCoeff() < -tolerance) continue;
        out.element[p] = e;
        out.value[p] = l0 * node_values[nd[0]] + l[0] * node_values[nd[1]] + l[1] * node_values[nd[2]] +
                       l[2] * node_values[nd[3]];
      }
  }
  return out;
}

}  // namespace granulartriax::strain
