// SPDX-License-Identifier: MIT
// Running the built `granulartriax` from a test: a scratch folder per process, the tool's exit
// status and output, and REQUIRE_STATUS, which shows both outputs when the status is not the one
// expected.
#pragma once

#include <catch2/catch.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace granulartriax::test_tool {

namespace fs = std::filesystem;

/// The per-process scratch folder, removed at exit.
inline const fs::path& scratch() {
  struct folder {
    fs::path path = fs::temp_directory_path() / ("granulartriax-tool-test-" + std::to_string(::getpid()));
    folder() { fs::create_directories(path); }
    folder(const folder&) = delete;
    folder& operator=(const folder&) = delete;
    ~folder() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static const folder f;
  return f.path;
}

inline std::string in_scratch(const std::string& name) { return (scratch() / name).string(); }

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Writes `text` to scratch/`name`; returns its path.
inline std::string write_config(const std::string& name, const std::string& text) {
  const std::string path = in_scratch(name);
  std::ofstream(path) << text;
  return path;
}

/// What a run of a program gave.
struct result {
  int status = -1;  ///< exit status, -1 when killed by a signal
  std::string out, err;
};

/// Runs `program ARGS` (each argument single-quoted for the shell) and collects its output.
inline result run_program(const std::string& program, const std::vector<std::string>& args) {
  static int counter = 0;
  const std::string out = in_scratch("stdout-" + std::to_string(counter)),
                    err = in_scratch("stderr-" + std::to_string(counter));
  ++counter;
  // Under timeout(1): a tool that hangs (or a script that calls itself) fails its test in 10
  // minutes instead of stopping the suite.
  std::string cmd = "timeout --kill-after=10 600 '" + program + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " >'" + out + "' 2>'" + err + "'";
  const int raw = std::system(cmd.c_str());
  result r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

/// Runs `granulartriax ARGS`.
inline result run(const std::vector<std::string>& args) { return run_program(GRANULARTRIAX_TOOL, args); }

}  // namespace granulartriax::test_tool

#define REQUIRE_STATUS(r, s)                                                                                 \
  do {                                                                                                       \
    INFO("stdout: " << (r).out);                                                                             \
    INFO("stderr: " << (r).err);                                                                             \
    REQUIRE((r).status == (s));                                                                              \
  } while (0)
