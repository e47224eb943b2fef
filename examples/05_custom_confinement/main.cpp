// SPDX-License-Identifier: MIT
// Example 05: a confinement policy of your own, plugged into the triaxial protocol. The policy
// puts the pressure P on the specimen's present lateral surface, 2 pi (R - r_m) h (R the mean
// radius of the free membrane particles, h the platen separation), shared equally among the free
// membrane particles and directed towards the axis. A tiny specimen is confined and sheared; the
// program then checks, from the simulation's own contact and bond forces, that the membrane is in
// radial equilibrium under what the policy says it applies, and that this equals P times the
// surface. Exit status 0 when both hold.
//   05_custom_confinement [OUTPUT_DIR]     (default: no files)
#include <granulartriax/confinement/concepts.hpp>
#include <granulartriax/triaxial/triaxial_protocol.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

using namespace granulartriax;

/// P on the specimen's present lateral surface, shared equally among the free membrane particles:
/// each gets F = ramp(t) P 2 pi (R - r_m) h / N towards the axis, so the forces add up to P times
/// the surface whatever the bulging (eq. 8 of the paper instead scales a fixed share with r_t/r0
/// and h/h0). A model of confinement::ConfinementPolicy: copy it and change the force law.
class surface_pressure {
public:
  /// No wall or particle to add: the force acts on the membrane as it is.
  template <class Sim>
  void prepare(Sim&, const confinement::confinement_frame&) {}

  /// Takes what the force law needs from the frame and registers the force hook. The hook points
  /// at this object, which the protocol holds as a member and never moves.
  template <class Sim>
  void install(Sim& sim, const confinement::confinement_frame& f) {
    m_pressure = f.pressure;
    m_ramp = f.ramp;
    m_particle_radius = f.particle_radius;
    m_axis_x = f.axis_x;
    m_axis_y = f.axis_y;
    m_bottom = f.bottom_platen;
    m_top = f.top_platen;
    sim.add_force_hook([this](Sim& s) { apply(s); }, "confinement");
  }

  template <class Sim>
  void after_steps(Sim&) {}
  static constexpr bool follows_every_step = false;
  /// The checkpoint's parameter text records this number: a checkpoint of another policy is
  /// refused.
  static constexpr int parameter_code = 100;

  /// The ramped pressure [Pa].
  template <class Sim>
  [[nodiscard]] real applied_pressure(const Sim& sim) const {
    return m_ramp(sim.time()) * m_pressure;
  }
  /// An imposed force holds P by construction.
  template <class Sim>
  [[nodiscard]] bool holds_pressure(const Sim&, real) const {
    return true;
  }
  /// The sum of the inward radial components of its forces now [N]: N F.
  template <class Sim>
  [[nodiscard]] real radial_inward_force(const Sim& sim) const {
    const share l = present_load(sim);
    return static_cast<real>(l.particles) * l.per_particle;
  }
  /// No state of its own: the force follows from the present positions.
  void save(binary_writer&) const {}
  void load(binary_reader&) {}

private:
  struct share {
    std::size_t particles = 0;  ///< N, the free membrane particles
    real per_particle = 0;      ///< F [N]
  };

  static bool is_free_membrane(std::uint32_t g) {
    return (g & storage::group_membrane) && !(g & storage::group_fixed);
  }
  [[nodiscard]] real radius_of(const storage::particle_store& s, std::size_t i) const {
    return std::hypot(s.position.x[i] - m_axis_x, s.position.y[i] - m_axis_y);
  }

  template <class Sim>
  [[nodiscard]] share present_load(const Sim& sim) const {
    const auto& s = sim.particles();
    share l;
    real radius_sum = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (is_free_membrane(s.groups[i])) {
        radius_sum += radius_of(s, i);
        ++l.particles;
      }
    if (l.particles == 0) return l;
    const real n = static_cast<real>(l.particles);
    const real surface_radius = radius_sum / n - m_particle_radius;
    const real height = sim.plane(m_top).point.z() - sim.plane(m_bottom).point.z();
    l.per_particle = applied_pressure(sim) * 2 * std::numbers::pi_v<real> * surface_radius * height / n;
    return l;
  }

  template <class Sim>
  void apply(Sim& sim) const {
    const share l = present_load(sim);
    if (l.per_particle == 0) return;
    auto& s = sim.particles();
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!is_free_membrane(s.groups[i])) continue;
      const real rho = radius_of(s, i);
      s.force.x[i] -= l.per_particle * (s.position.x[i] - m_axis_x) / rho;
      s.force.y[i] -= l.per_particle * (s.position.y[i] - m_axis_y) / rho;
    }
  }

  real m_pressure = 0;                    ///< P [Pa]
  confinement::linear_ramp m_ramp{0, 1};  ///< from the start of the confine stage
  real m_particle_radius = 0;             ///< r_m [m]
  real m_axis_x = 0, m_axis_y = 0;        ///< the specimen axis [m]
  std::size_t m_bottom = 0, m_top = 1;    ///< the platens among the simulation's planes
};

static_assert(confinement::ConfinementPolicy<surface_pressure>);

/// Prints the membrane's radial balance and checks it; returns whether both checks hold.
template <class Protocol>
bool check(const Protocol& t, const char* when) {
  const triaxial::record_row r = t.measure(
      t.current_stage() == triaxial::stage::done ? triaxial::stage::shear : triaxial::stage::confine, 0);
  const triaxial::membrane_balance b = t.membrane_force_balance();
  const real rm = t.params().membrane_particle_radius;
  const real surface = 2 * std::numbers::pi_v<real> * (r.membrane_radius - rm) * r.height;
  const real mean_pressure = b.confinement_inward / surface;
  // Radial equilibrium of the free membrane, from the contact and bond forces the simulation
  // computed: the grains push out what the policy, the bonds and the membrane's own contacts pull
  // in. Within 2 % of the policy's load (a quasi-static state; the residual is the membrane's
  // inertia).
  const real residual = std::abs(b.residual()) / b.confinement_inward;
  // The policy's law: its forces add up to P times the present surface (to rounding).
  const real law = std::abs(mean_pressure - r.applied_pressure) / r.applied_pressure;
  std::printf(
      "%s: grains push out %.4g N = policy %.4g N + bonds %.4g N + own contacts %.4g N (residual %.2g of "
      "the policy's); policy / surface = %.6g Pa, applied %.6g Pa\n",
      when, b.contact_outward, b.confinement_inward, b.bond_inward, b.self_contact_inward, residual,
      mean_pressure, r.applied_pressure);
  const bool ok = residual <= 0.02 && law <= 1e-9;
  if (!ok) std::printf("%s: FAILED (residual bound 0.02, law bound 1e-9, got %.3g)\n", when, law);
  return ok;
}

int main(int argc, char** argv) try {
  // The tiny specimen of the reliability tests: about 40 grains of 3 mm in a 10 mm mould, the
  // glass 100x softer, a 20 ms ramp, 0.4 mm of stroke at 240x the paper's rate.
  triaxial::triaxial_params p;
  p.specimen.mould_radius = 5e-3;
  p.specimen.amount = 12e-3;
  p.specimen.seed = 5;
  p.youngs_scale = 0.01;
  p.pour = {.energy_ratio = 1e-3, .min_time = 0.02, .max_time = 1.0, .check_every = 100};
  p.platen_settle = {.energy_ratio = 1e-3, .min_time = 0.005, .max_time = 1.0, .check_every = 100};
  p.pressure = 100e3;
  p.ramp_time = 0.02;
  p.hold_time = 0.005;
  p.max_hold_time = 0.5;
  p.equilibrium_ratio = 0.05;
  p.axial_tolerance = 0.05;
  p.rate_scale = 240;
  p.stroke = 0.4e-3;
  p.records_per_stage = 20;
  p.snapshot_strokes = {0, 0.4e-3};
  p.threads = 1;
  p.label = "custom confinement";
  if (argc > 1) p.output_dir = argv[1];

  triaxial::triaxial_protocol<surface_pressure> t(p);
  t.consolidate();
  t.build_membrane();
  std::printf("%zu grains, %zu membrane particles, h0 = %.2f mm\n", t.summary().grains,
              t.summary().membrane_particles, 1e3 * t.summary().initial_height);
  t.confine();
  bool ok = check(t, "confined");
  t.shear();
  ok = check(t, "sheared") && ok;
  std::printf("q at %.2f mm: %.1f kPa\n", 1e3 * t.rows().back().stroke,
              1e-3 * t.rows().back().deviatoric_stress);
  return ok ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "05_custom_confinement: %s\n", e.what());
  return 1;
}
