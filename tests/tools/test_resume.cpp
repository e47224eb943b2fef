// SPDX-License-Identifier: MIT
// Faults injected into real runs of the tool: killed with SIGKILL at random moments and resumed,
// stopped by SIGINT/SIGTERM, a corrupt newest checkpoint, a file-size limit (a full disk) and a
// blocked checkpoint folder. Every resumed run must end with the files of the uninterrupted one.
#include "tool_runner.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace {

namespace fs = std::filesystem;

using granulartriax::test_tool::scratch;

std::string read_text(const fs::path& path) { return granulartriax::test_tool::read_text(path.string()); }

/// The tiny test of test_cli.cpp: ~140,000 steps, a few seconds.
const std::string& config_file() {
  static const std::string path = [] {
    const std::string p = (scratch() / "tiny.toml").string();
    std::ofstream(p) << R"(label = "tiny"
threads = 1
[specimen]
mould_radius = 0.005
amount = 0.01
[material]
glass_youngs_scale = 0.01
[consolidate]
min_time = 0.03
[confine]
ramp_time = 0.02
hold_time = 0.005
max_hold_time = 0.5
equilibrium_ratio = 0.05
[shear]
rate_scale = 240
stroke = 0.0004
snapshot_strokes = [0, 0.0004]
records = 20
)";
    return p;
  }();
  return path;
}

/// A running tool: its pid and where its output goes.
struct process {
  pid_t pid = -1;
  std::string out, err;
};

process start(const std::vector<std::string>& args, const std::string& name) {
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

/// Exit status, or 1000 + the signal that killed it.
int finish(const process& p) {
  int raw = 0;
  REQUIRE(::waitpid(p.pid, &raw, 0) == p.pid);
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : 1000 + WTERMSIG(raw);
}

int run_to_end(const std::vector<std::string>& args, const std::string& name, std::string* err = nullptr) {
  const process p = start(args, name);
  const int status = finish(p);
  if (err) *err = read_text(p.err);
  return status;
}

/// The checkpoints in `dir`/checkpoints (finished files only).
std::size_t checkpoints_in(const fs::path& dir) {
  std::size_t n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "checkpoints", ec)) n += e.path().extension() == ".gtxc";
  return n;
}

/// Waits until the run has written a checkpoint (or ended).
void wait_for_checkpoint(const process& p, const fs::path& dir, std::size_t more_than) {
  for (int k = 0; k < 6000 && checkpoints_in(dir) <= more_than; ++k) {
    int raw = 0;
    if (::waitpid(p.pid, &raw, WNOHANG) == p.pid)
      FAIL("the run ended before writing a checkpoint: " << read_text(p.err));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

/// The files a run wrote (checkpoints aside).
std::map<std::string, std::string> outputs(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) out[e.path().filename().string()] = read_text(e.path());
  return out;
}

/// The uninterrupted run, once.
const std::map<std::string, std::string>& reference() {
  static const std::map<std::string, std::string> files = [] {
    const fs::path dir = scratch() / "reference";
    std::string err;
    const int status = run_to_end({"run", config_file(), "--output", dir.string()}, "reference", &err);
    INFO(err);
    REQUIRE(status == 0);
    return outputs(dir);
  }();
  return files;
}

void require_same_as_reference(const fs::path& dir) {
  const auto& ref = reference();
  const auto got = outputs(dir);
  REQUIRE(ref.count("record.csv") == 1);
  REQUIRE(got.size() == ref.size());
  for (const auto& [name, text] : ref) {
    CAPTURE(name);
    REQUIRE(got.count(name) == 1);
    // Bitwise: the same rows, no duplicate, none missing.
    REQUIRE(got.at(name) == text);
  }
}

}  // namespace

TEST_CASE("resume: killed with SIGKILL at random moments, the run resumes to the uninterrupted result") {
  (void)reference();
  const fs::path dir = scratch() / "killed";
  std::mt19937 rng(2026);
  std::uniform_int_distribution<int> extra_ms(0, 800);
  std::vector<std::string> args = {"run",        config_file(),        "--output",
                                   dir.string(), "--checkpoint-steps", "3000"};
  for (int kill = 0; kill < 4; ++kill) {
    const std::size_t before = checkpoints_in(dir);
    const process p = start(args, "killed" + std::to_string(kill));
    wait_for_checkpoint(p, dir, kill == 0 ? 0 : before - 1);
    std::this_thread::sleep_for(std::chrono::milliseconds(extra_ms(rng)));
    ::kill(p.pid, SIGKILL);
    const int status = finish(p);
    INFO(read_text(p.err));
    REQUIRE((status == 1000 + SIGKILL || status == 0));
    if (status == 0) break;  // it finished first: nothing left to interrupt
    args = {"run", "--resume", dir.string(), "--checkpoint-steps", "3000"};
  }
  std::string err;
  const int status = run_to_end({"run", "--resume", dir.string()}, "killed-final", &err);
  INFO(err);
  REQUIRE(status == 0);
  CHECK(err.find("resumed from") != std::string::npos);
  require_same_as_reference(dir);
}

TEST_CASE(
    "resume: SIGINT and SIGTERM write a checkpoint, say how to resume, and exit with 128 + the signal") {
  (void)reference();
  for (const int sig : {SIGINT, SIGTERM}) {
    CAPTURE(sig);
    const fs::path dir = scratch() / ("signal" + std::to_string(sig));
    const process p = start({"run", config_file(), "--output", dir.string(), "--checkpoint-steps", "20000"},
                            "signal" + std::to_string(sig));
    wait_for_checkpoint(p, dir, 0);
    ::kill(p.pid, sig);
    const int status = finish(p);
    const std::string err = read_text(p.err);
    INFO(err);
    REQUIRE(status == 128 + sig);
    CHECK(err.find(sig == SIGINT ? "stopped by SIGINT" : "stopped by SIGTERM") != std::string::npos);
    CHECK(err.find("resume with: granulartriax run --resume " + dir.string()) != std::string::npos);
    std::string err2;
    REQUIRE(run_to_end({"run", "--resume", dir.string()}, "signal-resume", &err2) == 0);
    require_same_as_reference(dir);
  }
}

TEST_CASE(
    "resume: a corrupt newest checkpoint is reported and the previous one is used, none good is refused") {
  (void)reference();
  const fs::path dir = scratch() / "corrupt";
  const process p =
      start({"run", config_file(), "--output", dir.string(), "--checkpoint-steps", "4000"}, "corrupt");
  wait_for_checkpoint(p, dir, 1);
  ::kill(p.pid, SIGINT);
  REQUIRE(finish(p) == 128 + SIGINT);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir / "checkpoints")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() == 2);
  {
    std::string bytes = read_text(files.back());
    bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
    std::ofstream(files.back(), std::ios::binary | std::ios::trunc) << bytes;
  }
  const fs::path copy = scratch() / "corrupt-copy";
  fs::copy(dir, copy, fs::copy_options::recursive);
  std::string err;
  REQUIRE(run_to_end({"run", "--resume", dir.string()}, "corrupt-resume", &err) == 0);
  CHECK(err.find("skipped a bad checkpoint") != std::string::npos);
  CHECK(err.find("checksum mismatch") != std::string::npos);
  CHECK(err.find("resumed from " + files.front().string()) != std::string::npos);
  CHECK(fs::exists(files.back().string() + ".rejected"));
  require_same_as_reference(dir);

  // Both cut short: the run refuses, naming each file and what is wrong, and loads nothing.
  for (const auto& e : fs::directory_iterator(copy / "checkpoints")) {
    const std::string bytes = read_text(e.path());
    std::ofstream(e.path(), std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 3);
  }
  REQUIRE(run_to_end({"run", "--resume", copy.string()}, "corrupt-none", &err) == 1);
  CHECK(err.find("no good checkpoint") != std::string::npos);
  CHECK(err.find("cut short") != std::string::npos);
}

TEST_CASE("resume: a full disk stops the run with a clear error and keeps the last good checkpoint") {
  (void)reference();
  const fs::path dir = scratch() / "full";
  // `ulimit -f` (in KiB): the small checkpoints of the consolidation fit, those with the
  // membrane (~270 kB) do not; write() fails as on a full disk.
  const std::string cmd = "ulimit -f 200; '" + std::string(GRANULARTRIAX_TOOL) + "' run '" + config_file() +
                          "' --output '" + dir.string() + "' --checkpoint-steps 20000 >'" +
                          (scratch() / "full.out").string() + "' 2>'" + (scratch() / "full.err").string() +
                          "'";
  const int raw = std::system(cmd.c_str());
  const std::string err = read_text(scratch() / "full.err");
  INFO(err);
  REQUIRE(WIFEXITED(raw));
  REQUIRE(WEXITSTATUS(raw) == 1);
  CHECK(err.find("writing the checkpoint failed: File too large") != std::string::npos);
  REQUIRE(checkpoints_in(dir) >= 1);
  for (const auto& e : fs::directory_iterator(dir / "checkpoints")) CHECK(e.path().extension() == ".gtxc");
  std::string err2;
  REQUIRE(run_to_end({"run", "--resume", dir.string()}, "full-resume", &err2) == 0);
  require_same_as_reference(dir);
}

TEST_CASE("resume: an unwritable checkpoint folder stops the run at once with the path, nothing to resume is "
          "refused") {
  const fs::path dir = scratch() / "blocked";
  fs::create_directories(dir);
  std::ofstream(dir / "checkpoints") << "a file where the folder should be";
  std::string err;
  REQUIRE(run_to_end({"run", config_file(), "--output", dir.string(), "--checkpoint-steps", "2000"},
                     "blocked", &err) == 1);
  CHECK(err.find((dir / "checkpoints").string()) != std::string::npos);
  CHECK(err.find("cannot create the checkpoint folder") != std::string::npos);
  const fs::path empty = scratch() / "empty";
  fs::create_directories(empty);
  REQUIRE(run_to_end({"run", "--resume", empty.string()}, "empty", &err) == 1);
  CHECK(err.find("no good checkpoint in " + (empty / "checkpoints").string()) != std::string::npos);
  REQUIRE(run_to_end({"run", config_file(), "--resume", empty.string()}, "both", &err) == 2);
}

TEST_CASE("resume: a new run refuses a folder holding an earlier run's checkpoints, before it starts") {
  const fs::path dir = scratch() / "earlier";
  fs::create_directories(dir / "checkpoints");
  std::ofstream(dir / "checkpoints" / "checkpoint_000000001234.gtxc") << "an earlier run's";
  std::string err;
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(run_to_end({"run", config_file(), "--output", dir.string()}, "earlier", &err) == 1);
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5));  // refused, not run
  CHECK(err.find("holds checkpoints of an earlier run (checkpoint_000000001234.gtxc)") != std::string::npos);
  CHECK(err.find("granulartriax run --resume " + dir.string()) != std::string::npos);
  CHECK(fs::exists(dir / "checkpoints" / "checkpoint_000000001234.gtxc"));  // nothing removed
}
