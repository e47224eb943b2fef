// SPDX-License-Identifier: MIT
// What a finished test leaves beside its record so that a reader can tell what made it: the
// tool's version and commit, the settings as the test ran them, and what it measured
// (run_summary.toml). `granulartriax report` reads it back for its results table.
#pragma once

#include "checkpointing.hpp"
#include "run_config.hpp"

#include <granulartriax/triaxial/parameters.hpp>

#include <toml++/toml.h>

#include <filesystem>
#include <optional>
#include <string>

namespace granulartriax::tool {

/// The commit the tool was built from (`git describe --always --dirty`), "unknown" when it was
/// built outside a git checkout.
const char* source_commit();

/// The name of the file write_run_summary() writes into a test's folder.
inline constexpr const char* run_summary_file = "run_summary.toml";

/// Writes FOLDER/run_summary.toml: [provenance] (version, commit, preset, size, config file,
/// threads), [result] (the summary and the last record row, SI units) and [settings] (every
/// config key as the test ran it, the output folder aside, so that two runs of one config in two
/// folders write the same file); `last_stage` is the last stage the run did (`run --until`).
/// Throws io_error when it cannot be written.
void write_run_summary(const std::string& folder, const run_config& c, const run_invocation& invocation,
                       const triaxial::triaxial_summary& s, const triaxial::record_row& last,
                       triaxial::stage last_stage = triaxial::stage::shear);

/// The [settings] section of run_summary.toml for `c`: every config key as the test runs it,
/// the output folder aside.
[[nodiscard]] std::string settings_text(const run_config& c);

/// The stage a run can stop after by its name (consolidate, membrane, confine, shear: what
/// `--until` and run_summary.toml's last_stage hold); nothing for any other name.
[[nodiscard]] std::optional<triaxial::stage> stage_of_name(const std::string& name);

/// A run that finished earlier, as its run_summary.toml has it.
struct finished_run {
  triaxial::stage last_stage = triaxial::stage::shear;  ///< shear when the whole test ran
  triaxial::triaxial_summary summary;
  triaxial::record_row last;  ///< stroke, deviatoric stress and volumetric strain at the end
};

/// The run FOLDER/run_summary.toml records when it ran with the settings of `c` (the same
/// [settings] text), nothing otherwise (no file, other settings, a file that does not parse).
[[nodiscard]] std::optional<finished_run> read_finished_run(const std::string& folder, const run_config& c);

/// A run_summary.toml, read.
struct run_summary {
  toml::table table;

  [[nodiscard]] std::optional<real> result(const char* key) const {
    return table["result"][key].value<double>();
  }
  /// A setting as TOML text ("" when absent).
  [[nodiscard]] std::string setting(const std::string& key) const {
    const toml::node* n =
        table["settings"].as_table() ? table["settings"].as_table()->at_path(key).node() : nullptr;
    if (!n) return "";
    if (n->is_string()) return *n->value<std::string>();
    if (n->is_integer()) return std::to_string(*n->value<long long>());
    if (n->is_floating_point()) return detail::show_real(*n->value<double>());
    return "?";
  }
  [[nodiscard]] std::string provenance(const char* key) const {
    return table["provenance"][key].value_or(std::string());
  }
};

/// FOLDER/run_summary.toml read, nothing when there is none. Throws io_error naming the file and
/// line when it does not parse.
[[nodiscard]] std::optional<run_summary> read_run_summary(const std::filesystem::path& folder);

}  // namespace granulartriax::tool
