// SPDX-License-Identifier: MIT
// Umbrella of the strain component: Delaunay constant-strain tetrahedra and Green strain (CGAL).
#pragma once

#ifndef GRANULARTRIAX_HAS_CGAL
#error "granulartriax/strain needs CGAL: link granulartriax::strain"
#endif

// IWYU pragma: begin_exports
#include <granulartriax/strain/aspect_ratio.hpp>
#include <granulartriax/strain/compute_strain.hpp>
#include <granulartriax/strain/concepts.hpp>
#include <granulartriax/strain/delaunay_mesh.hpp>
#include <granulartriax/strain/element_average.hpp>
#include <granulartriax/strain/gradient_average.hpp>
#include <granulartriax/strain/green_strain.hpp>
#include <granulartriax/strain/particle_strain.hpp>
#include <granulartriax/strain/slice.hpp>
// IWYU pragma: end_exports
