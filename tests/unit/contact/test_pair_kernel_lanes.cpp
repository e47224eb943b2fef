// SPDX-License-Identifier: MIT
// The lane form of the contact law and the pair kernel that uses it, against the scalar forms
// (which the numeric tests verify against analytic and published values): the same results bit
// for bit where the compiler fuses no multiply-add (the test preset), within rounding elsewhere.
#include <granulartriax/contact/contact.hpp>
#include <granulartriax/contact/pair_forces.hpp>
#include <granulartriax/material/presets.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include "bitwise.hpp"

#include <catch2/catch.hpp>

#include <bit>
#include <cstdint>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

using namespace granulartriax;
using namespace granulartriax::contact;

namespace {

using granulartriax::test::bitwise;  // bit for bit without fused multiply-adds, to rounding with them

/// Counts values of `got` that differ from `want`: bit for bit, or beyond `scale` * 1e-9.
struct comparison {
  std::size_t compared = 0, differing = 0, not_bitwise = 0;
  real worst = 0;  ///< largest |want - got| / scale [-]
  void check(real want, real got, real scale) {
    ++compared;
    if (std::memcmp(&want, &got, sizeof(real)) != 0) {
      ++not_bitwise;
      if (scale > 0) worst = std::max(worst, std::abs(want - got) / scale);
    }
    const bool same =
        bitwise ? std::memcmp(&want, &got, sizeof(real)) == 0 : std::abs(want - got) <= 1e-9 * scale;
    if (!same) {
      if (differing++ < 5) UNSCOPED_INFO("want " << want << " got " << got);
    }
  }
  void check(const vec3& want, const vec3& got, real scale) {
    for (int c = 0; c < 3; ++c) check(want[c], got[c], scale);
  }
};

/// Particles of the paper's 3 mm beads and 0.5 mm membrane particles, glass or membrane, placed
/// at random in a box so that each touches a few others; velocities and spins at random.
std::vector<kernel_particle> random_particles(std::size_t n, real box, const material::paper_materials& m,
                                              std::mt19937_64& rng, int material = -1) {
  std::uniform_real_distribution<real> u(-1, 1), pos(0, box);
  std::vector<kernel_particle> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool bead = i % 4 != 0;
    p[i].position = vec3(pos(rng), pos(rng), pos(rng));
    p[i].radius = bead ? 1.5e-3 : 0.25e-3;
    const real density = bead ? 2500 : 1100;
    p[i].inv_mass = 1 / (density * 4.0 / 3.0 * M_PI * std::pow(p[i].radius, 3));
    p[i].velocity = vec3(u(rng), u(rng), u(rng)) * 0.05;
    p[i].angular_velocity = vec3(u(rng), u(rng), u(rng)) * 20;
    p[i].material = material >= 0 ? static_cast<material::material_id>(material)
                    : bead        ? m.glass
                                  : m.membrane;
  }
  return p;
}

/// The largest window_hi[c + 1] - window_lo[c] of the list: what a load ring must hold for the
/// scalar kernel, whose rows may run into the next chunk.
std::size_t two_chunk_span(const neighbour::verlet_list& list) {
  std::size_t span = 0;
  for (std::size_t c = 0; c < list.window_lo.size(); ++c)
    span = std::max<std::size_t>(span, list.window_hi[std::min(c + 1, list.window_hi.size() - 1)] -
                                           list.window_lo[c]);
  return span;
}

/// The pair kernel into a load ring of `lines` lines with on_final, as the simulation runs it
/// (two blocks of rows, one after the other, the ring reused), through `ring_view`, against each
/// block into a buffer of the whole store through `whole_view`, each from a copy of `history`.
/// When the kernel hands particles back, each must hold all of its block's contributions, bit
/// for bit; the caller then clears its line, which the ring reuses.
template <class V, class W, class Law>
void check_load_ring(const V& whole_view, const W& ring_view, const neighbour::verlet_list& list,
                     const std::vector<real>& history, const material::material_table& table, const Law& law,
                     std::size_t lines, std::size_t n) {
  INFO("a load ring of " << lines << " lines for " << n << " particles");
  REQUIRE(lines < n);
  const real dt = 3e-7;
  const auto same = [](const kernel_load& a, const kernel_load& b) {
    return std::memcmp(a.force.data(), b.force.data(), 3 * sizeof(real)) == 0 &&
           std::memcmp(a.torque.data(), b.torque.data(), 3 * sizeof(real)) == 0 &&
           std::memcmp(&a.rolling, &b.rolling, sizeof(real)) == 0;
  };
  std::vector<real> hr = history, hw = history;
  std::vector<kernel_load> lines_of_ring(lines);
  const load_ring ring{lines_of_ring.data(), lines - 1};
  std::size_t calls = 0;
  for (const auto& [lo, hi] :
       {std::pair<std::size_t, std::size_t>{0, n / 3}, std::pair<std::size_t, std::size_t>{n / 3, n}}) {
    std::vector<kernel_load> whole(n);
    kernel_stats st_w, st_r;
    pair_forces(whole_view, list, hw.data(), table, law, dt, lo, hi, whole.data(), st_w);
    std::size_t done = 0, differ = 0;
    bool monotone = true;
    const auto take = [&](std::size_t to) {
      for (; done < to; ++done) {
        differ += !same(ring[done], whole[done]);
        ring[done] = {};
      }
    };
    pair_forces(ring_view, list, hr.data(), table, law, dt, lo, hi, ring, st_r, [&](std::size_t bound) {
      monotone = monotone && bound >= done;
      ++calls;
      take(std::max(bound, done));
    });
    take(n);
    CHECK(monotone);
    CHECK(differ == 0);
    CHECK(st_r.contacts == st_w.contacts);
    CHECK(st_r.worst_overlap_ratio == st_w.worst_overlap_ratio);
  }
  CHECK(calls > n / lines);  // the ring went round
  CHECK(std::memcmp(hr.data(), hw.data(), hr.size() * sizeof(real)) == 0);
}

/// A hand-made list and the contact history of its entries (3 reals per entry), as the kernels
/// take them.
struct list_and_history {
  neighbour::verlet_list list;
  std::vector<real> history;
};

/// The half list of every pair within `cutoff` of touching, in random row order (j may be
/// below or above i), with springs of every kind: small and in the tangent plane, long enough to
/// slide, turned out of the plane by a large angle, and zero.
list_and_history random_list(const std::vector<kernel_particle>& p, real cutoff, std::mt19937_64& rng) {
  std::uniform_real_distribution<real> u(-1, 1), u01(0, 1);
  list_and_history out{neighbour::verlet_list(cutoff), {}};
  neighbour::verlet_list& l = out.list;
  const std::size_t n = p.size();
  l.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    l.offsets[i] = static_cast<index_t>(l.neighbours.size());
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || (j < i) == ((i + j) % 2 == 0)) continue;  // each pair once, on either side
      const vec3 dx = p[i].position - p[j].position;
      if (dx.norm() >= p[i].radius + p[j].radius + cutoff) continue;
      l.neighbours.push_back(static_cast<index_t>(j));
      const vec3 normal = dx.normalized();
      vec3 s(u(rng), u(rng), u(rng));
      const real kind = u01(rng);
      const real length = kind < 0.3 ? 1e-5 : 1e-8;       // long springs slide
      const real out_of_plane = kind > 0.9 ? 0.3 : 1e-7;  // a few turned a lot
      s = (s - s.dot(normal) * normal) * length + out_of_plane * length * normal;
      if (kind > 0.8 && kind < 0.85) s.setZero();
      for (int c = 0; c < 3; ++c) out.history.push_back(s[c]);
    }
  }
  l.offsets[n] = static_cast<index_t>(l.neighbours.size());
  l.index_owners();
  return out;
}

/// The law without its lane form: the kernels then take the scalar path.
template <class Law>
struct scalar_only {
  static constexpr std::size_t history_size = Law::history_size;
  Law law;
  [[nodiscard]] contact_result evaluate(const material::pair_constants& c, const contact_geometry& g,
                                        const vec3& v, real dt, real* h) const {
    return law.evaluate(c, g, v, dt, h);
  }
};
static_assert(ContactLaw<scalar_only<hertz_mindlin_rolling>> &&
              !LaneContactLaw<scalar_only<hertz_mindlin_rolling>>);

void check_load(comparison& cmp, const geometry::wall_load& want, const geometry::wall_load& got) {
  const real f = want.force.norm(), t = want.torque.norm();
  cmp.check(want.force, got.force, f);
  cmp.check(want.torque, got.torque, t);
  cmp.check(want.normal_force, got.normal_force, want.normal_force);
  CHECK(want.contacts == got.contacts);
}

}  // namespace

TEST_CASE("lane law: evaluate_lanes equals evaluate in every lane", "[contact][lanes]") {
  const hertz_mindlin_rolling law;
  const auto paper = material::paper_table_1();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<real> u(-1, 1), u01(0, 1);
  const real dt = 3e-7;
  comparison cmp;
  std::size_t slid = 0;
  for (int round = 0; round < 512; ++round) {
    // lane_width contacts: random geometry, velocities, springs and pair constants.
    contact_geometry g[lane_width];
    vec3 v_rel[lane_width];
    material::pair_constants c[lane_width];
    real h[lane_width][3];
    alignas(64) real buf[16][lane_width];
    for (std::size_t l = 0; l < lane_width; ++l) {
      const vec3 n = vec3(u(rng), u(rng), u(rng)).normalized();
      g[l].normal = n;
      g[l].overlap = (l % 3 == 0 ? 1e-5 : 2e-7) * u01(rng) + 1e-9;
      const real ri = 1.5e-3, rj = l % 2 ? 1.5e-3 : 0.25e-3;
      g[l].radius = ri * rj / (ri + rj);
      g[l].mass = 1e-5 * (0.1 + u01(rng));
      g[l].lever_i = ri - 0.5 * g[l].overlap;
      g[l].lever_j = rj - 0.5 * g[l].overlap;
      v_rel[l] = vec3(u(rng), u(rng), u(rng)) * 0.01;
      c[l] = paper.table.constants(l % 2 ? paper.glass : paper.membrane, paper.glass);
      vec3 s(u(rng), u(rng), u(rng));
      const real length = (round + l) % 5 == 0 ? 1e-5 : 1e-8;
      s = (s - s.dot(n) * n) * length + ((round + l) % 11 == 0 ? 0.3 : 1e-7) * length * n;
      if ((round + l) % 13 == 0) s.setZero();
      for (int q = 0; q < 3; ++q) h[l][q] = s[q];
    }
    const auto gather = [&](int row, auto value) {
      for (std::size_t l = 0; l < lane_width; ++l) buf[row][l] = value(l);
      return load_lanes(buf[row]);
    };
    constants_lanes cl{gather(0, [&](auto l) { return c[l].effective_youngs; }),
                       gather(1, [&](auto l) { return c[l].effective_shear; }),
                       gather(2, [&](auto l) { return c[l].beta; }),
                       gather(3, [&](auto l) { return c[l].static_friction; }),
                       gather(4, [&](auto l) { return c[l].rolling_friction; })};
    geometry_lanes gl;
    gl.normal = {gather(5, [&](auto l) { return g[l].normal.x(); }),
                 gather(6, [&](auto l) { return g[l].normal.y(); }),
                 gather(7, [&](auto l) { return g[l].normal.z(); })};
    gl.overlap = gather(8, [&](auto l) { return g[l].overlap; });
    gl.radius = gather(9, [&](auto l) { return g[l].radius; });
    gl.mass = gather(10, [&](auto l) { return g[l].mass; });
    gl.lever_i = gather(11, [&](auto l) { return g[l].lever_i; });
    gl.lever_j = gather(12, [&](auto l) { return g[l].lever_j; });
    const lane3 vl{gather(13, [&](auto l) { return v_rel[l].x(); }),
                   gather(14, [&](auto l) { return v_rel[l].y(); }),
                   gather(15, [&](auto l) { return v_rel[l].z(); })};
    lane hl[3];
    for (int q = 0; q < 3; ++q) {
      for (std::size_t l = 0; l < lane_width; ++l) buf[0][l] = h[l][q];
      hl[q] = load_lanes(buf[0]);
    }
    const result_lanes rl = law.evaluate_lanes(cl, gl, vl, dt, hl);
    for (std::size_t l = 0; l < lane_width; ++l) {
      real hs[3] = {h[l][0], h[l][1], h[l][2]};
      const contact_result r = law.evaluate(c[l], g[l], v_rel[l], dt, hs);
      const real f = r.force.norm(), t = r.torque_i.norm() + r.torque_j.norm() + 1e-300;
      cmp.check(r.force, vec3(rl.force.x[l], rl.force.y[l], rl.force.z[l]), f);
      cmp.check(r.torque_i, vec3(rl.torque_i.x[l], rl.torque_i.y[l], rl.torque_i.z[l]), t);
      cmp.check(r.torque_j, vec3(rl.torque_j.x[l], rl.torque_j.y[l], rl.torque_j.z[l]), t);
      cmp.check(r.rolling_i, rl.rolling_i[l], r.rolling_i);
      cmp.check(r.rolling_j, rl.rolling_j[l], r.rolling_j);
      const real hn = vec3(hs[0], hs[1], hs[2]).norm();
      for (int q = 0; q < 3; ++q) cmp.check(hs[q], hl[q][l], hn);
      // The scalar law slid this contact when the spring came back shorter than it went in.
      slid += vec3(hs[0], hs[1], hs[2]).norm() < vec3(h[l][0], h[l][1], h[l][2]).norm() * 0.99;
    }
  }
  INFO(cmp.differing << " of " << cmp.compared << " values differ; " << slid << " contacts slid");
  INFO(cmp.not_bitwise << " of " << cmp.compared << " values not bit for bit, worst " << cmp.worst
                       << " of the scale");
  CHECK(cmp.differing == 0);
  CHECK(slid > 100);  // the cap's branch was taken, in vectors with and without sliding lanes
  CHECK(cmp.compared == 512 * lane_width * 14);
}

TEST_CASE("pair kernel: pair_forces_lanes equals pair_forces_scalar", "[contact][lanes]") {
  const hertz_mindlin_rolling law;
  const auto paper = material::paper_table_1();
  const std::size_t n = 1500;
  const real dt = 3e-7;
  // Glass beads and membrane particles mixed (every batch holds several pairs of materials), and
  // one material for all (every batch's constants broadcast): glass, and the membrane's, whose
  // pair constants are not the table's first.
  for (const int material : {-1, int(paper.glass), int(paper.membrane)})
    for (const std::size_t split :
         {n, std::size_t(n / 3)}) {  // one row range, or two as two threads split them
      INFO("material " << material);
      std::mt19937_64 rng_m(7);
      const std::vector<kernel_particle> p = random_particles(n, 0.03, paper, rng_m, material);
      const list_and_history made = random_list(p, 0.3e-3, rng_m);
      const neighbour::verlet_list& list = made.list;
      const std::vector<real>& history = made.history;
      std::vector<real> hs = history, hl = history;
      std::vector<kernel_load> out_s(n), out_l(n);
      kernel_stats st_s, st_l, st_s2, st_l2;
      pair_forces_scalar(p.data(), list, hs.data(), paper.table, law, dt, 0, split, out_s.data(), st_s);
      pair_forces_lanes(p.data(), list, hl.data(), paper.table, law, dt, 0, split, out_l.data(), st_l);
      pair_forces_scalar(p.data(), list, hs.data(), paper.table, law, dt, split, n, out_s.data(), st_s2);
      pair_forces_lanes(p.data(), list, hl.data(), paper.table, law, dt, split, n, out_l.data(), st_l2);
      st_s.merge(st_s2);
      st_l.merge(st_l2);

      INFO("rows split at " << split << "; " << st_s.contacts << " contacts of " << list.neighbours.size()
                            << " entries");
      REQUIRE(st_s.contacts > 3 * lane_width * 64);     // many batches, and rows that span two
      REQUIRE(st_s.contacts < list.neighbours.size());  // and entries that do not touch
      CHECK(st_l.contacts == st_s.contacts);
      CHECK(st_l.worst_overlap_ratio == st_s.worst_overlap_ratio);
      CHECK(st_l.worst_i == st_s.worst_i);
      CHECK(st_l.worst_j == st_s.worst_j);
      real fmax = 0, tmax = 0, rmax = 0, hmax = 0;
      for (std::size_t i = 0; i < n; ++i) {
        fmax = std::max(fmax, out_s[i].force.norm());
        tmax = std::max(tmax, out_s[i].torque.norm());
        rmax = std::max(rmax, out_s[i].rolling);
      }
      for (const real h : hs) hmax = std::max(hmax, std::abs(h));
      comparison cmp;
      std::size_t unused_set = 0;  // the load line's eighth real, which the lanes add +0 to, stays +0
      for (std::size_t i = 0; i < n; ++i) {
        cmp.check(out_s[i].force, out_l[i].force, fmax);
        cmp.check(out_s[i].torque, out_l[i].torque, tmax);
        cmp.check(out_s[i].rolling, out_l[i].rolling, rmax);
        unused_set += std::bit_cast<std::uint64_t>(out_l[i].unused) != 0;
      }
      CHECK(unused_set == 0);
      std::size_t reset = 0;
      for (std::size_t e = 0; e < hs.size(); ++e) {
        cmp.check(hs[e], hl[e], hmax);
        reset += hs[e] == 0 && history[e] != 0;
      }
      INFO(cmp.differing << " of " << cmp.compared << " values differ");
      CHECK(cmp.differing == 0);
      CHECK(reset > 0);  // entries that do not touch had their history cleared, on both sides
    }
}

TEST_CASE("wall kernels: the lane path equals the scalar path", "[contact][lanes]") {
  const hertz_mindlin_rolling law;
  const scalar_only<hertz_mindlin_rolling> scalar_law{};
  const auto paper = material::paper_table_1();
  std::mt19937_64 rng(3);
  const std::size_t n = 2000;
  // Particles in a cylinder of radius 10 mm above a floor at z = 0: a third of them touch the
  // cylinder, a tenth the floor.
  std::vector<kernel_particle> p = random_particles(n, 0.02, paper, rng);
  std::uniform_real_distribution<real> u01(0, 1);
  for (auto& q : p) {
    const real angle = 2 * M_PI * u01(rng);
    const real rho =
        (u01(rng) < 0.35 ? 1.0 - 2e-4 * u01(rng) : u01(rng)) * (0.01 - q.radius) + q.radius * 0.02;
    q.position = vec3(rho * std::cos(angle), rho * std::sin(angle),
                      u01(rng) < 0.1 ? q.radius * (1 - 0.01 * u01(rng)) : 0.002 + 0.05 * u01(rng));
  }
  geometry::plane_wall floor{};
  floor.material = paper.glass;
  floor.velocity = vec3(0.01, 0, 0);  // a moving platen
  geometry::cylinder_wall mould{};
  mould.radius = 0.01;
  mould.material = paper.membrane;
  mould.radial_velocity = -1e-3;
  mould.z_max = 0.04;  // some particles lie above it
  std::vector<real> h0(n * 3);
  std::uniform_real_distribution<real> u(-1e-6, 1e-6);
  for (auto& h : h0) h = u01(rng) < 0.3 ? u(rng) * 10 : u(rng) * 1e-3;
  const real dt = 3e-7;
  const std::size_t split = 1234;  // two row blocks, as two threads
  comparison cmp;
  std::vector<kernel_load> out_s(n), out_l(n);
  std::vector<real> hp_s = h0, hp_l = h0, hc_s = h0, hc_l = h0;
  geometry::wall_load lp_s, lp_l, lc_s, lc_l;
  kernel_stats st_s, st_l;
  for (const auto& [lo, hi] : {std::pair<std::size_t, std::size_t>{0, split}, {split, n}}) {
    plane_forces(p.data(), floor, paper.table, scalar_law, dt, hp_s.data(), slot_range{lo, hi}, out_s.data(),
                 lp_s, st_s);
    plane_forces(p.data(), floor, paper.table, law, dt, hp_l.data(), slot_range{lo, hi}, out_l.data(), lp_l,
                 st_l);
    cylinder_forces(p.data(), mould, paper.table, scalar_law, dt, hc_s.data(), slot_range{lo, hi},
                    out_s.data(), lc_s, st_s);
    cylinder_forces(p.data(), mould, paper.table, law, dt, hc_l.data(), slot_range{lo, hi}, out_l.data(),
                    lc_l, st_l);
  }
  INFO(lp_s.contacts << " floor contacts, " << lc_s.contacts << " cylinder contacts");
  REQUIRE(lp_s.contacts > 2 * 64);
  REQUIRE(lc_s.contacts > 4 * 64);
  REQUIRE(lc_s.contacts < n / 2);
  check_load(cmp, lp_s, lp_l);
  check_load(cmp, lc_s, lc_l);
  CHECK(st_l.contacts == st_s.contacts);
  CHECK(st_l.worst_overlap_ratio == st_s.worst_overlap_ratio);
  CHECK(st_l.worst_i == st_s.worst_i);
  real fmax = 0, tmax = 0, rmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    fmax = std::max(fmax, out_s[i].force.norm());
    tmax = std::max(tmax, out_s[i].torque.norm());
    rmax = std::max(rmax, out_s[i].rolling);
  }
  for (std::size_t i = 0; i < n; ++i) {
    cmp.check(out_s[i].force, out_l[i].force, fmax);
    cmp.check(out_s[i].torque, out_l[i].torque, tmax);
    cmp.check(out_s[i].rolling, out_l[i].rolling, rmax);
  }
  for (std::size_t e = 0; e < h0.size(); ++e) {
    cmp.check(hp_s[e], hp_l[e], 1e-5);
    cmp.check(hc_s[e], hc_l[e], 1e-5);
  }
  INFO(cmp.differing << " of " << cmp.compared << " values differ");
  CHECK(cmp.differing == 0);
}

namespace {
/// Particles whose p[j] only converts to a kernel_particle: the kernels, which bind p[j] to
/// `const auto&` and pass it on as a kernel_particle, must not accept them.
struct converts_to_particle {
  operator kernel_particle() const { return {}; }
};
struct proxy_particles {
  converts_to_particle operator[](std::size_t) const { return {}; }
};
}  // namespace
static_assert(KernelParticles<const kernel_particle*> && KernelParticles<store_particles>);
static_assert(!KernelParticles<proxy_particles>);

TEST_CASE("kernels: the store read in place gives what an array of its particles gives", "[contact][lanes]") {
  // The simulation's kernels read the store's arrays through store_particles; the tests above
  // check the kernels on arrays of kernel_particle. Both must give the same bits in any build.
  const hertz_mindlin_rolling law;
  const auto paper = material::paper_table_1();
  std::mt19937_64 rng(11);
  const std::size_t n = 3000;
  std::vector<kernel_particle> p = random_particles(n, 0.03, paper, rng);
  // In z order, as a re-sort by cell would leave them (the packing window below needs it).
  std::sort(p.begin(), p.end(), [](const kernel_particle& a, const kernel_particle& b) {
    return a.position.z() < b.position.z();
  });
  storage::particle_store s;
  for (const kernel_particle& q : p) {
    storage::particle_init init;
    init.position = q.position;
    init.radius = q.radius;
    init.material = q.material;
    init.velocity = q.velocity;
    init.angular_velocity = q.angular_velocity;
    const index_t i = s.add(init, paper.table);
    REQUIRE(s.inv_mass[i] == Approx(q.inv_mass).epsilon(1e-12));  // same density as the array's
    s.inv_mass[i] = q.inv_mass;
  }
  const store_particles view(s);
  for (std::size_t i = 0; i < n; ++i) {
    const kernel_particle q = view[i];
    REQUIRE(q.position == p[i].position);
    REQUIRE(q.radius == p[i].radius);
    REQUIRE(q.velocity == p[i].velocity);
    REQUIRE(q.inv_mass == p[i].inv_mass);
    REQUIRE(q.angular_velocity == p[i].angular_velocity);
    REQUIRE(q.material == p[i].material);
  }
  const real dt = 3e-7;
  const auto same_bits = [](const std::vector<real>& a, const std::vector<real>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(real)) == 0;
  };
  const auto same_loads = [](const std::vector<kernel_load>& a, const std::vector<kernel_load>& b) {
    for (std::size_t i = 0; i < a.size(); ++i)
      for (int c = 0; c < 3; ++c)
        if (std::memcmp(&a[i].force[c], &b[i].force[c], sizeof(real)) != 0 ||
            std::memcmp(&a[i].torque[c], &b[i].torque[c], sizeof(real)) != 0 ||
            std::memcmp(&a[i].rolling, &b[i].rolling, sizeof(real)) != 0)
          return false;
    return a.size() == b.size();
  };

  const list_and_history made = random_list(p, 0.3e-3, rng);
  const neighbour::verlet_list& list = made.list;
  const std::vector<real>& history = made.history;
  std::vector<real> ha = history, hs = history;
  std::vector<kernel_load> out_a(n), out_s(n);
  kernel_stats st_a, st_s;
  pair_forces(p.data(), list, ha.data(), paper.table, law, dt, 0, n, out_a.data(), st_a);
  pair_forces(view, list, hs.data(), paper.table, law, dt, 0, n, out_s.data(), st_s);
  REQUIRE(st_a.contacts > 3 * lane_width * 64);
  CHECK(st_s.contacts == st_a.contacts);
  CHECK(st_s.worst_overlap_ratio == st_a.worst_overlap_ratio);
  CHECK(st_s.worst_i == st_a.worst_i);
  CHECK(st_s.worst_j == st_a.worst_j);
  CHECK(same_loads(out_a, out_s));
  CHECK(same_bits(ha, hs));

  // The view with a packing window, as the simulation gives it (with AVX-512 the pair kernel
  // packs the particles its entries read into the window's ring and runs the distance test and
  // the gather 8 entries at a time; the array above takes that path too), against the view
  // without one. The particles are in z order, so each chunk's window is a slab of the box and
  // the smallest ring the list allows is smaller than the store: the ring wraps.
  REQUIRE(packed_of(view).xyzr == nullptr);
  REQUIRE(packed_of(p.data()).motion == &p[0].radius);
  constexpr std::size_t chunk = neighbour::verlet_list::window_chunk;
  REQUIRE(list.size() > 4 * chunk);
  const std::size_t smallest = std::bit_ceil(list.window_span());
  INFO("window span " << list.window_span() << " of " << n << " particles");
  REQUIRE(smallest < n);
  for (const std::size_t slots : {smallest, std::bit_ceil(n)}) {
    DYNAMIC_SECTION("a ring of " << slots << " slots") {
      // Two blocks of rows with a ring each, as two threads run them.
      storage::aligned_vector<real> ring_a(12 * slots), ring_b(12 * slots);
      store_particles packed_a = view, packed_b = view;
      packed_a.window = {ring_a.data(), ring_a.data() + 4 * slots, slots};
      packed_b.window = {ring_b.data(), ring_b.data() + 4 * slots, slots};
      REQUIRE(packed_of(packed_a).xyzr == ring_a.data());
      REQUIRE(packed_of(packed_a).mask == slots - 1);
      std::vector<real> hp = history;
      std::vector<kernel_load> out_p(n);
      kernel_stats st_p, st_p2;
      pair_forces(packed_a, list, hp.data(), paper.table, law, dt, 0, n / 3, out_p.data(), st_p);
      pair_forces(packed_b, list, hp.data(), paper.table, law, dt, n / 3, n, out_p.data(), st_p2);
      st_p.merge(st_p2);
      CHECK(st_p.contacts == st_s.contacts);
      CHECK(st_p.worst_overlap_ratio == st_s.worst_overlap_ratio);
      CHECK(same_loads(out_s, out_p));
      CHECK(same_bits(hs, hp));
      if (contact::packed_kernels) {
        // What the ring holds at the end: the last particles the list reads, each in its slot.
        const std::size_t last = list.window_hi.back();
        for (std::size_t q = last - std::min(last, slots / 2); q < last; ++q) {
          const real* x = ring_b.data() + 4 * (q & (slots - 1));
          const real* m = ring_b.data() + 4 * slots + 8 * (q & (slots - 1));
          REQUIRE(vec3(x[0], x[1], x[2]) == p[q].position);
          REQUIRE(x[3] == p[q].radius);
          REQUIRE(m[0] == p[q].radius);
          REQUIRE(vec3(m[1], m[2], m[3]) == p[q].velocity);
          REQUIRE(m[4] == p[q].inv_mass);
          REQUIRE(vec3(m[5], m[6], m[7]) == p[q].angular_velocity);
        }
      }
    }
  }
  if (contact::packed_kernels) {
    // A ring smaller than a chunk's window would hand the kernel overwritten particles.
    const std::size_t slots = std::bit_floor(list.window_span() - 1);
    storage::aligned_vector<real> ring(12 * slots);
    store_particles small = view;
    small.window = {ring.data(), ring.data() + 4 * slots, slots};
    std::vector<real> hp = history;
    std::vector<kernel_load> out_p(n);
    kernel_stats st_p;
    CHECK_THROWS_AS(pair_forces(small, list, hp.data(), paper.table, law, dt, 0, n, out_p.data(), st_p),
                    test::assertion_failure);
  }

  // A wall's list (a vector of slots: the path that prefetches) and the scalar kernel.
  geometry::plane_wall wall{};
  wall.point = vec3(0, 0, 0.015);
  wall.normal = vec3(0, 0, 1);
  wall.material = paper.glass;
  std::vector<index_t> near;
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(p[i].position.z() - 0.015) < 2e-3) near.push_back(static_cast<index_t>(i));
  std::vector<real> h_a(n * 3, 0), h_s(n * 3, 0);
  geometry::wall_load w_a, w_s;
  // A wall kernel's results through the array (_a) and through the view (_s).
  const auto check_same_wall_results = [&]() {
    REQUIRE(w_a.contacts > 64);
    CHECK(w_s.contacts == w_a.contacts);
    CHECK(w_s.force == w_a.force);
    CHECK(w_s.normal_force == w_a.normal_force);
    CHECK(st_s.contacts == st_a.contacts);
    CHECK(st_s.worst_overlap_ratio == st_a.worst_overlap_ratio);
    CHECK(st_s.worst_i == st_a.worst_i);
    CHECK(same_loads(out_a, out_s));
    CHECK(same_bits(h_a, h_s));
  };
  plane_forces(p.data(), wall, paper.table, law, dt, h_a.data(), near, out_a.data(), w_a, st_a);
  plane_forces(view, wall, paper.table, law, dt, h_s.data(), near, out_s.data(), w_s, st_s);
  check_same_wall_results();
  // A cylinder of radius 10 mm about the box's axis, with a list of the particles near it.
  geometry::cylinder_wall mould{};
  mould.centre_x = mould.centre_y = 0.015;
  mould.radius = 0.01;
  mould.material = paper.glass;
  near.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(std::hypot(p[i].position.x() - 0.015, p[i].position.y() - 0.015) - 0.01) < 2e-3)
      near.push_back(static_cast<index_t>(i));
  std::fill(h_a.begin(), h_a.end(), 0);
  std::fill(h_s.begin(), h_s.end(), 0);
  w_a = {};
  w_s = {};
  cylinder_forces(p.data(), mould, paper.table, law, dt, h_a.data(), near, out_a.data(), w_a, st_a);
  cylinder_forces(view, mould, paper.table, law, dt, h_s.data(), near, out_s.data(), w_s, st_s);
  check_same_wall_results();
  const scalar_only<hertz_mindlin_rolling> scalar_law{};
  ha = history;
  hs = history;
  pair_forces(p.data(), list, ha.data(), paper.table, scalar_law, dt, 0, n, out_a.data(), st_a);
  pair_forces(view, list, hs.data(), paper.table, scalar_law, dt, 0, n, out_s.data(), st_s);
  CHECK(same_loads(out_a, out_s));
  CHECK(same_bits(ha, hs));

  // A load ring with on_final, as the simulation runs the kernels, with the packing window of
  // the main build. The lane form needs window_span() lines, the scalar one two chunks' windows.
  const std::size_t slots = std::bit_ceil(list.window_span());
  storage::aligned_vector<real> packing(12 * slots);
  store_particles packed = view;
  packed.window = {packing.data(), packing.data() + 4 * slots, slots};
  SECTION("load ring, lane form") {
    check_load_ring(view, packed, list, history, paper.table, law, slots, n);
  }
  SECTION("load ring, scalar form") {
    check_load_ring(view, packed, list, history, paper.table, scalar_law, std::bit_ceil(two_chunk_span(list)),
                    n);
  }
  SECTION("a load ring smaller than a chunk's window") {
    std::vector<kernel_load> lines(std::bit_floor(list.window_span() - 1));
    std::vector<real> hr = history;
    kernel_stats st_r;
    CHECK_THROWS_AS(pair_forces(view, list, hr.data(), paper.table, law, dt, 0, n,
                                load_ring{lines.data(), lines.size() - 1}, st_r, [](std::size_t) {}),
                    test::assertion_failure);
  }
}

TEST_CASE("pair kernel: a load ring gets back whole a row whose contacts ended chunks before",
          "[contact][lanes]") {
  // Beads on a line, each listed with the two before it; only neighbours touch, and none in a
  // stretch of 1,600 beads set wider apart. The last touching row before that stretch is still
  // open in the lane kernel (its sums are added when the next row with a contact comes) when the
  // windows of the chunks in the stretch have passed it: it must be added in before it is
  // handed back.
  const hertz_mindlin_rolling law;
  const scalar_only<hertz_mindlin_rolling> scalar_law{};
  const auto paper = material::paper_table_1();
  constexpr std::size_t n = 4000;
  const real r = 1.5e-3;
  std::vector<kernel_particle> p(n);
  real x = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const real k = static_cast<real>(i);
    x += (i >= 1000 && i < 2600) ? 3 * r : 0.999 * 2 * r;
    p[i].position = vec3(x, 0, 0);
    p[i].radius = r;
    p[i].inv_mass = 1 / (2500 * 4.0 / 3.0 * M_PI * r * r * r);
    p[i].velocity = 0.05 * vec3(std::sin(k), std::cos(1.3 * k), std::sin(0.7 * k));
    p[i].angular_velocity = 20 * vec3(std::cos(0.9 * k), std::sin(1.7 * k), std::cos(k));
    p[i].material = paper.glass;
  }
  neighbour::verlet_list list(0.3e-3);
  list.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    list.offsets[i] = static_cast<index_t>(list.neighbours.size());
    for (std::size_t back : {2, 1})
      if (i >= back) list.neighbours.push_back(static_cast<index_t>(i - back));
  }
  list.offsets[n] = static_cast<index_t>(list.neighbours.size());
  list.index_owners();
  contact::pair_history history(3);
  history.follow(list);  // a new list: every pair at zero
  REQUIRE(history.size() == list.neighbours.size() * 3);
  REQUIRE(list.window_span() < n / 4);
  check_load_ring(p.data(), p.data(), list, history.values(), paper.table, law,
                  std::bit_ceil(list.window_span()), n);
  check_load_ring(p.data(), p.data(), list, history.values(), paper.table, scalar_law,
                  std::bit_ceil(two_chunk_span(list)), n);
}
