// SPDX-License-Identifier: MIT
// Slip rules: how the Coulomb limit F_crit = mu_s F_n bounds the Mindlin tangential force
// (paper eq. 2, 4 and its "ceiling" on the tangential stiffness) and what the spring keeps when
// the contact slides. Each rule is written once, on real and vec3 or on lane and lane3.
#pragma once

#include <granulartriax/core/values.hpp>

#include <cmath>
#include <concepts>

namespace granulartriax::contact {

namespace detail {
/// The spring force -S_t xi capped at F_crit, where it exceeds it (`slides`) the spring rescaled
/// along itself to the capped length: the first half of elastic_cap and of
/// elastic_cap_damped_sticking. Where nothing slides, the force is -S_t xi untouched.
template <class V, class S>
struct capped_spring {
  V force;
  decltype(S() > S()) slides;
};
template <class V, class S>
[[nodiscard, gnu::always_inline]] inline capped_spring<V, S> cap_spring(V& spring, const S& stiffness,
                                                                        const S& critical) {
  using std::sqrt;
  capped_spring<V, S> out{(-stiffness) * spring, {}};
  const S e2 = dot(out.force, out.force);
  out.slides = e2 > critical * critical;
  if (any_of(out.slides)) {
    const S ratio = critical / sqrt(e2);  // used only where the spring slides, so e2 > 0
    out.force = select(out.slides, out.force * ratio, out.force);
    spring = select(out.slides, spring * ratio, spring);
  }
  return out;
}
}  // namespace detail

/// The default rule. The spring force -S_t xi is capped at F_crit (the paper's ceiling on the
/// tangential stiffness; EDEM's manual limits F_t = -S_t delta_t, the elastic part, by
/// mu_s F_n), and a capped spring keeps the capped length, xi <- xi F_crit / |S_t xi|, so it
/// always points along the accumulated slip. The damping -eta_t v_t is added, and the sum is
/// bounded by F_crit too (Coulomb's law bounds the whole friction force). A spring that never
/// points backwards makes the rule converge as dt -> 0: in gross sliding the force is F_crit
/// against the slip from the first step on, so the rebound spin reaches Chung & Ooi's
/// rigid-body limit; at contact onset, where eta_t |v_t| ~ delta^(1/4) far exceeds
/// mu_s F_n ~ delta^(3/2), the force is F_crit, not a spring thrown backwards by the damping.
struct elastic_cap {
  static constexpr bool bounds_spring = true;  ///< |S_t xi| <= F_crit after every step
  static constexpr bool bounds_force = true;   ///< |F_t| <= F_crit after every step
  /// The tangential force on i [N]; `spring` xi [m], already turned and advanced, is updated.
  /// \param stiffness S_t [N/m] \param damping eta_t [N s/m] \param critical F_crit [N]
  template <class V, class S>
  [[nodiscard, gnu::always_inline]] static V force(V& spring, const V& v_t, const S& stiffness,
                                                   const S& damping, const S& critical) {
    using std::sqrt;
    const V elastic = detail::cap_spring(spring, stiffness, critical).force;
    V f = elastic - damping * v_t;
    const S f2 = dot(f, f);
    const auto over = f2 > critical * critical;
    if (any_of(over)) f = select(over, f * (critical / sqrt(f2)), f);
    return f;
  }
};

/// LIGGGHTS 3.8 `tangential history`: the spring force is capped at F_crit and the spring
/// rescaled as in elastic_cap; the damping acts only while the spring sticks, and the sum is
/// not bounded, so at contact onset |F_t| may exceed F_crit many times over.
struct elastic_cap_damped_sticking {
  static constexpr bool bounds_spring = true;
  static constexpr bool bounds_force = false;
  template <class V, class S>
  [[nodiscard, gnu::always_inline]] static V force(V& spring, const V& v_t, const S& stiffness,
                                                   const S& damping, const S& critical) {
    const auto capped = detail::cap_spring(spring, stiffness, critical);
    return select(capped.slides, capped.force, capped.force - damping * v_t);
  }
};

/// The cap on the total force: the trial force -S_t xi - eta_t v_t is scaled to F_crit where it
/// exceeds it, and the spring by the same ratio, so it keeps only its share of the capped force
/// and, like the others, never points backwards. In steady sliding the spring then carries
/// F_crit - eta_t |v_t| (zero while the damping alone exceeds F_crit).
struct total_cap_elastic_share {
  static constexpr bool bounds_spring = false;  // a spring beyond F_crit stays while damping offsets it
  static constexpr bool bounds_force = true;
  template <class V, class S>
  [[nodiscard, gnu::always_inline]] static V force(V& spring, const V& v_t, const S& stiffness,
                                                   const S& damping, const S& critical) {
    using std::sqrt;
    V f = (-stiffness) * spring - damping * v_t;
    const S f2 = dot(f, f);
    const auto over = f2 > critical * critical;
    if (any_of(over)) {
      const S ratio = critical / sqrt(f2);
      f = select(over, f * ratio, f);
      spring = select(over, spring * ratio, spring);
    }
    return f;
  }
};

/// SlipRule: `T::force(spring, v_t, S_t, eta_t, F_crit)` on real and vec3 and on lane and lane3,
/// returning the tangential force. A rule only ever shortens the spring, never turns it (one that
/// turned it against the slip would push along the slip), and bounds at least one of the spring
/// force and the whole force by F_crit, as `T::bounds_spring` and `T::bounds_force` say;
/// tests/unit/contact/test_slip_rules.cpp checks each model for what it claims.
/// Models: elastic_cap, elastic_cap_damped_sticking, total_cap_elastic_share.
template <class T>
concept SlipRule = requires(vec3& s, const vec3& v, real k, lane3& sl, const lane3& vl, const lane& kl) {
  { T::force(s, v, k, k, k) } -> std::same_as<vec3>;
  { T::force(sl, vl, kl, kl, kl) } -> std::same_as<lane3>;
  { T::bounds_spring } -> std::convertible_to<bool>;
  { T::bounds_force } -> std::convertible_to<bool>;
}
&&(T::bounds_spring || T::bounds_force);

static_assert(SlipRule<elastic_cap> && SlipRule<elastic_cap_damped_sticking> &&
              SlipRule<total_cap_elastic_share>);

}  // namespace granulartriax::contact
