// SPDX-License-Identifier: MIT
// Tests of io/contact_csv.hpp: round trip and every malformed input.
#include <granulartriax/io/contact_csv.hpp>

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

std::string malformed(const std::string& text, std::size_t line, const std::string& column) {
  temp_file f("malformed_contacts.csv");
  write_text(f.path(), text);
  const io_error e = require_io_error([&] { (void)io::read_contact_csv(f.path()); });
  const std::string what = e.what();
  INFO(what);
  CHECK(what.find(f.path()) != std::string::npos);
  CHECK(e.line() == line);
  if (line > 0) CHECK(what.find(":" + std::to_string(line) + ":") != std::string::npos);
  CHECK(e.column() == column);
  if (!column.empty()) CHECK(what.find("'" + column + "'") != std::string::npos);
  return what;
}

}  // namespace

TEST_CASE("contact CSV round trip is bitwise", "[io][contact_csv]") {
  io::contact_dump d;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<real> u(-1, 1);
  for (int k = 0; k < 300; ++k) {
    d.id_i.push_back(k);
    d.id_j.push_back(k % 7 == 0 ? -1 - k % 3 : k + 1 + k % 5);  // negative ids: walls
    d.point.push_back(vec3{u(rng), u(rng), 1e-3 * u(rng)});
    d.force.push_back(vec3{u(rng) * 1e-9, -0.0, std::nextafter(1.0, 0.0) * u(rng)});
  }
  d.extra_names = {"overlap", "tangential_slip"};
  d.extra = {std::vector<real>(300, 1e-7), std::vector<real>(300, 5e-324)};
  temp_file f("contacts.csv");
  io::write_contact_csv(f.path(), d, "contacts at t = 1.5 s");
  CHECK(read_text(f.path()).starts_with(
      "# contacts at t = 1.5 s\nid_i,id_j,cx,cy,cz,fx,fy,fz,overlap,tangential_slip\n"));
  const io::contact_dump back = io::read_contact_csv(f.path());
  REQUIRE(back.size() == d.size());
  REQUIRE(back.extra_names == d.extra_names);
  for (std::size_t k = 0; k < d.size(); ++k) {
    REQUIRE(back.id_i[k] == d.id_i[k]);
    REQUIRE(back.id_j[k] == d.id_j[k]);
    for (int a = 0; a < 3; ++a) {
      REQUIRE(same_bits(back.point[k][a], d.point[k][a]));
      REQUIRE(same_bits(back.force[k][a], d.force[k][a]));
    }
    for (std::size_t c = 0; c < 2; ++c) REQUIRE(same_bits(back.extra[c][k], d.extra[c][k]));
  }
}

TEST_CASE("contact CSV reader accepts any column order and comments", "[io][contact_csv]") {
  temp_file f("reordered.csv");
  write_text(f.path(), "# from another code\nfx,fy,fz,cx,cy,cz,id_j,id_i,kn\n\n1,2,3,0.1,0.2,0.3,8,9,1e5\n");
  const auto d = io::read_contact_csv(f.path());
  REQUIRE(d.size() == 1);
  CHECK(d.id_i[0] == 9);
  CHECK(d.id_j[0] == 8);
  CHECK(d.point[0] == vec3{0.1, 0.2, 0.3});
  CHECK(d.force[0] == vec3{1, 2, 3});
  CHECK(d.extra_names == std::vector<std::string>{"kn"});
  CHECK(d.extra[0][0] == 1e5);
}

TEST_CASE("contact CSV reader: malformed input names file, line and column", "[io][contact_csv]") {
  const std::string h = "id_i,id_j,cx,cy,cz,fx,fy,fz\n";
  malformed("id_i,id_j,cx,cy,cz,fx,fy\n", 1, "fz");
  malformed(h + "1,2,0,0,0,0,0,x\n", 2, "fz");
  malformed(h + "1,2,0,0,nan,0,0,0\n", 2, "cz");
  malformed(h + "1.0,2,0,0,0,0,0,0\n", 2, "id_i");
  malformed(h + "1,2,0,0,0,0,0\n", 2, "fz");
  malformed(h + "1,2,0,0,0,0,0,0,0\n", 2, "");
  CHECK(malformed(h + "3,3,0,0,0,0,0,0\n", 2, "id_j").find("itself") != std::string::npos);
  CHECK(malformed(h + "1,2,0,0,0,0,0,0\n\n# c\n2,1,0,0,0,0,0,0\n", 5, "id_j").find("first on line 2") !=
        std::string::npos);
  malformed("", 0, "");
  malformed("id_i,id_j,cx,cy,cz,fx,fy,fz,cx\n", 1, "cx");
  require_io_error([] { (void)io::read_contact_csv("/nonexistent-granulartriax-dir/c.csv"); });
}

TEST_CASE("contact CSV writer rejects what the reader would", "[io][contact_csv]") {
  io::contact_dump d;
  d.id_i = {1};
  d.id_j = {2};
  d.point = {vec3::Zero()};
  d.force = {vec3::Zero()};
  temp_file f("bad_contacts.csv");
  auto t = d;
  t.id_j = {1};
  CHECK_THROWS_AS(io::write_contact_csv(f.path(), t), config_error);
  t = d;
  t.id_i.push_back(2);
  t.id_j.push_back(1);
  t.point.push_back(vec3::Zero());
  t.force.push_back(vec3::Zero());
  CHECK_THROWS_WITH(io::write_contact_csv(f.path(), t), Catch::Contains("the pair appears twice"));
  t = d;
  t.force[0].x() = std::numeric_limits<real>::infinity();
  CHECK_THROWS_WITH(io::write_contact_csv(f.path(), t), Catch::Contains("non-finite force"));
  t = d;
  t.point.clear();
  CHECK_THROWS_WITH(io::write_contact_csv(f.path(), t), Catch::Contains("inconsistent"));
  t = d;
  t.extra_names = {"fx"};
  t.extra = {{1.0}};
  CHECK_THROWS_WITH(io::write_contact_csv(f.path(), t), Catch::Contains("repeats another column"));
  CHECK_FALSE(std::filesystem::exists(f.path()));
  require_io_error([&] { io::write_contact_csv("/nonexistent-granulartriax-dir/c.csv", d); });
}
