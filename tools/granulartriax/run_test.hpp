// SPDX-License-Identifier: MIT
// One triaxial test as the tool runs it (run, paper, study): from its config and checkpoint plan
// to its result, with the messages of a progress display, and how results are printed.
#pragma once

#include "checkpointing.hpp"
#include "progress_display.hpp"
#include "run_config.hpp"
#include "tool_support.hpp"

#include <granulartriax/io/checkpoint_file.hpp>
#include <granulartriax/triaxial/measurements.hpp>

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

namespace granulartriax::tool {

/// What one test gave, for the summary.
struct job_result {
  std::string label;
  bool ok = false;
  bool interrupted = false;  ///< stopped by a signal, its checkpoint written
  bool not_started = false;  ///< a signal came before it began
  std::string rerun;         ///< for one not started: the command that runs it
  std::string error;
  std::string output_dir;
  triaxial::triaxial_summary summary;
  double wall_seconds = 0;
  triaxial::record_row last;
  std::vector<triaxial::stage_timing> timings;          ///< what each stage took in this process
  triaxial::stage last_stage = triaxial::stage::shear;  ///< the last stage run (`--until`)
  bool finished_earlier = false;  ///< `paper`: run_summary.toml had it done with these settings
};

/// How often checkpoints are written, and the invocation they record.
struct checkpoint_plan {
  double minutes = 30;    ///< wall time between checkpoints (0: not by time)
  std::size_t steps = 0;  ///< steps between checkpoints (0: not by steps)
  run_invocation invocation;
  const io::good_checkpoint* resume = nullptr;  ///< continue from this one
};

/// One test with the protocol of its confinement: its stages up to `until`, checkpoints as
/// `plan` says, resumed from `plan.resume` if set; progress on `display` as job `job`. Never
/// throws: what went wrong is in the result.
job_result run_test(const run_config& c, progress_display& display, std::size_t job,
                    const checkpoint_plan& plan, triaxial::stage until);

/// Before any folder is made or claimed: the memory that `jobs` tests of this size need against
/// the machine's (memory_check.hpp), first, as a protocol sized beyond it may not be built; then
/// the protocol of `c`, built and let go: its checks of the parameters (the cross-key ones among
/// them). Throws what those throw.
void check_runnable(const run_config& c, std::size_t jobs = 1);

/// The message and exit status of runs stopped by a signal.
/// `until` the last stage a run goes to ("shear": the whole test, which the hints need not say).
[[noreturn]] void throw_interrupted(const std::vector<job_result>& results, const std::string& until);

/// The status column of summary.csv: ok, failed, or the stage a run stopped after (--until).
const char* status_text(const job_result& r);

/// A test's result as lines of text, with its stage breakdown.
void print_result(std::ostream& out, const job_result& r);

/// The --checkpoint-minutes and --checkpoint-steps options.
void add_checkpoint_options(CLI::App* app, double& minutes, std::size_t& steps);
/// The --until option.
void add_until_option(CLI::App* app, std::string& until);
/// The --set option.
void add_set_option(CLI::App* app, std::vector<std::string>& overrides);

}  // namespace granulartriax::tool
