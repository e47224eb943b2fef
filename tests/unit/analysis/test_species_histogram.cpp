// SPDX-License-Identifier: MIT
// Tests of analysis/species_histogram.hpp: bin edges, per-species normalisation, out-of-range values.
#include <granulartriax/analysis/species_histogram.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

using namespace granulartriax;

TEST_CASE("histograms per species, normalised by each species' count", "[analysis][histogram]") {
  const real nan_value = std::numeric_limits<real>::quiet_NaN();
  // Species 1: 0 and 0.1 (bin 0), 0.25 (bin 1, its lower edge), 0.5 (bin 2), 0.99 and 1 (bin 3,
  // closed at hi), -0.1 (below), 1.2 (above), NaN (missing). Species 0: 0.3, 0.3 (bin 1).
  const std::vector<real> v{0, 0.1, 0.25, 0.3, 0.5, 0.99, 1.0, -0.1, 1.2, nan_value, 0.3};
  const std::vector<std::int32_t> s{1, 1, 1, 0, 1, 1, 1, 1, 1, 1, 0};
  const auto h = analysis::histogram_by_species(v, s, 0, 1, 4);
  REQUIRE(h.species == std::vector<std::int32_t>{0, 1});
  CHECK(h.width() == Approx(0.25));
  CHECK(h.bin_lo(1) == Approx(0.25));
  CHECK(h.bin_hi(3) == 1);
  CHECK(h.bin_centre(0) == Approx(0.125));
  CHECK(h.counts[0] == std::vector<std::size_t>{0, 2, 0, 0});
  CHECK(h.counts[1] == std::vector<std::size_t>{2, 1, 1, 2});
  CHECK(h.values == std::vector<std::size_t>{2, 8});
  CHECK(h.missing == std::vector<std::size_t>{0, 1});
  CHECK(h.below == std::vector<std::size_t>{0, 1});
  CHECK(h.above == std::vector<std::size_t>{0, 1});
  CHECK(h.fraction(0, 1) == Approx(1));
  CHECK(h.fraction(1, 0) == Approx(2.0 / 8.0));
  CHECK(h.density(1, 0) == Approx(1.0));
  real sum = 0;
  for (std::size_t b = 0; b < 4; ++b) sum += h.fraction(1, b);
  CHECK(sum == Approx(1 - 2.0 / 8.0));

  const auto r = analysis::value_range(v);
  CHECK(r[0] == Approx(-0.1));
  CHECK(r[1] == Approx(1.2));
  CHECK(std::isnan(analysis::value_range(std::vector<real>{nan_value})[0]));

  CHECK_THROWS_AS(analysis::histogram_by_species(v, s, 1, 1, 4), config_error);
  CHECK_THROWS_AS(analysis::histogram_by_species(v, s, 0, 1, 0), config_error);
  CHECK_THROWS_AS(analysis::histogram_by_species(v, std::vector<std::int32_t>{1}, 0, 1, 4), config_error);
}
