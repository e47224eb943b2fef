// SPDX-License-Identifier: MIT
// Quantities in engineering notation (core/engineering.hpp), as messages print them.
#include <granulartriax/core/engineering.hpp>

#include <catch2/catch.hpp>

using granulartriax::engineering;
using granulartriax::significant;

TEST_CASE("engineering: SI prefixes put the mantissa between 1 (included) and 1000 (excluded)",
          "[core][engineering]") {
  CHECK(engineering(0.000001, "s") == "1 µs");
  CHECK(engineering(1.5247e-6, "s") == "1.525 µs");
  CHECK(engineering(6.1e-7, "s") == "610 ns");
  CHECK(engineering(70e9, "Pa") == "70 GPa");
  CHECK(engineering(0.0015, "m") == "1.5 mm");
  CHECK(engineering(2.5, "N") == "2.5 N");
  CHECK(engineering(-3.2e-3, "m") == "-3.2 mm");
  CHECK(engineering(0, "s") == "0 s");
  // Rounding that carries to 1000 takes the next prefix.
  CHECK(engineering(999.96e-9, "s") == "1 µs");
  // Beyond the prefixes, %g.
  CHECK(engineering(1e-20, "m") == "1e-20 m");
  CHECK(engineering(1e300, "m") == "1e+300 m");
  CHECK(significant(0.4) == "0.4");
  CHECK(engineering(0.4, "") == "0.4");
}
