// SPDX-License-Identifier: MIT
// granulartriax_bench: particle-steps per second of the paper's contact law (eq. 1-5) on dense
// packings of 3 mm glass beads settled in the mould, at dt = 3.0e-7 s (0.2 of the Rayleigh step).
//
//   granulartriax_bench [--packing=FILE.csv --cylinder-radius=R] [Google Benchmark flags]
//   granulartriax_bench [--packing=...] --profile-steps=S   (S steps per packing, 1 thread, for
//       valgrind --tool=callgrind --toggle-collect='*profiled_steps*'; no Google Benchmark run)
//
// Without --packing it makes seeded packings of 5,000 and 20,000 beads (poured and settled under
// gravity; cached as granulartriax_bench_packing_<N>.csv in the working folder, so another code
// can run exactly the same packing). With --packing it runs that snapshot (id,x,y,z,radius in
// metres) in a cylinder of radius R [m] around the z axis with a floor at z = 0.
#include <granulartriax/analysis/packing_fraction.hpp>
#include <granulartriax/granulartriax.hpp>
#include <granulartriax/io/snapshot_csv.hpp>
#include <granulartriax/triaxial/cylinder_fill.hpp>
#include <granulartriax/triaxial/settle.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace granulartriax;

namespace {

constexpr double bead_radius = 0.0015;  // the paper's 3 mm beads [m]
constexpr double time_step = 3.0e-7;    // [s]

struct packing {
  std::string name;
  io::snapshot beads;
  double cylinder_radius = 0;  // [m]
};

/// The mould for N beads: 19 mm radius (the paper's 38 mm specimen) for 5,000, widened with
/// sqrt(N / 5000) so that every packing is about 0.1 m tall.
double mould_radius(std::size_t n) { return 0.019 * std::sqrt(static_cast<double>(n) / 5000.0); }

/// The beads in cell order (cells of one diameter, x fastest, then y, then z), the order the
/// simulation's periodic re-sort gives them. A settled packing never rebuilds its neighbour list,
/// so it would otherwise keep the file's order (random for LIGGGHTS' packings); LIGGGHTS sorts
/// its atoms by bin when a run starts, so both codes run sorted.
std::vector<std::size_t> spatial_order(const io::snapshot& beads) {
  const double h = 2 * bead_radius;
  vec3 lo = vec3::Constant(1e300);
  for (const vec3& x : beads.position) lo = lo.cwiseMin(x);
  auto cell = [&](const vec3& x, int a) { return static_cast<long>(std::floor((x[a] - lo[a]) / h)); };
  std::vector<std::size_t> order(beads.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const vec3& x = beads.position[a];
    const vec3& y = beads.position[b];
    return std::tuple(cell(x, 2), cell(x, 1), cell(x, 0)) < std::tuple(cell(y, 2), cell(y, 1), cell(y, 0));
  });
  return order;
}

simulation::simulation<> make_simulation(const packing& p, int threads) {
  auto paper = material::paper_table_1();
  simulation::simulation<> sim(paper.table, {.time_step = time_step, .skin = 0.1 * 2 * bead_radius,
                                             .threads = threads});
  for (std::size_t i : spatial_order(p.beads))
    sim.add_particle({.id = p.beads.id[i], .position = p.beads.position[i], .radius = p.beads.radius[i],
                      .material = paper.glass});
  sim.add_plane({.name = "floor", .material = paper.glass});
  sim.add_cylinder({.name = "mould", .radius = p.cylinder_radius, .material = paper.glass});
  return sim;
}

/// Marks a cache written by the current pour; a file without it (an older pour) is made again.
constexpr const char* pour_tag = "pour: spacing 1.08, jitter 0.035, speed 0.3 m/s, dt 7.5e-7 s, settled to 1e-4 m g d";

/// Whether the first line of `file` carries pour_tag.
bool current_pour(const std::string& file) {
  std::ifstream in(file);
  std::string first;
  return std::getline(in, first) && first.find(pour_tag) != std::string::npos;
}

/// Pours n beads into the mould and settles them (seeded: the same n, the same packing), with the
/// pour of examples/02_settle_in_cylinder: a loose jittered lattice (spacing 1.08 d, jitter
/// 0.035 d) with random initial velocities of 0.3 m/s, which collapses into a random packing, at
/// dt = 7.5e-7 s until the kinetic energy is below 1e-4 m g d per bead (after at least 0.1 s).
/// An earlier version settled a tight lattice (spacing 1.02, jitter 0.005, at rest) into stacked
/// columns; such a cache lacks pour_tag and is replaced. The file is written in cell order
/// (spatial_order), so every code that reads it starts from the same memory order.
packing make_packing(std::size_t n) {
  const std::string file = "granulartriax_bench_packing_" + std::to_string(n) + ".csv";
  packing p{"settled_" + std::to_string(n), {}, mould_radius(n)};
  if (std::filesystem::exists(file) && current_pour(file)) {
    p.beads = io::read_snapshot_csv(file);
    return p;
  }
  std::fprintf(stderr, "granulartriax_bench: pouring %zu beads into a mould of radius %.4f m (once; cached in %s)\n",
               n, p.cylinder_radius, file.c_str());
  auto paper = material::paper_table_1();
  simulation::simulation<> sim(paper.table, {.time_step = 7.5e-7});
  for (const auto& x : triaxial::fill_cylinder({.count = n, .radius = bead_radius, .cylinder_radius = p.cylinder_radius,
                                                .spacing = 1.08, .jitter = 0.035, .speed = 0.3, .seed = 2026,
                                                .material = paper.glass}))
    sim.add_particle(x);
  sim.add_plane({.name = "floor", .material = paper.glass});
  sim.add_cylinder({.name = "mould", .radius = p.cylinder_radius, .material = paper.glass});
  const auto r = triaxial::settle(sim, {.energy_ratio = 1e-4, .min_time = 0.1, .max_time = 2.0});
  double top = 0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) top = std::max(top, sim.particles().position.z[i]);
  const double d = 2 * bead_radius;
  const double phi = analysis::packing_fraction(
      sim.particles(), {.radius = p.cylinder_radius - 2 * d, .z_min = 2 * d, .z_max = top - 2 * d}, d / 20);
  const double z = 2.0 * static_cast<double>(sim.pair_stats().contacts) / static_cast<double>(n);
  std::fprintf(stderr, "granulartriax_bench: settled after %.3f s of simulated time; bulk solid fraction %.3f, "
                       "%.2f contacts per bead\n", r.time, phi, z);
  const io::snapshot settled = io::snapshot_of(sim.particles());
  for (std::size_t i : spatial_order(settled)) {
    p.beads.id.push_back(settled.id[i]);
    p.beads.position.push_back(settled.position[i]);
    p.beads.radius.push_back(settled.radius[i]);
    p.beads.species.push_back(settled.species[i]);
  }
  char comment[320];
  std::snprintf(comment, sizeof comment,
                "granulartriax_bench packing (%s): 3 mm glass beads, floor z = 0, cylinder radius %.6f m, "
                "bulk solid fraction %.3f, %.2f contacts per bead",
                pour_tag, p.cylinder_radius, phi, z);
  io::write_snapshot_csv(file, p.beads, comment);
  return p;
}

void run_packing(benchmark::State& state, const packing* p, int threads) {
  auto sim = make_simulation(*p, threads);
  sim.run(200);  // warm-up: the list reaches its working size, history fills
  const std::size_t rebuilds = sim.neighbours().rebuilds();
  for (auto _ : state) sim.step();
  const auto n = static_cast<double>(p->beads.size());
  state.counters["particle_steps_per_second"] =
      benchmark::Counter(n * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["N"] = n;
  state.counters["threads"] = sim.threads();
  state.counters["contacts_per_particle"] = static_cast<double>(sim.pair_stats().contacts) / n;
  state.counters["rebuilds"] = static_cast<double>(sim.neighbours().rebuilds() - rebuilds);
}

/// The steps a profiler counts: a function of its own, so callgrind can collect only these.
[[gnu::noinline]] void profiled_steps(simulation::simulation<>& sim, std::size_t steps) { sim.run(steps); }

/// --profile-steps: the warm-up of run_packing, then `steps` steps inside profiled_steps().
void profile_packing(const packing& p, std::size_t steps) {
  auto sim = make_simulation(p, 1);
  sim.run(200);
  const std::size_t rebuilds = sim.neighbours().rebuilds();
  const std::clock_t cpu0 = std::clock();
  const auto wall0 = std::chrono::steady_clock::now();
  profiled_steps(sim, steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const double n = static_cast<double>(p.beads.size());
  std::printf("%s: N=%zu steps=%zu seconds=%.4f particle_steps_per_second=%.0f cpu/wall=%.2f "
              "contacts_per_particle=%.3f rebuilds=%zu\n",
              p.name.c_str(), p.beads.size(), steps, wall, n * static_cast<double>(steps) / wall, cpu / wall,
              static_cast<double>(sim.pair_stats().contacts) / n, sim.neighbours().rebuilds() - rebuilds);
}

std::string take_flag(int& argc, char** argv, const char* name) {
  const std::size_t len = std::strlen(name);
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], name, len) == 0 && argv[i][len] == '=') {
      std::string value = argv[i] + len + 1;
      for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
      --argc;
      return value;
    }
  return {};
}

} // namespace

int main(int argc, char** argv) try {
  const std::string file = take_flag(argc, argv, "--packing");
  const std::string radius = take_flag(argc, argv, "--cylinder-radius");
  const std::string profile = take_flag(argc, argv, "--profile-steps");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  static std::vector<packing> packings;
  if (!file.empty()) {
    if (radius.empty()) throw config_error("granulartriax_bench: --packing needs --cylinder-radius=R (metres)");
    packings.push_back({std::filesystem::path(file).stem().string(), io::read_snapshot_csv(file), std::stod(radius)});
  } else {
    for (std::size_t n : {5000u, 20000u}) packings.push_back(make_packing(n));
  }
  if (!profile.empty()) {
    for (const auto& p : packings) profile_packing(p, std::stoul(profile));
    return 0;
  }
#ifdef _OPENMP
  const int all = omp_get_max_threads();
#else
  const int all = 1;
#endif
  for (const auto& p : packings)
    for (int threads : {1, all}) {
      benchmark::RegisterBenchmark(("dense_packing/" + p.name + "/threads:" + std::to_string(threads)).c_str(),
                                   run_packing, &p, threads)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()  // wall time: CPU time of the main thread would hide the other threads
          ->MinTime(3.0);
      if (all == 1) break;
    }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "granulartriax_bench: %s\n", e.what());
  return 1;
}
