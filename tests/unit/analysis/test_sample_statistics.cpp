// SPDX-License-Identifier: MIT
// Tests of analysis/sample_statistics.hpp against hand-computed means and standard errors.
#include <granulartriax/analysis/sample_statistics.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

using namespace granulartriax;

namespace {
constexpr real nan_value = std::numeric_limits<real>::quiet_NaN();
}

TEST_CASE("summarise: mean, sample standard deviation, standard error", "[analysis][statistics]") {
  // {1, 2, 3, 4}: mean 5/2, s^2 = (9/4 + 1/4 + 1/4 + 9/4) / 3 = 5/3, SE = s / 2.
  const std::vector<real> v{1, 2, 3, 4, nan_value};
  const auto s = analysis::summarise(v);
  CHECK(s.count == 4);
  CHECK(s.mean == Approx(2.5));
  CHECK(s.standard_deviation == Approx(std::sqrt(5.0 / 3.0)));
  CHECK(s.standard_error == Approx(std::sqrt(5.0 / 3.0) / 2));
  // Welford keeps the digits of a sample with a large offset.
  const std::vector<real> offset{1e9 + 1, 1e9 + 2, 1e9 + 3, 1e9 + 4};
  CHECK(analysis::summarise(offset).standard_deviation == Approx(std::sqrt(5.0 / 3.0)).epsilon(1e-9));
  const auto one = analysis::summarise(std::vector<real>{7});
  CHECK(one.mean == 7);
  CHECK(std::isnan(one.standard_error));
  CHECK(std::isnan(analysis::summarise(std::vector<real>{}).mean));
  CHECK_THROWS_AS(analysis::summarise(std::vector<real>{1, std::numeric_limits<real>::infinity()}),
                  config_error);
}

TEST_CASE("per species, signed values and magnitudes, small minus large (Table 2 form)",
          "[analysis][statistics]") {
  // Species 3 (radius 1.5 mm): {1, -2, 3} and one particle without an estimate;
  // species 5 (radius 2.5 mm): {0.5, 1.5}.
  const std::vector<real> v{1, 0.5, -2, nan_value, 1.5, 3};
  const std::vector<std::int32_t> sp{3, 5, 3, 3, 5, 3};
  const std::vector<real> r{0.0015, 0.0025, 0.0015, 0.0015, 0.0025, 0.0015};
  const auto s = analysis::summarise_by_species(v, sp, r);
  REQUIRE(s.size() == 2);
  const auto& small = s[0];
  const auto& large = s[1];
  CHECK(small.species == 3);
  CHECK(small.particles == 4);
  CHECK(small.missing == 1);
  CHECK(small.mean_radius == Approx(0.0015));
  // Signed {1, -2, 3}: mean 2/3, s^2 = (1/9 + 64/9 + 49/9) / 2 = 19/3, SE^2 = 19/9.
  CHECK(small.signed_values.count == 3);
  CHECK(small.signed_values.mean == Approx(2.0 / 3.0));
  CHECK(small.signed_values.standard_deviation == Approx(std::sqrt(19.0 / 3.0)));
  CHECK(small.signed_values.standard_error == Approx(std::sqrt(19.0 / 9.0)));
  // Magnitudes {1, 2, 3}: mean 2, s = 1, SE = 1/sqrt(3).
  CHECK(small.magnitudes.mean == Approx(2));
  CHECK(small.magnitudes.standard_error == Approx(1 / std::sqrt(3.0)));
  // {0.5, 1.5}: mean 1, s^2 = 1/2, SE = 1/2.
  CHECK(large.species == 5);
  CHECK(large.missing == 0);
  CHECK(large.signed_values.mean == Approx(1));
  CHECK(large.signed_values.standard_error == Approx(0.5));

  const auto c = analysis::small_minus_large(s);
  REQUIRE(c);
  CHECK(c->small_species == 3);
  CHECK(c->large_species == 5);
  CHECK(c->signed_values.value == Approx(2.0 / 3.0 - 1));
  CHECK(c->signed_values.standard_error == Approx(std::sqrt(19.0 / 9.0 + 0.25)));
  CHECK(c->magnitudes.value == Approx(1));
  CHECK(c->magnitudes.standard_error == Approx(std::sqrt(1.0 / 3.0 + 0.25)));

  // Two samples from different specimens (the paper's mono-sized row).
  const auto d = analysis::difference(small.magnitudes, large.magnitudes);
  CHECK(d.value == Approx(1));
  // Without radii there is no size contrast.
  CHECK_FALSE(analysis::small_minus_large(analysis::summarise_by_species(v, sp)));
  CHECK_THROWS_AS(analysis::summarise_by_species(v, std::vector<std::int32_t>{1}), config_error);
}

TEST_CASE("student_t_95: each quantile leaves 2.5 % in the tail of Student's t distribution",
          "[analysis][statistics]") {
  // The oracle: P(T <= t) from the density Gamma((v + 1) / 2) / (sqrt(v pi) Gamma(v / 2)) (1 +
  // x^2 / v)^(-(v + 1) / 2), integrated by Simpson's rule over [0, t] (plus 1/2 for x < 0).
  const auto cdf = [](real t, real v) {
    const real c = std::exp(std::lgamma((v + 1) / 2) - std::lgamma(v / 2)) / std::sqrt(v * 3.141592653589793);
    const auto f = [&](real x) { return c * std::pow(1 + x * x / v, -(v + 1) / 2); };
    const int n = 20000;
    const real h = t / n;
    real s = f(0) + f(t);
    for (int k = 1; k < n; ++k) s += (k % 2 ? 4 : 2) * f(k * h);
    return 0.5 + s * h / 3;
  };
  for (const std::size_t dof : {1, 2, 3, 4, 5, 10, 20, 29, 30, 31, 32, 40, 60, 120, 1000})
    // The table's three decimals: at most 5e-4 in t, about 3e-4 in probability for dof 1.
    CHECK(cdf(analysis::student_t_95(dof), static_cast<real>(dof)) == Approx(0.975).margin(3e-4));
  CHECK(std::isinf(analysis::student_t_95(0)));
}
