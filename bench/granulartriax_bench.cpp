// SPDX-License-Identifier: MIT
// granulartriax_bench: particle-steps per second of the paper's contact law (eq. 1-5) on dense
// packings of 3 mm glass beads settled in the mould, at dt = 3.0e-7 s (0.2 of the Rayleigh step).
//
//   granulartriax_bench [--packing=FILE.csv --cylinder-radius=R] [Google Benchmark flags]
//
// Without --packing it makes seeded packings of 5,000 and 20,000 beads (poured and settled under
// gravity; cached as granulartriax_bench_packing_<N>.csv in the working folder, so another code
// can run exactly the same packing). With --packing it runs that snapshot (id,x,y,z,radius in
// metres) in a cylinder of radius R [m] around the z axis with a floor at z = 0.
#include <granulartriax/granulartriax.hpp>
#include <granulartriax/io/snapshot_csv.hpp>
#include <granulartriax/triaxial/cylinder_fill.hpp>
#include <granulartriax/triaxial/settle.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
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

simulation::simulation<> make_simulation(const packing& p, int threads) {
  auto paper = material::paper_table_1();
  simulation::simulation<> sim(paper.table, {.time_step = time_step, .skin = 0.1 * 2 * bead_radius,
                                             .threads = threads});
  for (std::size_t i = 0; i < p.beads.size(); ++i)
    sim.add_particle({.id = p.beads.id[i], .position = p.beads.position[i], .radius = p.beads.radius[i],
                      .material = paper.glass});
  sim.add_plane({.name = "floor", .material = paper.glass});
  sim.add_cylinder({.name = "mould", .radius = p.cylinder_radius, .material = paper.glass});
  return sim;
}

/// Pours n beads into the mould and settles them (seeded: the same n, the same packing).
packing make_packing(std::size_t n) {
  const std::string file = "granulartriax_bench_packing_" + std::to_string(n) + ".csv";
  packing p{"settled_" + std::to_string(n), {}, mould_radius(n)};
  if (std::filesystem::exists(file)) {
    p.beads = io::read_snapshot_csv(file);
    return p;
  }
  std::fprintf(stderr, "granulartriax_bench: pouring %zu beads into a mould of radius %.4f m (once; cached in %s)\n",
               n, p.cylinder_radius, file.c_str());
  auto paper = material::paper_table_1();
  simulation::simulation<> sim(paper.table, {.time_step = 6e-7});
  for (const auto& x : triaxial::fill_cylinder({.count = n, .radius = bead_radius, .cylinder_radius = p.cylinder_radius,
                                                .spacing = 1.02, .jitter = 0.005, .seed = 2026, .material = paper.glass}))
    sim.add_particle(x);
  sim.add_plane({.name = "floor", .material = paper.glass});
  sim.add_cylinder({.name = "mould", .radius = p.cylinder_radius, .material = paper.glass});
  const auto r = triaxial::settle(sim, {.energy_ratio = 1e-4, .min_time = 0.05, .max_time = 2.0});
  std::fprintf(stderr, "granulartriax_bench: settled after %.3f s of simulated time\n", r.time);
  p.beads = io::snapshot_of(sim.particles());
  io::write_snapshot_csv(file, p.beads, "granulartriax_bench packing: 3 mm glass beads, floor z = 0, cylinder radius " +
                                            std::to_string(p.cylinder_radius) + " m");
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
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  static std::vector<packing> packings;
  if (!file.empty()) {
    if (radius.empty()) throw config_error("granulartriax_bench: --packing needs --cylinder-radius=R (metres)");
    packings.push_back({std::filesystem::path(file).stem().string(), io::read_snapshot_csv(file), std::stod(radius)});
  } else {
    for (std::size_t n : {5000u, 20000u}) packings.push_back(make_packing(n));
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
