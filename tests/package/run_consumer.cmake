# SPDX-License-Identifier: MIT
# Configures, builds and runs a consumer project against an install prefix.
#   -DSOURCE -DBINARY -DPREFIX -DGENERATOR -DCXX -DARGS=a|b|c -DRUN=<exe> -DEXPECT_FAIL=<text>
# With EXPECT_FAIL, the configure step must fail and its output must contain <text>.
string(REPLACE "|" ";" args "${ARGS}")
file(REMOVE_RECURSE "${BINARY}")
execute_process(COMMAND ${CMAKE_COMMAND} -S "${SOURCE}" -B "${BINARY}" -G "${GENERATOR}"
                        -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${PREFIX}
                        -DCMAKE_BUILD_TYPE=Release ${args}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(EXPECT_FAIL)
  if(rc EQUAL 0)
    message(FATAL_ERROR "configure was expected to fail but succeeded:\n${out}\n${err}")
  endif()
  string(FIND "${out}${err}" "${EXPECT_FAIL}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "configure failed without saying '${EXPECT_FAIL}':\n${out}\n${err}")
  endif()
  message(STATUS "configure failed as expected, saying '${EXPECT_FAIL}'")
  return()
endif()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configure failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${BINARY}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "build failed:\n${out}\n${err}")
endif()
execute_process(COMMAND "${BINARY}/${RUN}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${RUN} printed:\n${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${RUN} exited with ${rc}")
endif()
