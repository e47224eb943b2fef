// SPDX-License-Identifier: MIT
// stage_clock: times one stage of the triaxial protocol, wall time and steps by phase, from its
// construction to its destruction (an exception included).
#pragma once

#include <granulartriax/simulation/step_profile.hpp>
#include <granulartriax/triaxial/parameters.hpp>
#include <granulartriax/triaxial/recorder.hpp>

#include <chrono>
#include <exception>
#include <utility>
#include <vector>

namespace granulartriax::triaxial {

/// Appends the stage_timing of a stage to `out` when it goes out of scope; `completed` is false
/// when an exception ends the stage.
template <class Sim>
class stage_clock {
public:
  stage_clock(std::vector<stage_timing>& out, const Sim& sim, stage at)
      : m_out(out), m_sim(sim), m_at(at), m_start(std::chrono::steady_clock::now()), m_profile(sim.profile()),
        m_exceptions(std::uncaught_exceptions()) {}
  stage_clock(const stage_clock&) = delete;
  stage_clock& operator=(const stage_clock&) = delete;
  ~stage_clock() {
    try {
      stage_timing st;
      st.at = m_at;
      st.wall_seconds = granulartriax::simulation::seconds_between(m_start, std::chrono::steady_clock::now());
      st.particles = m_sim.particles().size();
      st.steps = m_sim.profile().since(m_profile);
      st.completed = std::uncaught_exceptions() == m_exceptions;
      m_out.push_back(std::move(st));
    } catch (...) {  // timing is a report: never let it replace the error that ends a stage
    }
  }

private:
  std::vector<stage_timing>& m_out;
  const Sim& m_sim;
  stage m_at;
  std::chrono::steady_clock::time_point m_start;
  granulartriax::simulation::step_profile m_profile;
  int m_exceptions;
};

}  // namespace granulartriax::triaxial
