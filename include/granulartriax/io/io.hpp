// SPDX-License-Identifier: MIT
// Umbrella of the io module: snapshot and contact CSV, VTU for ParaView, LIGGGHTS/LAMMPS dumps (particles,
// and contacts of compute pair/gran/local).
#pragma once

// IWYU pragma: begin_exports
#include <granulartriax/io/contact_csv.hpp>
#include <granulartriax/io/liggghts_contact_dump.hpp>
#include <granulartriax/io/liggghts_dump.hpp>
#include <granulartriax/io/quad_mesh_vtu.hpp>
#include <granulartriax/io/snapshot_csv.hpp>
#include <granulartriax/io/vtu.hpp>
// IWYU pragma: end_exports
