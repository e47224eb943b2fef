# SPDX-License-Identifier: MIT
# The test suite: unit/ (one file per header), numeric/ (against analytic and published values),
# oracle/ (against brute force), reliability/ (checkpoints, restarts, faults), regression/ (one file per bug), package/ (packaging tests).
find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Catch2's main once, with GRANULARTRIAX_ASSERT turned into a throw so preconditions are testable.
add_library(granulartriax_test_main OBJECT support/catch_main.cpp)
target_link_libraries(granulartriax_test_main PUBLIC granulartriax Catch2::Catch2 granulartriax_project_flags)
target_include_directories(granulartriax_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_options(granulartriax_test_main PUBLIC
  -include ${CMAKE_CURRENT_SOURCE_DIR}/support/test_assert.hpp)

# One executable per folder of test files; each TEST_CASE becomes a ctest test. `-w NoTests`: a
# ctest test whose name matches no TEST_CASE fails instead of passing with nothing run (ctest cuts
# a name at each ';' into two that match nothing; a '[' in a name, which CMake's lists group up to
# the next ']', swallows the names that follow it into one). COST: ctest -j starts the costlier
# tests first (a fresh build has no timings of its own yet), so that a long one runs beside the
# short ones instead of after them.
function(granulartriax_add_test_folder folder)
  cmake_parse_arguments(ARG "" "LABEL;COST" "LIBRARIES" ${ARGN})
  if(NOT ARG_COST)
    set(ARG_COST 0)
  endif()
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp")
  if(NOT sources)
    return()
  endif()
  string(REPLACE "/" "_" name "test_${folder}")
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE granulartriax_test_main ${ARG_LIBRARIES})
  catch_discover_tests(${name} TEST_PREFIX "${folder}: " EXTRA_ARGS -w NoTests
                       PROPERTIES LABELS "${ARG_LABEL}" COST ${ARG_COST} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

file(GLOB unit_folders LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
foreach(folder IN LISTS unit_folders)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${folder})
    if(folder MATCHES "strain|analysis")
      if(GRANULARTRIAX_HAS_CGAL)
        granulartriax_add_test_folder(${folder} LABEL unit LIBRARIES granulartriax::strain)
      endif()
    else()
      granulartriax_add_test_folder(${folder} LABEL unit)
    endif()
  endif()
endforeach()
# A test file compiled once more for this machine's widest vectors (-march=native, AVX-512
# here), with `ARGN` as further options: its own executable, its tests prefixed "<prefix>: ".
# -Wno-maybe-uninitialized: GCC 12 warns inside its own avx512fintrin.h (_mm512_undefined_pd,
# GCC bug 105593), not in our code.
function(granulartriax_add_native_test name source prefix)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE granulartriax_test_main)
  target_compile_options(${name} PRIVATE -march=native -Wno-maybe-uninitialized ${ARGN})
  catch_discover_tests(${name} TEST_PREFIX "${prefix}: " EXTRA_ARGS -w NoTests PROPERTIES LABELS "unit"
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()
# The lane kernels once more, compiled for this machine's widest vectors (8 lanes, the load
# lines in one vector), which the builds above (SSE2, 2 lanes) do not reach. Multiply-adds are
# not contracted, so the lanes must still give the scalar kernel's results bit for bit.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-march=native" GRANULARTRIAX_HAS_MARCH_NATIVE)
if(GRANULARTRIAX_HAS_MARCH_NATIVE AND NOT GRANULARTRIAX_NATIVE)
  granulartriax_add_native_test(test_unit_contact_native unit/contact/test_pair_kernel_lanes.cpp
                                "unit/contact (native)" -ffp-contract=off)
  target_compile_definitions(test_unit_contact_native PRIVATE GRANULARTRIAX_TEST_NO_CONTRACTION)
  # The slip rules on 8 lanes against their scalar form.
  granulartriax_add_native_test(test_unit_contact_slip_native unit/contact/test_slip_rules.cpp
                                "unit/contact slip rules (native)" -ffp-contract=off)
  target_compile_definitions(test_unit_contact_slip_native PRIVATE GRANULARTRIAX_TEST_NO_CONTRACTION)
  # The lane helpers of core/ too (largest_norm2 on 8 lanes, as the main job runs it).
  granulartriax_add_native_test(test_unit_core_native unit/core/test_lanes.cpp "unit/core (native)" -ffp-contract=off)
  target_compile_definitions(test_unit_core_native PRIVATE GRANULARTRIAX_TEST_NO_CONTRACTION)
endif()
# And as the main job compiles them (-O3, multiply-adds contracted): the lanes then differ from
# the scalar law by rounding, but the vector distance test (AVX-512) must still give the bits of
# the test one entry at a time, which the store-view case compares. Not under the sanitizers:
# their instrumentation changes which products the compiler fuses where the kernels are inlined,
# and then the array and the store view differ in the wall kernels too (seen with asan).
# -Wno-uninitialized: at -O3 GCC 12 can also give the warning above as certain (the undefined
# upper half of _mm512_castpd256_pd512, in avx512fintrin.h).
if(GRANULARTRIAX_HAS_MARCH_NATIVE AND NOT GRANULARTRIAX_NATIVE AND NOT GRANULARTRIAX_SANITIZE)
  granulartriax_add_native_test(test_unit_contact_native_fma unit/contact/test_pair_kernel_lanes.cpp
                                "unit/contact (native, fma)" -O3 -Wno-uninitialized)
  # run() against step() as the main job compiles them: with fused multiply-adds, the drift a
  # step does ahead must take each particle in the same lane group as the drift pass does.
  granulartriax_add_native_test(test_unit_simulation_native_fma unit/simulation/test_run_ahead.cpp
                                "unit/simulation (native, fma)" -O3 -Wno-uninitialized)
endif()
granulartriax_add_test_folder(numeric LABEL numeric)
# Reference tables made by other codes (tests/numeric/data/README.md says which and how).
target_compile_definitions(test_numeric PRIVATE GRANULARTRIAX_NUMERIC_DATA="${CMAKE_CURRENT_SOURCE_DIR}/numeric/data")
# Long runs (seconds to a minute each in a release build): not repeated under the sanitizers.
granulartriax_add_test_folder(numeric/slow LABEL slow)
granulartriax_add_test_folder(oracle LABEL oracle)
# Checkpoints, restarts and faults: small runs, also under the sanitizers, where the triaxial test
# interrupted in every stage takes about 10 minutes (14 s in the test preset) and so starts first.
granulartriax_add_test_folder(reliability LABEL reliability COST 1000)
# The checkpoint payloads of fuzz/corpus/checkpoint (seeds and the fuzzer's findings) are replayed.
target_compile_definitions(test_reliability PRIVATE GRANULARTRIAX_FUZZ_CORPUS="${PROJECT_SOURCE_DIR}/fuzz/corpus")
# The long ones (other confinement models, checkpoints between stages, the soak): not under the
# sanitizers, like numeric/slow.
granulartriax_add_test_folder(reliability/slow LABEL slow)
granulartriax_add_test_folder(regression LABEL regression)
if(GRANULARTRIAX_HAS_CGAL)
  granulartriax_add_test_folder(numeric/strain LABEL numeric LIBRARIES granulartriax::strain)
endif()

if(TARGET granulartriax_tool)
  add_subdirectory(tools)
endif()
if(GRANULARTRIAX_PACKAGE_TESTS)
  add_subdirectory(package)
endif()
