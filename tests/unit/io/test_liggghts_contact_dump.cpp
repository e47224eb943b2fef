// SPDX-License-Identifier: MIT
// Tests of io/liggghts_contact_dump.hpp on dumps written by LIGGGHTS 3.8 (Debian's `liggghts`) and
// on malformed ones.
#include <granulartriax/io/liggghts_contact_dump.hpp>

#include "io_test_support.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace granulartriax;
using granulartriax::test::require_io_error;
using granulartriax::test::temp_file;
using granulartriax::test::write_text;

namespace {

// Six glass and membrane spheres (types 1 and 2) pressed together, LIGGGHTS 3.8, timestep 0 of
//   pair_style gran model hertz tangential history rolling_friction cdt
//   compute cpgl all pair/gran/local pos id force contactPoint
//   dump dc all local 50 contacts.dump c_cpgl[1] ... c_cpgl[15]
const std::string pos_id_force_point = R"(ITEM: TIMESTEP
0
ITEM: NUMBER OF ENTRIES
5
ITEM: BOX BOUNDS ff ff ff
-0.02 0.02
-0.02 0.02
0 0.04
ITEM: ENTRIES c_cpgl[1] c_cpgl[2] c_cpgl[3] c_cpgl[4] c_cpgl[5] c_cpgl[6] c_cpgl[7] c_cpgl[8] c_cpgl[9] c_cpgl[10] c_cpgl[11] c_cpgl[12] c_cpgl[13] c_cpgl[14] c_cpgl[15] 
0 0 0.0015 0.0029 0 0.0015 1 2 0 -1343.02 0 0 0.00145 0 0.0015 
0 0 0.0015 0.00145 0.0025 0.0015 1 3 0 -776.644 -1339.04 0 0.000725 0.00125 0.0015 
0.0029 0 0.0015 0.00145 0.0025 0.0015 2 3 0 776.644 -1339.04 0 0.002175 0.00125 0.0015 
0.00145 0.0025 0.0015 0.00145 0.0009 0.004 3 5 0 0 130.042 -203.191 0.00145 0.0017 0.00275 
0 0 0.00395 0.00145 0.0009 0.004 4 5 0 -29.171 -18.1062 -1.0059 0.0003625 0.000225 0.0039625 
ITEM: TIMESTEP
50
ITEM: NUMBER OF ENTRIES
0
ITEM: BOX BOUNDS ff ff ff
-0.02 0.02
-0.02 0.02
0 0.04
ITEM: ENTRIES c_cpgl[1] c_cpgl[2] c_cpgl[3] c_cpgl[4] c_cpgl[5] c_cpgl[6] c_cpgl[7] c_cpgl[8] c_cpgl[9] c_cpgl[10] c_cpgl[11] c_cpgl[12] c_cpgl[13] c_cpgl[14] c_cpgl[15] 
)";

// The same contacts with the keywords given out of order,
//   compute cpgl all pair/gran/local contactPoint torque delta force_tangential force id vel contactArea
//   force_normal pos
// which LIGGGHTS writes in its own fixed order (pos vel id force force_normal force_tangential
// torque contactArea delta contactPoint: 32 values); first two rows.
const std::string all_keywords = R"(ITEM: TIMESTEP
0
ITEM: NUMBER OF ENTRIES
2
ITEM: BOX BOUNDS ff ff ff
-0.02 0.02
-0.02 0.02
0 0.04
ITEM: ENTRIES c_cpgl[1] c_cpgl[2] c_cpgl[3] c_cpgl[4] c_cpgl[5] c_cpgl[6] c_cpgl[7] c_cpgl[8] c_cpgl[9] c_cpgl[10] c_cpgl[11] c_cpgl[12] c_cpgl[13] c_cpgl[14] c_cpgl[15] c_cpgl[16] c_cpgl[17] c_cpgl[18] c_cpgl[19] c_cpgl[20] c_cpgl[21] c_cpgl[22] c_cpgl[23] c_cpgl[24] c_cpgl[25] c_cpgl[26] c_cpgl[27] c_cpgl[28] c_cpgl[29] c_cpgl[30] c_cpgl[31] c_cpgl[32] 
0 0 0.0015 0.0029 0 0.0015 0 0 0 0 0 0 1 2 0 -1343.02 0 0 -1343.02 -0 -0 0 0 0 0 0 0 4.63385e-07 0.0001 0.00145 0 0.0015 
0 0 0.0015 0.00145 0.0025 0.0015 0 0 0 0 0 0 1 3 0 -776.644 -1339.04 0 -776.644 -1339.04 -0 0 0 0 0 0 0 5.08545e-07 0.000109931 0.000725 0.00125 0.0015 
)";

/// Requires `f` to throw io_error at `file`:`line`, column `column`, with `what` in its message.
template <class F>
void require_error_at(F&& f, const std::string& file, std::size_t line, const std::string& column,
                      const std::string& what) {
  const io_error e = require_io_error(f);
  const std::string message = e.what();
  INFO(message);
  CHECK(e.file() == file);
  CHECK(e.line() == line);
  CHECK(e.column() == column);
  CHECK(message.find(what) != std::string::npos);
}

io::contact_columns default_columns() {
  return io::pair_gran_local_columns("cpgl", {"pos", "id", "force", "contactPoint"});
}

}  // namespace

TEST_CASE("pair_gran_local_columns follows LIGGGHTS' fixed order, whatever the keyword order", "[io]") {
  const auto c = default_columns();
  CHECK(c.id_i == "c_cpgl[7]");
  CHECK(c.id_j == "c_cpgl[8]");
  CHECK(c.force[0] == "c_cpgl[10]");
  CHECK(c.point[2] == "c_cpgl[15]");
  const auto all =
      io::pair_gran_local_columns("cpgl", {"contactPoint", "torque", "delta", "force_tangential", "force",
                                           "id", "vel", "contactArea", "force_normal", "pos"});
  CHECK(all.id_i == "c_cpgl[13]");
  CHECK(all.force[0] == "c_cpgl[16]");
  CHECK(all.point[0] == "c_cpgl[30]");
  CHECK(io::pair_gran_local_width({"pos", "vel", "id", "force", "force_normal", "force_tangential", "torque",
                                   "contactArea", "delta", "contactPoint"}) == 32);
  CHECK_THROWS_WITH(io::pair_gran_local_columns("c", {"id", "force"}),
                    Catch::Contains("'contactPoint' is needed"));
  CHECK_THROWS_WITH(io::pair_gran_local_columns("c", {"id", "force", "contactPoint", "history"}),
                    Catch::Contains("depends on the pair style"));
  CHECK_THROWS_WITH(io::pair_gran_local_columns("c", {"id", "id", "force", "contactPoint"}),
                    Catch::Contains("twice"));
}

TEST_CASE("read_liggghts_contact_dump reads LIGGGHTS 3.8's pair/gran/local dumps", "[io]") {
  temp_file f("contacts.dump");
  write_text(f.path(), pos_id_force_point);
  const auto local = io::first_local_compute(f.path());
  CHECK(local.id == "cpgl");
  CHECK(local.max_index == 15);
  CHECK(local.line == 9);
  const auto frames = io::read_liggghts_contact_dump(f.path(), default_columns());
  REQUIRE(frames.size() == 2);
  CHECK(frames[1].timestep == 50);
  CHECK(frames[1].contacts.size() == 0);
  const io::contact_dump& d = frames[0].contacts;
  REQUIRE(d.size() == 5);
  CHECK(d.id_i[4] == 4);
  CHECK(d.id_j[4] == 5);
  CHECK(d.force[0].x() == -1343.02);
  CHECK(d.point[3].z() == 0.00275);
  REQUIRE(d.extra_names.size() == 7);  // pos (6) and the periodic flag
  CHECK(d.extra_names[0] == "c_cpgl[1]");
  for (std::size_t k = 0; k < d.size(); ++k) {
    // LIGGGHTS' own conventions, which the pressure reconstruction relies on: the force acts on
    // the first body and pushes it away from the second; the contact point lies between the
    // centres (at r_i / (r_i + r_j) of the way).
    const vec3 xi{d.extra[0][k], d.extra[1][k], d.extra[2][k]},
        xj{d.extra[3][k], d.extra[4][k], d.extra[5][k]};
    CHECK((xi - xj).dot(d.force[k]) > 0);
    const real s = (d.point[k] - xi).dot(xj - xi) / (xj - xi).squaredNorm();
    CHECK(s > 0);
    CHECK(s < 1);
    CHECK(((d.point[k] - xi) - s * (xj - xi)).norm() < 1e-9);
  }

  temp_file g("all.dump");
  write_text(g.path(), all_keywords);
  const auto all = io::read_liggghts_contact_dump(
      g.path(),
      io::pair_gran_local_columns("cpgl", {"pos", "vel", "id", "force", "force_normal", "force_tangential",
                                           "torque", "contactArea", "delta", "contactPoint"}));
  REQUIRE(all.size() == 1);
  REQUIRE(all[0].contacts.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {  // the same contacts as in the first dump
    CHECK(all[0].contacts.id_j[k] == d.id_j[k]);
    CHECK(all[0].contacts.force[k] == d.force[k]);
    CHECK(all[0].contacts.point[k] == d.point[k]);
  }
  CHECK(io::first_local_compute(g.path()).max_index == 32);
}

TEST_CASE("read_liggghts_contact_dump on malformed dumps names the file, line and column", "[io]") {
  auto with = [](const std::string& from, const std::string& to) {
    std::string s = pos_id_force_point;
    const auto at = s.find(from);
    REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
  };
  auto check = [](const std::string& text, std::size_t line, const std::string& column,
                  const std::string& what) {
    temp_file f("bad.dump");
    write_text(f.path(), text);
    require_error_at([&] { (void)io::read_liggghts_contact_dump(f.path(), default_columns()); }, f.path(),
                     line, column, what);
  };
  check(with("c_cpgl[13] ", ""), 9, "c_cpgl[13]", "missing from ITEM: ENTRIES");
  check(with(" 1 2 0 -1343.02", " 1 x 0 -1343.02"), 10, "c_cpgl[8]", "an integer");
  check(with(" 1 2 0 -1343.02", " 1 2.5 0 -1343.02"), 10, "c_cpgl[8]", "not an integer");
  check(with(" 1 3 0 -776.644", " 2 1 0 -776.644"), 11, "c_cpgl[8]", "appears twice");
  check(with(" 1 3 0 -776.644", " 3 3 0 -776.644"), 11, "c_cpgl[8]", "with itself");
  check(with("-1343.02 0 0 0.00145", "-1343.02 0 0.00145"), 10, "c_cpgl[15]", "15 columns");
  check(with("-1343.02 0 0 0.00145", "-1343.02 nan 0 0.00145"), 10, "c_cpgl[11]", "finite");
  check(with("NUMBER OF ENTRIES\n5", "NUMBER OF ENTRIES\n6"), 15, "", "ITEM line after 5 of the 6 entries");
  check(with("NUMBER OF ENTRIES\n5", "NUMBER OF ENTRIES\n4"), 14, "",
        "more entries than NUMBER OF ENTRIES (4)");
  check(with("NUMBER OF ENTRIES", "NUMBER OF ATOMS"), 3, "", "a dump local");
  temp_file empty("empty.dump");
  write_text(empty.path(), "\n");
  require_error_at([&] { (void)io::read_liggghts_contact_dump(empty.path(), default_columns()); },
                   empty.path(), 0, "", "empty file");
  require_error_at([&] { (void)io::first_local_compute(empty.path()); }, empty.path(), 1, "ENTRIES",
                   "no 'ITEM: ENTRIES'");
}
