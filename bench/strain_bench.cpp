// SPDX-License-Identifier: MIT
// strain_bench: the whole per-particle Green strain of N particles against its floor, CGAL's bare
// Delaunay_triangulation_3 of the same reference centres (issue 6).
//
//   strain_bench [--sizes=20000,200000,1000000] [--folder=DIR] [Google Benchmark flags]
//
// For each N it writes once (cached as DIR/strain_bench_{reference,current}_<N>.csv, DIR the
// working folder by default) a packing-like point set: a cubic lattice of spacing 3 mm with every
// centre jittered uniformly by +-0.3 spacing (so the nearest centres stay >= 1.2 mm apart), rows
// shuffled, ids a random permutation of 1..N, radius 1.35 mm; and the current configuration: a
// homogeneous deformation (2 % axial shortening, 1 % lateral expansion, 0.5 % shear) plus
// independent noise of 1 % of the spacing per coordinate, rows shuffled again (so particles must
// be matched by id). Then, per N:
//   bare_cgal/N       Delaunay_triangulation_3<Epick> of the N reference centres inserted as a
//                     range (CGAL sorts them spatially): the floor;
//   pipeline_csv/N    read both CSVs, then compute_strain (Delaunay mesh of the reference centres
//                     with vertex info, aspect-ratio filter at 5, F and E per element, per-particle
//                     element average, matching by id);
//   pipeline_memory/N the same without reading the files (snapshots in memory);
//   read_csv/N        reading the two CSVs alone.
// Each is timed in wall-clock seconds, one iteration per repetition (3 repetitions by default;
// add --benchmark_enable_random_interleaving=true on a shared machine); at the end two tables
// give the medians (wall-clock and CPU time), the ratios to bare_cgal and the time per particle.
#include <granulartriax/io/snapshot_csv.hpp>
#include <granulartriax/strain/strain.hpp>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <numeric>
#include <random>
#include <string>
#include <vector>

using namespace granulartriax;

namespace {

constexpr double spacing = 0.003;  // lattice spacing [m]

std::string g_folder = ".";

std::string csv_path(const char* which, std::size_t n) {
  return g_folder + "/strain_bench_" + which + "_" + std::to_string(n) + ".csv";
}

/// The reference packing of about n centres (the smallest cube of at least n lattice sites, cut
/// to n) and the current configuration, both shuffled, written as snapshot CSVs.
void make_files(std::size_t n) {
  const std::string ref_path = csv_path("reference", n), cur_path = csv_path("current", n);
  if (std::filesystem::exists(ref_path) && std::filesystem::exists(cur_path)) return;
  std::mt19937_64 rng(20261213 + n);
  std::uniform_real_distribution<double> jitter(-0.3 * spacing, 0.3 * spacing);
  std::normal_distribution<double> noise(0.0, 0.01 * spacing);
  const auto side = static_cast<std::size_t>(std::ceil(std::cbrt(static_cast<double>(n)) - 1e-9));
  io::snapshot ref;
  for (std::size_t k = 0; k < side && ref.position.size() < n; ++k)
    for (std::size_t j = 0; j < side && ref.position.size() < n; ++j)
      for (std::size_t i = 0; i < side && ref.position.size() < n; ++i) {
        ref.position.push_back(vec3{(static_cast<double>(i) * spacing) + jitter(rng),
                                    (static_cast<double>(j) * spacing) + jitter(rng),
                                    (static_cast<double>(k) * spacing) + jitter(rng)});
      }
  std::shuffle(ref.position.begin(), ref.position.end(), rng);
  ref.id.resize(n);
  std::iota(ref.id.begin(), ref.id.end(), particle_id{1});
  std::shuffle(ref.id.begin(), ref.id.end(), rng);
  ref.radius.assign(n, 0.45 * spacing);
  ref.species.assign(n, 1);

  mat3 f = mat3::Identity();
  f(0, 0) = 1.01;
  f(1, 1) = 1.01;
  f(2, 2) = 0.98;
  f(0, 2) = 0.005;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::shuffle(order.begin(), order.end(), rng);
  io::snapshot cur;
  for (const std::size_t r : order) {
    cur.id.push_back(ref.id[r]);
    cur.position.push_back(f * ref.position[r] + vec3{noise(rng), noise(rng), noise(rng)});
  }
  cur.radius = ref.radius;
  cur.species = ref.species;
  io::write_snapshot_csv(ref_path, ref, "strain_bench reference: jittered cubic lattice, spacing 3 mm");
  io::write_snapshot_csv(cur_path, cur, "strain_bench current: homogeneous deformation plus 1 % noise");
}

/// The two snapshots of size n, read once and kept.
const std::pair<io::snapshot, io::snapshot>& snapshots(std::size_t n) {
  static std::map<std::size_t, std::pair<io::snapshot, io::snapshot>> cache;
  auto it = cache.find(n);
  if (it == cache.end()) {
    make_files(n);
    it = cache
             .emplace(n, std::pair{io::read_snapshot_csv(csv_path("reference", n)),
                                   io::read_snapshot_csv(csv_path("current", n))})
             .first;
  }
  return it->second;
}

void set_counters(benchmark::State& state, std::size_t n) {
  state.counters["particles"] = static_cast<double>(n);
  // Seconds per particle: n per iteration as a rate, inverted.
  state.counters["s_per_particle"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void bare_cgal(benchmark::State& state) {
  using kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto& ref = snapshots(n).first;
  std::vector<kernel::Point_3> points;
  points.reserve(n);
  for (const auto& p : ref.position) points.emplace_back(p.x(), p.y(), p.z());
  for (auto _ : state) {
    CGAL::Delaunay_triangulation_3<kernel> dt(points.begin(), points.end());
    benchmark::DoNotOptimize(dt.number_of_finite_cells());
    state.PauseTiming();  // the destruction of the triangulation is not part of the floor
    { auto gone = std::move(dt); }
    state.ResumeTiming();
  }
  set_counters(state, n);
}

void pipeline_csv(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  (void)snapshots(n);  // makes the files
  for (auto _ : state) {
    const io::snapshot ref = io::read_snapshot_csv(csv_path("reference", n));
    const io::snapshot cur = io::read_snapshot_csv(csv_path("current", n));
    const strain::particle_strain e = strain::compute_strain(ref, cur);
    benchmark::DoNotOptimize(e.green.data());
  }
  set_counters(state, n);  // the same counters in every case: the CSV reporter needs that
}

void pipeline_memory(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto& [ref, cur] = snapshots(n);
  for (auto _ : state) {
    const strain::particle_strain e = strain::compute_strain(ref, cur);
    benchmark::DoNotOptimize(e.green.data());
  }
  set_counters(state, n);
}

void read_csv(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  (void)snapshots(n);
  for (auto _ : state) {
    const io::snapshot ref = io::read_snapshot_csv(csv_path("reference", n));
    const io::snapshot cur = io::read_snapshot_csv(csv_path("current", n));
    benchmark::DoNotOptimize(ref.position.data());
    benchmark::DoNotOptimize(cur.position.data());
  }
  set_counters(state, n);
}

/// The console output, plus the median wall time of every benchmark for the closing table.
class table_reporter : public benchmark::ConsoleReporter {
public:
  std::map<std::string, std::map<std::size_t, double>> median, median_cpu;  // case -> N -> s

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      if (r.run_type != Run::RT_Aggregate || r.aggregate_name != "median") continue;
      const std::string name = r.run_name.function_name;
      const auto slash = r.run_name.args.find('/');
      const std::string arg = r.run_name.args.substr(0, slash);
      median[name][std::stoul(arg)] = r.GetAdjustedRealTime();  // in the benchmark's unit (s)
      median_cpu[name][std::stoul(arg)] = r.GetAdjustedCPUTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }

  void print_table() const {
    print_table(median, "wall-clock");
    print_table(median_cpu, "CPU");
  }

  static void print_table(const std::map<std::string, std::map<std::size_t, double>>& t, const char* clock) {
    const auto get = [&](const char* c, std::size_t n) {
      const auto it = t.find(c);
      if (it == t.end()) return std::nan("");
      const auto jt = it->second.find(n);
      return jt == it->second.end() ? std::nan("") : jt->second;
    };
    std::map<std::size_t, int> sizes;
    for (const auto& [c, m] : t)
      for (const auto& [n, s] : m) sizes[n] = 1;
    std::printf(
        "\nmedian %s seconds\n      N | bare CGAL | pipeline (CSV) | ratio | pipeline (memory) | ratio | "
        "read CSVs | bare CGAL us/particle | pipeline (CSV) us/particle\n",
        clock);
    for (const auto& [n, unused] : sizes) {
      const double a = get("bare_cgal", n), b = get("pipeline_csv", n), c = get("pipeline_memory", n),
                   r = get("read_csv", n);
      std::printf("%7zu | %9.3f | %14.3f | %5.2f | %17.3f | %5.2f | %9.3f | %21.3f | %26.3f\n", n, a, b,
                  b / a, c, c / a, r, 1e6 * a / static_cast<double>(n), 1e6 * b / static_cast<double>(n));
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::int64_t> sizes{20000, 200000, 1000000};
  std::vector<char*> rest{argv[0]};
  bool repetitions_given = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--sizes=", 8) == 0) {
      sizes.clear();
      std::string list = argv[i] + 8;
      for (std::size_t start = 0; start <= list.size();) {
        const auto end = std::min(list.find(',', start), list.size());
        sizes.push_back(std::stoll(list.substr(start, end - start)));
        start = end + 1;
      }
    } else if (std::strncmp(argv[i], "--folder=", 9) == 0) {
      g_folder = argv[i] + 9;
    } else {
      if (std::strncmp(argv[i], "--benchmark_repetitions", 23) == 0) repetitions_given = true;
      rest.push_back(argv[i]);
    }
  }
  std::string reps = "--benchmark_repetitions=3";
  if (!repetitions_given) rest.push_back(reps.data());
  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  for (const auto n : sizes) {
    for (const auto& [name, fn] :
         {std::pair{"bare_cgal", &bare_cgal}, std::pair{"pipeline_csv", &pipeline_csv},
          std::pair{"pipeline_memory", &pipeline_memory}, std::pair{"read_csv", &read_csv}})
      benchmark::RegisterBenchmark(name, fn)->Arg(n)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
  }
  table_reporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_table();
  benchmark::Shutdown();
  return 0;
}
