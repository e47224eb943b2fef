// SPDX-License-Identifier: MIT
// The triaxial protocol's checkpoint (docs/checkpoints.md): the payload in its layout, from the
// fields of checkpoint_fields.hpp, the simulation's state and the confinement policy's own, and
// the files around it (the checkpoint folder's rotation, membrane_balance.csv cut back on resume).
#pragma once

#include <granulartriax/bond/bond_list.hpp>
#include <granulartriax/core/binary_stream.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/io/checkpoint_file.hpp>
#include <granulartriax/triaxial/checkpoint_fields.hpp>
#include <granulartriax/triaxial/parameters.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace granulartriax::triaxial {

/// Layout of the protocol's part of a checkpoint (io::checkpoint_version covers the file).
inline constexpr std::uint32_t triaxial_layout = 4;

/// What a payload holds besides what read_protocol_payload() restores in place.
struct restored_payload {
  int threads = 0;  ///< the thread count of the run that wrote it (0: not yet prepared)
  protocol_progress progress;
  std::uint64_t balance_bytes = 0;                ///< size of membrane_balance.csv at the checkpoint
  bool recorder_open = false;                     ///< record.csv was open
  std::vector<std::array<index_t, 3>> triangles;  ///< membrane triangles, as slots of the restored store
};

/// The payload: header (tag, layout, note, parameter text, threads), progress, the files' state,
/// the simulation, the bonds, the confinement policy's state, the membrane triangles (`triangles`:
/// those in use, as slots of the store now; nullptr for none).
template <class Sim, class Confinement>
[[nodiscard]] std::string protocol_payload(const std::string& note, const std::string& parameters,
                                           const Sim& sim, const protocol_progress& progress,
                                           std::uint64_t balance_bytes, bool recorder_open,
                                           const bond::bond_list& bonds, const Confinement& confinement,
                                           const std::vector<std::array<index_t, 3>>* triangles) {
  binary_writer w;
  w.tag("TRIX");
  w.put(triaxial_layout);
  w.put_string(note);
  w.put_string(parameters);
  w.put(sim.prepared() ? sim.threads() : 0);
  write_progress(w, progress);
  w.put<std::uint64_t>(balance_bytes);
  w.put<std::uint8_t>(recorder_open ? 1 : 0);
  sim.save_state(w);
  write_bonds(w, bonds);
  confinement.save(w);
  w.tag("TRIS");
  std::vector<std::array<particle_id, 3>> ids;
  const auto& st = sim.particles();
  if (triangles)
    for (const auto& t : *triangles) ids.push_back({st.id[t[0]], st.id[t[1]], st.id[t[2]]});
  w.put_array(ids);
  return w.take();
}

/// Reads a payload of protocol_payload(): refuses another layout or other parameters than
/// `parameters` (config_error naming the first line that differs), restores the simulation, the
/// bonds and the policy's state in place, returns the rest. io_error on a payload that does not fit,
/// or whose step is not the one in the name of the file `source` (io::require_named_step).
template <class Sim, class Confinement>
[[nodiscard]] restored_payload read_protocol_payload(const std::string& payload, const std::string& source,
                                                     const std::string& parameters, Sim& sim,
                                                     bond::bond_list& bonds, Confinement& confinement) {
  binary_reader r(payload, source);
  r.expect_tag("TRIX");
  if (r.get<std::uint32_t>("triaxial layout") != triaxial_layout)
    r.fail("triaxial layout", "another layout of the test's state");
  (void)r.get_string("note");
  compare_parameters(r.get_string("parameters"), parameters, source);
  restored_payload out;
  out.threads = r.get<int>("thread count");
  out.progress = read_progress(r);
  out.balance_bytes = r.get<std::uint64_t>("balance file size");
  out.recorder_open = read_flag(r, "recorder open");
  sim.load_state(r);
  io::require_named_step(source, sim.step_count());  // the file's name against its content
  read_bonds(r, sim.particles(), bonds);
  confinement.load(r);
  r.expect_tag("TRIS");
  std::vector<std::array<particle_id, 3>> ids;
  r.get_array(ids, "membrane triangles");
  out.triangles = slots_of(ids, sim.particles(), r);
  r.expect_end();
  return out;
}

/// Writes `payload` as the checkpoint of step `step` into `dir`, keeps the newest `keep` up to
/// that step (later ones are never touched) and removes the temporary files of writes a kill
/// interrupted. Returns its path; io_error when it cannot be written (older checkpoints stay).
inline std::string store_checkpoint(const std::string& dir, std::uint64_t step, const std::string& payload,
                                    std::size_t keep) {
  const std::string path = io::checkpoint_path(dir, step);
  io::write_checkpoint_file(path, payload);
  std::error_code ec;
  std::size_t kept = 0;
  for (const auto& old : io::list_checkpoints(dir)) {
    if (io::checkpoint_step(old) > step) continue;
    if (++kept > keep) std::filesystem::remove(old, ec);
  }
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".tmp" && e.path().stem().extension() == ".gtxc")
      std::filesystem::remove(e.path(), ec);
  return path;
}

/// Whether a stage's loop writes a checkpoint after step `step`: a stop was asked for (`stop`),
/// every_steps divides the step, or every_seconds of wall time have passed since `last` (looked
/// at every 64 steps).
[[nodiscard]] inline bool checkpoint_due(const checkpoint_options& o,
                                         std::chrono::steady_clock::time_point last, std::size_t step,
                                         bool stop) {
  if (stop) return true;
  if (o.every_steps > 0 && step % o.every_steps == 0) return true;
  return o.every_seconds > 0 && step % 64 == 0 &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - last).count() >= o.every_seconds;
}

/// How many steps a stage's loop may run at once after step `step` (simulation::run(), where
/// each step does the next one's drift; the same bits as one at a time) before it must look at
/// the specimen: up to the next record (a step count that `every` divides), the next checkpoint
/// check (every every_steps, and every 64 steps for every_seconds; a stop request waits at most 64
/// steps), and `most` (the steps the loop knows nothing else happens in); at least 1.
[[nodiscard]] inline std::size_t steps_before_look(const checkpoint_options& o, std::size_t step,
                                                   std::size_t every, std::size_t most) {
  std::size_t steps = std::min<std::size_t>({most, every - step % every, 64 - step % 64});
  if (o.every_steps > 0) steps = std::min(steps, o.every_steps - step % o.every_steps);
  return std::max<std::size_t>(steps, 1);
}

/// membrane_balance.csv at `path` as it was at the checkpoint `source`: cut back to `bytes`
/// when it had rows, removed when it had none. io_error when it is shorter than it was.
inline void restore_balance_file(const std::string& path, std::size_t rows, std::uint64_t bytes,
                                 const std::string& source) {
  std::error_code ec;
  if (rows == 0) {
    std::filesystem::remove(path, ec);
    return;
  }
  if (!std::filesystem::exists(path) || std::filesystem::file_size(path) < bytes)
    throw io_error(path, 0, "", "shorter than at the checkpoint " + source + ": was the folder changed?");
  std::filesystem::resize_file(path, bytes);
}

}  // namespace granulartriax::triaxial
