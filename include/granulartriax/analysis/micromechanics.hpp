// SPDX-License-Identifier: MIT
// Micromechanics of a packing: Love–Weber stress (whole, per species), fabric, coordination numbers,
// sliding fraction. From plain inputs, so a live store and a CSV snapshot are analysed alike.
#pragma once

#include <granulartriax/core/engineering.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace granulartriax::analysis {

/// The second body of an interaction with a wall or a platen (no particle).
inline constexpr index_t wall_body = std::numeric_limits<index_t>::max();

/// What an interaction is: a frictional contact, or a bond (which carries tension and never slides).
enum class interaction_kind : std::uint8_t { contact, bond };

/// Whether a contact slides, as the caller knows it (its contact history) or not.
enum class slip_state : std::uint8_t {
  unknown,   ///< decide from the forces: |f_t| >= mu |f_n| (sliding_rule)
  sticking,  ///< the caller says it sticks
  sliding    ///< the caller says it slides
};

/// One interaction: a contact or a bond between particles i and j, or between particle i and a
/// wall (j == wall_body).
struct interaction {
  index_t i = 0;              ///< first particle
  index_t j = wall_body;      ///< second particle, or wall_body
  vec3 point = vec3::Zero();  ///< contact point (for a bond, the point the force acts at) [m]
  vec3 force = vec3::Zero();  ///< force on particle i [N]; particle j feels -force
  interaction_kind kind = interaction_kind::contact;
  slip_state slip = slip_state::unknown;

  [[nodiscard]] bool with_wall() const noexcept { return j == wall_body; }
};

/// The particles: centre [m] and species of particle k at index k.
struct particle_view {
  std::span<const vec3> centre;           ///< [m]
  std::span<const std::int32_t> species;  ///< one per particle, or empty (then every particle is species 0)

  [[nodiscard]] std::size_t size() const noexcept { return centre.size(); }
  [[nodiscard]] std::int32_t species_of(std::size_t k) const { return species.empty() ? 0 : species[k]; }
};

/// Which interactions a quantity takes.
struct interaction_filter {
  bool contacts = true;  ///< take contacts
  bool bonds = false;    ///< take bonds
  bool walls = false;    ///< take interactions with a wall (those of the kinds above)

  [[nodiscard]] bool takes(const interaction& c) const noexcept {
    return (c.kind == interaction_kind::bond ? bonds : contacts) && (walls || !c.with_wall());
  }
};
/// Everything: what the average stress needs (each force a particle feels).
inline constexpr interaction_filter all_interactions{true, true, true};
/// Particle–particle contacts only: the usual basis of fabric and coordination numbers.
inline constexpr interaction_filter particle_contacts{true, false, false};

namespace detail {

inline constexpr real nan = std::numeric_limits<real>::quiet_NaN();

/// Throws config_error, prefixed by `who`, unless the particles and interactions are consistent:
/// one species per centre (or none), finite centres, indices in range, i != j, finite point and force.
inline void check_interactions(const particle_view& p, std::span<const interaction> c, const char* who) {
  const std::string w = std::string(who) + ": ";
  const std::size_t n = p.size();
  if (!p.species.empty() && p.species.size() != n)
    throw config_error(w + std::to_string(n) + " centres but " + std::to_string(p.species.size()) +
                       " species");
  for (std::size_t k = 0; k < n; ++k)
    if (!p.centre[k].allFinite())
      throw config_error(w + "centre of particle " + std::to_string(k) + " is not finite");
  for (std::size_t k = 0; k < c.size(); ++k) {
    const std::string row = w + "interaction " + std::to_string(k) + ": ";
    if (c[k].i >= n)
      throw config_error(row + "particle index i = " + std::to_string(c[k].i) + " is out of range (" +
                         std::to_string(n) + " particles)");
    if (!c[k].with_wall() && c[k].j >= n)
      throw config_error(row + "particle index j = " + std::to_string(c[k].j) + " is out of range (" +
                         std::to_string(n) + " particles)");
    if (c[k].j == c[k].i) throw config_error(row + "i and j are the same particle " + std::to_string(c[k].i));
    if (!c[k].point.allFinite()) throw config_error(row + "the contact point is not finite");
    if (!c[k].force.allFinite()) throw config_error(row + "the force is not finite");
  }
}

/// Throws config_error, prefixed by `who`, unless `volume` [m^3] is positive and finite.
inline void check_volume(real volume, const char* who) {
  if (!(volume > 0) || !std::isfinite(volume))
    throw config_error(std::string(who) + ": volume " + significant(volume, 6) +
                       " m^3 must be positive and finite");
}

/// Unit normal of interaction `k` from the centre of i to the centre of j, or to the contact
/// point for a wall. Throws config_error, naming the row, when the two coincide.
[[nodiscard]] inline vec3 unit_normal(const particle_view& p, const interaction& c, std::size_t k,
                                      const char* who) {
  const vec3 d = (c.with_wall() ? c.point : p.centre[c.j]) - p.centre[c.i];
  const real len = d.norm();
  if (!(len > 0))
    throw config_error(std::string(who) + ": interaction " + std::to_string(k) +
                       ": no normal (the centres, or the centre and the wall contact point, coincide)");
  return d / len;
}

}  // namespace detail

// ---- 1. Average stress --------------------------------------------------------------------------

/// A stress tensor and its invariants [Pa], compression positive.
struct stress_state {
  mat3 full = mat3::Zero();       ///< sigma_ij as summed, not symmetrised [Pa]
  mat3 symmetric = mat3::Zero();  ///< (sigma + sigma^T) / 2 [Pa]
  real mean = 0;                  ///< p = tr(sigma) / 3 [Pa]
  real deviatoric = 0;            ///< q = sqrt(3/2 s:s), s = symmetric - p I (von Mises) [Pa]
};

/// The stress state of the tensor `sigma` [Pa]: its symmetric part, p and q.
[[nodiscard]] inline stress_state make_stress_state(const mat3& sigma) {
  stress_state s;
  s.full = sigma;
  s.symmetric = (sigma + sigma.transpose()) / 2;
  s.mean = s.symmetric.trace() / 3;
  const mat3 dev = s.symmetric - s.mean * mat3::Identity();
  s.deviatoric = std::sqrt(real(1.5) * dev.cwiseProduct(dev).sum());
  return s;
}

/// Per particle p, the moment M_p = sum over its interactions c of (x^c - x_p) (x) f^c [N m]:
/// branch vector from the centre to the contact point times the force on p (row index of the
/// product = branch, column = force). A particle–particle interaction adds to both ends (-f on
/// j); a wall interaction to particle i only.
[[nodiscard]] inline std::vector<mat3> particle_moments(const particle_view& p,
                                                        std::span<const interaction> c,
                                                        interaction_filter filter = all_interactions) {
  detail::check_interactions(p, c, "granulartriax::analysis::particle_moments");
  std::vector<mat3> m(p.size(), mat3::Zero());
  for (const auto& x : c) {
    if (!filter.takes(x)) continue;
    m[x.i] += (x.point - p.centre[x.i]) * x.force.transpose();
    if (!x.with_wall()) m[x.j] -= (x.point - p.centre[x.j]) * x.force.transpose();
  }
  return m;
}

/// The stress of a sum of particle moments `moment_sum` [N m] in the volume `volume` [m^3]:
/// sigma = -moment_sum / V, compression positive. Throws config_error unless V is positive and finite.
[[nodiscard]] inline stress_state stress_from_moments(const mat3& moment_sum, real volume) {
  detail::check_volume(volume, "granulartriax::analysis::stress_from_moments");
  return make_stress_state(-moment_sum / volume);
}

/// The Love–Weber average stress of all the particles in the volume `volume` [m^3] (the caller's:
/// the specimen's, a region's), in the per-particle form
///   sigma_ij = -(1/V) sum_p sum_{c of p} (x^c - x_p)_i f^c_j,
/// f^c the force ON particle p, so that compression is positive (soil mechanics). Love (1927),
/// Weber (1966), Christoffersen, Mehrabadi & Nemat-Nasser (1981, J. Appl. Mech. 48:339), Bagi
/// (1996, Mech. Mater. 22:165). The form takes wall and boundary forces at their own points. In
/// static equilibrium it equals -(1/V) sum over the wall contacts of x^c (x) f^c, the boundary
/// tractions alone; `full` is symmetric only if each particle's moments balance too. For another
/// set of particles (a region), sum their particle_moments and call stress_from_moments.
/// Throws config_error on bad input (naming the interaction) or a non-positive volume.
[[nodiscard]] inline stress_state love_stress(const particle_view& p, std::span<const interaction> c,
                                              real volume, interaction_filter filter = all_interactions) {
  detail::check_volume(volume, "granulartriax::analysis::love_stress");
  mat3 sum = mat3::Zero();
  for (const auto& m : particle_moments(p, c, filter)) sum += m;
  return make_stress_state(-sum / volume);
}

/// The partial stress of one species: the sum of love_stress restricted to its particles,
/// over the same volume, so the partial stresses of all species add up to love_stress.
struct species_stress {
  std::int32_t species = 0;
  std::size_t particles = 0;  ///< particles of the species
  stress_state stress;        ///< [Pa], compression positive
};

/// The partial stress of each species (in increasing species order), over `volume` [m^3].
/// Throws config_error as love_stress does.
[[nodiscard]] inline std::vector<species_stress>
partial_stress_by_species(const particle_view& p, std::span<const interaction> c, real volume,
                          interaction_filter filter = all_interactions) {
  detail::check_volume(volume, "granulartriax::analysis::partial_stress_by_species");
  const auto m = particle_moments(p, c, filter);
  std::map<std::int32_t, std::pair<std::size_t, mat3>> by;
  for (std::size_t k = 0; k < p.size(); ++k) {
    auto& [count, sum] = by.try_emplace(p.species_of(k), std::size_t{0}, mat3::Zero()).first->second;
    ++count;
    sum += m[k];
  }
  std::vector<species_stress> out;
  for (const auto& [s, v] : by) out.push_back({s, v.first, make_stress_state(-v.second / volume)});
  return out;
}

// ---- 2. Fabric ----------------------------------------------------------------------------------

/// Which contacts a fabric takes by the force they carry (Radjai et al. 1998, Phys. Rev. Lett.
/// 80:61): the strong network carries f_n > <f_n>, the weak one f_n <= <f_n>, with f_n = -f . n
/// the compressive normal force and <f_n> its mean over the contacts the filter takes.
enum class force_network : std::uint8_t { all, strong, weak };

/// The fabric tensor phi_ij = (1/N_c) sum_c n_i n_j [-] (Satake 1982; Oda 1982) and its
/// deviatoric anisotropy a_ij = (15/2)(phi_ij - delta_ij / 3) [-] (the 3D coefficients of
/// E(n) = (1 + a_ij n_i n_j) / 4 pi, Ouadfel & Rothenburg 2001, Mech. Mater. 33:201).
/// All NaN when no contact is taken.
struct fabric_tensor {
  std::size_t contacts = 0;                      ///< N_c
  mat3 phi = mat3::Constant(detail::nan);        ///< trace 1
  mat3 anisotropy = phi;                         ///< a_ij
  real anisotropy_scalar = detail::nan;          ///< sqrt(3/2 a:a); a_1 - a_3 when axisymmetric
  vec3 principal = vec3::Constant(detail::nan);  ///< eigenvalues of phi, decreasing
  mat3 directions = phi;                         ///< column k: the unit eigenvector of principal(k)
};

/// The fabric of the interactions `filter` takes (particle–particle contacts by default), with
/// n the unit vector from the centre of i to the centre of j, or to the contact point for a wall;
/// `network` keeps the strong or the weak ones only. Throws config_error on bad input, or when an
/// interaction taken has no normal (coinciding points), naming it.
[[nodiscard]] inline fabric_tensor fabric(const particle_view& p, std::span<const interaction> c,
                                          interaction_filter filter = particle_contacts,
                                          force_network network = force_network::all) {
  const char* who = "granulartriax::analysis::fabric";
  detail::check_interactions(p, c, who);
  std::vector<vec3> n;
  std::vector<real> fn;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (!filter.takes(c[k])) continue;
    n.push_back(detail::unit_normal(p, c[k], k, who));
    fn.push_back(-c[k].force.dot(n.back()));
  }
  const real mean_fn =
      fn.empty() ? 0 : std::accumulate(fn.begin(), fn.end(), real(0)) / static_cast<real>(fn.size());
  fabric_tensor out;
  mat3 sum = mat3::Zero();
  for (std::size_t k = 0; k < n.size(); ++k) {
    if ((network == force_network::strong && !(fn[k] > mean_fn)) ||
        (network == force_network::weak && fn[k] > mean_fn))
      continue;
    sum += n[k] * n[k].transpose();
    ++out.contacts;
  }
  if (out.contacts == 0) return out;
  out.phi = sum / static_cast<real>(out.contacts);
  out.anisotropy = real(7.5) * (out.phi - mat3::Identity() / 3);
  out.anisotropy_scalar = std::sqrt(real(1.5) * out.anisotropy.cwiseProduct(out.anisotropy).sum());
  const Eigen::SelfAdjointEigenSolver<mat3> eig(out.phi);  // eigenvalues increasing
  for (int k = 0; k < 3; ++k) {
    out.principal(k) = eig.eigenvalues()(2 - k);
    out.directions.col(k) = eig.eigenvectors().col(2 - k);
  }
  return out;
}

// ---- 3. Coordination numbers --------------------------------------------------------------------

/// Contact counts of a set of particles. With particle–particle contacts only, contact_ends = 2 N_c.
struct coordination {
  std::size_t particles = 0;     ///< N_p
  std::size_t contact_ends = 0;  ///< sum over the particles of their contacts
  std::size_t no_contact = 0;    ///< N_0: particles without a contact
  std::size_t one_contact = 0;   ///< N_1: particles with one

  /// Counts one more particle, with `count` contacts.
  void add_particle(std::size_t count) {
    ++particles;
    contact_ends += count;
    no_contact += count == 0 ? 1 : 0;
    one_contact += count == 1 ? 1 : 0;
  }

  /// Z = contact_ends / N_p = 2 N_c / N_p [-]; NaN without particles.
  [[nodiscard]] real mean() const {
    return particles == 0 ? detail::nan : static_cast<real>(contact_ends) / static_cast<real>(particles);
  }
  /// The mechanical coordination number of Thornton (2000, Géotechnique 50:43),
  /// Z_m = (2 N_c - N_1) / (N_p - N_0 - N_1) [-], rattlers (0 or 1 contact) excluded; NaN when
  /// every particle is one.
  [[nodiscard]] real mechanical() const {
    const std::size_t active = particles - no_contact - one_contact;
    return active == 0 ? detail::nan
                       : static_cast<real>(contact_ends - one_contact) / static_cast<real>(active);
  }
};

/// Per particle, the number of interactions `filter` takes that it is a body of.
[[nodiscard]] inline std::vector<std::size_t> contact_counts(const particle_view& p,
                                                             std::span<const interaction> c,
                                                             interaction_filter filter = particle_contacts) {
  detail::check_interactions(p, c, "granulartriax::analysis::contact_counts");
  std::vector<std::size_t> n(p.size(), 0);
  for (const auto& x : c) {
    if (!filter.takes(x)) continue;
    ++n[x.i];
    if (!x.with_wall()) ++n[x.j];
  }
  return n;
}

/// The coordination of a species' particles: their contacts with particles of any species.
struct species_coordination {
  std::int32_t species = 0;
  coordination value;
};

/// The coordination of all the particles, counting the interactions `filter` takes
/// (particle–particle contacts by default). Throws config_error on bad input.
[[nodiscard]] inline coordination coordination_number(const particle_view& p, std::span<const interaction> c,
                                                      interaction_filter filter = particle_contacts) {
  coordination z;
  for (const std::size_t n : contact_counts(p, c, filter)) z.add_particle(n);
  return z;
}

/// The coordination of each species (in increasing species order), a particle's contacts with
/// any species counted. Throws config_error on bad input.
[[nodiscard]] inline std::vector<species_coordination>
coordination_by_species(const particle_view& p, std::span<const interaction> c,
                        interaction_filter filter = particle_contacts) {
  const auto n = contact_counts(p, c, filter);
  std::map<std::int32_t, coordination> by;
  for (std::size_t k = 0; k < p.size(); ++k) by[p.species_of(k)].add_particle(n[k]);
  std::vector<species_coordination> out;
  for (const auto& [s, z] : by) out.push_back({s, z});
  return out;
}

// ---- 4. Sliding contacts ------------------------------------------------------------------------

/// When a contact without the caller's slip flag slides: |f_t| > 0 and
/// |f_t| >= (1 - relative_tolerance) mu |f_n|, f_n and f_t the parts of the force along and
/// across the unit normal (as for fabric).
struct sliding_rule {
  real friction = detail::nan;     ///< mu [-]; needed only for unflagged contacts
  real relative_tolerance = 1e-6;  ///< [-]: the Coulomb cap as reproduced through rounding and CSV digits
};

/// Sliding contacts among the contacts taken.
struct sliding_summary {
  std::size_t contacts = 0;  ///< contacts taken (bonds never count)
  std::size_t sliding = 0;   ///< of them sliding

  /// sliding / contacts [-]; NaN without contacts.
  [[nodiscard]] real fraction() const {
    return contacts == 0 ? detail::nan : static_cast<real>(sliding) / static_cast<real>(contacts);
  }
};

/// The sliding contacts among those `filter` takes (bonds excluded whatever it says): the
/// caller's slip flag where given, the rule elsewhere. Throws config_error on bad input, on a bad
/// rule, or when an unflagged contact taken has no normal, naming it.
[[nodiscard]] inline sliding_summary sliding_contacts(const particle_view& p, std::span<const interaction> c,
                                                      const sliding_rule& rule,
                                                      interaction_filter filter = particle_contacts) {
  const char* who = "granulartriax::analysis::sliding_contacts";
  detail::check_interactions(p, c, who);
  if (!(rule.relative_tolerance >= 0 && rule.relative_tolerance < 1))
    throw config_error(std::string(who) + ": relative_tolerance " + significant(rule.relative_tolerance, 6) +
                       " must lie in [0, 1)");
  const bool have_mu = std::isfinite(rule.friction) && rule.friction >= 0;
  if (!std::isnan(rule.friction) && !have_mu)
    throw config_error(std::string(who) + ": friction " + significant(rule.friction, 6) +
                       " must be finite and non-negative");
  sliding_summary s;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const interaction& x = c[k];
    if (x.kind == interaction_kind::bond || !filter.takes(x)) continue;
    ++s.contacts;
    if (x.slip != slip_state::unknown) {
      s.sliding += x.slip == slip_state::sliding ? 1 : 0;
      continue;
    }
    if (!have_mu)
      throw config_error(std::string(who) + ": interaction " + std::to_string(k) +
                         " has no slip flag and the rule no friction coefficient");
    const vec3 n = detail::unit_normal(p, x, k, who);
    const real f_n = x.force.dot(n);
    const real f_t = (x.force - f_n * n).norm();
    s.sliding += (f_t > 0 && f_t >= (1 - rule.relative_tolerance) * rule.friction * std::abs(f_n)) ? 1 : 0;
  }
  return s;
}

}  // namespace granulartriax::analysis
