// SPDX-License-Identifier: MIT
// Fuzz target: io::read_snapshot_csv, with the default columns and with a mapping of other names.
#include "fuzz_support.hpp"

#include <granulartriax/io/snapshot_csv.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granulartriax;
  return fuzz::run_reader(data, size, [](const std::string& path) {
    try {
      (void)io::read_snapshot_csv(path);
    } catch (const error&) {
    }
    (void)io::read_snapshot_csv(
        path, io::column_mapping{
                  .id = "ID", .x = "pos_x", .y = "pos_y", .z = "pos_z", .radius = "r", .species = ""});
  });
}
