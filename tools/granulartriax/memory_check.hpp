// SPDX-License-Identifier: MIT
// The memory a test will need, estimated from its config before it starts, against the machine's.
#pragma once

#include "run_config.hpp"
#include "tool_support.hpp"

#include <granulartriax/core/error.hpp>
#include <granulartriax/material/presets.hpp>
#include <granulartriax/triaxial/specimen.hpp>

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>

namespace granulartriax::tool {

/// Bytes a test holds per particle, beads and membrane alike: the paper-size 3 mm test peaks at
/// 44.8 MB for 16,295 particles (bench/README.md, "Time to result"), 2.75 kB each with the
/// program's own few MB; rounded up.
inline constexpr double bytes_per_particle = 3e3;

/// The particles a test of `c` will hold: its grains (none counted when it starts from a
/// consolidated file, whose reader bounds them) and the membrane's, a hexagonal sheet of
/// particles of radius r_m around the mould over the specimen's estimated height.
struct run_size {
  double grains = 0, membrane_particles = 0;
  double height = 0;  ///< estimated from the amount [m]
};

/// Estimates the size of a test of `c`, whose parameters the protocol has accepted.
inline run_size estimate_run_size(const run_config& c) {
  const material::paper_materials paper = material::paper_table_1(c.test.youngs_scale);
  triaxial::specimen_params s = c.test.specimen;
  s.material = paper.glass;
  run_size r;
  const double area = std::numbers::pi * s.mould_radius * s.mould_radius;
  double volume = 0;  // of the grains [m^3]
  for (const auto& layer : triaxial::plan_specimen(s, paper.table)) {
    volume += static_cast<double>(layer.count) * layer.mean_volume;
    if (c.consolidated.empty()) r.grains += static_cast<double>(layer.count);
  }
  r.height = s.basis == triaxial::amount_basis::height ? s.amount : volume / (area * s.packing_fraction);
  const double rm = c.test.membrane_particle_radius;  // > 0: the config reader checked it
  // A ring pitch of sqrt(3) r_m between rings of particles 2 r_m apart.
  r.membrane_particles = 2 * std::numbers::pi * s.mould_radius * r.height / (2 * rm * std::sqrt(3.0) * rm);
  return r;
}

/// The machine's physical memory [bytes] (0 when the system does not say).
inline double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0;
}

/// Throws config_error naming the keys that size the test when `jobs` tests like `c` at once
/// would need more memory than the machine has (a 1e6 m mould, an amount of 1e9 grains): before
/// anything is allocated, instead of std::bad_alloc in the middle of the run.
inline void check_memory(const run_config& c, std::size_t jobs = 1) {
  if (!(c.test.membrane_particle_radius > 0)) return;  // (the protocol names it)
  const run_size r = estimate_run_size(c);
  const double need = static_cast<double>(jobs) * (r.grains + r.membrane_particles) * bytes_per_particle;
  const double have = physical_memory_bytes();
  if (have > 0 && !(need <= have))
    throw config_error(format(  // (no label: locate_keys() would read its words as keys)
        "specimen.amount, specimen.mould_radius and membrane.particle_radius ask for about %.3g grains "
        "and %.3g membrane particles (a specimen about %.3g m high)%s: about %.3g GB at %.0f kB per "
        "particle, more than this machine's %.3g GB",
        r.grains, r.membrane_particles, r.height, jobs > 1 ? format(", %zu tests at once", jobs).c_str() : "",
        need / 1e9, bytes_per_particle / 1e3, have / 1e9));
}

}  // namespace granulartriax::tool
