// SPDX-License-Identifier: MIT
// Tests of io/liggghts_dump.hpp: a hand-written LIGGGHTS dump, round trips, malformed input.
#include <granulartriax/io/liggghts_dump.hpp>

#include "io_test_support.hpp"

#include <catch2/catch.hpp>

#include <bit>
#include <cstdint>
#include <string>

using namespace granulartriax;
using granulartriax::test::require_io_error;
using granulartriax::test::temp_file;
using granulartriax::test::write_text;

namespace {

// What LIGGGHTS writes for "dump d all custom 1000 post/dump*.txt id type x y z vx vy vz radius"
// (two frames in one file, as with a single file name).
const std::string two_frames = R"(ITEM: TIMESTEP
1000
ITEM: NUMBER OF ATOMS
3
ITEM: BOX BOUNDS ff ff ff
-0.05 0.05
-0.05 0.05
0 0.2
ITEM: ATOMS id type x y z vx vy vz radius
1 1 0.001 0.002 0.003 0 0 -0.1 0.0015
3 2 -0.01 0.02 0.1 0.5 0 0 0.0025
2 1 0.004 0.005 0.006 0 0 0 0.0015
ITEM: TIMESTEP
2000
ITEM: NUMBER OF ATOMS
2
ITEM: BOX BOUNDS ff ff ff
-0.05 0.05
-0.05 0.05
0 0.2
ITEM: ATOMS id type x y z vx vy vz radius
2 1 0.004 0.005 0.0059 0 0 -0.01 0.0015
1 1 0.001 0.002 0.0029 0 0 -0.1 0.0015
)";

std::string malformed(const std::string& text, std::size_t line, const std::string& column) {
  temp_file f("malformed.dump");
  write_text(f.path(), text);
  const io_error e = require_io_error([&] { (void)io::read_liggghts_dump(f.path()); });
  const std::string what = e.what();
  INFO(what);
  CHECK(what.find(f.path()) != std::string::npos);
  CHECK(e.line() == line);
  if (line > 0) CHECK(what.find(":" + std::to_string(line) + ":") != std::string::npos);
  CHECK(e.column() == column);
  return what;
}

std::string replace_line(std::string text, std::size_t line, const std::string& with) {
  std::size_t start = 0;
  for (std::size_t l = 1; l < line; ++l) start = text.find('\n', start) + 1;
  const std::size_t end = text.find('\n', start);
  return text.replace(start, end - start, with);
}

}  // namespace

TEST_CASE("LIGGGHTS dump: two frames read into snapshots", "[io][liggghts_dump]") {
  temp_file f("two.dump");
  write_text(f.path(), two_frames);
  const auto frames = io::read_liggghts_dump(f.path());
  REQUIRE(frames.size() == 2);
  CHECK(frames[0].timestep == 1000);
  CHECK(frames[1].timestep == 2000);
  CHECK(frames[0].box.boundary == "ff ff ff");
  CHECK_FALSE(frames[0].box.triclinic);
  CHECK(frames[0].box.lo[2] == 0);
  CHECK(frames[0].box.hi[2] == 0.2);
  const io::snapshot& s = frames[0].particles;
  REQUIRE(s.size() == 3);
  CHECK(s.id == std::vector<particle_id>{1, 3, 2});
  CHECK(s.species == std::vector<std::int32_t>{1, 2, 1});
  CHECK(s.position[1] == vec3{-0.01, 0.02, 0.1});
  CHECK(s.radius[1] == 0.0025);
  CHECK(s.extra_names == std::vector<std::string>{"vx", "vy", "vz"});
  CHECK(s.extra[0][1] == 0.5);
  CHECK(frames[1].particles.size() == 2);
  CHECK(frames[1].particles.position[1].z() == 0.0029);
}

TEST_CASE("LIGGGHTS dump: LAMMPS variants (units, time, triclinic, scaled, diameter)",
          "[io][liggghts_dump]") {
  temp_file f("variants.dump");
  write_text(f.path(), "ITEM: UNITS\nsi\nITEM: TIME\n0.5\nITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n1\n"
                       "ITEM: BOX BOUNDS pp pp pp\n0 2\n0 4\n-1 1\n"
                       "ITEM: ATOMS id xs ys zs diameter c_ke f_force[1]\n"
                       "5 0.5 0.25 0.75 0.003 1e-9 -2\n"
                       "\n"
                       "ITEM: TIMESTEP\n8\nITEM: NUMBER OF ATOMS\n0\n"
                       "ITEM: BOX BOUNDS xy xz yz pp pp ff\n0 1 0.1\n0 1 0\n0 1 0\n"
                       "ITEM: ATOMS id type xu yu zu radius\n");
  const auto frames = io::read_liggghts_dump(f.path());
  REQUIRE(frames.size() == 2);
  const auto& s = frames[0].particles;
  REQUIRE(s.size() == 1);
  CHECK(s.position[0] == vec3{1.0, 1.0, 0.5});  // scaled by the box
  CHECK(s.radius[0] == 0.0015);                 // diameter / 2
  CHECK(s.species[0] == 0);                     // no type column
  CHECK(s.extra_names == std::vector<std::string>{"c_ke", "f_force[1]"});
  CHECK(frames[1].box.triclinic);
  CHECK(frames[1].box.tilt[0] == 0.1);
  CHECK(frames[1].box.boundary == "pp pp ff");
  CHECK(frames[1].particles.size() == 0);
}

TEST_CASE("LIGGGHTS dump: write then read is bitwise", "[io][liggghts_dump]") {
  io::dump_frame a;
  a.timestep = 123456789012;
  a.particles.id = {10, -4, 7};
  a.particles.position = {vec3{0.1, 1.0 / 3.0, -0.0}, vec3{5e-324, 1e300, -2.5}, vec3{3, 2, 1}};
  a.particles.radius = {1.5e-3, 2.5e-3, 0.1};
  a.particles.species = {1, 2, -3};
  a.particles.extra_names = {"vx", "omegaz"};
  a.particles.extra = {{0.1, 0.2, 0.3}, {-1, 0, 1}};
  a.box = io::bounding_box(a.particles);
  io::dump_frame b = a;
  b.timestep = 0;
  b.box.triclinic = true;
  b.box.tilt = {0.5, -0.25, 1.0 / 7.0};
  b.box.boundary = "pp pp pp";
  temp_file f("round.dump");
  io::write_liggghts_dump(f.path(), {a, b});
  const auto back = io::read_liggghts_dump(f.path());
  REQUIRE(back.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& want = k == 0 ? a : b;
    const auto& got = back[k];
    CHECK(got.timestep == want.timestep);
    CHECK(got.box.triclinic == want.box.triclinic);
    CHECK(got.box.boundary == want.box.boundary);
    CHECK(got.box.lo == want.box.lo);
    CHECK(got.box.hi == want.box.hi);
    CHECK(got.box.tilt == want.box.tilt);
    REQUIRE(got.particles.size() == 3);
    CHECK(got.particles.id == want.particles.id);
    CHECK(got.particles.species == want.particles.species);
    CHECK(got.particles.extra_names == want.particles.extra_names);
    for (std::size_t i = 0; i < 3; ++i) {
      for (int c = 0; c < 3; ++c)
        CHECK(std::bit_cast<std::uint64_t>(got.particles.position[i][c]) ==
              std::bit_cast<std::uint64_t>(want.particles.position[i][c]));
      CHECK(got.particles.radius[i] == want.particles.radius[i]);
      CHECK(got.particles.extra[1][i] == want.particles.extra[1][i]);
    }
  }
  CHECK(a.box.lo[1] == 1.0 / 3.0 - 1.5e-3);  // bounding box of the spheres
  CHECK(a.box.hi[1] == 1e300);
  CHECK(a.box.hi[0] == 3.1);
  auto bad = a;
  bad.particles.extra_names[0] = "v x";
  CHECK_THROWS_AS(io::write_liggghts_dump(f.path(), {bad}), config_error);
  require_io_error([&] { io::write_liggghts_dump("/nonexistent-granulartriax-dir/d.dump", {a}); });
}

TEST_CASE("LIGGGHTS dump: malformed input names file, line and item or column", "[io][liggghts_dump]") {
  // Line numbers of two_frames: 1 TIMESTEP item, 2 value, 3 NUMBER item, 4 value, 5 BOX item,
  // 6-8 bounds, 9 ATOMS header, 10-12 atoms, 13 next TIMESTEP ...
  malformed("", 0, "");
  malformed(replace_line(two_frames, 1, "ITEM: TIMESTEPS"), 1, "");
  malformed(replace_line(two_frames, 2, "10.5"), 2, "TIMESTEP");
  malformed(replace_line(two_frames, 4, "three"), 4, "NUMBER OF ATOMS");
  malformed(replace_line(two_frames, 4, "-1"), 4, "NUMBER OF ATOMS");
  malformed(replace_line(two_frames, 7, "-0.05"), 7, "BOX BOUNDS y");
  malformed(replace_line(two_frames, 8, "0 inf"), 8, "BOX BOUNDS z");
  malformed(replace_line(two_frames, 5, "ITEM: BOX"), 5, "");
  malformed(replace_line(two_frames, 9, "ITEM: ATOMS id type x y vx vy vz radius"), 9, "z");
  malformed(replace_line(two_frames, 9, "ITEM: ATOMS type x y z vx vy vz radius"), 9, "id");
  malformed(replace_line(two_frames, 9, "ITEM: ATOMS id type x y z vx vy vz"), 9, "radius");
  malformed(replace_line(two_frames, 9, "ITEM: ATOMS id type x y z vx vy vx radius"), 9, "vx");
  malformed(replace_line(two_frames, 11, "3 2 -0.01 0.02 0.1 0.5 0 0 abc"), 11, "radius");
  malformed(replace_line(two_frames, 11, "3 2 -0.01 0.02 0.1 0.5 0 0 0"), 11, "radius");
  malformed(replace_line(two_frames, 11, "3 2 -0.01 0.02 nan 0.5 0 0 1"), 11, "z");
  malformed(replace_line(two_frames, 11, "3 2.5 -0.01 0.02 0.1 0.5 0 0 1"), 11, "type");
  malformed(replace_line(two_frames, 11, "3 2 -0.01 0.02 0.1 0.5 0"), 11, "vz");
  malformed(replace_line(two_frames, 11, "3 2 -0.01 0.02 0.1 0.5 0 0 1 9"), 11, "");
  CHECK(malformed(replace_line(two_frames, 12, "1 1 0.004 0.005 0.006 0 0 0 0.0015"), 12, "id")
            .find("duplicate id 1 in timestep 1000 (first on line 10)") != std::string::npos);
  CHECK(malformed(replace_line(two_frames, 4, "4"), 13, "").find("ITEM line after 3 of the 4") !=
        std::string::npos);
  CHECK(malformed(replace_line(two_frames, 4, "2"), 12, "").find("more atom lines") != std::string::npos);
  CHECK(malformed(two_frames.substr(0, two_frames.find("1 1 0.001 0.002 0.0029")), 22, "")
            .find("file ends after 1 of the 2 atom lines") != std::string::npos);
  const std::string triclinic =
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS xy xz yz pp pp pp\n"
      "0 1 0.1\n0 1 0\n0 1 0\nITEM: ATOMS id xs ys zs radius\n1 0.5 0.5 0.5 0.1\n";
  malformed(triclinic, 9, "xs");
  malformed(replace_line(triclinic, 6, "0 1"), 6, "BOX BOUNDS x");  // triclinic bounds have 3 values
  require_io_error([] { (void)io::read_liggghts_dump("/nonexistent-granulartriax-dir/d.dump"); });
}

TEST_CASE("read_liggghts_dump: scaled coordinates that the box turns into a non-finite position", "[io]") {
  // Each value is finite, but 1e308 + 0.9 * (1e308 - -1e308) is not: an io_error, not an inf position.
  const std::string text = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n"
                           "-1e308 1e308\n0 1\n0 1\nITEM: ATOMS id xs ys zs radius\n1 0.9 0.5 0.5 0.1\n";
  const std::string what = malformed(text, 10, "xs");
  CHECK(what.find("not finite") != std::string::npos);
}

TEST_CASE("read_liggghts_dump: a huge NUMBER OF ATOMS with many columns reserves little memory", "[io]") {
  // 700 extra columns and 1e9 atoms announced in 3.5 kB: the reader used to reserve 2^20 rows of
  // every column (5.6 GB) before reading the first atom line; now 2^22 values in all.
  std::string columns = "id x y z radius";
  for (int k = 0; k < 700; ++k) columns += " c" + std::to_string(k);
  const std::string text = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1000000000\nITEM: BOX BOUNDS ff ff ff\n"
                           "0 1\n0 1\n0 1\nITEM: ATOMS " +
                           columns + "\n";
  const std::string what = malformed(text, 9, "");
  CHECK(what.find("file ends after 0 of the 1000000000 atom lines") != std::string::npos);
}
