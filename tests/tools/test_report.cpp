// SPDX-License-Identifier: MIT
// Tests of `granulartriax report` on made-up test folders whose every result is known: the
// confinement over the stroke, the strain, Table 2 and the figures, and a folder with a bad test.
#include <granulartriax/io/contact_csv.hpp>
#include <granulartriax/io/snapshot_csv.hpp>

#include "../unit/strain/strain_test_support.hpp"
#include "tool_cases.hpp"
#include "tool_runner.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace granulartriax;
using namespace granulartriax::test_tool;

namespace fs = std::filesystem;

// ---- granulartriax report -------------------------------------------------------------------

#if GRANULARTRIAX_TOOL_HAS_STRAIN

namespace {

/// True when Debian's python3 can draw (python3-matplotlib installed).
bool can_draw() { return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0; }

/// A finished test folder as `granulartriax run` writes it, made up so that every result is known:
/// grains (species 0, or the two of `homogeneous`) sheared by x = X + gamma Z e_x between the
/// snapshots at 0 and 1 mm (so E_zx = gamma / 2 exactly, E = 1/2 (F^T F - I)), and a membrane
/// (species 100) whose contacts carry a uniform pressure of P0 at 0 mm and P1 at 1 mm.
void write_test_folder(const fs::path& dir, const io::snapshot& grains, real gamma, real P0, real P1) {
  fs::create_directories(dir);
  std::ofstream(dir / "record.csv")
      << "time,stage,step,stroke,axial_strain,top_force,deviatoric_load,applied_pressure,"
         "volumetric_strain\n0.1,confine,10,0,0,10,0,100000,0\n0.2,shear,20,0.0005,0.01,"
         "12,2,100000,0.001\n0.3,shear,30,0.001,0.02,13,3,100000,0.002\n";
  mat3 f = mat3::Identity();
  f(0, 2) = gamma;
  for (const auto& [stroke, P] : {std::pair{std::string("00.00"), P0}, std::pair{std::string("01.00"), P1}}) {
    auto c = uniform_pressure(0.02, 0.04, P, 48, 19, 0, 0);  // 3 x 4 contacts per element
    io::snapshot s;
    for (std::size_t i = 0; i < grains.size(); ++i) {
      s.id.push_back(grains.id[i]);
      s.position.push_back(stroke == "00.00" ? grains.position[i] : vec3(f * grains.position[i]));
      s.radius.push_back(grains.radius[i]);
      s.species.push_back(grains.species[i]);
    }
    for (std::size_t i = 0; i < c.particles.size(); ++i)
      if (c.particles.species[i] == 1) {
        s.id.push_back(c.particles.id[i]);
        s.position.push_back(c.particles.position[i]);
        s.radius.push_back(c.particles.radius[i]);
        s.species.push_back(100);
      }
    for (std::size_t k = 0; k < c.contacts.size(); ++k) {  // the specimen side of each contact: a grain
      particle_id& g = c.contacts.id_i[k] >= 100000 ? c.contacts.id_j[k] : c.contacts.id_i[k];
      g = grains.id[static_cast<std::size_t>(g) % grains.size()];
    }
    io::write_snapshot_csv((dir / ("particles_stroke_" + stroke + "mm.csv")).string(), s);
    io::write_contact_csv((dir / ("membrane_contacts_stroke_" + stroke + "mm.csv")).string(), c.contacts);
  }
}

io::snapshot mono_grains(real radius, std::uint64_t seed) {
  const auto p = test::random_packing(300, radius, 0.3, seed);
  io::snapshot s;
  for (std::size_t i = 0; i < p.id.size(); ++i) {
    s.id.push_back(p.id[i]);
    s.position.push_back(p.centre[i]);
    s.radius.push_back(radius);
    s.species.push_back(0);
  }
  return s;
}

/// The row of table2.csv that starts with `label`: its numbers.
std::vector<real> table_row(const std::string& csv, const std::string& label) {
  const auto at = csv.find("\n" + label + ",");
  REQUIRE(at != std::string::npos);
  std::stringstream ss(csv.substr(at + 1, csv.find('\n', at + 1) - at - 1));
  std::string field;
  std::vector<real> v;
  std::getline(ss, field, ',');  // assembly
  std::getline(ss, field, ',');  // statistic
  while (std::getline(ss, field, ',')) v.push_back(std::stod(field));
  return v;
}

}  // namespace

TEST_CASE("report: confinement over the stroke, strain and Table 2 of tests with known answers",
          "[tools][report]") {
  const fs::path root = in_scratch("report");
  write_test_folder(root / "mono3", mono_grains(0.0015, 11), 0.04, 100e3, 95e3);
  write_test_folder(root / "mono5", mono_grains(0.0025, 12), 0.06, 100e3, 100e3);
  write_test_folder(root / "seg5-3", homogeneous(mat3::Identity()).reference, 0.05, 100e3, 100e3);
  const bool draw = can_draw();
  std::vector<std::string> args{"report", root.string(), "--theta-bins", "12", "--z-bins", "6"};
  if (!draw) args.push_back("--no-figures");
  const auto r = run(args);
  REQUIRE_STATUS(r, 0);

  // Pressure at each snapshot: the uniform pressure of the contacts, to the reconstruction's 1 %.
  const std::string evolution = read_text((root / "mono3" / "pressure_evolution.csv").string());
  CHECK(std::count(evolution.begin(), evolution.end(), '\n') == 2 + 2);
  CHECK(number_after(evolution, "\n0,") == Approx(100e3).epsilon(0.01));
  CHECK(number_after(evolution, "\n1,") == Approx(95e3).epsilon(0.01));
  CHECK(number_after(r.out, "largest deviation ") == Approx(-5).margin(0.2));
  CHECK(fs::exists(root / "mono3" / "pressure_stroke_01.00mm.vtu"));

  // Table 2: E_zx = gamma / 2 for every grain, so no scatter; mono 3 mm against mono 5 mm.
  const std::string csv = read_text((root / "table2.csv").string());
  const auto mono = table_row(csv, "Mono-sized (5 mm / 3 mm)");
  REQUIRE(mono.size() == 8);
  CHECK(mono[0] == Approx(0.02).margin(1e-12));
  CHECK(mono[1] < 1e-12);
  CHECK(mono[2] == Approx(0.03).margin(1e-12));
  CHECK(mono[4] == Approx(-0.01).margin(1e-12));
  CHECK(mono[6] == 300);
  const auto seg = table_row(csv, "seg5-3 (5 mm / 3 mm)");
  CHECK(seg[0] == Approx(0.025).margin(1e-12));
  CHECK(seg[2] == Approx(0.025).margin(1e-12));
  CHECK(seg[6] + seg[7] == 400);
  const std::string md = read_text((root / "table2.md").string());
  CHECK(md.find("| Mono-sized (5 mm / 3 mm) | 0.0200 ± 0.0000 | 0.0300 ± 0.0000 | -0.0100 ± 0.0000 | 0.0260 "
                "± 0.0005") != std::string::npos);
  CHECK(fs::exists(root / "mono5" / "strain_zx_slice.csv"));
  CHECK(fs::exists(root / "mono5" / "report.log"));
  if (draw) {
    for (const char* png :
         {"load_response.png", "confinement_pressure.png", "strain_histograms.png", "strain_slices.png"}) {
      INFO(png);
      CHECK(read_text((root / png).string()).rfind("\x89PNG\r\n\x1a\n", 0) == 0);
    }
  }

  // A single test folder, and bad input.
  const auto one =
      run({"report", (root / "mono5").string(), "--no-figures", "--output", in_scratch("report-one")});
  REQUIRE_STATUS(one, 0);
  CHECK(read_text(in_scratch("report-one") + "/table2.md").find("No row") != std::string::npos);
  const auto empty = run({"report", in_scratch("no-such-folder")});
  REQUIRE_STATUS(empty, 1);
  CHECK(empty.err.find("no-such-folder: not a folder") != std::string::npos);
  std::ofstream((root / "mono5" / "membrane_contacts_stroke_01.00mm.csv").string())
      << "id_i,id_j,cx\n1,2,x\n";
  fs::remove(root / "table2.csv");  // what follows must be this report's
  fs::remove(root / "results.md");
  const auto bad = run({"report", root.string(), "--no-figures"});
  REQUIRE_STATUS(bad, 1);
  CHECK(bad.err.find("membrane_contacts_stroke_01.00mm.csv:1") != std::string::npos);
  // The bad test does not stop the others: they are reported, it is listed with its reason, in
  // the error and on the results page, and the status is 1.
  CHECK(bad.err.find("1 of the 3 tests could not be reported: mono5: ") != std::string::npos);
  CHECK(bad.out.find("seg5-3: ") != std::string::npos);
  const std::string after = read_text((root / "table2.csv").string());
  CHECK(after.find("\nseg5-3 (5 mm / 3 mm),") != std::string::npos);
  CHECK(after.find("Mono-sized") == std::string::npos);  // needs mono5
  CHECK(read_text((root / "results.md").string())
            .find("**Left out:** 1 test the report could not analyse: mono5 (") != std::string::npos);
}

TEST_CASE("report: realisations grouped by folder name, their spread, Table 2 across seeds, the findings",
          "[tools][report]") {
  // Three seeds of each mono specimen: E_zx = gamma / 2 exactly in every grain, so each seed's
  // mean |E_zx| is known; the peak loads come from each folder's run_summary.toml.
  const fs::path root = in_scratch("report-seeds");
  struct seed_case {
    const char* name;
    real gamma, peak;
  };
  for (const auto& [name, gamma, peak] :
       {seed_case{"mono3", 0.04, 30}, seed_case{"mono3-seed2", 0.08, 32}, seed_case{"mono3-seed3", 0.06, 34},
        seed_case{"mono5", 0.02, 20}, seed_case{"mono5-seed2", 0.04, 22},
        seed_case{"mono5-seed3", 0.03, 21}}) {
    const bool small = std::string(name).rfind("mono3", 0) == 0;
    write_test_folder(root / name, mono_grains(small ? 0.0015 : 0.0025, 11), gamma, 100e3, 100e3);
    std::ofstream(root / name / "run_summary.toml")
        << "[result]\nlast_stage = \"shear\"\npeak_deviatoric_load = " << peak << "\n";
    // A load of `peak` over the whole stroke: its mean over the stroke is `peak` too.
    std::ofstream(root / name / "record.csv")
        << "time,stage,step,stroke,axial_strain,top_force,deviatoric_load,applied_pressure,volumetric_"
           "strain\n"
           "0.1,confine,10,0,0,10,0,100000,0\n0.2,shear,20,0,0,10,"
        << peak << ",100000,0\n0.3,shear,30,0.001,0.02,13," << peak << ",100000,0.002\n";
  }
  // An unfinished run (checkpoints, no run_summary.toml) is left out, not averaged in.
  write_test_folder(root / "mono3-seed4", mono_grains(0.0015, 11), 1.0, 100e3, 100e3);
  fs::create_directories(root / "mono3-seed4" / "checkpoints");
  std::ofstream(root / "mono3-seed4" / "checkpoints" / "step_000000000100.gtxc") << "x";
  // paper's summary.csv: the runs' wall times (0: finished by an earlier command).
  std::ofstream(root / "summary.csv") << "specimen,wall_seconds,status\nmono3,600,ok\nmono5,1200,ok\n"
                                         "mono3-seed2,0,ok\n";
  // A run still going: its invocation written, no checkpoint yet. Left out, and not written in.
  write_test_folder(root / "mono5-seed5", mono_grains(0.0025, 12), 1.0, 100e3, 100e3);
  std::ofstream(root / "mono5-seed5" / ".granulartriax-invocation") << "x";
  const auto r = run({"report", root.string(), "--no-figures", "--theta-bins", "12", "--z-bins", "6"});
  REQUIRE_STATUS(r, 0);
  CHECK(r.out.find("mono3-seed4: left out, the run is not finished") != std::string::npos);
  CHECK(r.out.find("mono5-seed5: left out, the run is not finished") != std::string::npos);
  CHECK(!fs::exists(root / "mono5-seed5" / "report.log"));
  CHECK(
      read_text((root / "results.md").string())
          .find("2 runs of 10.0 to 20.0 minutes on one thread each, 30 minutes in all (and 1 run finished by "
                "an earlier command)") != std::string::npos);

  // Per seed: the means of |E_zx| (gamma / 2) and the peak loads, in realisations.csv.
  const std::string rows = read_text((root / "realisations.csv").string());
  CHECK(rows.find("\nmono3,2,") != std::string::npos);
  CHECK(rows.find("\nmono3,4,") == std::string::npos);
  // Table 2 across the seeds: mono3 0.03 ± 0.01 / sqrt(3), mono5 0.015 ± 0.005 / sqrt(3), their
  // difference 0.015 ± the root sum of squares 0.00645.
  const std::string md = read_text((root / "realisations.md").string());
  CHECK(md.find("| mono3 / mono5 | 3, 3 | 0.0300 ± 0.0058 | 0.0150 ± 0.0029 | 0.0150 ± 0.0065 |") !=
        std::string::npos);
  CHECK(md.find("| mono3 | 1,2,3 | – | 32.0 ± 2.0 | 32.0 ± 2.0 |") != std::string::npos);
  // Loads 32 ± 2 and 21 ± 1 (standard deviations) over three seeds: the difference 11 N has
  // the standard error sqrt(4/3 + 1/3) = 1.291 N, t = 8.52 beyond Student's 4.303 (2 degrees of
  // freedom): reproduced.
  const std::string findings = read_text((root / "findings.csv").string());
  const std::string measure = "deviatoric load over the stroke, mono3 - mono5\",";
  const auto at = findings.find(measure);
  REQUIRE(at != std::string::npos);
  const auto from = at + measure.size();
  std::stringstream line(findings.substr(from, findings.find('\n', from) - from));
  std::vector<std::string> field;  // mean, standard error, degrees of freedom, t, t_95, verdict
  for (std::string f; std::getline(line, f, ',');) field.push_back(f);
  REQUIRE(field.size() == 6);
  CHECK(std::stod(field[0]) == Approx(11).margin(1e-9));
  CHECK(std::stod(field[1]) == Approx(std::sqrt(5.0 / 3)).epsilon(1e-9));
  CHECK(field[2] == "2");
  CHECK(std::stod(field[3]) == Approx(11 / std::sqrt(5.0 / 3)).epsilon(1e-9));
  CHECK(std::stod(field[4]) == Approx(4.303));
  CHECK(field[5] == "\"reproduced (95 %)\"");
  CHECK(read_text((root / "results.md").string()).find("## Realisations") != std::string::npos);
}

#endif  // GRANULARTRIAX_TOOL_HAS_STRAIN
