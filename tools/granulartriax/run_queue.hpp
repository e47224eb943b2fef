// SPDX-License-Identifier: MIT
// Many triaxial tests from one command (paper, study): every config checked and every folder
// accepted before any is claimed, each test resumed from its own checkpoint or skipped when it
// finished with the same settings, then a queue that `jobs` workers take tests from, and the
// summary of all of them.
#pragma once

#include "checkpointing.hpp"
#include "run_config.hpp"
#include "run_test.hpp"

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

namespace granulartriax::tool {

/// One test of a queue.
struct queued_run {
  run_config config;          ///< its label, output folder and threads set
  run_invocation invocation;  ///< what rebuilds the config (checkpoints and the folder record it)
  std::string name;           ///< what `--overwrite` starts anew, in messages ("mono3")
  std::string alone;          ///< how to run only this one anew, for a refused folder
  std::string rerun;          ///< the command that runs it when a signal stops the queue before it
};

/// How run_queue runs its tests.
struct queue_options {
  std::string output;  ///< the folder of summary.csv
  std::string who;     ///< the command, in messages: "this `paper` command"
  int jobs = 1;        ///< tests at once
  bool overwrite = false;
  std::string until = "shear";
  double checkpoint_minutes = 30;
  std::size_t checkpoint_steps = 0;
};

/// Runs `runs`: each goes on from its checkpoint of this very invocation, is skipped when its
/// run_summary.toml has it finished with the same settings, or starts in an empty folder (a
/// folder holding anything else is refused, naming it, before any folder is claimed); then
/// `jobs` workers take them in order. Prints each result to `out`, writes OUTPUT/summary.csv.
/// Throws `interrupted` on SIGINT/SIGTERM (every running test checkpointed), `error` when a test
/// failed (after the summary), and what the checks throw before anything runs.
std::vector<job_result> run_queue(const std::vector<queued_run>& runs, const queue_options& o,
                                  std::ostream& out);

}  // namespace granulartriax::tool
