// SPDX-License-Identifier: MIT
// Delaunay tetrahedralisation of the reference particle centres (CGAL), filtered by aspect ratio.
#pragma once

#ifndef GRANULARTRIAX_HAS_CGAL
#error "granulartriax/strain needs CGAL: link granulartriax::strain"
#endif

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/strain/aspect_ratio.hpp>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/spatial_sort.h>
#include <boost/property_map/property_map.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace granulartriax::strain {

/// How the reference mesh is built.
struct mesh_options {
  /// Elements whose aspect_ratio() (R / 3r, 1 for the regular tetrahedron) exceeds this are
  /// dropped [-]; the paper used 5. Must be >= 1; +infinity keeps every element that is not
  /// flat in floating point (flat elements, with an infinite ratio, are always dropped).
  real max_aspect_ratio = 5;
};

/// The constant-strain tetrahedra of a reference configuration: the finite cells of the Delaunay
/// tetrahedralisation (CGAL, exact predicates) of the particle centres, less those whose aspect
/// ratio exceeds mesh_options::max_aspect_ratio. Node k is row k of the reference arrays given
/// to the constructor. Per kept element it stores only the four nodes (16 bytes); the reference
/// volume, the aspect ratio and the inverse of the reference edge matrix
/// Dm = [X1-X0, X2-X0, X3-X0] are recomputed from the reference positions when asked (a few
/// dozen flops), which costs less than writing and reading back 100 bytes per element: a mesh of
/// N particles has about 6.5 N elements (see bench/README.md). The CGAL triangulation itself is
/// not kept.
class delaunay_mesh {
public:
  /// Builds the mesh of the particles with `ids` at `reference` [m]. Throws config_error when the
  /// sizes differ, there are fewer than 4 particles, an id repeats, a position is not finite,
  /// two particles share a position, all points are coplanar, or the options are invalid.
  delaunay_mesh(std::span<const particle_id> ids, std::span<const vec3> reference,
                const mesh_options& options = {})
      : m_options(options) {
    const std::string who = "granulartriax::strain::delaunay_mesh: ";
    if (!(options.max_aspect_ratio >= 1))
      throw config_error(who + "max_aspect_ratio must be >= 1 (1 is the regular tetrahedron), got " +
                         std::to_string(options.max_aspect_ratio));
    if (ids.size() != reference.size())
      throw config_error(who + std::to_string(ids.size()) + " ids but " + std::to_string(reference.size()) +
                         " reference positions");
    const std::size_t n = ids.size();
    if (n < 4)
      throw config_error(who + "a tetrahedral mesh needs at least 4 particles, got " + std::to_string(n));
    if (n > std::numeric_limits<index_t>::max())
      throw config_error(who + "too many particles for a 32-bit node index: " + std::to_string(n));

    m_ids.assign(ids.begin(), ids.end());
    m_reference.assign(reference.begin(), reference.end());
    // Ids to nodes: a direct table when the ids are dense (1..N, as DEM codes number them), a
    // hash map otherwise.
    const auto [lo, hi] = std::minmax_element(m_ids.begin(), m_ids.end());
    const std::uint64_t span = static_cast<std::uint64_t>(*hi) - static_cast<std::uint64_t>(*lo);
    if (span < 2 * static_cast<std::uint64_t>(n) + 1024) {
      m_first_id = *lo;
      m_node_of_id.assign(static_cast<std::size_t>(span) + 1, no_node);
    } else {
      m_index_of.reserve(n);
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!m_reference[i].allFinite())
        throw config_error(who + "particle " + std::to_string(m_ids[i]) + " (row " + std::to_string(i) +
                           ") has a non-finite reference position");
      index_t& node = m_node_of_id.empty() ? m_index_of.try_emplace(m_ids[i], no_node).first->second
                                           : m_node_of_id[offset_of(m_ids[i])];
      if (node != no_node)
        throw config_error(who + "duplicate id " + std::to_string(m_ids[i]) +
                           " in the reference configuration (rows " + std::to_string(node) + " and " +
                           std::to_string(i) + ")");
      node = static_cast<index_t>(i);
    }
    build();
  }

  /// Number of nodes (particles of the reference configuration).
  [[nodiscard]] std::size_t num_nodes() const noexcept { return m_ids.size(); }
  /// Number of kept elements.
  [[nodiscard]] std::size_t num_elements() const noexcept { return m_nodes.size(); }
  /// Number of finite Delaunay cells before the aspect-ratio filter.
  [[nodiscard]] std::size_t num_cells() const noexcept { return m_cells; }
  /// Number of cells dropped by the aspect-ratio filter (num_cells() - num_elements()).
  [[nodiscard]] std::size_t num_dropped() const noexcept { return m_cells - m_nodes.size(); }
  [[nodiscard]] const mesh_options& options() const noexcept { return m_options; }

  /// Ids of the nodes, in node order.
  [[nodiscard]] std::span<const particle_id> ids() const noexcept { return m_ids; }
  /// Reference positions [m] of the nodes, in node order.
  [[nodiscard]] std::span<const vec3> reference() const noexcept { return m_reference; }
  /// The four nodes of kept element e (positively oriented in the reference configuration).
  [[nodiscard]] const std::array<index_t, 4>& nodes(std::size_t e) const { return m_nodes[e]; }
  /// Reference volume [m^3] of kept element e.
  [[nodiscard]] real volume(std::size_t e) const { return std::abs(reference_edges(e).determinant()) / 6; }
  /// Aspect ratio [-] of kept element e in the reference configuration.
  [[nodiscard]] real aspect_ratio(std::size_t e) const {
    const auto& nd = m_nodes[e];
    return strain::aspect_ratio(m_reference[nd[0]], m_reference[nd[1]], m_reference[nd[2]],
                                m_reference[nd[3]]);
  }
  /// Aspect ratios of the cells the filter dropped (for diagnostics), in no particular order.
  [[nodiscard]] std::span<const real> dropped_aspect_ratios() const noexcept { return m_dropped_aspect; }

  /// Node index of particle `id`, or num_nodes() when the reference has no such particle.
  [[nodiscard]] std::size_t index_of(particle_id id) const {
    if (m_node_of_id.empty()) {
      const auto it = m_index_of.find(id);
      return it == m_index_of.end() ? num_nodes() : it->second;
    }
    const std::uint64_t k = offset_of(id);  // wraps to a large value below the first id
    const index_t node = k < m_node_of_id.size() ? m_node_of_id[static_cast<std::size_t>(k)] : no_node;
    return node == no_node ? num_nodes() : node;
  }

  /// Deformation gradient [-] of kept element e: F = [x1-x0, x2-x0, x3-x0] Dm^-1, with `current`
  /// the positions [m] in node order.
  [[nodiscard]] mat3 deformation_gradient(std::size_t e, std::span<const vec3> current) const {
    const auto& nd = m_nodes[e];
    mat3 ds;
    ds.col(0) = current[nd[1]] - current[nd[0]];
    ds.col(1) = current[nd[2]] - current[nd[0]];
    ds.col(2) = current[nd[3]] - current[nd[0]];
    return ds * reference_edges(e).inverse();
  }

  /// The positions of another configuration, given as (ids, positions) rows in any order,
  /// rearranged into node order: particles are matched by id, not by row. Throws config_error
  /// when the sizes differ, an id repeats, a position is not finite, or an id of either
  /// configuration is missing from the other (the message lists the first few).
  [[nodiscard]] std::vector<vec3> match(std::span<const particle_id> ids,
                                        std::span<const vec3> positions) const {
    const std::string who = "granulartriax::strain::delaunay_mesh::match: ";
    if (ids.size() != positions.size())
      throw config_error(who + std::to_string(ids.size()) + " ids but " + std::to_string(positions.size()) +
                         " positions");
    const std::size_t n = num_nodes();
    std::vector<vec3> out(n, vec3::Constant(std::numeric_limits<real>::quiet_NaN()));
    std::vector<std::size_t> row_of(n, ids.size());
    std::vector<particle_id> unknown;
    for (std::size_t row = 0; row < ids.size(); ++row) {
      const std::size_t k = index_of(ids[row]);
      if (k == n) {
        unknown.push_back(ids[row]);
        continue;
      }
      if (row_of[k] != ids.size())
        throw config_error(who + "duplicate id " + std::to_string(ids[row]) +
                           " in the current configuration (rows " + std::to_string(row_of[k]) + " and " +
                           std::to_string(row) + ")");
      if (!positions[row].allFinite())
        throw config_error(who + "particle " + std::to_string(ids[row]) + " (row " + std::to_string(row) +
                           ") has a non-finite position");
      row_of[k] = row;
      out[k] = positions[row];
    }
    if (!unknown.empty())
      throw config_error(who + list(unknown) + " of the current configuration not in the reference");
    std::vector<particle_id> missing;
    for (std::size_t k = 0; k < n; ++k)
      if (row_of[k] == ids.size()) missing.push_back(m_ids[k]);
    if (!missing.empty())
      throw config_error(who + list(missing) + " of the reference missing from the current configuration");
    return out;
  }

private:
  using kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using vertex_base = CGAL::Triangulation_vertex_base_with_info_3<index_t, kernel>;
  using cell_base = CGAL::Delaunay_triangulation_cell_base_3<kernel>;
  using tds = CGAL::Triangulation_data_structure_3<vertex_base, cell_base>;
  using triangulation = CGAL::Delaunay_triangulation_3<kernel, tds>;

  /// No node (an id absent from the reference); never a node index, as they are < num_nodes() <= this.
  static constexpr index_t no_node = std::numeric_limits<index_t>::max();

  [[nodiscard]] std::uint64_t offset_of(particle_id id) const noexcept {
    return static_cast<std::uint64_t>(id) - static_cast<std::uint64_t>(m_first_id);
  }

  /// The reference edge matrix Dm = [X1-X0, X2-X0, X3-X0] of kept element e.
  [[nodiscard]] mat3 reference_edges(std::size_t e) const {
    const auto& nd = m_nodes[e];
    mat3 dm;
    dm.col(0) = m_reference[nd[1]] - m_reference[nd[0]];
    dm.col(1) = m_reference[nd[2]] - m_reference[nd[0]];
    dm.col(2) = m_reference[nd[3]] - m_reference[nd[0]];
    return dm;
  }

  static std::string list(const std::vector<particle_id>& v) {
    std::string s = std::to_string(v.size()) + (v.size() == 1 ? " id" : " ids") + " (";
    for (std::size_t i = 0; i < v.size() && i < 8; ++i) s += (i ? ", " : "") + std::to_string(v[i]);
    return s + (v.size() > 8 ? ", ...)" : ")");
  }

  void build() {
    const std::string who = "granulartriax::strain::delaunay_mesh: ";
    const std::size_t n = m_ids.size();
    triangulation dt;
    {
      // What dt.insert(first, last) does with a range of (point, info) pairs, without its copies
      // into vectors grown by push_back: sort the node indices spatially, insert in that order,
      // each insertion starting from the previous vertex, and set the vertex info to the node.
      std::vector<kernel::Point_3> points;
      points.reserve(n);
      for (const vec3& p : m_reference) points.emplace_back(p.x(), p.y(), p.z());
      std::vector<index_t> order(n);
      std::iota(order.begin(), order.end(), index_t{0});
      using point_map =
          boost::iterator_property_map<const kernel::Point_3*, boost::typed_identity_property_map<index_t>,
                                       kernel::Point_3, const kernel::Point_3&>;
      CGAL::spatial_sort<CGAL::Sequential_tag>(
          order.begin(), order.end(),
          CGAL::Spatial_sort_traits_adapter_3<kernel, point_map>(point_map(points.data())));
      triangulation::Vertex_handle hint;
      for (const index_t i : order) {
        hint = dt.insert(points[i], hint);
        // A repeated position returns the vertex already there, which then names the later
        // particle: the check below finds the particle left without a vertex.
        if (hint != triangulation::Vertex_handle()) hint->info() = i;
      }
    }
    if (dt.number_of_vertices() != n) {
      // CGAL keeps one vertex per position: find a particle that lost its vertex.
      std::vector<bool> present(n, false);
      for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) present[v->info()] = true;
      for (std::size_t i = 0; i < n; ++i)
        if (!present[i]) {
          const auto& p = m_reference[i];
          const auto v = dt.nearest_vertex(kernel::Point_3(p.x(), p.y(), p.z()));
          throw config_error(who + "particles " + std::to_string(m_ids[i]) + " and " +
                             std::to_string(m_ids[v->info()]) + " have the same reference position (" +
                             std::to_string(n - dt.number_of_vertices()) + " duplicated positions in all)");
        }
    }
    if (dt.dimension() < 3)
      throw config_error(who + "all " + std::to_string(n) + " reference points are " +
                         (dt.dimension() == 2   ? "coplanar"
                          : dt.dimension() == 1 ? "collinear"
                                                : "coincident") +
                         ": no tetrahedron can be formed");

    m_cells = dt.number_of_finite_cells();
    m_nodes.reserve(m_cells);
    for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
      const std::array<index_t, 4> nd{c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(),
                                      c->vertex(3)->info()};
      // The vertices hold the same coordinates as m_reference[nd[k]], and are already in cache.
      const auto at = [&](int k) {
        const auto& p = c->vertex(k)->point();
        return vec3{p.x(), p.y(), p.z()};
      };
      const real ratio = strain::aspect_ratio(at(0), at(1), at(2), at(3));
      if (!(ratio <= m_options.max_aspect_ratio) || !std::isfinite(ratio)) {
        m_dropped_aspect.push_back(ratio);
        continue;
      }
      m_nodes.push_back(nd);
    }
  }

  mesh_options m_options;
  std::vector<particle_id> m_ids;
  std::vector<vec3> m_reference;
  particle_id m_first_id = 0;                           ///< smallest id, when m_node_of_id is used
  std::vector<index_t> m_node_of_id;                    ///< node of id m_first_id + k (dense ids), else empty
  std::unordered_map<particle_id, index_t> m_index_of;  ///< node of each id, when the ids are sparse
  std::vector<std::array<index_t, 4>> m_nodes;
  std::vector<real> m_dropped_aspect;
  std::size_t m_cells = 0;
};

}  // namespace granulartriax::strain
