// SPDX-License-Identifier: MIT
// The exception hierarchy: every error the library throws derives from granulartriax::error.
#pragma once

#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace granulartriax {

/// Text from a file or a command line as an error message quotes it: at most `limit` bytes of
/// it, each byte outside printable ASCII (a control character, a NUL, a byte of a UTF-8
/// sequence) written as \xNN, and a cut one ended by "... (N bytes)". So a message stays a line
/// of a terminal however large or binary the text it quotes (a 20 MB field, a file of NULs).
[[nodiscard]] inline std::string printable_excerpt(std::string_view text, std::size_t limit = 80) {
  std::string out;
  std::size_t used = 0;
  for (const char ch : text) {
    const auto byte = static_cast<unsigned char>(ch);
    const bool plain = byte >= 0x20 && byte < 0x7f && byte != '\\';
    if (used + (plain ? 1 : 4) > limit) {
      out += "... (" + std::to_string(text.size()) + " bytes)";
      return out;
    }
    if (plain) {
      out += ch;
      ++used;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", byte);
      out += hex;
      used += 4;
    }
  }
  return out;
}

/// Root of all exceptions thrown by granulartriax.
class error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// A parameter is outside its valid range ("granulartriax::material: Poisson ratio 0.6 of
/// material 'glass' must lie in (-1, 0.5)"). Nothing is silently clamped.
class config_error : public error {
public:
  using error::error;
};

/// The state became unphysical during a run: a NaN, an excessive overlap, a particle leaving the
/// domain. The message names the particle id and the step.
class instability_error : public error {
public:
  using error::error;
};

/// An iterative procedure (settling, equilibration, servo control) did not reach its criterion.
class convergence_error : public error {
public:
  using error::error;
};

/// A run stopped because it was asked to (a signal, stop_requested), after writing a checkpoint
/// from which it can resume. The message names the step and the checkpoint.
class interrupted_error : public error {
public:
  using error::error;
};

/// A file could not be read or written, or its content is malformed. Carries the file and, when
/// known, the 1-based line and the column (field) name.
class io_error : public error {
public:
  io_error(std::string file, std::size_t line, std::string column, const std::string& what)
      : error(format(file, line, column, what)), m_file(std::move(file)), m_line(line),
        m_column(std::move(column)) {}

  [[nodiscard]] const std::string& file() const noexcept { return m_file; }
  /// 1-based line number, 0 when the error concerns the whole file.
  [[nodiscard]] std::size_t line() const noexcept { return m_line; }
  [[nodiscard]] const std::string& column() const noexcept { return m_column; }

private:
  static std::string format(const std::string& file, std::size_t line, const std::string& column,
                            const std::string& what) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    if (!column.empty()) s += ": column '" + printable_excerpt(column) + "'";
    return s + ": " + what;
  }

  std::string m_file;
  std::size_t m_line;
  std::string m_column;
};

}  // namespace granulartriax
