// SPDX-License-Identifier: MIT
// Mean, standard deviation and standard error of a sample, per species, and differences (Table 2).
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace granulartriax::analysis {

/// Summary of a sample of values (NaN entries, the particles without an estimate, excluded).
struct sample_summary {
  std::size_t count = 0;                               ///< values used
  real mean = std::numeric_limits<real>::quiet_NaN();  ///< NaN when count = 0
  real standard_deviation =
      std::numeric_limits<real>::quiet_NaN();                    ///< sample s, with n - 1; NaN when count < 2
  real standard_error = std::numeric_limits<real>::quiet_NaN();  ///< s / sqrt(n); NaN when count < 2
};

/// A difference of two means and its standard error sqrt(SE_a^2 + SE_b^2) (independent samples).
struct mean_difference {
  real value = std::numeric_limits<real>::quiet_NaN();
  real standard_error = std::numeric_limits<real>::quiet_NaN();
};

namespace detail {

/// Accumulates a sample with Welford's update (stable for values with a large common offset).
struct running_summary {
  std::size_t n = 0;
  real mean = 0, m2 = 0;
  void add(real v) {
    ++n;
    const real d = v - mean;
    mean += d / static_cast<real>(n);
    m2 += d * (v - mean);
  }
  [[nodiscard]] sample_summary finish() const {
    sample_summary s;
    s.count = n;
    if (n == 0) return s;
    s.mean = mean;
    if (n < 2) return s;
    s.standard_deviation = std::sqrt(m2 / static_cast<real>(n - 1));
    s.standard_error = s.standard_deviation / std::sqrt(static_cast<real>(n));
    return s;
  }
};

inline void check_value(real v, std::size_t k, const char* who) {
  if (std::isinf(v)) throw config_error(std::string(who) + ": value " + std::to_string(k) + " is infinite");
}

}  // namespace detail

/// Mean, sample standard deviation s (divisor n - 1) and standard error s / sqrt(n) of the
/// non-NaN entries of `values`. Throws config_error on an infinite value.
[[nodiscard]] inline sample_summary summarise(std::span<const real> values) {
  detail::running_summary acc;
  for (std::size_t k = 0; k < values.size(); ++k) {
    detail::check_value(values[k], k, "granulartriax::analysis::summarise");
    if (!std::isnan(values[k])) acc.add(values[k]);
  }
  return acc.finish();
}

/// Student's t at which a two-sided test rejects at 95 % with `dof` degrees of freedom (two-sided
/// 95 % quantiles of any table, e.g. NIST/SEMATECH e-Handbook 1.3.6.7.2, to 30; beyond, the
/// Cornish–Fisher expansion about the normal quantile, Abramowitz & Stegun 26.7.5, within 1e-5):
/// a 95 % confidence interval of a mean is mean ± t SE. Infinite for dof = 0.
[[nodiscard]] inline real student_t_95(std::size_t dof) {
  static constexpr real table[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                   2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                   2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof == 0) return std::numeric_limits<real>::infinity();
  if (dof <= std::size(table)) return table[dof - 1];
  const real z = 1.959963984540054, v = static_cast<real>(dof), z2 = z * z;
  return z + z * (z2 + 1) / (4 * v) + z * ((5 * z2 + 16) * z2 + 3) / (96 * v * v) +
         z * (((3 * z2 + 19) * z2 + 17) * z2 - 15) / (384 * v * v * v);
}

/// a.mean - b.mean with standard error sqrt(a.SE^2 + b.SE^2): the form of the paper's Table 2
/// (small minus large). For two samples of different specimens, or two species of one specimen.
[[nodiscard]] inline mean_difference difference(const sample_summary& a, const sample_summary& b) {
  return {a.mean - b.mean, std::hypot(a.standard_error, b.standard_error)};
}

/// The statistics of one species.
struct species_summary {
  std::int32_t species = 0;
  std::size_t particles = 0;                                  ///< particles of the species
  std::size_t missing = 0;                                    ///< of them without a value (NaN)
  real mean_radius = std::numeric_limits<real>::quiet_NaN();  ///< [m], NaN when no radii were given
  sample_summary signed_values;                               ///< of v
  sample_summary magnitudes;                                  ///< of |v|
};

/// Per species (in increasing species order), the summary of the signed values and of their
/// magnitudes, and the mean radius when `radius` is given (one per value, [m], or empty).
/// Throws config_error when the sizes differ or a value is infinite.
[[nodiscard]] inline std::vector<species_summary> summarise_by_species(std::span<const real> values,
                                                                       std::span<const std::int32_t> species,
                                                                       std::span<const real> radius = {}) {
  const char* who = "granulartriax::analysis::summarise_by_species";
  if (species.size() != values.size() || (!radius.empty() && radius.size() != values.size()))
    throw config_error(std::string(who) + ": " + std::to_string(values.size()) + " values, " +
                       std::to_string(species.size()) + " species, " + std::to_string(radius.size()) +
                       " radii");
  struct acc {
    std::size_t particles = 0, missing = 0;
    real radius_sum = 0;
    detail::running_summary signed_values, magnitudes;
  };
  std::map<std::int32_t, acc> by;
  for (std::size_t k = 0; k < values.size(); ++k) {
    detail::check_value(values[k], k, who);
    acc& a = by[species[k]];
    ++a.particles;
    if (!radius.empty()) a.radius_sum += radius[k];
    if (std::isnan(values[k])) {
      ++a.missing;
      continue;
    }
    a.signed_values.add(values[k]);
    a.magnitudes.add(std::abs(values[k]));
  }
  std::vector<species_summary> out;
  for (const auto& [s, a] : by) {
    species_summary r;
    r.species = s;
    r.particles = a.particles;
    r.missing = a.missing;
    if (!radius.empty()) r.mean_radius = a.radius_sum / static_cast<real>(a.particles);
    r.signed_values = a.signed_values.finish();
    r.magnitudes = a.magnitudes.finish();
    out.push_back(r);
  }
  return out;
}

/// Table 2 within one specimen: the species of smallest mean radius against the one of largest.
struct size_contrast {
  std::int32_t small_species = 0, large_species = 0;
  mean_difference signed_values;  ///< mean small - mean large, of v
  mean_difference magnitudes;     ///< of |v|
};

/// The small-minus-large contrast of `summaries` (from summarise_by_species with radii): the
/// species of smallest mean radius against the one of largest. Empty when fewer than two
/// species have radii, or when the smallest and largest mean radii are equal.
[[nodiscard]] inline std::optional<size_contrast>
small_minus_large(const std::vector<species_summary>& summaries) {
  const species_summary *small = nullptr, *large = nullptr;
  for (const auto& s : summaries) {
    if (std::isnan(s.mean_radius)) continue;
    if (!small || s.mean_radius < small->mean_radius) small = &s;
    if (!large || s.mean_radius > large->mean_radius) large = &s;
  }
  if (!small || !large || !(small->mean_radius < large->mean_radius)) return std::nullopt;
  return size_contrast{small->species, large->species, difference(small->signed_values, large->signed_values),
                       difference(small->magnitudes, large->magnitudes)};
}

}  // namespace granulartriax::analysis
