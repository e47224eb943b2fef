// SPDX-License-Identifier: MIT
// A batch of touching pairs in structure-of-arrays form, for the lane form of a contact law:
// the pair kernel gathers contacts into it and the law runs on lane_width of them at a time.
#pragma once

#include <granulartriax/contact/concepts.hpp>
#include <granulartriax/contact/contact_lanes.hpp>
#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/contact/pair_geometry.hpp>
#include <granulartriax/core/lanes.hpp>
#include <granulartriax/material/material_table.hpp>

#include <algorithm>
#include <cstddef>

namespace granulartriax::contact {

namespace detail {

/// What the pair and wall batches share: rows `first` .. `first` + 4 of `in` hold a contact's pair
/// constants and the HistorySize rows after them its history.
template <std::size_t HistorySize, std::size_t Rows, std::size_t Capacity>
struct batch_rows {
  /// Writes contact m's constants and history.
  static void put(real (&in)[Rows][Capacity], std::size_t first, std::size_t m,
                  const material::pair_constants& c, const real* history) {
    in[first][m] = c.effective_youngs;
    in[first + 1][m] = c.effective_shear;
    in[first + 2][m] = c.beta;
    in[first + 3][m] = c.static_friction;
    in[first + 4][m] = c.rolling_friction;
    for (std::size_t h = 0; h < HistorySize; ++h) in[first + 5 + h][m] = history[h];
  }

  /// Repeats the last of `size` > 0 contacts up to a whole number of vectors; returns that number
  /// of lanes.
  static std::size_t pad(real (&in)[Rows][Capacity], std::size_t size) {
    const std::size_t padded = (size + lane_width - 1) / lane_width * lane_width;
    for (std::size_t m = size; m < padded; ++m)
      for (std::size_t f = 0; f < Rows; ++f) in[f][m] = in[f][size - 1];
    return padded;
  }

  /// Runs `law` on the vector of contacts m .. m + lane_width with geometry `g` and relative
  /// velocity `v_rel`, and stores their updated history back.
  template <LaneContactLaw Law>
  [[gnu::always_inline]] static result_lanes run_law(const Law& law, real (&in)[Rows][Capacity],
                                                     std::size_t first, std::size_t m,
                                                     const geometry_lanes& g, const lane3& v_rel, real dt) {
    const auto ld = [&](std::size_t f) { return load_lanes(&in[f][m]); };
    const constants_lanes c{ld(first), ld(first + 1), ld(first + 2), ld(first + 3), ld(first + 4)};
    return run_law(law, in, c, first + 5, m, g, v_rel, dt);
  }

  /// run_law() with the constants `c` given, and the history in rows `history` onwards.
  template <LaneContactLaw Law>
  [[gnu::always_inline]] static result_lanes
  run_law(const Law& law, real (&in)[Rows][Capacity], const constants_lanes& c, std::size_t history,
          std::size_t m, const geometry_lanes& g, const lane3& v_rel, real dt) {
    lane h[HistorySize == 0 ? 1 : HistorySize];
    for (std::size_t q = 0; q < HistorySize; ++q) h[q] = load_lanes(&in[history + q][m]);
    const result_lanes r = law.evaluate_lanes(c, g, v_rel, dt, h);
    for (std::size_t q = 0; q < HistorySize; ++q) store_lanes(h[q], &in[history + q][m]);
    return r;
  }
};

}  // namespace detail

/// Up to `Capacity` touching pairs i-j: what the law needs of each (gathered by put_distance()
/// and put_particles()) and what it gives (evaluate()). Lives on the kernel's stack: 19 kB at
/// the default capacity, which stays in the L1 cache with the particles it is gathered from.
/// \tparam HistorySize reals of history per contact (the law's history_size)
/// \tparam Capacity contacts per batch, a multiple of lane_width
template <std::size_t HistorySize, std::size_t Capacity = 64>
struct alignas(64) contact_batch {
  static constexpr std::size_t capacity = Capacity;
  static_assert(Capacity % lane_width == 0 && Capacity * sizeof(real) % alignof(lane) == 0,
                "contact_batch: the capacity must fill whole, aligned vectors");

  /// Rows of `in`: d2 = |x_i - x_j|^2 [m^2], sum = r_i + r_j [m], dx = x_i - x_j [m], radii [m],
  /// 1/m_i + 1/m_j [1/kg], dv = v_i - v_j [m/s], spins [rad/s], the pair's constants, the history.
  enum input : std::size_t {
    d2,
    sum,
    dx,
    dy,
    dz,
    radius_i,
    radius_j,
    inv_mass_sum,
    dvx,
    dvy,
    dvz,
    wix,
    wiy,
    wiz,
    wjx,
    wjy,
    wjz,
    youngs,
    shear,
    beta,
    mu_s,
    mu_r,
    history,
    inputs = history + HistorySize
  };
  /// Rows of `out`: force on i [N], torques [N m], rolling-torque magnitudes [N m], overlap [m].
  enum output : std::size_t {
    fx,
    fy,
    fz,
    tix,
    tiy,
    tiz,
    tjx,
    tjy,
    tjz,
    rolling_i,
    rolling_j,
    overlap,
    outputs
  };

  real in[inputs][Capacity];
  using rows = detail::batch_rows<HistorySize, inputs, Capacity>;
  static_assert(mu_r == youngs + 4 && history == youngs + 5, "batch_rows: constants, then history");
  real out[outputs][Capacity];
  index_t row[Capacity];    ///< particle i
  index_t other[Capacity];  ///< particle j
  index_t entry[Capacity];  ///< the pair's entry in the neighbour list (its history)
  index_t pair[Capacity];   ///< the pair's materials, as their index in the table of pair constants
  std::size_t size = 0;

  [[nodiscard]] bool full() const { return size == Capacity; }

  /// Slot m (counted once the caller raises `size` past it) holds the touching pair i-j, entry k
  /// of the list: the caller writes row[m], other[m] and entry[m], and these two write the
  /// values the scalar kernel computes from them. put_distance() takes the distance test's
  /// dx = x_i - x_j [m], d2 = |dx|^2 [m^2] and sum = r_i + r_j [m].
  void put_distance(std::size_t m, const vec3& dx_ij, real d2_ij, real sum_ij) {
    in[d2][m] = d2_ij;
    in[sum][m] = sum_ij;
    in[dx][m] = dx_ij.x();
    in[dy][m] = dx_ij.y();
    in[dz][m] = dx_ij.z();
  }

  /// The other rows of slot m: of particles a = p[i] and b = p[j], the index of their pair's
  /// constants in the table evaluate() is given, and `history_k`, the entry's HistorySize reals.
  template <class Particle>
  void put_particles(std::size_t m, const Particle& a, const Particle& b, index_t pair_index,
                     const real* history_k) {
    in[radius_i][m] = a.radius;
    in[radius_j][m] = b.radius;
    in[inv_mass_sum][m] = a.inv_mass + b.inv_mass;
    in[dvx][m] = a.velocity.x() - b.velocity.x();
    in[dvy][m] = a.velocity.y() - b.velocity.y();
    in[dvz][m] = a.velocity.z() - b.velocity.z();
    in[wix][m] = a.angular_velocity.x();
    in[wiy][m] = a.angular_velocity.y();
    in[wiz][m] = a.angular_velocity.z();
    in[wjx][m] = b.angular_velocity.x();
    in[wjy][m] = b.angular_velocity.y();
    in[wjz][m] = b.angular_velocity.z();
    pair[m] = pair_index;
    for (std::size_t h = 0; h < HistorySize; ++h) in[history + h][m] = history_k[h];
  }

  /// Runs `law` on the batch: fills `out` and updates the history rows. The geometry is
  /// pair_geometry()'s lane form, the scalar pair kernel's operation for operation. Lanes past
  /// `size` in the last vector repeat the last contact and are ignored.
  /// Returns whether some contact has overlap > worst_ratio min(r_i, r_j), the comparison of
  /// kernel_stats::record() against the worst at the batch's start. If none has, recording them
  /// one by one would change nothing but the count: no comparison would pass, so that worst would
  /// stay the one compared against.
  /// `table` is the table of pair constants that put_particles()'s indices point into. When all
  /// the batch's contacts have one pair of materials (a bead packing), its constants are
  /// broadcast to every lane; otherwise each contact's are copied into their rows first.
  template <LaneContactLaw Law>
  bool evaluate(const Law& law, const material::pair_constants* table, real dt, real worst_ratio = 0) {
    if (size == 0) return false;
    bool uniform = true;
    for (std::size_t m = 1; m < size; ++m) uniform &= pair[m] == pair[0];
    if (!uniform)
      for (std::size_t m = 0; m < size; ++m) {
        const material::pair_constants& c = table[pair[m]];
        in[youngs][m] = c.effective_youngs;
        in[shear][m] = c.effective_shear;
        in[beta][m] = c.beta;
        in[mu_s][m] = c.static_friction;
        in[mu_r][m] = c.rolling_friction;
      }
    const std::size_t padded = rows::pad(in, size);
    const material::pair_constants& c0 = table[pair[0]];
    const constants_lanes one_pair{lane(c0.effective_youngs), lane(c0.effective_shear), lane(c0.beta),
                                   lane(c0.static_friction), lane(c0.rolling_friction)};
    const lane worst(worst_ratio);
    lane_mask worse(false);
    for (std::size_t m = 0; m < padded; m += lane_width) {
      const auto ld = [&](std::size_t f) { return load_lanes(&in[f][m]); };
      const lane ri = ld(radius_i), rj = ld(radius_j);
      const lane3 wi{ld(wix), ld(wiy), ld(wiz)}, wj{ld(wjx), ld(wjy), ld(wjz)};
      lane3 v_rel;
      const geometry_lanes g =
          pair_geometry(lane3{ld(dx), ld(dy), ld(dz)}, ld(d2), ld(sum), ri, rj, ld(inv_mass_sum),
                        lane3{ld(dvx), ld(dvy), ld(dvz)}, wi, wj, v_rel);
      const result_lanes r = uniform ? rows::run_law(law, in, one_pair, history, m, g, v_rel, dt)
                                     : rows::run_law(law, in, youngs, m, g, v_rel, dt);
      const auto st = [&](const lane& v, std::size_t f) { store_lanes(v, &out[f][m]); };
      st(r.force.x, fx), st(r.force.y, fy), st(r.force.z, fz);
      st(r.torque_i.x, tix), st(r.torque_i.y, tiy), st(r.torque_i.z, tiz);
      st(r.torque_j.x, tjx), st(r.torque_j.y, tjy), st(r.torque_j.z, tjz);
      st(r.rolling_i, rolling_i), st(r.rolling_j, rolling_j), st(g.overlap, overlap);
      worse = worse || g.overlap > worst * std::experimental::min(ri, rj);
    }
    return std::experimental::any_of(worse);
  }
};

/// Up to `Capacity` contacts of particles with one wall: their geometry and relative velocity,
/// computed by the wall kernel as for the scalar law (add()), and the law's results (evaluate()).
template <std::size_t HistorySize, std::size_t Capacity = 64>
struct alignas(64) wall_batch {
  static constexpr std::size_t capacity = Capacity;
  static_assert(Capacity % lane_width == 0 && Capacity * sizeof(real) % alignof(lane) == 0,
                "wall_batch: the capacity must fill whole, aligned vectors");

  /// Rows of `in`: contact_geometry (lever_j = 0), v_rel [m/s], the constants, the history.
  enum input : std::size_t {
    nx,
    ny,
    nz,
    overlap,
    radius,
    mass,
    lever_i,
    vx,
    vy,
    vz,
    youngs,
    shear,
    beta,
    mu_s,
    mu_r,
    history,
    inputs = history + HistorySize
  };
  /// Rows of `out`: force on the particle [N], torque [N m], rolling-torque magnitude [N m].
  enum output : std::size_t { fx, fy, fz, tx, ty, tz, rolling, outputs };

  real in[inputs][Capacity];
  using rows = detail::batch_rows<HistorySize, inputs, Capacity>;
  static_assert(mu_r == youngs + 4 && history == youngs + 5, "batch_rows: constants, then history");
  real out[outputs][Capacity];
  index_t particle[Capacity];
  std::size_t size = 0;

  [[nodiscard]] bool full() const { return size == Capacity; }

  /// Appends the contact of particle i; `history` points to its HistorySize reals for this wall.
  void add(const contact_geometry& g, const vec3& v_rel, const material::pair_constants& c,
           const real* history_i, index_t i) {
    const std::size_t m = size++;
    in[nx][m] = g.normal.x();
    in[ny][m] = g.normal.y();
    in[nz][m] = g.normal.z();
    in[overlap][m] = g.overlap;
    in[radius][m] = g.radius;
    in[mass][m] = g.mass;
    in[lever_i][m] = g.lever_i;
    in[vx][m] = v_rel.x();
    in[vy][m] = v_rel.y();
    in[vz][m] = v_rel.z();
    rows::put(in, youngs, m, c, history_i);
    particle[m] = i;
  }

  /// Runs `law` on the batch: fills `out` and updates the history rows (lanes past `size`
  /// repeat the last contact and are ignored).
  template <LaneContactLaw Law>
  void evaluate(const Law& law, real dt) {
    if (size == 0) return;
    const std::size_t padded = rows::pad(in, size);
    for (std::size_t m = 0; m < padded; m += lane_width) {
      const auto ld = [&](std::size_t f) { return load_lanes(&in[f][m]); };
      geometry_lanes g;
      g.normal = {ld(nx), ld(ny), ld(nz)};
      g.overlap = ld(overlap);
      g.radius = ld(radius);
      g.mass = ld(mass);
      g.lever_i = ld(lever_i);
      g.lever_j = 0;
      const result_lanes r = rows::run_law(law, in, youngs, m, g, lane3{ld(vx), ld(vy), ld(vz)}, dt);
      const auto st = [&](const lane& v, std::size_t f) { store_lanes(v, &out[f][m]); };
      st(r.force.x, fx), st(r.force.y, fy), st(r.force.z, fz);
      st(r.torque_i.x, tx), st(r.torque_i.y, ty), st(r.torque_i.z, tz), st(r.rolling_i, rolling);
    }
  }
};

}  // namespace granulartriax::contact
