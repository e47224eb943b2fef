// SPDX-License-Identifier: MIT
// Where the wall time of a simulation's steps goes, phase by phase: what a user needs to see to
// know whether contacts, bonds, confinement or the neighbour list is worth tuning.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

namespace granulartriax::simulation {

/// Wall time of the steps [s], summed by phase since the simulation was made (or since
/// simulation::reset_profile()). Measured with std::chrono::steady_clock around each phase of
/// simulation::step(): six clock reads per step, one per force hook plus one before them, and
/// in the contacts phase four per thread plus three per chunk of its block (1,024 particles);
/// none inside a loop over particles.
struct step_profile {
  /// One force hook (bonds, confinement, platen ties, ...) and the time it took.
  struct hook_time {
    std::string name;
    double seconds = 0;
  };

  /// One thread of the contacts phase, summed over the steps [s]: its pair and wall kernels over
  /// its block of rows, with the loads, second half kick and fault scan of the particles only it
  /// adds to (finished as the pair kernel passes them); its wait at the barrier until every
  /// thread's kernels are done (on one thread only the two clock reads around the barrier that
  /// is not there); and then the same for its block's particles that other threads add to. A
  /// thread that waits long beside one that hardly waits has the lighter block: its rows hold
  /// fewer contacts (the store's order decides; spatial_sort).
  struct thread_time {
    double kernels = 0;
    double waiting = 0;
    double finishing = 0;
  };

  std::size_t steps = 0;
  /// Steps whose half kick and drift the step before did, in its forces pass (simulation::run()).
  std::size_t drifted_ahead = 0;
  double integrate = 0;              ///< both half kicks, the drift and moving the walls [s]
  double neighbours = 0;             ///< the rebuild check, rebuilds and re-sorts of the neighbour list, and
                                     ///< the preparation after particles or walls were added [s]
  double contacts = 0;               ///< gravity, particle-particle and particle-wall contacts [s]
  double checks = 0;                 ///< fault checks (overlap, finiteness, domain, speed) [s]
  double observers = 0;              ///< observers (records, snapshots, user code) [s]
  std::vector<hook_time> hooks;      ///< each force hook, in the order they were added [s]
  std::vector<thread_time> threads;  ///< each thread of the contacts phase, by thread number [s]

  [[nodiscard]] double hook_seconds() const {
    double s = 0;
    for (const auto& h : hooks) s += h.seconds;
    return s;
  }
  /// The threads that ran kernels in these steps (an entry of `threads` stays 0 for a thread
  /// number the steps did not use: the thread count fell, or the team was smaller than asked).
  [[nodiscard]] std::size_t active_threads() const {
    std::size_t n = 0;
    for (const auto& t : threads) n += t.kernels > 0 ? 1 : 0;
    return n;
  }
  /// The slowest thread's kernel time over the mean of the active threads' kernel times: 1 when
  /// the blocks are balanced, nearly the thread count when one thread has all the contacts; 0
  /// before any step.
  [[nodiscard]] double kernel_imbalance() const {
    double most = 0, sum = 0;
    for (const auto& t : threads) {
      most = t.kernels > most ? t.kernels : most;
      sum += t.kernels;
    }
    return sum > 0 ? most * static_cast<double>(active_threads()) / sum : 0;
  }
  [[nodiscard]] double total() const {
    return integrate + neighbours + contacts + checks + observers + hook_seconds();
  }

  /// This profile minus an earlier one of the same simulation (hooks added since count whole).
  [[nodiscard]] step_profile since(const step_profile& earlier) const {
    step_profile d = *this;
    d.steps -= earlier.steps;
    d.drifted_ahead -= earlier.drifted_ahead;
    d.integrate -= earlier.integrate;
    d.neighbours -= earlier.neighbours;
    d.contacts -= earlier.contacts;
    d.checks -= earlier.checks;
    d.observers -= earlier.observers;
    for (std::size_t k = 0; k < earlier.hooks.size() && k < d.hooks.size(); ++k)
      d.hooks[k].seconds -= earlier.hooks[k].seconds;
    for (std::size_t t = 0; t < earlier.threads.size() && t < d.threads.size(); ++t) {
      d.threads[t].kernels -= earlier.threads[t].kernels;
      d.threads[t].waiting -= earlier.threads[t].waiting;
      d.threads[t].finishing -= earlier.threads[t].finishing;
    }
    return d;
  }
};

/// Seconds from a to b.
inline double seconds_between(std::chrono::steady_clock::time_point a,
                              std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace granulartriax::simulation
