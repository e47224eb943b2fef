// SPDX-License-Identifier: MIT
// Running the built `granulartriax` from a test: a scratch folder per process, the tool's exit
// status and output, a run in the background (start, finish), and REQUIRE_STATUS, which shows
// both outputs when the status is not the one expected.
#pragma once

#include <catch2/catch.hpp>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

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

/// The shrinking of a config to a test of a few seconds: the tiny test of test_cli.cpp.
inline std::vector<std::string> tiny_overrides() {
  std::vector<std::string> args;
  for (const char* set : {"specimen.basis=\"height\"", "specimen.amount=0.012", "specimen.mould_radius=0.008",
                          "material.glass_youngs_scale=0.01", "consolidate.min_time=0.03",
                          "confine.ramp_time=0.02", "confine.hold_time=0.005", "confine.max_hold_time=0.5",
                          "confine.equilibrium_ratio=0.05", "shear.rate_scale=240", "shear.stroke=0.0004",
                          "shear.snapshot_strokes=[0, 0.0004]", "shear.records=20"}) {
    args.emplace_back("--set");
    args.emplace_back(set);
  }
  return args;
}

/// A tool running in the background: its pid and where its output goes.
struct process {
  pid_t pid = -1;
  std::string out, err;
};

/// Starts the tool with `args`, its stdout and stderr to scratch/`name`.out and .err.
inline process start(const std::vector<std::string>& args, const std::string& name) {
  process p;
  p.out = (scratch() / (name + ".out")).string();
  p.err = (scratch() / (name + ".err")).string();
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, p.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, p.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> all{GRANULARTRIAX_TOOL};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int rc = posix_spawn(&p.pid, GRANULARTRIAX_TOOL, &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  REQUIRE(rc == 0);
  return p;
}

/// Waits for `p`: its exit status, or 1000 + the signal that killed it.
inline int finish(const process& p) {
  int raw = 0;
  REQUIRE(::waitpid(p.pid, &raw, 0) == p.pid);
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : 1000 + WTERMSIG(raw);
}

}  // namespace granulartriax::test_tool

#define REQUIRE_STATUS(r, s)                                                                                 \
  do {                                                                                                       \
    INFO("stdout: " << (r).out);                                                                             \
    INFO("stderr: " << (r).err);                                                                             \
    REQUIRE((r).status == (s));                                                                              \
  } while (0)
