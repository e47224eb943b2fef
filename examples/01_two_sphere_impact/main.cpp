// SPDX-License-Identifier: MIT
// Example 01: two of the paper's 3 mm glass beads collide head on. Prints the measured peak
// force, peak overlap, contact time and restitution beside the analytic Hertz values.
#include <granulartriax/granulartriax.hpp>

#include <cmath>
#include <cstdio>

using namespace granulartriax;

namespace {

struct impact {
  double peak_force = 0, peak_overlap = 0, contact_time = 0, restitution = 0;
};

/// Runs the collision with the given contact law; `e` is the glass-glass restitution.
template <class Policies>
impact collide(double speed, double e) {
  material::material_table table;
  const auto glass = table.add({"glass", 70e9, 0.22, 2500});
  table.set_pair(glass, glass, {e, 0.5, 0.01});
  const double r = 0.0015;
  simulation::simulation<Policies> sim(table, {.time_step = 2e-9, .gravity = vec3::Zero()});
  // Just apart, approaching at `speed` in total.
  sim.add_particle({.position = vec3(-r - 1e-7, 0, 0),
                    .radius = r,
                    .material = glass,
                    .velocity = vec3(0.5 * speed, 0, 0)});
  sim.add_particle({.position = vec3(r + 1e-7, 0, 0),
                    .radius = r,
                    .material = glass,
                    .velocity = vec3(-0.5 * speed, 0, 0)});
  impact out;
  bool touched = false;
  double t_start = 0;
  const auto& p = sim.particles();
  for (int s = 0; s < 1000000; ++s) {
    sim.step();
    const double overlap = 2 * r - (p.position(1) - p.position(0)).norm();
    if (overlap > 0) {
      if (!touched) t_start = sim.time();
      touched = true;
      out.peak_overlap = std::max(out.peak_overlap, overlap);
      out.peak_force = std::max(out.peak_force, p.force(0).norm());
    } else if (touched) {
      out.contact_time = sim.time() - t_start;
      break;
    }
  }
  out.restitution = (p.velocity.x[1] - p.velocity.x[0]) / speed;
  return out;
}

struct elastic : simulation::default_policies {
  using contact_law = contact::contact_model<contact::hertz, contact::no_damping, contact::mindlin_no_slip,
                                             contact::constant_torque_rolling>;
};

}  // namespace

int main() {
  const double speed = 1.0;  // relative approach speed [m/s]
  // Analytic Hertz impact (verification.md): E*, R*, m* of two equal glass beads.
  const double estar = 1 / (2 * (1 - 0.22 * 0.22) / 70e9), rstar = 0.00075;
  const double mstar = 0.5 * 2500 * 4.0 / 3.0 * 3.141592653589793 * std::pow(0.0015, 3);
  const double dmax = std::pow(15 * mstar * speed * speed / (16 * estar * std::sqrt(rstar)), 0.4);
  const double fmax = 4.0 / 3.0 * estar * std::sqrt(rstar) * std::pow(dmax, 1.5);
  const double tc = integrate::hertz_contact_time(mstar, rstar, estar, speed);

  const impact el = collide<elastic>(speed, 1.0);
  std::printf("Two 3 mm glass beads, head on at %.2f m/s (E = 70 GPa, nu = 0.22)\n\n", speed);
  std::printf("%-22s %14s %14s %9s\n", "undamped Hertz", "measured", "analytic", "error");
  std::printf("%-22s %14.5g %14.5g %8.3f%%\n", "peak force [N]", el.peak_force, fmax,
              100 * (el.peak_force / fmax - 1));
  std::printf("%-22s %14.5g %14.5g %8.3f%%\n", "peak overlap [m]", el.peak_overlap, dmax,
              100 * (el.peak_overlap / dmax - 1));
  std::printf("%-22s %14.5g %14.5g %8.3f%%\n", "contact time [s]", el.contact_time, tc,
              100 * (el.contact_time / tc - 1));
  std::printf("%-22s %14.5g %14.5g\n\n", "restitution [-]", el.restitution, 1.0);

  std::printf("%-22s %14s %14s\n", "with damping (eq. 3)", "measured e", "input e");
  for (double e : {0.3, 0.5, 0.7, 0.9}) {
    const impact d = collide<simulation::default_policies>(speed, e);
    std::printf("%-22s %14.5f %14.5f\n", "", d.restitution, e);
  }
  return 0;
}
