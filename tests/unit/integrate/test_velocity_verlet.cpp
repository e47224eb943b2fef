// SPDX-License-Identifier: MIT
// Velocity Verlet: second order, and the rolling torque never reverses a spin.
#include <granulartriax/granulartriax.hpp>

#include "bitwise.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

using namespace granulartriax;

namespace {

/// A harmonic oscillator x'' = -w^2 x integrated to t = 1 with n steps; returns |x(1) - cos w|.
double oscillator_error(int n) {
  material::material_table t;
  t.add({"m", 1e9, 0.3, 1000});
  storage::particle_store s;
  s.add({.position = vec3(1, 0, 0), .radius = 0.1}, t);
  const double w = 2.0, dt = 1.0 / n, m = s.mass(0);
  integrate::velocity_verlet vv;
  s.force.set(0, vec3(-w * w * m * s.position.x[0], 0, 0));
  for (int k = 0; k < n; ++k) {
    vv.kick(s, 0.5 * dt);
    vv.drift(s, dt);
    s.force.set(0, vec3(-w * w * m * s.position.x[0], 0, 0));
    vv.kick(s, 0.5 * dt);
  }
  return std::abs(s.position.x[0] - std::cos(w));
}

}  // namespace

TEST_CASE("velocity verlet is second order", "[integrate]") {
  const double e1 = oscillator_error(100), e2 = oscillator_error(200), e4 = oscillator_error(400);
  CHECK(std::log2(e1 / e2) == Approx(2).margin(0.05));
  CHECK(std::log2(e2 / e4) == Approx(2).margin(0.05));
}

TEST_CASE("rolling torque slows a spin to zero and never reverses it", "[integrate][rolling]") {
  material::material_table t;
  t.add({"m", 1e9, 0.3, 1000});
  storage::particle_store s;
  s.add({.radius = 0.001, .angular_velocity = vec3(0, 0, 1.0)}, t);
  integrate::velocity_verlet vv;
  // A torque that would remove 0.4 rad/s per half step.
  s.rolling_torque[0] = 0.4 / (0.5 * 1.0 * s.inv_inertia[0]);
  vv.kick(s, 0.5);
  CHECK(s.angular_velocity.z[0] == Approx(0.6));
  vv.kick(s, 0.5);
  CHECK(s.angular_velocity.z[0] == Approx(0.2));
  vv.kick(s, 0.5);
  CHECK(s.angular_velocity.z[0] == 0.0);
  vv.kick(s, 0.5);
  CHECK(s.angular_velocity(0).norm() == 0.0);
}

TEST_CASE("the kicks and the drift equal the plain scalar loops (bit for bit without fused multiply-adds)",
          "[integrate]") {
  // Whatever the compiler makes of the integrator's loops (vector lanes), and however the
  // simulation cuts the store (threads' blocks, chunks of them), each particle must get the
  // arithmetic of the plain loop below, in its order. 5,003 particles (not a multiple of a
  // vector's lanes): fixed ones, spins of zero, no rolling torque, torques that slow a spin and
  // torques that stop it; spins of zero with no torque either (w = 0 in the lanes, 0 / 0 there),
  // and an infinite rolling torque on a zero inverse inertia (NaN, where max(0, x) must give 0).
  material::material_table t;
  t.add({"m", 1e9, 0.3, 2500});
  storage::particle_store s;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::size_t n = 5003;
  for (std::size_t i = 0; i < n; ++i) {
    storage::particle_init p;
    p.position = vec3(u(rng), u(rng), u(rng));
    p.radius = 1e-3 * (1.5 + u(rng));
    p.groups = i % 13 == 0 ? storage::group_fixed : storage::group_glass;
    p.velocity = vec3(u(rng), u(rng), u(rng));
    if (i % 7 != 0) p.angular_velocity = 100 * vec3(u(rng), u(rng), u(rng));
    s.add(p, t);
  }
  const double rolling[] = {0, 1e-8, 1e-6, 1e-4, 1.0};
  for (std::size_t i = 0; i < n; ++i) {
    s.force.set(i, 1e-2 * vec3(u(rng), u(rng), u(rng)));
    s.torque.set(i, i % 14 == 0 ? vec3::Zero() : vec3(1e-6 * vec3(u(rng), u(rng), u(rng))));
    s.rolling_torque[i] = rolling[i % 5];
    if (i % 11 == 3) {
      s.inv_inertia[i] = 0;
      s.rolling_torque[i] = std::numeric_limits<double>::infinity();
    }
  }
  storage::particle_store r = s;  // the reference, advanced by the plain loops
  const double h = 1.5e-7, dt = 3e-7;
  for (std::size_t i = 0; i < n; ++i) {
    if (r.groups[i] & storage::group_fixed) continue;
    const double k = h * r.inv_mass[i];
    r.velocity.x[i] = r.velocity.x[i] + k * r.force.x[i];
    r.velocity.y[i] = r.velocity.y[i] + k * r.force.y[i];
    r.velocity.z[i] = r.velocity.z[i] + k * r.force.z[i];
    double ax = r.angular_velocity.x[i] + h * r.torque.x[i] * r.inv_inertia[i];
    double ay = r.angular_velocity.y[i] + h * r.torque.y[i] * r.inv_inertia[i];
    double az = r.angular_velocity.z[i] + h * r.torque.z[i] * r.inv_inertia[i];
    if (r.rolling_torque[i] > 0) {
      const double w = std::sqrt(ax * ax + ay * ay + az * az);
      if (w > 0) {
        const double scale = std::max(0.0, w - h * r.rolling_torque[i] * r.inv_inertia[i]) / w;
        ax *= scale;
        ay *= scale;
        az *= scale;
      }
    }
    r.angular_velocity.set(i, vec3(ax, ay, az));
  }
  for (std::size_t i = 0; i < n; ++i) {
    r.position.x[i] += dt * r.velocity.x[i];
    r.position.y[i] += dt * r.velocity.y[i];
    r.position.z[i] += dt * r.velocity.z[i];
  }
  // The whole store at once; two blocks; ranges of 1,000 (the last one short) and of 7.
  // Each either from the store's forces or from columns apart from it (integrate::load_columns,
  // as simulation::run() kicks), whose element 0 is the range's first particle.
  static_assert(integrate::ColumnKickIntegrator<integrate::velocity_verlet>);
  for (const std::size_t piece : {n, (n + 1) / 2, std::size_t(1000), std::size_t(7)})
    for (const bool columns : {false, true}) {
      CAPTURE(piece, columns);
      storage::particle_store x = s;
      if (columns)  // the store's own forces must not be read
        for (std::size_t i = 0; i < n; ++i) {
          x.force.set(i, vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
          x.torque.set(i, vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
        }
      integrate::velocity_verlet vv;
      for (std::size_t b = 0; b < n; b += piece) {
        const std::size_t e = std::min(n, b + piece);
        if (columns) {
          std::vector<double> c[7];
          for (std::size_t i = b; i < e; ++i) {
            c[0].push_back(s.force.x[i]), c[1].push_back(s.force.y[i]), c[2].push_back(s.force.z[i]);
            c[3].push_back(s.torque.x[i]), c[4].push_back(s.torque.y[i]), c[5].push_back(s.torque.z[i]);
            c[6].push_back(s.rolling_torque[i]);
          }
          std::fill(x.rolling_torque.begin() + static_cast<std::ptrdiff_t>(b),
                    x.rolling_torque.begin() + static_cast<std::ptrdiff_t>(e),
                    std::numeric_limits<double>::quiet_NaN());
          vv.kick(
              x, h, b, e,
              {c[0].data(), c[1].data(), c[2].data(), c[3].data(), c[4].data(), c[5].data(), c[6].data()});
        } else {
          vv.kick(x, h, b, e);
        }
        vv.drift(x, dt, b, e);
      }
      // Without fused multiply-adds each particle gets the plain loop's bits. With them the
      // compiler fuses other products in the two (v + k f, w + h t/I, w - h T_r/I): each value is
      // then within a few roundings (2^-53) of the largest of its kind, 1e-14 of it.
      const auto f_fields = {&storage::particle_store::position, &storage::particle_store::velocity,
                             &storage::particle_store::angular_velocity};
      std::size_t stopped = 0, differ = 0;
      for (const auto f : f_fields) {
        double scale = 0;
        for (std::size_t i = 0; i < n; ++i) scale = std::max(scale, (r.*f)(i).cwiseAbs().maxCoeff());
        for (std::size_t i = 0; i < n; ++i)
          for (int c = 0; c < 3; ++c) {
            const double a = (x.*f)(i)[c], b = (r.*f)(i)[c];
            differ += test::bitwise ? std::bit_cast<std::uint64_t>(a) != std::bit_cast<std::uint64_t>(b)
                                    : !(std::abs(a - b) <= 1e-14 * scale);
          }
      }
      for (std::size_t i = 0; i < n; ++i)
        stopped +=
            s.rolling_torque[i] > 0 && x.angular_velocity(i).squaredNorm() == 0 && i % 7 != 0 && i % 11 != 3;
      CHECK(differ == 0);
      CHECK(stopped > 0);  // some spins were stopped by their torque, not only slowed
    }
}

TEST_CASE("time step helpers: Rayleigh steps of the paper's materials", "[integrate]") {
  // verification.md: glass 3 mm 1.525 us, glass 5 mm 2.541 us, membrane r 0.5 mm 5.68 us.
  CHECK(integrate::rayleigh_time_step(0.0015, 70e9, 0.22, 2500) == Approx(1.525e-6).epsilon(2e-3));
  CHECK(integrate::rayleigh_time_step(0.0025, 70e9, 0.22, 2500) == Approx(2.541e-6).epsilon(2e-3));
  CHECK(integrate::rayleigh_time_step(0.0005, 0.25e9, 0.25, 1100) == Approx(5.68e-6).epsilon(2e-3));
  // Chung & Ooi test 1 glass pair: t_c = 40.34 us.
  CHECK(integrate::hertz_contact_time(5.864e-3, 0.005, 2.5e10, 20) == Approx(40.34e-6).epsilon(2e-3));
}
