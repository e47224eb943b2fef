// SPDX-License-Identifier: MIT
// Checkpoint and restart: a resumed run is bitwise the uninterrupted one (simulation and whole
// triaxial test, interrupted in every stage), corrupt checkpoints are refused and the previous
// good one is used, a full disk keeps the last good checkpoint, other parameters are refused.
#include <granulartriax/io/checkpoint_file.hpp>
#include <granulartriax/material/presets.hpp>
#include <granulartriax/simulation/simulation.hpp>
#include <granulartriax/triaxial/triaxial_protocol.hpp>

#include <catch2/catch.hpp>

#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

using namespace granulartriax;
namespace fs = std::filesystem;

#include "checkpoint_test_support.hpp"

using namespace granulartriax::checkpoint_test;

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
  REQUIRE_THROWS_WITH(io::read_checkpoint_file(list[0].string()),
                      Catch::Contains("not a granulartriax checkpoint"));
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

TEST_CASE("checkpoint files: a full disk leaves the last good checkpoint and no temporary file",
          "[checkpoint]") {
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
  REQUIRE_THAT(message, Catch::Contains("writing the checkpoint failed") &&
                            Catch::Contains("checkpoint_000000000002.gtxc"));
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

TEST_CASE(
    "triaxial test: interrupted in every stage and resumed, it writes the files of the uninterrupted run",
    "[checkpoint][triaxial]") {
  const fs::path ref_dir = fresh_dir("reference");
  const reference_run ref = run_reference(tiny_test(ref_dir));
  REQUIRE(ref.files.count("record.csv") == 1);
  REQUIRE(ref.files.count("particles_stroke_00.40mm.csv") == 1);
  REQUIRE(ref.files.count("membrane_balance.csv") == 1);

  // Stops: in the pour, in the platen's settle (just after the pour ends, judged from the
  // reference), in the confinement ramp, at its end, in the shear; each resumed from disk.
  const auto& at = ref.stage_steps;
  const std::vector<std::size_t> stops = {at[0] / 3, at[0] - 50, at[0] + (at[1] - at[0]) / 2, at[1] - 30,
                                          (at[1] + at[2]) / 2};
  const fs::path dir = fresh_dir("resumed");
  const bool same_final_state =
      run_with_stops(tiny_test(dir), stops) == ref.final_state;  // (not printed: binary)
  REQUIRE(same_final_state);
  require_same_files(ref, dir);
  fs::remove_all(ref_dir);
  fs::remove_all(dir);
}

TEST_CASE("triaxial test: a new run refuses a folder of another run's checkpoints, a failed resume leaves "
          "the test unusable",
          "[checkpoint][triaxial]") {
  const fs::path dir = fresh_dir("earlier");
  {
    paper_protocol t(tiny_test(dir));
    triaxial::checkpoint_options o;
    o.stop_requested = [&] { return t.sim().step_count() >= 300; };
    t.set_checkpoints(o);
    REQUIRE_THROWS_AS(t.run(), interrupted_error);
  }
  paper_protocol t(tiny_test(dir));
  triaxial::checkpoint_options o;
  o.every_steps = 100;
  t.set_checkpoints(o);
  REQUIRE_THROWS_WITH(t.run(), Catch::Contains("holds checkpoints of an earlier run") &&
                                   Catch::Contains("checkpoint_000000000300.gtxc"));
  // A payload cut in the middle: resume throws, and the half-restored test refuses to run.
  const auto g = io::newest_good_checkpoint((dir / "checkpoints").string());
  REQUIRE(g);
  paper_protocol u(tiny_test(dir));
  REQUIRE_THROWS_AS(u.resume(g->payload.substr(0, g->payload.size() / 2), "cut"), io_error);
  REQUIRE_THROWS_WITH(u.run(), Catch::Contains("resume() failed"));
  fs::remove_all(dir);
}

TEST_CASE("triaxial test: resume refuses other parameters, naming the first that differs",
          "[checkpoint][triaxial]") {
  const fs::path dir = fresh_dir("params");
  auto p = tiny_test(dir);
  std::string payload;
  {
    paper_protocol t(p);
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
  paper_protocol t(p);
  REQUIRE_THROWS_WITH(t.resume(payload, "ck.gtxc"), Catch::Contains("ck.gtxc") &&
                                                        Catch::Contains("pressure = 100000") &&
                                                        Catch::Contains("pressure = 50000"));
  paper_protocol u(tiny_test(dir));
  u.consolidate();
  REQUIRE_THROWS_WITH(u.resume(payload, "ck.gtxc"), Catch::Contains("before any stage"));
  fs::remove_all(dir);
}

TEST_CASE("checkpoint payloads found by fuzzing are refused or run, never undefined behaviour",
          "[checkpoint][fuzz]") {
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
