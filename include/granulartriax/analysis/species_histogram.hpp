// SPDX-License-Identifier: MIT
// Histograms of a per-particle value per species, normalised by each species' count (paper Fig.).
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace granulartriax::analysis {

/// One histogram per species over the same bins: `bins` equal bins spanning [lo, hi], bin b
/// holding lo + b w <= v < lo + (b + 1) w with w = (hi - lo) / bins, the last bin closed at hi.
/// Row s belongs to species[s] (increasing).
struct species_histogram {
  real lo = 0, hi = 0;                    ///< range of the bins (units of the value)
  std::size_t bins = 0;                   ///< number of bins
  std::vector<std::int32_t> species;      ///< the species, increasing
  std::vector<std::size_t> values;        ///< per species: values with an estimate (not NaN), the normaliser
  std::vector<std::size_t> missing;       ///< per species: NaN values, left out
  std::vector<std::size_t> below, above;  ///< per species: values below lo, above hi (counted in `values`)
  std::vector<std::vector<std::size_t>> counts;  ///< counts[s][b]

  /// Bin width w.
  [[nodiscard]] real width() const { return (hi - lo) / static_cast<real>(bins); }
  [[nodiscard]] real bin_lo(std::size_t b) const { return lo + static_cast<real>(b) * width(); }
  [[nodiscard]] real bin_hi(std::size_t b) const {
    return b + 1 == bins ? hi : lo + static_cast<real>(b + 1) * width();
  }
  [[nodiscard]] real bin_centre(std::size_t b) const {
    return lo + (static_cast<real>(b) + real(0.5)) * width();
  }
  /// Fraction of species row s in bin b: counts[s][b] / values[s] [-] (NaN for a species without
  /// values). Over all bins it sums to 1 - (below + above) / values.
  [[nodiscard]] real fraction(std::size_t s, std::size_t b) const {
    return values[s] == 0 ? std::numeric_limits<real>::quiet_NaN()
                          : static_cast<real>(counts[s][b]) / static_cast<real>(values[s]);
  }
  /// fraction / width: a probability density [1 / units of the value].
  [[nodiscard]] real density(std::size_t s, std::size_t b) const { return fraction(s, b) / width(); }
};

/// The smallest and the largest non-NaN entry of `values`; {NaN, NaN} when there is none.
[[nodiscard]] inline std::array<real, 2> value_range(std::span<const real> values) {
  real lo = std::numeric_limits<real>::infinity(), hi = -lo;
  for (const real v : values)
    if (!std::isnan(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (lo > hi) return {std::numeric_limits<real>::quiet_NaN(), std::numeric_limits<real>::quiet_NaN()};
  return {lo, hi};
}

/// Histograms of `values` per species (`species[k]` the species of values[k]) over `bins` bins
/// on [lo, hi], each species normalised by its own number of values, as in the paper's
/// histogram figure (small and large particles on axes scaled to their own totals). NaN values
/// (particles without an estimate) are counted in `missing` and nowhere else. Throws
/// config_error when the sizes differ, bins is 0, the range is empty or not finite, or a value
/// is infinite.
[[nodiscard]] inline species_histogram histogram_by_species(std::span<const real> values,
                                                            std::span<const std::int32_t> species, real lo,
                                                            real hi, std::size_t bins) {
  const std::string who = "granulartriax::analysis::histogram_by_species: ";
  if (values.size() != species.size())
    throw config_error(who + std::to_string(values.size()) + " values but " + std::to_string(species.size()) +
                       " species");
  if (bins == 0) throw config_error(who + "bins must be at least 1");
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo))
    throw config_error(who + "the range [" + std::to_string(lo) + ", " + std::to_string(hi) +
                       "] is empty or not finite");
  species_histogram h;
  h.lo = lo;
  h.hi = hi;
  h.bins = bins;
  std::map<std::int32_t, std::size_t> row;
  for (const auto s : species) row.emplace(s, 0);
  for (auto& [s, r] : row) {
    r = h.species.size();
    h.species.push_back(s);
  }
  const std::size_t ns = h.species.size();
  h.values.assign(ns, 0);
  h.missing.assign(ns, 0);
  h.below.assign(ns, 0);
  h.above.assign(ns, 0);
  h.counts.assign(ns, std::vector<std::size_t>(bins, 0));
  const real w = h.width();
  for (std::size_t k = 0; k < values.size(); ++k) {
    const std::size_t r = row.at(species[k]);
    const real v = values[k];
    if (std::isnan(v)) {
      ++h.missing[r];
      continue;
    }
    if (std::isinf(v)) throw config_error(who + "value " + std::to_string(k) + " is infinite");
    ++h.values[r];
    if (v < lo)
      ++h.below[r];
    else if (v > hi)
      ++h.above[r];
    else
      ++h.counts[r][std::min(bins - 1, static_cast<std::size_t>((v - lo) / w))];
  }
  return h;
}

}  // namespace granulartriax::analysis
