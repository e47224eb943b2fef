// SPDX-License-Identifier: MIT
// What a finished test leaves beside its record so that a reader can tell what made it: the
// tool's version and commit, the settings as the test ran them, and what it measured
// (run_summary.toml). `granulartriax report` reads it back for its results table.
#pragma once

#include "checkpointing.hpp"
#include "run_config.hpp"

#include <granulartriax/triaxial/parameters.hpp>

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
/// folders write the same file). Throws io_error when it cannot be written.
void write_run_summary(const std::string& folder, const run_config& c, const run_invocation& invocation,
                       const triaxial::triaxial_summary& s, const triaxial::record_row& last);

}  // namespace granulartriax::tool
