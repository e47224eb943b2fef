// SPDX-License-Identifier: MIT
// The contact history of the pairs of a neighbour list, carried over the list's rebuilds pair by pair.
#pragma once

#include <granulartriax/core/assert.hpp>
#include <granulartriax/core/binary_stream.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/neighbour/concepts.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace granulartriax::contact {

/// The contact history of the pairs of a neighbour list: history_size() reals per entry of the
/// list, laid out as its entries and oriented from the row's particle i to its neighbour j (the
/// pair kernels read and update them through data()), in the contact law's units (Mindlin's
/// tangential spring: a displacement [m]). It keeps a copy of the rows (offsets,
/// neighbours) its values are laid out for: follow() finds each pair of a rebuilt list there,
/// whatever the list did with its own rows.
class pair_history {
public:
  pair_history() = default;
  /// \param history_size reals of history per pair (the contact law's history_size).
  explicit pair_history(std::size_t history_size) : m_history_size(history_size) {}

  [[nodiscard]] std::size_t history_size() const noexcept { return m_history_size; }
  /// The reals held: history_size() per entry of the rows followed last.
  [[nodiscard]] std::size_t size() const noexcept { return m_values.size(); }
  [[nodiscard]] real* data() noexcept { return m_values.data(); }
  [[nodiscard]] const real* data() const noexcept { return m_values.data(); }
  /// The values, entry k's at [k history_size(), (k + 1) history_size()): tests and hand-made
  /// lists fill them here.
  [[nodiscard]] std::vector<real>& values() noexcept { return m_values; }
  [[nodiscard]] const std::vector<real>& values() const noexcept { return m_values; }
  /// The rows the values are laid out for: row i is neighbours()[offsets()[i] .. offsets()[i+1]).
  [[nodiscard]] const std::vector<index_t>& offsets() const noexcept { return m_offsets; }
  [[nodiscard]] const std::vector<index_t>& neighbours() const noexcept { return m_neighbours; }

  /// Lays the values out for the rows of `list`, just built. A pair of the rows followed before
  /// keeps its values; stored the other way round (j's row holding i) they change sign, since
  /// the history is a relative displacement. A new pair starts at zero, and so does every pair
  /// when the rows followed before are for another number of particles (none: the first build).
  /// `new_to_old`, when not null, is the permutation the store went through since those rows
  /// (slot k now holds old slot new_to_old[k]), so that each pair is looked up by its old slots.
  template <neighbour::NeighbourList List>
  void follow(const List& list, const std::vector<index_t>* new_to_old = nullptr) {
    std::swap(m_old_values, m_values);
    const bool carry = m_offsets.size() == list.offsets.size() && m_history_size > 0;
    const std::size_t n = list.offsets.empty() ? 0 : list.offsets.size() - 1;
    m_values.assign(list.neighbours.size() * m_history_size, 0.0);
    if (carry) {
      for (std::size_t i = 0; i < n; ++i)
        for (index_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
          const index_t j = list.neighbours[k];
          const index_t oi = new_to_old ? (*new_to_old)[i] : static_cast<index_t>(i);
          const index_t oj = new_to_old ? (*new_to_old)[j] : j;
          carry_over(oi, oj, &m_values[k * m_history_size]);
        }
    }
    m_offsets.assign(list.offsets.begin(), list.offsets.end());
    m_neighbours.assign(list.neighbours.begin(), list.neighbours.end());
  }

  /// Writes `list` with the history inside its section, between its rows and its build
  /// positions (the list's save() takes the values beside it): a checkpoint holds both.
  template <neighbour::NeighbourList List>
  void save(binary_writer& w, const List& list) const {
    GRANULARTRIAX_ASSERT(m_values.size() == list.neighbours.size() * m_history_size,
                         "pair_history::save: the history is laid out for other rows than the list's");
    list.save(w, m_history_size, m_values);
  }

  /// Replaces `list` and the history by what save() wrote, for the store `s` as it was saved:
  /// the list checks its rows and that the history holds history_size() finite reals per entry
  /// (list.load()); the history keeps a copy of the rows. Throws io_error on a stream that does
  /// not fit, leaving both as they were.
  template <neighbour::NeighbourList List>
  void load(binary_reader& r, const storage::particle_store& s, List& list) {
    std::vector<real> values;
    list.load(r, s, m_history_size, values);
    m_values = std::move(values);
    m_offsets.assign(list.offsets.begin(), list.offsets.end());
    m_neighbours.assign(list.neighbours.begin(), list.neighbours.end());
  }

private:
  /// Copies the values of pair (oi, oj) of the rows followed before, in old slots, into `dst`,
  /// oriented from oi to oj; leaves `dst` at zero for a pair that was not there.
  void carry_over(index_t oi, index_t oj, real* dst) const {
    const std::size_t h = m_history_size;
    for (index_t k = m_offsets[oi]; k < m_offsets[oi + 1]; ++k)
      if (m_neighbours[k] == oj) {
        std::copy_n(&m_old_values[k * h], h, dst);
        return;
      }
    // Stored the other way round: the history (a relative displacement) changes sign.
    for (index_t k = m_offsets[oj]; k < m_offsets[oj + 1]; ++k)
      if (m_neighbours[k] == oi) {
        for (std::size_t c = 0; c < h; ++c) dst[c] = -m_old_values[k * h + c];
        return;
      }
  }

  std::size_t m_history_size = 0;
  std::vector<real> m_values;
  std::vector<index_t> m_offsets, m_neighbours;  // the rows m_values is laid out for
  std::vector<real> m_old_values;                // the values before the last follow(), reused
};

}  // namespace granulartriax::contact
