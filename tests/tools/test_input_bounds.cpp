// SPDX-License-Identifier: MIT
// Bounds on what a user types, on real runs of the tool: integers checked before they are
// narrowed, the thread count capped, strings and files of a bounded size, the checks across keys
// naming the lines that set them, specimens too large for the machine refused before anything
// is allocated, and readers that stop at an overlong line and quote a bounded, escaped excerpt.
#include "tool_runner.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

using namespace granulartriax::test_tool;

namespace {

/// True when `text` holds no byte a terminal would act on (controls other than a line break).
bool printable(const std::string& text) {
  return std::none_of(text.begin(), text.end(), [](char ch) {
    const auto u = static_cast<unsigned char>(ch);
    return (u < 0x20 && ch != '\n') || u == 0x7f;
  });
}

struct bad_config {
  std::string text, expect;
};

/// Runs `run CONFIG` on each case: refused before anything runs (status 1, no output folder),
/// naming the file and what the case expects, in a message of bounded, printable text.
void require_refused(const std::vector<bad_config>& cases, const std::string& stem) {
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string name = stem + std::to_string(k) + ".toml";
    const std::string file = write_config(name, cases[k].text);
    const std::string never = in_scratch(stem + "-never-" + std::to_string(k));
    const result r = run({"run", file, "--output", never});
    INFO(cases[k].text.substr(0, 200));
    REQUIRE_STATUS(r, 1);
    CHECK(r.err.find(file) != std::string::npos);
    CHECK(r.err.find(cases[k].expect) != std::string::npos);
    CHECK(r.err.size() < 2000);
    CHECK(printable(r.err));
    CHECK_FALSE(std::filesystem::exists(never));
  }
}

}  // namespace

TEST_CASE("run: integers are range-checked before they are narrowed, and the thread count is capped") {
  require_refused({{"threads = 100000\n", ":1: threads must be <= 1024, got 100000"},
                   {"threads = 3000000000\n", ":1: threads must be <= 1024, got 3000000000"},
                   {"threads = -1\n", ":1: threads must be >= 0, got -1"},
                   {"[specimen]\nseed = -1\n", ":2: specimen.seed must be >= 0, got -1"},
                   {"[shear]\nrecords = 2000000\n", ":2: shear.records must be <= 1000000, got 2000000"}},
                  "int");
  // An option's value: CLI11 2.1 reads "-1" into a size_t as 2^64 - 1; a usage error instead.
  // (The stroke would crush the specimen: were the option let through, the run would stop at once.)
  const result r = run({"run", "--checkpoint-steps", "-1", "--set", "shear.stroke=0.075", "--output",
                        in_scratch("steps-never")});
  REQUIRE_STATUS(r, 2);
  CHECK(r.err.find("--checkpoint-steps") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(in_scratch("steps-never")));
}

TEST_CASE("run: strings, lists and the config file itself have bounded sizes") {
  require_refused(
      {{"label = \"a\\u0001b\"\n", ":1: label must not hold control characters, got 'a\\x01b'"},
       {"label = \"" + std::string(300, 'x') + "\"\n", ":1: label must be at most 200 bytes, got 300 ('xxx"},
       {"output = \"" + std::string(5000, 'd') + "\"\n", ":1: output must be at most 4096 bytes, got 5000"},
       {"[shear]\nsnapshot_strokes = [0, 0.005, 0.005]\n",
        ":2: shear.snapshot_strokes entries must differ, 0.005 appears twice"},
       {"[shear]\nsnapshot_strokes = [" +
            [] {
              std::string v;
              for (int k = 0; k < 201; ++k) v += (k ? ", " : "") + std::to_string(k * 1e-5);
              return v;
            }() +
            "]\n",
        ":2: shear.snapshot_strokes must have at most 200 entries, got 201"},
       {"[confine]\nmodel = \"" + std::string(100000, 'm') + "\"\n", "got \"mmmm"},
       {std::string(1100000, '#') + "\n", "holds more than the 1048576 bytes a config file may have"}},
      "size");
}

TEST_CASE("run: a check across keys names the file and line of each key it concerns") {
  require_refused(
      {// The paper-size mono3 preset: 80 mm high, 1.5 mm grains.
       {"label = \"cross\"\n[shear]\nstroke = 0.075\n", ":3: shear.stroke: granulartriax::triaxial: stroke"},
       {"[shear]\nstroke = 0.004\nsnapshot_strokes = [0, 0.006]\n",
        ":3: shear.snapshot_strokes, " /* FILE */},
       {"[membrane]\nparticle_radius = 0.0006\n", ":2: membrane.particle_radius: granulartriax::triaxial: "
                                                  "membrane_particle_radius 0.000600 m exceeds a "
                                                  "third of the smallest grain radius"},
       {"[specimen]\nmould_radius = 0.019\n[[specimen.layers]]\ndiameter = 0.003\nshare = 0.6\n"
        "[[specimen.layers]]\ndiameter = 0.005\nshare = 0.6\n",
        ": specimen.layers: granulartriax::triaxial::specimen: the layers' shares add up to 1.2"}},
      "cross");
  // Both keys of the snapshot case, each with its line.
  const std::string file = in_scratch("cross1.toml");
  const result r = run({"run", file, "--output", in_scratch("cross-again")});
  CHECK(r.err.find(file + ":3: shear.snapshot_strokes, " + file + ":2: shear.stroke: ") != std::string::npos);
  // --set is named as such.
  const result s = run({"run", "--set", "shear.stroke=0.075", "--output", in_scratch("cross-set")});
  REQUIRE_STATUS(s, 1);
  CHECK(s.err.find("--set shear.stroke=0.075:1: shear.stroke: ") != std::string::npos);
}

TEST_CASE("run: a specimen too large for its indices or for the machine is refused before anything is "
          "allocated, naming the keys") {
  require_refused({{"[specimen]\nbasis = \"count\"\namount = 1e12\n",
                    ":3: specimen.amount: granulartriax::triaxial::specimen: would get 1e+12 particles up to "
                    "layer 1 from amount 1e+12, more than the 400000000 a specimen may have"},
                   {"[specimen]\nmould_radius = 1e300\n", ":2: specimen.mould_radius: "},
                   // 3e8 grains of 3 mm in a 19 mm mould stand 6 km high in a membrane of 9e8 particles.
                   {"[specimen]\nbasis = \"count\"\namount = 3e8\n",
                    "specimen.amount, specimen.mould_radius and membrane.particle_radius ask for about 3e+08 "
                    "grains and "}},
                  "huge");
  const result r = run({"run", "--set", "specimen.basis=\"count\"", "--set", "specimen.amount=3e8",
                        "--output", in_scratch("huge-set")});
  REQUIRE_STATUS(r, 1);
  CHECK(r.err.find("more than this machine's") != std::string::npos);
  // paper names the specimen it refuses.
  const result p = run({"paper", "--size", "quick", "--only", "mono5", "--set", "specimen.mould_radius=1e300",
                        "--output", in_scratch("huge-paper")});
  REQUIRE_STATUS(p, 1);
  CHECK(p.err.find("mono5: --set specimen.mould_radius=1e300:1: specimen.mould_radius: ") !=
        std::string::npos);
}

TEST_CASE("readers: an overlong line stops the read at the bound, and a message quotes a bounded, escaped "
          "excerpt") {
  const std::string contacts = in_scratch("bounds-contacts.csv");
  std::ofstream(contacts) << "id_i,id_j,cx,cy,cz,fx,fy,fz\n1,2,0.01,0,0,1,0,0\n";
  const auto pressure_on = [&](const std::string& snapshot) {
    return run(
        {"pressure", "--contacts", contacts, "--snapshot", snapshot, "--output", in_scratch("bounds-never")});
  };
  // A line of 2 MiB without a break (a binary file, say): refused at the reader's 1 MiB.
  const std::string huge = in_scratch("bounds-huge.csv");
  std::ofstream(huge) << "id,x,y,z,radius,species\n" << std::string(2 << 20, 'a') << "\n";
  const result a = pressure_on(huge);
  REQUIRE_STATUS(a, 1);
  CHECK(a.err.find("bounds-huge.csv:2: the line is longer than 1048576 bytes") != std::string::npos);
  CHECK(a.err.size() < 1000);
  // A field of 500 kB, and one of control bytes: quoted in at most about 80 characters, escaped.
  const std::string long_field = in_scratch("bounds-field.csv");
  std::ofstream(long_field) << "id,x,y,z,radius,species\n1," << std::string(500000, '7') << "x,0,0,0.001,0\n";
  const result b = pressure_on(long_field);
  REQUIRE_STATUS(b, 1);
  CHECK(b.err.find("bounds-field.csv:2: column 'x': '7777") != std::string::npos);
  CHECK(b.err.find("... (500001 bytes)") != std::string::npos);
  CHECK(b.err.size() < 1000);
  const std::string binary = in_scratch("bounds-binary.csv");
  std::ofstream(binary, std::ios::binary) << "id,x,y,z,radius,species\n1,\x01\x1b[2J,0,0,0.001,0\n";
  const result c = pressure_on(binary);
  REQUIRE_STATUS(c, 1);
  CHECK(c.err.find("'\\x01\\x1b[2J' is not a finite number") != std::string::npos);
  CHECK(printable(c.err));
}

#if GRANULARTRIAX_TOOL_HAS_STRAIN
TEST_CASE("strain: a slice grid beyond its bound is a usage error, before anything is read") {
  const std::string t = std::string(GRANULARTRIAX_TOOL_DATA) + "/tetrahedron.csv";
  for (const char* grid : {"100000x100000", "10000x10000", "1x5"}) {
    INFO(grid);
    const result r =
        run({"strain", "--reference", t, "--current", t, "--output", in_scratch("grid-never.csv"), "--slice",
             in_scratch("grid-slice.csv"), "--slice-grid", grid});
    REQUIRE_STATUS(r, 2);
    CHECK(r.err.find("at most 4000000 points") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(in_scratch("grid-never.csv")));
  }
}
#endif
