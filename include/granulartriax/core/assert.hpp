// SPDX-License-Identifier: MIT
// GRANULARTRIAX_ASSERT: hot-path preconditions, compiled out under NDEBUG unless the user
// defines the macro first (the test suite defines it to throw, so preconditions are tested).
#pragma once

#ifndef GRANULARTRIAX_ASSERT
#ifdef NDEBUG
#define GRANULARTRIAX_ASSERT(cond, msg) ((void)0)
#else
#include <cstdio>
#include <cstdlib>
#define GRANULARTRIAX_ASSERT(cond, msg)                                                                      \
  ((cond) ? (void)0                                                                                          \
          : (std::fprintf(stderr, "%s:%d: granulartriax assertion '%s' failed: %s\n", __FILE__, __LINE__,    \
                          #cond, msg),                                                                       \
             std::abort()))
#endif
#endif
