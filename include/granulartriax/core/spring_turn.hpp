// SPDX-License-Identifier: MIT
// Where a stored tangential spring turned into a new tangent plane has no direction left to keep.
#pragma once

#include <granulartriax/core/types.hpp>

namespace granulartriax {

/// A tangential spring s projected onto the plane normal to n keeps s - (s.n) n and is stretched
/// back to |s|. When what is left, |s - (s.n) n|^2, is at most this fraction of |s|^2 (a part of
/// 1e-12 of the length), it is rounding noise (1e-16 of |s|) and stretching it would give the
/// spring a direction drawn by the rounding: the spring is dropped instead. A contact or bond
/// frame turns by about 1e-6 rad per step, so a real run never comes near (used by the contact
/// law's spring and the bonds' alike).
inline constexpr real spring_turn_floor = 1e-24;

}  // namespace granulartriax
