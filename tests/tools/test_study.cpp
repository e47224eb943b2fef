// SPDX-License-Identifier: MIT
// `granulartriax study`: a tiny study (one specimen, two pressures, two seeds) run, its strength
// measures checked against the runs' own records, its envelopes against the closed form of the
// tangent to two circles, run again without running anything, stopped by SIGTERM and run again to
// the uninterrupted results; bad study files refused naming the file, line and key before any
// folder is made.
#include "tool_runner.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <signal.h>

namespace {

namespace fs = std::filesystem;
using namespace granulartriax::test_tool;

/// A CSV file as rows of named fields.
std::vector<std::map<std::string, std::string>> csv_rows(const std::string& path) {
  std::istringstream in(read_text(path));
  std::string line;
  std::getline(in, line);
  const auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream ss(l);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (!l.empty() && l.back() == ',') f.emplace_back();
    return f;
  };
  const auto header = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto f = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < header.size() && k < f.size(); ++k) row[header[k]] = f[k];
    rows.push_back(row);
  }
  return rows;
}

/// The row of `rows` whose `key` is `value`.
const std::map<std::string, std::string>& row_of(const std::vector<std::map<std::string, std::string>>& rows,
                                                 const std::string& key, const std::string& value) {
  const auto it = std::find_if(rows.begin(), rows.end(), [&](const auto& r) { return r.at(key) == value; });
  REQUIRE(it != rows.end());
  return *it;
}

/// The tiny test's shrinking as a study file's `set` list.
std::string tiny_set() {
  std::string t = "set = [";
  const auto shrink = tiny_overrides();
  for (std::size_t k = 1; k < shrink.size(); k += 2) t += (k > 1 ? ", '" : "'") + shrink[k] + "'";
  return t + "]\n";
}

}  // namespace

TEST_CASE(
    "study: specimens x pressures x seeds as runs, strength and envelopes from their records, and again "
    "nothing runs") {
  const fs::path dir = scratch() / "study";
  fs::remove_all(dir);
  const std::string file =
      write_config("study.toml", "# two pressures, two seeds\noutput = '" + dir.string() +
                                     "'\nspecimens = ['mono3']\npressures = [50e3, 100e3]\n"
                                     "seeds = [1, 2]\njobs = 2\n" +
                                     tiny_set());
  const result first = run({"study", file, "--no-figures"});
  REQUIRE_STATUS(first, 0);
  for (const char* name : {"mono3-50kPa", "mono3-100kPa", "mono3-50kPa-seed2", "mono3-100kPa-seed2"}) {
    INFO(name);
    REQUIRE(fs::is_regular_file(dir / name / "run_summary.toml"));
  }
  const std::string summary = read_text((dir / "mono3-100kPa-seed2" / "run_summary.toml").string());
  CHECK(summary.find("\nconfine.pressure = 100000\n") != std::string::npos);
  CHECK(summary.find("\nspecimen.seed = 2\n") != std::string::npos);
  CHECK(read_text((dir / "mono3-50kPa" / "run_summary.toml").string()).find("\nconfine.pressure = 50000\n") !=
        std::string::npos);

  // Per run: the peak of its record's shear rows, and sigma_3 there.
  const auto strength = csv_rows((dir / "strength.csv").string());
  REQUIRE(strength.size() == 4);
  std::map<std::string, std::pair<double, double>> peak;  // run: (sigma_3, q)
  for (const auto& row : strength) {
    const auto record = csv_rows((dir / row.at("run") / "record.csv").string());
    double q = -1e300, s3 = 0;
    for (const auto& r : record)
      if (r.at("stage") == "shear" && std::stod(r.at("deviatoric_stress")) > q) {
        q = std::stod(r.at("deviatoric_stress"));
        s3 = std::stod(r.at("applied_pressure"));
      }
    INFO(row.at("run"));
    CHECK(std::stod(row.at("peak_deviatoric_stress")) == Approx(q).epsilon(1e-12));
    CHECK(std::stod(row.at("sigma_3_at_peak")) == Approx(s3).epsilon(1e-12));
    CHECK(std::stod(row.at("confining_pressure")) ==
          (row.at("run").find("50kPa") != std::string::npos ? 50e3 : 100e3));
    CHECK(std::stod(row.at("secant_modulus_50")) > 0);
    peak[row.at("run")] = {s3, q};
  }

  // Per seed: the envelope touching its two circles, sin phi = (t2 - t1) / (s2 - s1) and
  // c = (t1 - s1 sin phi) / cos phi (the common tangent of two circles centred on the axis).
  const auto envelope = csv_rows((dir / "envelope.csv").string());
  const double pi = 3.141592653589793;
  std::vector<double> phis;
  for (const auto& [seed, low, high] : {std::tuple{"1", "mono3-50kPa", "mono3-100kPa"},
                                        std::tuple{"2", "mono3-50kPa-seed2", "mono3-100kPa-seed2"}}) {
    const auto [s3a, qa] = peak[low];
    const auto [s3b, qb] = peak[high];
    const double sa = s3a + qa / 2, ta = qa / 2, sb = s3b + qb / 2, tb = qb / 2;
    const double sin_phi = (tb - ta) / (sb - sa);
    const double phi = std::asin(sin_phi), c = (ta - sa * sin_phi) / std::cos(phi);
    const auto& row = row_of(envelope, "seed", seed);
    INFO("seed " << seed);
    CHECK(std::stod(row.at("friction_angle_peak_deg")) == Approx(phi * 180 / pi).epsilon(1e-9));
    CHECK(std::stod(row.at("cohesion_peak")) == Approx(c).margin(1e-6 * std::abs(sa)));
    phis.push_back(phi * 180 / pi);
  }
  // Across the seeds: the mean, and t(1 dof) = 12.706 times the standard error |a - b| / 2.
  CHECK(std::stod(row_of(envelope, "seed", "mean").at("friction_angle_peak_deg")) ==
        Approx((phis[0] + phis[1]) / 2).epsilon(1e-9));
  CHECK(std::stod(row_of(envelope, "seed", "ci95").at("friction_angle_peak_deg")) ==
        Approx(12.706 * std::abs(phis[0] - phis[1]) / 2).epsilon(1e-9));
  CHECK(read_text((dir / "study.md").string()).find("| mono3 | 2 | 2 | ") != std::string::npos);

  // The same command again: every run finished with these settings, none run again, the same tables.
  const std::string before = read_text((dir / "strength.csv").string());
  const result again = run({"study", file, "--no-figures"});
  REQUIRE_STATUS(again, 0);
  CHECK(again.out.find("mono3-100kPa-seed2: finished earlier with these settings") != std::string::npos);
  CHECK(again.out.find("wall time by stage") == std::string::npos);
  CHECK(read_text((dir / "strength.csv").string()) == before);
  // Another thread count per run makes every folder another run's: refused, naming the first,
  // nothing overwritten.
  const std::string changed = write_config("changed.toml", read_text(file) + "threads = 2\n");
  const result refused = run({"study", changed, "--no-figures"});
  REQUIRE_STATUS(refused, 1);
  CHECK(refused.err.find("mono3-50kPa") != std::string::npos);
  CHECK(read_text((dir / "strength.csv").string()) == before);
}

TEST_CASE("study: a bad study file is refused with its file, line and key, before any folder is made") {
  const fs::path dir = scratch() / "bad-study";
  fs::remove_all(dir);
  const std::string head = "output = '" + dir.string() + "'\n";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"specimens = ['mono3']\npressures = [50e3]\nconfinement = 3\n", ":4: unknown key 'confinement'"},
      {"specimens = ['mono3']\npressures = [50e3, 50000]\n", ":3: pressures: 50kPa is given twice"},
      {"specimens = ['mono3']\npressures = [-5e3]\n", ":3: pressures must be positive"},
      {"specimens = ['mono7']\npressures = [50e3]\n", ":2: specimens: unknown preset \"mono7\""},
      {"specimens = ['mono3']\npressures = []\n", ":3: pressures is empty"},
      {"specimens = ['mono3']\n", ": no pressures"},
      {"specimens = ['mono3']\npressures = [50e3]\nseeds = [1, 1]\n", ":4: seeds: 1 is given twice"},
      {"specimens = ['mono3']\npressures = [50e3]\njobs = 0\n", ":4: jobs must lie in [1, 64], got 0"},
      {"specimens = ['mono3']\npressures = [50e3]\nset = ['confine.pressure=3']\n",
       ":4: set: confine.pressure is the study's own"},
      {"specimens = ['mono3']\npressures = [50e3]\nset = ['shear.stroke=\"far\"']\n", ":4: set: "},
      {"specimens = ['mono3']\npressures = [50e3]\nconfig = 'missing.toml'\n", ":4: config: "},
      {"specimens = ['mono3']\npressures = [50e3]\nsize = 'huge'\n",
       ":4: size must be \"quick\" or \"paper\""},
      {"specimens = ['mono3'\n", ":2:"},
  };
  for (const auto& [body, expected] : cases) {
    const std::string file = write_config("bad_study.toml", head + body);
    const result r = run({"study", file, "--no-figures"});
    INFO(body);
    REQUIRE_STATUS(r, 1);
    CHECK(r.err.find(file + expected) != std::string::npos);
    CHECK(!fs::exists(dir));
  }
}

TEST_CASE("study: stopped by SIGTERM, the same command goes on to the uninterrupted study's results") {
  const fs::path reference = scratch() / "study-whole", stopped = scratch() / "study-stopped";
  fs::remove_all(reference);
  fs::remove_all(stopped);
  const std::string file = write_config(
      "study_sigterm.toml", "specimens = ['mono5']\npressures = [40e3, 80e3]\njobs = 2\n" + tiny_set());
  const std::vector<std::string> common{"study", file, "--no-figures", "--checkpoint-steps", "2000"};
  auto with_output = [&](const fs::path& dir) {
    std::vector<std::string> args = common;
    args.insert(args.end(), {"--output", dir.string()});
    return args;
  };
  REQUIRE_STATUS(run(with_output(reference)), 0);
  const process p = start(with_output(stopped), "study-sigterm");
  const fs::path checkpoints = stopped / "mono5-40kPa" / "checkpoints";
  const auto has_checkpoint = [&] {
    std::error_code ec;
    return fs::is_directory(checkpoints, ec) && !fs::is_empty(checkpoints, ec);
  };
  for (int k = 0; k < 3000 && !has_checkpoint(); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  REQUIRE(has_checkpoint());
  ::kill(p.pid, SIGTERM);
  CHECK(finish(p) == 128 + SIGTERM);
  CHECK(read_text(p.err).find("stopped by SIGTERM") != std::string::npos);
  CHECK(!fs::exists(stopped / "strength.csv"));
  const result resumed = run(with_output(stopped));
  REQUIRE_STATUS(resumed, 0);
  CHECK(resumed.out.find("mono5-40kPa: finished earlier") == std::string::npos);  // it was stopped, not done
  CHECK(read_text((stopped / "strength.csv").string()) == read_text((reference / "strength.csv").string()));
  CHECK(read_text((stopped / "envelope.csv").string()) == read_text((reference / "envelope.csv").string()));
  for (const char* run_name : {"mono5-40kPa", "mono5-80kPa"}) {
    INFO(run_name);
    CHECK(read_text((stopped / run_name / "record.csv").string()) ==
          read_text((reference / run_name / "record.csv").string()));
  }
}
