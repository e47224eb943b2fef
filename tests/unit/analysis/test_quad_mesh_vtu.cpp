// SPDX-License-Identifier: MIT
// Tests of io/quad_mesh_vtu.hpp: counts, connectivity, cell data, and refusals before writing.
#include <granulartriax/io/quad_mesh_vtu.hpp>

#include "../io/io_test_support.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

using namespace granulartriax;
using granulartriax::test::read_text;
using granulartriax::test::temp_file;

namespace {

/// The text between `<DataArray ... Name="name" ...>` and `</DataArray>`, blanks collapsed.
std::string data_array(const std::string& xml, const std::string& name) {
  const auto tag = xml.find("Name=\"" + name + "\"");
  REQUIRE(tag != std::string::npos);
  const auto start = xml.find('>', tag) + 1, end = xml.find("</DataArray>", start);
  std::string out;
  for (std::size_t k = start; k < end; ++k) {
    const char c = xml[k];
    if (c == ' ' || c == '\n') {
      if (!out.empty() && out.back() != ' ') out += ' ';
    } else {
      out += c;
    }
  }
  if (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

}  // namespace

TEST_CASE("write_quad_mesh_vtu writes quads, cell and point data", "[io][quad_mesh_vtu]") {
  const std::vector<vec3> pts{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}, {2, 1, 0}};
  const std::vector<std::array<index_t, 4>> quads{{0, 1, 2, 3}, {1, 4, 5, 2}};
  const std::vector<io::vtu_array> cells{{"pressure", 1, {100e3, 0.5}}, {"force", 3, {1, 2, 3, 4, 5, 6}}};
  const std::vector<io::vtu_array> points{{"radius", 1, {1, 1, 1, 1, 2, 2}}};
  temp_file f("mesh.vtu");
  io::write_quad_mesh_vtu(f.path(), pts, quads, cells, points);
  const std::string xml = read_text(f.path());
  CHECK(xml.find("NumberOfPoints=\"6\" NumberOfCells=\"2\"") != std::string::npos);
  CHECK(xml.find("<CellData Scalars=\"pressure\">") != std::string::npos);
  CHECK(data_array(xml, "connectivity") == "0 1 2 3 1 4 5 2");
  CHECK(data_array(xml, "offsets") == "4 8");
  CHECK(data_array(xml, "types") == "9 9");
  CHECK(data_array(xml, "pressure") == "100000 0.5");
  CHECK(data_array(xml, "force") == "1 2 3 4 5 6");
  CHECK(xml.find("Name=\"force\" NumberOfComponents=\"3\"") != std::string::npos);
  CHECK(data_array(xml, "radius") == "1 1 1 1 2 2");
  CHECK(xml.rfind("</VTKFile>\n") == xml.size() - 11);
}

TEST_CASE("write_quad_mesh_vtu refuses bad meshes without touching the file", "[io][quad_mesh_vtu]") {
  const std::vector<vec3> pts{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<std::array<index_t, 4>> ok{{0, 1, 2, 3}}, bad{{0, 1, 2, 4}};
  temp_file f("refused.vtu");
  CHECK_THROWS_WITH(io::write_quad_mesh_vtu(f.path(), pts, bad), Catch::Contains("refers to point 4"));
  const std::vector<io::vtu_array> short_array{{"p", 1, {}}};
  CHECK_THROWS_WITH(io::write_quad_mesh_vtu(f.path(), pts, ok, short_array),
                    Catch::Contains("has 0 values for 1 cells"));
  const std::vector<io::vtu_array> twice{{"p", 1, {1}}, {"p", 1, {2}}};
  CHECK_THROWS_WITH(io::write_quad_mesh_vtu(f.path(), pts, ok, twice), Catch::Contains("appears twice"));
  const std::vector<io::vtu_array> nan_value{{"p", 1, {std::nan("")}}};
  CHECK_THROWS_WITH(io::write_quad_mesh_vtu(f.path(), pts, ok, nan_value), Catch::Contains("not finite"));
  CHECK_FALSE(std::filesystem::exists(f.path()));
  CHECK_THROWS_AS(io::write_quad_mesh_vtu(test::test_folder().string(), pts, ok), io_error);
}
