// SPDX-License-Identifier: MIT
// The whole library (without the optional strain component, which needs CGAL:
// include <granulartriax/strain/strain.hpp> and link granulartriax::strain for it).
#pragma once

// IWYU pragma: begin_exports
#include <granulartriax/analysis/analysis.hpp>
#include <granulartriax/bond/bond.hpp>
#include <granulartriax/confinement/confinement.hpp>
#include <granulartriax/contact/contact.hpp>
#include <granulartriax/core/core.hpp>
#include <granulartriax/geometry/geometry.hpp>
#include <granulartriax/integrate/integrate.hpp>
#include <granulartriax/io/io.hpp>
#include <granulartriax/material/material.hpp>
#include <granulartriax/membrane/membrane.hpp>
#include <granulartriax/neighbour/neighbour.hpp>
#include <granulartriax/simulation/simulation.hpp>
#include <granulartriax/storage/storage.hpp>
#include <granulartriax/triaxial/triaxial.hpp>
// IWYU pragma: end_exports
