// SPDX-License-Identifier: MIT
// Green-Lagrange strain E = 1/2 (F^T F - I) of a deformation gradient F (paper eq. 9).
#pragma once

#include <granulartriax/core/types.hpp>

namespace granulartriax::strain {

/// Green-Lagrange strain [-] of the deformation gradient `f` [-]: E = 1/2 (F^T F - I), which in
/// displacement gradients is E_ij = 1/2 (u_i,j + u_j,i + u_k,i u_k,j) (paper eq. 9). Referred to
/// the reference configuration; zero for any rigid rotation.
[[nodiscard]] inline mat3 green_strain(const mat3& f) { return 0.5 * (f.transpose() * f - mat3::Identity()); }

}  // namespace granulartriax::strain
