// SPDX-License-Identifier: MIT
// Checkpoint and restart: a resumed run is bitwise the uninterrupted one (simulation and whole
// triaxial test, interrupted in every stage), corrupt checkpoints are refused and the previous
// good one is used, a full disk keeps the last good checkpoint, other parameters are refused.
#include <granulartriax/io/checkpoint_file.hpp>
#include <granulartriax/material/presets.hpp>
#include <granulartriax/simulation/simulation.hpp>
#include <granulartriax/triaxial/triaxial_test.hpp>

#include <catch2/catch.hpp>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <sys/resource.h>
#include <unistd.h>

using namespace granulartriax;
namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("granulartriax_ckpt_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const material::paper_materials& materials() {
  static const material::paper_materials m = material::paper_table_1(0.01);
  return m;
}
/// 400 glass beads dropped in a box with a moving lid: contacts with history, walls, re-sorts.
template <class Sim>
void build_pile(Sim& sim, bool add_particles) {
  const auto plate = materials().loading_plate;
  sim.add_plane({.name = "floor", .point = vec3(0, 0, 0), .normal = vec3::UnitZ(), .material = plate});
  sim.add_plane({.name = "lid", .point = vec3(0, 0, 0.05), .normal = -vec3::UnitZ(), .velocity = vec3(0, 0, -0.2),
                 .material = plate});
  sim.add_cylinder({.name = "mould", .radius = 0.012, .material = plate});
  if (!add_particles) return;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<real> u(-1, 1);
  int k = 0;
  for (int z = 0; z < 20 && k < 400; ++z)
    for (int y = -3; y <= 3; ++y)
      for (int x = -3; x <= 3 && k < 400; ++x) {
        if (x * x + y * y > 9) continue;
        storage::particle_init p;
        p.position = vec3(3.1e-3 * x + 1e-4 * u(rng), 3.1e-3 * y + 1e-4 * u(rng), 2e-3 + 3.1e-3 * z);
        p.radius = 1.4e-3 * (1 + 0.05 * u(rng));
        p.velocity = vec3(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng));
        p.material = materials().glass;
        sim.add_particle(p);
        ++k;
      }
}

material::material_table glass_table() { return materials().table; }

simulation::simulation_params pile_params(int threads) {
  simulation::simulation_params p;
  p.time_step = 2e-6;
  p.threads = threads;
  p.resort_interval = 3;
  return p;
}

template <class Sim>
void require_same_state(const Sim& a, const Sim& b) {
  REQUIRE(a.step_count() == b.step_count());
  REQUIRE(a.particles().size() == b.particles().size());
  const auto& s = a.particles();
  const auto& t = b.particles();
  for (std::size_t i = 0; i < s.size(); ++i) {
    REQUIRE(s.id[i] == t.id[i]);
    // Bitwise: the same operations in the same order.
    REQUIRE(std::memcmp(&s.position.x[i], &t.position.x[i], sizeof(real)) == 0);
    REQUIRE(s.position(i) == t.position(i));
    REQUIRE(s.velocity(i) == t.velocity(i));
    REQUIRE(s.angular_velocity(i) == t.angular_velocity(i));
  }
  REQUIRE(a.neighbours().history == b.neighbours().history);
  REQUIRE(a.plane(1).point == b.plane(1).point);
  REQUIRE(a.plane_load(0).force == b.plane_load(0).force);
}

/// A small triaxial test (a few thousand steps per stage) in `dir`.
triaxial::triaxial_params tiny_test(const fs::path& dir) {
  triaxial::triaxial_params p;
  p.specimen.mould_radius = 5e-3;
  p.specimen.amount = 12e-3;
  p.specimen.seed = 5;
  p.youngs_scale = 0.01;
  p.pour = {.energy_ratio = 1e-3, .min_time = 0.02, .max_time = 1.0, .check_every = 100};
  p.platen_settle = {.energy_ratio = 1e-3, .min_time = 0.005, .max_time = 1.0, .check_every = 100};
  p.ramp_time = 0.02;
  p.hold_time = 0.005;
  p.max_hold_time = 0.5;
  p.equilibrium_ratio = 0.05;
  p.axial_tolerance = 0.05;
  p.rate_scale = 240;  // 20 mm/s
  p.stroke = 0.4e-3;
  p.records_per_stage = 20;
  p.snapshot_strokes = {0, 0.2e-3, 0.4e-3};
  p.threads = 1;
  p.output_dir = dir.string();
  p.label = "tiny";
  return p;
}

/// Every row of every CSV file the test wrote (checkpoints aside), by file name.
std::map<std::string, std::string> written_files(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) out[e.path().filename().string()] = read_file(e.path());
  return out;
}

} // namespace

TEST_CASE("simulation: save_state then load_state continues bitwise", "[checkpoint]") {
  for (const int threads : {1, 2}) {
    CAPTURE(threads);
    simulation::simulation<> a(glass_table(), pile_params(threads));
    build_pile(a, true);
    a.run(1500);
    binary_writer w;
    a.save_state(w);
    const std::string bytes = w.take();
    a.run(1500);
    REQUIRE(a.neighbours().rebuilds() > 3);  // re-sorts happened in both halves

    simulation::simulation<> b(glass_table(), pile_params(threads));
    build_pile(b, false);
    binary_reader r(bytes, "memory");
    b.load_state(r);
    r.expect_end();
    REQUIRE(b.step_count() == 1500);
    b.run(1500);
    require_same_state(a, b);
  }
}

TEST_CASE("simulation: load_state refuses a stream of another simulation", "[checkpoint]") {
  simulation::simulation<> a(glass_table(), pile_params(1));
  build_pile(a, true);
  a.run(10);
  binary_writer w;
  a.save_state(w);
  const std::string bytes = w.take();
  auto other = pile_params(1);
  other.time_step = 1e-6;
  simulation::simulation<> b(glass_table(), other);
  binary_reader r(bytes, "state.bin");
  REQUIRE_THROWS_WITH(b.load_state(r), Catch::Contains("state.bin") && Catch::Contains("time step"));
  simulation::simulation<> c(glass_table(), pile_params(1));
  for (std::size_t cut : {std::size_t(3), bytes.size() / 2, bytes.size() - 1}) {
    binary_reader rc(std::string_view(bytes).substr(0, cut), "cut.bin");
    REQUIRE_THROWS_AS(c.load_state(rc), io_error);
  }
  REQUIRE(c.particles().size() == 0);  // a failed load leaves the simulation as it was
}

TEST_CASE("checkpoint files: flipped bytes, cut files and other versions are detected", "[checkpoint]") {
  const fs::path d = fresh_dir("files");
  const std::string payload(10000, 'x');
  std::string varied = payload;
  for (std::size_t k = 0; k < varied.size(); ++k) varied[k] = static_cast<char>(k * 7919 % 251);
  io::write_checkpoint_file(io::checkpoint_path(d.string(), 10), payload);
  io::write_checkpoint_file(io::checkpoint_path(d.string(), 20), varied);
  REQUIRE(io::read_checkpoint_file(io::checkpoint_path(d.string(), 20)) == varied);
  REQUIRE(!fs::exists(io::checkpoint_path(d.string(), 20) + ".tmp"));
  const auto list = io::list_checkpoints(d.string());
  REQUIRE(list.size() == 2);
  REQUIRE(list[0].filename() == "checkpoint_000000000020.gtxc");

  const std::string good = read_file(list[0]);
  auto write = [&](const std::string& bytes) {
    std::ofstream(list[0], std::ios::binary | std::ios::trunc) << bytes;
  };
  // Every single flipped bit of the payload, at a spread of positions, fails the checksum.
  for (std::size_t at : {std::size_t(32), std::size_t(33), std::size_t(5000), good.size() - 1})
    for (int bit : {0, 3, 7}) {
      std::string bad = good;
      bad[at] = static_cast<char>(bad[at] ^ (1 << bit));
      write(bad);
      REQUIRE_THROWS_WITH(io::read_checkpoint_file(list[0].string()), Catch::Contains("checksum mismatch"));
    }
  write(good.substr(0, good.size() - 100));
  REQUIRE_THROWS_WITH(io::read_checkpoint_file(list[0].string()), Catch::Contains("cut short"));
  write(good.substr(0, 20));
  REQUIRE_THROWS_WITH(io::read_checkpoint_file(list[0].string()), Catch::Contains("not a granulartriax checkpoint"));
  std::string other_version = good;
  other_version[8] = 9;
  write(other_version);
  REQUIRE_THROWS_WITH(io::read_checkpoint_file(list[0].string()), Catch::Contains("checkpoint version 9"));

  // The newest good one is the older file; the newer is reported.
  const auto g = io::newest_good_checkpoint(d.string());
  REQUIRE(g);
  REQUIRE(g->payload == payload);
  REQUIRE(fs::path(g->path).filename() == "checkpoint_000000000010.gtxc");
  REQUIRE(g->rejected.size() == 1);
  REQUIRE_THAT(g->rejected[0], Catch::Contains("checkpoint_000000000020.gtxc"));
  fs::remove(g->path);
  std::vector<std::string> why;
  REQUIRE(!io::newest_good_checkpoint(d.string(), &why));
  REQUIRE(why.size() == 1);
  fs::remove_all(d);
}

TEST_CASE("checkpoint files: a full disk leaves the last good checkpoint and no temporary file", "[checkpoint]") {
  const fs::path d = fresh_dir("full");
  const std::string small(1000, 'a'), large(200000, 'b');
  io::write_checkpoint_file(io::checkpoint_path(d.string(), 1), small);
  // RLIMIT_FSIZE makes write() fail with EFBIG beyond the limit, as a full disk fails with ENOSPC.
  rlimit old{};
  REQUIRE(::getrlimit(RLIMIT_FSIZE, &old) == 0);
  auto* previous = std::signal(SIGXFSZ, SIG_IGN);
  rlimit limited = old;
  limited.rlim_cur = 50000;
  REQUIRE(::setrlimit(RLIMIT_FSIZE, &limited) == 0);
  std::string message;
  try {
    io::write_checkpoint_file(io::checkpoint_path(d.string(), 2), large);
  } catch (const io_error& e) {
    message = e.what();
  }
  REQUIRE(::setrlimit(RLIMIT_FSIZE, &old) == 0);
  std::signal(SIGXFSZ, previous);
  REQUIRE_THAT(message, Catch::Contains("writing the checkpoint failed") && Catch::Contains("checkpoint_000000000002.gtxc"));
  REQUIRE(!fs::exists(io::checkpoint_path(d.string(), 2)));
  REQUIRE(!fs::exists(io::checkpoint_path(d.string(), 2) + ".tmp"));
  REQUIRE(io::read_checkpoint_file(io::checkpoint_path(d.string(), 1)) == small);
  // An unwritable folder: its place is taken by a file.
  const fs::path blocked = d / "blocked";
  std::ofstream(blocked) << "not a folder";
  REQUIRE_THROWS_WITH(io::write_checkpoint_file((blocked / "checkpoint_000000000003.gtxc").string(), small),
                      Catch::Contains("cannot create the checkpoint file"));
  fs::remove_all(d);
}

namespace {

/// The uninterrupted run in `dir`: its files, its final state, and the first step of the
/// membrane, confine (after consolidation), shear and done stages.
struct reference_run {
  std::map<std::string, std::string> files;
  std::string final_state;
  std::vector<std::size_t> stage_steps;
};

reference_run run_reference(const triaxial::triaxial_params& p) {
  reference_run ref;
  {
    triaxial::triaxial_test<> t(p);
    t.consolidate();
    ref.stage_steps.push_back(t.sim().step_count());
    t.build_membrane();
    t.confine();
    ref.stage_steps.push_back(t.sim().step_count());
    t.shear();
    ref.stage_steps.push_back(t.sim().step_count());
    binary_writer w;
    t.sim().save_state(w);
    ref.final_state = w.take();
  }
  ref.files = written_files(p.output_dir);
  return ref;
}

/// Runs `p` stopping (stop_requested) at each of `stops`, resuming from disk each time in a new
/// test object; returns the final state.
std::string run_with_stops(const triaxial::triaxial_params& p, const std::vector<std::size_t>& stops) {
  std::size_t next_stop = 0, resumes = 0;
  for (;;) {
    triaxial::triaxial_test<> t(p);
    triaxial::checkpoint_options o;
    o.every_steps = 997;  // periodic ones too, which the resume must skip past
    o.keep = 2;
    o.note = "test";
    o.stop_requested = [&] { return next_stop < stops.size() && t.sim().step_count() >= stops[next_stop]; };
    t.set_checkpoints(o);
    if (resumes > 0) {
      const auto g = io::newest_good_checkpoint(t.checkpoint_directory());
      REQUIRE(g);
      REQUIRE(triaxial::triaxial_test<>::checkpoint_note(g->payload, g->path) == "test");
      t.resume(g->payload, g->path);
    }
    try {
      t.run();
    } catch (const interrupted_error& e) {
      REQUIRE_THAT(e.what(), Catch::Contains("stopped on request at step " + std::to_string(t.sim().step_count())));
      ++next_stop;
      ++resumes;
      REQUIRE(io::list_checkpoints(t.checkpoint_directory()).size() <= 2);
      continue;
    }
    REQUIRE(t.current_stage() == triaxial::stage::done);
    REQUIRE(resumes == stops.size());
    REQUIRE(t.summary().warnings.empty());
    binary_writer w;
    t.sim().save_state(w);
    return w.take();
  }
}

void require_same_files(const reference_run& ref, const fs::path& dir) {
  const auto files = written_files(dir);
  REQUIRE(files.size() == ref.files.size());
  for (const auto& [name, text] : ref.files) {
    CAPTURE(name);
    REQUIRE(files.count(name) == 1);
    const bool same = files.at(name) == text;  // (not printed: long)
    REQUIRE(same);
  }
}

} // namespace

TEST_CASE("triaxial test: interrupted in every stage and resumed, it writes the files of the uninterrupted run",
          "[checkpoint][triaxial]") {
  const fs::path ref_dir = fresh_dir("reference");
  const reference_run ref = run_reference(tiny_test(ref_dir));
  REQUIRE(ref.files.count("record.csv") == 1);
  REQUIRE(ref.files.count("particles_stroke_00.40mm.csv") == 1);
  REQUIRE(ref.files.count("membrane_balance.csv") == 1);

  // Stops: in the pour, in the platen's settle (just after the pour ends, judged from the
  // reference), in the confinement ramp, at its end, in the shear; each resumed from disk.
  const auto& at = ref.stage_steps;
  const std::vector<std::size_t> stops = {at[0] / 3, at[0] - 50, at[0] + (at[1] - at[0]) / 2, at[1] - 30, (at[1] + at[2]) / 2};
  const fs::path dir = fresh_dir("resumed");
  const bool same_final_state = run_with_stops(tiny_test(dir), stops) == ref.final_state;  // (not printed: binary)
  REQUIRE(same_final_state);
  require_same_files(ref, dir);
  fs::remove_all(ref_dir);
  fs::remove_all(dir);
}

TEST_CASE("triaxial test: resumed bitwise under the follower pressure and the servo-controlled wall",
          "[checkpoint][triaxial]") {
  for (const auto model : {triaxial::confinement_model::follower_pressure, triaxial::confinement_model::servo_cylinder}) {
    CAPTURE(static_cast<int>(model));
    const fs::path ref_dir = fresh_dir("reference_model");
    auto p = tiny_test(ref_dir);
    p.confinement = model;
    const reference_run ref = run_reference(p);
    const auto& at = ref.stage_steps;
    const fs::path dir = fresh_dir("resumed_model");
    p.output_dir = dir.string();
    const bool same_final_state = run_with_stops(p, {at[0] + (at[1] - at[0]) / 3, (at[1] + at[2]) / 2}) == ref.final_state;
    REQUIRE(same_final_state);
    require_same_files(ref, dir);
    fs::remove_all(ref_dir);
    fs::remove_all(dir);
  }
}

TEST_CASE("triaxial test: checkpoints written between stages resume bitwise too", "[checkpoint][triaxial]") {
  for (const auto model : {triaxial::confinement_model::radial_body_force, triaxial::confinement_model::servo_cylinder}) {
    CAPTURE(static_cast<int>(model));
    const fs::path ref_dir = fresh_dir("reference_between");
    auto p = tiny_test(ref_dir);
    p.confinement = model;
    const reference_run ref = run_reference(p);
    const fs::path dir = fresh_dir("between");
    p.output_dir = dir.string();
    std::string payload;
    auto newest = [&](const triaxial::triaxial_test<>& t) {
      const auto g = io::newest_good_checkpoint(t.checkpoint_directory());
      REQUIRE(g);
      return g->payload;
    };
    {
      triaxial::triaxial_test<> t(p);
      t.consolidate();
      t.write_checkpoint();  // before the membrane
    }
    {
      triaxial::triaxial_test<> t(p);
      t.resume(newest(t), "before the membrane");
      t.build_membrane();
      t.write_checkpoint();  // membrane built, confinement not yet
    }
    {
      triaxial::triaxial_test<> t(p);
      t.resume(newest(t), "before the confinement");
      t.confine();
      t.write_checkpoint();  // confined, shear not yet begun
    }
    std::string final_state;
    {
      triaxial::triaxial_test<> t(p);
      t.resume(newest(t), "before the shear");
      REQUIRE(t.current_stage() == triaxial::stage::shear);
      t.run();
      REQUIRE(t.summary().warnings.empty());
      binary_writer w;
      t.sim().save_state(w);
      final_state = w.take();
    }
    const bool same_final_state = final_state == ref.final_state;
    REQUIRE(same_final_state);
    require_same_files(ref, dir);
    fs::remove_all(ref_dir);
    fs::remove_all(dir);
  }
}

TEST_CASE("triaxial test: a new run refuses a folder of another run's checkpoints; a failed resume leaves the test unusable",
          "[checkpoint][triaxial]") {
  const fs::path dir = fresh_dir("earlier");
  {
    triaxial::triaxial_test<> t(tiny_test(dir));
    triaxial::checkpoint_options o;
    o.stop_requested = [&] { return t.sim().step_count() >= 300; };
    t.set_checkpoints(o);
    REQUIRE_THROWS_AS(t.run(), interrupted_error);
  }
  triaxial::triaxial_test<> t(tiny_test(dir));
  triaxial::checkpoint_options o;
  o.every_steps = 100;
  t.set_checkpoints(o);
  REQUIRE_THROWS_WITH(t.run(), Catch::Contains("holds checkpoints of an earlier run") &&
                                   Catch::Contains("checkpoint_000000000300.gtxc"));
  // A payload cut in the middle: resume throws, and the half-restored test refuses to run.
  const auto g = io::newest_good_checkpoint((dir / "checkpoints").string());
  REQUIRE(g);
  triaxial::triaxial_test<> u(tiny_test(dir));
  REQUIRE_THROWS_AS(u.resume(g->payload.substr(0, g->payload.size() / 2), "cut"), io_error);
  REQUIRE_THROWS_WITH(u.run(), Catch::Contains("resume() failed"));
  fs::remove_all(dir);
}

TEST_CASE("triaxial test: resume refuses other parameters, naming the first that differs", "[checkpoint][triaxial]") {
  const fs::path dir = fresh_dir("params");
  auto p = tiny_test(dir);
  std::string payload;
  {
    triaxial::triaxial_test<> t(p);
    triaxial::checkpoint_options o;
    std::size_t target = 200;
    o.stop_requested = [&] { return t.sim().step_count() >= target; };
    t.set_checkpoints(o);
    REQUIRE_THROWS_AS(t.run(), interrupted_error);
    const auto g = io::newest_good_checkpoint(t.checkpoint_directory());
    REQUIRE(g);
    payload = g->payload;
  }
  p.pressure = 50e3;
  triaxial::triaxial_test<> t(p);
  REQUIRE_THROWS_WITH(t.resume(payload, "ck.gtxc"),
                      Catch::Contains("ck.gtxc") && Catch::Contains("pressure = 100000") && Catch::Contains("pressure = 50000"));
  triaxial::triaxial_test<> u(tiny_test(dir));
  u.consolidate();
  REQUIRE_THROWS_WITH(u.resume(payload, "ck.gtxc"), Catch::Contains("before any stage"));
  fs::remove_all(dir);
}

TEST_CASE("checkpoint payloads found by fuzzing are refused or run, never undefined behaviour", "[checkpoint][fuzz]") {
  // fuzz/corpus/checkpoint: the seeds (a small pile, one not prepared, a whole file) and what
  // fuzz_checkpoint found: a radius of 1e65 m (a cell index cast out of range), a particle count
  // of 2^64 - 1 (read as "no expected size"), positions 1e308 apart (an infinite grid extent).
  // Under the sanitizer presets any overflow or bad cast fails the test.
  const fs::path corpus = fs::path(GRANULARTRIAX_FUZZ_CORPUS) / "checkpoint";
  std::size_t files = 0, loaded = 0, refused = 0;
  for (const auto& e : fs::directory_iterator(corpus)) {
    CAPTURE(e.path().filename().string());
    const std::string bytes = read_file(e.path());
    ++files;
    simulation::simulation<> sim(glass_table(), {.time_step = 2e-6});
    binary_reader r(bytes, e.path().string());
    try {
      sim.load_state(r);
      r.expect_end();
      sim.run(3);
      ++loaded;
    } catch (const error&) {
      ++refused;
    }
  }
  REQUIRE(files >= 6);
  REQUIRE(loaded >= 2);  // pile.bin and unprepared.bin are good states
  REQUIRE(refused >= 1);
}
