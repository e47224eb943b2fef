# SPDX-License-Identifier: MIT
# libFuzzer targets, one per reader a user can reach (see docs/fuzzing.md). Needs clang++ and
# Debian's libFuzzer (libclang-rt-14-dev, from tools/install-debian-deps.sh); configure with the
# `fuzz` preset, then run them all for a bounded time with the `fuzz_run` target or fuzz/run.sh.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GRANULARTRIAX_BUILD_FUZZ needs clang++ (libFuzzer); configure with the `fuzz` preset "
                      "or -DCMAKE_CXX_COMPILER=clang++ (compiler found: ${CMAKE_CXX_COMPILER_ID})")
endif()
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer,address,undefined")
check_cxx_source_compiles([=[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
]=] GRANULARTRIAX_HAS_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
if(NOT GRANULARTRIAX_HAS_LIBFUZZER)
  message(FATAL_ERROR "clang++ cannot link -fsanitize=fuzzer,address,undefined: install libFuzzer "
                      "(Debian 12: libclang-rt-14-dev; bash tools/install-debian-deps.sh)")
endif()

set(GRANULARTRIAX_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
set(GRANULARTRIAX_FUZZ_TARGETS snapshot_csv contact_csv liggghts_dump liggghts_contact_dump checkpoint)
find_package(CLI11 2 CONFIG QUIET)
find_package(tomlplusplus 3 CONFIG QUIET)
if(CLI11_FOUND AND tomlplusplus_FOUND)
  list(APPEND GRANULARTRIAX_FUZZ_TARGETS run_config)
else()
  message(STATUS "granulartriax fuzz: CLI11 or toml++ not found, fuzz_run_config is left out")
endif()

foreach(reader IN LISTS GRANULARTRIAX_FUZZ_TARGETS)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_link_libraries(fuzz_${reader} PRIVATE granulartriax)
  target_compile_options(fuzz_${reader} PRIVATE ${GRANULARTRIAX_FUZZ_FLAGS} -Wall -Wextra)
  target_link_options(fuzz_${reader} PRIVATE ${GRANULARTRIAX_FUZZ_FLAGS})
endforeach()
if(TARGET fuzz_run_config)
  # toml++ header-only (not Debian's shared library), so that its parser is instrumented too.
  target_include_directories(fuzz_run_config PRIVATE ${PROJECT_SOURCE_DIR}/tools)
  target_compile_definitions(fuzz_run_config PRIVATE TOML_HEADER_ONLY=1)
  target_link_libraries(fuzz_run_config PRIVATE CLI11::CLI11)
endif()

set(GRANULARTRIAX_FUZZ_SECONDS 30 CACHE STRING "Seconds per target of the fuzz_run target")
list(TRANSFORM GRANULARTRIAX_FUZZ_TARGETS PREPEND fuzz_ OUTPUT_VARIABLE _gt_fuzz_exes)
add_custom_target(fuzz_run
  COMMAND ${CMAKE_COMMAND} -E env GRANULARTRIAX_FUZZ_BIN=${CMAKE_CURRENT_BINARY_DIR}
          bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${GRANULARTRIAX_FUZZ_SECONDS}
  DEPENDS ${_gt_fuzz_exes}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  USES_TERMINAL
  COMMENT "Fuzzing each reader for ${GRANULARTRIAX_FUZZ_SECONDS} s")
