// SPDX-License-Identifier: MIT
// Helpers for the io tests: unique temporary files, raw text I/O, io_error checks.
#pragma once

#include <granulartriax/core/error.hpp>

#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace granulartriax::test {

/// The per-process temporary folder of the io tests, removed with its content at exit.
inline const std::filesystem::path& test_folder() {
  struct folder {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("granulartriax-io-test-" + std::to_string(::getpid()));
    folder() { std::filesystem::create_directories(path); }
    folder(const folder&) = delete;
    folder& operator=(const folder&) = delete;
    ~folder() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const folder f;
  return f.path;
}

/// A fresh path in the test folder; the file is removed at scope exit.
class temp_file {
public:
  explicit temp_file(const std::string& name) {
    static int counter = 0;
    m_path = (test_folder() / (std::to_string(counter++) + "-" + name)).string();
  }
  temp_file(const temp_file&) = delete;
  temp_file& operator=(const temp_file&) = delete;
  ~temp_file() {
    std::error_code ec;
    std::filesystem::remove(m_path, ec);
  }
  [[nodiscard]] const std::string& path() const { return m_path; }

private:
  std::string m_path;
};

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  REQUIRE(out.good());
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `f`, requires it to throw io_error, and returns the error.
template <class F>
io_error require_io_error(F&& f) {
  try {
    f();
  } catch (const io_error& e) {
    return e;
  } catch (const std::exception& e) {
    FAIL("expected granulartriax::io_error, got another exception: " << e.what());
  }
  FAIL("expected granulartriax::io_error, nothing was thrown");
  throw;  // unreachable: FAIL throws
}

}  // namespace granulartriax::test
