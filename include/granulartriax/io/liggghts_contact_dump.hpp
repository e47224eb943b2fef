// SPDX-License-Identifier: MIT
// LIGGGHTS "dump local" files of `compute pair/gran/local`: contacts (ids, contact point, force)
// of every frame, so that membrane-pressure reconstruction runs on a LIGGGHTS simulation.
#pragma once

#ifndef GRANULARTRIAX_IO_PUBLIC_HEADER
#define GRANULARTRIAX_IO_PUBLIC_HEADER
#endif
#include <granulartriax/io/contact_csv.hpp>
#include <granulartriax/io/detail/text.hpp>

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace granulartriax::io {

/// Width of each keyword of LIGGGHTS 3.8's `compute pair/gran/local`, in the fixed order in which
/// it writes them whatever the order on the command line (checked against LIGGGHTS 3.8: see
/// tests/unit/io/test_liggghts_contact_dump.cpp). `history` and `heatFlux` are left out: their
/// width depends on the pair style; give the columns by name (contact_columns) then.
inline constexpr std::array<std::pair<std::string_view, std::size_t>, 10> pair_gran_local_layout{
    {{"pos", 6},
     {"vel", 6},
     {"id", 3},
     {"force", 3},
     {"force_normal", 3},
     {"force_tangential", 3},
     {"torque", 3},
     {"contactArea", 1},
     {"delta", 1},
     {"contactPoint", 3}}};

/// The columns of `c_<compute>[k]` for a `compute <compute> all pair/gran/local <keywords>`
/// (keywords in any order; `id`, `force` and `contactPoint` needed). Throws config_error naming
/// an unknown, repeated or missing keyword.
[[nodiscard]] inline contact_columns pair_gran_local_columns(const std::string& compute,
                                                             const std::vector<std::string>& keywords) {
  const std::string who = "granulartriax::io::pair_gran_local_columns: ";
  std::unordered_map<std::string, std::size_t> given;
  for (const auto& k : keywords) {
    bool known = false;
    for (const auto& [name, width] : pair_gran_local_layout) known = known || name == k;
    if (!known) {
      std::string list;
      for (const auto& [name, width] : pair_gran_local_layout)
        list += (list.empty() ? "" : ", ") + std::string(name);
      throw config_error(who + "keyword '" + k + "' is not one of " + list +
                         (k == "history" || k == "heatFlux"
                              ? " (its width depends on the pair style: name the columns)"
                              : ""));
    }
    if (!given.emplace(k, 0).second) throw config_error(who + "keyword '" + k + "' is given twice");
  }
  std::size_t next = 1;
  for (const auto& [name, width] : pair_gran_local_layout)
    if (auto it = given.find(std::string(name)); it != given.end()) {
      it->second = next;
      next += width;
    }
  for (const char* need : {"id", "force", "contactPoint"})
    if (!given.contains(need))
      throw config_error(who + "keyword '" + need +
                         "' is needed (the contact ids, the force and the contact point)");
  auto col = [&](const char* key, std::size_t k) {
    return "c_" + compute + "[" + std::to_string(given.at(key) + k) + "]";
  };
  return {col("id", 0),
          col("id", 1),
          {col("contactPoint", 0), col("contactPoint", 1), col("contactPoint", 2)},
          {col("force", 0), col("force", 1), col("force", 2)}};
}

/// The compute whose values a dump local holds, as its first ITEM: ENTRIES line names it.
struct local_compute {
  std::string id;             ///< "cpgl" for columns c_cpgl[k]
  std::size_t max_index = 0;  ///< the largest k among the columns c_<id>[k]
  std::size_t line = 0;       ///< the 1-based line of ITEM: ENTRIES
};

/// The compute of the first column of the first ITEM: ENTRIES line of `path` (c_ID[k]), and the
/// largest index of its columns there. Throws io_error when there is no such line or its first
/// column is not of the form c_ID[k].
[[nodiscard]] inline local_compute first_local_compute(const std::string& path) {
  detail::line_reader in(path);
  std::string line;
  while (in.next(line)) {
    const std::string_view t = detail::trim(line);
    if (!t.starts_with("ITEM: ENTRIES")) continue;
    std::vector<std::string_view> tokens;
    detail::split_blanks(t.substr(13), tokens);
    const std::string_view first = tokens.empty() ? std::string_view{} : tokens[0];
    const auto open = first.find('[');
    if (!first.starts_with("c_") || open == std::string_view::npos || open < 3 || !first.ends_with("]"))
      throw io_error(path, in.line_number(), std::string(first),
                     "the first column of ITEM: ENTRIES is not c_ID[k], so the compute is not known: name it "
                     "(--contact-compute) or the columns (--contact-columns)");
    local_compute c{std::string(first.substr(2, open - 2)), 0, in.line_number()};
    const std::string prefix = "c_" + c.id + "[";
    for (const auto tok : tokens) {
      if (!tok.starts_with(prefix) || !tok.ends_with("]")) continue;
      std::size_t k = 0;
      if (detail::parse_integer(tok.substr(prefix.size(), tok.size() - prefix.size() - 1), k) ==
          detail::parse_status::ok)
        c.max_index = std::max(c.max_index, k);
    }
    return c;
  }
  throw io_error(path, in.line_number(), "ENTRIES",
                 "no 'ITEM: ENTRIES' line: not a LIGGGHTS/LAMMPS dump local");
}

/// The number of values that `compute pair/gran/local <keywords>` writes per contact (keywords
/// of pair_gran_local_layout; unknown ones count 0, pair_gran_local_columns reports them).
[[nodiscard]] inline std::size_t pair_gran_local_width(const std::vector<std::string>& keywords) {
  std::size_t w = 0;
  for (const auto& k : keywords)
    for (const auto& [name, width] : pair_gran_local_layout)
      if (name == k) w += width;
  return w;
}

/// One frame of a contact dump.
struct contact_frame {
  std::int64_t timestep = 0;
  contact_dump contacts;  ///< columns other than the eight named are passed through as extra
};

/// Reads every frame of a LIGGGHTS/LAMMPS `dump local` text file:
///
///     ITEM: TIMESTEP / <integer> / ITEM: NUMBER OF ENTRIES / <n> / ITEM: BOX BOUNDS <flags> /
///     three lines / ITEM: ENTRIES <column names> / <n lines of blank-separated values>
///
/// with the fields of `columns`. Ids are integers (LIGGGHTS writes them as reals: 12 or 12.0 are
/// accepted, 12.5 is not). Throws io_error naming the file, the 1-based line and the column for: a
/// missing or repeated column, a row of the wrong length, a value that is not a finite number, a
/// pair that appears twice in one frame or touches itself, fewer or more rows than NUMBER OF
/// ENTRIES, and every malformed ITEM line.
[[nodiscard]] inline std::vector<contact_frame> read_liggghts_contact_dump(const std::string& path,
                                                                           const contact_columns& columns) {
  detail::line_reader in(path);
  std::string line;
  std::vector<std::string_view> tokens;
  std::vector<contact_frame> frames;
  auto next = [&]() {
    while (in.next(line))
      if (!detail::trim(line).empty()) return true;
    return false;
  };
  auto fail = [&](const std::string& column, const std::string& what) {
    return io_error(path, in.line_number(), column, what);
  };
  auto item_of = [&](std::string_view t) -> std::string_view {
    t = detail::trim(t);
    return t.starts_with("ITEM:") ? detail::trim(t.substr(5)) : std::string_view{};
  };
  auto value_line = [&](const std::string& item) {
    if (!next())
      throw io_error(path, in.line_number(), item, "file ends where a value of ITEM: " + item + " is due");
    detail::split_blanks(line, tokens);
    if (!item_of(line).empty()) throw fail(item, "an ITEM line where a value of ITEM: " + item + " is due");
  };
  auto as_integer = [&](std::string_view field, const std::string& column) {
    std::int64_t v = 0;
    if (const auto st = detail::parse_integer(field, v); st == detail::parse_status::ok) return v;
    real r = 0;  // LIGGGHTS writes ids through a double array: "12" or "12.0"
    const auto st = detail::parse_real(field, r);
    if (st != detail::parse_status::ok) throw fail(column, detail::describe(st, field, "an integer"));
    // The range first: converting a double beyond int64 (1e300, say) is undefined behaviour.
    if (std::abs(r) > 9.007199254740992e15)
      throw fail(column, "'" + printable_excerpt(field) +
                             "' is out of range for an integer written as a real (|v| <= 2^53)");
    if (r != static_cast<real>(static_cast<std::int64_t>(r)))
      throw fail(column, "'" + printable_excerpt(field) + "' is not an integer");
    return static_cast<std::int64_t>(r);
  };
  auto as_real = [&](std::string_view field, const std::string& column) {
    real v = 0;
    if (const auto st = detail::parse_real(field, v); st != detail::parse_status::ok)
      throw fail(column, detail::describe(st, field, "a finite number"));
    return v;
  };

  if (!next()) throw io_error(path, 0, "", "empty file: no ITEM: TIMESTEP");
  bool have_line = true;
  while (have_line) {
    contact_frame frame;
    std::string_view item = item_of(line);
    while (item == "UNITS" || item == "TIME") {
      value_line(std::string(item));
      if (!next()) throw fail("", "file ends before ITEM: TIMESTEP");
      item = item_of(line);
    }
    if (item != "TIMESTEP")
      throw fail("", "expected 'ITEM: TIMESTEP' at the start of a frame, got '" +
                         printable_excerpt(detail::trim(line)) + "'");
    value_line("TIMESTEP");
    if (tokens.size() != 1)
      throw fail("TIMESTEP", "expected one integer, got " + std::to_string(tokens.size()) + " values");
    frame.timestep = as_integer(tokens[0], "TIMESTEP");
    if (!next() || item_of(line) != "NUMBER OF ENTRIES")
      throw fail("", "expected 'ITEM: NUMBER OF ENTRIES' (a dump local; particle dumps are read with "
                     "--format liggghts)");
    value_line("NUMBER OF ENTRIES");
    if (tokens.size() != 1)
      throw fail("NUMBER OF ENTRIES",
                 "expected one integer, got " + std::to_string(tokens.size()) + " values");
    const std::int64_t count = as_integer(tokens[0], "NUMBER OF ENTRIES");
    if (count < 0) throw fail("NUMBER OF ENTRIES", "negative number of entries " + std::to_string(count));
    if (!next() || !item_of(line).starts_with("BOX BOUNDS")) throw fail("", "expected 'ITEM: BOX BOUNDS'");
    for (int a = 0; a < 3; ++a) {
      value_line("BOX BOUNDS");
      if (tokens.size() < 2 || tokens.size() > 3)
        throw fail("BOX BOUNDS", "expected 2 or 3 values, got " + std::to_string(tokens.size()));
      for (const auto t : tokens) (void)as_real(t, "BOX BOUNDS");
    }
    if (!next() || !item_of(line).starts_with("ENTRIES"))
      throw fail("", "expected 'ITEM: ENTRIES <columns>'");
    const std::size_t header_line = in.line_number();
    std::vector<std::string> names;
    detail::split_blanks(item_of(line).substr(7), tokens);
    for (const auto t : tokens) names.emplace_back(t);
    const std::size_t nc = names.size();
    std::unordered_map<std::string, std::size_t> index;
    for (std::size_t c = 0; c < nc; ++c)
      if (!index.emplace(names[c], c).second)
        throw fail(names[c], "column name appears twice in ITEM: ENTRIES");
    auto require = [&](const std::string& name, const char* field) {
      const auto it = index.find(name);
      if (it == index.end()) {
        std::string have;
        for (const auto& n : names) have += (have.empty() ? "" : " ") + n;
        throw io_error(path, header_line, name,
                       std::string("column for the contact's ") + field + " missing from ITEM: ENTRIES (" +
                           std::to_string(nc) + " columns: " + have +
                           "); check the compute's keywords or the column names given");
      }
      return it->second;
    };
    const std::size_t ci = require(columns.id_i, "first id"), cj = require(columns.id_j, "second id");
    std::array<std::size_t, 3> cp{}, cf{};
    const char* axes[] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      cp[a] = require(columns.point[a], (std::string("contact point ") + axes[a]).c_str());
      cf[a] = require(columns.force[a], (std::string("force ") + axes[a]).c_str());
    }
    contact_dump& d = frame.contacts;
    std::vector<std::size_t> extra;
    for (std::size_t c = 0; c < nc; ++c)
      if (c != ci && c != cj && c != cp[0] && c != cp[1] && c != cp[2] && c != cf[0] && c != cf[1] &&
          c != cf[2]) {
        extra.push_back(c);
        d.extra_names.push_back(names[c]);
      }
    d.extra.resize(extra.size());
    std::unordered_map<std::pair<particle_id, particle_id>, std::size_t, detail::unordered_pair_hash> line_of;
    const auto n = static_cast<std::size_t>(count);
    for (std::size_t k = 0; k < n; ++k) {
      if (!next())
        throw io_error(path, in.line_number(), "",
                       "file ends after " + std::to_string(k) + " of the " + std::to_string(n) +
                           " entries of timestep " + std::to_string(frame.timestep));
      if (!item_of(line).empty())
        throw fail("", "ITEM line after " + std::to_string(k) + " of the " + std::to_string(n) +
                           " entries of timestep " + std::to_string(frame.timestep));
      detail::split_blanks(line, tokens);
      if (tokens.size() != nc)
        throw fail(tokens.size() < nc ? names[tokens.size()] : "", std::to_string(tokens.size()) +
                                                                       " values but ITEM: ENTRIES has " +
                                                                       std::to_string(nc) + " columns");
      const particle_id i = as_integer(tokens[ci], names[ci]), j = as_integer(tokens[cj], names[cj]);
      if (i == j) throw fail(names[cj], "body " + std::to_string(i) + " in contact with itself");
      if (const auto [it, inserted] = line_of.emplace(detail::ordered(i, j), in.line_number()); !inserted)
        throw fail(names[cj], "contact between " + std::to_string(i) + " and " + std::to_string(j) +
                                  " appears twice in timestep " + std::to_string(frame.timestep) +
                                  " (first on line " + std::to_string(it->second) + ")");
      d.id_i.push_back(i);
      d.id_j.push_back(j);
      vec3 p, f;
      for (int a = 0; a < 3; ++a) {
        p[a] = as_real(tokens[cp[a]], names[cp[a]]);
        f[a] = as_real(tokens[cf[a]], names[cf[a]]);
      }
      d.point.push_back(p);
      d.force.push_back(f);
      for (std::size_t e = 0; e < extra.size(); ++e)
        d.extra[e].push_back(as_real(tokens[extra[e]], names[extra[e]]));
    }
    have_line = next();
    if (have_line && item_of(line).empty())
      throw fail("", "more entries than NUMBER OF ENTRIES (" + std::to_string(n) + ") in timestep " +
                         std::to_string(frame.timestep));
    frames.push_back(std::move(frame));
  }
  return frames;
}

}  // namespace granulartriax::io
