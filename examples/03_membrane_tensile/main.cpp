// SPDX-License-Identifier: MIT
// Example 03: the paper's membrane calibration, a uniaxial tensile test of an 8 mm x 4 mm strip of
// bonded membrane particles. Prints the force-extension curve and the strip stiffness beside the
// lattice theory of docs/membrane.md, then the same test on finer lattices.
//   03_membrane_tensile [r_m in mm, default 0.5] [k_n N/m, default 300] [k_t N/m, default 150]
#include <granulartriax/material/presets.hpp>
#include <granulartriax/membrane/membrane.hpp>
#include <granulartriax/membrane/strip_tensile.hpp>

#include <cstdio>
#include <cstdlib>
#include <exception>

using namespace granulartriax;

namespace {

membrane::strip_tensile_result pull(const material::paper_materials& p, double r, double k_n, double k_t) {
  membrane::strip_tensile_params q;
  q.strip.length = 8e-3;  // between the grips, along the bonds of each row
  q.strip.width = 4e-3;
  q.strip.particle_radius = r;
  q.strip.material = p.membrane;  // Table 1: E 0.25 GPa, nu 0.25, rho 1100 kg/m^3
  q.law = {.normal_stiffness = k_n, .tangential_stiffness = k_t};
  q.strain = 1e-3;  // a slow pull to 0.1 % over 3 periods of the strip's first mode
  return membrane::strip_tensile(p.table, q);
}

}  // namespace

int main(int argc, char** argv) try {
  const double r = argc > 1 ? std::atof(argv[1]) * 1e-3 : 0.5e-3;
  const double k_n = argc > 2 ? std::atof(argv[2]) : 300;
  const double k_t = argc > 3 ? std::atof(argv[3]) : 150;
  const auto p = material::paper_table_1();

  const auto res = pull(p, r, k_n, k_t);
  const auto& l = res.layout;
  std::printf("Uniaxial tensile test of an 8 mm x 4 mm membrane strip (paper section 3.2)\n");
  std::printf("bonds: k_n = %g N/m, k_t = %g N/m; particles r_m = %g mm\n", k_n, k_t, r * 1e3);
  std::printf("lattice: %zu rows x %zu particles = %zu particles, %zu bonds; rows along the pull\n", l.rows,
              l.per_row, l.particles, res.bonds);
  std::printf("         it stands for a sheet %.4f mm wide, %.4f mm between the grips\n", l.width * 1e3,
              l.gauge_length * 1e3);
  std::printf("DEM: dt = %.3g s, %zu steps; first longitudinal mode T_1 = %.3g s\n\n", res.time_step,
              res.steps, res.first_period);

  std::printf("force-extension curve (the right grip pulled at constant speed, the left one fixed)\n");
  std::printf("%16s %16s\n", "extension [um]", "force [mN]");
  for (std::size_t k = 0; k < res.curve_force.size(); ++k)
    std::printf("%16.4f %16.5f\n", res.curve_extension[k] * 1e6, res.curve_force[k] * 1e3);
  std::printf("held at %.4f um: pulled grip %.5f mN, fixed grip %.5f mN\n\n", res.extension * 1e6,
              res.force * 1e3, res.reaction * 1e3);

  const auto& m = res.moduli;
  std::printf("strip stiffness, measured F / Delta:         %9.3f N/m (slope of the pull: %.3f N/m)\n",
              res.stiffness, res.loading_stiffness);
  std::printf("theory E t W / L, the lattice's W x L:       %9.3f N/m (%+.2f %%)\n", res.derived_stiffness,
              100 * (res.stiffness / res.derived_stiffness - 1));
  std::printf("theory E t W / L, W = 4 mm, L = 8 mm:        %9.3f N/m (%+.2f %%)\n", res.nominal_stiffness,
              100 * (res.stiffness / res.nominal_stiffness - 1));
  std::printf("lattice: E t = %.3f N/m, nu = %.4f (E t = 2 sqrt(3) k_n (k_n + k_t) / (3 k_n + k_t))\n\n",
              m.youngs_thickness, m.poisson_ratio);

  std::printf("refinement: the same strip on finer lattices (the edge effect shrinks)\n");
  std::printf("%9s %9s %8s %11s %11s %8s %11s %8s\n", "r_m [mm]", "particles", "bonds", "K DEM", "K lattice",
              "error", "K 4x8 mm", "error");
  for (double rr : {0.5e-3, 0.25e-3, 0.125e-3, 0.0625e-3}) {
    const auto q = pull(p, rr, k_n, k_t);
    std::printf("%9.4f %9zu %8zu %11.3f %11.3f %7.2f%% %11.3f %7.2f%%\n", rr * 1e3, q.layout.particles,
                q.bonds, q.stiffness, q.derived_stiffness, 100 * (q.stiffness / q.derived_stiffness - 1),
                q.nominal_stiffness, 100 * (q.stiffness / q.nominal_stiffness - 1));
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "03_membrane_tensile: %s\n", e.what());
  return 1;
}
