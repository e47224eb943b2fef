// SPDX-License-Identifier: MIT
// The triaxial module: specimen builders, settling, the staged protocol and its recorder.
#pragma once

#include <granulartriax/triaxial/cylinder_fill.hpp>
#include <granulartriax/triaxial/recorder.hpp>
#include <granulartriax/triaxial/settle.hpp>
#include <granulartriax/triaxial/specimen.hpp>
#include <granulartriax/triaxial/triaxial_protocol.hpp>
