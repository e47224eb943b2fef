// SPDX-License-Identifier: MIT
// The paper's glass bead (Table 1: e = 0.7, mu_s = 0.5, mu_r = 0.01) in oblique impacts on a
// glass plane and on an equal bead: the rebound against Chung & Ooi's rigid-body limits in gross
// sliding, its independence of where within a step the contact starts, and the LIGGGHTS-
// compatible law against LIGGGHTS 3.8's own run of the same sweep (tests/numeric/data). The
// convergence in dt down to 1e-4 of the Rayleigh step is in slow/test_oblique_dt_sweep.cpp.
#include "oblique.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace granulartriax;
using test::oblique_case;
using test::oblique_impact;

TEST_CASE("oblique glass impact: gross sliding gives the rigid-body spin within 0.5%", "[numeric][oblique]") {
  // Chung & Ooi (2011), verification.md: in gross sliding (Theta1 >= 7) Omega = 5 and
  // Theta2 = Theta1 - 7. A rolling torque mu_r F_n R against the spin takes mu_r / mu_s of the
  // friction torque mu_s F_n R away: Omega = 5 (1 - mu_r / mu_s).
  for (double e : {0.7, 0.98}) {
    for (double deg : {75.0, 80.0, 85.0}) {
      for (double mu_r : {0.0, 0.01}) {
        DYNAMIC_SECTION("plane, e " << e << ", " << deg << " deg, mu_r " << mu_r) {
          const auto r = oblique_impact({.incidence_deg = deg, .restitution = e, .rolling = mu_r});
          INFO("Theta1 " << r.theta1 << " Theta2 " << r.theta2 << " Omega " << r.omega);
          REQUIRE(r.theta1 >= 7);
          CHECK(r.omega == Approx(5 * (1 - mu_r / 0.5)).epsilon(0.005));
          if (mu_r == 0) CHECK(r.theta2 == Approx(r.theta1 - 7).margin(0.005 * r.theta1));
        }
      }
    }
  }
  // Two beads: while they slide past each other the line of centres turns by about
  // v_t t_contact / 2R (1.7 % of a radian for glass at 85 degrees and 3.9 m/s), which the
  // rigid-body limit (an instantaneous impact) does not have, and tan(theta) magnifies it in the
  // normal rebound: Omega is 4.56 there for glass. Beads 1000 times stiffer touch 16 times
  // shorter; at 75 and 80 degrees that leaves 0.2 % and 0.4 % (at 85, still 1 %).
  for (double e : {0.7, 0.98}) {
    for (double deg : {75.0, 80.0}) {
      for (double mu_r : {0.0, 0.01}) {
        DYNAMIC_SECTION("bead on bead, 1000 times stiffer, e " << e << ", " << deg << " deg, mu_r " << mu_r) {
          const auto r = oblique_impact(
              {.incidence_deg = deg, .restitution = e, .rolling = mu_r, .youngs = 70e12, .on_bead = true});
          INFO("Theta1 " << r.theta1 << " Omega " << r.omega);
          REQUIRE(r.theta1 >= 7);
          CHECK(r.omega == Approx(5 * (1 - mu_r / 0.5)).epsilon(0.005));
        }
      }
    }
  }
}

TEST_CASE("oblique glass impact: the rebound does not depend on where within a step the contact starts",
          "[numeric][oblique]") {
  // The start gap moves by quarters of one step's approach, v_n dt. The spread is what a first-
  // order method leaves at that dt: under 1.5 % of max(1, value) at 0.2 of the Rayleigh step
  // and under 0.3 % at 0.02 (the slip rule that set the spring from the damped force changed
  // the spin by 7-16 % here).
  for (bool bead : {false, true}) {
    for (double fraction : {0.2, 0.02}) {
      for (double deg : {5.0, 25.0, 45.0, 65.0, 85.0}) {
        DYNAMIC_SECTION((bead ? "bead" : "plane")
                        << ", dt " << fraction << " of Rayleigh, " << deg << " deg") {
          const double tolerance = fraction > 0.1 ? 0.015 : 0.003;
          std::vector<test::oblique_rebound> runs;
          for (int quarter = 0; quarter < 4; ++quarter) {
            oblique_case c{.incidence_deg = deg, .step_fraction = fraction, .on_bead = bead};
            const double dt =
                fraction * integrate::rayleigh_time_step(test::glass_radius, c.youngs, 0.22, 2500);
            c.start_gap += quarter / 4.0 * dt * c.speed * std::cos(deg * 3.141592653589793 / 180);
            runs.push_back(oblique_impact(c));
          }
          for (const auto& r : runs) {
            INFO("Omega " << r.omega << " against " << runs[0].omega << ", Theta2 " << r.theta2 << " against "
                          << runs[0].theta2);
            CHECK(std::abs(r.omega - runs[0].omega) <= tolerance * std::max(1.0, runs[0].omega));
            CHECK(std::abs(r.theta2 - runs[0].theta2) <= tolerance * std::max(1.0, r.theta1));
            CHECK(std::abs(r.normal_restitution - runs[0].normal_restitution) <= tolerance);
          }
        }
      }
    }
  }
}

namespace {

struct liggghts_row {
  double deg, dt, vx, vz, omega_y;
};

std::vector<liggghts_row> liggghts_table() {
  const std::string path = std::string(GRANULARTRIAX_NUMERIC_DATA) + "/liggghts_oblique_impact.csv";
  std::ifstream in(path);
  REQUIRE(in);
  std::vector<liggghts_row> rows;
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      REQUIRE(line == "incidence_deg,dt_s,vx_out_m_s,vz_out_m_s,omega_y_out_rad_s");
      header = true;
      continue;
    }
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    liggghts_row r{};
    s >> r.deg >> r.dt >> r.vx >> r.vz >> r.omega_y;
    REQUIRE(s);
    rows.push_back(r);
  }
  REQUIRE(rows.size() >= 17);
  return rows;
}

}  // namespace

TEST_CASE(
    "oblique glass impact: the LIGGGHTS-compatible law reproduces LIGGGHTS 3.8 within 1% at every angle",
    "[numeric][oblique][liggghts]") {
  // bench/liggghts/oblique_sweep.sh ran `model hertz tangential history rolling_friction cdt`
  // on a primitive plane, the same case; its velocities and spin after the impact.
  const double rayleigh = integrate::rayleigh_time_step(test::glass_radius, 70e9, 0.22, 2500);
  for (const auto& row : liggghts_table()) {
    if (row.dt < 5e-10) continue;  // the dt = 1e-10 s rows show LIGGGHTS' own convergence
    DYNAMIC_SECTION(row.deg << " deg") {
      const oblique_case c{.incidence_deg = row.deg, .step_fraction = row.dt / rayleigh};
      const auto ours = oblique_impact<contact::liggghts_hertz_history_cdt>(c);
      const double vn = c.speed * std::cos(row.deg * 3.141592653589793 / 180);
      const double vt = c.speed * std::sin(row.deg * 3.141592653589793 / 180);
      // Our rebound's velocities and spin back from the normalised values.
      const double scale = c.friction * (1 + c.restitution) * vn;
      const double omega_y = ours.omega * scale / (2 * test::glass_radius);
      const double vz = ours.normal_restitution * vn;
      const double vx = ours.tangential_restitution * vt + test::glass_radius * omega_y;
      // The issue asked for 1 %; the two codes agree to about 1e-5. What is left is how each
      // turns the spring and where it puts a wall's lever (docs/contact-model.md, "Variants").
      CHECK(vx == Approx(row.vx).epsilon(1e-3));
      CHECK(vz == Approx(row.vz).epsilon(1e-3));
      CHECK(omega_y == Approx(row.omega_y).epsilon(1e-3));
      // The default law differs from LIGGGHTS' where the damping at contact onset exceeds the
      // Coulomb limit, which LIGGGHTS lets through: 20 % in spin at 20 degrees, 5 % at 80.
      if ((row.deg == 20 || row.deg == 80) && row.dt > 5e-10) {
        const auto paper = oblique_impact(c);
        CHECK(std::abs(paper.omega / ours.omega - 1) > 0.04);
      }
    }
  }
}
