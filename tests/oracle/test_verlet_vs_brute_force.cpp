// SPDX-License-Identifier: MIT
// The Verlet list against the O(N^2) oracle on random polydisperse packings with a size ratio of
// 10, after moves, rebuilds and re-sorts; and the contact history beside it (contact::pair_history)
// carried over pair by pair.
#include <granulartriax/granulartriax.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <set>

using namespace granulartriax;

namespace {

using id_pair = std::pair<particle_id, particle_id>;

storage::particle_store random_store(std::size_t n, double rmin, double rmax, double box,
                                     std::uint64_t seed) {
  material::material_table t;
  t.add({"m", 1e9, 0.3, 1000});
  storage::particle_store s;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (std::size_t i = 0; i < n; ++i) {
    // Log-uniform radii: every size class is populated.
    storage::particle_init p;
    p.radius = rmin * std::pow(rmax / rmin, u(rng));
    p.position.x() = u(rng) * box;
    p.position.y() = u(rng) * box;
    p.position.z() = u(rng) * box;
    s.add(p, t);
  }
  return s;
}

/// The chunks' windows (what the pair kernel packs) against every entry, one at a time: each
/// entry's row and j lie in its chunk's window, both bounds never decrease, and window_span()
/// is the widest window.
void check_windows(const neighbour::verlet_list& l) {
  constexpr std::size_t chunk = neighbour::verlet_list::window_chunk;
  const std::size_t chunks = (l.size() + chunk - 1) / chunk;
  REQUIRE(l.window_lo.size() == chunks);
  REQUIRE(l.window_hi.size() == chunks);
  std::size_t widest = 0;
  for (std::size_t k = 0; k < l.size(); ++k) {
    const std::size_t c = k / chunk;
    REQUIRE(l.window_lo[c] <= std::min(l.owners[k], l.neighbours[k]));
    REQUIRE(std::max(l.owners[k], l.neighbours[k]) < l.window_hi[c]);
  }
  for (std::size_t c = 0; c < chunks; ++c) {
    if (c > 0) {
      REQUIRE(l.window_lo[c - 1] <= l.window_lo[c]);
      REQUIRE(l.window_hi[c - 1] <= l.window_hi[c]);
    }
    widest = std::max<std::size_t>(widest, l.window_hi[c] - l.window_lo[c]);
  }
  CHECK(l.window_span() == widest);
}

std::set<id_pair> list_pairs(const storage::particle_store& s, const neighbour::verlet_list& l) {
  std::set<id_pair> out;
  REQUIRE(l.owners.size() == l.neighbours.size());  // the pair kernel takes each entry's row from it
  for (std::size_t i = 0; i + 1 < l.offsets.size(); ++i)
    for (index_t k = l.offsets[i]; k < l.offsets[i + 1]; ++k) {
      REQUIRE(l.owners[k] == i);
      const particle_id a = s.id[i], b = s.id[l.neighbours[k]];
      const bool fresh = out.insert({std::min(a, b), std::max(a, b)}).second;
      REQUIRE(fresh);  // each pair once: a half list
    }
  check_windows(l);
  return out;
}

std::set<id_pair> oracle_pairs(const storage::particle_store& s, double skin) {
  std::set<id_pair> out;
  for (const auto& [i, j] : neighbour::brute_force_pairs(s, skin))
    out.insert({std::min(s.id[i], s.id[j]), std::max(s.id[i], s.id[j])});
  return out;
}

}  // namespace

TEST_CASE("verlet list equals brute force on polydisperse sets (size ratio 10)", "[oracle][neighbour]") {
  const double skin = 0.1e-3;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    DYNAMIC_SECTION("seed " << seed) {
      auto s = random_store(1500, 0.5e-3, 5e-3, 0.04, seed);
      neighbour::verlet_list list(skin);
      list.build(s);
      CHECK(list_pairs(s, list) == oracle_pairs(s, skin));
      // Move everything at random by up to a few skins, rebuild, compare again.
      std::mt19937_64 rng(seed + 100);
      std::normal_distribution<double> g(0, 2 * skin);
      for (int round = 0; round < 3; ++round) {
        for (std::size_t i = 0; i < s.size(); ++i) s.position.add(i, vec3(g(rng), g(rng), g(rng)));
        list.build(s);
        CHECK(list_pairs(s, list) == oracle_pairs(s, skin));
      }
    }
  }
}

TEST_CASE("verlet list: degenerate packings (all in one plane, one line, coincident sizes)",
          "[oracle][neighbour]") {
  material::material_table t;
  t.add({"m", 1e9, 0.3, 1000});
  storage::particle_store s;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) s.add({.position = vec3(i * 1e-3, j * 1e-3, 0), .radius = 0.5e-3}, t);
  for (int i = 0; i < 50; ++i) s.add({.position = vec3(0.05 + i * 0.9e-3, 0, 0), .radius = 0.5e-3}, t);
  neighbour::verlet_list list(0.05e-3);
  list.build(s);
  CHECK(list_pairs(s, list) == oracle_pairs(s, 0.05e-3));
}

TEST_CASE("verlet list: history follows its pair across rebuilds and re-sorts", "[oracle][neighbour]") {
  const double skin = 0.2e-3;
  auto s = random_store(800, 0.5e-3, 5e-3, 0.03, 9);
  neighbour::verlet_list list(skin);
  contact::pair_history history(3);
  list.build(s);
  history.follow(list);
  REQUIRE(history.size() == 3 * list.size());
  // History of the pair (a, b), oriented from a to b: (a - b) * (1, 2, 3).
  auto expected = [](particle_id a, particle_id b) -> vec3 {
    return vec3(1, 2, 3) * static_cast<double>(a - b);
  };
  auto fill = [&] {
    for (std::size_t i = 0; i + 1 < list.offsets.size(); ++i)
      for (index_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
        const vec3 h = expected(s.id[i], s.id[list.neighbours[k]]);
        for (int c = 0; c < 3; ++c) history.values()[3 * k + c] = h[c];
      }
  };
  auto check = [&] {
    std::size_t carried = 0, fresh = 0;
    for (std::size_t i = 0; i + 1 < list.offsets.size(); ++i)
      for (index_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
        const real* v = history.data() + 3 * k;
        const vec3 h(v[0], v[1], v[2]);
        if (h.isZero()) {
          ++fresh;
          continue;
        }
        ++carried;
        const vec3 want = expected(s.id[i], s.id[list.neighbours[k]]);
        const bool same = h == want;
        REQUIRE(same);
      }
    return std::make_pair(carried, fresh);
  };
  fill();
  // A random permutation of the store, then a rebuild told about it.
  std::vector<index_t> perm(s.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937_64(5));
  std::vector<unsigned char> scratch;
  s.permute(perm, scratch);
  list.build(s);
  history.follow(list, &perm);
  REQUIRE(history.size() == 3 * list.size());
  auto [carried, fresh] = check();
  CHECK(fresh == 0);  // nothing moved: every pair kept its history
  CHECK(carried == list.size());
  // Small moves: pairs that stay keep their history, new pairs start at zero.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0, skin);
  for (std::size_t i = 0; i < s.size(); ++i) s.position.add(i, vec3(g(rng), g(rng), g(rng)));
  list.build(s);
  history.follow(list);
  std::tie(carried, fresh) = check();
  CHECK(carried > 0);
  CHECK(fresh > 0);
}

TEST_CASE("verlet list: a small particle among large ones scans few candidates", "[oracle][neighbour]") {
  // 0.5 mm membrane-like particles beside 5 mm beads: candidates per small particle stay small.
  auto s = random_store(3000, 0.5e-3, 5e-3, 0.05, 21);
  neighbour::verlet_list list(0.1e-3);
  list.build(s);
  const auto& grid = list.grid();
  std::size_t small = 0, candidates = 0;
  for (index_t i = 0; i < s.size(); ++i)
    if (grid.level_of(i) == 0) {
      ++small;
      grid.for_each_candidate(s, i, 0.1e-3, [&](index_t) { ++candidates; });
    }
  REQUIRE(small > 0);
  const double per_particle = static_cast<double>(candidates) / static_cast<double>(small);
  INFO("candidates per smallest particle: " << per_particle);
  CHECK(per_particle < 30);
}
