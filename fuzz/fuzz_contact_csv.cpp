// SPDX-License-Identifier: MIT
// Fuzz target: io::read_contact_csv, with the default columns and with columns of other names.
#include "fuzz_support.hpp"

#include <granulartriax/io/contact_csv.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granulartriax;
  return fuzz::run_reader(data, size, [](const std::string& path) {
    try {
      (void)io::read_contact_csv(path);
    } catch (const error&) {
    }
    (void)io::read_contact_csv(path, io::contact_columns{"a", "b", {"px", "py", "pz"}, {"Fx", "Fy", "Fz"}});
  });
}
