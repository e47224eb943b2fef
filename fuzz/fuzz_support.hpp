// SPDX-License-Identifier: MIT
// Shared by the fuzz targets: the readers take a path, so each input is written to one
// temporary file per process (reused) and the reader is run on it; a granulartriax::error is the
// expected outcome of bad input, anything else (another exception, a crash, a sanitizer report,
// a hang, a memory blow-up) is a finding.
#pragma once

#include <granulartriax/core/error.hpp>

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace granulartriax::fuzz {

/// The per-process input file, removed at exit.
inline const std::string& input_path() {
  struct file {
    std::string path = (std::filesystem::temp_directory_path() /
                        ("granulartriax-fuzz-" + std::to_string(::getpid()) + ".input"))
                           .string();
    file() = default;
    file(const file&) = delete;
    file& operator=(const file&) = delete;
    ~file() {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
  };
  static const file f;
  return f.path;
}

/// Writes the input bytes to input_path() and calls `read(path)`; swallows granulartriax::error.
template <class Read>
int run_reader(const std::uint8_t* data, std::size_t size, Read&& read) {
  const std::string& path = input_path();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    if (out.fail()) std::abort();  // the harness, not the reader, failed
  }
  try {
    read(path);
  } catch (const granulartriax::error&) {
    // the documented outcome of bad input
  }
  return 0;
}

}  // namespace granulartriax::fuzz
