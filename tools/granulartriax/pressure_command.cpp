// SPDX-License-Identifier: MIT
// `granulartriax pressure`: membrane-pressure reconstruction (paper §3.4) and the radial force balance.
#include "analysis_commands.hpp"

#include <granulartriax/analysis/force_balance.hpp>
#include <granulartriax/analysis/membrane_contacts.hpp>
#include <granulartriax/analysis/membrane_pressure.hpp>
#include <granulartriax/io/contact_csv.hpp>
#include <granulartriax/io/quad_mesh_vtu.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

namespace granulartriax::tool {

namespace {

/// The command line of `granulartriax pressure`: the request, and the options that say what was given.
struct pressure_options {
  pressure_request r;
  std::int32_t membrane_species = 0;
  std::int64_t timestep = 0, contact_timestep = 0;
  real confinement_force = 0, bond_pull = 0, target_pressure = 0;
  CLI::Option *membrane_species_option = nullptr, *timestep_option = nullptr,
              *contact_timestep_option = nullptr, *confinement_option = nullptr, *bond_option = nullptr,
              *target_option = nullptr;

  [[nodiscard]] pressure_request request() const {
    pressure_request q = r;
    auto given = [](const CLI::Option* o) { return o->count() > 0; };
    if (given(membrane_species_option)) q.membrane_species = membrane_species;
    if (given(timestep_option)) q.timestep = timestep;
    if (given(contact_timestep_option)) q.contact_timestep = contact_timestep;
    if (given(confinement_option)) q.confinement_force = confinement_force;
    if (given(bond_option)) q.bond_pull = bond_pull;
    if (given(target_option)) q.target_pressure = target_pressure;
    return q;
  }
};

void write_element_csv(const std::string& path, const analysis::membrane_pressure& m,
                       const std::string& comment) {
  std::string text = comment;
  text += "element,iz,jt,theta,z,radius,cx,cy,cz,sx,sy,sz,area,fx,fy,fz,contacts,pressure\n";
  const std::size_t n = m.theta_bins;
  for (std::size_t e = 0; e < m.num_elements(); ++e) {
    const auto& q = m.quad[e];
    vec3 c = vec3::Zero();
    real r = 0;
    for (const auto v : q) {
      c += m.node[v] / 4;
      r += m.node_radius[v] / 4;
    }
    text += std::to_string(e) + ',' + std::to_string(e / n) + ',' + std::to_string(e % n);
    for (const real v : {m.element_theta(e % n), m.element_z(e / n), r, c.x(), c.y(), c.z(),
                         m.area_vector[e].x(), m.area_vector[e].y(), m.area_vector[e].z(), m.area[e],
                         m.force[e].x(), m.force[e].y(), m.force[e].z()}) {
      text += ',';
      append_real(text, v);
    }
    text += ',' + std::to_string(m.contacts[e]) + ',';
    append_real(text, m.pressure[e]);
    text += '\n';
  }
  write_text_file(path, text);
}

void write_element_vtu(const std::string& path, const analysis::membrane_pressure& m) {
  const std::size_t ne = m.num_elements();
  std::vector<io::vtu_array> cells{{"pressure", 1, m.pressure},
                                   {"area", 1, m.area},
                                   {"contacts", 1, {}},
                                   {"force", 3, {}},
                                   {"area_vector", 3, {}}};
  for (std::size_t e = 0; e < ne; ++e) {
    cells[2].values.push_back(static_cast<real>(m.contacts[e]));
    for (int a = 0; a < 3; ++a) {
      cells[3].values.push_back(m.force[e][a]);
      cells[4].values.push_back(m.area_vector[e][a]);
    }
  }
  std::vector<io::vtu_array> points{{"radius", 1, m.node_radius}, {"rectangle_contacts", 1, {}}};
  for (const auto c : m.node_contacts) points[1].values.push_back(static_cast<real>(c));
  io::write_quad_mesh_vtu(path, m.node, m.quad, cells, points);
}

/// Throws config_error, before any file is written, unless every number the mesh's files and
/// the summary hold is finite: a contact force of 1e308 N or an axis at 1e300 m overflows the
/// sums, and a CSV of NaN and infinities would pass for a result.
void require_finite(const analysis::membrane_pressure& m, const analysis::radial_force_balance& balance,
                    const pressure_request& o) {
  std::string what;
  for (std::size_t k = 0; k < m.num_elements() && what.empty(); ++k)
    if (!std::isfinite(m.pressure[k]) || !std::isfinite(m.area[k]) || !m.force[k].allFinite() ||
        !m.area_vector[k].allFinite())
      what = "element " + std::to_string(k);
  for (std::size_t k = 0; k < m.node.size() && what.empty(); ++k)
    if (!m.node[k].allFinite() || !std::isfinite(m.node_radius[k])) what = "node " + std::to_string(k);
  for (const real v : {m.mean_pressure, m.area_weighted_pressure, m.smooth_cylinder_pressure, m.mesh_area,
                       m.smooth_cylinder_area})
    if (what.empty() && !std::isfinite(v)) what = "the mean pressures";
  if (what.empty() && !std::isfinite(balance.contact_outward)) what = "the radial force on the membrane";
  if (!what.empty())
    throw config_error(o.contacts + " with " + o.snapshot + ": the reconstructed mesh is not finite (" +
                       what +
                       "): a contact force, a contact point or the axis (--axis) beyond what sums of doubles "
                       "hold; nothing written");
}

}  // namespace

pressure_outcome run_pressure(const pressure_request& o, std::ostream& out) {
  refuse_overlapping_files(
      {{"--snapshot", o.snapshot}, {"--contacts", o.contacts}},
      {{"--output (its .csv)", o.output + ".csv"}, {"--output (its .vtu)", o.output + ".vtu"}});
  const io::snapshot particles =
      read_particles(o.snapshot, o.input, true, o.timestep ? &*o.timestep : nullptr);
  const io::contact_dump dump =
      read_contacts(o.contacts, o.contact_format, o.contact_timestep ? &*o.contact_timestep : nullptr, out);

  std::int32_t species = o.membrane_species.value_or(0);
  if (o.membrane_species) {
    out << "membrane: species " << species << "\n";
  } else {
    try {
      species = analysis::outermost_species(particles);
    } catch (const config_error& e) {
      throw config_error(o.snapshot + ": " + e.what() + " (give --membrane-species)");
    }
    out << "membrane: species " << species
        << " (not given: the species lying farthest from the axis on average; use --membrane-species to "
           "choose)\n";
  }
  analysis::membrane_contacts mc;
  try {
    mc = analysis::select_membrane_contacts(dump, particles, species);
  } catch (const config_error& e) {
    throw config_error(o.snapshot + ": " + e.what());
  }
  out << format(
      "contacts: %zu in %s, %zu between the membrane and the specimen; left out: %zu membrane-membrane, %zu "
      "specimen-specimen, %zu with a body not in the snapshot (walls)\n",
      dump.size(), o.contacts.c_str(), mc.size(), mc.membrane_membrane, mc.specimen_specimen,
      mc.unknown_body);
  if (mc.size() == 0)
    throw config_error(o.contacts + ": no contact between the membrane (species " + std::to_string(species) +
                       ") and the specimen");

  analysis::membrane_pressure_options po;
  po.theta_bins = o.theta_bins;
  po.z_bins = o.z_bins;
  po.theta_origin = o.theta_origin;
  std::vector<real> v;
  if (!o.axis.empty()) {
    parse_reals(o.axis, 2, v);
    po.axis = {v[0], v[1]};
    out << format("axis: (%.6g, %.6g) m (given)\n", po.axis.x, po.axis.y);
  } else {
    po.axis = analysis::axis_of_species(particles, species);
    out << format("axis: (%.6g, %.6g) m (mean horizontal position of the membrane particles)\n", po.axis.x,
                  po.axis.y);
  }
  if (!o.z_range.empty()) {
    parse_reals(o.z_range, 2, v);
    po.z_min = v[0];
    po.z_max = v[1];
  }
  const auto m = analysis::reconstruct_membrane_pressure(mc.point, mc.force, po);
  const auto balance =
      analysis::make_radial_force_balance(mc.point, mc.force, po.axis, o.confinement_force, o.bond_pull);
  require_finite(m, balance, o);

  real p_min = m.pressure[0], p_max = m.pressure[0];
  for (const real p : m.pressure) {
    p_min = std::min(p_min, p);
    p_max = std::max(p_max, p);
  }
  const std::string comment = format(
      "# granulartriax pressure: membrane species %d of %s, contacts %s\n"
      "# tiling %zu (theta) x %zu (z) rectangles on z in [%.17g, %.17g] m about the axis (%.17g, %.17g) m; "
      "%zu x %zu elements\n"
      "# pressure = (sum of the contact forces on the membrane) . S / |S|^2, S the element's area vector "
      "(docs/pressure.md); mean %.17g Pa\n",
      species, o.snapshot.c_str(), o.contacts.c_str(), m.theta_bins, m.z_bins, m.z_min, m.z_max, po.axis.x,
      po.axis.y, m.z_bins - 1, m.theta_bins, m.mean_pressure);
  write_element_csv(o.output + ".csv", m, comment);
  write_element_vtu(o.output + ".vtu", m);

  out << format(
      "mesh: %zu x %zu rectangles on z in [%.6g, %.6g] m, %zu elements; %zu rectangles without a contact "
      "(radius interpolated)\n",
      m.theta_bins, m.z_bins, m.z_min, m.z_max, m.num_elements(), m.empty_rectangles);
  out << format(
      "contacts in elements: %zu; in the end half rows, outside the mesh: %zu; outside the height: %zu\n",
      m.contacts_in_elements, m.contacts_in_end_strips, m.contacts_out_of_range);
  const real per_element = static_cast<real>(m.contacts_in_elements) / static_cast<real>(m.num_elements());
  out << format("mean contacts per element: %.3g%s\n", per_element,
                per_element < 10
                    ? " (few: the element pressures are noisy, and a regular contact lattice can alias "
                      "with the tiling; consider fewer --theta-bins/--z-bins)"
                    : "");
  out << format("average pressure: %.6g Pa (mean over the elements; min %.6g, max %.6g)\n", m.mean_pressure,
                p_min, p_max);
  out << format("area-weighted pressure: %.6g Pa (mesh area %.6g m^2)\n", m.area_weighted_pressure,
                m.mesh_area);
  out << format(
      "for comparison, the same radial force over the smooth cylinder of the mean radius: %.6g Pa (area "
      "%.6g m^2)\n",
      m.smooth_cylinder_pressure, m.smooth_cylinder_area);
  if (o.target_pressure)
    out << format("against the target %.6g Pa: %+.2f %%\n", *o.target_pressure,
                  100 * (m.mean_pressure - *o.target_pressure) / *o.target_pressure);
  out << "radial force balance of the membrane (outward from the specimen against inward applied):\n";
  out << format("  contacts on the membrane, outward: %.8g N (all %zu membrane-specimen contacts)\n",
                balance.contact_outward, mc.size());
  if (balance.confinement_inward)
    out << format("  confinement, inward:               %.8g N\n", *balance.confinement_inward);
  else
    out << "  confinement, inward:               not given (--confinement-force)\n";
  if (balance.bond_inward)
    out << format("  bond pull, inward:                 %.8g N\n", *balance.bond_inward);
  else
    out << "  bond pull, inward:                 not given (--bond-pull)\n";
  if (const auto r = balance.residual()) {
    out << format("  residual (contacts - confinement - bonds): %.4g N", *r);
    if (const auto rr = balance.relative_residual())
      out << format(" (%+.2f %% of the applied inward force)", 100 * *rr);
    out << (balance.bond_inward ? "\n" : "; the bond pull is not given, so the residual includes it\n");
  }
  out << "per-element mesh written to " << o.output << ".csv and " << o.output << ".vtu\n";
  return {m, p_min, p_max, mc.size(), balance.contact_outward};
}

command add_pressure_command(CLI::App& parent) {
  auto o = std::make_shared<pressure_options>();
  CLI::App* app = parent.add_subcommand(
      "pressure",
      "Membrane-pressure reconstruction from membrane-specimen contacts, with the radial force balance");
  app->footer("Tiles the membrane with rectangles in (z, theta) at the mean radius of their "
              "membrane-specimen contact "
              "points, joins their centres into a quad mesh (periodic in theta), and divides each element's "
              "summed contact "
              "force on the membrane along its area vector by its area (paper 3.4, docs/pressure.md). Writes "
              "STEM.csv (one "
              "row per element) and STEM.vtu (ParaView), prints the average pressure and the radial force "
              "balance of the "
              "membrane. Exit status 0 on success, 1 for a bad file, 2 for a bad command line.");
  app->add_option(
         "--contacts", o->r.contacts,
         "Contact dump: CSV (id_i,id_j,cx,cy,cz,fx,fy,fz; force on body id_i) or, with --contact-format "
         "liggghts, a LIGGGHTS dump local of compute pair/gran/local")
      ->required();
  app->add_option("--snapshot", o->r.snapshot,
                  "Particle snapshot of the same instant, to tell membrane from specimen")
      ->required();
  app->add_option("--output", o->r.output, "Stem of the output files: STEM.csv and STEM.vtu")->required();
  add_input_options(*app, o->r.input);
  add_contact_input_options(*app, o->r.contact_format);
  o->contact_timestep_option = app->add_option(
      "--contact-timestep", o->contact_timestep,
      "With --contact-format liggghts: the frame of the contact dump (default: its last frame)");
  o->timestep_option =
      app->add_option("--timestep", o->timestep,
                      "With --format liggghts: the frame of the snapshot dump (default: its last frame)");
  o->membrane_species_option = app->add_option(
      "--membrane-species", o->membrane_species,
      "Species of the membrane particles (default: the species lying farthest from the axis)");
  app->add_option("--theta-bins", o->r.theta_bins, "Rectangles around the membrane (>= 3)")
      ->check(CLI::Range(3, 100000))
      ->capture_default_str();
  app->add_option("--z-bins", o->r.z_bins, "Rectangles along the axis (>= 2)")
      ->check(CLI::Range(2, 100000))
      ->capture_default_str();
  app->add_option("--axis", o->r.axis,
                  "Specimen axis X,Y [m] (default: mean horizontal position of the membrane particles)")
      ->check(reals_validator(2, "X,Y"));
  app->add_option("--z-range", o->r.z_range,
                  "Tiled height ZMIN,ZMAX [m] (default: the range of the contact points)")
      ->check(reals_validator(2, "ZMIN,ZMAX"));
  app->add_option("--theta-origin", o->r.theta_origin, "Azimuth of the first rectangle edge [rad]")
      ->capture_default_str();
  o->confinement_option = app->add_option(
      "--confinement-force", o->confinement_force,
      "Applied confinement force, sum of the inward radial components over the membrane particles [N]");
  o->bond_option =
      app->add_option("--bond-pull", o->bond_pull,
                      "Radial pull of the stretched bonds, sum of the inward radial components [N]");
  o->target_option = app->add_option("--target-pressure", o->target_pressure,
                                     "Target confinement pressure [Pa], to compare with");
  return {app, [o](std::ostream& out) {
            const pressure_request r = o->request();
            if (r.input.format != "liggghts" && r.timestep)
              throw usage_error("--timestep needs --format liggghts");
            if (r.input.format == "liggghts" && !r.input.columns.empty())
              throw usage_error("--columns applies to --format csv only");
            if (r.contact_format.format != "liggghts" &&
                (r.contact_timestep || !r.contact_format.compute.empty()))
              throw usage_error("--contact-timestep and --contact-compute need --contact-format liggghts");
            if (r.target_pressure && !(*r.target_pressure > 0))
              throw usage_error("--target-pressure must be positive");
            (void)run_pressure(r, out);
          }};
}

}  // namespace granulartriax::tool
