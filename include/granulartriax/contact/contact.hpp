// SPDX-License-Identifier: MIT
// Umbrella of the contact module.
#pragma once

// IWYU pragma: begin_exports
#include <granulartriax/contact/concepts.hpp>
#include <granulartriax/contact/contact_batch.hpp>
#include <granulartriax/contact/contact_lanes.hpp>
#include <granulartriax/contact/contact_model.hpp>
#include <granulartriax/contact/contact_state.hpp>
#include <granulartriax/contact/damping/restitution_damping.hpp>
#include <granulartriax/contact/normal/hertz.hpp>
#include <granulartriax/contact/normal_force_measure.hpp>
#include <granulartriax/contact/pair_history.hpp>
#include <granulartriax/contact/rolling/constant_torque.hpp>
#include <granulartriax/contact/tangential/mindlin_no_slip.hpp>
#include <granulartriax/contact/tangential/slip_rules.hpp>
// IWYU pragma: end_exports
