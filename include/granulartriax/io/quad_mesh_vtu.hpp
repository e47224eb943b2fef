// SPDX-License-Identifier: MIT
// VTK XML UnstructuredGrid (.vtu, ASCII) output of a quadrilateral surface mesh with cell data.
#pragma once

#ifndef GRANULARTRIAX_IO_PUBLIC_HEADER
#define GRANULARTRIAX_IO_PUBLIC_HEADER
#endif
#include <granulartriax/io/detail/text.hpp>

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/io/vtu.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <unordered_set>
#include <vector>

namespace granulartriax::io {

/// A named data array of a VTU file: `components` values per cell (or point), cell after cell.
struct vtu_array {
  std::string name;            ///< array name shown in ParaView, unique among the cell (point) arrays
  std::size_t components = 1;  ///< 1 for a scalar, 3 for a vector
  std::vector<real> values;    ///< components * (number of cells or points) finite values
};

namespace detail {

/// Checks the arrays of one kind (`kind` = "cell" or "point") against `count` entities.
inline void validate_vtu_arrays(std::span<const vtu_array> arrays, std::size_t count, const std::string& kind,
                                const std::string& who) {
  std::unordered_set<std::string> names;
  for (const auto& a : arrays) {
    if (a.name.empty()) throw config_error(who + ": a " + kind + " data array has no name");
    if (!names.insert(a.name).second)
      throw config_error(who + ": " + kind + " data array '" + a.name + "' appears twice");
    if (a.components == 0)
      throw config_error(who + ": " + kind + " data array '" + a.name + "' has 0 components");
    if (a.values.size() != a.components * count)
      throw config_error(who + ": " + kind + " data array '" + a.name + "' has " +
                         std::to_string(a.values.size()) + " values for " + std::to_string(count) + " " +
                         kind + "s of " + std::to_string(a.components) + " components");
    for (std::size_t k = 0; k < a.values.size(); ++k)
      if (!std::isfinite(a.values[k]))
        throw config_error(who + ": " + kind + " data array '" + a.name + "': value " + std::to_string(k) +
                           " is not finite");
  }
}

/// Appends the arrays of one kind as DataArray elements.
inline void append_vtu_arrays(std::string& out, std::span<const vtu_array> arrays, std::size_t count) {
  for (const auto& a : arrays) {
    const auto nc = static_cast<int>(a.components);
    detail::append_data_array(out, "Float64", a.name, nc, count, a.components == 1 ? 6 : 2,
                              [&](std::string& o, std::size_t i) {
                                for (std::size_t c = 0; c < a.components; ++c) {
                                  if (c > 0) o += ' ';
                                  detail::append_real(o, a.values[i * a.components + c]);
                                }
                              });
  }
}

}  // namespace detail

/// Writes a quadrilateral mesh as a VTK XML UnstructuredGrid (ASCII, format version 0.1):
/// `points` [m], one VTK_QUAD cell per entry of `quads` (four indices into points, in order
/// around the quad: the right-hand rule gives the normal), and Float64 cell and point data
/// arrays. Reals are printed with 17 significant digits. With `cell_data` scalar arrays the first
/// one is the active cell scalar. Throws config_error, before touching the file, when a point
/// or value is not finite, an index is out of range, or an array is malformed or repeats a
/// name; io_error when the file cannot be written.
inline void write_quad_mesh_vtu(const std::string& path, std::span<const vec3> points,
                                std::span<const std::array<index_t, 4>> quads,
                                std::span<const vtu_array> cell_data = {},
                                std::span<const vtu_array> point_data = {}) {
  const std::string who = "granulartriax::io::write_quad_mesh_vtu: " + path;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite()) throw config_error(who + ": point " + std::to_string(i) + " is not finite");
  for (std::size_t c = 0; c < quads.size(); ++c)
    for (const index_t v : quads[c])
      if (v >= points.size())
        throw config_error(who + ": quad " + std::to_string(c) + " refers to point " + std::to_string(v) +
                           " of " + std::to_string(points.size()));
  detail::validate_vtu_arrays(cell_data, quads.size(), "cell", who);
  detail::validate_vtu_arrays(point_data, points.size(), "point", who);

  const std::size_t np = points.size(), nc = quads.size();
  std::string out;
  out.reserve(512 + np * 80 + nc * (40 + 25 * (cell_data.size() + 2)));
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  out += "  <UnstructuredGrid>\n";
  out += "    <Piece NumberOfPoints=\"" + std::to_string(np) + "\" NumberOfCells=\"" + std::to_string(nc) +
         "\">\n";
  out += "      <PointData>\n";
  detail::append_vtu_arrays(out, point_data, np);
  out += "      </PointData>\n";
  out += "      <CellData";
  for (const auto& a : cell_data)
    if (a.components == 1) {
      out += " Scalars=\"" + detail::xml_escape(a.name) + "\"";
      break;
    }
  out += ">\n";
  detail::append_vtu_arrays(out, cell_data, nc);
  out += "      </CellData>\n";
  out += "      <Points>\n";
  detail::append_data_array(out, "Float64", "", 3, np, 2, [&](std::string& o, std::size_t i) {
    detail::append_real(o, points[i].x());
    o += ' ';
    detail::append_real(o, points[i].y());
    o += ' ';
    detail::append_real(o, points[i].z());
  });
  out += "      </Points>\n";
  out += "      <Cells>\n";
  detail::append_data_array(out, "Int64", "connectivity", 1, 4 * nc, 16, [&](std::string& o, std::size_t i) {
    detail::append_integer(o, quads[i / 4][i % 4]);
  });
  detail::append_data_array(out, "Int64", "offsets", 1, nc, 16,
                            [](std::string& o, std::size_t i) { detail::append_integer(o, 4 * (i + 1)); });
  detail::append_data_array(out, "UInt8", "types", 1, nc, 32,
                            [](std::string& o, std::size_t) { o += '9'; });  // VTK_QUAD
  out += "      </Cells>\n";
  out += "    </Piece>\n";
  out += "  </UnstructuredGrid>\n";
  out += "</VTKFile>\n";
  detail::write_file(path, out);
}

}  // namespace granulartriax::io
