// SPDX-License-Identifier: MIT
// Contact dumps: one row per contact (ids of both bodies, contact point, force on the first body).
#pragma once

#ifndef GRANULARTRIAX_IO_PUBLIC_HEADER
#define GRANULARTRIAX_IO_PUBLIC_HEADER
#endif
#include <granulartriax/io/detail/csv_table.hpp>
#include <granulartriax/io/detail/text.hpp>

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <iterator>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace granulartriax::io {

/// One row per contact, SI units. The force is the one acting on body i (body j feels minus it).
/// Ids are particle ids; a writer that dumps wall contacts gives walls ids of its own choosing
/// (negative ones, say) and documents them.
struct contact_dump {
  std::vector<particle_id> id_i;         ///< first body
  std::vector<particle_id> id_j;         ///< second body, != id_i
  std::vector<vec3> point;               ///< contact point [m]
  std::vector<vec3> force;               ///< force on body i [N]
  std::vector<std::string> extra_names;  ///< other columns, passed through
  std::vector<std::vector<real>> extra;  ///< extra[c][row], finite values

  /// Number of contacts (rows).
  [[nodiscard]] std::size_t size() const { return id_i.size(); }
};

/// Which column holds each field of a contact, by name: for a contact CSV written by another tool
/// (EDEM exports, say) or a LIGGGHTS `dump local` ("c_cpgl[13]"). The defaults are this
/// library's contact CSV.
struct contact_columns {
  std::string id_i = "id_i", id_j = "id_j";
  std::array<std::string, 3> point{"cx", "cy", "cz"};  ///< contact point x, y, z [m]
  std::array<std::string, 3> force{"fx", "fy", "fz"};  ///< force on body id_i [N]
};

namespace detail {

/// Hash of an unordered pair of ids, for the duplicate-contact check.
struct unordered_pair_hash {
  std::size_t operator()(const std::pair<particle_id, particle_id>& p) const noexcept {
    const std::size_t a = std::hash<particle_id>{}(p.first), b = std::hash<particle_id>{}(p.second);
    return a ^ (b + 0x9e3779b97f4a7c15ull + (a << 6) + (a >> 2));
  }
};

/// The pair (i, j) with the smaller id first.
[[nodiscard]] inline std::pair<particle_id, particle_id> ordered(particle_id i, particle_id j) noexcept {
  return {std::min(i, j), std::max(i, j)};
}

/// Checks that `d` is consistent and holds only what read_contact_csv accepts. Throws
/// config_error prefixed by `who`.
inline void validate_contacts(const contact_dump& d, const std::string& who) {
  const std::size_t n = d.size();
  auto fail = [&](const std::string& what) { throw config_error(who + ": " + what); };
  if (d.id_j.size() != n || d.point.size() != n || d.force.size() != n)
    fail("inconsistent contact dump: " + std::to_string(n) + " id_i, " + std::to_string(d.id_j.size()) +
         " id_j, " + std::to_string(d.point.size()) + " points, " + std::to_string(d.force.size()) +
         " forces");
  if (d.extra_names.size() != d.extra.size())
    fail("inconsistent contact dump: " + std::to_string(d.extra_names.size()) + " extra names but " +
         std::to_string(d.extra.size()) + " extra columns");
  std::unordered_set<std::string> names{"id_i", "id_j", "cx", "cy", "cz", "fx", "fy", "fz"};
  for (std::size_t c = 0; c < d.extra.size(); ++c) {
    const std::string& name = d.extra_names[c];
    if (!is_plain_column_name(name))
      fail("extra column name '" + name +
           "' is empty, starts with '#', has surrounding blanks or contains ',', '\"' or a line break");
    if (!names.insert(name).second) fail("extra column name '" + name + "' repeats another column");
    if (d.extra[c].size() != n)
      fail("extra column '" + name + "' has " + std::to_string(d.extra[c].size()) + " values for " +
           std::to_string(n) + " contacts");
  }
  std::unordered_set<std::pair<particle_id, particle_id>, unordered_pair_hash> pairs;
  pairs.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::string row = "row " + std::to_string(k) + " (" + std::to_string(d.id_i[k]) + ", " +
                            std::to_string(d.id_j[k]) + ")";
    if (d.id_i[k] == d.id_j[k]) fail("column 'id_j': " + row + ": a body cannot touch itself");
    if (!pairs.insert(ordered(d.id_i[k], d.id_j[k])).second)
      fail("column 'id_j': " + row + ": the pair appears twice");
    if (!d.point[k].allFinite()) fail("column 'cx/cy/cz': " + row + ": non-finite contact point");
    if (!d.force[k].allFinite()) fail("column 'fx/fy/fz': " + row + ": non-finite force");
    for (std::size_t c = 0; c < d.extra.size(); ++c)
      if (!std::isfinite(d.extra[c][k]))
        fail("column '" + d.extra_names[c] + "': " + row + ": non-finite value");
  }
}

}  // namespace detail

/// Reads a contact dump CSV: header row with id_i,id_j,cx,cy,cz,fx,fy,fz required (any order),
/// other columns passed through into `extra`; '#' comment lines and blank lines are skipped.
/// Throws io_error naming the file, the 1-based line and the column for: a file that cannot be
/// read, an empty file, an empty or repeated column name, a missing required column, a row with
/// the wrong number of fields, a value that is not a number or not finite (ids must be integers),
/// a body in contact with itself, a pair of bodies that appears twice (in either order).
/// `columns` names the eight required columns when they are not the default ones.
[[nodiscard]] inline contact_dump read_contact_csv(const std::string& path,
                                                   const contact_columns& columns = {}) {
  const std::string required[] = {columns.id_i,     columns.id_j,     columns.point[0], columns.point[1],
                                  columns.point[2], columns.force[0], columns.force[1], columns.force[2]};
  std::string expected;
  for (const auto& r : required) expected += (expected.empty() ? "" : ",") + r;
  detail::csv_table table(path, expected);
  std::size_t col[8];
  for (std::size_t k = 0; k < 8; ++k) col[k] = table.require(required[k]);
  contact_dump d;
  std::vector<std::size_t> extra_cols;
  for (std::size_t c = 0; c < table.columns(); ++c)
    if (std::find(std::begin(col), std::end(col), c) == std::end(col)) {
      extra_cols.push_back(c);
      d.extra_names.push_back(table.header()[c]);
    }
  d.extra.resize(extra_cols.size());
  std::unordered_map<std::pair<particle_id, particle_id>, std::size_t, detail::unordered_pair_hash> line_of;
  while (table.next()) {
    const auto i = table.integer_at<particle_id>(col[0], "an integer id");
    const auto j = table.integer_at<particle_id>(col[1], "an integer id");
    if (i == j) throw table.error(col[1], "body " + std::to_string(i) + " in contact with itself");
    if (const auto [it, inserted] = line_of.emplace(detail::ordered(i, j), table.line()); !inserted)
      throw table.error(col[1], "contact between " + std::to_string(i) + " and " + std::to_string(j) +
                                    " appears twice (first on line " + std::to_string(it->second) + ")");
    d.id_i.push_back(i);
    d.id_j.push_back(j);
    d.point.push_back(vec3{table.real_at(col[2]), table.real_at(col[3]), table.real_at(col[4])});
    d.force.push_back(vec3{table.real_at(col[5]), table.real_at(col[6]), table.real_at(col[7])});
    for (std::size_t e = 0; e < extra_cols.size(); ++e) d.extra[e].push_back(table.real_at(extra_cols[e]));
  }
  return d;
}

/// Writes `d` as a contact dump CSV: the lines of `comment` prefixed by "# ", the header
/// `id_i,id_j,cx,cy,cz,fx,fy,fz,<extra names>`, one row per contact with reals printed to 17
/// significant digits (read back bit for bit). Throws config_error, before touching the file,
/// when `d` is inconsistent or holds what the reader rejects; io_error when the file cannot be
/// written.
inline void write_contact_csv(const std::string& path, const contact_dump& d,
                              const std::string& comment = "") {
  detail::validate_contacts(d, "granulartriax::io::write_contact_csv: " + path);
  std::string out;
  out.reserve(64 + d.size() * (8 * 25 + d.extra.size() * 25));
  detail::append_comment(out, comment);
  out += "id_i,id_j,cx,cy,cz,fx,fy,fz";
  for (const auto& name : d.extra_names) out += ',' + name;
  out += '\n';
  for (std::size_t k = 0; k < d.size(); ++k) {
    detail::append_integer(out, d.id_i[k]);
    out += ',';
    detail::append_integer(out, d.id_j[k]);
    for (const vec3* v : {&d.point[k], &d.force[k]})
      for (int a = 0; a < 3; ++a) {
        out += ',';
        detail::append_real(out, (*v)[a]);
      }
    for (const auto& column : d.extra) {
      out += ',';
      detail::append_real(out, column[k]);
    }
    out += '\n';
  }
  detail::write_file(path, out);
}

}  // namespace granulartriax::io
