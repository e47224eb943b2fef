// SPDX-License-Identifier: MIT
// core/lanes.hpp: largest_norm2 against a plain loop over every range, bit for bit where no
// multiply-add is fused.
#include <granulartriax/core/lanes.hpp>

#include "bitwise.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <vector>

using namespace granulartriax;

TEST_CASE("largest_norm2 is the largest squared length, or distance, over every range", "[lanes]") {
  // 37 points and 37 others in [-1, 1)^3; every range [begin, end) of them, so that the largest
  // falls in the lanes and in the one-at-a-time rest, and at either end.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<real> u(-1, 1);
  const std::size_t n = 37;
  std::vector<real> c[6];
  for (auto& v : c)
    for (std::size_t i = 0; i < n; ++i) v.push_back(u(rng));
  std::size_t ranges = 0, wrong = 0;
  for (const bool from : {false, true})
    for (std::size_t b = 0; b <= n; ++b)
      for (std::size_t e = b; e <= n; ++e) {
        real expected = 0;
        for (std::size_t i = b; i < e; ++i) {
          const real dx = c[0][i] - (from ? c[3][i] : 0), dy = c[1][i] - (from ? c[4][i] : 0),
                     dz = c[2][i] - (from ? c[5][i] : 0);
          expected = std::max(expected, dx * dx + dy * dy + dz * dz);
        }
        const real got = largest_norm2(c[0].data(), c[1].data(), c[2].data(), from ? c[3].data() : nullptr,
                                       from ? c[4].data() : nullptr, from ? c[5].data() : nullptr, b, e);
        // Bit for bit where no multiply-add is fused (test::bitwise); else each squared length is
        // a sum of three products, fused differently in the lanes and here: within 4 ulp of it.
        const real bound = test::bitwise ? 0 : 4 * std::numeric_limits<real>::epsilon() * expected;
        wrong += !(std::abs(got - expected) <= bound);
        ++ranges;
      }
  CHECK(ranges == 2 * (n + 1) * (n + 2) / 2);
  CHECK(wrong == 0);
}
