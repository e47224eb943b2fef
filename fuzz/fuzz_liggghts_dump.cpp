// SPDX-License-Identifier: MIT
// Fuzz target: io::read_liggghts_dump (LIGGGHTS / LAMMPS dump custom text files).
#include "fuzz_support.hpp"

#include <granulartriax/io/liggghts_dump.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granulartriax;
  return fuzz::run_reader(data, size, [](const std::string& path) { (void)io::read_liggghts_dump(path); });
}
