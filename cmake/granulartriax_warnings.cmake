# SPDX-License-Identifier: MIT
# Flags for the project's own executables (tests, examples, tools, benchmarks): never exported.
add_library(granulartriax_project_flags INTERFACE)
target_compile_options(granulartriax_project_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wconversion -Wno-sign-conversion $<$<BOOL:${GRANULARTRIAX_WERROR}>:-Werror>)
if(GRANULARTRIAX_NATIVE)
  target_compile_options(granulartriax_project_flags INTERFACE -march=native)
  # GCC 12's AVX-512 intrinsics start from _mm512_undefined_pd(), which its flow analysis reports
  # as "may be used uninitialized" wherever a lane square root (core/lanes.hpp) is inlined
  # (GCC bug 105593, fixed in GCC 12.3).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 12.3)
    target_compile_options(granulartriax_project_flags INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()
if(GRANULARTRIAX_SANITIZE)
  target_compile_options(granulartriax_project_flags INTERFACE
    -fsanitize=${GRANULARTRIAX_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(granulartriax_project_flags INTERFACE -fsanitize=${GRANULARTRIAX_SANITIZE})
  # GCC 12's flow analysis misfires under the sanitizers' instrumentation (false maybe-uninitialized
  # reports inside libstdc++'s <regex> and <functional>, which Catch2 includes).
  target_compile_options(granulartriax_project_flags INTERFACE -Wno-maybe-uninitialized)
endif()
if(GRANULARTRIAX_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  target_link_libraries(granulartriax_project_flags INTERFACE OpenMP::OpenMP_CXX)
endif()
