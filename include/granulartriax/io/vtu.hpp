// SPDX-License-Identifier: MIT
// VTK XML UnstructuredGrid (.vtu, ASCII) output of particle snapshots, for ParaView.
#pragma once

#ifndef GRANULARTRIAX_IO_PUBLIC_HEADER
#define GRANULARTRIAX_IO_PUBLIC_HEADER
#endif
#include <granulartriax/io/detail/text.hpp>

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/io/snapshot_csv.hpp>

#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace granulartriax::io {

namespace detail {

/// `s` with the five XML special characters replaced by entities, for an attribute value.
[[nodiscard]] inline std::string xml_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
    case '&':
      out += "&amp;";
      break;
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '"':
      out += "&quot;";
      break;
    case '\'':
      out += "&apos;";
      break;
    default:
      out += c;
    }
  }
  return out;
}

/// Appends `<DataArray ...>` with `n` values given by `value(i)` and `per_line` per line.
template <class Append>
void append_data_array(std::string& out, std::string_view type, std::string_view name, int components,
                       std::size_t n, std::size_t per_line, Append&& value) {
  out += "        <DataArray type=\"";
  out += type;
  out += '"';
  if (!name.empty()) {
    out += " Name=\"";
    out += xml_escape(name);
    out += '"';
  }
  if (components != 1) out += " NumberOfComponents=\"" + std::to_string(components) + "\"";
  out += " format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) {
    out += (i % per_line == 0) ? "          " : " ";
    value(out, i);
    if (i % per_line == per_line - 1 || i + 1 == n) out += '\n';
  }
  out += "        </DataArray>\n";
}

}  // namespace detail

/// Point data beyond the snapshot's columns: `components` reals per particle, in particle order
/// (3: a vector, ParaView's glyphs and Warp By Vector; 9: a tensor, row by row, its Tensor Glyph).
struct vtu_point_field {
  std::string name;
  int components = 1;        ///< 1, 3 or 9
  std::vector<real> values;  ///< size() = particles x components, finite
};

/// Writes the particles of `s` as a VTK XML UnstructuredGrid (ASCII, format version 0.1): one
/// VTK_VERTEX cell per particle at its centre [m], and point data `id` (Int64), `radius` (Float64,
/// the active scalar, so a ParaView Glyph filter can scale spheres by it: use scale factor 2 with
/// a unit-diameter sphere source, or 1 with radius 1), `species` (Int32) and every extra column
/// (Float64) under its own name, then each of `fields`. Reals are printed with 17 significant digits.
/// Throws config_error, before touching the file, when `s` is inconsistent (see
/// detail::validate_snapshot) or a field has another size, other than 1, 3 or 9 components, or
/// a value that is not finite; io_error when the file cannot be written.
inline void write_particles_vtu(const std::string& path, const snapshot& s,
                                const std::vector<vtu_point_field>& fields = {}) {
  const std::string who = "granulartriax::io::write_particles_vtu: " + path;
  detail::validate_snapshot(s, who);
  const std::size_t n = s.size();
  for (const auto& f : fields) {
    if (f.components != 1 && f.components != 3 && f.components != 9)
      throw config_error(who + ": field " + f.name + " has " + std::to_string(f.components) +
                         " components (1, 3 or 9)");
    if (f.values.size() != n * static_cast<std::size_t>(f.components))
      throw config_error(who + ": field " + f.name + " has " + std::to_string(f.values.size()) +
                         " values for " + std::to_string(n) + " particles of " +
                         std::to_string(f.components) + " components");
    for (std::size_t k = 0; k < f.values.size(); ++k)
      if (!std::isfinite(f.values[k]))
        throw config_error(who + ": field " + f.name + ": value " + std::to_string(k) + " is not finite");
  }
  const std::string count = std::to_string(n);
  std::string out;
  out.reserve(512 + n * (4 * 25 + 30 + s.extra.size() * 25));
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  out += "  <UnstructuredGrid>\n";
  out += "    <Piece NumberOfPoints=\"" + count + "\" NumberOfCells=\"" + count + "\">\n";
  out += "      <PointData Scalars=\"radius\">\n";
  detail::append_data_array(out, "Int64", "id", 1, n, 8,
                            [&](std::string& o, std::size_t i) { detail::append_integer(o, s.id[i]); });
  detail::append_data_array(out, "Float64", "radius", 1, n, 6,
                            [&](std::string& o, std::size_t i) { detail::append_real(o, s.radius[i]); });
  detail::append_data_array(out, "Int32", "species", 1, n, 16,
                            [&](std::string& o, std::size_t i) { detail::append_integer(o, s.species[i]); });
  for (std::size_t c = 0; c < s.extra.size(); ++c)
    detail::append_data_array(out, "Float64", s.extra_names[c], 1, n, 6,
                              [&](std::string& o, std::size_t i) { detail::append_real(o, s.extra[c][i]); });
  for (const auto& f : fields) {
    const auto m = static_cast<std::size_t>(f.components);
    detail::append_data_array(out, "Float64", f.name, f.components, n, m == 1 ? 6 : 1,
                              [&](std::string& o, std::size_t i) {
                                for (std::size_t c = 0; c < m; ++c) {
                                  if (c > 0) o += ' ';
                                  detail::append_real(o, f.values[i * m + c]);
                                }
                              });
  }
  out += "      </PointData>\n";
  out += "      <Points>\n";
  detail::append_data_array(out, "Float64", "", 3, n, 2, [&](std::string& o, std::size_t i) {
    detail::append_real(o, s.position[i].x());
    o += ' ';
    detail::append_real(o, s.position[i].y());
    o += ' ';
    detail::append_real(o, s.position[i].z());
  });
  out += "      </Points>\n";
  out += "      <Cells>\n";
  detail::append_data_array(out, "Int64", "connectivity", 1, n, 16,
                            [](std::string& o, std::size_t i) { detail::append_integer(o, i); });
  detail::append_data_array(out, "Int64", "offsets", 1, n, 16,
                            [](std::string& o, std::size_t i) { detail::append_integer(o, i + 1); });
  detail::append_data_array(out, "UInt8", "types", 1, n, 32,
                            [](std::string& o, std::size_t) { o += '1'; });  // VTK_VERTEX
  out += "      </Cells>\n";
  out += "    </Piece>\n";
  out += "  </UnstructuredGrid>\n";
  out += "</VTKFile>\n";
  detail::write_file(path, out);
}

}  // namespace granulartriax::io
