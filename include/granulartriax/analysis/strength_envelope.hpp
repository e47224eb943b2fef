// SPDX-License-Identifier: MIT
// What a geotechnical lab reads off drained triaxial compression tests: per test the peak and
// end-of-stroke deviatoric stress, the secant modulus E50 and the dilatancy angle; over tests at
// several confining pressures the Mohr circles and the Mohr–Coulomb envelope (friction angle,
// cohesion). Stresses and strains compression positive, as the triaxial record writes them.
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace granulartriax::analysis {

/// The shear stage of one drained test: rows in the order of the stroke.
struct shear_curve {
  std::vector<real> axial_strain;       ///< epsilon_a since shearing began, compression positive [-]
  std::vector<real> deviatoric_stress;  ///< q = sigma_1 - sigma_3 [Pa]
  std::vector<real> volumetric_strain;  ///< epsilon_v, contraction positive [-]
  std::vector<real> confining_stress;   ///< sigma_3 applied [Pa]
};

/// What one test's shear curve gives (NaN where the curve cannot give it; `why` then says).
struct shear_measures {
  real peak_deviatoric_stress = std::numeric_limits<real>::quiet_NaN();    ///< q_peak [Pa]
  real axial_strain_at_peak = std::numeric_limits<real>::quiet_NaN();      ///< [-]
  real confining_stress_at_peak = std::numeric_limits<real>::quiet_NaN();  ///< sigma_3 at the peak [Pa]
  /// q averaged over the last `end_fraction` of the axial strain (trapezoid rule): the state the
  /// test reached, a critical state only where the volume has stopped changing there [Pa]
  real end_deviatoric_stress = std::numeric_limits<real>::quiet_NaN();
  real confining_stress_at_end = std::numeric_limits<real>::quiet_NaN();  ///< sigma_3 of the last row [Pa]
  /// E50 = (q_peak / 2) / epsilon_50, epsilon_50 where q first reaches q_peak / 2 (linear
  /// between rows) [Pa]
  real secant_modulus_50 = std::numeric_limits<real>::quiet_NaN();
  /// d epsilon_v / d epsilon_a, the least-squares slope over the window around the peak [-]
  real dilatancy_rate_at_peak = std::numeric_limits<real>::quiet_NaN();
  /// psi from that rate: sin psi = r / (r - 2), r = d epsilon_v / d epsilon_a (axisymmetric
  /// compression, compression positive; psi > 0 dilates) [rad]
  real dilatancy_angle_at_peak = std::numeric_limits<real>::quiet_NaN();
  /// the same slope over the last `end_fraction` of the axial strain: near 0 at a critical state [-]
  real dilatancy_rate_at_end = std::numeric_limits<real>::quiet_NaN();
  std::string why;  ///< what could not be measured, and why; empty when everything was
};

/// How shear_measures_of reads a curve.
struct shear_measure_options {
  real peak_window = 0.02;  ///< axial-strain width of the window around the peak for psi [-]
  real end_fraction = 0.1;  ///< the end state: this last fraction of the axial-strain range [-]
};

/// The dilatancy angle of axisymmetric compression from r = d epsilon_v / d epsilon_a
/// (compression positive): sin psi = r / (r - 2) [rad]; NaN for r >= 2 or r not finite.
[[nodiscard]] inline real dilatancy_angle(real rate) {
  if (!std::isfinite(rate) || rate >= 2) return std::numeric_limits<real>::quiet_NaN();
  return std::asin(std::clamp(rate / (rate - 2), real(-1), real(1)));
}

namespace detail {

/// The least-squares line y = intercept + slope x through the rows with x in [lo, hi]: `n` rows,
/// their mean x, and sxx = sum (x - mean x)^2 (0: no spread in x, slope and intercept NaN).
struct line_fit {
  real slope = std::numeric_limits<real>::quiet_NaN(), intercept = std::numeric_limits<real>::quiet_NaN();
  real mean_x = 0, sxx = 0;
  std::size_t n = 0;
};
[[nodiscard]] inline line_fit least_squares_line(std::span<const real> x, std::span<const real> y,
                                                 real lo = -std::numeric_limits<real>::infinity(),
                                                 real hi = std::numeric_limits<real>::infinity()) {
  line_fit f;
  real sx = 0, sy = 0;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (x[k] >= lo && x[k] <= hi) {
      ++f.n;
      sx += x[k];
      sy += y[k];
    }
  if (f.n == 0) return f;
  f.mean_x = sx / static_cast<real>(f.n);
  const real my = sy / static_cast<real>(f.n);
  real sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (x[k] >= lo && x[k] <= hi) {
      f.sxx += (x[k] - f.mean_x) * (x[k] - f.mean_x);
      sxy += (x[k] - f.mean_x) * (y[k] - my);
    }
  if (f.sxx > 0) {
    f.slope = sxy / f.sxx;
    f.intercept = my - f.slope * f.mean_x;
  }
  return f;
}

/// The least-squares slope of y on x over the rows with x in [lo, hi]; NaN with fewer than 3 rows
/// or no spread in x.
[[nodiscard]] inline real slope_between(std::span<const real> x, std::span<const real> y, real lo, real hi) {
  const line_fit f = least_squares_line(x, y, lo, hi);
  return f.n >= 3 ? f.slope : std::numeric_limits<real>::quiet_NaN();
}

inline void append_why(std::string& why, const std::string& what) { why += (why.empty() ? "" : "; ") + what; }

}  // namespace detail

/// Peak, end state, E50 and dilatancy of one test's shear curve. Throws config_error when the
/// columns differ in length, a value is not finite, or the axial strain goes backwards.
[[nodiscard]] inline shear_measures shear_measures_of(const shear_curve& c,
                                                      const shear_measure_options& o = {}) {
  const std::size_t n = c.axial_strain.size();
  if (c.deviatoric_stress.size() != n || c.volumetric_strain.size() != n || c.confining_stress.size() != n)
    throw config_error("shear curve: its columns differ in length");
  if (!(o.peak_window > 0) || !(o.end_fraction > 0 && o.end_fraction <= 1))
    throw config_error("shear curve: peak_window must be > 0 and end_fraction in (0, 1]");
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(c.axial_strain[k]) || !std::isfinite(c.deviatoric_stress[k]) ||
        !std::isfinite(c.volumetric_strain[k]) || !std::isfinite(c.confining_stress[k]))
      throw config_error("shear curve: row " + std::to_string(k) + " holds a value that is not finite");
    if (k > 0 && c.axial_strain[k] < c.axial_strain[k - 1])
      throw config_error("shear curve: the axial strain goes backwards at row " + std::to_string(k));
  }
  shear_measures m;
  if (n < 2 || !(c.axial_strain.back() > c.axial_strain.front())) {
    m.why = "fewer than two rows of shear";
    return m;
  }
  const std::size_t peak = static_cast<std::size_t>(
      std::max_element(c.deviatoric_stress.begin(), c.deviatoric_stress.end()) - c.deviatoric_stress.begin());
  m.peak_deviatoric_stress = c.deviatoric_stress[peak];
  m.axial_strain_at_peak = c.axial_strain[peak];
  m.confining_stress_at_peak = c.confining_stress[peak];
  m.confining_stress_at_end = c.confining_stress.back();

  // E50 from the first crossing of q_peak / 2.
  const real half = 0.5 * m.peak_deviatoric_stress;
  if (!(half > 0))
    detail::append_why(m.why, "E50: the peak deviatoric stress is not positive");
  else if (c.deviatoric_stress.front() >= half)
    detail::append_why(m.why, "E50: the first row is already past half the peak");
  else
    for (std::size_t k = 1; k <= peak; ++k)
      if (c.deviatoric_stress[k] >= half) {
        const real q0 = c.deviatoric_stress[k - 1], q1 = c.deviatoric_stress[k];
        const real e =
            c.axial_strain[k - 1] + (half - q0) / (q1 - q0) * (c.axial_strain[k] - c.axial_strain[k - 1]);
        if (e > 0)
          m.secant_modulus_50 = half / e;
        else
          detail::append_why(m.why, "E50: half the peak is reached at no axial strain");
        break;
      }

  // The end state: the last end_fraction of the axial-strain range.
  const real first = c.axial_strain.front(), last = c.axial_strain.back();
  const real end_from = last - o.end_fraction * (last - first);
  real area = 0, span = 0;
  for (std::size_t k = 1; k < n; ++k) {
    const real a = std::max(c.axial_strain[k - 1], end_from), b = c.axial_strain[k];
    if (b <= a) continue;
    // q on [a, b] linear between the rows.
    const real t0 = (a - c.axial_strain[k - 1]) / (c.axial_strain[k] - c.axial_strain[k - 1]);
    const real qa = c.deviatoric_stress[k - 1] + t0 * (c.deviatoric_stress[k] - c.deviatoric_stress[k - 1]);
    area += 0.5 * (qa + c.deviatoric_stress[k]) * (b - a);
    span += b - a;
  }
  m.end_deviatoric_stress = area / span;

  m.dilatancy_rate_at_peak =
      detail::slope_between(c.axial_strain, c.volumetric_strain, m.axial_strain_at_peak - 0.5 * o.peak_window,
                            m.axial_strain_at_peak + 0.5 * o.peak_window);
  m.dilatancy_angle_at_peak = dilatancy_angle(m.dilatancy_rate_at_peak);
  if (std::isnan(m.dilatancy_rate_at_peak))
    detail::append_why(m.why, "dilatancy at the peak: fewer than 3 rows in the window");
  m.dilatancy_rate_at_end = detail::slope_between(c.axial_strain, c.volumetric_strain, end_from, last);
  if (std::isnan(m.dilatancy_rate_at_end))
    detail::append_why(m.why, "dilatancy at the end: fewer than 3 rows in the end fraction");
  return m;
}

/// A Mohr circle of a triaxial test: its principal stresses, compression positive [Pa].
struct mohr_circle {
  real sigma_3 = 0;  ///< the confining (minor) principal stress [Pa]
  real sigma_1 = 0;  ///< the axial (major) principal stress, sigma_3 + q [Pa]

  [[nodiscard]] real centre() const noexcept { return 0.5 * (sigma_1 + sigma_3); }  ///< s [Pa]
  [[nodiscard]] real radius() const noexcept { return 0.5 * (sigma_1 - sigma_3); }  ///< t [Pa]
  /// The secant friction angle of this circle alone, the envelope through the origin touching it:
  /// sin phi = t / s [rad]
  [[nodiscard]] real secant_friction_angle() const { return std::asin(radius() / centre()); }
};

/// The Mohr–Coulomb envelope tau = c + sigma tan phi tangent to a set of circles.
struct mohr_coulomb {
  real friction_angle = std::numeric_limits<real>::quiet_NaN();  ///< phi [rad]
  real cohesion = std::numeric_limits<real>::quiet_NaN();        ///< c [Pa]; negative: an apparent tension
  /// The root-mean-square distance of the circles' tops (s, t) from the fitted line [Pa]: 0 when
  /// one envelope touches every circle
  real residual = std::numeric_limits<real>::quiet_NaN();
  std::size_t circles = 0;
};

/// The envelope by least squares in the s-t plane (s = (sigma_1 + sigma_3) / 2, t = (sigma_1 -
/// sigma_3) / 2): the line t = a + s tan(alpha) through the circles' tops is the envelope's image,
/// with sin phi = tan alpha and c = a / cos phi (e.g. Das, Advanced Soil Mechanics, Ch. 7; exact
/// for circles that one envelope touches). Throws config_error for fewer than two circles, circles
/// of one centre, a circle with sigma_1 < sigma_3 or values not finite; a fitted slope of 1 or more
/// has no friction angle (NaN, with the residual).
[[nodiscard]] inline mohr_coulomb fit_mohr_coulomb(std::span<const mohr_circle> circles) {
  if (circles.size() < 2)
    throw config_error("Mohr-Coulomb fit: needs circles at two confining pressures at least");
  std::vector<real> centres, radii;  // the circles' tops (s, t)
  for (std::size_t k = 0; k < circles.size(); ++k) {
    const auto& c = circles[k];
    if (!std::isfinite(c.sigma_1) || !std::isfinite(c.sigma_3))
      throw config_error("Mohr-Coulomb fit: circle " + std::to_string(k) + " is not finite");
    if (c.sigma_1 < c.sigma_3)
      throw config_error("Mohr-Coulomb fit: circle " + std::to_string(k) + " has sigma_1 below sigma_3");
    centres.push_back(c.centre());
    radii.push_back(c.radius());
  }
  const detail::line_fit line = detail::least_squares_line(centres, radii);
  if (!(line.sxx > 1e-24 * line.mean_x * line.mean_x))
    throw config_error("Mohr-Coulomb fit: the circles share one centre");
  const real slope = line.slope, intercept = line.intercept;
  mohr_coulomb f;
  f.circles = circles.size();
  real r2 = 0;
  for (std::size_t k = 0; k < centres.size(); ++k) {
    const real d = radii[k] - (intercept + slope * centres[k]);
    r2 += d * d;
  }
  // The distance from the line t = a + s tan(alpha) is the vertical offset times cos(alpha).
  f.residual = std::sqrt(r2 / static_cast<real>(centres.size())) / std::sqrt(1 + slope * slope);
  if (slope >= 1 || slope <= -1) return f;
  f.friction_angle = std::asin(slope);
  f.cohesion = intercept / std::cos(f.friction_angle);
  return f;
}

}  // namespace granulartriax::analysis
