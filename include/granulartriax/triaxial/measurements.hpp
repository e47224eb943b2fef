// SPDX-License-Identifier: MIT
// What the triaxial protocol measures: a record row, leaks through the membrane, the membrane's
// contacts with the grains and the radial force balance of its free particles (docs/pressure.md).
#pragma once

#include <granulartriax/bond/bond_list.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/io/contact_csv.hpp>
#include <granulartriax/simulation/contact_forces.hpp>
#include <granulartriax/simulation/diagnostics.hpp>
#include <granulartriax/storage/particle_store.hpp>
#include <granulartriax/triaxial/checkpoint_fields.hpp>
#include <granulartriax/triaxial/parameters.hpp>
#include <granulartriax/triaxial/recorder.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

namespace granulartriax::triaxial {

/// Distance of particle i from the vertical axis through (axis_x, axis_y) [m].
[[nodiscard]] inline real radial_distance(const storage::particle_store& s, std::size_t i, real axis_x,
                                          real axis_y) {
  return std::hypot(s.position.x[i] - axis_x, s.position.y[i] - axis_y);
}

/// The record row of the present state of `sim` at stage `at`, with the platen planes `bottom`
/// and `top`, the progress `s` (the references of the strains), the glass density [kg/m^3], the
/// applied pressure [Pa] and the specimen's cross-section `area` [m^2]; `platen_speed` [m/s]
/// gives the inertial number.
template <class Sim, class Bond>
[[nodiscard]] record_row measure_record(const Sim& sim, const basic_triaxial_params<Bond>& p,
                                        const protocol_progress& st, std::size_t bottom, std::size_t top,
                                        real glass_density, stage at, real platen_speed,
                                        real applied_pressure, real area) {
  record_row r;
  r.time = sim.time();
  r.at = at;
  r.step = sim.step_count();
  r.height = sim.plane(top).point.z() - sim.plane(bottom).point.z();
  r.stroke = at == stage::shear ? st.top0 - sim.plane(top).point.z() : 0;
  r.axial_strain = at == stage::shear ? r.stroke / st.shear_height : 0;
  r.top_force = sim.plane_load(top).force.z();
  r.bottom_force = -sim.plane_load(bottom).force.z();
  r.applied_pressure = applied_pressure;
  r.deviatoric_load = r.top_force - r.applied_pressure * area;
  r.deviatoric_stress = r.deviatoric_load / area;
  const auto& s = sim.particles();
  real rho_sum = 0;
  std::size_t membrane = 0, grains = 0;
  real net = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::uint32_t g = s.groups[i];
    if ((g & storage::group_membrane) && !(g & storage::group_fixed)) {
      rho_sum += radial_distance(s, i, p.specimen.centre_x, p.specimen.centre_y);
      ++membrane;
    } else if (g & storage::group_glass) {
      ++grains;
      net += s.force(i).norm();
    }
  }
  r.membrane_radius = membrane ? rho_sum / static_cast<real>(membrane) : 0;
  if (membrane) {
    // Against the stage's reference: the membrane as built (confine), the start of shearing
    // (shear). The first includes the membrane sinking into the surface voids of the specimen
    // (membrane penetration, as in a laboratory test), the second is the specimen's own.
    const real rin = r.membrane_radius - p.membrane_particle_radius;
    const real rin0 =
        (at == stage::shear ? st.shear_membrane_radius : st.membrane_radius0) - p.membrane_particle_radius;
    const real h0 = at == stage::shear ? st.shear_height : st.summary.initial_height;
    r.volumetric_strain = 1 - (rin * rin * r.height) / (rin0 * rin0 * h0);
  }
  r.kinetic_energy = granulartriax::simulation::kinetic_energy(s);
  if (platen_speed > 0)
    r.inertial_number =
        platen_speed / r.height * st.summary.mean_diameter * std::sqrt(glass_density / p.pressure);
  real contact_force = 0;
  std::size_t grain_contacts = 0, contacts_on_grains = 0;
  granulartriax::simulation::for_each_contact(sim, [&](const granulartriax::simulation::contact_view& c) {
    const bool gi = s.groups[c.i] & storage::group_glass, gj = s.groups[c.j] & storage::group_glass;
    if (gi && gj) ++grain_contacts;
    if (gi || gj) {
      contact_force += c.force.norm() * ((gi ? 1 : 0) + (gj ? 1 : 0));
      contacts_on_grains += (gi ? 1 : 0) + (gj ? 1 : 0);
    }
  });
  r.contacts = grain_contacts;
  r.coordination_number = grains ? 2 * static_cast<real>(grain_contacts) / static_cast<real>(grains) : 0;
  if (contacts_on_grains && grains && contact_force > 0)
    r.unbalanced_force_ratio =
        (net / static_cast<real>(grains)) / (contact_force / static_cast<real>(contacts_on_grains));
  return r;
}

/// Throws instability_error naming the grain when one has left the membrane (its centre beyond
/// the outermost membrane particle's centre) or the space between the platens `bottom` and
/// `top`. `who` starts the message.
template <class Sim>
void check_leaks(const Sim& sim, real axis_x, real axis_y, std::size_t bottom, std::size_t top,
                 const std::string& who) {
  const auto& s = sim.particles();
  real outer = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.groups[i] & storage::group_membrane) outer = std::max(outer, radial_distance(s, i, axis_x, axis_y));
  if (outer == 0) return;
  const real z0 = sim.plane(bottom).point.z(), z1 = sim.plane(top).point.z();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!(s.groups[i] & storage::group_glass)) continue;
    const real rho = radial_distance(s, i, axis_x, axis_y), z = s.position.z[i];
    if (rho > outer || z < z0 || z > z1)
      throw instability_error(
          who + ": grain " + std::to_string(s.id[i]) + " leaked out of the membrane at step " +
          std::to_string(sim.step_count()) + " (t = " + std::to_string(sim.time()) + " s): at " +
          std::to_string(1e3 * rho) + " mm from the axis, z = " + std::to_string(1e3 * z) +
          " mm; the membrane reaches " + std::to_string(1e3 * outer) + " mm, the platens " +
          std::to_string(1e3 * z0) + " and " + std::to_string(1e3 * z1) + " mm");
  }
}

/// The membrane-grain contacts now: id_i the membrane particle, force on it.
template <class Sim>
[[nodiscard]] io::contact_dump membrane_contacts(const Sim& sim) {
  io::contact_dump d;
  const auto& s = sim.particles();
  granulartriax::simulation::for_each_contact(sim, [&](const granulartriax::simulation::contact_view& c) {
    const bool mi = s.groups[c.i] & storage::group_membrane, mj = s.groups[c.j] & storage::group_membrane;
    if (mi == mj) return;
    d.id_i.push_back(mi ? s.id[c.i] : s.id[c.j]);
    d.id_j.push_back(mi ? s.id[c.j] : s.id[c.i]);
    d.point.push_back(c.point);
    d.force.push_back(mi ? c.force : vec3(-c.force));
  });
  return d;
}

/// The radial force balance of the free membrane now about the axis through (axis_x, axis_y),
/// with `confinement_inward` [N] the confinement policy's term. Uses the forces of the last
/// step: the bonds' as the bond list keeps them, the contacts re-evaluated on a copy of the
/// history.
template <class Sim>
[[nodiscard]] membrane_balance membrane_force_balance(const Sim& sim, const bond::bond_list& bonds,
                                                      real axis_x, real axis_y, real confinement_inward) {
  membrane_balance b;
  const auto& s = sim.particles();
  auto outward = [&](std::size_t i, const vec3& f) {  // radial component of f at particle i
    const real dx = s.position.x[i] - axis_x, dy = s.position.y[i] - axis_y, rho = std::hypot(dx, dy);
    return rho > 0 ? (f.x() * dx + f.y() * dy) / rho : 0;
  };
  auto is_free = [&](std::size_t i) {
    return (s.groups[i] & storage::group_membrane) && !(s.groups[i] & storage::group_fixed);
  };
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!(s.groups[i] & storage::group_membrane)) continue;
    ++(is_free(i) ? b.free_particles : b.ring_particles);
  }
  granulartriax::simulation::for_each_contact(sim, [&](const granulartriax::simulation::contact_view& c) {
    const bool mi = s.groups[c.i] & storage::group_membrane, mj = s.groups[c.j] & storage::group_membrane;
    if (mi && mj) {  // the membrane touching itself; c.force acts on i
      if (is_free(c.i)) b.self_contact_inward -= outward(c.i, c.force);
      if (is_free(c.j)) b.self_contact_inward += outward(c.j, c.force);
      return;
    }
    if (!mi && !mj) return;
    const std::size_t m = mi ? c.i : c.j;
    const real f = outward(m, mi ? c.force : vec3(-c.force));
    (is_free(m) ? b.contact_outward : b.ring_contact_outward) += f;
  });
  const index_t* bi = bonds.first_data();
  const index_t* bj = bonds.second_data();
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    const vec3 f = bonds.force(k);  // on i; j feels -f
    if (is_free(bi[k])) b.bond_inward -= outward(bi[k], f);
    if (is_free(bj[k])) b.bond_inward += outward(bj[k], f);
  }
  b.confinement_inward = confinement_inward;
  return b;
}

}  // namespace granulartriax::triaxial
