// SPDX-License-Identifier: MIT
// The paper's glass bead in oblique impacts (tests/support/oblique.hpp) as dt goes from 0.2 of
// the Rayleigh step down to 1e-4 of it: each slip rule's rebound angle, spin and tangential
// restitution converge, at first order, to the values of the finest steps. The expectations
// come from the converged sequence (the run at 1e-4 and its agreement with 2e-4), not from one
// run of the code at one dt.
#include "oblique.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace granulartriax;
using test::oblique_case;
using test::oblique_impact;

namespace {

/// With `first_order`, the bounds below on every dt; without, only that the finest two agree to
/// 5e-4 and that the error falls at least threefold from 0.01 to 1e-3 of the Rayleigh step
/// (the variants converge more slowly where the damping exceeds the Coulomb limit at onset: the
/// total cap's error falls as about dt^0.6 at 15 degrees).
template <class Law>
void check_converges(const oblique_case& base, bool first_order = true) {
  auto at = [&](double fraction) {
    oblique_case c = base;
    c.step_fraction = fraction;
    return oblique_impact<Law>(c);
  };
  const auto finest = at(1e-4);
  const auto fine = at(2e-4);
  const double spin_scale = std::max(1.0, finest.omega);
  const double theta_scale = std::max(1.0, finest.theta1);
  INFO("converged: Omega " << finest.omega << ", Theta2 " << finest.theta2 << ", e_t "
                           << finest.tangential_restitution << ", rebound angle "
                           << finest.rebound_angle_deg);
  // The finest two agree to 1e-4: the sequence has converged there.
  const double agree = first_order ? 1e-4 : 5e-4;
  CHECK(std::abs(fine.omega - finest.omega) <= agree * spin_scale);
  CHECK(std::abs(fine.theta2 - finest.theta2) <= agree * theta_scale);
  // First order: the error falls in proportion to dt, from at most 6.5 % at 0.2 of the Rayleigh
  // step to 0.35 % at 0.01 (each measure against its scale: the spin against max(1, Omega),
  // Theta2 against max(1, Theta1), e_t as it is, the rebound angle against 90 degrees). At
  // coarse steps the error need not fall monotonically (at 15 degrees it is smaller at 0.2 than
  // at 0.05, by cancellation), but from 0.01 to 1e-3 it falls at least threefold.
  const auto error_of = [&](const test::oblique_rebound& r) {
    return std::max({std::abs(r.omega - finest.omega) / spin_scale,
                     std::abs(r.theta2 - finest.theta2) / theta_scale,
                     std::abs(r.tangential_restitution - finest.tangential_restitution),
                     std::abs(r.rebound_angle_deg - finest.rebound_angle_deg) / 90});
  };
  double error_at_0_01 = 0;
  for (double fraction : {0.2, 0.05, 0.01, 1e-3}) {
    const auto r = at(fraction);
    const double bound = 0.3 * fraction + 5e-4;
    INFO("dt " << fraction << " of Rayleigh: Omega " << r.omega << ", Theta2 " << r.theta2 << ", e_t "
               << r.tangential_restitution << ", rebound angle " << r.rebound_angle_deg);
    if (first_order) {
      CHECK(std::abs(r.omega - finest.omega) <= bound * spin_scale);
      CHECK(std::abs(r.theta2 - finest.theta2) <= bound * theta_scale);
      CHECK(std::abs(r.tangential_restitution - finest.tangential_restitution) <= bound);
      CHECK(std::abs(r.rebound_angle_deg - finest.rebound_angle_deg) <= bound * 90);
    }
    if (fraction == 0.01) error_at_0_01 = error_of(r);
    if (fraction == 1e-3) CHECK(error_of(r) <= std::max(error_at_0_01 / 3, 1e-4));
  }
}

}  // namespace

TEST_CASE("oblique glass impact: the default slip rule converges in dt, plane and bead, e = 0.7 and 0.98",
          "[numeric][oblique][slow]") {
  for (bool bead : {false, true}) {
    for (double e : {0.7, 0.98}) {
      for (double deg = 5; deg <= 85; deg += 10) {
        DYNAMIC_SECTION((bead ? "bead" : "plane") << ", e " << e << ", " << deg << " deg") {
          check_converges<contact::hertz_mindlin_rolling>(
              {.incidence_deg = deg, .restitution = e, .on_bead = bead});
        }
      }
    }
  }
}

TEST_CASE("oblique glass impact: the other slip rules converge in dt too", "[numeric][oblique][slow]") {
  using total_cap = contact::contact_model<contact::hertz, contact::restitution_damping,
                                           contact::mindlin<contact::total_cap_elastic_share>,
                                           contact::constant_torque_rolling>;
  for (double deg : {15.0, 45.0, 85.0}) {
    DYNAMIC_SECTION("LIGGGHTS' tangential history, plane, " << deg << " deg") {
      check_converges<contact::liggghts_hertz_history_cdt>({.incidence_deg = deg}, false);
    }
    DYNAMIC_SECTION("the total cap with the elastic share, bead, " << deg << " deg") {
      check_converges<total_cap>({.incidence_deg = deg, .on_bead = true}, false);
    }
  }
}
