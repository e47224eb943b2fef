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

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iterator>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_set>
#include <utility>
#include <vector>

namespace granulartriax::io {

/// One row per particle, SI units. All vectors have size() entries; extra[c] has size() entries
/// for every c, and extra_names[c] names it.
struct snapshot {
  std::vector<particle_id> id;           ///< stable user id, unique within a snapshot
  std::vector<vec3> position;            ///< centre [m]
  std::vector<real> radius;              ///< [m], positive
  std::vector<std::int32_t> species;     ///< user label; 0 when the file has no species column
  std::vector<std::string> extra_names;  ///< other columns, passed through
  std::vector<std::vector<real>> extra;  ///< extra[c][row], finite values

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

/// The first repetition in `ids`, in order: the rows (first, second) of the earliest row whose id
/// an earlier row already has, or nothing when the ids are unique. A direct table when the ids
/// are dense (as 1..N), a sort of the row numbers otherwise; linear in memory either way.
[[nodiscard]] inline std::optional<std::pair<std::size_t, std::size_t>>
first_repeated(const std::vector<particle_id>& ids) {
  const std::size_t n = ids.size();
  if (n < 2) return std::nullopt;
  const auto [lo, hi] = std::minmax_element(ids.begin(), ids.end());
  const std::uint64_t span = static_cast<std::uint64_t>(*hi) - static_cast<std::uint64_t>(*lo);
  constexpr auto none = std::numeric_limits<std::uint32_t>::max();
  if (span < 2 * static_cast<std::uint64_t>(n) + 1024 && n < none) {
    std::vector<std::uint32_t> row_of(static_cast<std::size_t>(span) + 1, none);
    for (std::size_t i = 0; i < n; ++i) {
      auto& first = row_of[static_cast<std::size_t>(static_cast<std::uint64_t>(ids[i]) -
                                                    static_cast<std::uint64_t>(*lo))];
      if (first != none) return std::pair{std::size_t{first}, i};
      first = static_cast<std::uint32_t>(i);
    }
    return std::nullopt;
  }
  std::vector<std::size_t> rows(n);
  std::iota(rows.begin(), rows.end(), std::size_t{0});
  std::sort(rows.begin(), rows.end(),
            [&](std::size_t a, std::size_t b) { return ids[a] != ids[b] ? ids[a] < ids[b] : a < b; });
  std::optional<std::pair<std::size_t, std::size_t>> best;
  for (std::size_t k = 1; k < n; ++k)
    if (ids[rows[k]] == ids[rows[k - 1]] && (k < 2 || ids[rows[k - 2]] != ids[rows[k]]) &&
        (!best || rows[k] < best->second))
      best = std::pair{rows[k - 1], rows[k]};  // the group's first row and its second one
  return best;
}

/// Checks that `s` is a consistent snapshot that write_snapshot_csv can write and
/// read_snapshot_csv reads back unchanged: equal sizes, unique plain extra names that do not
/// repeat a particle-field column, unique ids, positive finite radii, finite values.
/// Throws config_error prefixed by `who` and naming the row and column at fault.
inline void validate_snapshot(const snapshot& s, const std::string& who) {
  const std::size_t n = s.size();
  auto fail = [&](const std::string& what) { throw config_error(who + ": " + what); };
  if (s.position.size() != n || s.radius.size() != n || s.species.size() != n)
    fail("inconsistent snapshot: " + std::to_string(n) + " ids, " + std::to_string(s.position.size()) +
         " positions, " + std::to_string(s.radius.size()) + " radii, " + std::to_string(s.species.size()) +
         " species");
  if (s.extra_names.size() != s.extra.size())
    fail("inconsistent snapshot: " + std::to_string(s.extra_names.size()) + " extra names but " +
         std::to_string(s.extra.size()) + " extra columns");
  std::unordered_set<std::string> names{"id", "x", "y", "z", "radius", "species"};
  for (std::size_t c = 0; c < s.extra.size(); ++c) {
    const std::string& name = s.extra_names[c];
    if (!is_plain_column_name(name))
      fail("extra column name '" + name +
           "' is empty, starts with '#', has surrounding blanks or contains ',', '\"' or a line break");
    if (!names.insert(name).second) fail("extra column name '" + name + "' repeats another column");
    if (s.extra[c].size() != n)
      fail("extra column '" + name + "' has " + std::to_string(s.extra[c].size()) + " values for " +
           std::to_string(n) + " particles");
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

}  // namespace detail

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
[[nodiscard]] inline snapshot read_snapshot_csv(const std::string& path, const column_mapping& columns = {}) {
  {
    const std::string* roles[] = {&columns.id, &columns.x,      &columns.y,
                                  &columns.z,  &columns.radius, &columns.species};
    for (std::size_t a = 0; a < std::size(roles); ++a) {
      if (a < 5 && roles[a]->empty())
        throw config_error("granulartriax::io::read_snapshot_csv: the column mapping leaves a "
                           "required field (id, x, y, z or radius) without a column name");
      for (std::size_t b = 0; b < a; ++b)
        if (!roles[a]->empty() && *roles[a] == *roles[b])
          throw config_error("granulartriax::io::read_snapshot_csv: the column mapping uses '" + *roles[a] +
                             "' for two fields");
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

  // Duplicate ids are found after the rows are read (a hash map of the ids cost more than the
  // rest of the reading at 10^6 rows), or, when a later row is at fault, before that error is
  // thrown, so that the first error in file order is the one reported, as a streaming check would.
  std::vector<std::size_t> line_of_row;  // 1-based line of each row read
  const auto throw_first_duplicate = [&] {
    if (const auto dup = detail::first_repeated(s.id))
      throw io_error(table.path(), line_of_row[dup->second], table.header()[c_id],
                     "duplicate id " + std::to_string(s.id[dup->second]) + " (first on line " +
                         std::to_string(line_of_row[dup->first]) + ")");
  };
  try {
    while (table.next()) {
      if (line_of_row.empty()) {
        // About as many rows as the file has bytes per first row; a guess (untouched capacity
        // costs no memory), not a limit.
        std::error_code ec;
        const auto bytes = std::filesystem::file_size(path, ec);
        const std::size_t rows = ec ? 0 : static_cast<std::size_t>(bytes / (table.row_bytes() + 1)) + 16;
        line_of_row.reserve(rows);
        s.id.reserve(rows);
        s.position.reserve(rows);
        s.radius.reserve(rows);
        s.species.reserve(rows);
        for (auto& column : s.extra) column.reserve(rows);
      }
      s.id.push_back(table.integer_at<particle_id>(c_id, "an integer id"));
      line_of_row.push_back(table.line());
      const vec3 x{table.real_at(c_x), table.real_at(c_y), table.real_at(c_z)};
      const real r = table.real_at(c_r);
      if (!(r > 0))
        throw table.error(c_r, "radius must be positive, got '" + printable_excerpt(table.field(c_r)) + "'");
      const auto species = c_species == n_cols
                               ? std::int32_t{0}
                               : table.integer_at<std::int32_t>(c_species, "a 32-bit integer species");
      s.position.push_back(x);
      s.radius.push_back(r);
      s.species.push_back(species);
      for (std::size_t e = 0; e < extra_cols.size(); ++e) s.extra[e].push_back(table.real_at(extra_cols[e]));
    }
  } catch (const io_error&) {
    throw_first_duplicate();  // an earlier duplicate id comes first
    throw;
  }
  throw_first_duplicate();
  return s;
}

/// Writes `s` as a snapshot CSV: the lines of `comment`, each prefixed by "# ", then the header
/// `id,x,y,z,radius,species,<extra names>`, then one row per particle with every real printed
/// with 17 significant digits ("%.17g"), so read_snapshot_csv gives back the same bits.
/// Throws config_error, before touching the file, when `s` is inconsistent or holds what the
/// reader would reject (see detail::validate_snapshot); io_error when the file cannot be written.
inline void write_snapshot_csv(const std::string& path, const snapshot& s, const std::string& comment = "") {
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

}  // namespace granulartriax::io
