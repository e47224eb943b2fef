// SPDX-License-Identifier: MIT
// The bond list: bonded pairs by store slot (kept right through re-sorts) with stable particle
// ids, rest lengths, tangential springs and the last force of each bond; listing and state.
#pragma once

#include <granulartriax/core/assert.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace granulartriax::bond {

/// The persistent state of one bond by stable particle ids: what a checkpoint holds, and what
/// bond_list::restore() rebuilds a list from.
struct bond_state {
  particle_id id_i = -1;       ///< first particle
  particle_id id_j = -1;       ///< second particle, != id_i
  real rest_length = 0;        ///< [m], > 0
  vec3 spring = vec3::Zero();  ///< tangential spring xi [m]
};

/// One row of a bond listing (list_bonds).
struct bond_info {
  particle_id id_i = -1, id_j = -1;
  real rest_length = 0;       ///< [m]
  real length = 0;            ///< current centre distance [m]
  real normal_force = 0;      ///< normal part of the last force, positive in tension [N]
  real tangential_force = 0;  ///< magnitude of the tangential part of the last force [N]
  vec3 force = vec3::Zero();  ///< last force on particle i [N] (j feels minus it)
};

/// Bonded pairs of particles, as a structure of arrays. Bond k joins store slots i(k) and j(k);
/// those slots change when the store is re-sorted, so a list used in a simulation must follow
/// each permutation (bond::attach installs remap() as the simulation's permute hook). The stable
/// ids id_i(k), id_j(k) are kept beside the slots for listings, checkpoints and rebind().
/// Bonds are never reordered: bond k stays bond k for the life of the list.
class bond_list {
public:
  /// Number of bonds.
  [[nodiscard]] std::size_t size() const noexcept { return m_i.size(); }
  [[nodiscard]] bool empty() const noexcept { return m_i.empty(); }

  /// Adds a bond between slots i and j of `s`; its rest length is `rest_length` [m] or, when
  /// omitted, the current centre distance. Throws config_error on a slot outside the store, a
  /// particle bonded to itself, a pair already bonded or a rest length that is not positive.
  std::size_t add(const storage::particle_store& s, index_t i, index_t j,
                  std::optional<real> rest_length = std::nullopt) {
    const std::string who = "granulartriax::bond::bond_list: ";
    if (i >= s.size() || j >= s.size())
      throw config_error(who + "bond (" + std::to_string(i) + ", " + std::to_string(j) +
                         ") refers to a slot beyond the store's " + std::to_string(s.size()) + " particles");
    if (i == j)
      throw config_error(who + "particle " + std::to_string(s.id[i]) + " cannot be bonded to itself");
    const real d = (s.position(i) - s.position(j)).norm();
    const real rest = rest_length ? *rest_length : d;
    if (!(rest > 0) || !std::isfinite(rest))
      throw config_error(who + "rest_length of the bond between particles " + std::to_string(s.id[i]) +
                         " and " + std::to_string(s.id[j]) + " must be positive, got " +
                         std::to_string(rest) + " m");
    if (contains(s.id[i], s.id[j]))
      throw config_error(who + "particles " + std::to_string(s.id[i]) + " and " + std::to_string(s.id[j]) +
                         " are already bonded");
    push(i, j, s.id[i], s.id[j], rest, vec3::Zero());
    ++m_version;
    return size() - 1;
  }

  /// Bonds every pair of slots in [first, last) whose centre distance is at most
  /// factor (r_i + r_j) (the bond formation radius of each particle is factor times its radius;
  /// the paper's membrane uses 1.5), with the current distance as the rest length. Pairs already
  /// bonded are skipped. New bonds are appended in increasing (i, j) order. Returns how many were
  /// formed. Throws config_error on a factor that is not positive or a range beyond the store.
  std::size_t form_within(const storage::particle_store& s, real factor, index_t first, index_t last) {
    if (first > last || last > s.size())
      throw config_error("granulartriax::bond::bond_list: form_within range [" + std::to_string(first) +
                         ", " + std::to_string(last) + ") lies outside the store's " +
                         std::to_string(s.size()) + " particles");
    std::vector<index_t> candidates;
    candidates.reserve(last - first);
    for (index_t k = first; k < last; ++k) candidates.push_back(k);
    return form_among(s, factor, candidates);
  }

  /// Bonds every pair of particles carrying any of the flags `group_mask` whose centre distance
  /// is at most factor (r_i + r_j), as the other form_within().
  std::size_t form_within(const storage::particle_store& s, real factor, std::uint32_t group_mask) {
    std::vector<index_t> candidates;
    for (std::size_t k = 0; k < s.size(); ++k)
      if (s.groups[k] & group_mask) candidates.push_back(static_cast<index_t>(k));
    return form_among(s, factor, candidates);
  }

  /// Follows a re-sort of the store: slot k of the new store holds old slot new_to_old[k].
  /// Installed as the simulation's permute hook by attach(); allocates only when the store grew.
  void remap(const std::vector<index_t>& new_to_old) {
    const std::size_t n = new_to_old.size();
    if (m_old_to_new.size() < n) m_old_to_new.resize(n);
    for (std::size_t k = 0; k < n; ++k) m_old_to_new[new_to_old[k]] = static_cast<index_t>(k);
    for (std::size_t b = 0; b < size(); ++b) {
      GRANULARTRIAX_ASSERT(m_i[b] < n && m_j[b] < n,
                           "bond_list::remap: a bond refers to a slot beyond the permutation");
      m_i[b] = m_old_to_new[m_i[b]];
      m_j[b] = m_old_to_new[m_j[b]];
    }
    ++m_version;
  }

  /// Recomputes every slot from the stable ids (after the store was rebuilt or reordered without
  /// remap()). Throws config_error naming an id that is not in the store.
  void rebind(const storage::particle_store& s) {
    const auto slot = slots_by_id(s);
    for (std::size_t b = 0; b < size(); ++b) {
      m_i[b] = find_slot(slot, m_id_i[b]);
      m_j[b] = find_slot(slot, m_id_j[b]);
    }
    ++m_version;
  }

  /// Throws config_error unless every bond's slots lie in `s` and hold the bond's particle ids
  /// (a cheap consistency check before a run; attach() calls it).
  void check(const storage::particle_store& s) const {
    for (std::size_t b = 0; b < size(); ++b)
      if (m_i[b] >= s.size() || m_j[b] >= s.size() || s.id[m_i[b]] != m_id_i[b] || s.id[m_j[b]] != m_id_j[b])
        throw config_error("granulartriax::bond::bond_list: bond " + std::to_string(b) +
                           " between particles " + std::to_string(m_id_i[b]) + " and " +
                           std::to_string(m_id_j[b]) +
                           " no longer points at them in the store (was the store re-sorted without remap()? "
                           "call rebind())");
  }

  /// The persistent state of every bond, by ids, in bond order (for checkpoints).
  [[nodiscard]] std::vector<bond_state> state() const {
    std::vector<bond_state> out(size());
    for (std::size_t b = 0; b < size(); ++b) out[b] = {m_id_i[b], m_id_j[b], m_rest[b], spring(b)};
    return out;
  }

  /// Replaces the list by `states`, binding ids to the slots of `s`. Throws config_error on an
  /// unknown id, a self bond, a duplicate pair, a non-positive rest length or a non-finite spring.
  void restore(const storage::particle_store& s, const std::vector<bond_state>& states) {
    const auto slot = slots_by_id(s);
    bond_list fresh;
    for (const bond_state& b : states) {
      const std::string who = "granulartriax::bond::bond_list::restore: bond between particles " +
                              std::to_string(b.id_i) + " and " + std::to_string(b.id_j) + ": ";
      if (b.id_i == b.id_j) throw config_error(who + "a particle cannot be bonded to itself");
      if (!(b.rest_length > 0) || !std::isfinite(b.rest_length))
        throw config_error(who + "rest_length must be positive, got " + std::to_string(b.rest_length) + " m");
      if (!b.spring.allFinite()) throw config_error(who + "the tangential spring is not finite");
      if (fresh.contains(b.id_i, b.id_j)) throw config_error(who + "the pair appears twice");
      fresh.push(find_slot(slot, b.id_i), find_slot(slot, b.id_j), b.id_i, b.id_j, b.rest_length, b.spring);
    }
    fresh.m_version = m_version + 1;
    *this = std::move(fresh);
  }

  /// Removes every bond.
  void clear() {
    const std::uint64_t v = m_version + 1;
    *this = bond_list{};
    m_version = v;
  }

  /// Number of bonds of each slot of a store of n particles.
  [[nodiscard]] std::vector<std::size_t> bonds_per_particle(std::size_t n) const {
    std::vector<std::size_t> c(n, 0);
    for (std::size_t b = 0; b < size(); ++b) {
      if (m_i[b] < n) ++c[m_i[b]];
      if (m_j[b] < n) ++c[m_j[b]];
    }
    return c;
  }

  /// Whether particles with ids a and b are bonded.
  [[nodiscard]] bool contains(particle_id a, particle_id b) const { return m_pairs.count(key(a, b)) > 0; }

  [[nodiscard]] index_t i(std::size_t b) const { return m_i[b]; }            ///< slot of the first particle
  [[nodiscard]] index_t j(std::size_t b) const { return m_j[b]; }            ///< slot of the second particle
  [[nodiscard]] particle_id id_i(std::size_t b) const { return m_id_i[b]; }  ///< id of the first particle
  [[nodiscard]] particle_id id_j(std::size_t b) const { return m_id_j[b]; }  ///< id of the second particle
  [[nodiscard]] real rest_length(std::size_t b) const { return m_rest[b]; }  ///< [m]
  /// Tangential spring xi [m].
  [[nodiscard]] vec3 spring(std::size_t b) const {
    return {m_spring[3 * b], m_spring[3 * b + 1], m_spring[3 * b + 2]};
  }
  /// Force on the first particle at the last evaluation [N] (zero before the first).
  [[nodiscard]] vec3 force(std::size_t b) const {
    return {m_force[3 * b], m_force[3 * b + 1], m_force[3 * b + 2]};
  }

  /// Incremented by every change of the pairs or their slots (the kernel caches by it).
  [[nodiscard]] std::uint64_t version() const noexcept { return m_version; }

  // Raw arrays for the bond kernel: 3 reals per bond, x y z.
  [[nodiscard]] const index_t* first_data() const noexcept { return m_i.data(); }
  [[nodiscard]] const index_t* second_data() const noexcept { return m_j.data(); }
  [[nodiscard]] const real* rest_data() const noexcept { return m_rest.data(); }
  [[nodiscard]] real* spring_data() noexcept { return m_spring.data(); }
  [[nodiscard]] real* force_data() noexcept { return m_force.data(); }

private:
  static std::uint64_t mix(particle_id v) noexcept { return static_cast<std::uint64_t>(v); }
  struct pair_key {
    particle_id a, b;
    bool operator==(const pair_key&) const = default;
  };
  struct pair_hash {
    std::size_t operator()(const pair_key& p) const noexcept {
      const std::uint64_t a = mix(p.a), b = mix(p.b);
      return static_cast<std::size_t>(a * 0x9e3779b97f4a7c15ull ^
                                      (b + 0x7f4a7c159e3779b9ull + (a << 6) + (a >> 2)));
    }
  };
  static pair_key key(particle_id a, particle_id b) noexcept { return {std::min(a, b), std::max(a, b)}; }

  void push(index_t i, index_t j, particle_id a, particle_id b, real rest, const vec3& spring) {
    m_i.push_back(i);
    m_j.push_back(j);
    m_id_i.push_back(a);
    m_id_j.push_back(b);
    m_rest.push_back(rest);
    m_spring.insert(m_spring.end(), {spring.x(), spring.y(), spring.z()});
    m_force.insert(m_force.end(), {0.0, 0.0, 0.0});
    m_pairs.insert(key(a, b));
  }

  static std::unordered_map<particle_id, index_t> slots_by_id(const storage::particle_store& s) {
    std::unordered_map<particle_id, index_t> slot;
    slot.reserve(s.size());
    for (std::size_t k = 0; k < s.size(); ++k) slot.emplace(s.id[k], static_cast<index_t>(k));
    return slot;
  }
  static index_t find_slot(const std::unordered_map<particle_id, index_t>& slot, particle_id id) {
    const auto it = slot.find(id);
    if (it == slot.end())
      throw config_error("granulartriax::bond::bond_list: a bond refers to particle " + std::to_string(id) +
                         ", which is not in the store");
    return it->second;
  }

  /// Bonds pairs among `c` within the formation radius: cell binning of cell size
  /// factor * 2 r_max, so only the 27 surrounding cells are searched.
  std::size_t form_among(const storage::particle_store& s, real factor, const std::vector<index_t>& c) {
    if (!(factor > 0) || !std::isfinite(factor))
      throw config_error("granulartriax::bond::bond_list: bond formation factor must be positive, got " +
                         std::to_string(factor));
    if (c.size() < 2) return 0;
    real rmax = 0;
    vec3 lo = vec3::Constant(std::numeric_limits<real>::infinity()), hi = -lo;
    for (index_t k : c) {
      rmax = std::max(rmax, s.radius[k]);
      lo = lo.cwiseMin(s.position(k));
      hi = hi.cwiseMax(s.position(k));
    }
    // Cell edge >= the largest formation distance; grown if the box would need too many cells.
    real cell = 2 * factor * rmax;
    const vec3 extent = hi - lo;
    auto cells_along = [&](real e) { return static_cast<std::int64_t>(std::floor(e / cell)) + 1; };
    while (static_cast<double>(cells_along(extent.x())) * static_cast<double>(cells_along(extent.y())) *
               static_cast<double>(cells_along(extent.z())) >
           8.0 * static_cast<double>(c.size()) + 64.0)
      cell *= 2;
    const std::int64_t nx = cells_along(extent.x()), ny = cells_along(extent.y()),
                       nz = cells_along(extent.z());
    auto coord = [&](index_t k, int axis) {
      return static_cast<std::int64_t>(std::floor((s.position(k)[axis] - lo[axis]) / cell));
    };
    auto cell_of = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      return static_cast<std::size_t>((z * ny + y) * nx + x);
    };
    const std::size_t ncell = static_cast<std::size_t>(nx * ny * nz);
    std::vector<std::size_t> start(ncell + 1, 0), order(c.size());
    std::vector<std::size_t> home(c.size());
    for (std::size_t a = 0; a < c.size(); ++a) {
      home[a] = cell_of(std::min(coord(c[a], 0), nx - 1), std::min(coord(c[a], 1), ny - 1),
                        std::min(coord(c[a], 2), nz - 1));
      ++start[home[a] + 1];
    }
    for (std::size_t k = 1; k <= ncell; ++k) start[k] += start[k - 1];
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t a = 0; a < c.size(); ++a) order[fill[home[a]]++] = a;

    std::vector<std::pair<index_t, index_t>> found;
    for (std::size_t a = 0; a < c.size(); ++a) {
      const index_t p = c[a];
      const std::int64_t cx = std::min(coord(p, 0), nx - 1), cy = std::min(coord(p, 1), ny - 1),
                         cz = std::min(coord(p, 2), nz - 1);
      for (std::int64_t z = std::max<std::int64_t>(cz - 1, 0); z <= std::min(cz + 1, nz - 1); ++z)
        for (std::int64_t y = std::max<std::int64_t>(cy - 1, 0); y <= std::min(cy + 1, ny - 1); ++y)
          for (std::int64_t x = std::max<std::int64_t>(cx - 1, 0); x <= std::min(cx + 1, nx - 1); ++x) {
            const std::size_t h = cell_of(x, y, z);
            for (std::size_t e = start[h]; e < start[h + 1]; ++e) {
              const index_t q = c[order[e]];
              if (q <= p) continue;
              const real reach = factor * (s.radius[p] + s.radius[q]);
              if ((s.position(p) - s.position(q)).squaredNorm() <= reach * reach) found.emplace_back(p, q);
            }
          }
    }
    std::sort(found.begin(), found.end());
    std::size_t formed = 0;
    for (const auto& [p, q] : found) {
      if (contains(s.id[p], s.id[q])) continue;
      const real d = (s.position(p) - s.position(q)).norm();
      if (!(d > 0))
        throw config_error("granulartriax::bond::bond_list: particles " + std::to_string(s.id[p]) + " and " +
                           std::to_string(s.id[q]) + " sit at the same position and cannot be bonded");
      push(p, q, s.id[p], s.id[q], d, vec3::Zero());
      ++formed;
    }
    if (formed > 0) ++m_version;
    return formed;
  }

  std::vector<index_t> m_i, m_j;
  std::vector<particle_id> m_id_i, m_id_j;
  std::vector<real> m_rest;
  std::vector<real> m_spring;  // 3 per bond
  std::vector<real> m_force;   // 3 per bond
  std::unordered_set<pair_key, pair_hash> m_pairs;
  std::vector<index_t> m_old_to_new;
  std::uint64_t m_version = 0;
};

/// Lists every bond of `b` over the store `s`: ids, rest and current length, and the force of
/// the last evaluation split into its normal part (positive in tension) and tangential magnitude.
[[nodiscard]] inline std::vector<bond_info> list_bonds(const storage::particle_store& s, const bond_list& b) {
  b.check(s);
  std::vector<bond_info> out(b.size());
  for (std::size_t k = 0; k < b.size(); ++k) {
    const vec3 dx = s.position(b.i(k)) - s.position(b.j(k));
    const real d = dx.norm();
    const vec3 n = d > 0 ? vec3(dx / d) : vec3::Zero();
    const vec3 f = b.force(k);
    const real fn = f.dot(n);
    out[k] = {b.id_i(k), b.id_j(k), b.rest_length(k), d, -fn, (f - fn * n).norm(), f};
  }
  return out;
}

}  // namespace granulartriax::bond
