// SPDX-License-Identifier: MIT
// The particles as the contact kernels read them: the store's arrays in place, and the packed
// window the vector distance test and gather read.
#pragma once

#include <granulartriax/core/types.hpp>
#include <granulartriax/material/material_table.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <type_traits>

namespace granulartriax::contact {

/// One particle as the contact kernels see it: what `p[j]` gives them, whether `p` is an array of
/// these (the unit tests) or store_particles (the simulation).
struct alignas(32) kernel_particle {
  vec3 position;          ///< [m]
  real radius;            ///< [m]
  vec3 velocity;          ///< [m/s]
  real inv_mass;          ///< 1/m [1/kg]
  vec3 angular_velocity;  ///< [rad/s]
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
      for (const real* a : {p.x, p.y, p.z, p.r, p.vx, p.vy, p.vz, p.im, p.wx, p.wy, p.wz})
        __builtin_prefetch(a + f);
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
  if constexpr (std::is_pointer_v<P> &&
                std::same_as<std::remove_cv_t<std::remove_pointer_t<P>>, kernel_particle>) {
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

}  // namespace granulartriax::contact
