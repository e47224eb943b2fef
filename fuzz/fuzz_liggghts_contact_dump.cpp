// SPDX-License-Identifier: MIT
// Fuzz target: io::first_local_compute and io::read_liggghts_contact_dump (LIGGGHTS dump local of
// compute pair/gran/local), the way `granulartriax pressure --contact-format liggghts` calls them:
// the compute's id from the first ITEM: ENTRIES line, the columns of `pos id force contactPoint`.
#include "fuzz_support.hpp"

#include <granulartriax/io/liggghts_contact_dump.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granulartriax;
  return fuzz::run_reader(data, size, [](const std::string& path) {
    std::string compute = "cpgl";
    try {
      compute = io::first_local_compute(path).id;
    } catch (const error&) {
    }
    io::contact_columns columns;
    try {
      columns = io::pair_gran_local_columns(compute, {"pos", "id", "force", "contactPoint"});
    } catch (const config_error&) {
      columns = io::pair_gran_local_columns("cpgl", {"pos", "id", "force", "contactPoint"});
    }
    (void)io::read_liggghts_contact_dump(path, columns);
  });
}
