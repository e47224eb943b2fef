// SPDX-License-Identifier: MIT
// `granulartriax strain`: per-particle Green strain between two snapshots, and its statistics.
#include "analysis_commands.hpp"

#include <granulartriax/analysis/sample_statistics.hpp>
#include <granulartriax/analysis/species_histogram.hpp>
#include <granulartriax/analysis/tensor_component.hpp>
#include <granulartriax/io/vtu.hpp>
#include <granulartriax/strain/slice.hpp>
#include <granulartriax/strain/strain.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <ostream>
#include <set>
#include <string>
#include <vector>

namespace granulartriax::tool {

namespace {

/// The command line of `granulartriax strain`: the request, and the options that say what was given.
struct strain_options {
  strain_request r;
  std::int64_t reference_timestep = 0, current_timestep = 0;
  CLI::Option* reference_timestep_option = nullptr;
  CLI::Option* current_timestep_option = nullptr;

  [[nodiscard]] strain_request request() const {
    strain_request q = r;
    if (reference_timestep_option->count()) q.reference_timestep = reference_timestep;
    if (current_timestep_option->count()) q.current_timestep = current_timestep;
    return q;
  }
};

/// Drops the particles of the given species (membrane particles, say) from `s`.
io::snapshot without_species(io::snapshot s, const std::vector<std::int32_t>& drop) {
  if (drop.empty()) return s;
  io::snapshot out;
  out.extra_names = s.extra_names;
  out.extra.resize(s.extra.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (std::find(drop.begin(), drop.end(), s.species[i]) != drop.end()) continue;
    out.id.push_back(s.id[i]);
    out.position.push_back(s.position[i]);
    out.radius.push_back(s.radius[i]);
    out.species.push_back(s.species[i]);
    for (std::size_t c = 0; c < s.extra.size(); ++c) out.extra[c].push_back(s.extra[c][i]);
  }
  return out;
}

std::string summary_line(const analysis::sample_summary& s) {
  if (s.count == 0) return "no values";
  if (s.count < 2) return format("%.6g (one value, no standard error)", s.mean);
  return format("%.6g +- %.2g (sd %.4g)", s.mean, s.standard_error, s.standard_deviation);
}

std::vector<analysis::species_summary> print_statistics(std::ostream& out, const io::snapshot& ref,
                                                        const strain::particle_strain& e,
                                                        analysis::tensor_component c) {
  const std::vector<real> v = analysis::component_values(e.green, c);
  const auto by = analysis::summarise_by_species(v, ref.species, ref.radius);
  const std::string name = "E_" + std::string(analysis::name(c));
  out << "per-species statistics of " << name
      << " (mean +- standard error; particles without an estimate left out):\n";
  for (const auto& s : by) {
    out << format("  species %d: %zu particles (mean radius %.4g m), %zu with an estimate\n", s.species,
                  s.particles, s.mean_radius, s.particles - s.missing);
    out << "    signed    " << name << ": " << summary_line(s.signed_values) << "\n";
    out << "    magnitude |" << name << "|: " << summary_line(s.magnitudes) << "\n";
  }
  if (const auto d = analysis::small_minus_large(by)) {
    out << format("small (species %d) minus large (species %d):\n", d->small_species, d->large_species);
    out << format("    signed    %s: %.6g +- %.2g\n", name.c_str(), d->signed_values.value,
                  d->signed_values.standard_error);
    out << format("    magnitude |%s|: %.6g +- %.2g\n", name.c_str(), d->magnitudes.value,
                  d->magnitudes.standard_error);
  }
  return by;
}

void write_strain_csv(const strain_request& o, const strain::particle_strain& e,
                      const std::string& estimator_name, std::size_t flagged) {
  std::string text;
  text += "# granulartriax strain: Green strain E = 1/2 (F^T F - I) of " + o.current + " relative to " +
          o.reference + "\n";
  text += "# estimator " + estimator_name + ", weighting " + o.weighting + ", max aspect ratio " +
          format("%.17g", o.max_aspect_ratio) + "\n";
  if (flagged > 0)
    text += "# " + std::to_string(flagged) +
            " particles without an estimate (no kept Delaunay element) are not listed\n";
  text += "id,E_xx,E_yy,E_zz,E_xy,E_yz,E_zx,elements\n";
  text.reserve(text.size() + e.size() * 160);
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (!e.has_strain(i)) continue;
    text += std::to_string(e.id[i]);
    for (const auto c : analysis::all_tensor_components) {
      text += ',';
      append_real(text, analysis::component(e.green[i], c));
    }
    text += ',' + std::to_string(e.elements[i]) + '\n';
  }
  write_text_file(o.output, text);
}

/// The current configuration as ParaView reads it: every particle of the reference at its current
/// position, with point data `green_strain` (9 components, row by row; 0 without an estimate),
/// the component `c` alone, `elements` (0: no estimate) and `displacement` (3 components) [m].
void write_strain_vtu(const strain_request& o, const io::snapshot& ref, const std::vector<vec3>& current,
                      const strain::particle_strain& e, analysis::tensor_component c) {
  io::snapshot s;
  s.id = ref.id;
  s.position = current;
  s.radius = ref.radius;
  s.species = ref.species;
  const std::size_t n = e.size();
  io::vtu_point_field green{"green_strain", 9, std::vector<real>(9 * n, 0)};
  io::vtu_point_field displacement{"displacement", 3, std::vector<real>(3 * n)};
  s.extra_names = {"E_" + std::string(analysis::name(c)), "elements"};
  s.extra.assign(2, std::vector<real>(n, 0));
  for (std::size_t i = 0; i < n; ++i) {
    if (e.has_strain(i)) {
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) green.values[9 * i + 3 * r + k] = e.green[i](r, k);
      s.extra[0][i] = analysis::component(e.green[i], c);
    }
    s.extra[1][i] = e.elements[i];
    for (int d = 0; d < 3; ++d) displacement.values[3 * i + d] = current[i][d] - ref.position[i][d];
  }
  io::write_particles_vtu(o.vtu, s, {green, displacement});
}

void write_histogram(const strain_request& o, const io::snapshot& ref, const strain::particle_strain& e,
                     analysis::tensor_component c, std::ostream& out) {
  std::vector<real> v = analysis::component_values(e.green, c);
  if (o.histogram_of == "magnitude")
    for (auto& x : v) x = std::abs(x);
  real lo = 0, hi = 0;
  if (!o.histogram_range.empty()) {
    std::vector<real> r;
    parse_reals(o.histogram_range, 2, r);  // checked by the validator
    lo = r[0];
    hi = r[1];
  } else {
    const auto r = analysis::value_range(v);
    lo = r[0];
    hi = r[1];
    if (std::isnan(lo)) throw config_error("--histogram: no particle has a strain estimate");
    if (!(hi > lo)) {
      lo -= 0.5;
      hi += 0.5;
    }
  }
  const auto h = analysis::histogram_by_species(v, ref.species, lo, hi, o.histogram_bins);
  const std::string name = (o.histogram_of == "magnitude" ? "|E_" : "E_") + std::string(analysis::name(c)) +
                           (o.histogram_of == "magnitude" ? "|" : "");
  std::string text = "# granulartriax strain: histogram of " + name +
                     " per species, fraction = count / (particles of the species with an estimate)\n";
  for (std::size_t s = 0; s < h.species.size(); ++s)
    text += format("# species %d: %zu values, %zu below the range, %zu above, %zu without an estimate\n",
                   h.species[s], h.values[s], h.below[s], h.above[s], h.missing[s]);
  text += "bin_lo,bin_hi";
  for (const auto s : h.species) text += format(",count_%d", s);
  for (const auto s : h.species) text += format(",fraction_%d", s);
  text += '\n';
  for (std::size_t b = 0; b < h.bins; ++b) {
    append_real(text, h.bin_lo(b));
    text += ',';
    append_real(text, h.bin_hi(b));
    for (std::size_t s = 0; s < h.species.size(); ++s) text += ',' + std::to_string(h.counts[s][b]);
    for (std::size_t s = 0; s < h.species.size(); ++s) {
      text += ',';
      append_real(text, h.values[s] > 0 ? h.fraction(s, b) : 0.0);
    }
    text += '\n';
  }
  write_text_file(o.histogram, text);
  out << "histogram of " << name << " (" << h.bins << " bins on [" << format("%.6g", lo) << ", "
      << format("%.6g", hi) << "]) written to " << o.histogram << "\n";
}

void write_slice(const strain_request& o, const strain::delaunay_mesh& mesh, const strain::particle_strain& e,
                 analysis::tensor_component c, std::ostream& out) {
  const auto x = o.slice_grid.find('x');
  const auto nx = std::stoul(o.slice_grid.substr(0, x)), nz = std::stoul(o.slice_grid.substr(x + 1));
  const auto grid = strain::slice_through_axis(mesh, nx, nz);
  const auto s = strain::sample_slice(mesh, analysis::component_values(e.green, c), grid);
  const std::string name = "E_" + std::string(analysis::name(c));
  std::string text =
      "# granulartriax strain: " + name +
      " interpolated (barycentric, reference tetrahedra) on the plane y = " + format("%.17g", grid.y) +
      " m\n";
  text += format(
      "# grid %zu x %zu points on x in [%.17g, %.17g], z in [%.17g, %.17g]; %zu points outside every kept "
      "element are not listed\n",
      grid.nx, grid.nz, grid.x_min, grid.x_max, grid.z_min, grid.z_max, grid.size() - s.num_inside());
  text += "ix,iz,x,z," + name + "\n";
  for (std::size_t k = 0; k < grid.nz; ++k)
    for (std::size_t i = 0; i < grid.nx; ++i) {
      const std::size_t p = k * grid.nx + i;
      if (!s.inside(p)) continue;
      text += std::to_string(i) + ',' + std::to_string(k) + ',';
      append_real(text, grid.x(i));
      text += ',';
      append_real(text, grid.z(k));
      text += ',';
      append_real(text, s.value[p]);
      text += '\n';
    }
  write_text_file(o.slice, text);
  out << "slice of " << name << " on y = " << format("%.6g", grid.y) << " m (" << s.num_inside() << " of "
      << grid.size() << " grid points inside the mesh) written to " << o.slice << "\n";
}

}  // namespace

strain_outcome run_strain(const strain_request& o, std::ostream& out) {
  refuse_overlapping_files(
      {{"--reference", o.reference}, {"--current", o.current}},
      {{"--output", o.output}, {"--histogram", o.histogram}, {"--slice", o.slice}, {"--vtu", o.vtu}});
  const auto component = *analysis::parse_tensor_component(o.component);
  const std::int64_t* ref_step = o.reference_timestep ? &*o.reference_timestep : nullptr;
  const std::int64_t* cur_step = o.current_timestep ? &*o.current_timestep : nullptr;
  const io::snapshot ref =
      without_species(read_particles(o.reference, o.input, false, ref_step), o.exclude_species);
  const io::snapshot cur =
      without_species(read_particles(o.current, o.input, true, cur_step), o.exclude_species);
  if (!o.exclude_species.empty()) out << "left out the particles of species";
  for (const auto s : o.exclude_species) out << ' ' << s;
  if (!o.exclude_species.empty()) out << ": " << ref.size() << " particles remain in the reference\n";

  std::optional<strain::delaunay_mesh> mesh;
  try {
    mesh.emplace(ref.id, ref.position, strain::mesh_options{.max_aspect_ratio = o.max_aspect_ratio});
  } catch (const config_error& e) {
    throw config_error(o.reference + ": " + e.what());
  }
  std::vector<vec3> x;
  try {
    x = mesh->match(cur.id, cur.position);
  } catch (const config_error& e) {
    throw config_error(o.current + " against " + o.reference + ": " + e.what());
  }
  const auto weight =
      o.weighting == "volume" ? strain::element_weight::volume : strain::element_weight::unweighted;
  strain::particle_strain e;
  std::string estimator_name;
  if (o.estimator == "gradient-average") {
    const strain::gradient_average est{weight};
    e = est.estimate(*mesh, x);
    estimator_name = std::string(strain::gradient_average::name);
  } else {
    const strain::element_average est{weight};
    e = est.estimate(*mesh, x);
    estimator_name = std::string(strain::element_average::name);
  }
  // A result is right or absent: an overflowing strain (positions near the largest double) is
  // refused before any file is written.
  for (std::size_t i = 0; i < e.size(); ++i)
    if (e.has_strain(i) && !e.green[i].allFinite())
      throw config_error(
          format("%s against %s: the strain of particle %lld is not finite: its neighbourhood's "
                 "positions overflow double precision",
                 o.current.c_str(), o.reference.c_str(), static_cast<long long>(e.id[i])));
  const std::size_t flagged = e.num_flagged();
  write_strain_csv(o, e, estimator_name, flagged);

  out << "estimator: " << estimator_name
      << (o.estimator == "gradient-average" ? " (Green strain of the mean deformation gradient)"
                                            : " (mean of the element Green strains, the paper's)")
      << ", " << o.weighting << "\n";
  out << format("mesh: %zu particles, %zu Delaunay cells, %zu kept (aspect ratio R/3r <= %g), %zu dropped\n",
                mesh->num_nodes(), mesh->num_cells(), mesh->num_elements(), o.max_aspect_ratio,
                mesh->num_dropped());
  out << format("strain of %zu particles written to %s", e.size() - flagged, o.output.c_str());
  if (flagged > 0)
    out << format("; %zu particles without an estimate (no kept element) are not listed", flagged);
  out << "\n";
  const auto by_species = print_statistics(out, ref, e, component);
  if (!o.histogram.empty()) write_histogram(o, ref, e, component, out);
  if (!o.slice.empty()) write_slice(o, *mesh, e, component, out);
  if (!o.vtu.empty()) {
    write_strain_vtu(o, ref, x, e, component);
    out << "particles with their strain and displacement written to " << o.vtu << "\n";
  }
  return {estimator_name, e.size(), flagged, by_species};
}

command add_strain_command(CLI::App& parent) {
  auto o = std::make_shared<strain_options>();
  CLI::App* app = parent.add_subcommand(
      "strain",
      "Per-particle Green strain between two configurations (Delaunay mesh), with per-species statistics");
  app->footer(
      "Computes E = 1/2 (F^T F - I) of CURRENT relative to REFERENCE on the Delaunay mesh of the reference "
      "centres, "
      "particles matched by id (docs/strain.md). Writes one row per particle with an estimate, "
      "id,E_xx,E_yy,E_zz,E_xy,E_yz,E_zx,elements (elements = kept tetrahedra averaged); particles without an "
      "estimate (no kept element) are left out, and their number is printed and written in a comment line. "
      "Prints "
      "the estimator used and the per-species mean +- standard error of --component, signed and magnitude, "
      "and "
      "small minus large (docs/statistics.md). Exit status 0 on success, 1 for a bad file, 2 for a bad "
      "command "
      "line.");
  app->add_option("--reference", o->r.reference, "Reference configuration (snapshot CSV or dump)")
      ->required();
  app->add_option("--current", o->r.current, "Current configuration")->required();
  app->add_option("--output", o->r.output, "Output CSV of the per-particle strain")->required();
  app->add_option(
         "--max-aspect-ratio", o->r.max_aspect_ratio,
         "Drop reference tetrahedra whose aspect ratio R/(3r) exceeds this (1 = regular; the paper used 5)")
      ->check(CLI::Range(1.0, std::numeric_limits<double>::max()))
      ->capture_default_str();
  app->add_option(
         "--estimator", o->r.estimator,
         "element-average (mean of element Green strains, the paper's) or gradient-average (Green strain of "
         "the mean deformation gradient, less biased by non-affine motion)")
      ->check(CLI::IsMember({"element-average", "gradient-average"}))
      ->capture_default_str();
  app->add_option("--weighting", o->r.weighting,
                  "Element weights in the per-particle average: unweighted or volume")
      ->check(CLI::IsMember({"unweighted", "volume"}))
      ->capture_default_str();
  add_input_options(*app, o->r.input);
  o->reference_timestep_option = app->add_option(
      "--reference-timestep", o->reference_timestep,
      "With --format liggghts: the frame of the reference dump to use (default: its first frame)");
  o->current_timestep_option = app->add_option(
      "--current-timestep", o->current_timestep,
      "With --format liggghts: the frame of the current dump to use (default: its last frame)");
  app->add_option(
         "--exclude-species", o->r.exclude_species,
         "Leave the particles of these species out of the mesh (e.g. the membrane's), comma-separated")
      ->delimiter(',');
  app->add_option("--component", o->r.component, "Strain component of the statistics, histogram and slice")
      ->check(CLI::Validator(
          [](std::string& s) {
            return analysis::parse_tensor_component(s) ? std::string{} : "not one of xx, yy, zz, xy, yz, zx";
          },
          "xx|yy|zz|xy|yz|zx"))
      ->capture_default_str();
  app->add_option("--histogram", o->r.histogram,
                  "Also write a per-species histogram of the component to this CSV");
  app->add_option("--bins", o->r.histogram_bins, "Histogram bins")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app->add_option("--histogram-of", o->r.histogram_of, "Histogram of signed values or of magnitudes")
      ->check(CLI::IsMember({"signed", "magnitude"}))
      ->capture_default_str();
  app->add_option("--range", o->r.histogram_range, "Histogram range LO,HI (default: the range of the values)")
      ->check(reals_validator(2, "LO,HI"));
  app->add_option(
      "--slice", o->r.slice,
      "Also write the component on the y-normal plane through the axis (middle of the reference bounding "
      "box), interpolated in the reference tetrahedra, to this CSV");
  app->add_option("--vtu", o->r.vtu,
                  "Also write the current particles with their Green strain tensor (green_strain, 9 "
                  "components), the component, the element count and the displacement from the reference "
                  "(3 components) to this VTU, for ParaView");
  app->add_option("--slice-grid", o->r.slice_grid, "Slice grid points NXxNZ")
      ->check(CLI::Validator(
          [](std::string& s) {
            const auto x = s.find('x');
            // Every point of the grid is sampled and held (tens of bytes each): at most 4 million.
            auto ok = [](const std::string& t) {
              return !t.empty() && t.size() < 6 && t.find_first_not_of("0123456789") == std::string::npos &&
                     std::stoul(t) >= 2 && std::stoul(t) <= 10000;
            };
            return x != std::string::npos && ok(s.substr(0, x)) && ok(s.substr(x + 1)) &&
                           std::stoul(s.substr(0, x)) * std::stoul(s.substr(x + 1)) <= 4000000
                       ? std::string{}
                       : "expected NXxNZ with NX, NZ in [2, 10000] and at most 4000000 points, e.g. 101x201";
          },
          "NXxNZ"))
      ->capture_default_str();
  return {app, [o](std::ostream& out) {
            const strain_request r = o->request();
            if (r.input.format != "liggghts" && (r.reference_timestep || r.current_timestep))
              throw usage_error("--reference-timestep and --current-timestep need --format liggghts");
            if (r.input.format == "liggghts" && !r.input.columns.empty())
              throw usage_error("--columns applies to --format csv only");
            (void)run_strain(r, out);
          }};
}

}  // namespace granulartriax::tool
