// SPDX-License-Identifier: MIT
// Soak: a small specimen in its membrane, confined and sheared for many steps with checkpoints
// written all along, must not grow in resident memory once it is running.
#include "../checkpoint_test_support.hpp"

#include <granulartriax/triaxial/triaxial_protocol.hpp>

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

using namespace granulartriax;
namespace fs = std::filesystem;

namespace {

/// Resident set size of this process [bytes] (/proc/self/statm, second field, in pages).
std::size_t resident_bytes() {
  std::ifstream in("/proc/self/statm");
  std::size_t size = 0, resident = 0;
  in >> size >> resident;
  return resident * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}

}  // namespace

TEST_CASE("soak: a confined specimen sheared for 150,000 steps, checkpoints included, keeps its memory",
          "[soak]") {
  // The checkpoint tests' tiny specimen, sheared slowly: a long shear stage (about 175,000 steps).
  const fs::path dir = checkpoint_test::fresh_dir("soak");
  triaxial::triaxial_params p = checkpoint_test::tiny_test(dir);
  p.rate_scale = 12;
  p.records_per_stage = 10;  // the record rows are kept in memory by design: few of them
  p.snapshot_strokes = {};
  checkpoint_test::paper_protocol t(p);
  triaxial::checkpoint_options o;
  o.every_steps = 10000;
  t.set_checkpoints(o);
  t.consolidate();
  t.build_membrane();
  t.confine();
  // The shear stage in slices: memory after the first slice (every buffer at its working size)
  // against the end.
  std::size_t first = 0, last = 0;
  const std::size_t start = t.sim().step_count();
  std::size_t slices = 0;
  std::size_t checkpoints_before = t.checkpoints_written();
  std::size_t step_first = 0;
  // shear() runs to the end in one call; watch its memory from the progress of the simulation.
  t.sim().add_observer(5000, [&](const simulation::simulation<>& s) {
    if (t.current_stage() != triaxial::stage::shear) return;
    ++slices;
    if (slices == 2) {
      first = resident_bytes();
      step_first = s.step_count();
    }
    last = resident_bytes();
    if (std::getenv("GRANULARTRIAX_SOAK_TRACE")) std::fprintf(stderr, "%zu %zu\n", s.step_count(), last);
  });
  t.shear();
  const std::size_t steps = t.sim().step_count() - start;
  INFO("shear steps " << steps << ", slices " << slices << ", resident after slice 2: " << first
                      << " B, at the end: " << last << " B, checkpoints written "
                      << t.checkpoints_written() - checkpoints_before);
  REQUIRE(steps > 150000);
  REQUIRE(t.sim().step_count() - step_first > 120000);
  REQUIRE(t.checkpoints_written() - checkpoints_before >= 12);
  // Nothing grows per step: within 256 kB (the allocator's own slack), over > 120,000 steps.
  CHECK(last <= first + 256 * 1024);
  fs::remove_all(dir);
}
