// SPDX-License-Identifier: MIT
// bond_list: adding and forming bonds (against brute force), remapping through re-sorts,
// rebinding and restoring by ids, listing.
#include <granulartriax/bond/bond_list.hpp>
#include <granulartriax/material/presets.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <set>
#include <utility>
#include <vector>

using namespace granulartriax;
using Catch::Matchers::Contains;

namespace {

/// A random cloud of n spheres of radii in [0.4, 0.6] mm in a 10 mm box, ids 100, 101, ...
storage::particle_store cloud(std::size_t n, unsigned seed, const material::material_table& t) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  storage::particle_store s;
  for (std::size_t k = 0; k < n; ++k)
    s.add({.id = static_cast<particle_id>(100 + k),
           .position = vec3(u(rng), u(rng), u(rng)) * 0.01,
           .radius = 0.4e-3 + 0.2e-3 * u(rng),
           .groups = (k % 3 == 0) ? storage::group_membrane : storage::group_glass},
          t);
  return s;
}

std::set<std::pair<particle_id, particle_id>> id_pairs(const bond::bond_list& b) {
  std::set<std::pair<particle_id, particle_id>> out;
  for (std::size_t k = 0; k < b.size(); ++k)
    out.emplace(std::min(b.id_i(k), b.id_j(k)), std::max(b.id_i(k), b.id_j(k)));
  return out;
}

}  // namespace

TEST_CASE("bond_list: add takes the current distance as rest length and refuses bad bonds", "[bond][list]") {
  auto p = material::paper_table_1();
  storage::particle_store s;
  s.add({.id = 7, .position = vec3(0, 0, 0), .radius = 0.5e-3}, p.table);
  s.add({.id = 9, .position = vec3(1.2e-3, 0, 0), .radius = 0.5e-3}, p.table);
  s.add({.id = 11, .position = vec3(0, 1e-3, 0), .radius = 0.5e-3}, p.table);
  bond::bond_list b;
  CHECK(b.add(s, 0, 1) == 0);
  CHECK(b.rest_length(0) == Approx(1.2e-3));
  CHECK(b.add(s, 2, 0, 0.9e-3) == 1);
  CHECK(b.rest_length(1) == 0.9e-3);
  CHECK(b.id_i(0) == 7);
  CHECK(b.id_j(0) == 9);
  CHECK(b.contains(9, 7));
  CHECK_FALSE(b.contains(9, 11));
  CHECK_THROWS_WITH(b.add(s, 1, 0), Contains("already bonded") && Contains("7") && Contains("9"));
  CHECK_THROWS_WITH(b.add(s, 1, 1), Contains("itself"));
  CHECK_THROWS_WITH(b.add(s, 1, 3), Contains("beyond"));
  CHECK_THROWS_WITH(b.add(s, 1, 2, 0.0), Contains("rest_length"));
  CHECK_THROWS_WITH(b.add(s, 1, 2, -1e-3), Contains("rest_length"));
  CHECK(b.size() == 2);
}

TEST_CASE("bond_list: form_within bonds exactly the pairs within factor (r_i + r_j), as brute force does",
          "[bond][list][oracle]") {
  auto p = material::paper_table_1();
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto s = cloud(600, seed, p.table);
    for (double factor : {1.0, 1.5, 2.5}) {
      bond::bond_list b;
      const std::size_t formed = b.form_within(s, factor, 0, static_cast<index_t>(s.size()));
      std::set<std::pair<particle_id, particle_id>> expected;
      for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t j = i + 1; j < s.size(); ++j)
          if ((s.position(i) - s.position(j)).norm() <= factor * (s.radius[i] + s.radius[j]))
            expected.emplace(s.id[i], s.id[j]);
      INFO("seed " << seed << ", factor " << factor);
      CHECK(formed == expected.size());
      CHECK(id_pairs(b) == expected);
      CHECK(formed > 0);
      for (std::size_t k = 0; k < b.size(); ++k)
        CHECK(b.rest_length(k) == Approx((s.position(b.i(k)) - s.position(b.j(k))).norm()));
    }
  }
}

TEST_CASE("bond_list: form_within by group, and a second pass adds no duplicates", "[bond][list]") {
  auto p = material::paper_table_1();
  const auto s = cloud(400, 5, p.table);
  bond::bond_list b;
  const std::size_t n = b.form_within(s, 2.0, storage::group_membrane);
  REQUIRE(n > 0);
  for (std::size_t k = 0; k < b.size(); ++k) {
    CHECK((s.groups[b.i(k)] & storage::group_membrane));
    CHECK((s.groups[b.j(k)] & storage::group_membrane));
  }
  CHECK(b.form_within(s, 2.0, storage::group_membrane) == 0);
  CHECK(b.size() == n);
  // The whole range bonds the remaining pairs only.
  const std::size_t more = b.form_within(s, 2.0, 0, static_cast<index_t>(s.size()));
  bond::bond_list all;
  CHECK(n + more == all.form_within(s, 2.0, 0, static_cast<index_t>(s.size())));
  CHECK_THROWS_WITH(b.form_within(s, 0.0, storage::group_membrane), Contains("factor"));
  CHECK_THROWS_WITH(b.form_within(s, 1.5, 0, static_cast<index_t>(s.size() + 1)), Contains("range"));
}

TEST_CASE("bond_list: remap follows a re-sort of the store, pair by pair", "[bond][list][permute]") {
  auto p = material::paper_table_1();
  auto s = cloud(500, 7, p.table);
  bond::bond_list b;
  b.form_within(s, 2.0, 0, static_cast<index_t>(s.size()));
  const auto before = id_pairs(b);
  std::vector<real> rest(b.size());
  for (std::size_t k = 0; k < b.size(); ++k) rest[k] = b.rest_length(k);
  std::vector<index_t> new_to_old(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) new_to_old[k] = static_cast<index_t>(k);
  std::shuffle(new_to_old.begin(), new_to_old.end(), std::mt19937(11));
  std::vector<unsigned char> scratch;
  const auto version = b.version();
  s.permute(new_to_old, scratch);
  CHECK_THROWS_AS(b.check(s), config_error);  // the slots are stale until remap
  b.remap(new_to_old);
  CHECK(b.version() != version);
  CHECK_NOTHROW(b.check(s));
  CHECK(id_pairs(b) == before);
  for (std::size_t k = 0; k < b.size(); ++k) {
    CHECK(s.id[b.i(k)] == b.id_i(k));
    CHECK(s.id[b.j(k)] == b.id_j(k));
    CHECK(b.rest_length(k) == rest[k]);  // bond k stays bond k
  }
}

TEST_CASE("bond_list: state and restore carry bonds by id into a rebuilt store (a restart)",
          "[bond][list][checkpoint]") {
  auto p = material::paper_table_1();
  const auto s = cloud(300, 9, p.table);
  bond::bond_list b;
  b.form_within(s, 2.0, 0, static_cast<index_t>(s.size()));
  REQUIRE(b.size() > 10);
  // Give the springs a history, as a run would.
  for (std::size_t k = 0; k < b.size(); ++k) {
    b.spring_data()[3 * k] = 1e-7 * static_cast<real>(k);
    b.spring_data()[3 * k + 2] = -2e-7;
  }
  const std::vector<bond::bond_state> saved = b.state();
  // The restarted store holds the same particles in reverse order.
  storage::particle_store t;
  for (std::size_t k = s.size(); k-- > 0;)
    t.add({.id = s.id[k], .position = s.position(k), .radius = s.radius[k], .groups = s.groups[k]}, p.table);
  bond::bond_list r;
  r.restore(t, saved);
  REQUIRE(r.size() == b.size());
  CHECK_NOTHROW(r.check(t));
  for (std::size_t k = 0; k < r.size(); ++k) {
    CHECK(r.id_i(k) == b.id_i(k));
    CHECK(r.id_j(k) == b.id_j(k));
    CHECK(r.rest_length(k) == b.rest_length(k));
    CHECK(r.spring(k) == b.spring(k));
    CHECK(t.id[r.i(k)] == r.id_i(k));
  }
  // rebind() does the same for a list whose slots went stale.
  bond::bond_list stale = b;
  stale.rebind(t);
  CHECK_NOTHROW(stale.check(t));
  // Bad states are refused by name.
  auto bad = saved;
  bad[0].id_j = 99999;
  CHECK_THROWS_WITH(r.restore(t, bad), Contains("99999"));
  bad = saved;
  bad[1].rest_length = 0;
  CHECK_THROWS_WITH(r.restore(t, bad), Contains("rest_length"));
  bad = saved;
  bad.push_back(saved[0]);
  CHECK_THROWS_WITH(r.restore(t, bad), Contains("twice"));
  CHECK(r.size() == b.size());  // a failed restore leaves the list as it was
}

TEST_CASE("bond_list: bonds_per_particle and list_bonds", "[bond][list]") {
  auto p = material::paper_table_1();
  storage::particle_store s;
  for (int k = 0; k < 4; ++k)
    s.add({.id = 10 + k, .position = vec3(1e-3 * k, 0, 0), .radius = 0.5e-3}, p.table);
  bond::bond_list b;
  CHECK(b.form_within(s, 1.5, 0, 4) == 3);  // a chain: second neighbours at 2 mm > 1.5 mm
  CHECK(b.bonds_per_particle(4) == std::vector<std::size_t>{1, 2, 2, 1});
  // Bond 0 joins 10 (at x = 0) and 11 (at x = 1.01 mm). A last force on 10 of (+3, 0.4, 0) mN pulls
  // it towards 11: 3 mN of tension and 0.4 mN across the bond.
  b.force_data()[0] = 3e-3;
  b.force_data()[1] = 0.4e-3;
  s.position.x[1] = 1.01e-3;
  auto rows = bond::list_bonds(s, b);
  REQUIRE(rows.size() == 3);
  CHECK(rows[0].id_i == 10);
  CHECK(rows[0].id_j == 11);
  CHECK(rows[0].rest_length == Approx(1e-3));
  CHECK(rows[0].length == Approx(1.01e-3));
  CHECK(rows[0].normal_force == Approx(3e-3));
  CHECK(rows[0].tangential_force == Approx(0.4e-3));
  CHECK(rows[0].force == vec3(3e-3, 0.4e-3, 0));
  b.force_data()[0] = -3e-3;  // pushed away from 11: compression
  rows = bond::list_bonds(s, b);
  CHECK(rows[0].normal_force == Approx(-3e-3));
  b.clear();
  CHECK(b.empty());
}
