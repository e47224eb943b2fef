# SPDX-License-Identifier: MIT
# cmake -DSOURCE=<checkout> -DOUT=<header> -P source_commit.cmake
# Writes the commit the tool is built from into <header> (rewritten only when it changes, so
# only the one file that includes it recompiles): `git describe --always --dirty`, "unknown"
# outside a git checkout. Run at every build, so a commit without a reconfigure still shows.
find_package(Git QUIET)
set(commit "unknown")
if(GIT_EXECUTABLE)
  execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE}" describe --always --dirty --abbrev=12
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(rc EQUAL 0 AND out)
    set(commit "${out}")
  endif()
endif()
set(text "// The commit the tool was built from; generated at build time by cmake/source_commit.cmake.\n#define GRANULARTRIAX_SOURCE_COMMIT \"${commit}\"\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
  if(old STREQUAL text)
    return()
  endif()
endif()
file(WRITE "${OUT}" "${text}")
