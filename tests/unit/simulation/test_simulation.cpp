// SPDX-License-Identifier: MIT
// simulation<>: errors that name the particle and the step, wall loads, re-sorting, threads.
#include <granulartriax/granulartriax.hpp>
#include <granulartriax/triaxial/cylinder_fill.hpp>

#include "bitwise.hpp"
#include "fixtures.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace granulartriax;
using Catch::Matchers::Contains;
using granulartriax::test::mixed_column;

namespace {

/// A small column of the paper's glass beads in a mould, dropped from a lattice.
simulation::simulation<> column(std::size_t n, int threads, std::size_t resort_interval = 20,
                                bool wall_lists = true) {
  auto p = material::paper_table_1();
  simulation::simulation<> sim(
      p.table,
      {.time_step = 4e-7, .resort_interval = resort_interval, .threads = threads, .wall_lists = wall_lists});
  for (const auto& x : triaxial::fill_cylinder({.count = n,
                       .radius = 0.0015,
                       .cylinder_radius = 0.01,
                       .spacing = 1.05,
                       .jitter = 0.01,
                       .speed = 0.05,
                       .seed = 3,
                       .material = p.glass}))
    sim.add_particle(x);
  sim.add_plane({.name = "floor", .material = p.loading_plate});
  sim.add_cylinder({.name = "mould", .radius = 0.01, .material = p.glass});
  return sim;
}

}  // namespace

TEST_CASE("simulation: a time step above the stability limit is refused, naming the particle",
          "[simulation][errors]") {
  auto p = material::paper_table_1();
  simulation::simulation<> sim(p.table, {.time_step = 1e-6});
  sim.add_particle({.id = 17, .position = vec3(0, 0, 0.01), .radius = 0.0015, .material = p.glass});
  CHECK_THROWS_WITH(sim.step(), Contains("Rayleigh") && Contains("particle 17"));
  CHECK_THROWS_AS(simulation::simulation<>(p.table, {.time_step = -1}), config_error);
}

TEST_CASE("simulation: particles created overlapping are refused, naming both", "[simulation][errors]") {
  auto p = material::paper_table_1();
  simulation::simulation<> sim(p.table, {.time_step = 3e-7, .max_initial_overlap = 0.05});
  sim.add_particle({.id = 4, .position = vec3(0, 0, 0.01), .radius = 0.0015, .material = p.glass});
  sim.add_particle({.id = 9, .position = vec3(0.0027, 0, 0.01), .radius = 0.0015, .material = p.glass});
  CHECK_THROWS_WITH(sim.prepare(),
                    Contains("particle 4") && Contains("particle 9") && Contains("max_initial_overlap"));
}

TEST_CASE("simulation: bad particles and walls are refused", "[simulation][errors]") {
  auto p = material::paper_table_1();
  simulation::simulation<> sim(p.table, {.time_step = 3e-7});
  CHECK_THROWS_WITH(sim.add_particle({.id = 3, .radius = 0}), Contains("radius") && Contains("3"));
  CHECK_THROWS_AS(sim.add_particle({.radius = 1e-3, .material = 9}), config_error);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(sim.add_particle({.position = vec3(nan, 0, 0), .radius = 1e-3}), config_error);
  CHECK_THROWS_WITH(sim.add_plane({.name = "tilted", .normal = vec3(1, 1, 0)}),
                    Contains("tilted") && Contains("unit"));
  CHECK_THROWS_WITH(sim.add_cylinder({.name = "mould", .radius = -1}),
                    Contains("mould") && Contains("radius"));
}

TEST_CASE("simulation: a NaN stops the run at its step and names the particle", "[simulation][errors]") {
  auto p = material::paper_table_1();
  simulation::simulation<> sim(p.table, {.time_step = 3e-7});
  sim.add_particle({.id = 1, .position = vec3(0, 0, 0.01), .radius = 0.0015, .material = p.glass});
  sim.add_particle({.id = 2, .position = vec3(0.01, 0, 0.01), .radius = 0.0015, .material = p.glass});
  sim.run(5);
  sim.particles().velocity.x[1] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(sim.step(), Contains("step 6") && Contains("particle 2") && Contains("non-finite"));
}

TEST_CASE("simulation: an exploding overlap stops the run as unstable", "[simulation][errors]") {
  auto p = material::paper_table_1();
  simulation::simulation<> sim(p.table, {.time_step = 3e-7, .max_overlap = 0.2});
  sim.add_particle({.id = 5,
                    .position = vec3(0, 0, 0.01),
                    .radius = 0.0015,
                    .material = p.glass,
                    .velocity = vec3(2000, 0, 0)});
  sim.add_particle({.id = 6, .position = vec3(0.0035, 0, 0.01), .radius = 0.0015, .material = p.glass});
  CHECK_THROWS_AS(sim.run(100), instability_error);
}

TEST_CASE("simulation: wall loads balance the particles' forces (Newton's third law)",
          "[simulation][walls]") {
  // Pair forces cancel, so the sum of the forces on the particles equals their weight minus what
  // the walls take: sum_i F_i = sum_i m_i g - sum_w load_w, at every step, to rounding.
  auto sim = column(300, 2);
  for (int block = 0; block < 5; ++block) {
    sim.run(2000);
    const auto& s = sim.particles();
    vec3 net = vec3::Zero(), weight = vec3::Zero();
    for (std::size_t i = 0; i < s.size(); ++i) {
      net += s.force(i);
      weight += s.mass(i) * sim.params().gravity;
    }
    const vec3 walls = sim.plane_load(0).force + sim.cylinder_load(0).force;
    INFO("net " << net.transpose() << " weight " << weight.transpose() << " walls " << walls.transpose());
    CHECK((net - (weight - walls)).norm() < 1e-9 * weight.norm());
  }
  // And once settled, the floor and the mould together carry the weight.
  CHECK(sim.plane_load(0).contacts > 0);
  CHECK(sim.plane_load(0).force.z() < 0);
}

TEST_CASE("simulation: results are bitwise reproducible for a given thread count", "[simulation][threads]") {
  for (int threads : {1, 2}) {
    DYNAMIC_SECTION(threads << " thread(s)") {
      auto a = column(400, threads);
      auto b = column(400, threads);
      a.run(3000);
      b.run(3000);
      bool same = true;
      for (std::size_t i = 0; i < a.particles().size(); ++i)
        same = same && a.particles().position(i) == b.particles().position(i) &&
               a.particles().id[i] == b.particles().id[i];
      CHECK(same);
    }
  }
}

TEST_CASE("simulation: the wall lists change no result, with walls that move, jump and turn",
          "[simulation][walls]") {
  // The oracle: the same run testing every particle against every wall at every step. The floor
  // rises and the mould shrinks at a steady speed, and between steps both jump (each jump below
  // skin/2, so only their sum calls for a new list); later the floor tilts and the mould's axis
  // moves. Re-sorts permute the lists too (one every 2 rebuilds).
  for (int threads : {1, 2}) {
    DYNAMIC_SECTION(threads << " thread(s)") {
      auto listed = column(400, threads, 2, true);
      auto every = column(400, threads, 2, false);
      for (auto* sim : {&listed, &every}) {  // thrown at the floor and the mould
        auto& s = sim->particles();
        for (std::size_t i = 0; i < s.size(); ++i) {
          const vec3 x = s.position(i);
          const real rho = std::hypot(x.x(), x.y());
          s.velocity.z[i] -= 1.0;
          if (rho > 0) s.velocity.x[i] += 0.5 * x.x() / rho, s.velocity.y[i] += 0.5 * x.y() / rho;
        }
      }
      std::size_t checked = 0, shorter = 0, plane_contacts = 0, cylinder_contacts = 0;
      listed.add_observer(1, [&](const auto& sim) {  // wall contacts, summed over the steps
        plane_contacts += sim.plane_load(0).contacts;
        cylinder_contacts += sim.cylinder_load(0).contacts;
      });
      for (int block = 0; block < 16; ++block) {
        for (auto* sim : {&listed, &every}) {
          if (block >= 4) {
            sim->plane(0).velocity = vec3(0, 0, 0.02);
            sim->plane(0).point.z() += 0.04e-3;
            sim->cylinder(0).radial_velocity = -0.01;
            sim->cylinder(0).radius -= 0.02e-3;
          }
          if (block == 10) {
            sim->plane(0).normal = vec3(0.002, 0, 1).normalized();
            sim->cylinder(0).centre_x += 0.05e-3;
          }
          sim->run(1000);
        }
        const auto& a = listed.particles();
        const auto& b = every.particles();
        bool same = true;
        for (std::size_t i = 0; i < a.size(); ++i)
          same = same && a.id[i] == b.id[i] && a.position(i) == b.position(i) &&
                 a.velocity(i) == b.velocity(i) && a.angular_velocity(i) == b.angular_velocity(i);
        INFO("after block " << block);
        REQUIRE(same);
        CHECK(listed.plane_load(0).force == every.plane_load(0).force);
        CHECK(listed.cylinder_load(0).force == every.cylinder_load(0).force);
        CHECK(listed.plane_load(0).contacts == every.plane_load(0).contacts);
        ++checked;
        shorter += listed.near_plane(0).size() < a.size() / 2 && listed.near_cylinder(0).size() < a.size();
        // The oracle's lists hold every particle.
        CHECK(every.near_plane(0).size() == a.size());
      }
      CHECK(plane_contacts > 10000);
      CHECK(cylinder_contacts > 1000);
      CHECK(shorter == checked);  // the lists did leave particles out
      CHECK(listed.neighbours().rebuilds() > 2);
    }
  }
}

TEST_CASE("simulation: a wall that creeps up on particles at rest finds them", "[simulation][walls]") {
  // No gravity, no motion, so the neighbour list is not rebuilt until a wall pushes: only the
  // walls' own movement can bring particles into their lists. A floor starts 1.15 mm below a
  // layer of beads (more than the lists' margin of 2 skins, 0.9 mm) and jumps up by 0.2 mm
  // (< skin/2) at a time; a mould shrinks onto the layer's rim the same way. Oracle: the run
  // without wall lists.
  auto p = material::paper_table_1();
  const auto make = [&](bool wall_lists) {
    simulation::simulation<> sim(p.table, {.time_step = 4e-7,
                                           .gravity = vec3::Zero(),
                                           .skin = 0.45e-3,
                                           .threads = 1,
                                           .wall_lists = wall_lists});
    particle_id id = 0;
    for (int a = -3; a <= 3; ++a)
      for (int b = -3; b <= 3; ++b)
        sim.add_particle({.id = id++,
                          .position = vec3(3.2e-3 * a, 3.2e-3 * b, 0.01),
                          .radius = 0.0015,
                          .material = p.glass});
    sim.add_plane({.name = "floor", .point = vec3(0, 0, 0.01 - 0.0015 - 1.15e-3), .material = p.glass});
    sim.add_cylinder(
        {.name = "mould", .radius = std::hypot(9.6e-3, 9.6e-3) + 0.0015 + 1.15e-3, .material = p.glass});
    return sim;
  };
  auto listed = make(true), every = make(false);
  std::size_t plane_contacts = 0, cylinder_contacts = 0, rebuilds_before_contact = 0;
  listed.add_observer(1, [&](const auto& sim) {
    if (plane_contacts + cylinder_contacts == 0) rebuilds_before_contact = sim.neighbours().rebuilds();
    plane_contacts += sim.plane_load(0).contacts;
    cylinder_contacts += sim.cylinder_load(0).contacts;
  });
  for (int jump = 0; jump < 8; ++jump) {
    for (auto* sim : {&listed, &every}) {
      sim->plane(0).point.z() += 0.2e-3;
      sim->cylinder(0).radius -= 0.2e-3;
      sim->run(100);
    }
    bool same = true;
    for (std::size_t i = 0; i < listed.particles().size(); ++i)
      same = same && listed.particles().position(i) == every.particles().position(i) &&
             listed.particles().velocity(i) == every.particles().velocity(i);
    INFO("after jump " << jump);
    REQUIRE(same);
  }
  CHECK(rebuilds_before_contact == 1);  // the first build only
  CHECK(plane_contacts > 0);
  CHECK(cylinder_contacts > 0);
}

TEST_CASE("simulation: re-sorting changes the memory order, not the physics", "[simulation][storage]") {
  auto sorted = column(400, 1, 1);  // re-sort at every rebuild
  auto plain = column(400, 1, 0);   // never
  for (auto* sim : {&sorted, &plain})
    for (std::size_t i = 0; i < 400; ++i) sim->particles().velocity.z[i] -= 0.5;  // keep the list busy
  sorted.run(4000);
  plain.run(4000);
  REQUIRE(sorted.neighbours().rebuilds() > 2);
  // Same particles by id, same positions up to the rounding of a different summation order.
  std::vector<vec3> by_id(400);
  for (std::size_t i = 0; i < 400; ++i)
    by_id[static_cast<std::size_t>(plain.particles().id[i])] = plain.particles().position(i);
  bool reordered = false;
  double worst = 0;
  for (std::size_t i = 0; i < 400; ++i) {
    reordered = reordered || sorted.particles().id[i] != static_cast<particle_id>(i);
    worst = std::max(
        worst,
        (sorted.particles().position(i) - by_id[static_cast<std::size_t>(sorted.particles().id[i])]).norm());
  }
  CHECK(reordered);
  CHECK(worst < 1e-9);
}

TEST_CASE("simulation: re-sorting two size classes changes the memory order, not the physics",
          "[simulation][storage]") {
  // Random speeds of 0.5 m/s: the small particles collide with the beads around them.
  auto sorted = mixed_column(400, 1, 1, 0.5);  // re-sort at every rebuild
  auto plain = mixed_column(400, 1, 0, 0.5);   // never
  const std::size_t n = plain.particles().size();
  for (auto* sim : {&sorted, &plain})
    for (std::size_t i = 0; i < n; ++i) sim->particles().velocity.z[i] -= 1.5;  // keep the list busy
  sorted.run(6000);
  plain.run(6000);
  REQUIRE(sorted.neighbours().rebuilds() > 2);
  REQUIRE(sorted.neighbours().grid().levels() > 1);
  REQUIRE(sorted.pair_stats().contacts > 20);
  bool reordered = false;
  std::vector<vec3> by_id(n);
  for (std::size_t i = 0; i < n; ++i)
    by_id[static_cast<std::size_t>(plain.particles().id[i])] = plain.particles().position(i);
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i) {
    reordered = reordered || sorted.particles().id[i] != plain.particles().id[i];
    worst = std::max(
        worst,
        (sorted.particles().position(i) - by_id[static_cast<std::size_t>(sorted.particles().id[i])]).norm());
  }
  CHECK(reordered);
  CHECK(worst < 1e-9);
}

TEST_CASE("simulation: after a re-sort, small and large particles that touch sit close in the store",
          "[simulation][storage]") {
  // A column 20 bead layers tall. Ordered by layer of the coarser class's cells first, a small
  // particle and a bead within the skin of each other sit in the same layer or the next: at
  // most about two layers (an eighth of the store) apart. Ordered by size class first, the small
  // particles filled the first part of the store and a small one at the top was a whole class
  // away from the beads beside it.
  auto sim = mixed_column(400, 1, 1);
  for (std::size_t i = 0; i < sim.particles().size(); ++i) sim.particles().velocity.z[i] -= 1.5;
  sim.run(6000);
  REQUIRE(sim.neighbours().rebuilds() > 2);
  const auto& s = sim.particles();
  const auto& list = sim.neighbours();
  std::size_t mixed_pairs = 0, farthest = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (index_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
      const index_t j = list.neighbours[k];
      if (s.radius[i] == s.radius[j]) continue;
      ++mixed_pairs;
      farthest = std::max<std::size_t>(farthest, i > j ? i - j : j - i);
    }
  REQUIRE(mixed_pairs > 100);
  CHECK(farthest < s.size() / 4);
}

TEST_CASE("simulation: wall_load::normal_force sums the normal force magnitudes, merged over threads",
          "[simulation][walls][threads]") {
  // Eight glass beads at rest, far apart from each other, each pressed against the inside of the
  // mould by a known overlap delta_k and onto the floor by a known overlap epsilon_k. At rest
  // there is no damping and no tangential force, so each contact carries the Hertz force
  // F = 4/3 E* sqrt(R) delta^1.5, with R = the bead's radius (a wall is a flat body of the same
  // material: E* = E / (2 (1 - nu^2)), as in LIGGGHTS). The radial load of the mould is the sum
  // of these magnitudes, whatever the directions (the forces nearly cancel as vectors).
  const double E = 70e9, nu = 0.22, r = 0.0015, mould = 0.019;
  const double e_star = E / (2 * (1 - nu * nu));
  auto hertz = [&](double delta) { return 4.0 / 3.0 * e_star * std::sqrt(r) * std::pow(delta, 1.5); };
  double radial = 0, floor = 0;
  for (int k = 0; k < 8; ++k) {
    radial += hertz(1e-6 * (k + 1));
    floor += hertz(0.5e-6 * (k + 2));
  }
  for (int threads : {1, 2}) {
    DYNAMIC_SECTION(threads << " thread(s)") {
      auto p = material::paper_table_1();
      simulation::simulation<> sim(p.table, {.time_step = 3e-7, .gravity = vec3::Zero(), .threads = threads});
      for (int k = 0; k < 8; ++k) {
        const double angle = 2 * std::numbers::pi * k / 8, rho = mould - r + 1e-6 * (k + 1);
        sim.add_particle(
            {.id = k,
             .position = vec3(rho * std::cos(angle), rho * std::sin(angle), r - 0.5e-6 * (k + 2)),
             .radius = r,
             .material = p.glass});
      }
      sim.add_plane({.name = "floor", .material = p.glass});
      sim.add_cylinder({.name = "mould", .radius = mould, .material = p.glass});
      sim.prepare();
      REQUIRE(sim.threads() == threads);
      CHECK(sim.pair_stats().contacts == 0);
      CHECK(sim.cylinder_load(0).contacts == 8);
      CHECK(sim.plane_load(0).contacts == 8);
      CHECK(sim.cylinder_load(0).normal_force == Approx(radial).epsilon(1e-9));
      CHECK(sim.plane_load(0).normal_force == Approx(floor).epsilon(1e-9));
      // The floor's normal forces all point the same way: there the sum is also |force|.
      CHECK(sim.plane_load(0).force.norm() == Approx(floor).epsilon(1e-9));
      CHECK(sim.cylinder_load(0).force.norm() < 0.5 * radial);
    }
  }
}

TEST_CASE("simulation: the step profile gives each phase and each named force hook its time",
          "[simulation][profile]") {
  auto sim = column(200, 1);
  sim.add_force_hook([](simulation::simulation<>&) {}, "idle");
  // A hook that takes at least 2 ms: its share must go to it and to nothing else.
  sim.add_force_hook(
      [](simulation::simulation<>&) {
        const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(2);
        while (std::chrono::steady_clock::now() < until) {
        }
      },
      "slow");
  sim.prepare();
  sim.reset_profile();
  sim.run(10);
  const simulation::step_profile& p = sim.profile();
  CHECK(p.steps == 10);
  REQUIRE(p.hooks.size() == 2);
  CHECK(p.hooks[0].name == "idle");
  CHECK(p.hooks[1].name == "slow");
  CHECK(p.hooks[1].seconds >= 10 * 2e-3);
  CHECK(p.hooks[0].seconds < p.hooks[1].seconds / 10);
  // The slow hook runs inside the force evaluation; its time is not counted as contacts.
  CHECK(p.contacts < p.hooks[1].seconds);
  CHECK(p.contacts > 0);
  CHECK(p.integrate > 0);
  CHECK(p.total() ==
        Approx(p.integrate + p.neighbours + p.contacts + p.checks + p.observers + p.hook_seconds()));
  const simulation::step_profile before = p;
  sim.run(5);
  const simulation::step_profile d = sim.profile().since(before);
  CHECK(d.steps == 5);
  CHECK(d.hooks[1].seconds >= 5 * 2e-3);
  sim.reset_profile();
  CHECK(sim.profile().steps == 0);
  CHECK(sim.profile().hooks.size() == 2);
  CHECK(sim.profile().hooks[1].seconds == 0);
}

namespace {

/// 1,000 beads three diameters apart (none within another's skin) in slots [0, 1000), and above
/// them a cubic lattice of 1,000 beads that touch their six neighbours in slots [1000, 2000):
/// on 2 threads thread 0's block has no contact and thread 1's all 2,700 of them.
simulation::simulation<> lopsided(int threads) {
  auto p = material::paper_table_1();
  const real r = 0.0015;
  simulation::simulation<> sim(p.table, {.time_step = 4e-7, .gravity = vec3::Zero(), .threads = threads});
  int id = 0;
  for (int k = 0; k < 1000; ++k)
    sim.add_particle({.id = id++,
                      .position = 6 * r * vec3(k % 10, (k / 10) % 10, k / 100),
                      .radius = r,
                      .material = p.glass});
  const real a = 2 * r * 0.9995;
  for (int k = 0; k < 1000; ++k)
    sim.add_particle({.id = id++,
                      .position = vec3(0, 0, 0.1) + a * vec3(k % 10, (k / 10) % 10, k / 100),
                      .radius = r,
                      .material = p.glass});
  return sim;
}

}  // namespace

TEST_CASE("simulation: the step profile gives each thread's kernels and its wait for the others",
          "[simulation][profile][threads]") {
#ifdef _OPENMP
  const std::vector<int> counts = {1, 2};
#else
  const std::vector<int> counts = {1};
#endif
  for (const int threads : counts) {
    INFO("threads = " << threads);
    auto sim = lopsided(threads);
    sim.prepare();
    REQUIRE(sim.threads() == threads);
    REQUIRE(sim.pair_stats().contacts == 2700);  // 3 x 10 x 10 x 9 lattice bonds
    // Thread 0's kernels take about a twentieth of thread 1's on an idle machine. On a loaded one
    // (ctest -j2, each test on 2 threads) a thread descheduled inside its kernels can take longer:
    // the ratio must hold in one of three rounds.
    simulation::step_profile prof;
    for (int round = 0; round < 3; ++round) {
      sim.reset_profile();
      sim.run(100);
      prof = sim.profile();
      if (threads == 1 || prof.threads.at(1).kernels > 2 * prof.threads.at(0).kernels) break;
    }
    REQUIRE(prof.threads.size() == static_cast<std::size_t>(threads));
    CHECK(prof.active_threads() == static_cast<std::size_t>(threads));
    for (const auto& t : prof.threads) {
      // Each thread's part of the phase lies inside it: the loads in `contacts`, the second half
      // kick in `integrate`, the fault scan in `checks`.
      CHECK(t.kernels > 0);
      CHECK(t.finishing > 0);
      CHECK(t.kernels + t.waiting + t.finishing <= prof.contacts + prof.integrate + prof.checks);
    }
    if (threads == 1) {
      CHECK(prof.threads[0].waiting < 0.1 * prof.threads[0].kernels);  // no barrier: two clock reads
      CHECK(prof.kernel_imbalance() == Approx(1));
    } else {
      // Not compared: the waits, which a loaded machine fills with time spent descheduled.
      CHECK(prof.threads[1].kernels > 2 * prof.threads[0].kernels);
      CHECK(prof.threads[0].waiting > 0);
      CHECK(prof.kernel_imbalance() > 1.3);
      CHECK(prof.kernel_imbalance() <= 2);
    }
    // since() and reset_profile() cover the threads too.
    const std::size_t busy = prof.threads.size() - 1;
    CHECK(sim.profile().since(prof).threads[busy].kernels == 0);
    sim.run(10);
    const simulation::step_profile later = sim.profile();
    CHECK(later.since(prof).threads[busy].kernels ==
          later.threads[busy].kernels - prof.threads[busy].kernels);
    CHECK(later.since(prof).threads[busy].kernels > 0);
    sim.reset_profile();
    CHECK(sim.profile().threads.size() == static_cast<std::size_t>(threads));
    CHECK(sim.profile().threads[0].kernels == 0);
    CHECK(sim.profile().active_threads() == 0);
    CHECK(sim.profile().kernel_imbalance() == 0);
  }
}

#ifdef _OPENMP
TEST_CASE("simulation: a team smaller than the threads asked for does every block, with the same bits",
          "[simulation][threads]") {
  // step() inside the caller's own parallel region, with nesting off: the step's regions get a
  // team of one thread however many they ask for. That thread must do both blocks (before, it
  // did block 0 only, so the other half of the store got no loads, no kick and no fault scan).
  auto plain = lopsided(2), nested = lopsided(2);
  plain.prepare();
  nested.prepare();
  REQUIRE(nested.threads() == 2);
  plain.run(50);
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(1);
  int outer = 0;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    {
      outer = omp_get_num_threads();
      nested.reset_profile();
      nested.run(50);
    }
  }
  omp_set_max_active_levels(levels);
  REQUIRE(outer == 2);  // else the step's regions were not nested, and had their threads
  CHECK(nested.profile().active_threads() == 1);
  const auto& a = plain.particles();
  const auto& b = nested.particles();
  REQUIRE(a.size() == b.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    differ += a.position(i) != b.position(i) || a.velocity(i) != b.velocity(i) ||
              a.angular_velocity(i) != b.angular_velocity(i) || a.id[i] != b.id[i];
  CHECK(differ == 0);
  CHECK(plain.pair_stats().contacts == nested.pair_stats().contacts);
}
#endif

TEST_CASE("simulation: the forces are the kernels' loads added block after block, on 1 to 3 threads",
          "[simulation][threads]") {
  // The simulation adds its kernels' loads into a ring per thread and finishes particles as the
  // pair kernel passes them; particles another thread also adds to go through a side buffer.
  // Against that: the kernels run by hand, each block of rows (the simulation's split) into a
  // buffer of the whole store, pairs then floor then mould, added block after block onto
  // gravity (and a force hook's forces). The same bits, in four store orders:
  // - "lattice": each bead, then the small particle beside it; a bead's row sees the small
  //   particles around it, before and after it in the store;
  // - "layers": each layer's small particles, then its beads (the order a re-sort gives), whose
  //   rows see the small ones: a block's rows reach into the block before;
  // - "shuffled": rows reach anywhere, and most particles are added to by several threads;
  // - "lone": the lattice, then 600 beads above it, each alone against the mould. No list
  //   entry reads them: they are finished after the pair kernel, with the lattice's last
  //   particles, more of them than the ring has lines, and their walls must not add into lines
  //   still in use.
  using sim_t = simulation::simulation<>;
  constexpr std::size_t hs = sim_t::history_size;
  auto p = material::paper_table_1();
  const real r = 0.0015, a = 0.999 * 2 * r, mould = 3 * a + r - 1e-6, small = a / std::sqrt(2.0) - r + 2e-6;
  for (const std::string order : {"lattice", "layers", "shuffled", "lone"})
    for (const bool hook : {false, true})
      for (const int threads : {1, 2, 3}) {
        DYNAMIC_SECTION(order << ", " << threads << " thread(s)" << (hook ? ", with a force hook" : "")) {
          std::vector<storage::particle_init> beads;
          const auto bead = [&](const vec3& x, real radius) {
            const real k = static_cast<real>(beads.size());
            return storage::particle_init{
                .position = x,
                .radius = radius,
                .material = p.glass,
                .velocity = 0.05 * vec3(std::sin(k), std::cos(1.3 * k), std::sin(0.7 * k)),
                .angular_velocity = 20 * vec3(std::cos(0.9 * k), std::sin(1.7 * k), std::cos(k))};
          };
          // A simple cubic lattice of beads overlapping by 0.1 % of a diameter (the lower one on
          // the floor by 1 um), against the mould by 1 um (4 per layer); a small bead in each
          // lattice square, 2 um into four beads.
          const auto lattice = [&](int layers, real z0) {
            for (int iz = 0; iz < layers; ++iz) {
              std::vector<storage::particle_init> large, smalls;
              for (int iy = -4; iy <= 4; ++iy)
                for (int ix = -4; ix <= 4; ++ix) {
                  const vec3 x(ix * a, iy * a, z0 + iz * a);
                  if (x.head<2>().norm() <= 3 * a) (order == "layers" ? large : beads).push_back(bead(x, r));
                  const vec3 c = x + vec3(a / 2, a / 2, 0);
                  if (c.head<2>().norm() < mould - small)
                    (order == "layers" ? smalls : beads).push_back(bead(c, small));
                }
              beads.insert(beads.end(), smalls.begin(), smalls.end());
              beads.insert(beads.end(), large.begin(), large.end());
            }
          };
          lattice(6, r - 1e-6);
          if (order == "lone") {
            for (int k = 0; k < 600; ++k) {
              const real angle = 2 * std::numbers::pi * (k % 8) / 8, z = 7 * a + 3 * r * (k / 8);
              beads.push_back(bead(
                  vec3((mould - r + 1e-6) * std::cos(angle), (mould - r + 1e-6) * std::sin(angle), z), r));
            }
          }
          if (order == "shuffled") std::shuffle(beads.begin(), beads.end(), std::mt19937_64(7));
          sim_t sim(p.table, {.time_step = 1e-7, .threads = threads});
          for (const auto& b : beads) sim.add_particle(b);
          sim.add_plane({.name = "floor", .material = p.loading_plate});
          sim.add_cylinder({.name = "mould", .radius = mould, .material = p.glass});
          const auto hook_force = [](std::size_t i) {
            return vec3(1e-4 * std::sin(real(i)), 2e-4, -1e-4 * std::cos(real(i)));
          };
          if (hook)
            sim.add_force_hook([&](sim_t& s) {
              for (std::size_t i = 0; i < s.particles().size(); ++i)
                s.particles().force.add(i, hook_force(i));
            });
          sim.prepare();
          REQUIRE(sim.threads() == threads);
          const auto& s = sim.particles();
          const std::size_t n = s.size();
          neighbour::verlet_list list(sim.neighbours().skin());
          list.build(s);
          REQUIRE(list.neighbours == sim.neighbours().neighbours);
          contact::pair_history history(hs);
          history.follow(list);  // a list just built: every pair at zero, as the simulation's
          // Whether the threads' rows reach into other blocks, as each order means them to.
          bool into_next = false, into_previous = false;
          for (int t = 0; t < threads; ++t)
            for (std::size_t i = n * t / threads; i < n * (t + 1) / threads; ++i)
              for (index_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
                into_next = into_next || list.neighbours[k] >= n * (t + 1) / threads;
                into_previous = into_previous || list.neighbours[k] < n * t / threads;
              }
          if (threads > 1 && order != "lone") CHECK((into_next || into_previous));
          if (threads > 1 && order == "layers") CHECK(into_previous);
          if (threads > 1 && order == "shuffled") CHECK((into_next && into_previous));
          const contact::store_particles view(s);
          const real dt = sim.time_step();
          std::vector<vec3> force(n), torque(n, vec3::Zero());
          std::vector<real> rolling(n, 0);
          for (std::size_t i = 0; i < n; ++i) {
            force[i] = (1 / s.inv_mass[i]) * sim.params().gravity;
            if (hook) force[i] += hook_force(i);
          }
          std::vector<real> floor_history(n * hs, 0), mould_history(n * hs, 0);
          contact::kernel_stats pairs, walls;
          geometry::wall_load floor, side;
          for (int t = 0; t < threads; ++t) {
            const std::size_t lo = n * t / threads, hi = n * (t + 1) / threads;
            std::vector<contact::kernel_load> out(n);
            contact::kernel_stats st;
            geometry::wall_load fl, ml;
            contact::pair_forces(view, list, history.data(), sim.materials(), sim.law(), dt, lo, hi,
                                 out.data(), st);
            contact::plane_forces(view, sim.plane(0), sim.materials(), sim.law(), dt, floor_history.data(),
                                  contact::slot_range{lo, hi}, out.data(), fl, walls);
            contact::cylinder_forces(view, sim.cylinder(0), sim.materials(), sim.law(), dt,
                                     mould_history.data(), contact::slot_range{lo, hi}, out.data(), ml,
                                     walls);
            pairs.merge(st);
            for (const auto& [total, part] : {std::pair{&floor, &fl}, std::pair{&side, &ml}}) {
              total->force += part->force;
              total->torque += part->torque;
              total->normal_force += part->normal_force;
              total->contacts += part->contacts;
            }
            for (std::size_t i = 0; i < n; ++i) {
              force[i] += out[i].force;
              torque[i] += out[i].torque;
              rolling[i] += out[i].rolling;
            }
          }
          REQUIRE(pairs.contacts > n);
          REQUIRE(floor.contacts > 20);
          REQUIRE(side.contacts >= (order == "lone" ? 600 : 24));
          // The same bits without fused multiply-adds. With them, the simulation's m g + load in
          // one expression and the test's two additions round differently: a few operations of
          // 2^-53 on each value, so 1e-14 of the largest (the comparison at the same slot still
          // catches a load added to the wrong particle or twice).
          real fmax = 0, tmax = 0, rmax = 0;
          for (std::size_t i = 0; i < n; ++i) {
            fmax = std::max(fmax, force[i].norm());
            tmax = std::max(tmax, torque[i].norm());
            rmax = std::max(rmax, std::abs(rolling[i]));
          }
          const auto near = [](const auto& got, const auto& want, real scale) {
            if constexpr (test::bitwise)
              return got == want;
            else
              return vec3(got - want).norm() <= 1e-14 * scale;
          };
          std::size_t differ = 0;
          for (std::size_t i = 0; i < n; ++i)
            differ += !near(s.force(i), force[i], fmax) || !near(s.torque(i), torque[i], tmax) ||
                      !(test::bitwise ? s.rolling_torque[i] == rolling[i]
                                      : std::abs(s.rolling_torque[i] - rolling[i]) <= 1e-14 * rmax);
          CHECK(differ == 0);
          CHECK(sim.pair_stats().contacts == pairs.contacts);
          CHECK(sim.pair_stats().worst_overlap_ratio == pairs.worst_overlap_ratio);
          CHECK(sim.wall_stats().contacts == walls.contacts);
          CHECK(sim.plane_load(0).force == floor.force);
          CHECK(sim.plane_load(0).torque == floor.torque);
          CHECK(sim.plane_load(0).normal_force == floor.normal_force);
          CHECK(sim.cylinder_load(0).force == side.force);
          CHECK(sim.cylinder_load(0).normal_force == side.normal_force);
          CHECK(sim.cylinder_load(0).contacts == side.contacts);
        }
      }
}
