// SPDX-License-Identifier: MIT
// Fuzz target: checkpoints. The input as a whole file (io::read_checkpoint_file: header, version,
// size, checksum) and, bypassing the checksum, as a payload for simulation::load_state, whose
// own checks must refuse every inconsistent stream with an io_error.
#include "fuzz_support.hpp"

#include <granulartriax/io/checkpoint_file.hpp>
#include <granulartriax/material/presets.hpp>
#include <granulartriax/simulation/simulation.hpp>

#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granulartriax;
  fuzz::run_reader(data, size, [](const std::string& path) { (void)io::read_checkpoint_file(path); });
  // The seed corpus holds payloads of a simulation made like this one (fuzz/corpus/checkpoint).
  static const material::paper_materials m = material::paper_table_1(0.01);
  simulation::simulation<> sim(m.table, {.time_step = 2e-6});
  binary_reader r(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz input");
  try {
    sim.load_state(r);
    r.expect_end();
    sim.run(3);  // a state that loads must also step (or stop with a granulartriax error)
  } catch (const error&) {
  }
  return 0;
}
