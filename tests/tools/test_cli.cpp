// SPDX-License-Identifier: MIT
// Tests of the granulartriax command-line tool: exact strain through `strain`, pressure through
// `pressure`, `run` on a tiny test, and for bad input an error naming the file and line with exit
// status 1 (`report`: test_report.cpp).
#include <granulartriax/io/contact_csv.hpp>
#include <granulartriax/io/liggghts_dump.hpp>
#include <granulartriax/io/snapshot_csv.hpp>

#include "../unit/strain/strain_test_support.hpp"
#include "tool_cases.hpp"
#include "tool_runner.hpp"

#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace granulartriax;
using namespace granulartriax::test_tool;

namespace {

namespace fs = std::filesystem;

std::string data(const std::string& name) { return std::string(GRANULARTRIAX_TOOL_DATA) + "/" + name; }

/// The rows of the strain output: id -> (E_xx, E_yy, E_zz, E_xy, E_yz, E_zx, elements).
struct strain_rows {
  std::string header;
  std::map<particle_id, std::vector<real>> row;
};

strain_rows read_strain_output(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.is_open());
  strain_rows s;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (s.header.empty()) {
      s.header = line;
      continue;
    }
    std::vector<real> v;
    std::stringstream ss(line);
    std::string field;
    std::getline(ss, field, ',');
    const particle_id id = std::stoll(field);
    while (std::getline(ss, field, ',')) v.push_back(std::stod(field));
    REQUIRE(v.size() == 7);
    REQUIRE(s.row.emplace(id, v).second);
  }
  return s;
}

/// Requires every row of `out` to carry E = 1/2 (F^T F - I) to 1e-12, and the rows and the
/// reported particles without an estimate to add up to `n`.
void require_exact(const strain_rows& out, const mat3& f, std::size_t n, const std::string& stdout_text) {
  CHECK(out.header == "id,E_xx,E_yy,E_zz,E_xy,E_yz,E_zx,elements");
  const mat3 e = test::expected_green(f);
  const real expected[6] = {e(0, 0), e(1, 1), e(2, 2), e(0, 1), e(1, 2), e(2, 0)};
  real worst = 0;
  for (const auto& [id, v] : out.row) {
    for (int k = 0; k < 6; ++k)
      worst = std::max(worst, std::abs(v[static_cast<std::size_t>(k)] - expected[k]));
    CHECK(v[6] >= 1);
  }
  CHECK(worst < 1e-12);
  std::size_t flagged = 0;
  if (const auto at = stdout_text.find("particles without an estimate (no kept element)");
      at != std::string::npos) {
    const auto start = stdout_text.rfind("; ", at) + 2;
    flagged = std::stoul(stdout_text.substr(start, at - start));
  }
  CHECK(out.row.size() + flagged == n);
}

}  // namespace

TEST_CASE("granulartriax --help and bad command lines", "[tools]") {
  const auto help = run({"--help"});
  REQUIRE_STATUS(help, 0);
  CHECK(help.out.find("pressure") != std::string::npos);
  const auto pressure_help = run({"pressure", "--help"});
  REQUIRE_STATUS(pressure_help, 0);
  CHECK(pressure_help.out.find("--theta-bins") != std::string::npos);
  CHECK(pressure_help.out.find("--membrane-species") != std::string::npos);
  const auto nothing = run({});
  REQUIRE_STATUS(nothing, 2);
  const auto unknown =
      run({"pressure", "--contacts", "c.csv", "--snapshot", "s.csv", "--output", "o", "--bogus"});
  REQUIRE_STATUS(unknown, 2);
  const auto few_bins =
      run({"pressure", "--contacts", "c.csv", "--snapshot", "s.csv", "--output", "o", "--theta-bins", "2"});
  REQUIRE_STATUS(few_bins, 2);
  const auto version = run({"--version"});
  REQUIRE_STATUS(version, 0);
}

#if GRANULARTRIAX_TOOL_HAS_STRAIN

TEST_CASE("granulartriax strain --help", "[tools][strain]") {
  const auto r = run({"strain", "--help"});
  REQUIRE_STATUS(r, 0);
  for (const char* option : {"--reference", "--current", "--output", "--max-aspect-ratio", "--estimator",
                             "--weighting", "--columns", "--format"})
    CHECK(r.out.find(option) != std::string::npos);
}

TEST_CASE("granulartriax strain gives the exact Green strain of a homogeneous deformation",
          "[tools][strain]") {
  mat3 f;
  f << 1.02, 0.03, -0.01, 0.00, 0.97, 0.02, 0.05, -0.02, 0.92;  // stretch, shear and compression
  const auto c = homogeneous(f);
  const std::string ref = in_scratch("ref.csv"), cur = in_scratch("cur.csv");
  io::write_snapshot_csv(ref, c.reference);
  io::write_snapshot_csv(cur, c.current);

  SECTION("element average (the default), unweighted") {
    const std::string out = in_scratch("strain-element.csv");
    const auto r = run({"strain", "--reference", ref, "--current", cur, "--output", out});
    REQUIRE_STATUS(r, 0);
    CHECK(r.out.find("estimator: element_average") != std::string::npos);
    CHECK(r.out.find("species 3") != std::string::npos);
    CHECK(r.out.find("species 5") != std::string::npos);
    CHECK(r.out.find("small (species 3) minus large (species 5)") != std::string::npos);
    require_exact(read_strain_output(out), f, c.reference.size(), r.out);
  }
  SECTION("gradient average, volume-weighted, with a histogram and a slice") {
    const std::string out = in_scratch("strain-gradient.csv"), hist = in_scratch("hist.csv"),
                      slice = in_scratch("slice.csv");
    const auto r = run({"strain",
                        "--reference",
                        ref,
                        "--current",
                        cur,
                        "--output",
                        out,
                        "--estimator",
                        "gradient-average",
                        "--weighting",
                        "volume",
                        "--max-aspect-ratio",
                        "4",
                        "--histogram",
                        hist,
                        "--bins",
                        "5",
                        "--slice",
                        slice,
                        "--slice-grid",
                        "11x13"});
    REQUIRE_STATUS(r, 0);
    CHECK(r.out.find("estimator: gradient_average") != std::string::npos);
    CHECK(r.out.find("aspect ratio R/3r <= 4") != std::string::npos);
    require_exact(read_strain_output(out), f, c.reference.size(), r.out);
    const std::string h = read_text(hist);
    CHECK(h.find("bin_lo,bin_hi,count_3,count_5,fraction_3,fraction_5") != std::string::npos);
    const std::string s = read_text(slice);
    CHECK(s.find("ix,iz,x,z,E_zx") != std::string::npos);
    // Every slice value is the homogeneous E_zx.
    std::stringstream ss(s);
    std::string line;
    std::size_t rows = 0;
    while (std::getline(ss, line)) {
      if (line.empty() || line[0] == '#' || line[0] == 'i') continue;
      CHECK(std::stod(line.substr(line.rfind(',') + 1)) ==
            Approx(test::expected_green(f)(2, 0)).margin(1e-12));
      ++rows;
    }
    CHECK(rows > 11 * 13 / 3);
  }
  SECTION("--vtu: every particle at its current position with its strain tensor and displacement") {
    const std::string out = in_scratch("strain-vtu.csv"), vtu = in_scratch("strain.vtu");
    const auto r = run({"strain", "--reference", ref, "--current", cur, "--output", out, "--vtu", vtu});
    REQUIRE_STATUS(r, 0);
    const std::string text = read_text(vtu);
    // The values of the DataArray named `name`, in order.
    const auto values = [&](const std::string& name) {
      const auto at = text.find("Name=\"" + name + "\"");
      REQUIRE(at != std::string::npos);
      const auto begin = text.find('>', at) + 1, end = text.find("</DataArray>", at);
      std::stringstream ss(text.substr(begin, end - begin));
      std::vector<double> v;
      for (double x; ss >> x;) v.push_back(x);
      return v;
    };
    CHECK(text.find("Name=\"green_strain\" NumberOfComponents=\"9\"") != std::string::npos);
    CHECK(text.find("Name=\"displacement\" NumberOfComponents=\"3\"") != std::string::npos);
    const auto id = values("id"), green = values("green_strain"), u = values("displacement"),
               elements = values("elements"), zx = values("E_zx");
    const std::size_t n = c.reference.size();
    REQUIRE(id.size() == n);
    REQUIRE(green.size() == 9 * n);
    REQUIRE(u.size() == 3 * n);
    const mat3 expected = test::expected_green(f);
    std::size_t with_strain = 0;
    for (std::size_t i = 0; i < n; ++i) {
      // The VTU lists the reference's rows in order: particle i is the reference's row i.
      REQUIRE(static_cast<std::int64_t>(id[i]) == c.reference.id[i]);
      const vec3 displacement = (f - mat3::Identity()) * c.reference.position[i];
      for (int d = 0; d < 3; ++d) CHECK(u[3 * i + d] == Approx(displacement[d]).margin(1e-15));
      if (elements[i] == 0) continue;
      ++with_strain;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) CHECK(green[9 * i + 3 * a + b] == Approx(expected(a, b)).margin(1e-12));
      CHECK(zx[i] == Approx(expected(2, 0)).margin(1e-12));
    }
    CHECK(with_strain > n / 2);
  }
  SECTION("a finite rotation gives zero strain") {
    const mat3 q = test::rotation(vec3{1, 2, 3}, 0.7);
    const auto rc = homogeneous(q);
    io::write_snapshot_csv(cur, rc.current);
    const std::string out = in_scratch("strain-rotation.csv");
    const auto r = run({"strain", "--reference", ref, "--current", cur, "--output", out});
    REQUIRE_STATUS(r, 0);
    require_exact(read_strain_output(out), q, c.reference.size(), r.out);
  }
}

TEST_CASE("granulartriax strain reads other column names and LIGGGHTS dumps", "[tools][strain]") {
  mat3 f;
  f << 1.0, 0.0, 0.04, 0.0, 1.0, 0.0, 0.0, 0.0, 0.95;
  const auto c = homogeneous(f, 200);
  SECTION("--columns") {
    auto write_renamed = [](const std::string& path, const io::snapshot& s) {
      std::string text = "ID,pos_x,pos_y,pos_z,r,type\n";
      for (std::size_t i = 0; i < s.size(); ++i) {
        char buf[256];
        std::snprintf(buf, sizeof buf, "%lld,%.17g,%.17g,%.17g,%.17g,%d\n", static_cast<long long>(s.id[i]),
                      s.position[i].x(), s.position[i].y(), s.position[i].z(), s.radius[i], s.species[i]);
        text += buf;
      }
      std::ofstream(path) << text;
    };
    const std::string ref = in_scratch("ref-renamed.csv"), cur = in_scratch("cur-renamed.csv"),
                      out = in_scratch("strain-renamed.csv");
    write_renamed(ref, c.reference);
    write_renamed(cur, c.current);
    const auto r = run({"strain", "--reference", ref, "--current", cur, "--output", out, "--columns",
                        "id=ID,x=pos_x,y=pos_y,z=pos_z,radius=r,species=type"});
    REQUIRE_STATUS(r, 0);
    require_exact(read_strain_output(out), f, c.reference.size(), r.out);
    CHECK(r.out.find("species 5") != std::string::npos);
    const auto wrong = run({"strain", "--reference", ref, "--current", cur, "--output", out});
    REQUIRE_STATUS(wrong, 1);
    CHECK(wrong.err.find(ref + ":1: column 'id'") != std::string::npos);
    const auto bad_key =
        run({"strain", "--reference", ref, "--current", cur, "--output", out, "--columns", "idx=ID"});
    REQUIRE_STATUS(bad_key, 2);
  }
  SECTION("--format liggghts: the first frame against the last of one dump") {
    const std::string dump = in_scratch("run.dump"), out = in_scratch("strain-dump.csv");
    io::dump_frame a, b, middle;
    a.timestep = 0;
    a.particles = c.reference;
    middle.timestep = 500;
    middle.particles = c.reference;
    b.timestep = 1000;
    b.particles = c.current;
    a.box = middle.box = io::bounding_box(c.reference);
    b.box = io::bounding_box(c.current);
    io::write_liggghts_dump(dump, {a, middle, b});
    const auto r =
        run({"strain", "--reference", dump, "--current", dump, "--output", out, "--format", "liggghts"});
    REQUIRE_STATUS(r, 0);
    require_exact(read_strain_output(out), f, c.reference.size(), r.out);
    const auto zero = run({"strain", "--reference", dump, "--current", dump, "--output", out, "--format",
                           "liggghts", "--current-timestep", "500"});
    REQUIRE_STATUS(zero, 0);
    require_exact(read_strain_output(out), mat3::Identity(), c.reference.size(), zero.out);
    const auto missing = run({"strain", "--reference", dump, "--current", dump, "--output", out, "--format",
                              "liggghts", "--current-timestep", "7"});
    REQUIRE_STATUS(missing, 1);
    CHECK(missing.err.find("no frame of timestep 7") != std::string::npos);
    const auto misuse =
        run({"strain", "--reference", dump, "--current", dump, "--output", out, "--current-timestep", "7"});
    REQUIRE_STATUS(misuse, 2);
  }
}

TEST_CASE("granulartriax strain on bad input: the file, line and column, and exit status 1",
          "[tools][strain]") {
  const std::string good = data("tetrahedron.csv"), out = in_scratch("never.csv");
  SECTION("a value that is not a number") {
    const auto r = run({"strain", "--reference", data("bad_value.csv"), "--current", good, "--output", out});
    REQUIRE_STATUS(r, 1);
    CHECK(r.err.find("bad_value.csv:5: column 'x'") != std::string::npos);
    CHECK(r.err.find("'0.o2' is not") != std::string::npos);
  }
  SECTION("a missing column") {
    const auto r =
        run({"strain", "--reference", good, "--current", data("missing_radius.csv"), "--output", out});
    REQUIRE_STATUS(r, 1);
    CHECK(r.err.find("missing_radius.csv:1: column 'radius'") != std::string::npos);
  }
  SECTION("a file that does not exist") {
    const auto r =
        run({"strain", "--reference", in_scratch("absent.csv"), "--current", good, "--output", out});
    REQUIRE_STATUS(r, 1);
    CHECK(r.err.find("absent.csv: cannot open for reading") != std::string::npos);
  }
  SECTION("ids of one configuration missing in the other") {
    const std::string cur = in_scratch("three.csv");
    std::ofstream(cur) << "id,x,y,z,radius\n1,0,0,0,0.001\n2,0.01,0.01,0,0.001\n3,0.01,0,0.01,0.001\n";
    const auto r = run({"strain", "--reference", good, "--current", cur, "--output", out});
    REQUIRE_STATUS(r, 1);
    CHECK(r.err.find("three.csv against") != std::string::npos);
    CHECK(r.err.find("missing from the current configuration") != std::string::npos);
  }
  SECTION("positions whose strain overflows: refused before any file is written") {
    // Finite coordinates near the largest double: F's entries are finite, F^T F is not.
    const std::string ref = in_scratch("five.csv"), cur = in_scratch("five_far.csv");
    std::ofstream(ref)
        << "id,x,y,z,radius\n1,0,0,0,0.001\n2,1,0,0,0.001\n3,0,1,0,0.001\n4,0,0,1,0.001\n5,1,1,1,0.001\n";
    std::ofstream(cur)
        << "id,x,y,z,radius\n1,0,0,0,0.001\n2,1.5e308,0,0,0.001\n3,0,1,0,0.001\n4,0,0,1,0.001\n"
           "5,-1.5e308,1,1,0.001\n";
    const auto r = run({"strain", "--reference", ref, "--current", cur, "--output", out, "--histogram",
                        in_scratch("never_histogram.csv")});
    REQUIRE_STATUS(r, 1);
    CHECK(r.err.find("five_far.csv against " + ref + ": the strain of particle 1 is not finite") !=
          std::string::npos);
    CHECK_FALSE(fs::exists(in_scratch("never_histogram.csv")));
  }
  CHECK_FALSE(fs::exists(out));
}

#endif  // GRANULARTRIAX_TOOL_HAS_STRAIN

TEST_CASE("granulartriax pressure reconstructs a uniform pressure and balances the forces",
          "[tools][pressure]") {
  constexpr real pi = std::numbers::pi_v<real>;
  const real R = 0.035, H = 0.08, P = 100e3;
  const auto c = uniform_pressure(R, H, P, 48, 24, 0.003, -0.002);
  const std::string snap = in_scratch("membrane.csv"), contacts = in_scratch("contacts.csv"),
                    stem = in_scratch("mesh");
  io::write_snapshot_csv(snap, c.particles);
  // A wall contact, which the tool leaves out and counts.
  auto dump = c.contacts;
  dump.id_i.push_back(0);
  dump.id_j.push_back(-1);
  dump.point.push_back(vec3{0, 0, 0});
  dump.force.push_back(vec3{0, 0, 1});
  io::write_contact_csv(contacts, dump);
  const real applied = P * 2 * pi * R * H;
  const auto r = run({"pressure", "--contacts", contacts, "--snapshot", snap, "--output", stem,
                      "--theta-bins", "12", "--z-bins", "6", "--z-range", "0," + std::to_string(H),
                      "--confinement-force", std::to_string(applied), "--target-pressure", "100000"});
  REQUIRE_STATUS(r, 0);
  CHECK(r.out.find("membrane: species 1 (not given") != std::string::npos);
  CHECK(r.out.find("1 with a body not in the snapshot") != std::string::npos);
  CHECK(number_after(r.out, "average pressure: ") == Approx(P).epsilon(0.01));
  CHECK(number_after(r.out, "contacts on the membrane, outward: ") == Approx(applied).epsilon(1e-6));
  CHECK(std::abs(number_after(r.out, "residual (contacts - confinement - bonds): ")) < 1e-6 * applied);
  const std::string csv = read_text(stem + ".csv");
  CHECK(csv.find("element,iz,jt,theta,z,radius,cx,cy,cz,sx,sy,sz,area,fx,fy,fz,contacts,pressure\n") !=
        std::string::npos);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 3 + 1 + 12 * 5);
  const std::string vtu = read_text(stem + ".vtu");
  CHECK(vtu.find("NumberOfPoints=\"72\" NumberOfCells=\"60\"") != std::string::npos);

  const auto given = run({"pressure", "--contacts", contacts, "--snapshot", snap, "--output", stem,
                          "--membrane-species", "0", "--theta-bins", "12", "--z-bins", "6"});
  REQUIRE_STATUS(given, 0);  // the "membrane" is now the inner layer: it is pushed inwards
  CHECK(number_after(given.out, "average pressure: ") < 0);

  // Finite inputs whose sums overflow: refused before any file is written, not a CSV of NaN.
  const std::string never = in_scratch("mesh-never");
  const auto far_axis =
      run({"pressure", "--contacts", contacts, "--snapshot", snap, "--output", never, "--membrane-species",
           "1", "--axis", "1e300,0", "--theta-bins", "12", "--z-bins", "6"});
  REQUIRE_STATUS(far_axis,
                 1);  // elements without area, or sums beyond doubles: which, depends on the rounding
  CHECK((far_axis.err.find("has no area") != std::string::npos ||
         far_axis.err.find("is not finite") != std::string::npos));
  auto huge = c.contacts;  // each force finite, their sum per element not
  for (auto& f : huge.force) f = f.normalized() * 1e308;
  const std::string huge_contacts = in_scratch("huge-contacts.csv");
  io::write_contact_csv(huge_contacts, huge);
  const auto overflow = run({"pressure", "--contacts", huge_contacts, "--snapshot", snap, "--output", never,
                             "--membrane-species", "1", "--theta-bins", "12", "--z-bins", "6"});
  REQUIRE_STATUS(overflow, 1);
  CHECK(overflow.err.find("huge-contacts.csv with ") != std::string::npos);
  CHECK_FALSE(fs::exists(never + ".csv"));
  CHECK_FALSE(fs::exists(never + ".vtu"));
}

TEST_CASE("granulartriax pressure on bad input: the file, line and column, and exit status 1",
          "[tools][pressure]") {
  const std::string snap = data("tetrahedron.csv"), stem = in_scratch("never");
  const auto dup =
      run({"pressure", "--contacts", data("bad_contacts.csv"), "--snapshot", snap, "--output", stem});
  REQUIRE_STATUS(dup, 1);
  CHECK(dup.err.find("bad_contacts.csv:3: column 'id_j'") != std::string::npos);
  const auto bad_snapshot = run({"pressure", "--contacts", data("bad_contacts.csv"), "--snapshot",
                                 data("bad_value.csv"), "--output", stem});
  REQUIRE_STATUS(bad_snapshot, 1);
  CHECK(bad_snapshot.err.find("bad_value.csv:5: column 'x'") != std::string::npos);
  const std::string good_contacts = in_scratch("one-contact.csv");
  std::ofstream(good_contacts) << "id_i,id_j,cx,cy,cz,fx,fy,fz\n1,3,0.005,0,0.005,1,0,0\n";
  const auto no_membrane = run({"pressure", "--contacts", good_contacts, "--snapshot", snap, "--output", stem,
                                "--membrane-species", "9"});
  REQUIRE_STATUS(no_membrane, 1);
  CHECK(no_membrane.err.find("tetrahedron.csv: ") != std::string::npos);
  CHECK(no_membrane.err.find("no particle of membrane species 9") != std::string::npos);
  CHECK_FALSE(fs::exists(stem + ".csv"));
}

// ---- granulartriax run ----------------------------------------------------------------------

TEST_CASE("run: a config file's unknown key, wrong type or impossible value names the file, line and key") {
  struct bad {
    std::string text, expect;
  };
  const std::vector<bad> cases = {
      {"[confine]\npressure = 1e5\npresure = 2\n", ":3: unknown key 'confine.presure'"},
      {"[confine]\npressure = \"high\"\n", ":2: confine.pressure must be a number, got a string"},
      {"[shear]\n\nstroke = -0.01\n", ":3: shear.stroke must be positive"},
      {"[confine]\nmodel = \"rubber\"\n",
       ":2: confine.model must be one of radial_body_force | follower_pressure | servo_cylinder"},
      {"[specimen]\n[[specimen.layers]]\ndiameter = 0.003\nshare = 0.5\nsize = 2\n",
       ":5: unknown key 'specimen.layers.size'"},
      {"[chamber]\nwater = 1\n", ":1: unknown section 'chamber'"},
      {"[shear\n", ":1:"},
      // Found by fuzz/fuzz_run_config.cpp: input that broke toml++ 3.3's parser (see detail::toml_precheck).
      {"[= ecimeshear.snapshss\n", ":1:2: a table header needs a key"},
      {"label = \"[=\"\n[[[1]]]\n", ":2:3: a table header needs a key"},
      {"[shear]\n  [ \n", ":2:5: a table header needs a key"},
      {"[specimen]\nmould_radius = 9.\xc6\x9a-3\n",
       ":2:18: a non-ASCII character outside a string or a comment"},
      {"label = \"\xc3\xa9t\xc3\xa9\" # \xc3\xa9\nthreads = 1 \xc3\xa9\n",
       ":2:13: a non-ASCII character outside"},
      {"label = \"\"\"a \\\n  \xc3\xa9\"\"\"\n", ":2:3: a non-ASCII character after a line-ending backslash"},
      {"[specimen]\n[[specimen.layers]]\ndiameter = 0.003\nshare = 0.7\n[[specimen.layers]]\ndiameter = "
       "0.005\nshare = 0.7\n",
       "shares add up to 1.4"},
      {"[checks]\nmax_overlap = 1.5\n", ":2: checks.max_overlap must lie in (0, 1), got 1.5"},
      {"[checks]\nmax_overlap = 0\n", ":2: checks.max_overlap must lie in (0, 1), got 0"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string file = write_config("bad" + std::to_string(k) + ".toml", cases[k].text);
    const result r = run({"run", file, "--output", in_scratch("never")});
    INFO(cases[k].text);
    REQUIRE_STATUS(r, 1);
    CHECK(r.err.find("bad" + std::to_string(k) + ".toml") != std::string::npos);
    CHECK(r.err.find(cases[k].expect) != std::string::npos);
  }
  const result r = run({"run", "--specimen", "mono7"});
  REQUIRE_STATUS(r, 2);
  CHECK(r.err.find("unknown specimen 'mono7'") != std::string::npos);
}

TEST_CASE("run: --help lists every config key with its default") {
  const result r = run({"run", "--help"});
  REQUIRE_STATUS(r, 0);
  for (const char* key :
       {"confine.pressure", "100000", "shear.loading_rate", "8.333333333333333e-05",
        "membrane.normal_stiffness", "300", "specimen.mould_radius", "0.019", "[[specimen.layers]]"})
    CHECK(r.out.find(key) != std::string::npos);
}

TEST_CASE("run: a tiny test from a config file writes its record, snapshots and contacts") {
  const std::string out = in_scratch("tiny");
  const std::string file = write_config("tiny.toml", R"(label = "tiny"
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
)");
  const result r = run({"run", file, "--output", out});
  REQUIRE_STATUS(r, 0);
  CHECK(r.out.find("tiny:") != std::string::npos);
  CHECK(r.err.find("confined at 100 kPa") != std::string::npos);
  // The breakdown by stage: a line per stage whose shares of the wall time add up to 100 %.
  CHECK(r.out.find("tiny: wall time by stage") != std::string::npos);
  CHECK(r.out.find("peak resident memory") != std::string::npos);
  for (const char* column : {"contacts", "integrate", "neighbours", "bonds", "ties", "confinement", "other"})
    CHECK(r.out.find(column) != std::string::npos);
  for (const char* stage : {"consolidate", "membrane", "confine", "shear"}) {
    const std::size_t at = r.out.find(std::string("\n  ") + stage + " ");
    REQUIRE(at != std::string::npos);
    std::istringstream line(r.out.substr(at + 1, r.out.find('\n', at + 1) - at - 1));
    double sum = 0;
    for (std::string token; line >> token;)
      if (token.back() == '%') sum += std::stod(token);
    INFO(stage);
    CHECK(sum == Approx(100).margin(0.6));
  }
  const io::snapshot s = io::read_snapshot_csv(out + "/particles_stroke_00.40mm.csv");
  const io::contact_dump d = io::read_contact_csv(out + "/membrane_contacts_stroke_00.40mm.csv");
  CHECK(d.size() > 10);
  std::size_t membrane = 0;
  for (auto sp : s.species) membrane += sp == 100 ? 1 : 0;
  CHECK(membrane > 100);
  CHECK(fs::exists(out + "/particles_stroke_00.00mm.vtu"));
  CHECK(fs::exists(out + "/consolidated.csv"));
  const std::string record = read_text(out + "/record.csv");
  CHECK(record.rfind("time,stage,step,stroke", 0) == 0);
  CHECK(record.find(",shear,") != std::string::npos);
  CHECK(record.find(",confine,") != std::string::npos);

  // The consolidated specimen is reused: no pour, the same grains.
  const std::string again = write_config(
      "again.toml", "[specimen]\nmould_radius = 0.005\nconsolidated = \"" + out + "/consolidated.csv\"\n" +
                        read_text(file).substr(read_text(file).find("[material]")));
  const result r2 = run({"run", again, "--output", in_scratch("tiny2")});
  REQUIRE_STATUS(r2, 0);
  const io::snapshot c1 = io::read_snapshot_csv(out + "/consolidated.csv");
  const io::snapshot c2 = io::read_snapshot_csv(in_scratch("tiny2") + "/consolidated.csv");
  CHECK(c1.size() == c2.size());

  // checks.max_overlap reaches the simulation: the consolidated grains rest on each other with
  // overlaps far above 1e-5 of their radius (the glass is 100 times softer), so the first step
  // stops with an instability that names the limit.
  const std::string tight = write_config("tight.toml", read_text(again) + "[checks]\nmax_overlap = 1e-5\n");
  const result r3 = run({"run", tight, "--output", in_scratch("tight")});
  REQUIRE_STATUS(r3, 1);
  CHECK(r3.err.find("above max_overlap = 0.000010") != std::string::npos);
}

TEST_CASE(
    "granulartriax pressure reads LIGGGHTS dumps: particles (dump custom) and contacts (pair/gran/local)",
    "[tools][pressure]") {
  const real R = 0.035, H = 0.08, P = 100e3;
  const auto c = uniform_pressure(R, H, P, 48, 24, 0, 0);
  io::dump_frame frame;
  frame.timestep = 4000;
  frame.particles = c.particles;
  frame.box = io::bounding_box(c.particles);
  const std::string particles = in_scratch("lig-particles.dump"), contacts = in_scratch("lig-contacts.dump");
  io::write_liggghts_dump(particles, {frame});
  // As LIGGGHTS writes `compute cpgl all pair/gran/local pos id force contactPoint` through
  // `dump local`: positions (6), ids and periodic flag (3), force on the first atom (3), point (3).
  std::ostringstream d;
  d.precision(17);
  d << "ITEM: TIMESTEP\n4000\nITEM: NUMBER OF ENTRIES\n"
    << c.contacts.size() << "\nITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n-1 1\nITEM: ENTRIES";
  for (int k = 1; k <= 15; ++k) d << " c_cpgl[" << k << "]";
  d << " \n";
  for (std::size_t k = 0; k < c.contacts.size(); ++k) {
    d << "0 0 0 0 0 0 " << c.contacts.id_i[k] << ' ' << c.contacts.id_j[k] << " 0";
    for (int a = 0; a < 3; ++a) d << ' ' << c.contacts.force[k][a];
    for (int a = 0; a < 3; ++a) d << ' ' << c.contacts.point[k][a];
    d << " \n";
  }
  std::ofstream(contacts) << d.str();
  const auto r =
      run({"pressure", "--contacts", contacts, "--contact-format", "liggghts", "--snapshot", particles,
           "--format", "liggghts", "--membrane-species", "1", "--output", in_scratch("lig-mesh"),
           "--theta-bins", "12", "--z-bins", "6", "--z-range", "0," + std::to_string(H)});
  REQUIRE_STATUS(r, 0);
  CHECK(r.out.find("contact columns: id c_cpgl[7] c_cpgl[8]") != std::string::npos);
  CHECK(number_after(r.out, "average pressure: ") == Approx(P).epsilon(0.01));

  const auto wrong = run({"pressure", "--contacts", contacts, "--contact-format", "liggghts",
                          "--contact-keywords", "id,force,contactPoint", "--snapshot", particles, "--format",
                          "liggghts", "--output", in_scratch("lig-never")});
  REQUIRE_STATUS(wrong, 1);
  CHECK(wrong.err.find("lig-contacts.dump:9: column 'c_cpgl[15]'") != std::string::npos);
  CHECK(wrong.err.find("the keywords id,force,contactPoint give 9") != std::string::npos);
  const auto csv_only = run({"pressure", "--contacts", contacts, "--contact-timestep", "4000", "--snapshot",
                             particles, "--format", "liggghts", "--output", in_scratch("lig-never")});
  REQUIRE_STATUS(csv_only, 2);

  // A contact CSV of another tool, its columns named (EDEM-like names with blanks).
  const std::string other = in_scratch("other-contacts.csv");
  {
    std::ofstream o(other);
    o.precision(17);
    o << "Contact ID,Particle A,Particle B,Position X,Position Y,Position Z,Force X,Force Y,Force Z\n";
    for (std::size_t k = 0; k < c.contacts.size(); ++k) {
      o << k << ',' << c.contacts.id_i[k] << ',' << c.contacts.id_j[k];
      for (int a = 0; a < 3; ++a) o << ',' << c.contacts.point[k][a];
      for (int a = 0; a < 3; ++a) o << ',' << c.contacts.force[k][a];
      o << '\n';
    }
  }
  const auto named =
      run({"pressure", "--contacts", other, "--contact-columns",
           "id_i=Particle A,id_j=Particle B,cx=Position X,cy=Position Y,cz=Position Z,fx=Force X,fy=Force "
           "Y,fz=Force Z",
           "--snapshot", particles, "--format", "liggghts", "--membrane-species", "1", "--output",
           in_scratch("other-mesh"), "--theta-bins", "12", "--z-bins", "6", "--z-range",
           "0," + std::to_string(H)});
  REQUIRE_STATUS(named, 0);
  CHECK(number_after(named.out, "average pressure: ") ==
        Approx(number_after(r.out, "average pressure: ")).epsilon(1e-12));
  const auto unnamed = run({"pressure", "--contacts", other, "--snapshot", particles, "--format", "liggghts",
                            "--output", in_scratch("lig-never")});
  REQUIRE_STATUS(unnamed, 1);
  CHECK(unnamed.err.find("other-contacts.csv:1: column 'id_i'") != std::string::npos);
}
