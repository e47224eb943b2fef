// SPDX-License-Identifier: MIT
// Umbrella of the analysis module: membrane pressure and force balance, statistics, packing fraction,
// micromechanics (average stress, fabric, coordination), strength (Mohr–Coulomb, E50, dilatancy).
// (The strain slice needs CGAL and lives in the strain component: <granulartriax/strain/slice.hpp>.)
#pragma once

// IWYU pragma: begin_exports
#include <granulartriax/analysis/force_balance.hpp>
#include <granulartriax/analysis/membrane_contacts.hpp>
#include <granulartriax/analysis/membrane_pressure.hpp>
#include <granulartriax/analysis/micromechanics.hpp>
#include <granulartriax/analysis/packing_fraction.hpp>
#include <granulartriax/analysis/sample_statistics.hpp>
#include <granulartriax/analysis/species_histogram.hpp>
#include <granulartriax/analysis/specimen_axis.hpp>
#include <granulartriax/analysis/strength_envelope.hpp>
#include <granulartriax/analysis/tensor_component.hpp>
// IWYU pragma: end_exports
