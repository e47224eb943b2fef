// SPDX-License-Identifier: MIT
// Tests of analysis/strength_envelope.hpp: the Mohr–Coulomb fit against circles made by Coulomb's
// failure criterion, E50 of a Duncan–Chang hyperbola, the dilatancy angle from principal strain
// rates, the end state of a curve, and bad input refused.
#include <granulartriax/analysis/strength_envelope.hpp>
#include <granulartriax/core/error.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

using namespace granulartriax;
using analysis::mohr_circle;
using Catch::Matchers::Contains;

namespace {

constexpr real degree = std::numbers::pi / 180;

/// The circle at failure under sigma_3 of a material of friction angle phi and cohesion c:
/// sigma_1 = sigma_3 N + 2 c sqrt(N), N = tan^2(45 deg + phi / 2) (Coulomb's criterion in
/// principal stresses, e.g. Craig's Soil Mechanics, eq. 5.6).
mohr_circle at_failure(real sigma_3, real phi, real c) {
  const real N = std::pow(std::tan(std::numbers::pi / 4 + phi / 2), 2);
  return {sigma_3, sigma_3 * N + 2 * c * std::sqrt(N)};
}

}  // namespace

TEST_CASE("Mohr-Coulomb: circles of one envelope give back its friction angle and cohesion") {
  for (const real phi : {20 * degree, 30 * degree, 41.5 * degree})
    for (const real c : {0.0, 10e3, 35e3}) {
      const std::vector<mohr_circle> circles{at_failure(50e3, phi, c), at_failure(100e3, phi, c),
                                             at_failure(200e3, phi, c)};
      const auto f = analysis::fit_mohr_coulomb(circles);
      CHECK(f.circles == 3);
      CHECK(f.friction_angle == Approx(phi).epsilon(1e-12));
      CHECK(f.cohesion == Approx(c).margin(1e-6));
      CHECK(f.residual < 1e-6);
      if (c == 0)
        for (const auto& circle : circles)
          CHECK(circle.secant_friction_angle() == Approx(phi).epsilon(1e-12));
    }
}

TEST_CASE("Mohr-Coulomb: scattered circles give the least-squares line of their tops, and its residual") {
  // Tops (s, t) at (100, 50 + 5), (200, 100 - 10), (300, 150 + 5) kPa: the line through the
  // noiseless tops has slope 1/2 (phi = 30 deg) through the origin; the noise (+5, -10, +5) has
  // zero mean and no trend in s, so the fit keeps that line and the residual is
  // sqrt((25 + 100 + 25) / 3) cos(atan(1/2)) kPa.
  const auto circle = [](real s, real t) { return mohr_circle{s - t, s + t}; };
  const std::vector<mohr_circle> circles{circle(100e3, 55e3), circle(200e3, 90e3), circle(300e3, 155e3)};
  const auto f = analysis::fit_mohr_coulomb(circles);
  CHECK(f.friction_angle == Approx(30 * degree).epsilon(1e-12));
  CHECK(f.cohesion == Approx(0).margin(1e-6));
  CHECK(f.residual == Approx(std::sqrt(150.0 / 3) * 1e3 * std::cos(std::atan(0.5))).epsilon(1e-12));
}

TEST_CASE("Mohr-Coulomb: no angle for a slope of one or more, and too few or coincident circles refused") {
  // t grows faster than s: tan(alpha) = 2, no friction angle.
  const std::vector<mohr_circle> steep{{0, 200e3}, {-50e3, 350e3}};
  const auto f = analysis::fit_mohr_coulomb(steep);
  CHECK(std::isnan(f.friction_angle));
  CHECK(std::isnan(f.cohesion));
  const std::vector<mohr_circle> one{{100e3, 300e3}};
  CHECK_THROWS_WITH(analysis::fit_mohr_coulomb(one), Contains("two confining pressures"));
  const std::vector<mohr_circle> same{{100e3, 300e3}, {100e3, 300e3}};
  CHECK_THROWS_WITH(analysis::fit_mohr_coulomb(same), Contains("one centre"));
  const std::vector<mohr_circle> upside{{100e3, 300e3}, {300e3, 100e3}};
  CHECK_THROWS_WITH(analysis::fit_mohr_coulomb(upside), Contains("circle 1 has sigma_1 below sigma_3"));
  const std::vector<mohr_circle> nan{{100e3, 300e3}, {std::nan(""), 100e3}};
  CHECK_THROWS_WITH(analysis::fit_mohr_coulomb(nan), Contains("circle 1 is not finite"));
}

TEST_CASE("shear measures: E50 of a Duncan-Chang hyperbola, the peak, the end state, the dilatancy angle") {
  // q = e / (a + b e) up to the peak at e_p = 0.05, then falling linearly by 20 kPa to e = 0.1;
  // E50 = (1 - b q50) / a with q50 = q(e_p) / 2 (from q50 = e50 / (a + b e50)).
  const real a = 1 / 50e6, b = 1 / 400e3, e_p = 0.05;
  // The volume: contraction at 0.3 per unit axial strain to e = 0.02, then lateral strain
  // e_3 = -0.8 e_a (compression positive) past it; epsilon_v = e_1 + 2 e_3.
  const real lateral = -0.8;
  analysis::shear_curve c;
  const int rows = 20000;
  for (int k = 0; k <= rows; ++k) {
    const real e = 0.1 * k / rows;
    const real q = e <= e_p ? e / (a + b * e) : e_p / (a + b * e_p) - 20e3 * (e - e_p) / (0.1 - e_p);
    const real v = e <= 0.02 ? 0.3 * e : 0.3 * 0.02 + (1 + 2 * lateral) * (e - 0.02);
    c.axial_strain.push_back(e);
    c.deviatoric_stress.push_back(q);
    c.volumetric_strain.push_back(v);
    c.confining_stress.push_back(100e3);
  }
  const auto m = analysis::shear_measures_of(c);
  CHECK(m.why.empty());
  const real q_peak = e_p / (a + b * e_p);
  CHECK(m.peak_deviatoric_stress == Approx(q_peak).epsilon(1e-12));
  CHECK(m.axial_strain_at_peak == Approx(e_p).epsilon(1e-12));
  CHECK(m.confining_stress_at_peak == 100e3);
  CHECK(m.secant_modulus_50 == Approx((1 - b * q_peak / 2) / a).epsilon(1e-6));
  // The end state, the last tenth (e from 0.09 to 0.1): q's mean on a straight line is its midpoint.
  CHECK(m.end_deviatoric_stress == Approx(q_peak - 20e3 * (0.095 - e_p) / (0.1 - e_p)).epsilon(1e-9));
  // Principal strain rates (compression positive): d e_1 = 1, d e_3 = lateral; the dilatancy
  // angle of axisymmetric compression sin psi = -(d e_1 + 2 d e_3) / (d e_1 - 2 d e_3).
  const real psi = std::asin(-(1 + 2 * lateral) / (1 - 2 * lateral));
  CHECK(m.dilatancy_rate_at_peak == Approx(1 + 2 * lateral).epsilon(1e-9));
  CHECK(m.dilatancy_angle_at_peak == Approx(psi).epsilon(1e-9));
  CHECK(m.dilatancy_rate_at_end == Approx(1 + 2 * lateral).epsilon(1e-9));
  CHECK(analysis::dilatancy_angle(0) == 0);  // no volume change, no dilatancy
  CHECK(std::isnan(analysis::dilatancy_angle(2)));
}

TEST_CASE("shear measures: too short a curve says why, and bad curves are refused naming the row") {
  analysis::shear_curve c{{0}, {0}, {0}, {100e3}};
  CHECK(std::isnan(analysis::shear_measures_of(c).peak_deviatoric_stress));
  CHECK_THAT(analysis::shear_measures_of(c).why, Contains("fewer than two rows"));
  analysis::shear_curve backwards{{0, 0.01, 0.005}, {0, 1, 2}, {0, 0, 0}, {1, 1, 1}};
  CHECK_THROWS_WITH(analysis::shear_measures_of(backwards), Contains("goes backwards at row 2"));
  analysis::shear_curve inf{{0, 0.01}, {0, INFINITY}, {0, 0}, {1, 1}};
  CHECK_THROWS_WITH(analysis::shear_measures_of(inf), Contains("row 1 holds a value that is not finite"));
  analysis::shear_curve ragged{{0, 0.01}, {0}, {0, 0}, {1, 1}};
  CHECK_THROWS_WITH(analysis::shear_measures_of(ragged), Contains("differ in length"));
  // Two rows: a peak and an end, but no slope for the dilatancy (fewer than 3 rows in a window).
  analysis::shear_curve two{{0, 0.01}, {0, 100e3}, {0, 0.001}, {1, 1}};
  const auto m = analysis::shear_measures_of(two);
  CHECK(m.peak_deviatoric_stress == 100e3);
  CHECK(m.secant_modulus_50 == Approx(100e3 / 2 / 0.005));
  CHECK_THAT(m.why, Contains("dilatancy at the peak"));
}
