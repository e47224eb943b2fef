// SPDX-License-Identifier: MIT
// A strict reader of comma-separated tables with a header row, shared by the CSV formats.
#pragma once

#ifndef GRANULARTRIAX_IO_PUBLIC_HEADER
#error "granulartriax/io/detail/csv_table.hpp is internal: include a public header of granulartriax/io"
#endif
// IWYU pragma: private, include <granulartriax/io/io.hpp>

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/io/detail/text.hpp>

#include <cstddef>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

namespace granulartriax::io::detail {

/// Reads a CSV table: lines whose first non-blank character is '#' and blank lines are skipped,
/// the first other line is the header, each later one a row with as many fields as the header.
/// Every failure is an io_error naming the file, the 1-based line and the column.
class csv_table {
public:
  /// Opens `path` and reads the header. `expected` describes the required columns for the
  /// message of an empty file.
  csv_table(const std::string& path, const std::string& expected) : m_in(path) {
    while (m_in.next(m_line)) {
      const std::string_view t = trim(m_line);
      if (t.empty() || t.front() == '#') continue;
      m_header_line = m_in.line_number();
      split(t, ',', m_fields);
      for (const std::string_view f : m_fields) m_header.emplace_back(f);
      std::unordered_set<std::string_view> seen;
      for (std::size_t c = 0; c < m_header.size(); ++c) {
        if (m_header[c].empty())
          throw io_error(path, m_header_line, "", "header field " + std::to_string(c + 1) + " is empty");
        if (!seen.insert(m_header[c]).second)
          throw io_error(path, m_header_line, m_header[c], "column name appears twice in the header");
      }
      return;
    }
    throw io_error(path, 0, "", "empty file: no header row (expected at least " + expected + ")");
  }

  [[nodiscard]] const std::vector<std::string>& header() const noexcept { return m_header; }
  [[nodiscard]] std::size_t columns() const noexcept { return m_header.size(); }
  [[nodiscard]] const std::string& path() const noexcept { return m_in.path(); }
  /// 1-based line of the current row (of the header before the first next()).
  [[nodiscard]] std::size_t line() const noexcept { return m_in.line_number(); }

  /// Index of column `name`, or columns() when absent.
  [[nodiscard]] std::size_t find(std::string_view name) const noexcept {
    for (std::size_t c = 0; c < m_header.size(); ++c)
      if (m_header[c] == name) return c;
    return m_header.size();
  }
  /// Index of column `name`; io_error at the header line when absent.
  [[nodiscard]] std::size_t require(const std::string& name) const {
    const std::size_t c = find(name);
    if (c == m_header.size()) {
      std::string have;
      for (const auto& h : m_header) have += (have.empty() ? "" : ", ") + h;
      throw io_error(path(), m_header_line, name,
                     "required column missing (the header has: " + printable_excerpt(have, 240) + ")");
    }
    return c;
  }

  /// Advances to the next row; false at the end of the file. io_error on a wrong field count.
  bool next() {
    while (m_in.next(m_line)) {
      const std::string_view t = trim(m_line);
      if (t.empty() || t.front() == '#') continue;
      split(t, ',', m_fields);
      const std::size_t n = m_header.size();
      if (m_fields.size() < n)
        throw error(m_fields.size(), std::to_string(m_fields.size()) + " fields but the header has " +
                                         std::to_string(n) + " columns: this and later columns are missing");
      if (m_fields.size() > n)
        throw io_error(path(), line(), "",
                       std::to_string(m_fields.size()) + " fields but the header has " + std::to_string(n) +
                           " columns");
      return true;
    }
    return false;
  }

  /// Length in bytes of the current row's line (as read, without its line break).
  [[nodiscard]] std::size_t row_bytes() const noexcept { return m_line.size(); }

  /// The raw (trimmed) field of column c in the current row.
  [[nodiscard]] std::string_view field(std::size_t c) const { return m_fields[c]; }

  /// Column c of the current row as a finite real.
  [[nodiscard]] real real_at(std::size_t c) const {
    real v = 0;
    if (const auto st = parse_real(m_fields[c], v); st != parse_status::ok)
      throw error(c, describe(st, m_fields[c], "a finite number"));
    return v;
  }

  /// Column c of the current row as an integer of type Int; `expected` names it in messages.
  template <class Int>
  [[nodiscard]] Int integer_at(std::size_t c, std::string_view expected) const {
    Int v = 0;
    if (const auto st = parse_integer(m_fields[c], v); st != parse_status::ok)
      throw error(c, describe(st, m_fields[c], expected));
    return v;
  }

  /// An io_error at the current line and column c.
  [[nodiscard]] io_error error(std::size_t c, const std::string& what) const {
    return io_error(path(), line(), c < m_header.size() ? m_header[c] : std::string(), what);
  }

private:
  line_reader m_in;
  std::string m_line;
  std::vector<std::string_view> m_fields;
  std::vector<std::string> m_header;
  std::size_t m_header_line = 0;
};

}  // namespace granulartriax::io::detail
