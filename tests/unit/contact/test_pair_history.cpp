// SPDX-License-Identifier: MIT
// contact::pair_history against a brute-force oracle: after follow(), each pair of random lists,
// across a random permutation, holds the values it had (their sign changed when stored the other
// way round), a new pair zero; and its checkpoint part, inside the list's section.
#include <granulartriax/contact/pair_history.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/neighbour/verlet_list.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <utility>
#include <vector>

using namespace granulartriax;

namespace {

using slot_pair = std::pair<index_t, index_t>;

/// A half list over `n` particles by hand: each pair of `pairs` once, in the row of its first
/// slot, rows sorted (as verlet_list::build() makes them).
neighbour::verlet_list list_of(std::size_t n, const std::vector<slot_pair>& pairs) {
  std::vector<std::vector<index_t>> rows(n);
  for (const auto& [i, j] : pairs) rows[i].push_back(j);
  neighbour::verlet_list l(1e-4);
  l.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::sort(rows[i].begin(), rows[i].end());
    l.offsets[i] = static_cast<index_t>(l.neighbours.size());
    l.neighbours.insert(l.neighbours.end(), rows[i].begin(), rows[i].end());
  }
  l.offsets[n] = static_cast<index_t>(l.neighbours.size());
  l.index_owners();
  return l;
}

/// Unordered pairs of [0, n) drawn with probability `p`, each in a random orientation.
std::vector<slot_pair> random_pairs(std::size_t n, double p, std::mt19937_64& rng) {
  std::bernoulli_distribution take(p), flip(0.5);
  std::vector<slot_pair> out;
  for (index_t a = 0; a < n; ++a)
    for (index_t b = a + 1; b < n; ++b)
      if (take(rng)) out.push_back(flip(rng) ? slot_pair{b, a} : slot_pair{a, b});
  return out;
}

bool same_bits(real a, real b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

/// The oracle: every value of `h` laid out for `list`, keyed by its pair oriented as stored.
std::map<slot_pair, std::vector<real>> values_by_pair(const neighbour::verlet_list& list,
                                                      const contact::pair_history& h) {
  std::map<slot_pair, std::vector<real>> out;
  const std::size_t hs = h.history_size();
  for (std::size_t i = 0; i + 1 < list.offsets.size(); ++i)
    for (index_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k)
      out[{static_cast<index_t>(i), list.neighbours[k]}].assign(h.data() + k * hs, h.data() + (k + 1) * hs);
  return out;
}

}  // namespace

TEST_CASE("pair history: follow() carries each pair's values over to its new entry, by brute force",
          "[contact][history]") {
  const std::size_t n = 120;
  for (const std::size_t hs : {std::size_t(1), std::size_t(3)})
    for (const bool permuted : {false, true})
      for (std::uint64_t seed : {1u, 2u, 3u}) {
        DYNAMIC_SECTION(hs << " reals per entry, " << (permuted ? "" : "not ") << "permuted, seed " << seed) {
          std::mt19937_64 rng(seed);
          const std::vector<slot_pair> old_pairs = random_pairs(n, 0.08, rng);
          const neighbour::verlet_list old_list = list_of(n, old_pairs);
          contact::pair_history h(hs);
          h.follow(old_list);
          REQUIRE(h.size() == old_list.size() * hs);
          CHECK(std::all_of(h.values().begin(), h.values().end(), [](real v) { return v == 0; }));
          std::uniform_real_distribution<real> u(-1, 1);
          for (real& v : h.values()) v = u(rng);
          const auto before = values_by_pair(old_list, h);

          // The store permuted (slot k now holds old slot new_to_old[k]), or not.
          std::vector<index_t> new_to_old(n), old_to_new(n);
          std::iota(new_to_old.begin(), new_to_old.end(), 0);
          if (permuted) std::shuffle(new_to_old.begin(), new_to_old.end(), rng);
          for (index_t k = 0; k < n; ++k) old_to_new[new_to_old[k]] = k;
          // The new list: about two thirds of the old pairs, each in a random orientation, and
          // new pairs besides.
          std::bernoulli_distribution keep(0.67), flip(0.5);
          std::set<slot_pair> unordered;
          std::vector<slot_pair> new_pairs;
          for (const auto& [a, b] : old_pairs) {
            const index_t i = old_to_new[a], j = old_to_new[b];
            unordered.insert(std::minmax(i, j));
            if (keep(rng)) new_pairs.push_back(flip(rng) ? slot_pair{j, i} : slot_pair{i, j});
          }
          std::size_t added = 0;
          for (const auto& [a, b] : random_pairs(n, 0.03, rng))
            if (unordered.insert(std::minmax(a, b)).second) {
              new_pairs.push_back({a, b});
              ++added;
            }
          REQUIRE(added > 10);
          const neighbour::verlet_list new_list = list_of(n, new_pairs);
          h.follow(new_list, permuted ? &new_to_old : nullptr);
          REQUIRE(h.size() == new_list.size() * hs);
          CHECK(h.offsets() == new_list.offsets);
          CHECK(h.neighbours() == new_list.neighbours);

          std::size_t same_way = 0, other_way = 0, fresh = 0;
          for (std::size_t i = 0; i < n; ++i)
            for (index_t k = new_list.offsets[i]; k < new_list.offsets[i + 1]; ++k) {
              const index_t j = new_list.neighbours[k];
              const index_t oi = new_to_old[i], oj = new_to_old[j];
              const real* got = h.data() + k * hs;
              if (const auto it = before.find({oi, oj}); it != before.end()) {
                ++same_way;
                for (std::size_t c = 0; c < hs; ++c) REQUIRE(same_bits(got[c], it->second[c]));
              } else if (const auto jt = before.find({oj, oi}); jt != before.end()) {
                ++other_way;  // stored the other way round: a relative displacement changes sign
                for (std::size_t c = 0; c < hs; ++c) REQUIRE(same_bits(got[c], -jt->second[c]));
              } else {
                ++fresh;
                for (std::size_t c = 0; c < hs; ++c) REQUIRE(same_bits(got[c], 0.0));
              }
            }
          INFO(same_way << " kept their orientation, " << other_way << " turned, " << fresh << " new");
          CHECK(same_way > 20);
          CHECK(other_way > 20);
          CHECK(fresh == added);

          // Following the same rows again changes nothing.
          const std::vector<real> once = h.values();
          h.follow(new_list);
          CHECK(h.values() == once);
        }
      }
}

TEST_CASE("pair history: rows for another number of particles, or no history, start at zero",
          "[contact][history]") {
  std::mt19937_64 rng(4);
  const neighbour::verlet_list a = list_of(50, random_pairs(50, 0.2, rng));
  const neighbour::verlet_list b = list_of(51, random_pairs(51, 0.2, rng));
  contact::pair_history h(3);
  h.follow(a);
  std::fill(h.values().begin(), h.values().end(), 1.0);
  h.follow(b);
  REQUIRE(h.size() == 3 * b.size());
  CHECK(std::all_of(h.values().begin(), h.values().end(), [](real v) { return same_bits(v, 0.0); }));
  contact::pair_history none(0);
  none.follow(a);
  none.follow(a);
  CHECK(none.size() == 0);
  CHECK(none.offsets() == a.offsets);
}

TEST_CASE("pair history: saved inside the list's section, loaded back with its rows and checks",
          "[contact][history][checkpoint]") {
  material::material_table t;
  t.add({"m", 1e9, 0.3, 1000});
  storage::particle_store s;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<real> u(0, 1);
  for (int i = 0; i < 300; ++i)
    s.add({.position = vec3(u(rng), u(rng), u(rng)) * 0.02, .radius = 1e-3 * (1 + u(rng))}, t);
  neighbour::verlet_list list(2e-4);
  list.build(s);
  contact::pair_history h(3);
  h.follow(list);
  REQUIRE(list.size() > 100);
  for (real& v : h.values()) v = u(rng) - 0.5;

  binary_writer w;
  h.save(w, list);
  // The layout: the list's section with the history between its rows and its build positions.
  binary_writer by_list;
  list.save(by_list, 3, h.values());
  CHECK(w.bytes() == by_list.bytes());

  SECTION("loaded back") {
    neighbour::verlet_list l2(1.0);
    contact::pair_history h2(3);
    binary_reader r(w.bytes(), "test");
    h2.load(r, s, l2);
    r.expect_end();
    CHECK(l2.offsets == list.offsets);
    CHECK(l2.neighbours == list.neighbours);
    CHECK(l2.skin() == list.skin());
    CHECK(h2.values() == h.values());
    CHECK(h2.offsets() == list.offsets);
    CHECK(h2.neighbours() == list.neighbours);
    // The loaded rows are the ones a rebuild carries the values over from.
    l2.build(s);
    h2.follow(l2);
    CHECK(h2.values() == h.values());
  }
  SECTION("another history size is refused, the list and history left as they were") {
    neighbour::verlet_list l2(1.0);
    contact::pair_history h2(2);
    binary_reader r(w.bytes(), "test");
    CHECK_THROWS_WITH(h2.load(r, s, l2), Catch::Contains("history size") && Catch::Contains("keeps 3"));
    CHECK(l2.size() == 0);
    CHECK(h2.size() == 0);
  }
  SECTION("a value that is not finite is refused") {
    h.values()[7] = std::numeric_limits<real>::quiet_NaN();
    binary_writer bad;
    h.save(bad, list);
    neighbour::verlet_list l2(1.0);
    contact::pair_history h2(3);
    binary_reader r(bad.bytes(), "test");
    CHECK_THROWS_WITH(h2.load(r, s, l2), Catch::Contains("contact history") && Catch::Contains("not finite"));
    CHECK(h2.size() == 0);
  }
}
