// SPDX-License-Identifier: MIT
// LIGGGHTS / LAMMPS "dump custom" text files: a reader of every frame into snapshots, and a writer.
#pragma once

#ifndef GRANULARTRIAX_IO_PUBLIC_HEADER
#define GRANULARTRIAX_IO_PUBLIC_HEADER
#endif
#include <granulartriax/io/detail/text.hpp>

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/io/snapshot_csv.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace granulartriax::io {

/// The simulation box of a dump frame, as LAMMPS writes it.
struct dump_box {
  std::array<real, 3> lo{0, 0, 0};    ///< xlo, ylo, zlo [m] (the bounding-box values when triclinic)
  std::array<real, 3> hi{0, 0, 0};    ///< xhi, yhi, zhi [m]
  bool triclinic = false;             ///< true when tilt factors were given
  std::array<real, 3> tilt{0, 0, 0};  ///< xy, xz, yz [m] when triclinic
  std::string boundary = "pp pp pp";  ///< the boundary flags after BOX BOUNDS, e.g. "pp pp ff"
};

/// One frame (one timestep) of a dump.
struct dump_frame {
  std::int64_t timestep = 0;
  dump_box box;
  /// The atoms: id, x y z (or xu yu zu, or xs ys zs scaled by an orthogonal box), radius (or
  /// diameter / 2), type as species (0 when absent); every other column becomes an extra column
  /// named as in the dump (vx, fx, omegax, c_ke, f_force[1], ...).
  snapshot particles;
};

/// Reads every frame of a LIGGGHTS or LAMMPS `dump custom` text file (the `atom/vtk`, binary and
/// gzipped dumps are not read). A frame is
///
///     ITEM: TIMESTEP              (optionally preceded by ITEM: UNITS and ITEM: TIME)
///     <integer>
///     ITEM: NUMBER OF ATOMS
///     <N>
///     ITEM: BOX BOUNDS [xy xz yz] <flags>
///     <lo> <hi> [<tilt>]          three lines
///     ITEM: ATOMS <column names>
///     <N lines of blank-separated values>
///
/// Columns id, x/xu/xs, y/yu/ys, z/zu/zs and radius (or diameter) are required. Blank lines are
/// skipped. Throws io_error naming the file, the 1-based line and the item or column for: a file
/// that cannot be read, an empty file, an unexpected or unknown ITEM line, a value that is not a
/// number (or an integer where one is due) or not finite, a row with the wrong number of values,
/// fewer or more atom lines than NUMBER OF ATOMS, a missing required column, a repeated column
/// name, a duplicate id within a frame, a radius that is not positive, scaled coordinates in a
/// triclinic box.
[[nodiscard]] inline std::vector<dump_frame> read_liggghts_dump(const std::string& path) {
  detail::line_reader in(path);
  std::string line;
  std::vector<std::string_view> tokens;
  std::vector<dump_frame> frames;

  // Next non-blank line, or false at the end.
  auto next = [&]() {
    while (in.next(line))
      if (!detail::trim(line).empty()) return true;
    return false;
  };
  auto fail = [&](const std::string& column, const std::string& what) {
    return io_error(path, in.line_number(), column, what);
  };
  auto expect_line = [&](const std::string& item) {
    if (!next())
      throw io_error(path, in.line_number(), item, "file ends where a value of ITEM: " + item + " is due");
    detail::split_blanks(line, tokens);
  };
  auto as_integer = [&](std::string_view field, const std::string& column) {
    std::int64_t v = 0;
    if (const auto st = detail::parse_integer(field, v); st != detail::parse_status::ok)
      throw fail(column, detail::describe(st, field, "an integer"));
    return v;
  };
  auto as_real = [&](std::string_view field, const std::string& column) {
    real v = 0;
    if (const auto st = detail::parse_real(field, v); st != detail::parse_status::ok)
      throw fail(column, detail::describe(st, field, "a finite number"));
    return v;
  };
  auto item_of = [&](std::string_view t) -> std::string_view {
    t = detail::trim(t);
    return t.starts_with("ITEM:") ? detail::trim(t.substr(5)) : std::string_view{};
  };

  bool have_line = next();
  if (!have_line) throw io_error(path, 0, "", "empty file: no ITEM: TIMESTEP");
  while (have_line) {
    dump_frame frame;
    std::string_view item = item_of(line);
    while (item == "UNITS" || item == "TIME") {  // optional, written by dump_modify units/time yes
      const std::string name(item);
      expect_line(name);
      if (!next()) throw fail("", "file ends before ITEM: TIMESTEP");
      item = item_of(line);
    }
    if (item != "TIMESTEP")
      throw fail("", "expected 'ITEM: TIMESTEP' at the start of a frame, got '" +
                         printable_excerpt(detail::trim(line)) + "'");
    expect_line("TIMESTEP");
    if (tokens.size() != 1)
      throw fail("TIMESTEP", "expected one integer, got " + std::to_string(tokens.size()) + " values");
    frame.timestep = as_integer(tokens[0], "TIMESTEP");

    if (!next() || item_of(line) != "NUMBER OF ATOMS") throw fail("", "expected 'ITEM: NUMBER OF ATOMS'");
    expect_line("NUMBER OF ATOMS");
    if (tokens.size() != 1)
      throw fail("NUMBER OF ATOMS", "expected one integer, got " + std::to_string(tokens.size()) + " values");
    const std::int64_t count = as_integer(tokens[0], "NUMBER OF ATOMS");
    if (count < 0) throw fail("NUMBER OF ATOMS", "negative number of atoms " + std::to_string(count));

    if (!next() || !item_of(line).starts_with("BOX BOUNDS")) throw fail("", "expected 'ITEM: BOX BOUNDS'");
    {
      detail::split_blanks(item_of(line).substr(10), tokens);
      frame.box.triclinic = tokens.size() >= 3 && tokens[0] == "xy" && tokens[1] == "xz" && tokens[2] == "yz";
      std::string flags;
      for (std::size_t t = frame.box.triclinic ? 3 : 0; t < tokens.size(); ++t)
        flags += (flags.empty() ? "" : " ") + std::string(tokens[t]);
      if (!flags.empty()) frame.box.boundary = flags;
      const char* axis_names[] = {"BOX BOUNDS x", "BOX BOUNDS y", "BOX BOUNDS z"};
      for (int a = 0; a < 3; ++a) {
        expect_line("BOX BOUNDS");
        const std::size_t want = frame.box.triclinic ? 3 : 2;
        if (tokens.size() != want)
          throw fail(axis_names[a],
                     "expected " + std::to_string(want) + " values, got " + std::to_string(tokens.size()));
        frame.box.lo[a] = as_real(tokens[0], axis_names[a]);
        frame.box.hi[a] = as_real(tokens[1], axis_names[a]);
        if (frame.box.triclinic) frame.box.tilt[a] = as_real(tokens[2], axis_names[a]);
      }
    }

    if (!next() || !item_of(line).starts_with("ATOMS")) throw fail("", "expected 'ITEM: ATOMS <columns>'");
    const std::size_t header_line = in.line_number();
    std::vector<std::string> columns;
    detail::split_blanks(item_of(line).substr(5), tokens);
    for (const auto t : tokens) columns.emplace_back(t);
    for (std::size_t c = 0; c < columns.size(); ++c)
      for (std::size_t b = 0; b < c; ++b)
        if (columns[b] == columns[c]) throw fail(columns[c], "column name appears twice in ITEM: ATOMS");
    auto find = [&](std::initializer_list<const char*> names) {
      for (const char* n : names)
        for (std::size_t c = 0; c < columns.size(); ++c)
          if (columns[c] == n) return c;
      return columns.size();
    };
    const std::size_t nc = columns.size();
    const std::size_t c_id = find({"id"}), c_type = find({"type"}), c_r = find({"radius"}),
                      c_d = find({"diameter"});
    std::array<std::size_t, 3> c_x{find({"x", "xu"}), find({"y", "yu"}), find({"z", "zu"})};
    std::array<bool, 3> scaled{false, false, false};
    const char* scaled_names[] = {"xs", "ys", "zs"};
    const char* plain_names[] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a)
      if (c_x[a] == nc) {
        c_x[a] = find({scaled_names[a], a == 0 ? "xsu" : a == 1 ? "ysu" : "zsu"});
        scaled[a] = c_x[a] != nc;
        if (!scaled[a])
          throw io_error(path, header_line, plain_names[a],
                         "required column missing from ITEM: ATOMS (give " + std::string(plain_names[a]) +
                             ", " + plain_names[a] + "u or " + scaled_names[a] + ")");
        if (frame.box.triclinic)
          throw io_error(path, header_line, columns[c_x[a]],
                         "scaled coordinates in a triclinic box are not supported");
      }
    if (c_id == nc) throw io_error(path, header_line, "id", "required column missing from ITEM: ATOMS");
    const std::size_t c_size = c_r != nc ? c_r : c_d;
    if (c_size == nc)
      throw io_error(path, header_line, "radius",
                     "required column missing from ITEM: ATOMS (give radius or diameter)");
    std::vector<std::size_t> extra_cols;
    snapshot& s = frame.particles;
    for (std::size_t c = 0; c < nc; ++c)
      if (c != c_id && c != c_type && c != c_size && c != c_x[0] && c != c_x[1] && c != c_x[2]) {
        extra_cols.push_back(c);
        s.extra_names.push_back(columns[c]);
      }
    s.extra.resize(extra_cols.size());
    const auto n = static_cast<std::size_t>(count);
    // A corrupt count must not exhaust memory: at most 2^22 values reserved over all columns (a
    // 3.5 kB file with 700 columns and a count of 1e9 reserved 5.6 GB before this bound).
    const std::size_t guess = std::min<std::size_t>(n, (std::size_t{1} << 22) / (nc + 1));
    s.id.reserve(guess);
    s.position.reserve(guess);
    s.radius.reserve(guess);
    s.species.reserve(guess);
    for (auto& e : s.extra) e.reserve(guess);
    std::unordered_map<particle_id, std::size_t> line_of_id;
    line_of_id.reserve(guess);
    for (std::size_t k = 0; k < n; ++k) {
      if (!next())
        throw io_error(path, in.line_number(), "",
                       "file ends after " + std::to_string(k) + " of the " + std::to_string(n) +
                           " atom lines of timestep " + std::to_string(frame.timestep));
      detail::split_blanks(line, tokens);
      if (!tokens.empty() && tokens[0] == "ITEM:")
        throw fail("", "ITEM line after " + std::to_string(k) + " of the " + std::to_string(n) +
                           " atom lines of timestep " + std::to_string(frame.timestep));
      if (tokens.size() != nc) {
        if (tokens.size() < nc)
          throw fail(columns[tokens.size()], std::to_string(tokens.size()) + " values but ITEM: ATOMS has " +
                                                 std::to_string(nc) +
                                                 " columns: this and later columns are missing");
        throw fail("", std::to_string(tokens.size()) + " values but ITEM: ATOMS has " + std::to_string(nc) +
                           " columns");
      }
      const particle_id id = as_integer(tokens[c_id], "id");
      if (const auto [it, inserted] = line_of_id.emplace(id, in.line_number()); !inserted)
        throw fail("id", "duplicate id " + std::to_string(id) + " in timestep " +
                             std::to_string(frame.timestep) + " (first on line " +
                             std::to_string(it->second) + ")");
      vec3 x;
      for (int a = 0; a < 3; ++a) {
        x[a] = as_real(tokens[c_x[a]], columns[c_x[a]]);
        if (scaled[a]) {
          x[a] = frame.box.lo[a] + x[a] * (frame.box.hi[a] - frame.box.lo[a]);
          if (!std::isfinite(x[a]))  // finite scaled value, finite box, but not a finite position
            throw fail(columns[c_x[a]], "'" + printable_excerpt(tokens[c_x[a]]) +
                                            "' scaled by the box gives a position that is not finite");
        }
      }
      real r = as_real(tokens[c_size], columns[c_size]);
      if (c_size == c_d) r /= 2;
      if (!(r > 0))
        throw fail(columns[c_size], "must be positive, got '" + printable_excerpt(tokens[c_size]) + "'");
      std::int32_t species = 0;
      if (c_type != nc) {
        const std::int64_t t = as_integer(tokens[c_type], "type");
        if (t < std::numeric_limits<std::int32_t>::min() || t > std::numeric_limits<std::int32_t>::max())
          throw fail("type", "type " + std::to_string(t) + " does not fit a 32-bit species");
        species = static_cast<std::int32_t>(t);
      }
      s.id.push_back(id);
      s.position.push_back(x);
      s.radius.push_back(r);
      s.species.push_back(species);
      for (std::size_t e = 0; e < extra_cols.size(); ++e)
        s.extra[e].push_back(as_real(tokens[extra_cols[e]], columns[extra_cols[e]]));
    }
    have_line = next();
    if (have_line && item_of(line).empty())
      throw fail("", "more atom lines than NUMBER OF ATOMS (" + std::to_string(n) + ") in timestep " +
                         std::to_string(frame.timestep));
    frames.push_back(std::move(frame));
  }
  return frames;
}

/// The box of `s`: its bounding box of spheres (centre +- radius), non-periodic flags "ff ff ff".
[[nodiscard]] inline dump_box bounding_box(const snapshot& s) {
  dump_box b;
  b.boundary = "ff ff ff";
  if (s.size() == 0) return b;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = std::numeric_limits<real>::infinity();
    b.hi[a] = -std::numeric_limits<real>::infinity();
  }
  for (std::size_t i = 0; i < s.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = std::min(b.lo[a], s.position[i][a] - s.radius[i]);
      b.hi[a] = std::max(b.hi[a], s.position[i][a] + s.radius[i]);
    }
  return b;
}

/// Appends `frame` to the text of a dump custom file, with columns
/// `id type x y z radius <extra names>`; reals with 17 significant digits.
/// Throws config_error when the snapshot is inconsistent or an extra name contains a blank.
inline void append_liggghts_frame(std::string& out, const dump_frame& frame, const std::string& who) {
  const snapshot& s = frame.particles;
  detail::validate_snapshot(s, who);
  for (const auto& name : s.extra_names)
    if (name.find_first_of(" \t") != std::string::npos || name == "type" || name.starts_with("ITEM"))
      throw config_error(who + ": extra column name '" + name + "' cannot be written to a dump");
  out += "ITEM: TIMESTEP\n";
  detail::append_integer(out, frame.timestep);
  out += "\nITEM: NUMBER OF ATOMS\n";
  detail::append_integer(out, s.size());
  out += "\nITEM: BOX BOUNDS ";
  if (frame.box.triclinic) out += "xy xz yz ";
  out += frame.box.boundary + "\n";
  for (int a = 0; a < 3; ++a) {
    detail::append_real(out, frame.box.lo[a]);
    out += ' ';
    detail::append_real(out, frame.box.hi[a]);
    if (frame.box.triclinic) {
      out += ' ';
      detail::append_real(out, frame.box.tilt[a]);
    }
    out += '\n';
  }
  out += "ITEM: ATOMS id type x y z radius";
  for (const auto& name : s.extra_names) out += ' ' + name;
  out += '\n';
  for (std::size_t i = 0; i < s.size(); ++i) {
    detail::append_integer(out, s.id[i]);
    out += ' ';
    detail::append_integer(out, s.species[i]);
    for (int a = 0; a < 3; ++a) {
      out += ' ';
      detail::append_real(out, s.position[i][a]);
    }
    out += ' ';
    detail::append_real(out, s.radius[i]);
    for (const auto& column : s.extra) {
      out += ' ';
      detail::append_real(out, column[i]);
    }
    out += '\n';
  }
}

/// Writes `frames` as a LIGGGHTS / LAMMPS dump custom text file that read_liggghts_dump (and
/// LAMMPS tools such as the LIGGGHTS ParaView reader) read back; species are written as `type`.
/// Throws config_error, before touching the file, on an inconsistent snapshot; io_error when the
/// file cannot be written.
inline void write_liggghts_dump(const std::string& path, const std::vector<dump_frame>& frames) {
  std::string out;
  for (const auto& f : frames)
    append_liggghts_frame(out, f, "granulartriax::io::write_liggghts_dump: " + path);
  detail::write_file(path, out);
}

}  // namespace granulartriax::io
