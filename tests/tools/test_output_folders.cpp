// SPDX-License-Identifier: MIT
// An output folder belongs to one run: a second run into a folder in use is refused at once
// naming the first's pid, a folder of an earlier run's outputs is refused unless --overwrite
// (which clears only what a run wrote), and `paper` run again goes on where it stopped: it
// resumes a specimen from its checkpoint and does not run a finished one again.
#include "tool_runner.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <signal.h>

namespace {

namespace fs = std::filesystem;
using namespace granulartriax::test_tool;

/// `args` and the shrinking of tiny_overrides(): a test of a few seconds.
std::vector<std::string> tiny(std::vector<std::string> args) {
  const auto shrink = tiny_overrides();
  args.insert(args.end(), shrink.begin(), shrink.end());
  return args;
}

bool has_checkpoint(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "checkpoints", ec))
    if (e.path().extension() == ".gtxc") return true;
  return false;
}

}  // namespace

TEST_CASE("output folder: a second run into a folder in use is refused at once, naming the first's pid") {
  const fs::path dir = scratch() / "busy";
  const process first = start(tiny({"run", "--specimen", "mono3", "--size", "quick", "--output", dir.string(),
                                    "--checkpoint-steps", "2000", "--set", "threads=1"}),
                              "busy-first");
  for (int k = 0; k < 3000 && !has_checkpoint(dir); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  REQUIRE(has_checkpoint(dir));
  ::kill(first.pid, SIGSTOP);  // held still: it must not finish while the others knock
  const auto t0 = std::chrono::steady_clock::now();
  const result second =
      run(tiny({"run", "--specimen", "mono3", "--size", "quick", "--output", dir.string()}));
  REQUIRE_STATUS(second, 1);
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5));
  CHECK(second.err.find(dir.string() + " is in use by another granulartriax run (pid " +
                        std::to_string(first.pid) + ")") != std::string::npos);
  // Nor may --resume take it while the first runs.
  const result resume = run({"run", "--resume", dir.string()});
  REQUIRE_STATUS(resume, 1);
  CHECK(resume.err.find("(pid " + std::to_string(first.pid) + ")") != std::string::npos);
  // Killed, the first lets go of the folder (the kernel drops its lock) and the run resumes.
  ::kill(first.pid, SIGKILL);
  REQUIRE(finish(first) == 1000 + SIGKILL);
  const result resumed = run({"run", "--resume", dir.string()});
  REQUIRE_STATUS(resumed, 0);
  CHECK(fs::exists(dir / "run_summary.toml"));
}

TEST_CASE("output folder: a run into a finished folder is refused, --overwrite clears only a run's files") {
  const fs::path dir = scratch() / "finished";
  const result first = run(tiny({"run", "--size", "quick", "--output", dir.string()}));
  REQUIRE_STATUS(first, 0);
  const std::string first_record = read_text((dir / "record.csv").string());
  const result again =
      run(tiny({"run", "--size", "quick", "--output", dir.string(), "--set", "confine.pressure=50e3"}));
  REQUIRE_STATUS(again, 1);
  CHECK(again.err.find(dir.string() + " holds the outputs of an earlier run") != std::string::npos);
  CHECK(again.err.find("(consolidated.csv, ") != std::string::npos);  // the first of its files
  CHECK(read_text((dir / "record.csv").string()) == first_record);    // untouched
  // --overwrite: the earlier run's files go first, none of them is left beside the new run's.
  std::ofstream(dir / "particles_stroke_99.00mm.csv") << "a snapshot the new run does not write";
  const result anew = run(tiny(
      {"run", "--size", "quick", "--output", dir.string(), "--set", "confine.pressure=50e3", "--overwrite"}));
  REQUIRE_STATUS(anew, 0);
  CHECK(!fs::exists(dir / "particles_stroke_99.00mm.csv"));
  CHECK(read_text((dir / "run_summary.toml").string()).find("pressure = 50000") != std::string::npos);
  // A file no run wrote is never removed: not in a folder of one's own, refused first and then
  // --overwrite, nor beside a run's files.
  const fs::path mine = scratch() / "mine";
  fs::create_directories(mine);
  std::ofstream(mine / "notes.txt") << "my notes";
  const result refused = run(tiny({"run", "--size", "quick", "--output", mine.string()}));
  REQUIRE_STATUS(refused, 1);
  const result forced = run(tiny({"run", "--size", "quick", "--output", mine.string(), "--overwrite"}));
  REQUIRE_STATUS(forced, 1);
  CHECK(forced.err.find("holds files no granulartriax run wrote (notes.txt)") != std::string::npos);
  CHECK(read_text((mine / "notes.txt").string()) == "my notes");
  std::ofstream(dir / "notes.txt") << "my notes on the run";
  const result beside = run(tiny({"run", "--size", "quick", "--output", dir.string(), "--overwrite"}));
  REQUIRE_STATUS(beside, 1);
  CHECK(read_text((dir / "notes.txt").string()) == "my notes on the run");
  CHECK(fs::exists(dir / "record.csv"));  // nothing removed
  // A config the protocol refuses (shares that do not add up) leaves no folder behind.
  const fs::path never = scratch() / "never-made";
  const result bad = run(tiny({"run", "--size", "quick", "--output", never.string(), "--set",
                               "specimen.layers=[{diameter = 0.003, share = 0.7}]"}));
  REQUIRE_STATUS(bad, 1);
  CHECK(!fs::exists(never));
  // No label and no folder: the config file's name for both (in the working folder), said on the
  // run's first line; a resumed run keeps it.
  const std::string unlabelled = write_config("unlabelled_run.toml", "label = \"\"\n");
  fs::remove_all("unlabelled_run");
  const result named = run(tiny({"run", unlabelled, "--size", "quick", "--until", "consolidate"}));
  REQUIRE_STATUS(named, 0);
  CHECK(named.err.rfind(
            "unlabelled_run: no label given: the config file's name, \"unlabelled_run\"; output folder "
            "unlabelled_run\n",
            0) == 0);
  CHECK(read_text("unlabelled_run/run_summary.toml").find("\nlabel = \"unlabelled_run\"\n") !=
        std::string::npos);
  const result resumed = run({"run", "--resume", "unlabelled_run"});
  REQUIRE_STATUS(resumed, 0);
  CHECK(read_text("unlabelled_run/run_summary.toml").find("\nlast_stage = \"shear\"") != std::string::npos);
  CHECK(read_text("unlabelled_run/run_summary.toml").find("\nlabel = \"unlabelled_run\"\n") !=
        std::string::npos);
  fs::remove_all("unlabelled_run");
  // With an output folder and no label: the folder's name.
  const fs::path out = scratch() / "labelled-by-folder";
  const result by_folder = run(tiny(
      {"run", "--size", "quick", "--set", "label=\"\"", "--output", out.string(), "--until", "consolidate"}));
  REQUIRE_STATUS(by_folder, 0);
  CHECK(by_folder.err.find("labelled-by-folder: no label given: the output folder's name") !=
        std::string::npos);
}

TEST_CASE(
    "paper: the same command again goes on: a stopped specimen resumes, a finished one is not run again") {
  const fs::path dir = scratch() / "paper";
  const auto paper = [&](std::vector<std::string> extra) {
    std::vector<std::string> args =
        tiny({"paper", "--size", "quick", "--only", "mono3", "--output", dir.string()});
    args.insert(args.end(), extra.begin(), extra.end());
    return run(args);
  };
  const result part = paper({"--until", "consolidate"});
  REQUIRE_STATUS(part, 0);
  CHECK(part.out.find("mono3: stopped after consolidate") != std::string::npos);
  const result rest = paper({});
  REQUIRE_STATUS(rest, 0);
  CHECK(rest.err.find("mono3: resumed from") != std::string::npos);
  const std::string record = read_text((dir / "mono3" / "record.csv").string());
  const result none = paper({});
  REQUIRE_STATUS(none, 0);
  CHECK(none.out.find("mono3: finished earlier with these settings, not run again") != std::string::npos);
  CHECK(read_text((dir / "mono3" / "record.csv").string()) == record);
  CHECK(read_text((dir / "summary.csv").string()).find("mono3,") != std::string::npos);
  // Other settings: refused, nothing lost; --overwrite runs it anew.
  const result other = paper({"--set", "confine.pressure=50e3"});
  REQUIRE_STATUS(other, 1);
  CHECK(other.err.find("holds the outputs of an earlier run") != std::string::npos);
  CHECK(read_text((dir / "mono3" / "record.csv").string()) == record);
  // A checkpoint of another invocation is refused too, naming it.
  const result stopped = paper({"--set", "confine.pressure=50e3", "--overwrite", "--until", "consolidate"});
  REQUIRE_STATUS(stopped, 0);
  const result mixed = paper({"--set", "confine.pressure=70e3"});
  REQUIRE_STATUS(mixed, 1);
  CHECK(mixed.err.find(": a checkpoint of another run: its --set options or threads differ from this `paper` "
                       "command's: --overwrite starts mono3 anew") != std::string::npos);
  const result anew = paper({"--set", "confine.pressure=50e3"});
  REQUIRE_STATUS(anew, 0);
  CHECK(read_text((dir / "mono3" / "run_summary.toml").string()).find("pressure = 50000") !=
        std::string::npos);
}

TEST_CASE("paper --seeds: one run per seed, seed 1 in NAME and seed K in NAME-seedK, each its own pour") {
  const fs::path dir = scratch() / "paper-seeds";
  const auto paper = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = tiny(
        {"paper", "--size", "quick", "--only", "mono5", "--output", dir.string(), "--until", "consolidate"});
    args.insert(args.end(), extra.begin(), extra.end());
    return run(args);
  };
  const result two = paper({"--seeds", "3,1"});
  REQUIRE_STATUS(two, 0);
  const std::string first = read_text((dir / "mono5" / "run_summary.toml").string());
  const std::string third = read_text((dir / "mono5-seed3" / "run_summary.toml").string());
  CHECK(first.find("\nspecimen.seed = 1\n") != std::string::npos);
  CHECK(third.find("\nspecimen.seed = 3\n") != std::string::npos);
  CHECK(third.find("\nlabel = \"mono5-seed3\"\n") != std::string::npos);
  // Another seed is another pour: the grains lie elsewhere.
  CHECK(read_text((dir / "mono5" / "consolidated.csv").string()) !=
        read_text((dir / "mono5-seed3" / "consolidated.csv").string()));
  const std::string csv = read_text((dir / "summary.csv").string());
  CHECK(csv.find("\nmono5,") < csv.find("\nmono5-seed3,"));  // seed by seed
  // The same command again: both finished, neither run again.
  const result again = paper({"--seeds", "1,3"});
  REQUIRE_STATUS(again, 0);
  CHECK(again.out.find("mono5-seed3: finished earlier with these settings") != std::string::npos);
  // A seed twice, or a seed set beside --seeds: usage errors before any folder is touched.
  const result twice = paper({"--seeds", "2,2"});
  REQUIRE_STATUS(twice, 2);
  CHECK(twice.err.find("--seeds: a seed is given twice") != std::string::npos);
  const result set = paper({"--set", "specimen.seed=4"});
  REQUIRE_STATUS(set, 2);
  CHECK(set.err.find("paper's seeds are given by --seeds") != std::string::npos);
  CHECK(!fs::exists(dir / "mono5-seed2"));
  CHECK(!fs::exists(dir / "mono5-seed4"));
}

TEST_CASE("strain and pressure refuse an output that is an input or another output, by file identity") {
  // The inputs: two configurations of four particles, and their contacts.
  const fs::path dir = scratch() / "identity";
  fs::create_directories(dir);
  const std::string ref = (dir / "ref.csv").string(), cur = (dir / "cur.csv").string();
  const std::string particles = "id,x,y,z,radius,species\n1,0,0,0,0.001,0\n2,0.01,0,0,0.001,0\n"
                                "3,0,0.01,0,0.001,0\n4,0,0,0.01,0.001,0\n";
  std::ofstream(ref) << particles;
  std::ofstream(cur) << particles;
  fs::create_symlink(cur, dir / "link-to-cur.csv");
  fs::create_hard_link(ref, dir / "hard-to-ref.csv");
  struct refused {
    std::vector<std::string> args;
    std::string expect;
  };
  const std::string up = (dir / "sub" / ".." / "cur.csv").string();
  fs::create_directories(dir / "sub");
  for (const auto& [args, expect] :
       std::vector<refused>{{{"--output", (dir / "link-to-cur.csv").string()}, "is the input --current"},
                            {{"--output", (dir / "hard-to-ref.csv").string()}, "is the input --reference"},
                            {{"--output", up}, "is the input --current"},
                            {{"--output", (dir / "e.csv").string(), "--histogram", (dir / "e.csv").string()},
                             "--histogram " + (dir / "e.csv").string() + " is also --output"}}) {
    std::vector<std::string> all{"strain", "--reference", ref, "--current", cur};
    all.insert(all.end(), args.begin(), args.end());
    const result r = run(all);
    INFO(expect);
    REQUIRE_STATUS(r, 2);
    CHECK(r.err.find(expect) != std::string::npos);
  }
  CHECK(read_text(cur) == particles);  // never written
  CHECK(read_text(ref) == particles);
  CHECK(!fs::exists(dir / "e.csv"));
  // pressure --output STEM writes STEM.csv and STEM.vtu: neither may be the snapshot.
  const std::string contacts = (dir / "contacts.csv").string();
  std::ofstream(contacts) << "id_i,id_j,cx,cy,cz,fx,fy,fz\n1,3,0.005,0,0.005,1,0,0\n";
  const result p =
      run({"pressure", "--snapshot", ref, "--contacts", contacts, "--output", (dir / "ref").string()});
  REQUIRE_STATUS(p, 2);
  CHECK(p.err.find("is the input --snapshot") != std::string::npos);
  CHECK(read_text(ref) == particles);
}
