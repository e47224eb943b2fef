// SPDX-License-Identifier: MIT
// Quantities in engineering notation for messages: 1.525 µs, 612 ns, 70 GPa.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace granulartriax {

/// `value` with `digits` significant digits, %g style, for a dimensionless number (0.4, 1.5, 3e-05).
inline std::string significant(double value, int digits = 3) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

/// `value` with `digits` significant digits and the SI prefix (p ... T) that puts its mantissa in
/// [1, 1000), then a space and `unit`; zero as "0 unit"; a value outside the prefixes' range, or not
/// finite, in %g. Trailing zeros of the mantissa are dropped (0.000001 s -> "1 µs"). Without a
/// unit, significant().
inline std::string engineering(double value, std::string_view unit, int digits = 4) {
  if (unit.empty()) return significant(value, digits);
  static constexpr const char* prefixes[] = {"p", "n", "µ", "m", "", "k", "M", "G", "T"};
  std::string out;
  if (value == 0 || !std::isfinite(value) || std::abs(value) < 1e-12 || std::abs(value) >= 1e15) {
    out = significant(value, digits) + ' ';
  } else {
    // log10 of a value just below 1e15 rounds to 15: clamp to the prefixes there are.
    int exponent3 = std::clamp(static_cast<int>(std::floor(std::log10(std::abs(value)) / 3)), -4, 4);
    out = significant(value / std::pow(10.0, 3 * exponent3), digits);
    // Rounding to `digits` may carry the mantissa to 1000 (999.96 -> 1000): take the next prefix.
    if (std::abs(std::strtod(out.c_str(), nullptr)) >= 1000 && exponent3 < 4) {
      ++exponent3;
      out = significant(value / std::pow(10.0, 3 * exponent3), digits);
    }
    out += ' ';
    out += prefixes[exponent3 + 4];
  }
  return out.append(unit);
}

}  // namespace granulartriax
