// SPDX-License-Identifier: MIT
// The exception hierarchy: every error the library throws derives from granulartriax::error.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace granulartriax {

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
    if (!column.empty()) s += ": column '" + column + "'";
    return s + ": " + what;
  }

  std::string m_file;
  std::size_t m_line;
  std::string m_column;
};

}  // namespace granulartriax
