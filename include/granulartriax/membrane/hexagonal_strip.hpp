// SPDX-License-Identifier: MIT
// hexagonal_strip: a flat rectangular patch of the membrane lattice with two gripped ends, for
// the paper's uniaxial tensile calibration of the bonds (section 3.2, 8 mm x 4 mm strip).
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/membrane/concepts.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace granulartriax::membrane {

/// A flat strip of membrane particles in the plane z = origin.z. SI units.
struct hexagonal_strip_params {
  real length = 8e-3;             ///< L: gauge length along x, between the grips [m]
  real width = 4e-3;              ///< W: width along y [m]
  real particle_radius = 0.5e-3;  ///< r_m [m]; the lattice spacing is 2 r_m
  vec3 origin = vec3::Zero();     ///< centre of the first particle of the first row [m]
  material::material_id material = 0;
  real bond_formation_factor = 1.5;  ///< bonds within factor (r_i + r_j), as the cylinder
  /// Flags of the first particle of every row (the fixed grip): fixed, and tagged like the
  /// bottom ring of a cylindrical membrane, as both are clamped edges.
  std::uint32_t left_grip_groups = storage::group_fixed | storage::group_bottom_ring;
  /// Flags of the last particle of every row (the pulled grip).
  std::uint32_t right_grip_groups = storage::group_fixed | storage::group_top_ring;
  std::int32_t species = 0;
};

/// The strip's lattice in numbers.
struct strip_layout {
  std::size_t rows = 0;       ///< rows along x, round(W / row_pitch)
  std::size_t per_row = 0;    ///< particles per row, round(L / spacing) + 1
  std::size_t particles = 0;  ///< rows x per_row
  std::size_t bonds = 0;      ///< first-neighbour pairs: rows (per_row - 1) + (rows - 1)(2 per_row - 1)
  real spacing = 0;           ///< a = 2 r_m, centre distance along a row [m]
  real row_pitch = 0;         ///< sqrt(3)/2 a, distance between rows [m]
  real width = 0;             ///< rows x row_pitch, the width of continuum the rows stand for [m]
  real gauge_length = 0;      ///< (per_row - 1) a, distance between the two grips of every row [m]
};

/// Lays out a strip of the membrane lattice with bonds along its length: rows parallel to x
/// (the pull direction) with spacing a = 2 r_m, odd rows shifted by a/2 along x, rows sqrt(3)/2 a
/// apart along y, every row with the same number of particles. The first particle of each row
/// forms the left grip and the last the right grip (a zig-zag edge each, as the rows alternate);
/// each row spans gauge_length between its grips. Each row stands for a band of the membrane
/// sqrt(3)/2 a wide, so the strip represents a sheet layout().width wide and
/// layout().gauge_length long, the closest the lattice comes to W x L.
/// Pulled along x, every bond of this orientation lengthens (for a lattice Poisson ratio below
/// 1/3), so neighbours never come into contact. Models MembraneBuilder (without a specimen).
class hexagonal_strip {
public:
  /// Validates the parameters and computes the layout; throws config_error naming the parameter.
  explicit hexagonal_strip(hexagonal_strip_params p) : m_p(p) {
    const std::string who = "granulartriax::membrane::hexagonal_strip: ";
    if (!(p.particle_radius > 0) || !std::isfinite(p.particle_radius))
      throw config_error(who + "particle_radius must be positive, got " + std::to_string(p.particle_radius) +
                         " m");
    const real a = 2 * p.particle_radius, h = std::sqrt(real(3)) / 2 * a;
    if (!(p.length >= a / 2) || !std::isfinite(p.length))
      throw config_error(who + "length must be at least half a lattice spacing (" + std::to_string(a / 2) +
                         " m), got " + std::to_string(p.length) + " m");
    if (!(p.width >= h / 2) || !std::isfinite(p.width))
      throw config_error(who + "width must be at least half a row pitch (" + std::to_string(h / 2) +
                         " m), got " + std::to_string(p.width) + " m");
    if (!p.origin.allFinite()) throw config_error(who + "origin must be finite");
    if (!(p.bond_formation_factor > 0) || !std::isfinite(p.bond_formation_factor))
      throw config_error(who + "bond_formation_factor must be positive, got " +
                         std::to_string(p.bond_formation_factor));
    m_layout.spacing = a;
    m_layout.row_pitch = h;
    m_layout.rows = static_cast<std::size_t>(std::round(p.width / h));
    m_layout.per_row = static_cast<std::size_t>(std::round(p.length / a)) + 1;
    m_layout.particles = m_layout.rows * m_layout.per_row;
    m_layout.bonds =
        m_layout.rows * (m_layout.per_row - 1) + (m_layout.rows - 1) * (2 * m_layout.per_row - 1);
    m_layout.width = static_cast<real>(m_layout.rows) * h;
    m_layout.gauge_length = static_cast<real>(m_layout.per_row - 1) * a;
  }

  [[nodiscard]] const hexagonal_strip_params& params() const noexcept { return m_p; }
  [[nodiscard]] const strip_layout& layout() const noexcept { return m_layout; }

  /// The strip's particles, row by row from y = origin.y, each row from its left grip.
  [[nodiscard]] std::vector<storage::particle_init> particles() const {
    std::vector<storage::particle_init> out;
    out.reserve(m_layout.particles);
    for (std::size_t k = 0; k < m_layout.rows; ++k)
      for (std::size_t j = 0; j < m_layout.per_row; ++j) {
        storage::particle_init q;
        const real x = (static_cast<real>(j) + (k % 2 == 1 ? real(0.5) : real(0))) * m_layout.spacing;
        q.position = m_p.origin + vec3(x, static_cast<real>(k) * m_layout.row_pitch, 0);
        q.radius = m_p.particle_radius;
        q.material = m_p.material;
        q.groups = storage::group_membrane;
        if (j == 0) q.groups |= m_p.left_grip_groups;
        if (j + 1 == m_layout.per_row) q.groups |= m_p.right_grip_groups;
        q.species = m_p.species;
        out.push_back(q);
      }
    return out;
  }

  [[nodiscard]] real bond_formation_factor() const noexcept { return m_p.bond_formation_factor; }
  [[nodiscard]] std::size_t expected_bonds() const noexcept { return m_layout.bonds; }
  /// A calibration strip holds no specimen: nothing to check.
  void check_specimen(const storage::particle_store&) const {}

private:
  hexagonal_strip_params m_p;
  strip_layout m_layout;
};

static_assert(MembraneBuilder<hexagonal_strip>);

}  // namespace granulartriax::membrane
