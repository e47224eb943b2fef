// SPDX-License-Identifier: MIT
// The NeighbourList role as a C++20 concept: what the simulation and its kernels read of a list.
#pragma once

#include <granulartriax/core/binary_stream.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/neighbour/cell_grid.hpp>
#include <granulartriax/storage/particle_store.hpp>

#include <concepts>
#include <cstddef>
#include <vector>

namespace granulartriax::neighbour {

/// NeighbourList: a half list of candidate pairs in CSR form, rebuilt when a particle moved
/// skin/2. The contact history of its entries is kept beside it (contact::pair_history, which
/// keeps its own copy of the rows to follow a rebuild pair by pair). For `L l`, `const L c`, a
/// store `s`, `h` reals per entry and their values `v` (a std::vector<real>):
///  - `L(skin)` makes an empty list with a skin [m];
///  - `l.offsets`, `l.neighbours`, `l.owners`: row i is neighbours[offsets[i] .. offsets[i+1]),
///    sorted, each pair once, owners[k] the row of entry k;
///  - `l.window_lo`, `l.window_hi`: entries [c L::window_chunk, (c + 1) L::window_chunk) read
///    only particles in [window_lo[c], window_hi[c]), both bounds non-decreasing in c, and
///    `c.window_span()` the widest such window (the pair kernel packs each window into a ring);
///  - `l.build(s)` rebuilds from the positions now, `c.built_for(s)` tells whether the last
///    build was for a store of this size, `c.moved_beyond_half_skin(s, b, e)` counts the
///    particles of [b, e) that moved more than skin/2 since, `c.largest_move2(s, b, e)` is the
///    largest squared move [m^2], `c.largest_coordinate()` the largest |coordinate| at the build
///    [m];
///  - `c.grid()` is the cell grid of the last build (the simulation's spatial re-sort orders the
///    store by its cells);
///  - `c.save(w, h, v)` and `l.load(r, s, h, v)` write and read the list with its build
///    positions, so that a resumed run rebuilds at the same step, and inside its section the
///    contact history kept beside it, `h` reals per entry (contact::pair_history::save() and
///    load() call them); load() checks the history's size and that its values are finite.
///
/// Models: verlet_list. The brute-force pairs (brute_force.hpp) are the tests' oracle for it.
template <class L>
concept NeighbourList = std::constructible_from<L, real> &&
    requires(L l, const L c, const storage::particle_store& s, std::size_t b, binary_writer& w,
             binary_reader& r, std::size_t h, std::vector<real>& v) {
  { l.offsets } -> std::convertible_to<std::vector<index_t>&>;
  { l.neighbours } -> std::convertible_to<std::vector<index_t>&>;
  { l.owners } -> std::convertible_to<std::vector<index_t>&>;
  { l.window_lo } -> std::convertible_to<std::vector<index_t>&>;
  { l.window_hi } -> std::convertible_to<std::vector<index_t>&>;
  { L::window_chunk } -> std::convertible_to<std::size_t>;
  { c.window_span() } -> std::convertible_to<std::size_t>;
  { c.size() } -> std::convertible_to<std::size_t>;
  { c.skin() } -> std::convertible_to<real>;
  l.build(s);
  { c.built_for(s) } -> std::same_as<bool>;
  { c.moved_beyond_half_skin(s, b, b) } -> std::convertible_to<std::size_t>;
  { c.largest_move2(s, b, b) } -> std::convertible_to<real>;
  { c.largest_coordinate() } -> std::convertible_to<real>;
  { c.grid() } -> std::convertible_to<const cell_grid&>;
  c.save(w, h, v);
  l.load(r, s, h, v);
};

}  // namespace granulartriax::neighbour
