// SPDX-License-Identifier: MIT
// Kernel drivers: particle-particle contacts over a half Verlet list, and particle-wall contacts.
#pragma once

#include <granulartriax/contact/concepts.hpp>
#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/geometry/walls.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/neighbour/verlet_list.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace granulartriax::contact {

/// What the contact kernels read of one particle, packed into 96 bytes: a neighbour costs one
/// cache line for the distance test (the first 32 bytes never straddle two) and one more when it
/// touches, where the store's one array per field would cost a line (and a pointer register) per
/// field. pack() fills it every step.
struct alignas(32) kernel_particle {
  vec3 position;                    ///< [m]
  real radius;                      ///< [m]
  vec3 velocity;                    ///< [m/s]
  real inv_mass;                    ///< 1/m [1/kg]
  vec3 angular_velocity;            ///< [rad/s]
  material::material_id material;
};
static_assert(sizeof(kernel_particle) == 96);

/// What the contact kernels add to one particle, one cache line: force [N], torque [N m], and the
/// magnitude of the rolling-friction torque [N m] that acts along -omega_hat (eq. 5).
struct alignas(64) kernel_load {
  vec3 force = vec3::Zero();
  vec3 torque = vec3::Zero();
  real rolling = 0;
};
static_assert(sizeof(kernel_load) == 64);

/// Copies particles [begin, end) of the store into `out` (indexed like the store).
inline void pack(const storage::particle_store& s, std::size_t begin, std::size_t end,
                 kernel_particle* out) {
  for (std::size_t i = begin; i < end; ++i) {
    kernel_particle& p = out[i];
    p.position = s.position(i);
    p.radius = s.radius[i];
    p.velocity = s.velocity(i);
    p.inv_mass = s.inv_mass[i];
    p.angular_velocity = s.angular_velocity(i);
    p.material = s.material[i];
  }
}

/// What a kernel saw, for diagnostics and fault detection.
struct kernel_stats {
  std::size_t contacts = 0;        ///< touching pairs (or particle-wall contacts)
  real worst_overlap_ratio = 0;    ///< max over contacts of delta / min(r_i, r_j) [-]
  index_t worst_i = 0, worst_j = 0;

  /// Records a contact of overlap `overlap` [m] between i and j (j = -1 for a wall) whose smaller
  /// radius is `min_radius` [m]. The ratio is divided out only when it is a new worst.
  void record(real overlap, real min_radius, index_t i, index_t j) {
    ++contacts;
    if (overlap > worst_overlap_ratio * min_radius) {
      worst_overlap_ratio = overlap / min_radius;
      worst_i = i;
      worst_j = j;
    }
  }

  void merge(const kernel_stats& o) {
    contacts += o.contacts;
    if (o.worst_overlap_ratio > worst_overlap_ratio) {
      worst_overlap_ratio = o.worst_overlap_ratio;
      worst_i = o.worst_i;
      worst_j = o.worst_j;
    }
  }
};

/// Per-thread work space of pair_forces: the touching pairs of this step, compacted, with
/// what the law reads of them one array per component (contiguous loads for the vector loop).
/// Sized by reserve() (at a rebuild) so that a step never allocates.
struct pair_scratch {
  /// Components of `input`: x_i - x_j (3), r_i, r_j, 1/m_i, 1/m_j, v_i - v_j (3), omega_i (3),
  /// omega_j (3), then the six fields of the pair's material::pair_constants.
  static constexpr std::size_t input_components = 22;
  /// Components of `result`: force, torque_i, torque_j (3 each), rolling_i, rolling_j, overlap,
  /// the smaller radius.
  static constexpr std::size_t result_components = 13;

  std::vector<index_t> entry;   ///< list entry k of each touching pair
  std::vector<index_t> row;     ///< its i
  std::vector<index_t> column;  ///< its j
  std::vector<real> history;    ///< its history, compact (history_size reals per pair)
  std::vector<real> input;      ///< component q of pair c at input[q * stride() + c]
  std::vector<real> result;     ///< component q of pair c at result[q * stride() + c]

  [[nodiscard]] std::size_t capacity() const noexcept { return entry.size(); }
  /// Distance between two components' arrays: the capacity rounded up to 4 KiB plus one cache
  /// line, so that the arrays start in different cache sets (a multiple of 4 KiB would put the
  /// 22 streams of the collecting loop into one set and evict each other).
  [[nodiscard]] std::size_t stride() const noexcept { return (capacity() + 511) / 512 * 512 + 8; }

  /// Room for `n` touching pairs of `hs` reals of history; allocates only when n grows.
  void reserve(std::size_t n, std::size_t hs) {
    if (entry.size() >= n && history.size() >= n * hs) return;
    entry.resize(n);
    row.resize(n);
    column.resize(n);
    history.resize(n * hs);
    input.resize(stride() * input_components);
    result.resize(stride() * result_components);
  }
};

/// Contacts of rows [row_begin, row_end) of the half list, in three passes. (1) The distance
/// test over the list: the touching pairs are collected into `scratch` with their history and
/// what the law reads of them; the history of entries that do not touch is reset (a contact
/// that opens and closes again starts with a fresh spring). (2) The contact law over the
/// touching pairs only: a loop without a distance branch over contiguous arrays, which the
/// compiler vectorises (the law is inlined and branch-free; needs -fno-math-errno and Eigen's
/// EIGEN_UNALIGNED_VECTORIZE=0, see bench/README.md, else it runs scalar, with the same
/// results). (3) The history goes back to the list and the loads are added in list order:
/// particle i's sums over its row first, then once to `out[i]`; each j receives its share per
/// contact (the order of the one-pass kernel, so the sums are the same).
/// `scratch` must have room for every entry of the rows (pair_scratch::reserve).
template <ContactLaw Law>
void pair_forces(const kernel_particle* p, neighbour::verlet_list& list,
                 const material::material_table& materials, const Law& law, real dt,
                 std::size_t row_begin, std::size_t row_end, kernel_load* out,
                 kernel_stats& stats, pair_scratch& scratch) {
  constexpr std::size_t hs = Law::history_size;
  const material::pair_constants* table = materials.constants_data();
  const std::size_t nmat = materials.size();
  const index_t* nb = list.neighbours.data();
  const index_t* off = list.offsets.data();
  real* hist = list.history.data();
  const std::size_t cap = scratch.stride();
  real* in[pair_scratch::input_components];
  for (std::size_t q = 0; q < pair_scratch::input_components; ++q) in[q] = scratch.input.data() + q * cap;
  real* res[pair_scratch::result_components];
  for (std::size_t q = 0; q < pair_scratch::result_components; ++q) res[q] = scratch.result.data() + q * cap;

  // (1) Distance test and compaction.
  index_t* entry = scratch.entry.data();
  index_t* row = scratch.row.data();
  index_t* column = scratch.column.data();
  real* h = scratch.history.data();
  std::size_t n = 0;
  for (std::size_t i = row_begin; i < row_end; ++i) {
    const kernel_particle& a = p[i];
    const material::pair_constants* row_constants = table + a.material * nmat;
    for (index_t k = off[i]; k < off[i + 1]; ++k) {
      const index_t j = nb[k];
      const kernel_particle& b = p[j];
      const vec3 dx = a.position - b.position;
      const real d2 = dx.squaredNorm();
      const real sum = a.radius + b.radius;
      if (d2 >= sum * sum) {
        for (std::size_t c = 0; c < hs; ++c) hist[k * hs + c] = 0;
        continue;
      }
      entry[n] = k;
      row[n] = static_cast<index_t>(i);
      column[n] = j;
      for (std::size_t c = 0; c < hs; ++c) h[n * hs + c] = hist[k * hs + c];
      const vec3 dv = a.velocity - b.velocity;
      const material::pair_constants& pc = row_constants[b.material];
      // One store per component (a loop over the components is vectorised into a scatter).
      in[0][n] = dx.x();
      in[1][n] = dx.y();
      in[2][n] = dx.z();
      in[3][n] = a.radius;
      in[4][n] = b.radius;
      in[5][n] = a.inv_mass;
      in[6][n] = b.inv_mass;
      in[7][n] = dv.x();
      in[8][n] = dv.y();
      in[9][n] = dv.z();
      in[10][n] = a.angular_velocity.x();
      in[11][n] = a.angular_velocity.y();
      in[12][n] = a.angular_velocity.z();
      in[13][n] = b.angular_velocity.x();
      in[14][n] = b.angular_velocity.y();
      in[15][n] = b.angular_velocity.z();
      in[16][n] = pc.effective_youngs;
      in[17][n] = pc.effective_shear;
      in[18][n] = pc.beta;
      in[19][n] = pc.static_friction;
      in[20][n] = pc.rolling_friction;
      in[21][n] = pc.restitution;
      ++n;
    }
  }

  // (2) The law over the touching pairs.
#pragma GCC ivdep
  for (std::size_t c = 0; c < n; ++c) {
    const vec3 dx(in[0][c], in[1][c], in[2][c]);
    const real ra = in[3][c], rb = in[4][c];
    const real sum = ra + rb;
    const real d = std::sqrt(dx.squaredNorm());
    // One division for three reciprocals: 1/d, 1/(r_i + r_j) and 1/(1/m_i + 1/m_j).
    const real inv_mass_sum = in[5][c] + in[6][c];
    const real inv = 1 / (d * sum * inv_mass_sum);
    contact_geometry g;
    g.normal = dx * (sum * inv_mass_sum * inv);
    g.overlap = sum - d;
    g.radius = ra * rb * (d * inv_mass_sum * inv);  // R* = r_i r_j / (r_i + r_j)
    g.mass = d * sum * inv;                         // m* = 1 / (1/m_i + 1/m_j)
    g.lever_i = ra - 0.5 * g.overlap;
    g.lever_j = rb - 0.5 * g.overlap;
    const vec3 dv(in[7][c], in[8][c], in[9][c]);
    const vec3 wa(in[10][c], in[11][c], in[12][c]);
    const vec3 wb(in[13][c], in[14][c], in[15][c]);
    const vec3 v_rel = dv - (g.lever_i * wa + g.lever_j * wb).cross(g.normal);
    material::pair_constants pc;
    pc.effective_youngs = in[16][c];
    pc.effective_shear = in[17][c];
    pc.beta = in[18][c];
    pc.static_friction = in[19][c];
    pc.rolling_friction = in[20][c];
    pc.restitution = in[21][c];
    const contact_result r = law.evaluate(pc, g, v_rel, dt, h + c * hs);
    res[0][c] = r.force.x();
    res[1][c] = r.force.y();
    res[2][c] = r.force.z();
    res[3][c] = r.torque_i.x();
    res[4][c] = r.torque_i.y();
    res[5][c] = r.torque_i.z();
    res[6][c] = r.torque_j.x();
    res[7][c] = r.torque_j.y();
    res[8][c] = r.torque_j.z();
    res[9][c] = r.rolling_i;
    res[10][c] = r.rolling_j;
    res[11][c] = g.overlap;
    res[12][c] = ra < rb ? ra : rb;
  }

  // (3) History back, loads in list order.
  kernel_stats st = stats;  // a local copy stays in registers
  std::size_t c = 0;
  while (c < n) {
    const index_t i = row[c];
    vec3 force_i = vec3::Zero(), torque_i = vec3::Zero();
    real rolling_i = 0;
    for (; c < n && row[c] == i; ++c) {
      const index_t j = column[c];
      for (std::size_t q = 0; q < hs; ++q) hist[entry[c] * hs + q] = h[c * hs + q];
      const vec3 force(res[0][c], res[1][c], res[2][c]);
      force_i += force;
      torque_i += vec3(res[3][c], res[4][c], res[5][c]);
      rolling_i += res[9][c];
      kernel_load& lj = out[j];
      lj.force -= force;
      lj.torque += vec3(res[6][c], res[7][c], res[8][c]);
      lj.rolling += res[10][c];
      st.record(res[11][c], res[12][c], i, j);
    }
    kernel_load& li = out[i];
    li.force += force_i;
    li.torque += torque_i;
    li.rolling += rolling_i;
  }
  stats = st;
}

/// Evaluates the contact of particle i with a wall given the wall's normal at the contact (from
/// the wall to the particle), the overlap and the wall's velocity at the contact point; adds the
/// particle's force to `out` and the reaction to `load` (torque about `reference`, and the
/// magnitude of the normal force to load.normal_force, the radial load of a cylinder).
template <ContactLaw Law>
void wall_contact(const kernel_particle& p, std::size_t i, const vec3& normal, real overlap,
                  const vec3& wall_velocity, const vec3& reference,
                  const material::pair_constants& c, const Law& law, real dt, real* history,
                  kernel_load& out, geometry::wall_load& load, kernel_stats& stats) {
  contact_geometry g;
  g.normal = normal;
  g.overlap = overlap;
  g.radius = p.radius;
  g.mass = 1 / p.inv_mass;
  g.lever_i = p.radius - 0.5 * overlap;
  g.lever_j = 0;
  const vec3 v_rel = p.velocity - g.lever_i * p.angular_velocity.cross(normal) - wall_velocity;
  const contact_result r = law.evaluate(c, g, v_rel, dt, history);
  out.force += r.force;
  out.torque += r.torque_i;
  out.rolling += r.rolling_i;
  const vec3 point = p.position - g.lever_i * normal;
  load.force -= r.force;
  load.torque -= (point - reference).cross(r.force);
  load.normal_force += std::abs(r.force.dot(normal));
  ++load.contacts;
  stats.record(overlap, p.radius, static_cast<index_t>(i), static_cast<index_t>(-1));
}

/// Contacts of particles [begin, end) with a plane; `history` holds Law::history_size reals per
/// particle for this wall.
template <ContactLaw Law>
void plane_forces(const kernel_particle* p, const geometry::plane_wall& w,
                  const material::material_table& materials, const Law& law, real dt,
                  real* history, std::size_t begin, std::size_t end, kernel_load* out,
                  geometry::wall_load& load, kernel_stats& stats) {
  constexpr std::size_t hs = Law::history_size;
  for (std::size_t i = begin; i < end; ++i) {
    const real overlap = p[i].radius - w.distance(p[i].position);
    if (overlap <= 0) {
      for (std::size_t c = 0; c < hs; ++c) history[i * hs + c] = 0;
      continue;
    }
    wall_contact(p[i], i, w.normal, overlap, w.velocity, w.point,
                 materials.constants(p[i].material, w.material), law, dt, history + i * hs,
                 out[i], load, stats);
  }
}

/// Contacts of particles [begin, end) with a vertical cylinder, on the side the wall says.
template <ContactLaw Law>
void cylinder_forces(const kernel_particle* p, const geometry::cylinder_wall& w,
                     const material::material_table& materials, const Law& law, real dt,
                     real* history, std::size_t begin, std::size_t end, kernel_load* out,
                     geometry::wall_load& load, kernel_stats& stats) {
  constexpr std::size_t hs = Law::history_size;
  const vec3 axis_point(w.centre_x, w.centre_y, 0);
  // +1 inside (overlap rho + r - R, normal towards the axis), -1 outside (R + r - rho, away).
  const real side = w.side == geometry::cylinder_side::inside ? 1 : -1;
  for (std::size_t i = begin; i < end; ++i) {
    const real rx = p[i].position.x() - w.centre_x, ry = p[i].position.y() - w.centre_y;
    const real rho = std::sqrt(rx * rx + ry * ry);
    const real overlap = side * (rho - w.radius) + p[i].radius;
    const real z = p[i].position.z();
    if (overlap <= 0 || z < w.z_min || z > w.z_max || rho == 0) {
      for (std::size_t c = 0; c < hs; ++c) history[i * hs + c] = 0;
      continue;
    }
    const vec3 normal(-side * rx / rho, -side * ry / rho, 0);
    // The wall's surface moves along e_r = (rx, ry) / rho at d(radius)/dt.
    wall_contact(p[i], i, normal, overlap, vec3(w.radial_velocity * rx / rho, w.radial_velocity * ry / rho, 0), axis_point,
                 materials.constants(p[i].material, w.material), law, dt, history + i * hs,
                 out[i], load, stats);
  }
}

} // namespace granulartriax::contact
