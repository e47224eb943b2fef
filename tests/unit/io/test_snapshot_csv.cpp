// SPDX-License-Identifier: MIT
// Tests of io/snapshot_csv.hpp: round trips, column mapping, and every malformed input.
#include <granulartriax/io/snapshot_csv.hpp>

#include "io_test_support.hpp"

#include <catch2/catch.hpp>

#include <bit>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

using namespace granulartriax;
using granulartriax::test::read_text;
using granulartriax::test::require_io_error;
using granulartriax::test::temp_file;
using granulartriax::test::write_text;

namespace {

bool same_bits(real a, real b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

io::snapshot awkward_snapshot() {
  io::snapshot s;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<real> u(-1, 1);
  const real specials[] = {0.1,
                           -0.0,
                           1.0 / 3.0,
                           5e-324,
                           2.2250738585072014e-308,
                           std::numeric_limits<real>::max(),
                           -1e-300,
                           123456789.123456789};
  s.extra_names = {"vx", "strain_zx", "w"};
  s.extra.resize(3);
  for (int i = 0; i < 200; ++i) {
    s.id.push_back(i % 2 == 0 ? 1000 - i : std::numeric_limits<particle_id>::max() - i);
    const real a = i < 8 ? specials[i] : u(rng) * std::pow(10.0, static_cast<real>(i % 40 - 20));
    s.position.push_back(vec3{a, u(rng), u(rng) * 1e-3});
    s.radius.push_back(i < 8 ? 1.5e-3 : 1e-3 + 1e-3 * std::abs(u(rng)));
    s.species.push_back(i % 3 - 1);
    s.extra[0].push_back(u(rng));
    s.extra[1].push_back(a);
    s.extra[2].push_back(std::nextafter(1.0, 2.0) * u(rng));
  }
  return s;
}

void require_bitwise_equal(const io::snapshot& a, const io::snapshot& b) {
  REQUIRE(a.size() == b.size());
  REQUIRE(a.extra_names == b.extra_names);
  REQUIRE(a.extra.size() == b.extra.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    INFO("row " << i);
    REQUIRE(a.id[i] == b.id[i]);
    for (int k = 0; k < 3; ++k) REQUIRE(same_bits(a.position[i][k], b.position[i][k]));
    REQUIRE(same_bits(a.radius[i], b.radius[i]));
    REQUIRE(a.species[i] == b.species[i]);
    for (std::size_t c = 0; c < a.extra.size(); ++c) REQUIRE(same_bits(a.extra[c][i], b.extra[c][i]));
  }
}

/// Writes `text` to a file, reads it, requires an io_error whose message names the file, the
/// line (as ":<line>") and, when given, the column; returns the message.
std::string malformed(const std::string& text, std::size_t line, const std::string& column,
                      const io::column_mapping& mapping = {}) {
  temp_file f("malformed.csv");
  write_text(f.path(), text);
  const io_error e = require_io_error([&] { (void)io::read_snapshot_csv(f.path(), mapping); });
  const std::string what = e.what();
  INFO(what);
  CHECK(e.file() == f.path());
  CHECK(what.find(f.path()) != std::string::npos);
  CHECK(e.line() == line);
  if (line > 0) CHECK(what.find(":" + std::to_string(line) + ":") != std::string::npos);
  CHECK(e.column() == column);
  if (!column.empty()) CHECK(what.find("'" + column + "'") != std::string::npos);
  return what;
}

}  // namespace

TEST_CASE("snapshot CSV round trip is bitwise", "[io][snapshot_csv]") {
  const io::snapshot s = awkward_snapshot();
  temp_file f("round_trip.csv");
  io::write_snapshot_csv(f.path(), s, "written by the round-trip test\nsecond line");
  const std::string text = read_text(f.path());
  CHECK(text.starts_with(
      "# written by the round-trip test\n# second line\nid,x,y,z,radius,species,vx,strain_zx,w\n"));
  const io::snapshot back = io::read_snapshot_csv(f.path());
  require_bitwise_equal(s, back);
  CHECK(std::signbit(back.position[1].x()));  // -0 survives

  // Writing what was read gives the same bytes.
  temp_file g("round_trip_again.csv");
  io::write_snapshot_csv(g.path(), back, "written by the round-trip test\nsecond line");
  CHECK(read_text(g.path()) == text);
}

TEST_CASE("snapshot CSV with no particles round-trips", "[io][snapshot_csv]") {
  io::snapshot s;
  temp_file f("empty_snapshot.csv");
  io::write_snapshot_csv(f.path(), s);
  CHECK(read_text(f.path()) == "id,x,y,z,radius,species\n");
  CHECK(io::read_snapshot_csv(f.path()).size() == 0);
}

TEST_CASE("snapshot CSV reader: comments, blank lines, blanks, CRLF, BOM, optional species",
          "[io][snapshot_csv]") {
  temp_file f("lenient.csv");
  write_text(f.path(), "\xEF\xBB\xBF# exported by another code\r\n\r\n  # indented comment\n"
                       " x , id ,y,z, radius,  temperature \r\n"
                       "1.5, 7, 2, 3, 0.5e-3, 300\r\n"
                       "\n"
                       "# a comment between rows\n"
                       "+2, -3, 1e-3, -0, 1E-3, 301.5\n");
  const io::snapshot s = io::read_snapshot_csv(f.path());
  REQUIRE(s.size() == 2);
  CHECK(s.id == std::vector<particle_id>{7, -3});
  CHECK(s.position[0] == vec3{1.5, 2, 3});
  CHECK(s.position[1] == vec3{2, 1e-3, 0});
  CHECK(s.radius == std::vector<real>{0.5e-3, 1e-3});
  CHECK(s.species == std::vector<std::int32_t>{0, 0});  // no species column
  REQUIRE(s.extra_names == std::vector<std::string>{"temperature"});
  CHECK(s.extra[0] == std::vector<real>{300, 301.5});
  CHECK(s.find_extra("temperature") == 0);
  CHECK(s.find_extra("nope") == 1);
}

TEST_CASE("snapshot CSV reader: a column mapping reads other codes' names", "[io][snapshot_csv]") {
  temp_file f("mapped.csv");
  write_text(f.path(), "ID,pos_x,pos_y,pos_z,rad,type,vx,species\n"
                       "1,0.1,0.2,0.3,0.001,4,9.5,77\n");
  io::column_mapping m;
  m.id = "ID";
  m.x = "pos_x";
  m.y = "pos_y";
  m.z = "pos_z";
  m.radius = "rad";
  m.species = "type";
  const io::snapshot s = io::read_snapshot_csv(f.path(), m);
  REQUIRE(s.size() == 1);
  CHECK(s.id[0] == 1);
  CHECK(s.position[0] == vec3{0.1, 0.2, 0.3});
  CHECK(s.radius[0] == 0.001);
  CHECK(s.species[0] == 4);
  // A column called "species" is not the species under this mapping: it is passed through.
  CHECK(s.extra_names == std::vector<std::string>{"vx", "species"});
  CHECK(s.extra[1][0] == 77);

  // Without the mapping the default names are missing.
  malformed("ID,pos_x,pos_y,pos_z,rad\n1,0,0,0,1\n", 1, "id");
  // An empty species name means: no species column, "type" is an extra column.
  m.species = "";
  const io::snapshot t = io::read_snapshot_csv(f.path(), m);
  CHECK(t.species[0] == 0);
  CHECK(t.extra_names == std::vector<std::string>{"type", "vx", "species"});

  io::column_mapping twice;
  twice.y = "x";
  CHECK_THROWS_AS(io::read_snapshot_csv(f.path(), twice), config_error);
  io::column_mapping none;
  none.radius = "";
  CHECK_THROWS_AS(io::read_snapshot_csv(f.path(), none), config_error);
}

TEST_CASE("snapshot CSV reader: every malformed input names file, line and column", "[io][snapshot_csv]") {
  const std::string header = "# comment\nid,x,y,z,radius,species,vx\n";
  SECTION("missing required column") {
    const auto what = malformed("# c\n\nid,x,y,radius\n1,0,0,1\n", 3, "z");
    CHECK(what.find("required column missing") != std::string::npos);
  }
  SECTION("non-numeric value") {
    const auto what = malformed(header + "1,0,0,0,1,0,0\n2,abc,0,0,1,0,0\n", 4, "x");
    CHECK(what.find("'abc' is not a finite number") != std::string::npos);
  }
  SECTION("trailing garbage after a number") { malformed(header + "1,0,0,0.5m,1,0,0\n", 3, "z"); }
  SECTION("empty field") { malformed(header + "1,0,,0,1,0,0\n", 3, "y"); }
  SECTION("double sign") {
    malformed(header + "1,+-1,0,0,1,0,0\n", 3, "x");
    malformed(header + "1,++1,0,0,1,0,0\n", 3, "x");
  }
  SECTION("non-finite values") {
    malformed(header + "1,0,0,0,nan,0,0\n", 3, "radius");
    malformed(header + "1,0,inf,0,1,0,0\n", 3, "y");
    malformed(header + "1,0,0,0,1,0,-inf\n", 3, "vx");
    malformed(header + "1,0,0,0,1,0,1e999\n", 3, "vx");  // overflows a double
  }
  SECTION("too few fields names the first missing column") {
    const auto what = malformed(header + "1,0,0,0,1,0,0\n2,0,0,0,1\n", 4, "species");
    CHECK(what.find("5 fields but the header has 7 columns") != std::string::npos);
  }
  SECTION("too many fields") {
    const auto what = malformed(header + "1,0,0,0,1,0,0,9\n", 3, "");
    CHECK(what.find("8 fields but the header has 7 columns") != std::string::npos);
  }
  SECTION("duplicate id") {
    const auto what = malformed(header + "5,0,0,0,1,0,0\n6,0,0,0,1,0,0\n5,1,1,1,1,0,0\n", 5, "id");
    CHECK(what.find("duplicate id 5 (first on line 3)") != std::string::npos);
  }
  SECTION("the first error in file order wins: a duplicate id before a bad field") {
    const auto what = malformed(header + "5,0,0,0,1,0,0\n5,1,1,1,1,0,0\n7,abc,0,0,1,0,0\n", 4, "id");
    CHECK(what.find("duplicate id 5 (first on line 3)") != std::string::npos);
    // a duplicate id and a bad field in the same row: the id is read first
    malformed(header + "5,0,0,0,1,0,0\n5,abc,0,0,1,0,0\n", 4, "id");
    // ... but a row with too few fields fails before its id is read
    malformed(header + "5,0,0,0,1,0,0\n5,0,0\n", 4, "z");
  }
  SECTION("the first error in file order wins: a bad field before a duplicate id") {
    malformed(header + "5,0,0,0,1,0,0\n6,abc,0,0,1,0,0\n5,1,1,1,1,0,0\n", 4, "x");
  }
  SECTION("duplicate ids far apart (sparse ids), the earliest repetition named") {
    const auto what = malformed(header + "-9000000000,0,0,0,1,0,0\n8000000000,0,0,0,1,0,0\n3,0,0,0,1,0,0\n" +
                                    "8000000000,1,1,1,1,0,0\n-9000000000,1,1,1,1,0,0\n",
                                6, "id");
    CHECK(what.find("duplicate id 8000000000 (first on line 4)") != std::string::npos);
  }
  SECTION("id not an integer") {
    malformed(header + "1.5,0,0,0,1,0,0\n", 3, "id");
    malformed(header + "99999999999999999999,0,0,0,1,0,0\n", 3, "id");
  }
  SECTION("species not an integer") {
    malformed(header + "1,0,0,0,1,2.5,0\n", 3, "species");
    malformed(header + "1,0,0,0,1,3000000000,0\n", 3, "species");  // beyond int32
  }
  SECTION("radius not positive") {
    const auto what = malformed(header + "1,0,0,0,0,0,0\n", 3, "radius");
    CHECK(what.find("radius must be positive") != std::string::npos);
    malformed(header + "1,0,0,0,-1e-3,0,0\n", 3, "radius");
    malformed(header + "1,0,0,0,-0,0,0\n", 3, "radius");
  }
  SECTION("empty file") {
    malformed("", 0, "");
    const auto what = malformed("# only a comment\n\n   \n", 0, "");
    CHECK(what.find("empty file") != std::string::npos);
  }
  SECTION("repeated or empty header names") {
    malformed("id,x,y,z,radius,x\n", 1, "x");
    malformed("\nid,x,,y,z,radius\n", 2, "");
  }
  SECTION("mapped column names appear in the message") {
    io::column_mapping m;
    m.radius = "rad";
    malformed("id,x,y,z,rad\n1,0,0,0,zero\n", 2, "rad", m);
  }
}

TEST_CASE("snapshot CSV reader: unreadable files", "[io][snapshot_csv]") {
  const std::string missing = "/nonexistent-granulartriax-dir/none.csv";
  const io_error e = require_io_error([&] { (void)io::read_snapshot_csv(missing); });
  CHECK(std::string(e.what()).find(missing) != std::string::npos);
  CHECK(std::string(e.what()).find("cannot open for reading") != std::string::npos);
  const std::string dir = std::filesystem::temp_directory_path().string();
  const io_error d = require_io_error([&] { (void)io::read_snapshot_csv(dir); });
  CHECK(std::string(d.what()).find("directory") != std::string::npos);
}

TEST_CASE("snapshot CSV writer: unwritable paths and inconsistent snapshots", "[io][snapshot_csv]") {
  io::snapshot s;
  s.id = {1};
  s.position = {vec3{0, 0, 0}};
  s.radius = {1e-3};
  s.species = {0};
  const std::string bad = "/nonexistent-granulartriax-dir/out.csv";
  const io_error e = require_io_error([&] { io::write_snapshot_csv(bad, s); });
  CHECK(std::string(e.what()).find(bad) != std::string::npos);
  require_io_error([&] { io::write_snapshot_csv(std::filesystem::temp_directory_path().string(), s); });

  temp_file f("never_written.csv");
  auto rejected = [&](io::snapshot t, const std::string& needle) {
    try {
      io::write_snapshot_csv(f.path(), t);
      FAIL("expected config_error mentioning " << needle);
    } catch (const config_error& err) {
      INFO(err.what());
      CHECK(std::string(err.what()).find(needle) != std::string::npos);
      CHECK(std::string(err.what()).find(f.path()) != std::string::npos);
    }
    CHECK_FALSE(std::filesystem::exists(f.path()));  // nothing half-written
  };
  {
    auto t = s;
    t.radius.clear();
    rejected(t, "inconsistent snapshot");
  }
  {
    auto t = s;
    t.extra_names = {"a"};
    rejected(t, "1 extra names but 0 extra columns");
  }
  {
    auto t = s;
    t.extra_names = {"a,b"};
    t.extra = {{1.0}};
    rejected(t, "'a,b'");
  }
  {
    auto t = s;
    t.extra_names = {"radius"};
    t.extra = {{1.0}};
    rejected(t, "repeats another column");
  }
  {
    auto t = s;
    t.extra_names = {"a"};
    t.extra = {{1.0, 2.0}};
    rejected(t, "has 2 values for 1 particles");
  }
  {
    auto t = s;
    t.id.push_back(1);
    t.position.push_back(vec3::Zero());
    t.radius.push_back(1);
    t.species.push_back(0);
    rejected(t, "duplicate id");
  }
  {
    auto t = s;
    t.radius[0] = 0;
    rejected(t, "radius must be positive");
  }
  {
    auto t = s;
    t.position[0].y() = std::numeric_limits<real>::quiet_NaN();
    rejected(t, "non-finite position");
  }
  {
    auto t = s;
    t.extra_names = {"e"};
    t.extra = {{std::numeric_limits<real>::infinity()}};
    rejected(t, "column 'e': row 0 (id 1): non-finite value");
  }
}

TEST_CASE("snapshot_of copies a particle store", "[io][snapshot_csv]") {
  material::material_table materials;
  materials.add({"glass", 70e9, 0.22, 2500});
  storage::particle_store store;
  storage::particle_init p;
  p.id = 42;
  p.position = vec3{1, 2, 3};
  p.radius = 1.5e-3;
  p.species = 3;
  p.velocity = vec3{0.1, -0.2, 0.3};
  store.add(p, materials);
  p.id = 7;
  p.position = vec3{-1, 0, 0.5};
  p.radius = 2.5e-3;
  p.species = 5;
  p.velocity = vec3{0, 0, -9};
  store.add(p, materials);

  const io::snapshot s = io::snapshot_of(store);
  REQUIRE(s.size() == 2);
  CHECK(s.id == std::vector<particle_id>{42, 7});
  CHECK(s.position[1] == vec3{-1, 0, 0.5});
  CHECK(s.radius == std::vector<real>{1.5e-3, 2.5e-3});
  CHECK(s.species == std::vector<std::int32_t>{3, 5});
  REQUIRE(s.extra_names == std::vector<std::string>{"vx", "vy", "vz"});
  CHECK(s.extra[0] == std::vector<real>{0.1, 0});
  CHECK(s.extra[1] == std::vector<real>{-0.2, 0});
  CHECK(s.extra[2] == std::vector<real>{0.3, -9});

  temp_file f("store.csv");
  io::write_snapshot_csv(f.path(), s);
  require_bitwise_equal(s, io::read_snapshot_csv(f.path()));
}
