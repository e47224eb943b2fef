// SPDX-License-Identifier: MIT
// Kernel drivers: particle-particle contacts over a half Verlet list, and particle-wall contacts.
#pragma once

#include <granulartriax/contact/concepts.hpp>
#include <granulartriax/contact/contact_batch.hpp>
#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/core/assert.hpp>
#include <granulartriax/geometry/walls.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/neighbour/verlet_list.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <bit>
#include <concepts>
#include <type_traits>
#include <cstdint>
#include <cmath>
#include <cstddef>
#include <experimental/simd>
#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__BMI2__)
#include <immintrin.h>
#define GRANULARTRIAX_AVX512_DISTANCE_TEST 1
#endif

namespace granulartriax::contact {
/// Whether this build has the vector distance test and gather (AVX-512 with VL, and BMI2), which
/// read the particles packed by pack_particles(); without them a simulation does not pack.
#ifdef GRANULARTRIAX_AVX512_DISTANCE_TEST
inline constexpr bool packed_kernels = true;
#else
inline constexpr bool packed_kernels = false;
#endif
} // namespace granulartriax::contact

namespace granulartriax::contact {

/// One particle as the contact kernels see it: what `p[j]` gives them, whether `p` is an array of
/// these (the unit tests) or store_particles (the simulation).
struct alignas(32) kernel_particle {
  vec3 position;                    ///< [m]
  real radius;                      ///< [m]
  vec3 velocity;                    ///< [m/s]
  real inv_mass;                    ///< 1/m [1/kg]
  vec3 angular_velocity;            ///< [rad/s]
  material::material_id material;
};
static_assert(sizeof(kernel_particle) == 96 && offsetof(kernel_particle, radius) == 3 * sizeof(real) &&
              offsetof(kernel_particle, velocity) == 4 * sizeof(real) &&
              offsetof(kernel_particle, inv_mass) == 7 * sizeof(real) &&
              offsetof(kernel_particle, angular_velocity) == 8 * sizeof(real));

/// A ring of `slots` particles (a power of 2) into which the pair kernel packs, as it walks the
/// list, the particles its next entries read: x, y, z, r as 4 reals per slot in `xyzr` (32-byte
/// aligned) and r, vx, vy, vz, 1/m, wx, wy, wz as 8 in `motion` (64-byte aligned); particle q
/// sits in slot q mod slots. With slots >= verlet_list::window_span() no particle is overwritten
/// while an entry still reads it. The ring stays in L2 at any N: a copy of the whole store made
/// each step was written out to memory and read back from it above some 20,000
/// particles, 96 bytes per particle each way (bench/README.md, "What paid").
struct packing_window {
  real* xyzr = nullptr;
  real* motion = nullptr;
  std::size_t slots = 0;
  /// The particles the kernel's entries read (a thread's rows and their neighbours): the
  /// packing copies no other, which another thread may be updating meanwhile (its second half
  /// kick, when the simulation finishes particles as the pair kernel passes them).
  std::size_t first = 0, last = ~std::size_t(0);
};

/// The store's own arrays as the kernels' particles: `p[j]` gathers particle j's fields, and
/// once inlined the compiler keeps only the loads a kernel uses (the distance test reads x, y, z
/// and the radius). Reading the store in place replaced a 96-byte copy of every particle made
/// each step, which cost more in the writes it took than it saved in cache lines: 1.07-1.11x on
/// one thread at N = 5,000 to 200,000 (bench/README.md, "What paid").
struct store_particles {
  const real *x, *y, *z, *r, *vx, *vy, *vz, *im, *wx, *wy, *wz;
  const material::material_id* mat;
  std::size_t count;  ///< particles in the store
  /// Optional (xyzr nullptr: none): the ring the pair kernel packs into for its vector distance
  /// test and gather, which read a particle with one or two loads instead of twelve.
  packing_window window;

  explicit store_particles(const storage::particle_store& s)
      : x(s.position.x.data()), y(s.position.y.data()), z(s.position.z.data()), r(s.radius.data()),
        vx(s.velocity.x.data()), vy(s.velocity.y.data()), vz(s.velocity.z.data()), im(s.inv_mass.data()),
        wx(s.angular_velocity.x.data()), wy(s.angular_velocity.y.data()), wz(s.angular_velocity.z.data()),
        mat(s.material.data()), count(s.size()) {}

  /// Asks for the lines of particle j's position and radius, which a wall's test reads.
  void prefetch(std::size_t j) const {
    __builtin_prefetch(x + j);
    __builtin_prefetch(y + j);
    __builtin_prefetch(z + j);
    __builtin_prefetch(r + j);
  }

  [[gnu::always_inline]] kernel_particle operator[](std::size_t j) const {
    kernel_particle q;
    q.position = vec3(x[j], y[j], z[j]);
    q.radius = r[j];
    q.velocity = vec3(vx[j], vy[j], vz[j]);
    q.inv_mass = im[j];
    q.angular_velocity = vec3(wx[j], wy[j], wz[j]);
    q.material = mat[j];
    return q;
  }
};

/// Particles [begin, end) of `p` packed into its window, each into slot q mod slots (what the
/// vector kernels read; a ring needs end - begin <= slots).
inline void pack_particles(const store_particles& p, std::size_t begin, std::size_t end) {
  const packing_window& w = p.window;
  const std::size_t mask = w.slots - 1;
  begin = std::max(begin, w.first);
  end = std::min(end, w.last);
  // In runs of consecutive slots, split where the ring wraps.
  for (std::size_t b = begin; b < end;) {
    const std::size_t e = std::min(end, b + (w.slots - (b & mask)));
    // The store's lines 512 particles ahead: the kernel packs a few hundred particles at a
    // time, too few for the hardware's prefetch to run ahead of 11 streams; without this the
    // window lost 2 % against the copy of the whole store at N = 20,000 (bench/README.md,
    // "What paid").
    for (std::size_t i = b & ~std::size_t(7); i < e; i += 8) {
      const std::size_t f = std::min(i + 512, p.count - 1);
      for (const real* a : {p.x, p.y, p.z, p.r, p.vx, p.vy, p.vz, p.im, p.wx, p.wy, p.wz}) __builtin_prefetch(a + f);
    }
    real* xyzr = w.xyzr + 4 * (b & mask);
    for (std::size_t i = b; i < e; ++i, xyzr += 4) {
      xyzr[0] = p.x[i];
      xyzr[1] = p.y[i];
      xyzr[2] = p.z[i];
      xyzr[3] = p.r[i];
    }
    real* q = w.motion + 8 * (b & mask);
    for (std::size_t i = b; i < e; ++i, q += 8) {
      q[0] = p.r[i];
      q[1] = p.vx[i];
      q[2] = p.vy[i];
      q[3] = p.vz[i];
      q[4] = p.im[i];
      q[5] = p.wx[i];
      q[6] = p.wy[i];
      q[7] = p.wz[i];
    }
    b = e;
  }
}

/// Where the vector kernels find particle j: x, y, z, r at `xyzr` + (j & mask) `xyzr_stride`
/// and r, v, 1/m, omega at `motion` + (j & mask) `motion_stride`; nullptr when the particles
/// have no such layout.
struct packed_particles {
  const real* xyzr = nullptr;
  std::size_t xyzr_stride = 0;
  const real* motion = nullptr;
  std::size_t motion_stride = 0;
  std::size_t mask = ~std::size_t(0);
};

/// packed_particles of an array of kernel_particle (whose 96 bytes begin x, y, z, r, v, 1/m,
/// omega), of store_particles with a packing window (its ring), else none.
template <class P>
packed_particles packed_of(const P& p) {
  if constexpr (std::is_pointer_v<P> && std::same_as<std::remove_cv_t<std::remove_pointer_t<P>>, kernel_particle>) {
    constexpr std::size_t stride = sizeof(kernel_particle) / sizeof(real);
    const real* q = reinterpret_cast<const real*>(p);
    return {q, stride, q + 3, stride};
  } else if constexpr (std::same_as<P, store_particles>) {
    if (!p.window.xyzr) return {};
    return {p.window.xyzr, 4, p.window.motion, 8, p.window.slots - 1};
  } else {
    return {};
  }
}

/// What the kernels accept as their particles: `p[j]` is a kernel_particle (by value or by
/// reference; the kernels bind it to `const auto&` and pass it on as a kernel_particle).
template <class P>
concept KernelParticles = requires(const P& p, std::size_t j) {
  requires std::same_as<std::remove_cvref_t<decltype(p[j])>, kernel_particle>;
};

/// What the contact kernels add to one particle, one cache line: force [N], torque [N m], and the
/// magnitude of the rolling-friction torque [N m] that acts along -omega_hat (eq. 5).
struct alignas(64) kernel_load {
  vec3 force = vec3::Zero();
  vec3 torque = vec3::Zero();
  real rolling = 0;
  real unused = 0;  ///< stays +0: the pair kernel adds to the line as eight reals at once

  /// The line as eight reals: force, torque, rolling, unused (all of them reals, at the offsets
  /// the static_assert below checks).
  [[nodiscard]] real* data() noexcept { return reinterpret_cast<real*>(this); }
};
static_assert(sizeof(kernel_load) == 64 && offsetof(kernel_load, torque) == 3 * sizeof(real) &&
              offsetof(kernel_load, rolling) == 6 * sizeof(real) && offsetof(kernel_load, unused) == 7 * sizeof(real));

/// A ring of `mask + 1` load lines (a power of 2): particle q's sums go to line q & mask. A
/// simulation's pair kernel adds into one while it walks the list and the particles it has
/// passed are finished and their lines cleared for the particles the next entries reach
/// (pair_forces(), `on_final`). Above the L3 cache a load buffer of the whole store was read
/// and written twice a step, 256 bytes per particle-step (bench/README.md, "What paid").
struct load_ring {
  kernel_load* lines = nullptr;
  std::size_t mask = 0;
  [[gnu::always_inline]] kernel_load& operator[](std::size_t q) const noexcept { return lines[q & mask]; }
};

/// Where the kernels add their loads: `out[i]` is particle i's kernel_load (an array of the
/// whole store, or a load_ring).
template <class L>
concept KernelLoads = requires(const L& out, std::size_t i) {
  { out[i] } -> std::same_as<kernel_load&>;
};

/// The default `on_final` of the pair kernels: nobody is told which particles are done.
struct no_flush {
  void operator()(std::size_t) const noexcept {}
};

/// A kernel_load's eight reals as one value: one vector with AVX-512, two with AVX2, four with
/// SSE2. The pair kernel adds a contact's share to a load line with it.
using load_line = std::experimental::fixed_size_simd<real, 8>;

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

/// The pair kernels' distance test: whether a and b touch, with dx = x_a - x_b [m],
/// d2 = |dx|^2 [m^2] and sum = r_a + r_b [m] for the contact that follows.
[[gnu::always_inline]] inline bool touching(const kernel_particle& a, const kernel_particle& b, vec3& dx, real& d2,
                                            real& sum) {
  dx = a.position - b.position;
  d2 = dx.squaredNorm();
  sum = a.radius + b.radius;
  return !(d2 >= sum * sum);  // a NaN distance goes on to the law, and to the fault check
}

#ifdef GRANULARTRIAX_AVX512_DISTANCE_TEST
namespace detail {

/// Particles q[0..8)'s x, y, z, r as four vectors of 8 lanes, from 8 loads of 4 reals.
[[gnu::always_inline]] inline void load_xyzr8(const real* data, std::size_t stride, std::size_t mask, const index_t* q,
                                              __m512d& x, __m512d& y, __m512d& z, __m512d& r) {
  const auto two = [&](int a) {
    return _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(data + (q[a] & mask) * stride)),
                              _mm256_loadu_pd(data + (q[a + 1] & mask) * stride), 1);
  };
  const __m512d p01 = two(0), p23 = two(2), p45 = two(4), p67 = two(6);
  // Lanes of p01: x0 y0 z0 r0 x1 y1 z1 r1. The unpacks pair the particles 0-2, 1-3 (4-6, 5-7):
  // xz0 = x0 x2 z0 z2 x1 x3 z1 z3, yr0 = y0 y2 r0 r2 y1 y3 r1 r3.
  const __m512d xz0 = _mm512_unpacklo_pd(p01, p23), yr0 = _mm512_unpackhi_pd(p01, p23);
  const __m512d xz1 = _mm512_unpacklo_pd(p45, p67), yr1 = _mm512_unpackhi_pd(p45, p67);
  const __m512i first = _mm512_setr_epi64(0, 4, 1, 5, 8, 12, 9, 13), second = _mm512_setr_epi64(2, 6, 3, 7, 10, 14, 11, 15);
  x = _mm512_permutex2var_pd(xz0, first, xz1);
  z = _mm512_permutex2var_pd(xz0, second, xz1);
  y = _mm512_permutex2var_pd(yr0, first, yr1);
  r = _mm512_permutex2var_pd(yr0, second, yr1);
}

/// touching() of list entries k .. k + 8 (particles own[k + l] and nb[k + l]) at once, the same
/// operations in each lane: the touching pairs are written, in entry order, to the batch's slots
/// from `n` on (the 8 slots from n must exist), and the history of the others is reset to +0.
/// Returns how many touch. d2 is (dx^2 + dy^2) + dz^2 with the last product fused or not as the
/// compiler fuses it in touching(), where Eigen sums x and y as a pair first: the asm statements
/// keep the first two products from being fused into that sum, so the bits are touching()'s.
template <class Batch, std::size_t HistorySize>
[[gnu::always_inline]] inline std::size_t touching8(const packed_particles& pos, const index_t* own, const index_t* nb,
                                                    index_t k, real* hist, Batch& batch, std::size_t n) {
  __m512d xi, yi, zi, ri, xj, yj, zj, rj;
  load_xyzr8(pos.xyzr, pos.xyzr_stride, pos.mask, own + k, xi, yi, zi, ri);
  load_xyzr8(pos.xyzr, pos.xyzr_stride, pos.mask, nb + k, xj, yj, zj, rj);
  const __m512d dx = _mm512_sub_pd(xi, xj), dy = _mm512_sub_pd(yi, yj), dz = _mm512_sub_pd(zi, zj);
  __m512d xx = _mm512_mul_pd(dx, dx), yy = _mm512_mul_pd(dy, dy);
  asm("" : "+v"(xx), "+v"(yy));
  const __m512d xy = _mm512_add_pd(xx, yy);
  const __m512d d2 = _mm512_add_pd(xy, _mm512_mul_pd(dz, dz));
  const __m512d sum = _mm512_add_pd(ri, rj);
  // !(d2 >= sum^2): a NaN distance counts as touching, as in touching().
  const __mmask8 touch = _mm512_cmp_pd_mask(d2, _mm512_mul_pd(sum, sum), _CMP_NGE_UQ);
  const auto put = [&](std::size_t f, __m512d v) { _mm512_storeu_pd(&batch.in[f][n], _mm512_maskz_compress_pd(touch, v)); };
  put(Batch::d2, d2);
  put(Batch::sum, sum);
  put(Batch::dx, dx);
  put(Batch::dy, dy);
  put(Batch::dz, dz);
  const auto put_index = [&](index_t* to, __m256i v) {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(to + n), _mm256_maskz_compress_epi32(touch, v));
  };
  put_index(batch.row, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(own + k)));
  put_index(batch.other, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(nb + k)));
  put_index(batch.entry, _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(k)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)));
  if constexpr (HistorySize == 3) {
    // Each entry's bit of `touch` three times over (pdep spreads the 8 bits 3 apart, x 7 fills
    // the gaps): the masks of the history's 24 reals that keep their value.
    const std::uint32_t keep = _pdep_u32(touch, 0x249249u) * 7u;
    const std::uint32_t reset = ~keep & 0xFFFFFFu;
    real* h = hist + std::size_t(k) * 3;
    const __m512d zero = _mm512_setzero_pd();
    _mm512_mask_storeu_pd(h, static_cast<__mmask8>(reset), zero);
    _mm512_mask_storeu_pd(h + 8, static_cast<__mmask8>(reset >> 8), zero);
    _mm512_mask_storeu_pd(h + 16, static_cast<__mmask8>(reset >> 16), zero);
  } else {
    for (std::size_t l = 0; l < 8; ++l)
      if (!((touch >> l) & 1u))
        for (std::size_t c = 0; c < HistorySize; ++c) hist[(std::size_t(k) + l) * HistorySize + c] = 0;
  }
  return static_cast<std::size_t>(std::popcount(static_cast<unsigned>(touch)));
}

/// The 8 x 8 transpose of r (24 shuffles): f[c] lane a = r[a] lane c.
[[gnu::always_inline]] inline void transpose8(const __m512d (&r)[8], __m512d (&f)[8]) {
  // Pairs of rows: lo holds lanes 0, 2, 4, 6 of rows a, a + 1; hi lanes 1, 3, 5, 7.
  const __m512d lo01 = _mm512_unpacklo_pd(r[0], r[1]), hi01 = _mm512_unpackhi_pd(r[0], r[1]);
  const __m512d lo23 = _mm512_unpacklo_pd(r[2], r[3]), hi23 = _mm512_unpackhi_pd(r[2], r[3]);
  const __m512d lo45 = _mm512_unpacklo_pd(r[4], r[5]), hi45 = _mm512_unpackhi_pd(r[4], r[5]);
  const __m512d lo67 = _mm512_unpacklo_pd(r[6], r[7]), hi67 = _mm512_unpackhi_pd(r[6], r[7]);
  // 128-bit lanes 0 and 2 (lanes 0 and 4, or 1 and 5) of two pairs, then of all four: 0x88;
  // 128-bit lanes 1 and 3 (lanes 2 and 6, or 3 and 7): 0xDD.
  const auto gather = [](const __m512d& p01, const __m512d& p23, const __m512d& p45, const __m512d& p67,
                         __m512d& even, __m512d& odd, __m512d& even2, __m512d& odd2) {
    const __m512d a = _mm512_shuffle_f64x2(p01, p23, 0x88), b = _mm512_shuffle_f64x2(p45, p67, 0x88);
    const __m512d c = _mm512_shuffle_f64x2(p01, p23, 0xDD), d = _mm512_shuffle_f64x2(p45, p67, 0xDD);
    even = _mm512_shuffle_f64x2(a, b, 0x88);   // lane 0 (lo) or 1 (hi)
    odd = _mm512_shuffle_f64x2(a, b, 0xDD);    // lane 4 or 5
    even2 = _mm512_shuffle_f64x2(c, d, 0x88);  // lane 2 or 3
    odd2 = _mm512_shuffle_f64x2(c, d, 0xDD);   // lane 6 or 7
  };
  gather(lo01, lo23, lo45, lo67, f[0], f[4], f[2], f[6]);
  gather(hi01, hi23, hi45, hi67, f[1], f[5], f[3], f[7]);
}

/// The rows of 8 particles q[0..8), each 8 consecutive reals at `data` + (q & mask) stride, as
/// 8 vectors: f[c] holds field c of the 8 (an 8 x 8 transpose).
[[gnu::always_inline]] inline void load_motion8(const real* data, std::size_t stride, std::size_t mask, const index_t* q,
                                                __m512d (&f)[8]) {
  __m512d r[8];
  for (int a = 0; a < 8; ++a) r[a] = _mm512_loadu_pd(data + (q[a] & mask) * stride);
  transpose8(r, f);
}

/// put_particles() of the batch's slots m .. m + 8 at once, from the packed particles (r, v,
/// 1/m, omega) and the material ids `mat_i`, `mat_j` of each slot's pair: the same values.
template <class Batch, std::size_t HistorySize>
[[gnu::always_inline]] inline void put_particles8(const packed_particles& pos, Batch& batch, std::size_t m,
                                                  const real* hist) {
  __m512d a[8], b[8];
  load_motion8(pos.motion, pos.motion_stride, pos.mask, batch.row + m, a);
  load_motion8(pos.motion, pos.motion_stride, pos.mask, batch.other + m, b);
  const auto put = [&](std::size_t f, __m512d v) { _mm512_storeu_pd(&batch.in[f][m], v); };
  put(Batch::radius_i, a[0]);
  put(Batch::radius_j, b[0]);
  put(Batch::inv_mass_sum, _mm512_add_pd(a[4], b[4]));
  put(Batch::dvx, _mm512_sub_pd(a[1], b[1]));
  put(Batch::dvy, _mm512_sub_pd(a[2], b[2]));
  put(Batch::dvz, _mm512_sub_pd(a[3], b[3]));
  put(Batch::wix, a[5]);
  put(Batch::wiy, a[6]);
  put(Batch::wiz, a[7]);
  put(Batch::wjx, b[5]);
  put(Batch::wjy, b[6]);
  put(Batch::wjz, b[7]);
  if constexpr (HistorySize == 3) {
    // Each entry's 3 reals by a masked load of 4 (no read past the history's end), transposed.
    __m512d h[8];
    for (int c = 0; c < 8; ++c) h[c] = _mm512_castpd256_pd512(_mm256_maskz_loadu_pd(0x7, hist + std::size_t(batch.entry[m + c]) * 3));
    const auto two = [&](int c) { return _mm512_insertf64x4(h[c], _mm512_castpd512_pd256(h[c + 1]), 1); };
    const __m512d p01 = two(0), p23 = two(2), p45 = two(4), p67 = two(6);
    const __m512d xz0 = _mm512_unpacklo_pd(p01, p23), yr0 = _mm512_unpackhi_pd(p01, p23);
    const __m512d xz1 = _mm512_unpacklo_pd(p45, p67), yr1 = _mm512_unpackhi_pd(p45, p67);
    const __m512i first = _mm512_setr_epi64(0, 4, 1, 5, 8, 12, 9, 13), second = _mm512_setr_epi64(2, 6, 3, 7, 10, 14, 11, 15);
    put(Batch::history, _mm512_permutex2var_pd(xz0, first, xz1));
    put(Batch::history + 1, _mm512_permutex2var_pd(yr0, first, yr1));
    put(Batch::history + 2, _mm512_permutex2var_pd(xz0, second, xz1));
  } else {
    for (std::size_t c = 0; c < 8; ++c)
      for (std::size_t q = 0; q < HistorySize; ++q)
        batch.in[Batch::history + q][m + c] = hist[std::size_t(batch.entry[m + c]) * HistorySize + q];
  }
}

} // namespace detail
#endif

/// Contacts of rows [row_begin, row_end) of the half list, one at a time. History of entries
/// that do not touch is reset, so a contact that opens and closes again starts with a fresh
/// spring. Particle i's sums are kept in registers over its row and added to `out[i]` once; each
/// j receives its share per contact. `on_final(q)` as in pair_forces(), at the start of each row
/// whose first entry opens a new chunk of the list (so a load ring must hold two chunks'
/// windows: the row may run into the next chunk).
template <ContactLaw Law, KernelParticles P, KernelLoads L = kernel_load*, class Final = no_flush>
void pair_forces_scalar(const P& p, neighbour::verlet_list& list,
                        const material::material_table& materials, const Law& law, real dt,
                        std::size_t row_begin, std::size_t row_end, const L& out,
                        kernel_stats& stats, Final&& on_final = {}) {
  constexpr std::size_t hs = Law::history_size;
  const material::pair_constants* table = materials.constants_data();
  const std::size_t nmat = materials.size();
  const index_t* nb = list.neighbours.data();
  const index_t* off = list.offsets.data();
  real* hist = list.history.data();
  kernel_stats st = stats;  // a local copy stays in registers
  constexpr bool tell = !std::same_as<std::remove_cvref_t<Final>, no_flush>;
  constexpr std::size_t chunk = neighbour::verlet_list::window_chunk;
  std::size_t told_chunk = ~std::size_t(0);

  for (std::size_t i = row_begin; i < row_end; ++i) {
    if constexpr (tell) {
      // Rows before i are added in; from entry off[i] on, the entries read only particles of
      // their chunks' windows, which do not reach below this chunk's.
      const std::size_t c = std::size_t(off[i]) / chunk;
      if (c != told_chunk && c < list.window_lo.size()) {
        on_final(std::size_t(list.window_lo[c]));
        told_chunk = c;
      }
    }
    const auto& a = p[i];
    const material::pair_constants* row = table + a.material * nmat;
    vec3 force_i = vec3::Zero(), torque_i = vec3::Zero();
    real rolling_i = 0;
    for (index_t k = off[i]; k < off[i + 1]; ++k) {
      const index_t j = nb[k];
      const auto& b = p[j];
      vec3 dx;
      real d2, sum;
      if (!touching(a, b, dx, d2, sum)) {
        for (std::size_t c = 0; c < hs; ++c) hist[k * hs + c] = 0;
        continue;
      }
      const real d = std::sqrt(d2);
      // One division for three reciprocals: 1/d, 1/(r_i + r_j) and 1/(1/m_i + 1/m_j).
      const real inv_mass_sum = a.inv_mass + b.inv_mass;
      const real inv = 1 / (d * sum * inv_mass_sum);
      contact_geometry g;
      g.normal = dx * (sum * inv_mass_sum * inv);
      g.overlap = sum - d;
      g.radius = a.radius * b.radius * (d * inv_mass_sum * inv);  // R* = r_i r_j / (r_i + r_j)
      g.mass = d * sum * inv;                                     // m* = 1 / (1/m_i + 1/m_j)
      g.lever_i = a.radius - 0.5 * g.overlap;
      g.lever_j = b.radius - 0.5 * g.overlap;
      const vec3 v_rel = a.velocity - b.velocity -
                         (g.lever_i * a.angular_velocity + g.lever_j * b.angular_velocity).cross(g.normal);
      const contact_result r = law.evaluate(row[b.material], g, v_rel, dt, hist + k * hs);
      force_i += r.force;
      torque_i += r.torque_i;
      rolling_i += r.rolling_i;
      kernel_load& lj = out[j];
      lj.force -= r.force;
      lj.torque += r.torque_j;
      lj.rolling += r.rolling_j;
      st.record(g.overlap, std::min(a.radius, b.radius), static_cast<index_t>(i), j);
    }
    kernel_load& li = out[i];
    li.force += force_i;
    li.torque += torque_i;
    li.rolling += rolling_i;
  }
  stats = st;
}

/// pair_forces_scalar() with the law in its lane form: the touching pairs are gathered into a
/// batch, the law runs on lane_width of them at a time, and the results are added to `out`,
/// `stats` and the history in the scalar kernel's order, so that every sum rounds as there.
/// Without fused multiply-adds (builds without -march=native) the result is the scalar kernel's
/// bit for bit (tests/unit/contact/test_pair_kernel_lanes.cpp checks it); with them, they differ by rounding.
///
/// The distance test does not branch on its result: about 40 % of the list's entries do not
/// touch, in no order a predictor could learn, and a mispredicted test has first waited for its
/// neighbour's load. It writes
/// every entry into the next free slot of the batch and counts the slot only if the pair
/// touches; a second pass gathers the rest of what the law needs of the touching pairs, from
/// lines the test has just brought in. (The same done to the additions afterwards, selects
/// instead of the branch on a new row, was slower: bench/README.md, "What did not pay".)
///
/// With `on_final`, the kernel walks the list a chunk (verlet_list::window_chunk entries) at a
/// time; entering a chunk whose window starts above the last one's, it first adds in what it
/// holds (the batch, the open row's sums) and calls on_final(window_lo): every particle below
/// has all of this call's contributions in `out`.
template <LaneContactLaw Law, KernelParticles P, KernelLoads L = kernel_load*, class Final = no_flush>
void pair_forces_lanes(const P& p, neighbour::verlet_list& list,
                       const material::material_table& materials, const Law& law, real dt,
                       std::size_t row_begin, std::size_t row_end, const L& out,
                       kernel_stats& stats, Final&& on_final = {}) {
  constexpr std::size_t hs = Law::history_size;
  using batch_t = contact_batch<hs>;
  const material::pair_constants* table = materials.constants_data();
  const std::size_t nmat = materials.size();
  const index_t* nb = list.neighbours.data();
  const index_t* off = list.offsets.data();
  real* hist = list.history.data();
  kernel_stats st = stats;
  batch_t batch;

  // The row whose sums are open, and its sums: added to out[row] once its last contact is in.
  // Rows without a contact add nothing: their sums are +0, and out[] starts at +0 and so never
  // holds -0, for which adding +0 would not be the identity.
  std::size_t row = row_begin;
  vec3 row_force = vec3::Zero(), row_torque = vec3::Zero();
  real row_rolling = 0;
  const auto run_batch = [&]() {
    const bool new_worst = batch.evaluate(law, table, dt, st.worst_overlap_ratio);
    // Locals, so that the sums and the pointers stay in registers rather than being read back
    // through the captured variables after every store. The row's sums and each j's share are
    // load lines of eight reals (one vector with AVX-512): the same additions, in the same
    // order, as one real at a time.
    namespace stdx = std::experimental;
    batch_t& b = batch;
    const L loads = out;
    real* const history = hist;
    std::size_t open = row;
    load_line sum_i([&](auto f) {
      constexpr int c = f;
      return c < 3 ? row_force[c] : c < 6 ? row_torque[c - 3] : c == 6 ? row_rolling : real(0);
    });
    kernel_stats s = st;
    std::size_t m = 0;
#ifdef GRANULARTRIAX_AVX512_DISTANCE_TEST
    // 8 pairs at a time: their load lines from two 8 x 8 transposes of the batch's results, then
    // added one pair after the other as below (14 loads and inserts per pair otherwise).
    if (b.size >= 8) {
      alignas(64) real open_sum[8];
      sum_i.copy_to(open_sum, stdx::vector_aligned);
      __m512d sum = _mm512_load_pd(open_sum);
      const __m512d sign = _mm512_set1_pd(-0.0), zero = _mm512_setzero_pd();
      for (; m + 8 <= b.size; m += 8) {
        const auto ld = [&](std::size_t f) { return _mm512_loadu_pd(&b.out[f][m]); };
        const __m512d fx = ld(batch_t::fx), fy = ld(batch_t::fy), fz = ld(batch_t::fz);
        // -f by its sign bit, as the unary minus below.
        const __m512d to_i[8] = {fx, fy, fz, ld(batch_t::tix), ld(batch_t::tiy), ld(batch_t::tiz), ld(batch_t::rolling_i), zero};
        const __m512d to_j[8] = {_mm512_xor_pd(fx, sign), _mm512_xor_pd(fy, sign), _mm512_xor_pd(fz, sign),
                                 ld(batch_t::tjx),         ld(batch_t::tjy),         ld(batch_t::tjz),
                                 ld(batch_t::rolling_j),   zero};
        __m512d line_i[8], line_j[8];
        detail::transpose8(to_i, line_i);
        detail::transpose8(to_j, line_j);
        for (std::size_t q = 0; q < 8; ++q) {
          const index_t i = b.row[m + q], j = b.other[m + q], k = b.entry[m + q];
          if (i != open) {
            real* li = loads[open].data();
            _mm512_store_pd(li, _mm512_add_pd(_mm512_load_pd(li), sum));
            sum = zero;
            open = i;
          }
          sum = _mm512_add_pd(sum, line_i[q]);
          real* lj = loads[j].data();
          _mm512_store_pd(lj, _mm512_add_pd(_mm512_load_pd(lj), line_j[q]));
          for (std::size_t c = 0; c < hs; ++c) history[std::size_t(k) * hs + c] = b.in[batch_t::history + c][m + q];
        }
      }
      _mm512_store_pd(open_sum, sum);
      sum_i = load_line(open_sum, stdx::vector_aligned);
    }
#endif
    for (; m < b.size; ++m) {
      const index_t i = b.row[m], j = b.other[m], k = b.entry[m];
      if (i != open) {
        real* li = loads[open].data();
        (load_line(li, stdx::vector_aligned) + sum_i).copy_to(li, stdx::vector_aligned);
        sum_i = 0;
        open = i;
      }
      // What i and j receive, as their load lines; j gets -f (x - f is x + (-f) bit for bit
      // for every f but a NaN, whose sign bit differs; a NaN stops the run at the fault scan).
      constexpr std::size_t to_i[7] = {batch_t::fx, batch_t::fy, batch_t::fz, batch_t::tix, batch_t::tiy, batch_t::tiz, batch_t::rolling_i};
      constexpr std::size_t to_j[7] = {batch_t::fx, batch_t::fy, batch_t::fz, batch_t::tjx, batch_t::tjy, batch_t::tjz, batch_t::rolling_j};
      sum_i += load_line([&](auto f) { constexpr int c = f; return c < 7 ? b.out[to_i[c]][m] : real(0); });
      real* lj = loads[j].data();
      (load_line(lj, stdx::vector_aligned) +
       load_line([&](auto f) { constexpr int c = f; return c < 3 ? -b.out[to_j[c]][m] : c < 7 ? b.out[to_j[c]][m] : real(0); }))
          .copy_to(lj, stdx::vector_aligned);
      for (std::size_t c = 0; c < hs; ++c) history[std::size_t(k) * hs + c] = b.in[batch_t::history + c][m];
    }
    // Most batches hold no new worst overlap (evaluate() says so): they only add their count.
    if (new_worst) {
      for (std::size_t w = 0; w < batch.size; ++w)
        s.record(batch.out[batch_t::overlap][w],
                 std::min(batch.in[batch_t::radius_i][w], batch.in[batch_t::radius_j][w]), batch.row[w],
                 batch.other[w]);
    } else {
      s.contacts += batch.size;
    }
    row = open;
    row_force = vec3(sum_i[0], sum_i[1], sum_i[2]);
    row_torque = vec3(sum_i[3], sum_i[4], sum_i[5]);
    row_rolling = sum_i[6];
    st = s;
    batch.size = 0;
  };

  // The entries of rows [row_begin, row_end) in one loop, each with its row from list.owners:
  // a loop per row ends after each row's 3-4 entries on a branch no predictor learns. At
  // N = 20,000 this ran 1.10x faster; at 5,000 the same (bench/README.md, "What paid").
  GRANULARTRIAX_ASSERT(list.owners.size() == list.neighbours.size(),
                       "pair_forces_lanes: the list's owners are not indexed (verlet_list::index_owners())");
  const index_t* own = list.owners.data();
  index_t k = row_begin < row_end ? off[row_begin] : 0;
  const index_t k_end = row_begin < row_end ? off[row_end] : 0;
  constexpr bool tell = !std::same_as<std::remove_cvref_t<Final>, no_flush>;
  constexpr std::size_t chunk = neighbour::verlet_list::window_chunk;
  GRANULARTRIAX_ASSERT(!tell || list.window_lo.size() == (list.size() + chunk - 1) / chunk,
                       "pair_forces_lanes: the list's windows are not indexed (verlet_list::index_owners())");
  if constexpr (std::same_as<L, load_ring>)
    GRANULARTRIAX_ASSERT(out.mask + 1 >= list.window_span(),
                         "pair_forces_lanes: the load ring has fewer lines than the list's window_span()");
  // The chunk entered last, and the bound on_final was last called with.
  std::size_t entered_chunk = ~std::size_t(0), told = 0;
#ifdef GRANULARTRIAX_AVX512_DISTANCE_TEST
  const packed_particles pos = packed_of(p);
  // With a packing window: the end of the particles packed so far.
  std::size_t packed_end = 0;
  const std::size_t last_hi = k < k_end ? list.window_hi[(k_end - 1) / chunk] : 0;
  bool packing = false;
  if constexpr (std::same_as<P, store_particles>) {
    packing = pos.xyzr != nullptr;
    GRANULARTRIAX_ASSERT(!pos.xyzr || (std::has_single_bit(p.window.slots) && list.window_span() <= p.window.slots &&
                                       list.window_hi.size() == (list.size() + chunk - 1) / chunk),
                         "pair_forces_lanes: the packing window is not a power of 2 of at least the list's window_span()");
  }
#else
  constexpr bool packing = false;
#endif
  while (k < k_end) {
    index_t k_stop = k_end;
    if (tell || packing) {
      const std::size_t c = k / chunk;
      k_stop = static_cast<index_t>(std::min<std::size_t>(k_end, (c + 1) * chunk));
      if (c != entered_chunk) {
        entered_chunk = c;
        if constexpr (tell) {
          // Entering a chunk whose window starts higher: no later entry reads a particle below
          // it, so once the batch and the open row's sums are in, those particles are final.
          const std::size_t bound = list.window_lo[c];
          if (bound > told) {
            if (batch.size > 0) run_batch();
            if (row < bound) {
              // Its last add: run_batch() would add it at the next row. The sums become +0,
              // which added to any line later leaves it as it is (a line never holds -0).
              kernel_load& li = out[row];
              li.force += row_force;
              li.torque += row_torque;
              li.rolling += row_rolling;
              row_force = vec3::Zero();
              row_torque = vec3::Zero();
              row_rolling = 0;
            }
            on_final(bound);
            told = bound;
          }
        }
#ifdef GRANULARTRIAX_AVX512_DISTANCE_TEST
        // Pack the chunk's particles not packed yet, into the slots of particles no later
        // entry reads (the windows only slide forward).
        if constexpr (std::same_as<P, store_particles>) {
          if (packing && list.window_hi[c] > packed_end) {
            const std::size_t from = std::max<std::size_t>(list.window_lo[c], packed_end);
            const std::size_t to = std::min<std::size_t>(list.window_lo[c] + p.window.slots, last_hi);
            pack_particles(p, from, to);
            packed_end = to;
          }
        }
#endif
      }
    }
    // The distance test, into free slots [first, n) of the batch, until the entries, the batch
    // or the list's chunk run out. Entries that do not touch get their history reset, by a mask.
    const std::size_t first = batch.size;
    std::size_t n = first;
#ifdef GRANULARTRIAX_AVX512_DISTANCE_TEST
    // 8 entries at a time where the particles are packed: 135 instructions per 8 entries in
    // the main build, against 43 per entry for the test one at a time, which finishes the rest.
    if (pos.xyzr)
      for (; k + 8 <= k_stop && n + 8 <= batch_t::capacity; k += 8) {
        // The list's lines 128 entries ahead (the history's three, and the rows' and the j's):
        // above the L3 cache the hardware's prefetch alone left the test waiting on them, 1.09x
        // at N = 200,000 (bench/README.md, "What paid"). Up to the list's end, not past it.
        const std::size_t ahead = std::min<std::size_t>(std::size_t(k) + 128, k_end);
        const real* h = hist + ahead * hs;
        for (std::size_t line = 0; line < hs; ++line) __builtin_prefetch(h + 8 * line, 1);
        __builtin_prefetch(own + ahead);
        __builtin_prefetch(nb + ahead);
        n += detail::touching8<batch_t, hs>(pos, own, nb, k, hist, batch, n);
      }
#endif
    for (; k < k_stop && n < batch_t::capacity; ++k) {
      const index_t i = own[k], j = nb[k];
      vec3 dx;
      real d2, sum;
      const bool touch = touching(p[i], p[j], dx, d2, sum);
      batch.row[n] = i;
      batch.other[n] = j;
      batch.entry[n] = k;
      batch.put_distance(n, dx, d2, sum);
      n += touch;
      // h & mask: compilers turn the select `touch ? h : 0` back into a branch around a store.
      const std::uint64_t keep = std::uint64_t(0) - std::uint64_t(touch);
      real* h = hist + std::size_t(k) * hs;
      for (std::size_t c = 0; c < hs; ++c) h[c] = std::bit_cast<real>(std::bit_cast<std::uint64_t>(h[c]) & keep);
    }
    // What the law needs of the touching pairs found: 8 at a time where the particles are
    // packed, from two 8 x 8 transposes.
    std::size_t m = first;
#ifdef GRANULARTRIAX_AVX512_DISTANCE_TEST
    if (pos.motion)
      for (; m + 8 <= n; m += 8) {
        detail::put_particles8<batch_t, hs>(pos, batch, m, hist);
        for (std::size_t c = m; c < m + 8; ++c)
          batch.pair[c] = static_cast<index_t>(p[batch.row[c]].material * nmat + p[batch.other[c]].material);
      }
#endif
    for (; m < n; ++m) {
      const auto& a = p[batch.row[m]];
      const auto& b = p[batch.other[m]];
      batch.put_particles(m, a, b, static_cast<index_t>(a.material * nmat + b.material), hist + std::size_t(batch.entry[m]) * hs);
    }
    batch.size = n;
    if (batch.full()) run_batch();
  }
  run_batch();
  if (row < row_end) {
    kernel_load& li = out[row];
    li.force += row_force;
    li.torque += row_torque;
    li.rolling += row_rolling;
  }
  stats = st;
}

/// The pair kernel: contacts of rows [row_begin, row_end) of the half list, added to `out` (the
/// lane form when the law has one, pair_forces_lanes(); else pair_forces_scalar()).
///
/// `on_final(q)`, when given, is called with bounds that only grow, at points where every
/// particle below q has received all of this call's contributions (and no later entry reads
/// it): the caller may finish those particles and reuse their lines of a load_ring. Entries
/// read only particles of their chunk's window (verlet_list::window_lo, window_hi), so a ring
/// of window_span() lines suffices for the lane form, and the largest window_hi[c + 1] -
/// window_lo[c] for the scalar one. The last particles are the caller's to finish after the
/// call.
template <ContactLaw Law, KernelParticles P, KernelLoads L = kernel_load*, class Final = no_flush>
void pair_forces(const P& p, neighbour::verlet_list& list,
                 const material::material_table& materials, const Law& law, real dt,
                 std::size_t row_begin, std::size_t row_end, const L& out, kernel_stats& stats,
                 Final&& on_final = {}) {
  if constexpr (LaneContactLaw<Law>)
    pair_forces_lanes(p, list, materials, law, dt, row_begin, row_end, out, stats, on_final);
  else
    pair_forces_scalar(p, list, materials, law, dt, row_begin, row_end, out, stats, on_final);
}

/// The geometry of the contact of particle `p` with a wall, given the wall's normal at the
/// contact (from the wall to the particle), the overlap [m] and the wall's velocity at the contact
/// point [m/s]; sets `v_rel`, the particle's velocity relative to the wall there.
template <class Particle>
inline contact_geometry wall_geometry(const Particle& p, const vec3& normal, real overlap,
                                      const vec3& wall_velocity, vec3& v_rel) {
  contact_geometry g;
  g.normal = normal;
  g.overlap = overlap;
  g.radius = p.radius;
  g.mass = 1 / p.inv_mass;
  g.lever_i = p.radius - 0.5 * overlap;
  g.lever_j = 0;
  v_rel = p.velocity - g.lever_i * p.angular_velocity.cross(normal) - wall_velocity;
  return g;
}

/// Adds the law's result `r` for the contact `g` of particle i with a wall: the particle's force,
/// torque and rolling torque to `out`, the reaction to `load` (torque about `reference`, and the
/// magnitude of the normal force to load.normal_force, the radial load of a cylinder).
template <class Particle>
inline void add_wall_contact(const Particle& p, std::size_t i, const contact_geometry& g,
                             const vec3& force, const vec3& torque, real rolling, const vec3& reference,
                             kernel_load& out, geometry::wall_load& load, kernel_stats& stats) {
  out.force += force;
  out.torque += torque;
  out.rolling += rolling;
  const vec3 point = p.position - g.lever_i * g.normal;
  load.force -= force;
  load.torque -= (point - reference).cross(force);
  load.normal_force += std::abs(force.dot(g.normal));
  ++load.contacts;
  stats.record(g.overlap, p.radius, static_cast<index_t>(i), static_cast<index_t>(-1));
}

/// The store slots [first, last) as a range of indices (std::views::iota, which clang 14 cannot
/// use with GCC 12's library).
struct slot_range {
  struct iterator {
    std::size_t slot;
    std::size_t operator*() const { return slot; }
    iterator& operator++() {
      ++slot;
      return *this;
    }
    bool operator!=(const iterator& o) const { return slot != o.slot; }
  };
  std::size_t first, last;
  [[nodiscard]] iterator begin() const { return {first}; }
  [[nodiscard]] iterator end() const { return {last}; }
};

/// Contacts of the particles `particles` (store slots, ascending) with one wall of material
/// `wall_material`. `touch(i, normal, overlap, wall_velocity)` says whether particle i touches
/// it and, if so, sets the wall's normal at the contact (towards the particle), the overlap [m]
/// and the wall's velocity there [m/s]. `history` holds Law::history_size reals per particle; a
/// particle of `particles` that does not touch has its history reset (the others' are the
/// caller's: the simulation resets them when it leaves them out of a wall's list). With a LaneContactLaw the law runs on lane_width contacts at a time and the
/// results are added in the same order as one at a time.
template <ContactLaw Law, KernelParticles P, class Particles, KernelLoads L, class Touch>
void wall_forces(const P& p, material::material_id wall_material, const vec3& reference,
                 const material::material_table& materials, const Law& law, real dt, real* history,
                 const Particles& particles, const L& out, geometry::wall_load& load,
                 kernel_stats& stats, Touch&& touch) {
  constexpr std::size_t hs = Law::history_size;
  if constexpr (LaneContactLaw<Law>) {
    using batch_t = wall_batch<hs>;
    batch_t batch;
    const auto run_batch = [&]() {
      batch.evaluate(law, dt);
      for (std::size_t m = 0; m < batch.size; ++m) {
        const index_t i = batch.particle[m];
        contact_geometry g;
        g.normal = vec3(batch.in[batch_t::nx][m], batch.in[batch_t::ny][m], batch.in[batch_t::nz][m]);
        g.overlap = batch.in[batch_t::overlap][m];
        g.lever_i = batch.in[batch_t::lever_i][m];
        for (std::size_t c = 0; c < hs; ++c) history[std::size_t(i) * hs + c] = batch.in[batch_t::history + c][m];
        add_wall_contact(p[i], i, g, vec3(batch.out[batch_t::fx][m], batch.out[batch_t::fy][m], batch.out[batch_t::fz][m]),
                         vec3(batch.out[batch_t::tx][m], batch.out[batch_t::ty][m], batch.out[batch_t::tz][m]),
                         batch.out[batch_t::rolling][m], reference, out[i], load, stats);
      }
      batch.size = 0;
    };
    std::size_t ahead = 0;
    for (const std::size_t i : particles) {
      if constexpr (requires { particles.data(); }) {
        // A wall's list skips most slots: fetch the particle, its history and its load a few
        // entries ahead, which the hardware prefetcher does not guess.
        if (++ahead + 8 <= particles.size()) {
          const std::size_t a = particles[ahead + 7];
          if constexpr (std::is_pointer_v<P>)
            __builtin_prefetch(p + a);
          else if constexpr (requires { p.prefetch(a); })
            p.prefetch(a);
          __builtin_prefetch(history + a * hs, 1);
          __builtin_prefetch(&out[a], 1);
        }
      }
      vec3 normal, wall_velocity;
      real overlap;
      if (!touch(i, normal, overlap, wall_velocity)) {
        for (std::size_t c = 0; c < hs; ++c) history[i * hs + c] = 0;
        continue;
      }
      vec3 v_rel;
      const contact_geometry g = wall_geometry(p[i], normal, overlap, wall_velocity, v_rel);
      batch.add(g, v_rel, materials.constants(p[i].material, wall_material), history + i * hs, static_cast<index_t>(i));
      if (batch.full()) run_batch();
    }
    run_batch();
  } else {
    for (const std::size_t i : particles) {
      vec3 normal, wall_velocity;
      real overlap;
      if (!touch(i, normal, overlap, wall_velocity)) {
        for (std::size_t c = 0; c < hs; ++c) history[i * hs + c] = 0;
        continue;
      }
      vec3 v_rel;
      const contact_geometry g = wall_geometry(p[i], normal, overlap, wall_velocity, v_rel);
      const contact_result r =
          law.evaluate(materials.constants(p[i].material, wall_material), g, v_rel, dt, history + i * hs);
      add_wall_contact(p[i], i, g, r.force, r.torque_i, r.rolling_i, reference, out[i], load, stats);
    }
  }
}

/// Contacts of the particles `particles` (store slots, ascending: a wall's list, or all slots
/// [begin, end) as slot_range{begin, end}) with a plane; `history` holds Law::history_size
/// reals per particle for this wall.
template <ContactLaw Law, KernelParticles P, class Particles, KernelLoads L>
void plane_forces(const P& p, const geometry::plane_wall& w,
                  const material::material_table& materials, const Law& law, real dt,
                  real* history, const Particles& particles, const L& out,
                  geometry::wall_load& load, kernel_stats& stats) {
  wall_forces(p, w.material, w.point, materials, law, dt, history, particles, out, load, stats,
              [&](std::size_t i, vec3& normal, real& overlap, vec3& wall_velocity) {
                overlap = p[i].radius - w.distance(p[i].position);
                normal = w.normal;
                wall_velocity = w.velocity;
                return !(overlap <= 0);
              });
}

/// Contacts of the particles `particles` (as plane_forces()) with a vertical cylinder, on the
/// side the wall says.
template <ContactLaw Law, KernelParticles P, class Particles, KernelLoads L>
void cylinder_forces(const P& p, const geometry::cylinder_wall& w,
                     const material::material_table& materials, const Law& law, real dt,
                     real* history, const Particles& particles, const L& out,
                     geometry::wall_load& load, kernel_stats& stats) {
  // +1 inside (overlap rho + r - R, normal towards the axis), -1 outside (R + r - rho, away).
  const real side = w.side == geometry::cylinder_side::inside ? 1 : -1;
  wall_forces(p, w.material, vec3(w.centre_x, w.centre_y, 0), materials, law, dt, history, particles, out, load,
              stats, [&](std::size_t i, vec3& normal, real& overlap, vec3& wall_velocity) {
                const real rx = p[i].position.x() - w.centre_x, ry = p[i].position.y() - w.centre_y;
                const real rho = std::sqrt(rx * rx + ry * ry);
                overlap = side * (rho - w.radius) + p[i].radius;
                const real z = p[i].position.z();
                if (overlap <= 0 || z < w.z_min || z > w.z_max || rho == 0) return false;
                normal = vec3(-side * rx / rho, -side * ry / rho, 0);
                // The wall's surface moves along e_r = (rx, ry) / rho at d(radius)/dt.
                wall_velocity = vec3(w.radial_velocity * rx / rho, w.radial_velocity * ry / rho, 0);
                return true;
              });
}

} // namespace granulartriax::contact
