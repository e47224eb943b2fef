// SPDX-License-Identifier: MIT
// Whether a lane form and its scalar form must agree bit for bit in this build.
#pragma once

namespace granulartriax::test {

/// True without fused multiply-adds (the test preset): each lane then performs the scalar form's
/// IEEE operations and the results are equal bit for bit. With -march=native the compiler
/// contracts different multiply-adds in the two forms, and they agree only to rounding.
/// GRANULARTRIAX_TEST_NO_CONTRACTION: built with -ffp-contract=off, so no multiply-add is fused
/// even where the target has them (the native build of the lane test).
#if defined(__FMA__) && !defined(GRANULARTRIAX_TEST_NO_CONTRACTION)
inline constexpr bool bitwise = false;
#else
inline constexpr bool bitwise = true;
#endif

}  // namespace granulartriax::test
