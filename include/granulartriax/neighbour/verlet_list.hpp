// SPDX-License-Identifier: MIT
// Half Verlet list in CSR form with a skin, rebuilt when a particle moved skin/2.
#pragma once

#include <granulartriax/core/binary_stream.hpp>
#include <granulartriax/core/lanes.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/neighbour/cell_grid.hpp>
#include <granulartriax/neighbour/concepts.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace granulartriax::neighbour {

/// Half neighbour list: row i holds the j found from i (each pair once), with every pair whose
/// centres are closer than r_i + r_j + skin at build time. Rebuilt when a particle has moved more
/// than skin / 2 since the last build, which guarantees no contact is missed in between.
/// The contact history of its entries is kept beside it (contact::pair_history), which follows
/// each rebuild pair by pair.
class verlet_list {
public:
  std::vector<index_t> offsets;     ///< size n+1; row i is neighbours[offsets[i] .. offsets[i+1])
  std::vector<index_t> neighbours;  ///< j of each entry
  std::vector<index_t> owners;      ///< i of each entry, the row it is in (index_owners())
  /// Entries [c window_chunk, (c + 1) window_chunk) read only particles in
  /// [window_lo[c], window_hi[c]) (their rows and their j), and both bounds never decrease with c
  /// (index_owners()): the pair kernel packs the particles it reads into a ring of
  /// window_span() slots, chunk by chunk, instead of copying the whole store each step.
  std::vector<index_t> window_lo, window_hi;
  static constexpr std::size_t window_chunk = 1024;

  verlet_list() = default;
  /// \param skin extra distance [m] beyond contact kept in the list.
  explicit verlet_list(real skin) : m_skin(skin) {}

  [[nodiscard]] real skin() const noexcept { return m_skin; }
  [[nodiscard]] std::size_t size() const noexcept { return neighbours.size(); }
  [[nodiscard]] std::size_t rebuilds() const noexcept { return m_rebuilds; }
  [[nodiscard]] const cell_grid& grid() const noexcept { return m_grid; }

  /// Whether the list was last built for a store of this size: moved_beyond_half_skin() needs it.
  [[nodiscard]] bool built_for(const storage::particle_store& s) const noexcept {
    return m_x0.size() == s.size();
  }

  /// How many of particles [begin, end) moved more than skin/2 since the last build (built_for()
  /// must hold). An integer count, which the compiler vectorises (a floating-point max is not
  /// reassociated); the simulation sums it over its threads' blocks, the same on any number.
  [[nodiscard]] std::size_t moved_beyond_half_skin(const storage::particle_store& s, std::size_t begin,
                                                   std::size_t end) const {
    const real limit2 = 0.25 * m_skin * m_skin;
    const real* x = s.position.x.data();
    const real* y = s.position.y.data();
    const real* z = s.position.z.data();
    const real* x0 = m_x0.data();
    const real* y0 = m_y0.data();
    const real* z0 = m_z0.data();
    std::size_t beyond = 0;
    for (std::size_t i = begin; i < end; ++i) {
      const real dx = x[i] - x0[i], dy = y[i] - y0[i], dz = z[i] - z0[i];
      beyond += dx * dx + dy * dy + dz * dz > limit2;
    }
    return beyond;
  }

  /// The largest squared distance [m^2] any of particles [begin, end) moved since the last build
  /// (built_for() must hold), 0 for none: the squares moved_beyond_half_skin() compares.
  [[nodiscard]] real largest_move2(const storage::particle_store& s, std::size_t begin,
                                   std::size_t end) const {
    return largest_norm2(s.position.x.data(), s.position.y.data(), s.position.z.data(), m_x0.data(),
                         m_y0.data(), m_z0.data(), begin, end);
  }

  /// The largest |coordinate| [m] of the positions at the last build (0 before one).
  [[nodiscard]] real largest_coordinate() const noexcept { return m_largest_coordinate; }

  /// Whether some particle moved more than skin/2 since the last build (or none was done).
  [[nodiscard]] bool needs_rebuild(const storage::particle_store& s) const {
    return !built_for(s) || moved_beyond_half_skin(s, 0, s.size()) > 0;
  }

  /// Rebuilds from the current positions. What is kept per entry beside the list is laid out for
  /// the old rows: its owner lays it out again after every build (contact::pair_history::follow()).
  void build(const storage::particle_store& s) {
    m_grid.build(s, m_skin);
    const std::size_t n = s.size();
    offsets.resize(n + 1);
    neighbours.clear();
    const real* px = s.position.x.data();
    const real* py = s.position.y.data();
    const real* pz = s.position.z.data();
    const real* rad = s.radius.data();
    for (std::size_t i = 0; i < n; ++i) {
      offsets[i] = static_cast<index_t>(neighbours.size());
      const auto ii = static_cast<index_t>(i);
      m_grid.for_each_candidate(s, ii, m_skin, [&](index_t j) {
        const real dx = px[i] - px[j], dy = py[i] - py[j], dz = pz[i] - pz[j];
        const real cut = rad[i] + rad[j] + m_skin;
        if (dx * dx + dy * dy + dz * dz < cut * cut) neighbours.push_back(j);
      });
      // Sorted rows: deterministic, and cache-friendlier gathers of j.
      std::sort(neighbours.begin() + offsets[i], neighbours.end());
    }
    offsets[n] = static_cast<index_t>(neighbours.size());
    index_owners();
    m_x0.assign(s.position.x.begin(), s.position.x.end());
    m_y0.assign(s.position.y.begin(), s.position.y.end());
    m_z0.assign(s.position.z.begin(), s.position.z.end());
    m_largest_coordinate = largest_abs();
    ++m_rebuilds;
  }

  /// Writes the list as it stands: rows and the positions of the last build (so that the next
  /// rebuild comes at the same step after a restart), with `entry_values`, the `entry_reals`
  /// reals per entry kept beside the list (the contact history, contact::pair_history::save()),
  /// between them: a checkpoint keeps the contact history inside the list's section.
  void save(binary_writer& w, std::size_t entry_reals, const std::vector<real>& entry_values) const {
    w.tag("NBRS");
    w.put(m_skin);
    w.put<std::uint64_t>(entry_reals);
    w.put<std::uint64_t>(m_rebuilds);
    w.put_array(offsets);
    w.put_array(neighbours);
    w.put_array(entry_values);
    w.put_array(m_x0);
    w.put_array(m_y0);
    w.put_array(m_z0);
  }

  /// Replaces the list by what save() wrote for the store `s` (the store as it was saved), and
  /// `entry_values` by the contact history kept beside it, `entry_reals` reals per entry. The
  /// cell grid of the last build is rebuilt from the saved build positions: the next re-sort
  /// orders the particles as the uninterrupted run would. Throws io_error, leaving the list and
  /// `entry_values` as they were, on rows that do not fit `s`, a skin that is not a positive
  /// length, a history size other than `entry_reals` (the contact law's) or history values that
  /// are not finite.
  void load(binary_reader& r, const storage::particle_store& s, std::size_t entry_reals,
            std::vector<real>& entry_values) {
    r.expect_tag("NBRS");
    const real skin = r.get<real>("neighbour skin");
    const auto h = static_cast<std::size_t>(r.get<std::uint64_t>("history size"));
    if (h != entry_reals)
      r.fail("history size", "the checkpoint keeps " + std::to_string(h) +
                                 " history values per contact, this contact law " +
                                 std::to_string(entry_reals));
    if (!(skin > 0) || !std::isfinite(skin)) r.fail("neighbour skin", "not a positive finite length");
    const auto rebuilds = static_cast<std::size_t>(r.get<std::uint64_t>("rebuilds"));
    const std::size_t n = s.size();
    verlet_list l(skin);
    std::vector<real> values;
    r.get_array(l.offsets, "neighbour offsets", n + 1);
    r.get_array(l.neighbours, "neighbours");
    r.get_array(values, "contact history", l.neighbours.size() * h);
    r.get_array(l.m_x0, "build positions", n);
    r.get_array(l.m_y0, "build positions", n);
    r.get_array(l.m_z0, "build positions", n);
    if (l.offsets.front() != 0 || l.offsets.back() != l.neighbours.size())
      r.fail("neighbour offsets", "rows do not cover the neighbours");
    for (std::size_t i = 0; i < n; ++i)
      if (l.offsets[i] > l.offsets[i + 1])
        r.fail("neighbour offsets", "row " + std::to_string(i) + " ends before it begins");
    // Rows as build() makes them: sorted, without the particle itself (thread_plan::update() relies on it).
    for (std::size_t i = 0; i < n; ++i)
      for (index_t k = l.offsets[i]; k < l.offsets[i + 1]; ++k) {
        const index_t j = l.neighbours[k];
        if (j >= n || j == i || (k > l.offsets[i] && l.neighbours[k - 1] >= j))
          r.fail("neighbours", "row " + std::to_string(i) + " is not a sorted list of other particles");
      }
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(l.m_x0[i]) || !std::isfinite(l.m_y0[i]) || !std::isfinite(l.m_z0[i]))
        r.fail("build positions", "not finite");
    for (real value : values)
      if (!std::isfinite(value)) r.fail("contact history", "not finite");
    storage::particle_store at_build = s;
    at_build.position.x.assign(l.m_x0.begin(), l.m_x0.end());
    at_build.position.y.assign(l.m_y0.begin(), l.m_y0.end());
    at_build.position.z.assign(l.m_z0.begin(), l.m_z0.end());
    l.m_grid.build(at_build, skin);
    l.m_rebuilds = rebuilds;
    l.m_largest_coordinate = l.largest_abs();
    l.index_owners();
    *this = std::move(l);
    entry_values = std::move(values);
  }

  /// Sets owners[k] to the row of entry k. build() and load() call it; a list whose offsets
  /// and neighbours are filled by hand must call it before a kernel walks the list: the pair
  /// kernel walks entries, not rows, and takes each entry's i from `owners`.
  /// It also sets the chunks' windows (window_lo, window_hi).
  void index_owners() {
    owners.resize(neighbours.size());
    for (std::size_t i = 0; i + 1 < offsets.size(); ++i)
      std::fill(owners.begin() + offsets[i], owners.begin() + offsets[i + 1], static_cast<index_t>(i));
    index_windows();
  }

  /// The most particles a chunk's window spans: max over c of window_hi[c] - window_lo[c] (0
  /// for an empty list).
  [[nodiscard]] std::size_t window_span() const noexcept { return m_window_span; }

private:
  /// Each chunk's lowest and highest particle, made monotone: the high bound a running maximum
  /// from the first chunk on, the low one a running minimum from the last chunk back. A window
  /// then only slides forward, and a ring of window_span() slots holds every chunk's particles.
  void index_windows() {
    const std::size_t chunks = (neighbours.size() + window_chunk - 1) / window_chunk;
    window_lo.resize(chunks);
    window_hi.resize(chunks);
    for (std::size_t c = 0; c < chunks; ++c) {
      const std::size_t b = c * window_chunk, e = std::min(neighbours.size(), b + window_chunk);
      index_t lo = owners[b], hi = owners[b];
      for (std::size_t k = b; k < e; ++k) {
        lo = std::min({lo, owners[k], neighbours[k]});
        hi = std::max({hi, owners[k], neighbours[k]});
      }
      window_lo[c] = lo;
      window_hi[c] = hi + 1;
    }
    for (std::size_t c = 1; c < chunks; ++c) window_hi[c] = std::max(window_hi[c], window_hi[c - 1]);
    for (std::size_t c = chunks; c-- > 1;) window_lo[c - 1] = std::min(window_lo[c - 1], window_lo[c]);
    m_window_span = 0;
    for (std::size_t c = 0; c < chunks; ++c)
      m_window_span = std::max<std::size_t>(m_window_span, window_hi[c] - window_lo[c]);
  }

  real m_skin = 0;
  std::size_t m_rebuilds = 0;
  cell_grid m_grid;
  std::vector<real> m_x0, m_y0, m_z0;
  real m_largest_coordinate = 0;

  [[nodiscard]] real largest_abs() const {
    real m = 0;
    for (const auto* a : {&m_x0, &m_y0, &m_z0})
      for (const real v : *a) m = std::max(m, std::abs(v));
    return m;
  }
  std::size_t m_window_span = 0;
};

static_assert(NeighbourList<verlet_list>);

}  // namespace granulartriax::neighbour
