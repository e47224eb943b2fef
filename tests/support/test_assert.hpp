// SPDX-License-Identifier: MIT
// Force-included into every test: GRANULARTRIAX_ASSERT throws, so tests can check preconditions.
#pragma once

#include <stdexcept>
#include <string>

namespace granulartriax::test {
/// Thrown by GRANULARTRIAX_ASSERT in the test build.
struct assertion_failure : std::logic_error {
  using std::logic_error::logic_error;
};
}  // namespace granulartriax::test

#define GRANULARTRIAX_ASSERT(cond, msg)                                                                      \
  ((cond) ? (void)0 : throw ::granulartriax::test::assertion_failure(std::string(#cond) + ": " + (msg)))
