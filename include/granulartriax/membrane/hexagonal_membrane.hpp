// SPDX-License-Identifier: MIT
// hexagonal_membrane: a cylinder of membrane particles in hexagonal close packing around the
// specimen (paper section 3.2), rings closing without a seam, end rings clamped to the platens.
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/membrane/concepts.hpp>
#include <granulartriax/membrane/specimen_extent.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace granulartriax::membrane {

/// How a hexagonal_membrane picks its two integer counts, particles per ring and rings.
enum class spacing_rule {
  /// The largest counts at which no two neighbours overlap at rest: centre distances >= 2 r_m,
  /// so the rings close with gaps of at most about 2 r_m / n (4 um for the paper's membrane)
  /// and nothing is pre-loaded.
  no_overlap,
  /// The counts whose arc spacing 2 pi R / n and ring pitch are nearest 2 r_m and sqrt(3)/2 of
  /// the spacing. Neighbours may then overlap at rest by up to about 1 % of r_m, which their
  /// Hertz contact turns into a pre-tension of the bonds (0.5 mN on average, up to 3 mN, for the
  /// paper's membrane, which bulges by up to 0.2 mm when released).
  nearest,
};

/// Where and of what the cylindrical membrane is made. SI units.
struct hexagonal_membrane_params {
  /// R: radius of the cylinder through the particle centres [m]. To enclose a specimen of
  /// outer radius R_s, R >= R_s + particle_radius (the paper: 19 mm + 0.5 mm for its 38 mm
  /// specimens).
  real radius = 0;
  real z_bottom = 0;  ///< centre height of the bottom ring [m] (platen + particle_radius to rest on it)
  real z_top = 0;     ///< centre height of the top ring [m] (platen - particle_radius to touch it)
  real particle_radius = 0.5e-3;       ///< r_m [m] (the paper: 0.5 mm, a third of its smallest grain)
  real centre_x = 0;                   ///< axis position [m]
  real centre_y = 0;                   ///< axis position [m]
  real angle = 0;                      ///< angle of the first particle of the bottom ring [rad]
  material::material_id material = 0;  ///< the membrane material (paper_table_1().membrane)
  /// Particles whose centres lie within factor (r_i + r_j) are bonded: 1.5 in the paper (a bond
  /// formation radius of 150 % of the particle radius), which bonds exactly the six neighbours.
  real bond_formation_factor = 1.5;
  /// How the counts per ring and of rings are chosen (see spacing_rule).
  spacing_rule spacing = spacing_rule::no_overlap;
  std::int32_t species = 0;  ///< label written to snapshots
};

/// The lattice a hexagonal_membrane lays out, in numbers.
struct hexagonal_layout {
  std::size_t per_ring = 0;   ///< particles per ring (integer, so rings close without a seam)
  std::size_t rings = 0;      ///< number of rings, bottom and top included
  std::size_t particles = 0;  ///< per_ring x rings
  std::size_t bonds = 0;      ///< first-neighbour pairs: per_ring (3 rings - 2)
  real nominal_spacing = 0;   ///< 2 r_m [m]
  real arc_spacing = 0;       ///< 2 pi R / per_ring, along the circle [m]
  real spacing = 0;           ///< centre distance within a ring (the chord 2 R sin(pi/per_ring)) [m]
  real pitch = 0;             ///< axial distance between rings, (z_top - z_bottom) / (rings - 1) [m]
  real diagonal_spacing = 0;  ///< centre distance to the neighbours in the adjacent rings [m]
  /// Largest overlap of neighbours at rest, over r_m [-] (0 when none overlap). Bonds take the
  /// distance at rest as their rest length, so an overlap pre-loads the contact and the bond.
  real rest_overlap = 0;
};

/// Builds the paper's membrane (section 3.2): particles of radius r_m in hexagonal close packing
/// on a cylinder of radius R about the vertical axis, from z_bottom to z_top. Each ring holds an
/// integer number n of particles, so there is no seam gap: by default the largest n whose centre
/// distance (the chord 2 R sin(pi/n)) is at least 2 r_m, or with spacing_rule::nearest the n
/// whose arc spacing 2 pi R / n is closest to 2 r_m. Odd rings are turned by half a spacing. The
/// ring pitch is (z_top - z_bottom) over an integer number of intervals, the largest giving a
/// pitch >= sqrt(3)/2 spacing (nearest: the nearest to it), so the rings end exactly at z_top. Bonds join the
/// particles within the bond formation radius (each inner particle gets its six neighbours). The bottom ring
/// is flagged group_bottom_ring | group_fixed, the top ring group_top_ring | group_fixed: they are not
/// integrated and move with the velocity they are given, the platens' (tie_rings_to_platens). Models
/// MembraneBuilder; add it to a simulation with membrane::build().
class hexagonal_membrane {
public:
  /// Validates the parameters and computes the layout; throws config_error naming the parameter.
  explicit hexagonal_membrane(hexagonal_membrane_params p) : m_p(p) {
    const std::string who = "granulartriax::membrane::hexagonal_membrane: ";
    if (!(p.radius > 0) || !std::isfinite(p.radius))
      throw config_error(who + "radius must be positive, got " + std::to_string(p.radius) + " m");
    if (!(p.particle_radius > 0) || !std::isfinite(p.particle_radius))
      throw config_error(who + "particle_radius must be positive, got " + std::to_string(p.particle_radius) +
                         " m");
    if (!std::isfinite(p.z_bottom) || !std::isfinite(p.z_top) || !(p.z_top > p.z_bottom))
      throw config_error(who + "z_top (" + std::to_string(p.z_top) + " m) must lie above z_bottom (" +
                         std::to_string(p.z_bottom) + " m)");
    if (!std::isfinite(p.centre_x) || !std::isfinite(p.centre_y) || !std::isfinite(p.angle))
      throw config_error(who + "centre_x, centre_y and angle must be finite");
    if (!(p.bond_formation_factor > 0) || !std::isfinite(p.bond_formation_factor))
      throw config_error(who + "bond_formation_factor must be positive, got " +
                         std::to_string(p.bond_formation_factor));
    const real pi = std::numbers::pi_v<real>;
    const real r = p.particle_radius, R = p.radius, two_r = 2 * r;
    auto chord = [&](real n) { return 2 * R * std::sin(pi / n); };
    if (R < two_r)
      throw config_error(who + "radius " + std::to_string(R) + " m is too small for particles of radius " +
                         std::to_string(r) +
                         " m: a ring needs at least 6 of them (radius >= 2 particle_radius)");
    // Particles per ring.
    const real circumference = 2 * pi * R;
    std::size_t n = 0;
    if (p.spacing == spacing_rule::nearest) {
      const real exact = circumference / two_r;
      const real lo = std::max<real>(6, std::floor(exact)), hi = std::max<real>(6, std::ceil(exact));
      n = static_cast<std::size_t>(
          std::abs(circumference / lo - two_r) <= std::abs(circumference / hi - two_r) ? lo : hi);
    } else {
      n = static_cast<std::size_t>(std::floor(circumference / two_r)) + 1;
      while (n > 6 && chord(static_cast<real>(n)) < two_r) --n;
    }
    m_layout.per_ring = n;
    m_layout.nominal_spacing = two_r;
    m_layout.arc_spacing = circumference / static_cast<real>(n);
    m_layout.spacing = chord(static_cast<real>(n));
    // Rings.
    const real height = p.z_top - p.z_bottom;
    const real pitch0 = std::sqrt(real(3)) / 2 * m_layout.spacing;
    const real intervals = p.spacing == spacing_rule::no_overlap ? std::floor(height / pitch0 * (1 + 1e-12))
                                                                 : std::round(height / pitch0);
    if (intervals < 1)
      throw config_error(who + "z_top - z_bottom = " + std::to_string(height) +
                         " m holds less than one ring pitch (" + std::to_string(pitch0) +
                         " m): at least two rings are needed");
    m_layout.rings = static_cast<std::size_t>(intervals) + 1;
    m_layout.pitch = height / intervals;
    const real half = 2 * R * std::sin(pi / (2 * static_cast<real>(n)));
    m_layout.diagonal_spacing = std::hypot(m_layout.pitch, half);
    m_layout.particles = m_layout.per_ring * m_layout.rings;
    m_layout.bonds = m_layout.per_ring * (3 * m_layout.rings - 2);
    const real closest = std::min(m_layout.spacing, m_layout.diagonal_spacing);
    m_layout.rest_overlap = std::max<real>(0, (two_r - closest) / r);
  }

  /// The membrane of the triaxial protocol: the paper's spacing and bond formation factor on the
  /// cylinder asked for.
  [[nodiscard]] static hexagonal_membrane around(const membrane_cylinder& c) {
    return hexagonal_membrane({.radius = c.radius,
                               .z_bottom = c.z_bottom,
                               .z_top = c.z_top,
                               .particle_radius = c.particle_radius,
                               .centre_x = c.centre_x,
                               .centre_y = c.centre_y,
                               .material = c.material,
                               .species = c.species});
  }

  [[nodiscard]] const hexagonal_membrane_params& params() const noexcept { return m_p; }
  [[nodiscard]] const hexagonal_layout& layout() const noexcept { return m_layout; }

  /// The membrane's particles, ring by ring from the bottom, counter-clockwise in each ring.
  [[nodiscard]] std::vector<storage::particle_init> particles() const {
    std::vector<storage::particle_init> out;
    out.reserve(m_layout.particles);
    const real pi = std::numbers::pi_v<real>;
    const real n = static_cast<real>(m_layout.per_ring);
    for (std::size_t k = 0; k < m_layout.rings; ++k) {
      const real z =
          k + 1 == m_layout.rings ? m_p.z_top : m_p.z_bottom + static_cast<real>(k) * m_layout.pitch;
      std::uint32_t groups = storage::group_membrane;
      if (k == 0) groups |= storage::group_bottom_ring | storage::group_fixed;
      if (k + 1 == m_layout.rings) groups |= storage::group_top_ring | storage::group_fixed;
      const real shift = (k % 2 == 1) ? pi / n : 0;
      for (std::size_t j = 0; j < m_layout.per_ring; ++j) {
        const real theta = m_p.angle + shift + 2 * pi * static_cast<real>(j) / n;
        storage::particle_init q;
        q.position =
            vec3(m_p.centre_x + m_p.radius * std::cos(theta), m_p.centre_y + m_p.radius * std::sin(theta), z);
        q.radius = m_p.particle_radius;
        q.material = m_p.material;
        q.groups = groups;
        q.species = m_p.species;
        out.push_back(q);
      }
    }
    return out;
  }

  /// The lattice's triangles, two per particle and ring interval (2 per_ring (rings - 1)), as
  /// store slots when the membrane's first particle sits at slot `first` (build_result::first),
  /// each ordered so that its area vector (b - a) x (c - a) points away from the axis: what
  /// confinement::follower_pressure loads.
  [[nodiscard]] std::vector<std::array<index_t, 3>> triangles(index_t first = 0) const {
    const std::size_t n = m_layout.per_ring;
    const std::vector<storage::particle_init> ps = particles();
    auto slot = [&](std::size_t ring, std::size_t j) { return ring * n + j % n; };
    std::vector<std::array<index_t, 3>> out;
    out.reserve(2 * n * (m_layout.rings - 1));
    for (std::size_t k = 0; k + 1 < m_layout.rings; ++k)
      for (std::size_t j = 0; j < n; ++j) {
        std::array<std::array<std::size_t, 3>, 2> t;
        if (k % 2 == 0)  // ring k+1 is turned by half a spacing: its j lies between k's j and j+1
          t = {{{slot(k, j), slot(k, j + 1), slot(k + 1, j)},
                {slot(k + 1, j), slot(k, j + 1), slot(k + 1, j + 1)}}};
        else  // ring k is the turned one: its j lies between k+1's j and j+1
          t = {{{slot(k, j), slot(k + 1, j + 1), slot(k + 1, j)},
                {slot(k, j), slot(k, j + 1), slot(k + 1, j + 1)}}};
        for (auto& v : t) {
          const vec3 &a = ps[v[0]].position, &b = ps[v[1]].position, &c = ps[v[2]].position;
          const vec3 centroid = (a + b + c) / 3;
          const vec3 radial(centroid.x() - m_p.centre_x, centroid.y() - m_p.centre_y, 0);
          if ((b - a).cross(c - a).dot(radial) < 0) std::swap(v[1], v[2]);
          out.push_back({static_cast<index_t>(first + v[0]), static_cast<index_t>(first + v[1]),
                         static_cast<index_t>(first + v[2])});
        }
      }
    return out;
  }

  [[nodiscard]] real ring_pitch() const noexcept { return m_layout.pitch; }
  [[nodiscard]] real bond_formation_factor() const noexcept { return m_p.bond_formation_factor; }
  [[nodiscard]] std::size_t expected_bonds() const noexcept { return m_layout.bonds; }

  /// Checks the membrane against the specimen: its inner surface, R - r_m, must enclose every
  /// grain (config_error naming `radius`), and r_m must not exceed a third of the smallest grain
  /// radius, the paper's rule, as larger membrane particles leave gaps through which grains can
  /// escape (config_error naming `particle_radius`).
  void check_specimen(const specimen_extent& e) const {
    if (e.particles == 0) return;
    const std::string who = "granulartriax::membrane::hexagonal_membrane: ";
    const real inner = m_p.radius - m_p.particle_radius;
    if (inner < e.outer_radius * (1 - 1e-12))
      throw config_error(who + "radius " + std::to_string(m_p.radius) +
                         " m leaves the membrane's inner surface at " + std::to_string(inner) +
                         " m from the axis, inside the specimen (grain " + std::to_string(e.outermost) +
                         " reaches " + std::to_string(e.outer_radius) +
                         " m): the membrane must enclose the specimen, radius >= " +
                         std::to_string(e.outer_radius + m_p.particle_radius) + " m");
    if (m_p.particle_radius > e.smallest_radius / 3 * (1 + 1e-9))
      throw config_error(
          who + "particle_radius " + std::to_string(m_p.particle_radius) +
          " m exceeds a third of the smallest grain radius (" + std::to_string(e.smallest_radius) +
          " m, grain " + std::to_string(e.smallest) +
          "): the gaps of so coarse a membrane would let grains escape (the paper's rule: r_m <= r_min / 3)");
  }

  /// Measures the specimen already in `s` (every particle that is not a membrane particle) about
  /// the membrane's axis, and checks it as the other check_specimen().
  void check_specimen(const storage::particle_store& s) const {
    check_specimen(measure_specimen(s, m_p.centre_x, m_p.centre_y));
  }

private:
  hexagonal_membrane_params m_p;
  hexagonal_layout m_layout;
};

static_assert(CylinderMembraneBuilder<hexagonal_membrane>);

}  // namespace granulartriax::membrane
