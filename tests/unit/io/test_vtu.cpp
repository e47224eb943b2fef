// SPDX-License-Identifier: MIT
// Tests of io/vtu.hpp: the particle VTU is well-formed XML with the right counts and arrays.
#include <granulartriax/io/vtu.hpp>

#include "io_test_support.hpp"

#include <catch2/catch.hpp>

#include <cctype>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace granulartriax;
using granulartriax::test::read_text;
using granulartriax::test::require_io_error;
using granulartriax::test::temp_file;

namespace {

/// A crude XML element: name, attributes, text directly inside, children.
struct element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;
  std::vector<element> children;

  [[nodiscard]] std::vector<const element*> all(const std::string& n) const {
    std::vector<const element*> out;
    for (const auto& c : children)
      if (c.name == n) out.push_back(&c);
    return out;
  }
  [[nodiscard]] const element& one(const std::string& n) const {
    const auto v = all(n);
    REQUIRE(v.size() == 1);
    return *v.front();
  }
};

/// Parses the subset of XML that the writer emits (declaration, elements, attributes in double
/// quotes, text); REQUIREs that tags nest and close properly and that nothing else appears.
class crude_xml {
public:
  explicit crude_xml(std::string s) : m_s(std::move(s)) {}

  element parse_document() {
    skip_blanks();
    REQUIRE(m_s.compare(m_p, 5, "<?xml") == 0);
    m_p = m_s.find("?>", m_p);
    REQUIRE(m_p != std::string::npos);
    m_p += 2;
    skip_blanks();
    element root = parse_element();
    skip_blanks();
    REQUIRE(m_p == m_s.size());  // one root element, nothing after it
    return root;
  }

private:
  void skip_blanks() {
    while (m_p < m_s.size() && std::isspace(static_cast<unsigned char>(m_s[m_p]))) ++m_p;
  }
  std::string name() {
    const std::size_t b = m_p;
    while (m_p < m_s.size() && (std::isalnum(static_cast<unsigned char>(m_s[m_p])) || m_s[m_p] == '_')) ++m_p;
    REQUIRE(m_p > b);
    return m_s.substr(b, m_p - b);
  }
  static std::string unescape(const std::string& v) {
    std::string out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] != '&') {
        REQUIRE(v[i] != '<');
        out += v[i];
        continue;
      }
      const std::size_t semi = v.find(';', i);
      REQUIRE(semi != std::string::npos);
      const std::string ent = v.substr(i + 1, semi - i - 1);
      const std::map<std::string, char> known{
          {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
      REQUIRE(known.count(ent) == 1);
      out += known.at(ent);
      i = semi;
    }
    return out;
  }
  element parse_element() {
    REQUIRE(m_s[m_p] == '<');
    ++m_p;
    element e;
    e.name = name();
    for (;;) {
      skip_blanks();
      if (m_s.compare(m_p, 2, "/>") == 0) {
        m_p += 2;
        return e;
      }
      if (m_s[m_p] == '>') {
        ++m_p;
        break;
      }
      const std::string key = name();
      REQUIRE(m_s[m_p] == '=');
      REQUIRE(m_s[m_p + 1] == '"');
      const std::size_t end = m_s.find('"', m_p + 2);
      REQUIRE(end != std::string::npos);
      REQUIRE(e.attributes.emplace(key, unescape(m_s.substr(m_p + 2, end - m_p - 2))).second);
      m_p = end + 1;
    }
    for (;;) {
      const std::size_t lt = m_s.find('<', m_p);
      REQUIRE(lt != std::string::npos);
      e.text += unescape(m_s.substr(m_p, lt - m_p));
      m_p = lt;
      if (m_s.compare(m_p, 2, "</") == 0) {
        m_p += 2;
        REQUIRE(name() == e.name);
        REQUIRE(m_s[m_p] == '>');
        ++m_p;
        return e;
      }
      e.children.push_back(parse_element());
    }
  }

  std::string m_s;
  std::size_t m_p = 0;
};

std::vector<double> numbers(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> v;
  double x = 0;
  while (in >> x) v.push_back(x);
  REQUIRE(in.eof());  // nothing but numbers
  return v;
}

io::snapshot sample(std::size_t n) {
  io::snapshot s;
  for (std::size_t i = 0; i < n; ++i) {
    s.id.push_back(static_cast<particle_id>(100 + 3 * i));
    s.position.push_back(vec3{0.001 * static_cast<real>(i), -0.5, 1.0 / 3.0});
    s.radius.push_back(1.5e-3 + 1e-6 * static_cast<real>(i));
    s.species.push_back(static_cast<std::int32_t>(i % 2));
  }
  s.extra_names = {"vx", "E<zx>&'q'"};
  s.extra = {std::vector<real>(n, 0.25), std::vector<real>(n, -1e-7)};
  return s;
}

}  // namespace

TEST_CASE("particle VTU is well-formed with one vertex per particle", "[io][vtu]") {
  const std::size_t n = GENERATE(std::size_t{0}, std::size_t{1}, std::size_t{37});
  const io::snapshot s = sample(n);
  temp_file f("particles.vtu");
  io::write_particles_vtu(f.path(), s);
  const element root = crude_xml(read_text(f.path())).parse_document();

  REQUIRE(root.name == "VTKFile");
  CHECK(root.attributes.at("type") == "UnstructuredGrid");
  const element& piece = root.one("UnstructuredGrid").one("Piece");
  CHECK(piece.attributes.at("NumberOfPoints") == std::to_string(n));
  CHECK(piece.attributes.at("NumberOfCells") == std::to_string(n));

  const auto points = numbers(piece.one("Points").one("DataArray").text);
  REQUIRE(points.size() == 3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    CHECK(points[3 * i] == s.position[i].x());
    CHECK(points[3 * i + 1] == s.position[i].y());
    CHECK(points[3 * i + 2] == s.position[i].z());  // 17 digits read back exactly
  }

  std::map<std::string, std::vector<double>> point_data;
  std::map<std::string, std::string> types;
  const element& pd = piece.one("PointData");
  CHECK(pd.attributes.at("Scalars") == "radius");
  for (const element* a : pd.all("DataArray")) {
    CHECK(a->attributes.at("format") == "ascii");
    point_data[a->attributes.at("Name")] = numbers(a->text);
    types[a->attributes.at("Name")] = a->attributes.at("type");
  }
  REQUIRE(point_data.size() == 5);
  CHECK(types.at("id") == "Int64");
  CHECK(types.at("species") == "Int32");
  CHECK(types.at("radius") == "Float64");
  CHECK(types.at("E<zx>&'q'") == "Float64");  // the name was escaped and unescapes back
  for (const auto& [name, values] : point_data) {
    INFO(name);
    REQUIRE(values.size() == n);
  }
  for (std::size_t i = 0; i < n; ++i) {
    CHECK(point_data.at("id")[i] == static_cast<double>(s.id[i]));
    CHECK(point_data.at("radius")[i] == s.radius[i]);
    CHECK(point_data.at("species")[i] == s.species[i]);
    CHECK(point_data.at("vx")[i] == 0.25);
  }

  std::map<std::string, std::vector<double>> cells;
  for (const element* a : piece.one("Cells").all("DataArray"))
    cells[a->attributes.at("Name")] = numbers(a->text);
  REQUIRE(cells.at("connectivity").size() == n);
  REQUIRE(cells.at("offsets").size() == n);
  REQUIRE(cells.at("types").size() == n);
  for (std::size_t i = 0; i < n; ++i) {
    CHECK(cells.at("connectivity")[i] == static_cast<double>(i));
    CHECK(cells.at("offsets")[i] == static_cast<double>(i + 1));
    CHECK(cells.at("types")[i] == 1);  // VTK_VERTEX
  }
}

TEST_CASE("particle VTU: bad input and unwritable path", "[io][vtu]") {
  io::snapshot s = sample(3);
  const std::string bad = "/nonexistent-granulartriax-dir/p.vtu";
  const io_error e = require_io_error([&] { io::write_particles_vtu(bad, s); });
  CHECK(std::string(e.what()).find(bad) != std::string::npos);
  s.radius.pop_back();
  temp_file f("bad.vtu");
  CHECK_THROWS_AS(io::write_particles_vtu(f.path(), s), config_error);
}

TEST_CASE("particle VTU: vector and tensor point data, each particle's components in order", "[io][vtu]") {
  const std::size_t n = 4;
  const io::snapshot s = sample(n);
  io::vtu_point_field u{"displacement", 3, {}}, e{"green_strain", 9, {}};
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) u.values.push_back(static_cast<real>(10 * i + d));
    for (int k = 0; k < 9; ++k) e.values.push_back(static_cast<real>(100 * i + k) * 1e-3);
  }
  temp_file f("fields.vtu");
  io::write_particles_vtu(f.path(), s, {u, e});
  const element root = crude_xml(read_text(f.path())).parse_document();
  const element& pd = root.one("UnstructuredGrid").one("Piece").one("PointData");
  std::map<std::string, const element*> arrays;
  for (const element* a : pd.all("DataArray")) arrays[a->attributes.at("Name")] = a;
  REQUIRE(arrays.size() == 7);
  CHECK(arrays.at("displacement")->attributes.at("NumberOfComponents") == "3");
  CHECK(arrays.at("green_strain")->attributes.at("NumberOfComponents") == "9");
  CHECK(numbers(arrays.at("displacement")->text) == std::vector<double>(u.values.begin(), u.values.end()));
  CHECK(numbers(arrays.at("green_strain")->text) == std::vector<double>(e.values.begin(), e.values.end()));
  // Refused before the file is touched: a size that does not match, 2 components, a NaN.
  temp_file g("bad-fields.vtu");
  io::vtu_point_field short_one{"u", 3, std::vector<real>(3 * n - 1, 0)},
      two{"w", 2, std::vector<real>(2 * n, 0)}, nan_one{"v", 1, std::vector<real>(n, 0)};
  nan_one.values[2] = std::numeric_limits<real>::quiet_NaN();
  CHECK_THROWS_WITH(io::write_particles_vtu(g.path(), s, {short_one}),
                    Catch::Matchers::Contains("field u has 11 values"));
  CHECK_THROWS_WITH(io::write_particles_vtu(g.path(), s, {two}), Catch::Matchers::Contains("2 components"));
  CHECK_THROWS_WITH(io::write_particles_vtu(g.path(), s, {nan_one}),
                    Catch::Matchers::Contains("value 2 is not finite"));
  CHECK(!std::filesystem::exists(g.path()));
}
