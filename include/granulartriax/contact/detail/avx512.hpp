// SPDX-License-Identifier: MIT
// The AVX-512 paths of the lane pair kernel, behind a tag: the vector distance test, gather and
// load additions, 8 entries or pairs at a time, and the packing they read.
#pragma once

#ifndef GRANULARTRIAX_CONTACT_PUBLIC_HEADER
#error "granulartriax/contact/detail/avx512.hpp is internal: include <granulartriax/contact/pair_forces.hpp>"
#endif
// IWYU pragma: private, include <granulartriax/contact/pair_forces.hpp>

#include <granulartriax/contact/kernel_loads.hpp>
#include <granulartriax/contact/kernel_particles.hpp>
#include <granulartriax/core/assert.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/neighbour/concepts.hpp>

#include <experimental/simd>

#include <algorithm>
#include <bit>
#include <concepts>
#include <cstddef>
#include <cstdint>
#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__BMI2__)
#include <immintrin.h>
#define GRANULARTRIAX_CONTACT_AVX512 1
#endif

namespace granulartriax::contact::detail {

/// The lane kernel's paths: one entry and one pair at a time (any target), or 8 at a time from
/// packed particles (AVX-512 with VL, and BMI2).
struct portable_tag {};
struct avx512_tag {};
/// The path of this build, chosen once: pair_forces_lanes() passes it to the functions below.
#ifdef GRANULARTRIAX_CONTACT_AVX512
using simd_tag = avx512_tag;
#else
using simd_tag = portable_tag;
#endif

// portable_tag: nothing is packed, and every step below leaves all of its work to the kernel's
// loop one at a time (each returns where that loop starts).

/// The particles in the layout the vector passes read: none.
template <class P>
[[gnu::always_inline]] inline packed_particles packed_view(portable_tag, const P&) {
  return {};
}

/// The vector distance test: none; the test one at a time starts from slot `n`.
template <class Batch, std::size_t HistorySize>
[[gnu::always_inline]] inline std::size_t distance_test(portable_tag, const packed_particles&, const index_t*,
                                                        const index_t*, index_t&, index_t, index_t, real*,
                                                        Batch&, std::size_t n) {
  return n;
}

/// The vector gather: none; the gather one at a time starts from slot `m`.
template <class Batch, std::size_t HistorySize, class P>
[[gnu::always_inline]] inline std::size_t gather(portable_tag, const packed_particles&, const P&, Batch&,
                                                 std::size_t m, std::size_t, const real*, std::size_t) {
  return m;
}

/// The vector additions of the batch's results: none; the additions one pair at a time start
/// from pair 0.
template <class Batch, std::size_t HistorySize, class L>
[[gnu::always_inline]] inline std::size_t add_loads(portable_tag, const Batch&, const L&, real*, std::size_t&,
                                                    load_line&) {
  return 0;
}

/// The packing of the particles into their window as the kernel enters each chunk of the list:
/// none (active() is false, so the kernel walks the list by chunks only for `on_final`).
template <class Tag, class P>
struct window_packing {
  template <class List>
  window_packing(const P&, const packed_particles&, const List&, index_t, index_t) {}
  [[nodiscard]] static constexpr bool active() { return false; }
  template <class List>
  void enter(const P&, const List&, std::size_t) {}
};

#ifdef GRANULARTRIAX_CONTACT_AVX512

/// Particles q[0..8)'s x, y, z, r as four vectors of 8 lanes, from 8 loads of 4 reals.
[[gnu::always_inline]] inline void load_xyzr8(const real* data, std::size_t stride, std::size_t mask,
                                              const index_t* q, __m512d& x, __m512d& y, __m512d& z,
                                              __m512d& r) {
  const auto two = [&](int a) {
    return _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(data + (q[a] & mask) * stride)),
                              _mm256_loadu_pd(data + (q[a + 1] & mask) * stride), 1);
  };
  const __m512d p01 = two(0), p23 = two(2), p45 = two(4), p67 = two(6);
  // Lanes of p01: x0 y0 z0 r0 x1 y1 z1 r1. The unpacks pair the particles 0-2, 1-3 (4-6, 5-7):
  // xz0 = x0 x2 z0 z2 x1 x3 z1 z3, yr0 = y0 y2 r0 r2 y1 y3 r1 r3.
  const __m512d xz0 = _mm512_unpacklo_pd(p01, p23), yr0 = _mm512_unpackhi_pd(p01, p23);
  const __m512d xz1 = _mm512_unpacklo_pd(p45, p67), yr1 = _mm512_unpackhi_pd(p45, p67);
  const __m512i first = _mm512_setr_epi64(0, 4, 1, 5, 8, 12, 9, 13),
                second = _mm512_setr_epi64(2, 6, 3, 7, 10, 14, 11, 15);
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
[[gnu::always_inline]] inline std::size_t touching8(const packed_particles& pos, const index_t* own,
                                                    const index_t* nb, index_t k, real* hist, Batch& batch,
                                                    std::size_t n) {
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
  const auto put = [&](std::size_t f, __m512d v) {
    _mm512_storeu_pd(&batch.in[f][n], _mm512_maskz_compress_pd(touch, v));
  };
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
  put_index(batch.entry, _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(k)),
                                          _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)));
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
[[gnu::always_inline]] inline void load_motion8(const real* data, std::size_t stride, std::size_t mask,
                                                const index_t* q, __m512d (&f)[8]) {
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
    for (int c = 0; c < 8; ++c)
      h[c] = _mm512_castpd256_pd512(_mm256_maskz_loadu_pd(0x7, hist + std::size_t(batch.entry[m + c]) * 3));
    const auto two = [&](int c) { return _mm512_insertf64x4(h[c], _mm512_castpd512_pd256(h[c + 1]), 1); };
    const __m512d p01 = two(0), p23 = two(2), p45 = two(4), p67 = two(6);
    const __m512d xz0 = _mm512_unpacklo_pd(p01, p23), yr0 = _mm512_unpackhi_pd(p01, p23);
    const __m512d xz1 = _mm512_unpacklo_pd(p45, p67), yr1 = _mm512_unpackhi_pd(p45, p67);
    const __m512i first = _mm512_setr_epi64(0, 4, 1, 5, 8, 12, 9, 13),
                  second = _mm512_setr_epi64(2, 6, 3, 7, 10, 14, 11, 15);
    put(Batch::history, _mm512_permutex2var_pd(xz0, first, xz1));
    put(Batch::history + 1, _mm512_permutex2var_pd(yr0, first, yr1));
    put(Batch::history + 2, _mm512_permutex2var_pd(xz0, second, xz1));
  } else {
    for (std::size_t c = 0; c < 8; ++c)
      for (std::size_t q = 0; q < HistorySize; ++q)
        batch.in[Batch::history + q][m + c] = hist[std::size_t(batch.entry[m + c]) * HistorySize + q];
  }
}

/// The particles as the vector passes read them (packed_of()).
template <class P>
[[gnu::always_inline]] inline packed_particles packed_view(avx512_tag, const P& p) {
  return packed_of(p);
}

/// touching8() over the list's entries from `k`, while 8 of them remain before `k_stop` and 8
/// free slots in the batch from `n`, when the particles are packed; advances k past them and
/// returns the new n (the test one at a time finishes the rest). 135 instructions per 8
/// entries in the main build, against 43 per entry for the test one at a time.
template <class Batch, std::size_t HistorySize>
[[gnu::always_inline]] inline std::size_t
distance_test(avx512_tag, const packed_particles& pos, const index_t* own, const index_t* nb, index_t& k,
              index_t k_stop, index_t k_end, real* hist, Batch& batch, std::size_t n) {
  if (pos.xyzr)
    for (; k + 8 <= k_stop && n + 8 <= Batch::capacity; k += 8) {
      // The list's lines 128 entries ahead (the history's three, and the rows' and the j's):
      // above the L3 cache the hardware's prefetch alone left the test waiting on them, 1.09x
      // at N = 200,000 (bench/README.md, "What paid"). Up to the list's end, not past it.
      const std::size_t ahead = std::min<std::size_t>(std::size_t(k) + 128, k_end);
      const real* h = hist + ahead * HistorySize;
      for (std::size_t line = 0; line < HistorySize; ++line) __builtin_prefetch(h + 8 * line, 1);
      __builtin_prefetch(own + ahead);
      __builtin_prefetch(nb + ahead);
      n += touching8<Batch, HistorySize>(pos, own, nb, k, hist, batch, n);
    }
  return n;
}

/// put_particles8() of the batch's touching pairs in slots [m, n), 8 at a time from two 8 x 8
/// transposes, when the particles are packed, with each pair's index in the table of pair
/// constants (`nmat` materials); returns the first slot left to the gather one at a time.
template <class Batch, std::size_t HistorySize, class P>
[[gnu::always_inline]] inline std::size_t gather(avx512_tag, const packed_particles& pos, const P& p,
                                                 Batch& batch, std::size_t m, std::size_t n, const real* hist,
                                                 std::size_t nmat) {
  if (pos.motion)
    for (; m + 8 <= n; m += 8) {
      put_particles8<Batch, HistorySize>(pos, batch, m, hist);
      for (std::size_t c = m; c < m + 8; ++c)
        batch.pair[c] = static_cast<index_t>(p[batch.row[c]].material * nmat + p[batch.other[c]].material);
    }
  return m;
}

/// Adds the results of the batch's pairs to `loads` and `history` 8 pairs at a time: their load
/// lines from two 8 x 8 transposes of the batch's results (14 loads and inserts per pair
/// otherwise), then added one pair after the other as pair_forces_lanes() adds the rest. `open`
/// is the row whose sums `sum_i` holds, both updated; returns the first pair left to add.
template <class Batch, std::size_t HistorySize, class L>
[[gnu::always_inline]] inline std::size_t add_loads(avx512_tag, const Batch& b, const L& loads, real* history,
                                                    std::size_t& open, load_line& sum_i) {
  namespace stdx = std::experimental;
  std::size_t m = 0;
  if (b.size >= 8) {
    alignas(64) real open_sum[8];
    sum_i.copy_to(open_sum, stdx::vector_aligned);
    __m512d sum = _mm512_load_pd(open_sum);
    const __m512d sign = _mm512_set1_pd(-0.0), zero = _mm512_setzero_pd();
    for (; m + 8 <= b.size; m += 8) {
      const auto ld = [&](std::size_t f) { return _mm512_loadu_pd(&b.out[f][m]); };
      const __m512d fx = ld(Batch::fx), fy = ld(Batch::fy), fz = ld(Batch::fz);
      // -f by its sign bit, as the unary minus below.
      const __m512d to_i[8] = {
          fx, fy, fz, ld(Batch::tix), ld(Batch::tiy), ld(Batch::tiz), ld(Batch::rolling_i), zero};
      const __m512d to_j[8] = {
          _mm512_xor_pd(fx, sign), _mm512_xor_pd(fy, sign), _mm512_xor_pd(fz, sign), ld(Batch::tjx),
          ld(Batch::tjy),          ld(Batch::tjz),          ld(Batch::rolling_j),    zero};
      __m512d line_i[8], line_j[8];
      transpose8(to_i, line_i);
      transpose8(to_j, line_j);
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
        for (std::size_t c = 0; c < HistorySize; ++c)
          history[std::size_t(k) * HistorySize + c] = b.in[Batch::history + c][m + q];
      }
    }
    _mm512_store_pd(open_sum, sum);
    sum_i = load_line(open_sum, stdx::vector_aligned);
  }
  return m;
}

/// Packs store_particles with a packing window chunk by chunk: entering chunk c, the chunk's
/// particles not packed yet go into the slots of particles no later entry reads (the windows
/// only slide forward). Other particles are read where they are.
template <class P>
struct window_packing<avx512_tag, P> {
  std::size_t packed_end = 0;  ///< the end of the particles packed so far
  std::size_t last_hi = 0;     ///< the end of the last chunk's window
  bool packing = false;

  template <class List>
  window_packing([[maybe_unused]] const P& p, const packed_particles& pos, const List& list, index_t k,
                 index_t k_end) {
    if constexpr (std::same_as<P, store_particles>) {
      constexpr std::size_t chunk = List::window_chunk;
      last_hi = k < k_end ? list.window_hi[(k_end - 1) / chunk] : 0;
      packing = pos.xyzr != nullptr;
      GRANULARTRIAX_ASSERT(
          !pos.xyzr || (std::has_single_bit(p.window.slots) && list.window_span() <= p.window.slots &&
                        list.window_hi.size() == (list.size() + chunk - 1) / chunk),
          "pair_forces_lanes: the packing window is not a power of 2 of at least the list's window_span()");
    }
  }
  [[nodiscard]] bool active() const { return packing; }
  template <class List>
  void enter(const P& p, const List& list, std::size_t c) {
    if constexpr (std::same_as<P, store_particles>) {
      if (packing && list.window_hi[c] > packed_end) {
        const std::size_t from = std::max<std::size_t>(list.window_lo[c], packed_end);
        const std::size_t to = std::min<std::size_t>(list.window_lo[c] + p.window.slots, last_hi);
        pack_particles(p, from, to);
        packed_end = to;
      }
    }
  }
};

#endif

}  // namespace granulartriax::contact::detail
