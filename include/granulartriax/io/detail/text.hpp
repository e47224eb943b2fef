// SPDX-License-Identifier: MIT
// Text helpers shared by the io readers and writers: line reading, field splitting, strict numbers.
#pragma once

#ifndef GRANULARTRIAX_IO_PUBLIC_HEADER
#error "granulartriax/io/detail/text.hpp is internal: include a public header of granulartriax/io"
#endif
// IWYU pragma: private, include <granulartriax/io/io.hpp>

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

namespace granulartriax::io::detail {

/// `s` without leading and trailing spaces, tabs and carriage returns.
[[nodiscard]] inline std::string_view trim(std::string_view s) noexcept {
  constexpr std::string_view blanks = " \t\r\n\v\f";
  const auto first = s.find_first_not_of(blanks);
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(blanks);
  return s.substr(first, last - first + 1);
}

/// Splits `line` at `separator` into trimmed fields (an empty line gives one empty field).
inline void split(std::string_view line, char separator, std::vector<std::string_view>& fields) {
  fields.clear();
  std::size_t start = 0;
  for (;;) {
    const auto end = line.find(separator, start);
    if (end == std::string_view::npos) {
      fields.push_back(trim(line.substr(start)));
      return;
    }
    fields.push_back(trim(line.substr(start, end - start)));
    start = end + 1;
  }
}

/// Splits `line` at runs of blanks (spaces, tabs) into non-empty fields.
inline void split_blanks(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  constexpr std::string_view blanks = " \t\r\n\v\f";
  std::size_t start = line.find_first_not_of(blanks);
  while (start != std::string_view::npos) {
    const auto end = line.find_first_of(blanks, start);
    fields.push_back(line.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) return;
    start = line.find_first_not_of(blanks, end);
  }
}

/// Outcome of a strict number parse.
enum class parse_status { ok, empty, not_a_number, out_of_range, not_finite };

/// Human-readable reason for a failed parse of `field`, to end an io_error message.
[[nodiscard]] inline std::string describe(parse_status st, std::string_view field,
                                          std::string_view expected) {
  const std::string quoted = "'" + printable_excerpt(field) + "'";
  switch (st) {
  case parse_status::ok:
    return "no error";
  case parse_status::empty:
    return "empty field, expected " + std::string(expected);
  case parse_status::not_a_number:
    return quoted + " is not " + std::string(expected);
  case parse_status::out_of_range:
    return quoted + " is out of range for " + std::string(expected);
  case parse_status::not_finite:
    return quoted + " is not finite";
  }
  return "unknown parse status";
}

/// Parses the whole of `field` as a finite double; a single leading '+' is accepted.
[[nodiscard]] inline parse_status parse_real(std::string_view field, real& value) noexcept {
  if (field.empty()) return parse_status::empty;
  if (field.front() == '+') {
    field.remove_prefix(1);  // from_chars rejects '+'; a sign after it is still an error
    if (field.empty() || field.front() == '-' || field.front() == '+') return parse_status::not_a_number;
  }
  const char* first = field.data();
  const char* last = first + field.size();
  const auto [ptr, ec] = std::from_chars(first, last, value, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) return parse_status::out_of_range;
  if (ec != std::errc{} || ptr != last) return parse_status::not_a_number;
  if (!std::isfinite(value)) return parse_status::not_finite;
  return parse_status::ok;
}

/// Parses the whole of `field` as an integer of type Int; a single leading '+' is accepted.
template <class Int>
[[nodiscard]] parse_status parse_integer(std::string_view field, Int& value) noexcept {
  static_assert(std::is_integral_v<Int>, "parse_integer needs an integral type");
  if (field.empty()) return parse_status::empty;
  if (field.front() == '+') {
    field.remove_prefix(1);  // from_chars rejects '+'; a sign after it is still an error
    if (field.empty() || field.front() == '-' || field.front() == '+') return parse_status::not_a_number;
  }
  const char* first = field.data();
  const char* last = first + field.size();
  const auto [ptr, ec] = std::from_chars(first, last, value, 10);
  if (ec == std::errc::result_out_of_range) return parse_status::out_of_range;
  if (ec != std::errc{} || ptr != last) return parse_status::not_a_number;
  return parse_status::ok;
}

/// Appends `v` with 17 significant digits (printf "%.17g"), enough to read back the same bits.
inline void append_real(std::string& out, real v) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.17g", v);
  out.append(buf, static_cast<std::size_t>(n));
}

/// Appends the decimal form of an integer.
template <class Int>
void append_integer(std::string& out, Int v) {
  char buf[24];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  (void)ec;  // 24 characters hold any 64-bit integer
  out.append(buf, ptr);
}

/// Appends each line of `comment` prefixed by "# " (nothing for an empty comment).
inline void append_comment(std::string& out, std::string_view comment) {
  if (comment.empty()) return;
  std::size_t start = 0;
  for (;;) {
    const auto end = comment.find('\n', start);
    std::string_view l = comment.substr(start, end == std::string_view::npos ? end : end - start);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    out += "# ";
    out += l;
    out += '\n';
    if (end == std::string_view::npos) return;
    start = end + 1;
  }
}

/// The longest line a reader takes [bytes]. The longest line a granulartriax file holds is a
/// row or header of a few dozen columns (under 2 kB); a LIGGGHTS dump's rows are of that kind
/// too. Beyond the bound a file is not one of ours, and reading on would hold it all in memory
/// (a 1 GB file without a line break).
inline constexpr std::size_t max_line_bytes = std::size_t(1) << 20;

/// Reads a text file line by line, counting 1-based lines, removing a trailing '\r' and a UTF-8
/// byte-order mark at the start of the file. Throws io_error when the file cannot be opened, a
/// line is longer than max_line_bytes, or a read fails for any reason other than the end of the
/// file.
class line_reader {
public:
  explicit line_reader(const std::string& path) : m_path(path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
      throw io_error(path, 0, "", "cannot open for reading: it is a directory");
    m_in.open(path, std::ios::in | std::ios::binary);
    if (!m_in.is_open())
      throw io_error(path, 0, "", std::string("cannot open for reading: ") + std::strerror(errno));
  }

  /// The next line into `line`; false at the end of the file.
  bool next(std::string& line) {
    line.clear();
    std::streambuf* in = m_in.rdbuf();
    bool any = false;
    for (;;) {
      int c = 0;
      try {
        c = in->sbumpc();
      } catch (...) {
        throw io_error(m_path, m_line + 1, "", "read error");
      }
      if (c == std::char_traits<char>::eof()) break;
      any = true;
      if (c == '\n') break;
      if (line.size() == max_line_bytes)
        throw io_error(
            m_path, m_line + 1, "",
            "the line is longer than " + std::to_string(max_line_bytes) +
                " bytes, the readers' bound (not a file of granulartriax or LIGGGHTS?); it starts '" +
                printable_excerpt(line) + "'");
      line.push_back(static_cast<char>(c));
    }
    if (!any) return false;
    ++m_line;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (m_line == 1 && line.starts_with("\xEF\xBB\xBF")) line.erase(0, 3);
    return true;
  }

  /// 1-based number of the line last returned by next().
  [[nodiscard]] std::size_t line_number() const noexcept { return m_line; }
  [[nodiscard]] const std::string& path() const noexcept { return m_path; }

private:
  std::string m_path;
  std::ifstream m_in;
  std::size_t m_line = 0;
};

/// Writes `content` to `out`, opened on `path`; throws io_error naming `path` when it fails.
inline void write_stream(std::ofstream& out, const std::string& path, const std::string& content) {
  if (!out.is_open())
    throw io_error(path, 0, "", std::string("cannot open for writing: ") + std::strerror(errno));
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  out.close();
  if (out.fail()) throw io_error(path, 0, "", "write failed (disk full?)");
}

/// Writes `content` to `path`, replacing the file, so that `path` is either the whole new file or
/// what it was before: the bytes go to a temporary beside it (`path`.PID-N.tmp, its own for each
/// write of each process), which is renamed over `path` once complete (a rename within a folder
/// is atomic). A `path` that is a link or exists as no regular file (/dev/null, /dev/stdout, a
/// pipe) is written in place, through the link. Throws io_error when the file cannot be
/// written; the temporary is removed then.
inline void write_file(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw io_error(path, 0, "", "cannot open for writing: it is a directory");
  if (fs::is_symlink(path, ec) || (fs::exists(path, ec) && !fs::is_regular_file(path, ec))) {
    std::ofstream out(path, std::ios::out | std::ios::binary | std::ios::trunc);
    write_stream(out, path, content);
    return;
  }
  static std::atomic<unsigned long> writes{0};
  const std::string tmp = path + "." + std::to_string(::getpid()) + "-" + std::to_string(writes++) + ".tmp";
  try {
    std::ofstream out(tmp, std::ios::out | std::ios::binary | std::ios::trunc);
    write_stream(out, path, content);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw io_error(path, 0, "", "renaming the complete file into place failed: " + ec.message());
  }
}

/// True when `name` can be a CSV column name that reads back as itself: not empty, no separator,
/// quote or line break, no surrounding blanks, not starting with '#'.
[[nodiscard]] inline bool is_plain_column_name(std::string_view name) noexcept {
  if (name.empty() || name != trim(name) || name.front() == '#') return false;
  return name.find_first_of(",\"\n\r") == std::string_view::npos;
}

}  // namespace granulartriax::io::detail
