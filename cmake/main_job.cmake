# SPDX-License-Identifier: MIT
# The main job (`cmake --workflow --preset main`): the paper's five specimens at 100 kPa at the
# paper's size (docs/triaxial.md; the accelerations of docs/convergence.md), each poured with three
# seeds (the spread between realisations every published number is set against), then
# `granulartriax report` on them: confinement validation at every snapshot (§3.4), Green strain
# over the stroke (§4.2), Table 2, the realisations' means and spread, the paper's findings tested
# against that spread, and the figures. Everything lands in build/main/triaxial/. Run again after
# an interruption, `paper` resumes each run from its checkpoint (written every 5 minutes and on
# Ctrl-C) and skips the finished ones.
# Debian's python3 (with python3-matplotlib), not whatever python3 comes first on PATH.
find_program(GRANULARTRIAX_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GRANULARTRIAX_PYTHON)
  find_program(GRANULARTRIAX_PYTHON python3 REQUIRED)
endif()
# (A new name: a build folder configured when the main job was the quick size keeps that value of
# the old variable, GRANULARTRIAX_MAIN_SIZE, in its cache.)
set(GRANULARTRIAX_MAIN_JOB_SIZE paper CACHE STRING "Size of the main job's specimens: paper, or quick (a smoke test)")
set(GRANULARTRIAX_MAIN_JOB_SEEDS 1,2,3 CACHE STRING "The main job's seeds per specimen (paper --seeds)")
set(_gt_out ${PROJECT_BINARY_DIR}/triaxial)
set(_gt_tool $<TARGET_FILE:granulartriax_tool>)
add_custom_target(main_job
  COMMAND ${_gt_tool} paper --size ${GRANULARTRIAX_MAIN_JOB_SIZE} --seeds ${GRANULARTRIAX_MAIN_JOB_SEEDS} --output ${_gt_out} --jobs 2 --checkpoint-minutes 5
  COMMAND ${_gt_tool} report ${_gt_out} --python ${GRANULARTRIAX_PYTHON} --scripts ${PROJECT_SOURCE_DIR}/tools
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR} USES_TERMINAL VERBATIM
  COMMENT "Running the main job: the paper's five specimens (${GRANULARTRIAX_MAIN_JOB_SIZE}), figures, analyses")
add_dependencies(main_job granulartriax_tool)
