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

# strain_bench: the whole per-particle strain pipeline against CGAL's bare Delaunay_triangulation_3
# (issue 6). Needs CGAL. The bench preset builds it (run_bench depends on it) but does not run it:
# `cmake --build build/bench --target run_strain_bench` runs it (N = 20,000, 200,000, 1,000,000;
# about five minutes) and keeps a CSV.
if(GRANULARTRIAX_HAS_CGAL)
  add_executable(strain_bench strain_bench.cpp)
  target_link_libraries(strain_bench PRIVATE granulartriax granulartriax::strain granulartriax_project_flags
                        benchmark::benchmark)
  add_dependencies(run_bench strain_bench)
  add_custom_target(run_strain_bench
    COMMAND strain_bench --benchmark_out=${PROJECT_BINARY_DIR}/strain_bench.csv --benchmark_out_format=csv
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR} USES_TERMINAL
    COMMENT "Running strain_bench (the snapshot CSVs are made once and cached in ${PROJECT_BINARY_DIR})")
endif()
