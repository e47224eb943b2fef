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

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>

namespace {

namespace fs = std::filesystem;

using granulartriax::test_tool::finish;
using granulartriax::test_tool::process;
using granulartriax::test_tool::scratch;
using granulartriax::test_tool::start;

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

/// The tiny test run into `dir` with a checkpoint every `every` steps (and `more` arguments) and
/// stopped by SIGINT once it holds two: their paths, oldest first.
std::vector<fs::path> stopped_with_two_checkpoints(const fs::path& dir, const std::string& name,
                                                   const std::string& every = "4000",
                                                   const std::vector<std::string>& more = {}) {
  std::vector<std::string> args{"run", config_file(), "--output", dir.string(), "--checkpoint-steps", every};
  args.insert(args.end(), more.begin(), more.end());
  const process p = start(args, name);
  wait_for_checkpoint(p, dir, 1);
  ::kill(p.pid, SIGINT);
  REQUIRE(finish(p) == 128 + SIGINT);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir / "checkpoints")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() == 2);
  return files;
}

/// The files a run wrote (checkpoints and the folder's lock file, which holds a pid, aside).
std::map<std::string, std::string> outputs(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != ".granulartriax-run")
      out[e.path().filename().string()] = read_text(e.path());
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
  // Unless a run finished first (a finished test keeps no checkpoint), the last one resumes.
  if (!fs::exists(dir / "run_summary.toml")) {
    std::string err;
    const int status = run_to_end({"run", "--resume", dir.string()}, "killed-final", &err);
    INFO(err);
    REQUIRE(status == 0);
    CHECK(err.find("resumed from") != std::string::npos);
  }
  require_same_as_reference(dir);
}

TEST_CASE("resume: --until stops after a stage with a checkpoint, and --resume goes on to the uninterrupted "
          "run's files") {
  (void)reference();
  const fs::path dir = scratch() / "until";
  const auto run_until = [&](std::vector<std::string> args, const std::string& stage) {
    const process p = start(args, "until-" + stage);
    const int status = finish(p);
    const std::string out = read_text(p.out), err = read_text(p.err);
    INFO(out << err);
    REQUIRE(status == 0);
    CHECK(out.find("tiny: stopped after " + stage) != std::string::npos);
    CHECK(out.find("continue with: granulartriax run --resume " + dir.string()) != std::string::npos);
    CHECK(read_text(dir / "run_summary.toml").find("last_stage = \"" + stage + "\"") != std::string::npos);
    REQUIRE(checkpoints_in(dir) >= 1);
  };
  run_until({"run", config_file(), "--output", dir.string(), "--until", "consolidate"}, "consolidate");
  // The consolidated specimen is written; no stage after it ran.
  REQUIRE(fs::exists(dir / "consolidated.csv"));
  REQUIRE(!fs::exists(dir / "membrane_balance.csv"));
  run_until({"run", "--resume", dir.string(), "--until", "confine"}, "confine");
  REQUIRE(!fs::exists(dir / "particles_stroke_00.40mm.csv"));
  std::string err;
  REQUIRE(run_to_end({"run", "--resume", dir.string()}, "until-rest", &err) == 0);
  INFO(err);
  require_same_as_reference(dir);
  // An unknown stage is a usage error (exit status 2) naming the option.
  REQUIRE(
      run_to_end({"run", config_file(), "--output", (scratch() / "until-bad").string(), "--until", "pour"},
                 "until-bad", &err) == 2);
  CHECK(err.find("--until") != std::string::npos);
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
  const std::vector<fs::path> files = stopped_with_two_checkpoints(dir, "corrupt");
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

TEST_CASE(
    "resume: a folder whose checkpoint folder is blocked is refused before the run, nothing to resume is "
    "refused") {
  // (A checkpoint that cannot be written inside a run: reliability/test_checkpoint.cpp.)
  const fs::path dir = scratch() / "blocked";
  fs::create_directories(dir);
  std::ofstream(dir / "checkpoints") << "a file where the folder should be";
  std::string err;
  REQUIRE(run_to_end({"run", config_file(), "--output", dir.string(), "--checkpoint-steps", "2000"},
                     "blocked", &err) == 1);
  CHECK(err.find(dir.string() + " holds the outputs of an earlier run (checkpoints)") != std::string::npos);
  CHECK(read_text(dir / "checkpoints") == "a file where the folder should be");  // left as it was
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

TEST_CASE("resume: a folder, a FIFO and a link to /dev/zero named like checkpoints are skipped with their "
          "reasons, and a checkpoint under another step's name is refused") {
  (void)reference();
  const fs::path dir = scratch() / "not-files";
  const std::vector<fs::path> files = stopped_with_two_checkpoints(dir, "not-files");
  const fs::path misnamed = scratch() / "misnamed";
  fs::copy(dir, misnamed, fs::copy_options::recursive);

  // Newer names than the good checkpoints: each would be tried first. A read of the FIFO would
  // hang and one of /dev/zero would fill the memory.
  const fs::path ckpt = dir / "checkpoints";
  fs::create_directory(ckpt / "checkpoint_999999999990.gtxc");
  REQUIRE(::mkfifo((ckpt / "checkpoint_999999999991.gtxc").c_str(), 0644) == 0);
  fs::create_symlink("/dev/zero", ckpt / "checkpoint_999999999992.gtxc");
  std::string err;
  REQUIRE(run_to_end({"run", "--resume", dir.string()}, "not-files-resume", &err) == 0);
  INFO(err);
  CHECK(err.find("not a regular file (a folder)") != std::string::npos);
  CHECK(err.find("not a regular file (a FIFO)") != std::string::npos);
  CHECK(err.find("not a regular file (a character device)") != std::string::npos);
  CHECK(err.find("resumed from " + files.back().string()) != std::string::npos);
  require_same_as_reference(dir);

  // The older checkpoint under a newer step's name: resuming it would rewind the run on every
  // resume. Refused, naming the file and both steps; nothing is run.
  const fs::path older = misnamed / "checkpoints" / files.front().filename();
  const fs::path renamed = misnamed / "checkpoints" / "checkpoint_999999999999.gtxc";
  fs::rename(older, renamed);
  REQUIRE(run_to_end({"run", "--resume", misnamed.string()}, "misnamed-resume", &err) == 1);
  CHECK(err.find(renamed.string()) != std::string::npos);
  CHECK(err.find("its name says step 999999999999") != std::string::npos);
}

TEST_CASE("resume: a checkpoint of another run placed in the folder is skipped with its reason, and the run "
          "resumes its own to the uninterrupted result") {
  (void)reference();
  const fs::path dir = scratch() / "foreign";
  const std::vector<fs::path> own = stopped_with_two_checkpoints(dir, "foreign");  // steps 4,000 and 8,000
  // Another run, the same test with another seed, stopped at steps 10,000 and 20,000: its newest
  // is newer than the folder's own, so it would be resumed first.
  const std::vector<fs::path> theirs = stopped_with_two_checkpoints(
      scratch() / "foreign-other", "foreign-other", "10000", {"--set", "specimen.seed=7"});
  REQUIRE(theirs.back().filename() > own.back().filename());
  const fs::path placed = dir / "checkpoints" / theirs.back().filename();
  fs::copy_file(theirs.back(), placed);

  std::string err;
  REQUIRE(run_to_end({"run", "--resume", dir.string()}, "foreign-resume", &err) == 0);
  INFO(err);
  CHECK(err.find("skipped a bad checkpoint: " + placed.string() +
                 ": a checkpoint of another run: its --set options or threads differ from the one this "
                 "folder was started with") != std::string::npos);
  CHECK(err.find("resumed from " + own.back().string()) != std::string::npos);
  CHECK(fs::exists(placed.string() + ".rejected"));  // kept aside, out of the way
  require_same_as_reference(dir);
}
