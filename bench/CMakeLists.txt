# SPDX-License-Identifier: MIT
# Micro-benchmarks (opt-in: -DGRANULARTRIAX_BUILD_BENCH=ON, or the `bench` preset).
find_package(benchmark REQUIRED)
add_executable(granulartriax_bench granulartriax_bench.cpp)
target_link_libraries(granulartriax_bench PRIVATE granulartriax granulartriax_project_flags benchmark::benchmark)
if(GRANULARTRIAX_INSTALL)
  install(TARGETS granulartriax_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
# `cmake --workflow --preset bench` builds this target: it runs the benchmarks and keeps a CSV.
add_custom_target(run_bench
  COMMAND granulartriax_bench --benchmark_out=${PROJECT_BINARY_DIR}/bench.csv --benchmark_out_format=csv
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR} USES_TERMINAL
  COMMENT "Running granulartriax_bench (packings are made once and cached in ${PROJECT_BINARY_DIR})")
