// SPDX-License-Identifier: MIT
// stage_warnings: the simulation's warnings into the triaxial summary as a stage ends.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

namespace granulartriax::triaxial {

/// Collects the simulation's warnings (a coarse time step) into `out`, each once, when it goes out
/// of scope, normally or by an exception: the tool runs the stages one by one, then prints the
/// summary's warnings.
template <class Sim>
class stage_warnings {
public:
  stage_warnings(std::vector<std::string>& out, const Sim& sim) : m_out(out), m_sim(sim) {}
  stage_warnings(const stage_warnings&) = delete;
  stage_warnings& operator=(const stage_warnings&) = delete;
  ~stage_warnings() {
    try {
      for (const auto& w : m_sim.warnings())
        if (std::find(m_out.begin(), m_out.end(), w) == m_out.end()) m_out.push_back(w);
    } catch (...) {  // as stage_clock: a report never replaces the error that ends a stage
    }
  }

private:
  std::vector<std::string>& m_out;
  const Sim& m_sim;
};

}  // namespace granulartriax::triaxial
