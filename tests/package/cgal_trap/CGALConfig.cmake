# A trap: a plain find_package(granulartriax) must never read this file.
message(FATAL_ERROR "granulartriax looked for CGAL although the strain component was not requested")
