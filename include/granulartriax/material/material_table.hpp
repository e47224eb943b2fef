// SPDX-License-Identifier: MIT
// Materials (E, nu, rho) and the per-pair interaction table with the mixed constants of the
// Hertz-Mindlin law (E*, G*, beta) precomputed, as the contact kernel reads them.
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

namespace granulartriax::material {

/// Index of a material in a material_table.
using material_id = std::uint16_t;

/// Bulk elastic properties of one material.
struct material {
  std::string name;         ///< label used in messages and outputs
  real youngs_modulus = 0;  ///< E [Pa]
  real poisson_ratio = 0;   ///< nu [-], in (-1, 0.5)
  real density = 0;         ///< rho [kg/m^3]

  /// Shear modulus G = E / (2 (1 + nu)) [Pa].
  [[nodiscard]] real shear_modulus() const { return youngs_modulus / (2 * (1 + poisson_ratio)); }
};

/// Interaction properties of one pair of materials (symmetric).
struct pair_properties {
  real restitution = 1;       ///< coefficient of restitution e [-], in (0, 1]
  real static_friction = 0;   ///< Coulomb coefficient mu_s [-], >= 0
  real rolling_friction = 0;  ///< constant-torque rolling coefficient mu_r [-], >= 0
};

/// Mixed constants of one pair, what the contact kernel reads per contact.
struct pair_constants {
  real effective_youngs = 0;  ///< E* = 1 / ((1-nu_i^2)/E_i + (1-nu_j^2)/E_j) [Pa]
  real effective_shear = 0;   ///< G* = 1 / ((2-nu_i)/G_i + (2-nu_j)/G_j) [Pa] (Mindlin)
  real beta = 0;              ///< ln e / sqrt(ln^2 e + pi^2) [-], <= 0 (paper eq. 3-4)
  real static_friction = 0;   ///< mu_s [-]
  real rolling_friction = 0;  ///< mu_r [-]
  real restitution = 1;       ///< e [-]
};

/// Damping ratio beta = ln e / sqrt(ln^2 e + pi^2) of the restitution damping (paper eq. 3-4;
/// the paper prints the denominator without the root, the EDEM/Tsuji form has it).
inline real restitution_beta(real e) {
  const real l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi_v<real> * std::numbers::pi_v<real>);
}

/// A set of materials and the symmetric table of their pair properties.
class material_table {
public:
  /// Adds a material; throws config_error when E, rho are not positive or nu is not in (-1, 0.5).
  material_id add(material m) {
    const std::string who = "granulartriax::material_table: material '" + m.name + "': ";
    if (!(m.youngs_modulus > 0) || !std::isfinite(m.youngs_modulus))
      throw config_error(who + "Young's modulus must be positive, got " + std::to_string(m.youngs_modulus) +
                         " Pa");
    if (!(m.poisson_ratio > -1 && m.poisson_ratio < 0.5))
      throw config_error(who + "Poisson ratio must lie in (-1, 0.5), got " + std::to_string(m.poisson_ratio));
    if (!(m.density > 0) || !std::isfinite(m.density))
      throw config_error(who + "density must be positive, got " + std::to_string(m.density) + " kg/m^3");
    m_materials.push_back(std::move(m));
    const std::size_t n = m_materials.size();
    std::vector<pair_properties> props(n * n);
    std::vector<bool> set(n * n, false);
    for (std::size_t a = 0; a + 1 < n; ++a)
      for (std::size_t b = 0; b + 1 < n; ++b) {
        props[a * n + b] = m_props[a * (n - 1) + b];
        set[a * n + b] = m_set[a * (n - 1) + b];
      }
    m_props = std::move(props);
    m_set = std::move(set);
    recompute();
    return static_cast<material_id>(n - 1);
  }

  /// Sets the properties of the pair (a, b) and (b, a). Throws config_error on e outside (0, 1]
  /// or a negative friction coefficient.
  void set_pair(material_id a, material_id b, pair_properties p) {
    check_id(a);
    check_id(b);
    const std::string who =
        "granulartriax::material_table: pair '" + m_materials[a].name + "'-'" + m_materials[b].name + "': ";
    if (!(p.restitution > 0 && p.restitution <= 1))
      throw config_error(who + "coefficient of restitution must lie in (0, 1], got " +
                         std::to_string(p.restitution));
    if (!(p.static_friction >= 0) || !std::isfinite(p.static_friction))
      throw config_error(who + "static friction must be >= 0, got " + std::to_string(p.static_friction));
    if (!(p.rolling_friction >= 0) || !std::isfinite(p.rolling_friction))
      throw config_error(who + "rolling friction must be >= 0, got " + std::to_string(p.rolling_friction));
    const std::size_t n = size();
    m_props[a * n + b] = m_props[b * n + a] = p;
    m_set[a * n + b] = m_set[b * n + a] = true;
    recompute();
  }

  [[nodiscard]] std::size_t size() const noexcept { return m_materials.size(); }
  [[nodiscard]] const material& operator[](material_id a) const {
    check_id(a);
    return m_materials[a];
  }
  [[nodiscard]] const pair_properties& pair(material_id a, material_id b) const {
    return m_props[a * size() + b];
  }
  /// Whether set_pair was called for (a, b); unset pairs are frictionless and elastic.
  [[nodiscard]] bool pair_is_set(material_id a, material_id b) const { return m_set[a * size() + b]; }
  /// Mixed constants of the pair (a, b), precomputed.
  [[nodiscard]] const pair_constants& constants(material_id a, material_id b) const noexcept {
    return m_constants[a * size() + b];
  }
  /// Row-major table of all pair constants, size() x size(), for the kernel.
  [[nodiscard]] const pair_constants* constants_data() const noexcept { return m_constants.data(); }

  /// Id of the material with this name; throws config_error when there is none.
  [[nodiscard]] material_id find(const std::string& name) const {
    for (std::size_t a = 0; a < size(); ++a)
      if (m_materials[a].name == name) return static_cast<material_id>(a);
    throw config_error("granulartriax::material_table: no material named '" + name + "'");
  }

private:
  void check_id(material_id a) const {
    if (a >= size())
      throw config_error("granulartriax::material_table: material id " + std::to_string(a) +
                         " out of range (" + std::to_string(size()) + " materials)");
  }

  void recompute() {
    const std::size_t n = size();
    m_constants.assign(n * n, {});
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = 0; b < n; ++b) {
        const material& i = m_materials[a];
        const material& j = m_materials[b];
        const pair_properties& p = m_props[a * n + b];
        pair_constants& c = m_constants[a * n + b];
        c.effective_youngs = 1 / ((1 - i.poisson_ratio * i.poisson_ratio) / i.youngs_modulus +
                                  (1 - j.poisson_ratio * j.poisson_ratio) / j.youngs_modulus);
        c.effective_shear =
            1 / ((2 - i.poisson_ratio) / i.shear_modulus() + (2 - j.poisson_ratio) / j.shear_modulus());
        c.beta = restitution_beta(p.restitution);
        c.static_friction = p.static_friction;
        c.rolling_friction = p.rolling_friction;
        c.restitution = p.restitution;
      }
  }

  std::vector<material> m_materials;
  std::vector<pair_properties> m_props;
  std::vector<bool> m_set;
  std::vector<pair_constants> m_constants;
};

}  // namespace granulartriax::material
