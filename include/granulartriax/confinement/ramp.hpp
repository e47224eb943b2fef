// SPDX-License-Identifier: MIT
// A linear ramp from zero to one over a ramp time: how every confinement is switched on.
#pragma once

#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>

#include <cmath>
#include <string>

namespace granulartriax::confinement {

/// Factor in [0, 1] that grows linearly from 0 at `start` [s] to 1 at `start + duration` [s]
/// (the paper applies its confinement force over 1 s, §3.3, "sudden application ... causes
/// instabilities").
struct linear_ramp {
  real start = 0;     ///< [s]
  real duration = 1;  ///< [s], > 0

  [[nodiscard]] real operator()(real t) const {
    if (t <= start) return 0;
    const real f = (t - start) / duration;
    return f < 1 ? f : 1;
  }
  void validate(const std::string& who) const {
    if (!(duration > 0) || !std::isfinite(duration))
      throw config_error(who + ": ramp time must be positive, got " + std::to_string(duration) + " s");
  }
};

}  // namespace granulartriax::confinement
