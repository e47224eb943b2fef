// SPDX-License-Identifier: MIT
// Particle snapshots: the in-memory table and its CSV form (header row, id,x,y,z,radius required).
#pragma once

#ifndef GRANULARTRIAX_IO_PUBLIC_HEADER
#define GRANULARTRIAX_IO_PUBLIC_HEADER
#endif
#include <granulartriax/io/detail/csv_table.hpp>
#include <granulartriax/io/detail/text.hpp>

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace granulartriax::io {

/// One row per particle, SI units. All vectors have size() entries; extra[c] has size() entries
/// for every c, and extra_names[c] names it.
struct snapshot {
  std::vector<particle_id> id;                    ///< stable user id, unique within a snapshot
  std::vector<vec3> position;                     ///< centre [m]
  std::vector<real> radius;                       ///< [m], positive
  std::vector<std::int32_t> species;              ///< user label; 0 when the file has no species column
  std::vector<std::string> extra_names;           ///< other columns, passed through
  std::vector<std::vector<real>> extra;           ///< extra[c][row], finite values

  /// Number of particles (rows).
  [[nodiscard]] std::size_t size() const { return id.size(); }

  /// Index of the extra column named `name`, or extra_names.size() when there is none.
  [[nodiscard]] std::size_t find_extra(std::string_view name) const {
    for (std::size_t c = 0; c < extra_names.size(); ++c)
      if (extra_names[c] == name) return c;
    return extra_names.size();
  }
};

/// Names of the columns that hold the particle fields, so that CSVs written by other tools (with,
/// say, `pos_x` or `ID`) can be read. An empty `species` means: do not look for a species column.
struct column_mapping {
  std::string id = "id", x = "x", y = "y", z = "z", radius = "radius", species = "species";
};

namespace detail {

/// Checks that `s` is a consistent snapshot that write_snapshot_csv can write and
/// read_snapshot_csv reads back unchanged: equal sizes, unique plain extra names that do not
/// repeat a particle-field column, unique ids, positive finite radii, finite values.
/// Throws config_error prefixed by `who` and naming the row and column at fault.
inline void validate_snapshot(const snapshot& s, const std::string& who) {
  const std::size_t n = s.size();
  auto fail = [&](const std::string& what) { throw config_error(who + ": " + what); };
  if (s.position.size() != n || s.radius.size() != n || s.species.size() != n)
    fail("inconsistent snapshot: " + std::to_string(n) + " ids, " +
         std::to_string(s.position.size()) + " positions, " + std::to_string(s.radius.size()) +
         " radii, " + std::to_string(s.species.size()) + " species");
  if (s.extra_names.size() != s.extra.size())
    fail("inconsistent snapshot: " + std::to_string(s.extra_names.size()) + " extra names but " +
         std::to_string(s.extra.size()) + " extra columns");
  std::unordered_set<std::string> names{"id", "x", "y", "z", "radius", "species"};
  for (std::size_t c = 0; c < s.extra.size(); ++c) {
    const std::string& name = s.extra_names[c];
    if (!is_plain_column_name(name))
      fail("extra column name '" + name +
           "' is empty, starts with '#', has surrounding blanks or contains ',', '\"' or a line break");
    if (!names.insert(name).second)
      fail("extra column name '" + name + "' repeats another column");
    if (s.extra[c].size() != n)
      fail("extra column '" + name + "' has " + std::to_string(s.extra[c].size()) +
           " values for " + std::to_string(n) + " particles");
  }
  std::unordered_set<particle_id> ids;
  ids.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string row = "row " + std::to_string(i) + " (id " + std::to_string(s.id[i]) + ")";
    if (!ids.insert(s.id[i]).second) fail("column 'id': " + row + ": duplicate id");
    if (!s.position[i].allFinite()) fail("column 'x/y/z': " + row + ": non-finite position");
    if (!(s.radius[i] > 0) || !std::isfinite(s.radius[i]))
      fail("column 'radius': " + row + ": radius must be positive and finite, got " +
           std::to_string(s.radius[i]));
    for (std::size_t c = 0; c < s.extra.size(); ++c)
      if (!std::isfinite(s.extra[c][i]))
        fail("column '" + s.extra_names[c] + "': " + row + ": non-finite value");
  }
}

} // namespace detail

/// Reads a particle snapshot CSV. The first line that is neither blank nor a comment ('#' as the
/// first non-blank character) is the header; each later such line is one particle. Columns
/// `columns.id,x,y,z,radius` are required, `columns.species` is optional (0 when absent), every
/// other column is passed through into `extra` in file order. Fields are trimmed of blanks.
///
/// Throws io_error naming the file, the 1-based line and the column for: a file that cannot be
/// read, an empty file (no header), an empty or repeated column name, a missing required column,
/// a row with the wrong number of fields, a value that is not a number or not finite (ids and
/// species must be integers), a duplicate id, a radius that is not positive.
/// Throws config_error when `columns` names the same column for two fields.
[[nodiscard]] inline snapshot read_snapshot_csv(const std::string& path,
                                                const column_mapping& columns = {}) {
  {
    const std::string* roles[] = {&columns.id, &columns.x, &columns.y, &columns.z, &columns.radius,
                                  &columns.species};
    for (std::size_t a = 0; a < std::size(roles); ++a) {
      if (a < 5 && roles[a]->empty())
        throw config_error("granulartriax::io::read_snapshot_csv: the column mapping leaves a "
                           "required field (id, x, y, z or radius) without a column name");
      for (std::size_t b = 0; b < a; ++b)
        if (!roles[a]->empty() && *roles[a] == *roles[b])
          throw config_error("granulartriax::io::read_snapshot_csv: the column mapping uses '" +
                             *roles[a] + "' for two fields");
    }
  }

  detail::csv_table table(path, columns.id + "," + columns.x + "," + columns.y + "," + columns.z + "," +
                                    columns.radius);
  const std::size_t n_cols = table.columns();
  const std::size_t c_id = table.require(columns.id), c_x = table.require(columns.x),
                    c_y = table.require(columns.y), c_z = table.require(columns.z),
                    c_r = table.require(columns.radius);
  const std::size_t c_species = columns.species.empty() ? n_cols : table.find(columns.species);

  snapshot s;
  std::vector<std::size_t> extra_cols;
  for (std::size_t c = 0; c < n_cols; ++c)
    if (c != c_id && c != c_x && c != c_y && c != c_z && c != c_r && c != c_species) {
      extra_cols.push_back(c);
      s.extra_names.push_back(table.header()[c]);
    }
  s.extra.resize(extra_cols.size());

  std::unordered_map<particle_id, std::size_t> line_of_id;
  while (table.next()) {
    const auto id = table.integer_at<particle_id>(c_id, "an integer id");
    if (const auto [it, inserted] = line_of_id.emplace(id, table.line()); !inserted)
      throw table.error(c_id, "duplicate id " + std::to_string(id) + " (first on line " +
                                  std::to_string(it->second) + ")");
    const vec3 x{table.real_at(c_x), table.real_at(c_y), table.real_at(c_z)};
    const real r = table.real_at(c_r);
    if (!(r > 0))
      throw table.error(c_r, "radius must be positive, got '" + std::string(table.field(c_r)) + "'");
    const auto species =
        c_species == n_cols ? std::int32_t{0} : table.integer_at<std::int32_t>(c_species, "a 32-bit integer species");
    s.id.push_back(id);
    s.position.push_back(x);
    s.radius.push_back(r);
    s.species.push_back(species);
    for (std::size_t e = 0; e < extra_cols.size(); ++e) s.extra[e].push_back(table.real_at(extra_cols[e]));
  }
  return s;
}

/// Writes `s` as a snapshot CSV: the lines of `comment`, each prefixed by "# ", then the header
/// `id,x,y,z,radius,species,<extra names>`, then one row per particle with every real printed
/// with 17 significant digits ("%.17g"), so read_snapshot_csv gives back the same bits.
/// Throws config_error, before touching the file, when `s` is inconsistent or holds what the
/// reader would reject (see detail::validate_snapshot); io_error when the file cannot be written.
inline void write_snapshot_csv(const std::string& path, const snapshot& s,
                               const std::string& comment = "") {
  detail::validate_snapshot(s, "granulartriax::io::write_snapshot_csv: " + path);
  std::string out;
  out.reserve(64 + s.size() * (6 * 25 + s.extra.size() * 25));
  detail::append_comment(out, comment);
  out += "id,x,y,z,radius,species";
  for (const auto& name : s.extra_names) out += ',' + name;
  out += '\n';
  for (std::size_t i = 0; i < s.size(); ++i) {
    detail::append_integer(out, s.id[i]);
    for (int k = 0; k < 3; ++k) {
      out += ',';
      detail::append_real(out, s.position[i][k]);
    }
    out += ',';
    detail::append_real(out, s.radius[i]);
    out += ',';
    detail::append_integer(out, s.species[i]);
    for (const auto& column : s.extra) {
      out += ',';
      detail::append_real(out, column[i]);
    }
    out += '\n';
  }
  detail::write_file(path, out);
}

/// The snapshot of a particle store, in store order: id, position, radius, species, and the
/// velocity [m/s] as the extra columns vx, vy, vz.
[[nodiscard]] inline snapshot snapshot_of(const storage::particle_store& store) {
  const std::size_t n = store.size();
  snapshot s;
  s.id.assign(store.id.begin(), store.id.end());
  s.position.reserve(n);
  for (std::size_t i = 0; i < n; ++i) s.position.push_back(store.position(i));
  s.radius.assign(store.radius.begin(), store.radius.end());
  s.species.assign(store.species.begin(), store.species.end());
  s.extra_names = {"vx", "vy", "vz"};
  s.extra.resize(3);
  s.extra[0].assign(store.velocity.x.begin(), store.velocity.x.end());
  s.extra[1].assign(store.velocity.y.begin(), store.velocity.y.end());
  s.extra[2].assign(store.velocity.z.begin(), store.velocity.z.end());
  return s;
}

} // namespace granulartriax::io
