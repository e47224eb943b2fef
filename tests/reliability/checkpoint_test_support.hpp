// SPDX-License-Identifier: MIT
// Shared by the checkpoint tests: a small pile, the tiny triaxial test, reference and
// interrupted runs, file comparisons.
#pragma once

#include <granulartriax/confinement/confinement.hpp>
#include <granulartriax/io/checkpoint_file.hpp>
#include <granulartriax/material/presets.hpp>
#include <granulartriax/simulation/simulation.hpp>
#include <granulartriax/triaxial/triaxial_protocol.hpp>

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace granulartriax::checkpoint_test {

namespace fs = std::filesystem;

inline std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("granulartriax_ckpt_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline const material::paper_materials& materials() {
  static const material::paper_materials m = material::paper_table_1(0.01);
  return m;
}
/// 400 glass beads dropped in a box with a moving lid: contacts with history, walls, re-sorts.
template <class Sim>
void build_pile(Sim& sim, bool add_particles) {
  const auto plate = materials().loading_plate;
  sim.add_plane({.name = "floor", .point = vec3(0, 0, 0), .normal = vec3::UnitZ(), .material = plate});
  sim.add_plane({.name = "lid",
                 .point = vec3(0, 0, 0.05),
                 .normal = -vec3::UnitZ(),
                 .velocity = vec3(0, 0, -0.2),
                 .material = plate});
  sim.add_cylinder({.name = "mould", .radius = 0.012, .material = plate});
  if (!add_particles) return;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<real> u(-1, 1);
  int k = 0;
  for (int z = 0; z < 20 && k < 400; ++z)
    for (int y = -3; y <= 3; ++y)
      for (int x = -3; x <= 3 && k < 400; ++x) {
        if (x * x + y * y > 9) continue;
        storage::particle_init p;
        p.position = vec3(3.1e-3 * x + 1e-4 * u(rng), 3.1e-3 * y + 1e-4 * u(rng), 2e-3 + 3.1e-3 * z);
        p.radius = 1.4e-3 * (1 + 0.05 * u(rng));
        p.velocity = vec3(0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng));
        p.material = materials().glass;
        sim.add_particle(p);
        ++k;
      }
}

inline material::material_table glass_table() { return materials().table; }

inline simulation::simulation_params pile_params(int threads) {
  simulation::simulation_params p;
  p.time_step = 2e-6;
  p.threads = threads;
  p.resort_interval = 3;
  return p;
}

template <class Sim>
void require_same_state(const Sim& a, const Sim& b) {
  REQUIRE(a.step_count() == b.step_count());
  REQUIRE(a.particles().size() == b.particles().size());
  const auto& s = a.particles();
  const auto& t = b.particles();
  for (std::size_t i = 0; i < s.size(); ++i) {
    REQUIRE(s.id[i] == t.id[i]);
    // Bitwise: the same operations in the same order.
    REQUIRE(std::memcmp(&s.position.x[i], &t.position.x[i], sizeof(real)) == 0);
    REQUIRE(s.position(i) == t.position(i));
    REQUIRE(s.velocity(i) == t.velocity(i));
    REQUIRE(s.angular_velocity(i) == t.angular_velocity(i));
  }
  REQUIRE(a.contact_history().values() == b.contact_history().values());
  REQUIRE(a.plane(1).point == b.plane(1).point);
  REQUIRE(a.plane_load(0).force == b.plane_load(0).force);
}

/// A small triaxial test (a few thousand steps per stage) in `dir`.
inline triaxial::triaxial_params tiny_test(const fs::path& dir) {
  triaxial::triaxial_params p;
  p.specimen.mould_radius = 5e-3;
  p.specimen.amount = 12e-3;
  p.specimen.seed = 5;
  p.youngs_scale = 0.01;
  p.pour = {.energy_ratio = 1e-3, .min_time = 0.02, .max_time = 1.0, .check_every = 100};
  p.platen_settle = {.energy_ratio = 1e-3, .min_time = 0.005, .max_time = 1.0, .check_every = 100};
  p.ramp_time = 0.02;
  p.hold_time = 0.005;
  p.max_hold_time = 0.5;
  p.equilibrium_ratio = 0.05;
  p.axial_tolerance = 0.05;
  p.rate_scale = 240;  // 20 mm/s
  p.stroke = 0.4e-3;
  p.records_per_stage = 20;
  p.snapshot_strokes = {0, 0.2e-3, 0.4e-3};
  p.threads = 1;
  p.output_dir = dir.string();
  p.label = "tiny";
  return p;
}

/// Every row of every CSV file the test wrote (checkpoints aside), by file name.
inline std::map<std::string, std::string> written_files(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) out[e.path().filename().string()] = read_file(e.path());
  return out;
}

/// The uninterrupted run in `dir`: its files, its final state, and the first step of the
/// membrane, confine (after consolidation), shear and done stages.
/// The warnings of a summary but the time step's: the protocol's default, 0.4 of the Rayleigh
/// step, lies above the 0.3 where simulation::prepare() says how far off the restitution is.
inline std::vector<std::string> unexpected_warnings(const std::vector<std::string>& warnings) {
  std::vector<std::string> out;
  for (const auto& w : warnings)
    if (w.rfind("time_step ", 0) != 0) out.push_back(w);
  return out;
}

struct reference_run {
  std::map<std::string, std::string> files;
  std::string final_state;
  std::vector<std::size_t> stage_steps;
};

/// The paper's protocol, under its radial body force.
using paper_protocol = triaxial::triaxial_protocol<confinement::radial_body_force>;

template <class Protocol = paper_protocol>
reference_run run_reference(const triaxial::triaxial_params& p) {
  reference_run ref;
  {
    Protocol t(p);
    t.consolidate();
    ref.stage_steps.push_back(t.sim().step_count());
    t.build_membrane();
    t.confine();
    ref.stage_steps.push_back(t.sim().step_count());
    t.shear();
    ref.stage_steps.push_back(t.sim().step_count());
    binary_writer w;
    t.sim().save_state(w);
    ref.final_state = w.take();
  }
  ref.files = written_files(p.output_dir);
  return ref;
}

/// Runs `p` stopping (stop_requested) at each of `stops`, resuming from disk each time in a new
/// test object; returns the final state.
template <class Protocol = paper_protocol>
std::string run_with_stops(const triaxial::triaxial_params& p, const std::vector<std::size_t>& stops) {
  std::size_t next_stop = 0, resumes = 0;
  for (;;) {
    Protocol t(p);
    triaxial::checkpoint_options o;
    o.every_steps = 997;  // periodic ones too, which the resume must skip past
    o.keep = 2;
    o.note = "test";
    o.stop_requested = [&] { return next_stop < stops.size() && t.sim().step_count() >= stops[next_stop]; };
    t.set_checkpoints(o);
    if (resumes > 0) {
      const auto g = io::newest_good_checkpoint(t.checkpoint_directory());
      REQUIRE(g);
      REQUIRE(triaxial::checkpoint_note(g->payload, g->path) == "test");
      t.resume(g->payload, g->path);
    }
    try {
      t.run();
    } catch (const interrupted_error& e) {
      REQUIRE_THAT(e.what(),
                   Catch::Contains("stopped on request at step " + std::to_string(t.sim().step_count())));
      ++next_stop;
      ++resumes;
      REQUIRE(io::list_checkpoints(t.checkpoint_directory()).size() <= 2);
      continue;
    }
    REQUIRE(t.current_stage() == triaxial::stage::done);
    REQUIRE(resumes == stops.size());
    REQUIRE(unexpected_warnings(t.summary().warnings).empty());
    binary_writer w;
    t.sim().save_state(w);
    return w.take();
  }
}

inline void require_same_files(const reference_run& ref, const fs::path& dir) {
  const auto files = written_files(dir);
  REQUIRE(files.size() == ref.files.size());
  for (const auto& [name, text] : ref.files) {
    CAPTURE(name);
    REQUIRE(files.count(name) == 1);
    const bool same = files.at(name) == text;  // (not printed: long)
    REQUIRE(same);
  }
}

}  // namespace granulartriax::checkpoint_test
