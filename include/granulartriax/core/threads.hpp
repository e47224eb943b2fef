// SPDX-License-Identifier: MIT
// Which thread of an OpenMP team is running, and the team's size, with or without OpenMP.
#pragma once

#ifdef _OPENMP
#include <omp.h>
#endif

namespace granulartriax {

/// The calling thread's number in its team and the team's size: (0, 1) outside a parallel
/// region, or in a build without OpenMP. Work split into k parts gives part p to thread
/// p mod size, so that a team smaller than asked still does every part.
struct team_place {
  int thread = 0, size = 1;
};
[[nodiscard]] inline team_place this_team_place() {
#ifdef _OPENMP
  return {omp_get_thread_num(), omp_get_num_threads()};
#else
  return {};
#endif
}

}  // namespace granulartriax
