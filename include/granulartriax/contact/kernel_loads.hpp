// SPDX-License-Identifier: MIT
// What the contact kernels add to the particles (load lines, rings of them) and what they
// report (contact counts, the worst overlap).
#pragma once

#include <granulartriax/core/types.hpp>

#include <experimental/simd>

#include <concepts>
#include <cstddef>

namespace granulartriax::contact {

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
              offsetof(kernel_load, rolling) == 6 * sizeof(real) &&
              offsetof(kernel_load, unused) == 7 * sizeof(real));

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
  std::size_t contacts = 0;      ///< touching pairs (or particle-wall contacts)
  real worst_overlap_ratio = 0;  ///< max over contacts of delta / min(r_i, r_j) [-]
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

}  // namespace granulartriax::contact
