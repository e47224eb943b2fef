// SPDX-License-Identifier: MIT
// The example configs (examples/configs/), --set, and what a finished test leaves beside its
// record: run_summary.toml with the commit and the settings, results.md of `report`, and the
// README's results block (tools/update-readme-results.sh).
#include "../../tools/granulartriax/checkpointing.hpp"
#include "../../tools/granulartriax/config_reader.hpp"
#include "../../tools/granulartriax/study_file.hpp"
#include "tool_runner.hpp"

#include <catch2/catch.hpp>
#include <toml++/toml.h>

#include <filesystem>
#include <string>
#include <vector>

using namespace granulartriax;
using namespace granulartriax::test_tool;

namespace {

std::string example(const std::string& name) {
  return std::string(GRANULARTRIAX_SOURCE_DIR) + "/examples/configs/" + name;
}

/// Every key of `c` as `run --help` shows it, and the layers.
std::vector<std::string> shown(const tool::run_config& c) {
  std::vector<std::string> v;
  for (const auto& k : tool::config_keys()) v.push_back(k.name + " = " + k.show(c));
  for (const auto& L : c.test.specimen.layers)
    v.push_back("layer " + tool::detail::show_real(L.diameter) + " " +
                tool::detail::show_real(L.diameter_max) + " " + tool::detail::show_real(L.share));
  return v;
}

/// The commit as git gives it for the source tree, "unknown" outside a checkout: what the tool
/// must have stamped (cmake/source_commit.cmake runs the same command at build time).
std::string git_commit() {
  const result r =
      run_program("git", {"-C", GRANULARTRIAX_SOURCE_DIR, "describe", "--always", "--dirty", "--abbrev=12"});
  if (r.status != 0 || r.out.empty()) return "unknown";
  return r.out.substr(0, r.out.find('\n'));
}

/// Runs `config` shrunk by tiny_overrides() into scratch/`name`; returns its run_summary.toml.
toml::table run_tiny(const std::string& config, const std::string& name) {
  std::vector<std::string> args{"run", config, "--output", in_scratch(name)};
  for (const auto& a : tiny_overrides()) args.push_back(a);
  const result r = run(args);
  REQUIRE_STATUS(r, 0);
  const std::string summary = in_scratch(name) + "/run_summary.toml";
  REQUIRE(fs::exists(summary));
  toml::table t = toml::parse_file(summary);
  // The settings as the test ran them: the --set values over the config's.
  CHECK(t["settings"]["shear"]["stroke"].value<double>() == 0.0004);
  CHECK(t["settings"]["specimen"]["mould_radius"].value<double>() == 0.008);
  CHECK(t["provenance"]["commit"].value<std::string>() == git_commit());
  CHECK(t["provenance"]["config"].value<std::string>() == config);
  // What it measured: the figures the tool printed.
  const auto grains = t["result"]["grains"].value<long long>();
  REQUIRE(grains);
  CHECK(*grains > 10);
  CHECK(r.out.find(std::to_string(*grains) + " grains") != std::string::npos);
  return t;
}

}  // namespace

TEST_CASE("run: the example configs of the paper's five specimens are the presets written out") {
  for (const auto& name : tool::paper_specimens()) {
    INFO(name);
    tool::run_config from_file = tool::preset("mono3", "paper");
    tool::apply_config_file(example(name + ".toml"), from_file);
    CHECK(shown(from_file) == shown(tool::preset(name, "paper")));
  }
}

TEST_CASE("run: the example configs run, shrunk by --set, their settings and commit in run_summary.toml") {
  for (const auto& name : tool::paper_specimens()) {
    INFO(name);
    const toml::table t = run_tiny(example(name + ".toml"), name);
    CHECK(t["settings"]["label"].value<std::string>() == name);
    CHECK(t["settings"]["confine"]["pressure"].value<double>() == 100e3);
  }
}

TEST_CASE("study: the example study is the paper's five specimens at 50, 100 and 200 kPa, three seeds each") {
  const tool::study_plan p = tool::read_study_file(example("study_paper_envelope.toml"));
  CHECK(p.specimens == tool::paper_specimens());
  CHECK(p.pressures == std::vector<granulartriax::real>{50e3, 100e3, 200e3});
  CHECK(p.seeds == std::vector<std::uint64_t>{1, 2, 3});
  CHECK(p.size == "paper");
  CHECK(p.set.empty());
  CHECK(tool::study_run_name("seg4.5-3", 50e3, 3) == "seg4.5-3-50kPa-seed3");
  CHECK(tool::study_run_name("mono3", 12.5e3, 1) == "mono3-12.5kPa");
}

TEST_CASE("run: the custom layered example runs, report writes results.md from its run_summary.toml",
          "[report]") {
  const toml::table t = run_tiny(example("layered_custom.toml"), "layered");
  CHECK(t["settings"]["confine"]["pressure"].value<double>() == 50e3);
  CHECK(t["settings"]["confine"]["model"].value<std::string>() == "follower_pressure");
  const toml::array* layers = t["settings"]["specimen"]["layers"].as_array();
  REQUIRE(layers);
  CHECK(layers->size() == 3);
#if GRANULARTRIAX_TOOL_HAS_STRAIN
  const result r = run({"report", in_scratch("layered"), "--no-figures"});
  REQUIRE_STATUS(r, 0);
  const std::string md = read_text(in_scratch("layered") + "/results.md");
  INFO(md);
  CHECK(md.find("at commit `" + git_commit() + "`") != std::string::npos);
  CHECK(md.find("`confine.pressure = 50000`") != std::string::npos);
  CHECK(md.find("packing fraction (paper: 0.60)") != std::string::npos);
  const auto grains = *t["result"]["grains"].value<long long>();
  const auto packing = *t["result"]["packing_fraction"].value<double>();
  const auto bulk = *t["result"]["bulk_packing_fraction"].value<double>();
  CHECK(md.find("| layered | " + std::to_string(grains) + " | ") != std::string::npos);
  CHECK(md.find(tool::format(" | %.3f | %.3f | ", packing, bulk)) != std::string::npos);
  CHECK(md.find("Table 2, mean |E_zx|") != std::string::npos);
#endif
}

TEST_CASE("run: --set refuses what a config file refuses, naming the option") {
  struct bad {
    std::string set, expect;
  };
  for (const auto& [set, expect] :
       std::vector<bad>{{"confine.presure=1", "--set confine.presure=1:1: unknown key 'confine.presure'"},
                        {"shear.stroke=-1", "shear.stroke must be positive"},
                        {"confine.pressure", "--set confine.pressure: expected KEY=VALUE"},
                        {"=3", "expected KEY=VALUE"},
                        {"label=\"a\nb\"", "a value on one line only"}}) {
    INFO(set);
    const result r = run({"run", "--set", set, "--output", in_scratch("never")});
    REQUIRE_STATUS(r, 1);
    CHECK(r.err.find(expect) != std::string::npos);
    CHECK(!fs::exists(in_scratch("never")));
  }
  const result both = run({"run", "--resume", scratch().string(), "--set", "shear.stroke=0.001"});
  REQUIRE_STATUS(both, 2);
}

TEST_CASE("run: a checkpoint's note keeps the --set overrides, so a resumed run rebuilds the same config") {
  tool::run_invocation in;
  in.specimen = "seg5-3";
  in.size = "quick";
  in.config_path = "x.toml";
  in.config_text = "[confine]\npressure = 70e3\n";
  in.overrides = {"confine.pressure=50e3", "shear.snapshot_strokes=[0, 0.001]"};
  const tool::run_invocation out = tool::decode_invocation(tool::encode(in), "note");
  CHECK(out.overrides == in.overrides);
  CHECK(out.config_text == in.config_text);
  const tool::run_config c = tool::config_of(out);
  CHECK(c.test.pressure == 50e3);  // the override after the file
  CHECK(c.test.snapshot_strokes == std::vector<real>{0, 0.001});
  CHECK(c.test.specimen.layers.size() == 2);
}

TEST_CASE(
    "tools/update-readme-results.sh puts results.md between the README's markers and copies the figures") {
  const fs::path root = in_scratch("readme"), folder = in_scratch("readme-results");
  fs::create_directories(root / "docs" / "figures");
  fs::create_directories(folder);
  std::ofstream(root / "README.md")
      << "# x\n\nbefore\n<!-- results:begin -->\nold line\n<!-- results:end -->\nafter\n";
  std::ofstream(folder / "results.md")
      << "Made by granulartriax `0.1.0` at commit `abc`, size `quick`.\n| a | b |\n";
  for (const char* png : {"load_response.png", "confinement_pressure.png", "strain_slices.png"})
    std::ofstream(folder / png) << "\x89PNG " << png;
  const std::string script = std::string(GRANULARTRIAX_SOURCE_DIR) + "/tools/update-readme-results.sh";
  const std::vector<std::string> args{script, folder.string(), (root / "README.md").string()};
  REQUIRE_STATUS(run_program("bash", args), 0);
  const std::string expected =
      "# x\n\nbefore\n<!-- results:begin -->\nMade by granulartriax `0.1.0` at commit `abc`, "
      "size `quick`.\n| a | b |\n<!-- results:end -->\nafter\n";
  CHECK(read_text((root / "README.md").string()) == expected);
  CHECK(read_text((root / "docs/figures/strain_slices.png").string()) == "\x89PNG strain_slices.png");
  REQUIRE_STATUS(run_program("bash", args), 0);  // again: the same README
  CHECK(read_text((root / "README.md").string()) == expected);
  std::ofstream(root / "README.md") << "no markers\n";
  const result r = run_program("bash", args);
  REQUIRE_STATUS(r, 1);
  CHECK(r.err.find("needs one line '<!-- results:begin -->'") != std::string::npos);
  CHECK(read_text((root / "README.md").string()) == "no markers\n");
}
