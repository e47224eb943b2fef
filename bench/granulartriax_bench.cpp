// SPDX-License-Identifier: MIT
// granulartriax_bench: particle-steps per second of the paper's contact law (eq. 1-5) on dense
// packings of 3 mm glass beads settled in the mould, at dt = 3.0e-7 s (0.2 of the Rayleigh step).
//
//   granulartriax_bench [--packing=FILE.csv --cylinder-radius=R] [Google Benchmark flags]
//   granulartriax_bench [--packing=...] --profile-steps=S [--threads=T]   (S steps per packing on
//       T threads, 1 unless given, for valgrind --tool=callgrind --toggle-collect='*profiled_steps*'
//       and for bench/thread_scaling.sh; no Google Benchmark run)
//   granulartriax_bench --benchmark_filter=confined   (only the specimen in its membrane)
//
// Without --packing it makes seeded packings of 5,000 and 20,000 beads (poured and settled under
// gravity; cached as granulartriax_bench_packing_<N>.csv in the working folder, so another code
// can run exactly the same packing). With --packing it runs that snapshot (id,x,y,z,radius in
// metres) in a cylinder of radius R [m] around the z axis with a floor at z = 0.
#include <granulartriax/analysis/packing_fraction.hpp>
#include <granulartriax/granulartriax.hpp>
#include <granulartriax/io/checkpoint_file.hpp>
#include <granulartriax/io/snapshot_csv.hpp>
#include <granulartriax/triaxial/cylinder_fill.hpp>
#include <granulartriax/triaxial/settle.hpp>
#include <granulartriax/triaxial/triaxial_protocol.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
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
  std::size_t pour = 0;  // beads still to pour (or read from the cache) on first use; 0: `beads` is ready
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
  simulation::simulation<> sim(paper.table,
                               {.time_step = time_step, .skin = 0.1 * 2 * bead_radius, .threads = threads});
  for (std::size_t i : spatial_order(p.beads))
    sim.add_particle({.id = p.beads.id[i],
                      .position = p.beads.position[i],
                      .radius = p.beads.radius[i],
                      .material = paper.glass});
  sim.add_plane({.name = "floor", .material = paper.glass});
  sim.add_cylinder({.name = "mould", .radius = p.cylinder_radius, .material = paper.glass});
  return sim;
}

/// Marks a cache written by the current pour; a file without it (an older pour) is made again.
constexpr const char* pour_tag =
    "pour: spacing 1.08, jitter 0.035, speed 0.3 m/s, dt 7.5e-7 s, settled to 1e-4 m g d";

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
  packing p{"settled_" + std::to_string(n), {}, mould_radius(n), 0};
  if (std::filesystem::exists(file) && current_pour(file)) {
    p.beads = io::read_snapshot_csv(file);
    return p;
  }
  std::fprintf(stderr,
               "granulartriax_bench: pouring %zu beads into a mould of radius %.4f m (once; cached in %s)\n",
               n, p.cylinder_radius, file.c_str());
  auto paper = material::paper_table_1();
  simulation::simulation<> sim(paper.table, {.time_step = 7.5e-7});
  for (const auto& x : triaxial::fill_cylinder({.count = n,
                       .radius = bead_radius,
                       .cylinder_radius = p.cylinder_radius,
                       .spacing = 1.08,
                       .jitter = 0.035,
                       .speed = 0.3,
                       .seed = 2026,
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
  std::fprintf(stderr,
               "granulartriax_bench: settled after %.3f s of simulated time; bulk solid fraction %.3f, "
               "%.2f contacts per bead\n",
               r.time, phi, z);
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

/// The packing, poured (or read from its cache) on first use: a run filtered to other
/// benchmarks (--benchmark_filter=confined) pours nothing.
const packing& ready(packing& p) {
  if (p.pour != 0) p = make_packing(p.pour);
  return p;
}

void run_packing(benchmark::State& state, packing* p, int threads) {
  auto sim = make_simulation(ready(*p), threads);
  sim.run(200);  // warm-up: the list reaches its working size, history fills
  const std::size_t rebuilds = sim.neighbours().rebuilds();
  // run() in batches, as a user's loop would: inside run() a step does the next one's drift.
  while (state.KeepRunningBatch(50)) sim.run(50);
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
void profile_packing(const packing& p, std::size_t steps, int threads) {
  auto sim = make_simulation(p, threads);
  sim.run(200);
  const std::size_t rebuilds = sim.neighbours().rebuilds();
  sim.reset_profile();
  const std::clock_t cpu0 = std::clock();
  const auto wall0 = std::chrono::steady_clock::now();
  profiled_steps(sim, steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const double n = static_cast<double>(p.beads.size());
  std::printf("%s: N=%zu threads=%d steps=%zu seconds=%.4f particle_steps_per_second=%.0f cpu/wall=%.2f "
              "contacts_per_particle=%.3f list_entries_per_particle=%.3f near_floor=%zu near_mould=%zu "
              "rebuilds=%zu\n",
              p.name.c_str(), p.beads.size(), sim.threads(), steps, wall,
              n * static_cast<double>(steps) / wall, cpu / wall,
              static_cast<double>(sim.pair_stats().contacts) / n,
              static_cast<double>(sim.neighbours().neighbours.size()) / n, sim.near_plane(0).size(),
              sim.near_cylinder(0).size(), sim.neighbours().rebuilds() - rebuilds);
  // Where the steps' time went, per particle-step [ns], and each thread's part of the contacts
  // phase: how the cost of a phase grows with N shows which one leaves the caches.
  const simulation::step_profile& prof = sim.profile();
  const double per = 1e9 / (n * static_cast<double>(prof.steps));
  std::printf(
      "  ns per particle-step: integrate %.2f, contacts %.2f, neighbours %.2f, checks %.2f, observers %.2f",
      per * prof.integrate, per * prof.contacts, per * prof.neighbours, per * prof.checks,
      per * prof.observers);
  for (std::size_t t = 0; t < prof.threads.size(); ++t)
    std::printf("; thread %zu kernels %.2f, waiting %.2f, finishing %.2f", t, per * prof.threads[t].kernels,
                per * prof.threads[t].waiting, per * prof.threads[t].finishing);
  std::printf("\n");
}

/// The confined specimen of issue 7 (target 3): the paper's 3 mm specimen at the paper's
/// dimensions (38 mm x 80 mm of beads, Table 1 with glass at 70 GPa, about 4,000 beads in a
/// membrane of about 11,000 bonded particles, the radial body force of eq. 6-8 at 100 kPa),
/// sheared by the top platen. What is not the paper's: the confinement ramps in 0.05 s instead of
/// 1 s (the benchmark needs a confined specimen, not the paper's history; 1 s would be 1.7 million
/// steps of 15,000 particles), and the rate is scaled 200x so that I stays below 1e-4.
/// The state at the start of shearing is made once and kept as a checkpoint in the working
/// folder (granulartriax_bench_confined/checkpoints); later runs resume it.
triaxial::triaxial_params confined_specimen(int threads) {
  triaxial::triaxial_params p;  // the paper's values (docs/triaxial.md)
  p.ramp_time = 0.05;
  p.hold_time = 0.01;
  p.max_hold_time = 0.5;
  p.rate_scale = 200;  // 1 m/min: I ~ 1e-4 at 100 kPa
  p.stroke = 0.05e-3;  // about 3,000 steps at dt ~ 0.6 us
  p.records_per_stage = 10;
  p.snapshot_strokes = {};
  p.threads = threads;  // the checkpoint does not depend on it: any thread count resumes it
  p.output_dir = "granulartriax_bench_confined";
  return p;
}

/// Seconds per call of the pair kernel over the entries of the simulation's list whose pair
/// `keep(i, j)` selects, on the packed particles `p` (a copy of the list and of its contact
/// history: the simulation's are not touched).
template <class Keep>
double pair_kernel_seconds(const contact::store_particles& p, std::size_t n,
                           const simulation::simulation<>& sim, Keep keep, std::size_t& entries) {
  const neighbour::verlet_list& full = sim.neighbours();
  const std::vector<real>& full_history = sim.contact_history().values();
  const std::size_t h = sim.contact_history().history_size();
  neighbour::verlet_list l(full.skin());
  std::vector<real> history;
  l.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    l.offsets[i] = static_cast<index_t>(l.neighbours.size());
    for (index_t k = full.offsets[i]; k < full.offsets[i + 1]; ++k)
      if (keep(i, full.neighbours[k])) {
        l.neighbours.push_back(full.neighbours[k]);
        history.insert(history.end(), full_history.begin() + k * h, full_history.begin() + (k + 1) * h);
      }
  }
  l.offsets[n] = static_cast<index_t>(l.neighbours.size());
  l.index_owners();
  entries = l.neighbours.size();
  std::vector<contact::kernel_load> out(n);
  contact::kernel_stats stats;
  const int calls = 200;
  const auto t0 = std::chrono::steady_clock::now();
  for (int c = 0; c < calls; ++c)
    contact::pair_forces(p, l, history.data(), sim.materials(), sim.law(), sim.time_step(), 0, n, out.data(),
                         stats);
  benchmark::DoNotOptimize(out.data());
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / calls;
}

/// Shears the confined specimen for its stroke and reports particle-steps per second and where
/// the wall time of those steps went: the step profile (simulation::profile()) by phase and by
/// force hook (bonds, platen ties, confinement), and the pair kernel split into bead-bead pairs
/// and pairs with a membrane particle, each timed on its own over the same list and particles.
void run_confined(benchmark::State& state, int threads) {
  for (auto _ : state) {
    const triaxial::triaxial_params params = confined_specimen(threads);
    std::optional<triaxial::triaxial_protocol<confinement::radial_body_force>> test(std::in_place, params);
    const std::string dir = test->checkpoint_directory();
    const auto saved =
        std::filesystem::exists(dir) ? io::list_checkpoints(dir) : std::vector<std::filesystem::path>{};
    bool resumed = false;
    if (!saved.empty()) {
      try {
        test->resume(io::read_checkpoint_file(saved.back().string()), saved.back().string());
        resumed = true;
      } catch (const io_error& e) {
        // A cache written by another version (its state layout changed): made again, not used.
        std::fprintf(stderr,
                     "granulartriax_bench: the cached confined specimen cannot be read by this version (%s); "
                     "removing %s and making it again\n",
                     e.what(), params.output_dir.c_str());
        std::filesystem::remove_all(params.output_dir);
        test.emplace(params);
      }
    }
    auto& t = *test;
    if (!resumed) {
      std::fprintf(stderr, "granulartriax_bench: making the confined specimen (once; kept in %s)\n",
                   dir.c_str());
      t.consolidate();
      t.build_membrane();
      t.confine();
      t.write_checkpoint();
    }
    if (t.current_stage() != triaxial::stage::shear)
      throw config_error("granulartriax_bench: the checkpoint in " + dir +
                         " is not at the start of shearing; remove the folder");
    auto& sim = t.sim();
    sim.reset_profile();
    const auto t0 = std::chrono::steady_clock::now();
    t.shear();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(wall);
    const simulation::step_profile prof = sim.profile();
    const auto& s = sim.particles();
    const std::size_t n = s.size();
    std::size_t beads = 0;
    for (std::size_t i = 0; i < n; ++i) beads += (s.groups[i] & storage::group_glass) != 0;
    const contact::store_particles p(s);  // as the simulation's kernels read the store
    auto membrane = [&](index_t i) { return (s.groups[i] & storage::group_membrane) != 0; };
    std::size_t e_all = 0, e_beads = 0, e_membrane = 0;
    const double k_all = pair_kernel_seconds(
        p, n, sim, [](std::size_t, index_t) { return true; }, e_all);
    const double k_beads = pair_kernel_seconds(
        p, n, sim,
        [&](std::size_t i, index_t j) { return !membrane(static_cast<index_t>(i)) && !membrane(j); },
        e_beads);
    const double k_membrane = pair_kernel_seconds(
        p, n, sim, [&](std::size_t i, index_t j) { return membrane(static_cast<index_t>(i)) || membrane(j); },
        e_membrane);
    const double total = prof.total(), steps = static_cast<double>(prof.steps);
    auto share = [&](double seconds) { return seconds / total; };
    // The contacts phase split in proportion to the kernels timed alone: bead-bead pairs, pairs
    // with a membrane particle, and the rest (gravity, the walls, the reduction of the loads).
    const double pairs_in_step = std::min(prof.contacts, k_all * steps);
    state.counters["particle_steps_per_second"] = static_cast<double>(n) * steps / total;
    state.counters["particles"] = static_cast<double>(n);
    state.counters["beads"] = static_cast<double>(beads);
    state.counters["membrane_particles"] = static_cast<double>(n - beads);
    state.counters["bonds"] = static_cast<double>(t.bonds().size());
    state.counters["steps"] = steps;
    state.counters["share_bead_contacts"] = share(pairs_in_step * k_beads / (k_beads + k_membrane));
    state.counters["share_membrane_contacts"] = share(pairs_in_step * k_membrane / (k_beads + k_membrane));
    state.counters["share_walls_gravity"] = share(prof.contacts - pairs_in_step);
    for (const auto& h : prof.hooks) state.counters["share_" + h.name] = share(h.seconds);
    state.counters["share_integrate"] = share(prof.integrate);
    state.counters["share_neighbours"] = share(prof.neighbours);
    state.counters["share_checks_observers"] = share(prof.checks + prof.observers);
    state.counters["pair_entries_beads"] = static_cast<double>(e_beads);
    state.counters["pair_entries_membrane"] = static_cast<double>(e_membrane);
    state.counters["kernel_alone_vs_split"] = k_all / (k_beads + k_membrane);
    // Load balance of the contacts phase: the slowest thread's kernels over the mean, and the
    // share of the step each thread spends waiting for the others at the barrier.
    state.counters["thread_kernel_imbalance"] = prof.kernel_imbalance();
    for (std::size_t k = 0; k < prof.threads.size(); ++k)
      state.counters["share_thread" + std::to_string(k) + "_waiting"] = share(prof.threads[k].waiting);
  }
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

}  // namespace

int main(int argc, char** argv) try {
  const std::string file = take_flag(argc, argv, "--packing");
  const std::string radius = take_flag(argc, argv, "--cylinder-radius");
  const std::string profile = take_flag(argc, argv, "--profile-steps");
  const std::string threads = take_flag(argc, argv, "--threads");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  static std::vector<packing> packings;
  if (!file.empty()) {
    if (radius.empty())
      throw config_error("granulartriax_bench: --packing needs --cylinder-radius=R (metres)");
    packings.push_back(
        {std::filesystem::path(file).stem().string(), io::read_snapshot_csv(file), std::stod(radius)});
  } else {
    for (std::size_t n : {5000u, 20000u})
      packings.push_back({"settled_" + std::to_string(n), {}, mould_radius(n), n});
  }
  if (!profile.empty()) {
    const int t = threads.empty() ? 1 : std::stoi(threads);
    if (t < 1) throw config_error("granulartriax_bench: --threads must be at least 1, got " + threads);
    for (auto& p : packings) profile_packing(ready(p), std::stoul(profile), t);
    return 0;
  }
#ifdef _OPENMP
  const int all = omp_get_max_threads();
#else
  const int all = 1;
#endif
  for (auto& p : packings)
    for (int thread_count : {1, all}) {
      benchmark::RegisterBenchmark(
          ("dense_packing/" + p.name + "/threads:" + std::to_string(thread_count)).c_str(), run_packing, &p,
          thread_count)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()  // wall time: CPU time of the main thread would hide the other threads
          ->MinTime(3.0);
      if (all == 1) break;
    }
  for (int thread_count : {1, all}) {
    benchmark::RegisterBenchmark(
        ("confined_specimen/mono3_paper/threads:" + std::to_string(thread_count)).c_str(), run_confined,
        thread_count)
        ->Unit(benchmark::kSecond)
        ->UseManualTime()
        ->Iterations(1);
    if (all == 1) break;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "granulartriax_bench: %s\n", e.what());
  return 1;
}
