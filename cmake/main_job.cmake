# SPDX-License-Identifier: MIT
# The main job (`cmake --workflow --preset main`): the paper's five specimens at 100 kPa in the
# `quick` size, their figures, and the paper's analyses on their snapshots. Everything lands in
# build/main/triaxial/.
# Debian's python3 (with python3-matplotlib), not whatever python3 comes first on PATH.
find_program(GRANULARTRIAX_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GRANULARTRIAX_PYTHON)
  find_program(GRANULARTRIAX_PYTHON python3 REQUIRED)
endif()
set(GRANULARTRIAX_MAIN_SIZE quick CACHE STRING "Size of the main job's specimens: quick or paper")
set(_gt_out ${PROJECT_BINARY_DIR}/triaxial)
set(_gt_tool $<TARGET_FILE:granulartriax_tool>)
set(_gt_analyses)
# Confinement validation (paper §3.4) at mid-stroke and strain (§4.2) over the whole stroke, on the
# mono-disperse 3 mm and 5 mm specimens and the 5 mm / 3 mm segregated one (those the paper analyses).
if(GRANULARTRIAX_MAIN_SIZE STREQUAL "quick")
  set(_gt_mid 02.50mm)
  set(_gt_end 05.00mm)
else()
  set(_gt_mid 05.00mm)
  set(_gt_end 10.00mm)
endif()
foreach(s mono3 mono5 seg5-3)
  list(APPEND _gt_analyses
    COMMAND ${_gt_tool} pressure --contacts ${_gt_out}/${s}/membrane_contacts_stroke_${_gt_mid}.csv
            --snapshot ${_gt_out}/${s}/particles_stroke_${_gt_mid}.csv --membrane-species 100
            --target-pressure 100000 --output ${_gt_out}/${s}/pressure_stroke_${_gt_mid}
    COMMAND ${_gt_tool} strain --reference ${_gt_out}/${s}/particles_stroke_00.00mm.csv
            --current ${_gt_out}/${s}/particles_stroke_${_gt_end}.csv --exclude-species 100
            --component zx --histogram ${_gt_out}/${s}/strain_zx_histogram.csv
            --slice ${_gt_out}/${s}/strain_zx_slice.csv --output ${_gt_out}/${s}/strain.csv)
endforeach()
add_custom_target(main_job
  COMMAND ${_gt_tool} paper --size ${GRANULARTRIAX_MAIN_SIZE} --output ${_gt_out} --jobs 2
  COMMAND ${GRANULARTRIAX_PYTHON} ${PROJECT_SOURCE_DIR}/tools/plot_triaxial.py ${_gt_out}
  ${_gt_analyses}
  COMMAND ${GRANULARTRIAX_PYTHON} ${PROJECT_SOURCE_DIR}/tools/plot_strain.py ${_gt_out}
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR} USES_TERMINAL VERBATIM
  COMMENT "Running the main job: the paper's five specimens (${GRANULARTRIAX_MAIN_SIZE}), figures, analyses")
add_dependencies(main_job granulartriax_tool)
