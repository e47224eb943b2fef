# SPDX-License-Identifier: MIT
# cmake -DBUILD=<build dir> -DPREFIX=<prefix> -P install_prefix.cmake: a fresh, real install.
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${BUILD}" --prefix "${PREFIX}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
foreach(f share/cmake/granulartriax/granulartriaxConfig.cmake
          share/cmake/granulartriax/granulartriaxConfigVersion.cmake
          share/cmake/granulartriax/granulartriaxTargets.cmake
          include/granulartriax/granulartriax.hpp include/granulartriax/core/version.hpp)
  if(NOT EXISTS "${PREFIX}/${f}")
    message(FATAL_ERROR "the install lacks ${f}")
  endif()
endforeach()
