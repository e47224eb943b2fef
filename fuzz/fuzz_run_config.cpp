// SPDX-License-Identifier: MIT
// Fuzz target: the TOML config file of `granulartriax run` (tool::apply_config_file on a preset),
// toml++'s parser included (compiled header-only here, so that it is instrumented too).
#include "fuzz_support.hpp"

#include "granulartriax/config_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granulartriax;
  return fuzz::run_reader(data, size, [](const std::string& path) {
    tool::run_config c = tool::preset("mono3", "quick");
    tool::apply_config_file(path, c);
  });
}
