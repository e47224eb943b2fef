// SPDX-License-Identifier: MIT
// The triaxial test as a staged protocol (paper §3): consolidate in the mould -> membrane ->
// confine -> shear, with its recorder and snapshots.
#pragma once

#include <granulartriax/bond/attach.hpp>
#include <granulartriax/bond/bond_list.hpp>
#include <granulartriax/bond/linear_bond.hpp>
#include <granulartriax/confinement/follower_pressure.hpp>
#include <granulartriax/confinement/radial_body_force.hpp>
#include <granulartriax/confinement/servo_cylinder.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/integrate/time_step.hpp>
#include <granulartriax/io/checkpoint_file.hpp>
#include <granulartriax/io/contact_csv.hpp>
#include <granulartriax/io/snapshot_csv.hpp>
#include <granulartriax/io/vtu.hpp>
#include <granulartriax/material/presets.hpp>
#include <granulartriax/membrane/build.hpp>
#include <granulartriax/membrane/hexagonal_membrane.hpp>
#include <granulartriax/membrane/platen_tie.hpp>
#include <granulartriax/simulation/contact_forces.hpp>
#include <granulartriax/simulation/diagnostics.hpp>
#include <granulartriax/simulation/simulation.hpp>
#include <granulartriax/triaxial/checkpoint_fields.hpp>
#include <granulartriax/triaxial/parameters.hpp>
#include <granulartriax/triaxial/recorder.hpp>
#include <granulartriax/triaxial/settle.hpp>
#include <granulartriax/triaxial/specimen.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <unordered_map>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace granulartriax::triaxial {

/// The staged triaxial test. Stages run in order, each once: consolidate() (or
/// use_consolidated()), build_membrane(), confine(), shear(); run() does them all.
/// Not copyable or movable: the simulation holds references to its bond list.
template <class Policies = granulartriax::simulation::default_policies>
class triaxial_test {
public:
  using sim_type = granulartriax::simulation::simulation<Policies>;
  using progress_callback = std::function<void(const progress_info&)>;
  static constexpr std::size_t bottom_platen = 0, top_platen = 1;

  explicit triaxial_test(triaxial_params p, progress_callback progress = {})
      : m_p(std::move(p)), m_progress(std::move(progress)), m_paper(material::paper_table_1(m_p.youngs_scale)),
        m_plan(plan_specimen(with_material(m_p.specimen, m_paper.glass), m_paper.table)),
        m_sim(m_paper.table, make_simulation_params()) {
    validate();
    m_p.specimen.material = m_paper.glass;
    // Progress while the pour settles (its length is not known beforehand: a fraction that
    // approaches 0.8 with the time constant min_time).
    if (m_progress)
      m_sim.add_observer(1000, [this](const sim_type& s) {
        if (m_stage == stage::consolidate)
          report(stage::consolidate, 0.8 * (1 - std::exp(-s.time() / std::max<real>(m_p.pour.min_time, 1e-3))));
      });
    if (!m_p.output_dir.empty()) std::filesystem::create_directories(m_p.output_dir);
  }
  triaxial_test(const triaxial_test&) = delete;
  triaxial_test& operator=(const triaxial_test&) = delete;

  [[nodiscard]] sim_type& sim() noexcept { return m_sim; }
  [[nodiscard]] const sim_type& sim() const noexcept { return m_sim; }
  [[nodiscard]] const triaxial_params& params() const noexcept { return m_p; }
  [[nodiscard]] const triaxial_summary& summary() const noexcept { return m_summary; }
  [[nodiscard]] const std::vector<record_row>& rows() const noexcept { return m_rows; }
  [[nodiscard]] const bond::bond_list& bonds() const noexcept { return m_bonds; }
  [[nodiscard]] stage current_stage() const noexcept { return m_stage; }
  /// Every stage this process ran (or started), in order, with its wall time by phase.
  [[nodiscard]] const std::vector<stage_timing>& stage_timings() const noexcept { return m_timings; }
  [[nodiscard]] const material::paper_materials& materials() const noexcept { return m_paper; }

  /// All stages (or, after resume(), the rest of them).
  void run() {
    if (m_stage == stage::consolidate) consolidate();
    if (m_stage == stage::membrane) build_membrane();
    if (m_stage == stage::confine) confine();
    if (m_stage == stage::shear) shear();
  }

  /// Sets when and where checkpoints are written; they are written from within the stages'
  /// loops (the settles of consolidate, confine, shear) at the end of a step. Throws
  /// config_error on keep = 0 or a negative interval.
  void set_checkpoints(checkpoint_options o) {
    if (o.keep == 0) throw config_error("granulartriax::triaxial: checkpoint keep must be >= 1");
    if (!(o.every_seconds >= 0)) throw config_error("granulartriax::triaxial: checkpoint every_seconds must be >= 0");
    m_ckpt = std::move(o);
    m_ckpt_last = std::chrono::steady_clock::now();
  }
  /// Where checkpoints go ("" when nowhere).
  [[nodiscard]] std::string checkpoint_directory() const {
    if (!m_ckpt.directory.empty()) return m_ckpt.directory;
    return m_p.output_dir.empty() ? std::string() : file("checkpoints");
  }

  /// Writes a checkpoint of the whole test now and returns its path (keeping the newest
  /// checkpoint_options::keep). Valid between stages and, through the stages' own calls, inside
  /// their loops. Throws io_error when it cannot be written; older checkpoints stay.
  std::string write_checkpoint() {
    const std::string dir = checkpoint_directory();
    if (dir.empty()) throw config_error("granulartriax::triaxial: no checkpoint directory (no output_dir either)");
    if (m_stage == stage::consolidate && m_phase == consolidation::not_started)
      throw config_error("granulartriax::triaxial: nothing to checkpoint before consolidate()");
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw io_error(dir, 0, "", "cannot create the checkpoint folder: " + ec.message());
    // A new run must not mix its checkpoints with an earlier run's (pruning would keep theirs).
    if (!m_resumed && m_checkpoints_written == 0 && !io::list_checkpoints(dir).empty())
      throw config_error("granulartriax::triaxial" + label_suffix() + ": " + dir + " holds checkpoints of an earlier run (" +
                         io::list_checkpoints(dir).front().filename().string() +
                         "): resume that run, or remove them to start anew");
    const std::uint64_t step = m_sim.step_count();
    const std::string path = io::checkpoint_path(dir, step);
    io::write_checkpoint_file(path, checkpoint_payload());
    // Keep the newest `keep` up to this step (this one included); never touch later ones.
    std::size_t kept = 0;
    for (const auto& old : io::list_checkpoints(dir)) {
      if (io::checkpoint_step(old) > step) continue;
      if (++kept > m_ckpt.keep) std::filesystem::remove(old, ec);
    }
    // Temporary files of writes a kill interrupted.
    for (const auto& e : std::filesystem::directory_iterator(dir, ec))
      if (e.path().extension() == ".tmp" && e.path().stem().extension() == ".gtxc") std::filesystem::remove(e.path(), ec);
    m_ckpt_last = std::chrono::steady_clock::now();
    ++m_checkpoints_written;
    return path;
  }
  /// Checkpoints written by this object.
  [[nodiscard]] std::size_t checkpoints_written() const noexcept { return m_checkpoints_written; }

  /// The note stored in a checkpoint payload (what checkpoint_options::note held), read without
  /// restoring anything: the tool rebuilds its parameters from it before resume().
  [[nodiscard]] static std::string checkpoint_note(const std::string& payload, const std::string& source) {
    binary_reader r(payload, source);
    r.expect_tag("TRIX");
    (void)r.get<std::uint32_t>("triaxial layout");
    return r.get_string("note");
  }

  /// Continues from a checkpoint payload (io::read_checkpoint_file): call it on a test made
  /// with the same parameters, before any stage, then run() (or the stages still to come). With
  /// the same thread count the rest of the run is bitwise the one the checkpoint interrupted;
  /// record.csv is rewritten to the rows recorded up to the checkpoint and membrane_balance.csv
  /// cut back to them, so neither has a duplicate or missing row. Throws config_error naming
  /// the first parameter that differs, io_error on a payload that does not fit.
  void resume(const std::string& payload, const std::string& source) {
    try {
      resume_from(payload, source);
    } catch (...) {
      m_unusable = true;  // partly restored: no stage may run on it
      throw;
    }
  }
  /// Whether this test continues a checkpoint.
  [[nodiscard]] bool resumed() const noexcept { return m_resumed; }

private:
  void resume_from(const std::string& payload, const std::string& source) {
    if (m_stage != stage::consolidate || m_phase != consolidation::not_started || m_sim.particles().size() != 0)
      throw config_error("granulartriax::triaxial: resume() must come before any stage");
    binary_reader r(payload, source);
    r.expect_tag("TRIX");
    if (r.get<std::uint32_t>("triaxial layout") != triaxial_layout) r.fail("triaxial layout", "another layout of the test's state");
    (void)r.get_string("note");
    const std::string saved = r.get_string("parameters");
    compare_parameters(saved, parameter_text(m_p, m_sim.time_step()), source);
    const int threads = r.get<int>("thread count");
    m_stage = r.get<stage>("stage");
    if (static_cast<int>(m_stage) < 0 || m_stage > stage::done) r.fail("stage", "not a stage");
    m_loop_started = read_flag(r, "loop started");
    m_phase = r.get<consolidation>("consolidation phase");
    if (m_phase > consolidation::platen) r.fail("consolidation phase", "not a phase");
    m_settle_from = r.get<settle_start>("settle start");
    m_confine_t0 = r.get<real>("confinement start");
    m_top0 = r.get<real>("top platen at the start of shearing");
    m_shear_height = r.get<real>("height at the start of shearing");
    m_shear_membrane_radius = r.get<real>("membrane radius at the start of shearing");
    m_snapshot_next = static_cast<std::size_t>(r.get<std::uint64_t>("next snapshot"));
    m_warned = read_flag(r, "inertia warning");
    m_membrane_radius0 = r.get<real>("membrane radius");
    m_membrane_pitch = r.get<real>("membrane pitch");
    m_peak_overlap = r.get<real>("peak overlap since the last row");
    m_summary = read_summary(r);
    m_rows = read_record_rows(r);
    m_balance_rows = static_cast<std::size_t>(r.get<std::uint64_t>("balance rows"));
    const auto balance_bytes = r.get<std::uint64_t>("balance file size");
    const bool recorder_open = read_flag(r, "recorder open");
    m_sim.load_state(r);
    r.expect_tag("BOND");
    std::vector<particle_id> bond_i, bond_j;
    std::vector<real> bond_rest, bond_spring;
    r.get_array(bond_i, "bonds");
    r.get_array(bond_j, "bonds", bond_i.size());
    r.get_array(bond_rest, "bond rest lengths", bond_i.size());
    r.get_array(bond_spring, "bond springs", 3 * bond_i.size());
    std::vector<real> bond_force;
    r.get_array(bond_force, "bond forces", 3 * bond_i.size());
    std::vector<bond::bond_state> bonds(bond_i.size());
    for (std::size_t k = 0; k < bonds.size(); ++k)
      bonds[k] = {bond_i[k], bond_j[k], bond_rest[k], vec3(bond_spring[3 * k], bond_spring[3 * k + 1], bond_spring[3 * k + 2])};
    try {
      m_bonds.restore(m_sim.particles(), bonds);
    } catch (const config_error& e) {
      r.fail("bonds", e.what());
    }
    // The forces of the last step (the membrane's force balance reads them before the next).
    std::copy(bond_force.begin(), bond_force.end(), m_bonds.force_data());
    const real servo_measured = r.get<real>("servo pressure");
    r.expect_tag("TRIS");
    std::vector<std::array<particle_id, 3>> triangle_ids;
    r.get_array(triangle_ids, "membrane triangles");
    m_triangles = slots_of(triangle_ids, m_sim.particles(), r);
    r.expect_end();

    // The hooks, in the order the stages installed them.
    if (m_stage > stage::membrane) {
      bond::attach(m_sim, m_bonds, m_p.bond);
      membrane::tie_rings_to_platens(m_sim, bottom_platen, top_platen, false);
    }
    if ((m_stage == stage::confine && m_loop_started) || m_stage > stage::confine) install_confinement();
    if (auto* servo = std::get_if<confinement::servo_cylinder>(&m_confinement)) servo->set_measured_pressure(servo_measured);
    // (A simulation not yet prepared has no thread count of its own yet: nothing to compare.)
    if (m_sim.prepared() && threads > 0 && m_sim.threads() != threads)
      m_summary.warnings.push_back("resumed with " + std::to_string(m_sim.threads()) + " threads from a checkpoint of " +
                                   std::to_string(threads) + ": not bitwise the uninterrupted run");
    // The files as they were at the checkpoint.
    if (!m_p.output_dir.empty()) {
      if (recorder_open) {
        open_recorder(false);
        for (const auto& row : m_rows) m_recorder.write(row);
      }
      const std::string balance = file("membrane_balance.csv");
      std::error_code ec;
      if (m_balance_rows > 0) {
        if (!std::filesystem::exists(balance) || std::filesystem::file_size(balance) < balance_bytes)
          throw io_error(balance, 0, "", "shorter than at the checkpoint " + source + ": was the folder changed?");
        std::filesystem::resize_file(balance, balance_bytes);
      } else {
        std::filesystem::remove(balance, ec);
      }
    }
    m_resumed = true;
  }

public:

  /// Inserts the specimen in the mould, pours it under gravity and lets it settle (m_p.pour),
  /// lays the top platen on its highest grain and lets it settle again (m_p.platen_settle).
  /// Writes consolidated.csv, reusable through use_consolidated().
  void consolidate() {
    const warnings_at_exit take_warnings{*this};
    expect(stage::consolidate, "consolidate");
    const stage_clock timing(*this, stage::consolidate);
    if (m_phase == consolidation::not_started) {
      for (const auto& q : insert_specimen(m_p.specimen, m_paper.table)) m_sim.add_particle(q);
      add_mould_and_floor();
      report(stage::consolidate, 0);
      m_phase = consolidation::pour;
      m_settle_from = {m_sim.time(), m_sim.step_count()};
    }
    if (m_phase == consolidation::pour) settle(m_sim, m_p.pour, m_settle_from, [this] { checkpoint_point(); });
    finish_consolidation();
  }

  /// Starts from a consolidated specimen (a snapshot CSV written by consolidate(), or any packing
  /// of grains resting on z = specimen.z_bottom inside the mould): positions, radii and species
  /// from the file, at rest. Then the top platen is laid on it as in consolidate().
  void use_consolidated(const io::snapshot& s, const std::string& source = "snapshot") {
    expect(stage::consolidate, "use_consolidated");
    const stage_clock timing(*this, stage::consolidate);
    if (m_phase != consolidation::not_started)
      throw config_error("granulartriax::triaxial: use_consolidated() after the consolidation began");
    if (s.size() == 0) throw config_error("granulartriax::triaxial: " + source + " holds no particle");
    for (std::size_t k = 0; k < s.size(); ++k) {
      storage::particle_init q;
      q.id = s.id[k];
      q.position = s.position[k];
      q.radius = s.radius[k];
      q.species = s.species[k];
      q.material = m_paper.glass;
      q.groups = storage::group_glass;
      const real rho = std::hypot(q.position.x() - m_p.specimen.centre_x, q.position.y() - m_p.specimen.centre_y);
      if (rho + q.radius > m_p.specimen.mould_radius * (1 + 1e-3) || q.position.z() - q.radius < m_p.specimen.z_bottom - 1e-3 * q.radius)
        throw config_error("granulartriax::triaxial: " + source + ": particle " + std::to_string(q.id) +
                           " lies outside the mould (radius " + std::to_string(m_p.specimen.mould_radius) +
                           " m, floor " + std::to_string(m_p.specimen.z_bottom) + " m)");
      m_sim.add_particle(q);
    }
    add_mould_and_floor();
    m_phase = consolidation::pour;  // (none: the file is the poured specimen)
    finish_consolidation();
  }

  /// Takes the mould away and builds the membrane around the specimen: hexagonal close packing
  /// of radius-r_m particles on the cylinder just outside the outermost grain, from the bottom
  /// platen to the top one, bonded to their six neighbours, end rings clamped to the platens.
  void build_membrane() {
    const warnings_at_exit take_warnings{*this};
    expect(stage::membrane, "build_membrane");
    const stage_clock timing(*this, stage::membrane);
    const auto& s = m_sim.particles();
    const membrane::specimen_extent e = membrane::measure_specimen(s, m_p.specimen.centre_x, m_p.specimen.centre_y);
    const real rm = m_p.membrane_particle_radius;
    const real inner = std::max(m_p.specimen.mould_radius, e.outer_radius);
    const real z0 = m_sim.plane(bottom_platen).point.z(), z1 = m_sim.plane(top_platen).point.z();
    m_sim.remove_cylinders();
    membrane::hexagonal_membrane builder({.radius = inner + rm,
                                          .z_bottom = z0 + rm,
                                          .z_top = z1 - rm,
                                          .particle_radius = rm,
                                          .centre_x = m_p.specimen.centre_x,
                                          .centre_y = m_p.specimen.centre_y,
                                          .material = m_paper.membrane,
                                          .species = membrane_species});
    const membrane::build_result b = membrane::build(m_sim, builder, m_bonds);
    m_triangles = builder.triangles(b.first);
    m_membrane_pitch = builder.layout().pitch;
    bond::attach(m_sim, m_bonds, m_p.bond);
    membrane::tie_rings_to_platens(m_sim, bottom_platen, top_platen);
    m_membrane_radius0 = inner + rm;
    m_summary.membrane_particles = b.particles();
    m_summary.bonds = b.bonds;
    m_stage = stage::confine;
    report(stage::membrane, 1);
  }

  /// Ramps the confinement up over ramp_time, then holds it until the specimen is in equilibrium
  /// (unbalanced-force ratio <= equilibrium_ratio; with the isotropic servo, the axial stress
  /// within axial_tolerance of P; with servo_cylinder, the wall's pressure too) and hold_time has
  /// passed. convergence_error after max_hold_time.
  void confine() {
    const warnings_at_exit take_warnings{*this};
    expect(stage::confine, "confine");
    const stage_clock timing(*this, stage::confine);
    if (!m_loop_started) {
      m_confine_t0 = m_sim.time();
      if (m_p.confinement == confinement_model::servo_cylinder)
        // Around the membrane's outer side, off the clamped rings (they would carry its load).
        m_sim.add_cylinder({.name = "servo_wall", .centre_x = m_p.specimen.centre_x, .centre_y = m_p.specimen.centre_y,
                            .radius = m_membrane_radius0 + m_p.membrane_particle_radius, .material = m_paper.loading_plate});
      follow_platens_with_wall();
      install_confinement();
      open_recorder(true);
      m_loop_started = true;
    }
    const real t0 = m_confine_t0;
    const real dt = m_sim.time_step();
    const real t_ramp_end = t0 + m_p.ramp_time, t_limit = t_ramp_end + m_p.max_hold_time;
    const auto every = std::max<std::size_t>(1, static_cast<std::size_t>((m_p.ramp_time + m_p.hold_time) /
                                                                         dt / static_cast<real>(m_p.records_per_stage)));
    // Whether the record of this step shows the specimen in equilibrium.
    auto equilibrated = [&] {
      const record_row& r = record(stage::confine, 0);
      report(stage::confine, std::min<real>(1, (m_sim.time() - t0) / (m_p.ramp_time + m_p.hold_time)));
      if (m_sim.time() < t_ramp_end + m_p.hold_time) return false;
      const bool balanced = r.unbalanced_force_ratio <= m_p.equilibrium_ratio;
      const real axial_error = std::abs(r.top_force / area() - m_p.pressure) / m_p.pressure;
      const bool axial_ok = m_p.axial == axial_control::fixed || axial_error <= m_p.axial_tolerance;
      // A servo wall holds P only as well as its control: wait until it does.
      const bool radial_ok = m_p.confinement != confinement_model::servo_cylinder ||
                             std::abs(r.applied_pressure - m_p.pressure) <= m_p.axial_tolerance * m_p.pressure;
      if (balanced && axial_ok && radial_ok) return true;
      if (m_sim.time() > t_limit)
        throw convergence_error("granulartriax::triaxial" + label_suffix() + ": no equilibrium " +
                                std::to_string(m_p.max_hold_time) + " s after the confinement ramp: unbalanced-force ratio " +
                                std::to_string(r.unbalanced_force_ratio) + " (bound equilibrium_ratio = " +
                                std::to_string(m_p.equilibrium_ratio) + "), axial stress off P by " +
                                std::to_string(100 * axial_error) + " % (bound axial_tolerance = " +
                                std::to_string(100 * m_p.axial_tolerance) + " %), applied pressure " +
                                std::to_string(r.applied_pressure) + " Pa");
      return false;
    };
    // Several steps at a time (steps_before_look()) unless a servo acts after every step.
    const bool servo = m_p.axial == axial_control::isotropic || m_p.confinement == confinement_model::servo_cylinder;
    m_sim.reset_peak_overlap();
    for (;;) {
      m_sim.run(servo ? 1 : steps_before_look(every, std::numeric_limits<std::size_t>::max()));
      note_overlap();
      if (m_p.axial == axial_control::isotropic) servo_top_platen(applied_pressure());
      follow_platens_with_wall();
      if (m_sim.step_count() % every == 0 && equilibrated()) break;
      checkpoint_point();
    }
    m_sim.plane(top_platen).velocity = vec3::Zero();
    m_stage = stage::shear;
    m_loop_started = false;
  }

  /// Moves the top platen down at loading_rate x rate_scale until the stroke is reached, the
  /// bottom platen fixed, neither rotating; snapshots at the snapshot strokes.
  void shear() {
    const warnings_at_exit take_warnings{*this};
    expect(stage::shear, "shear");
    const stage_clock timing(*this, stage::shear);
    const real v = m_p.loading_rate * m_p.rate_scale;
    const real dt = m_sim.time_step();
    const auto every = std::max<std::size_t>(1, static_cast<std::size_t>(m_p.stroke / v / dt /
                                                                         static_cast<real>(m_p.records_per_stage)));
    std::vector<real> pending = m_p.snapshot_strokes;
    std::sort(pending.begin(), pending.end());
    std::size_t& next = m_snapshot_next;
    auto snapshots_due = [&](real stroke) {
      while (next < pending.size() && stroke >= pending[next] - 0.25 * v * dt) write_snapshot(pending[next++]);
    };
    bool& warned = m_warned;
    if (!m_loop_started) {
      open_recorder(true);
      m_top0 = m_sim.plane(top_platen).point.z();
      m_shear_height = m_top0 - m_sim.plane(bottom_platen).point.z();
      m_shear_membrane_radius = measure(stage::confine, 0).membrane_radius;
      m_sim.plane(top_platen).velocity = vec3(0, 0, -v);
      next = 0;
      warned = false;
      record(stage::shear, v);
      snapshots_due(0);
      m_loop_started = true;
    }
    // Several steps at a time (steps_before_look()), all of them short of the next snapshot and
    // of the end: 2 steps short of where the stroke, growing by v dt a step, would reach them.
    // With the servo wall, one at a time: it follows the platens after every step.
    const auto steps_short_of = [&](real target) {
      const real left = std::floor((target - (m_top0 - m_sim.plane(top_platen).point.z())) / (v * dt)) - 2;
      return left >= 1 ? static_cast<std::size_t>(std::min<real>(left, 1e9)) : std::size_t(1);
    };
    m_sim.reset_peak_overlap();
    for (;;) {
      std::size_t steps = 1;
      if (m_p.confinement != confinement_model::servo_cylinder) {
        steps = steps_short_of(m_p.stroke - 0.5 * v * dt);
        if (next < pending.size()) steps = std::min(steps, steps_short_of(pending[next] - 0.25 * v * dt));
        steps = steps_before_look(every, steps);
      }
      m_sim.run(steps);
      note_overlap();
      follow_platens_with_wall();
      const real stroke = m_top0 - m_sim.plane(top_platen).point.z();
      const bool end = stroke >= m_p.stroke - 0.5 * v * dt;
      if (m_sim.step_count() % every == 0 || end) {
        const record_row& r = record(stage::shear, v);
        m_summary.max_inertial_number = std::max(m_summary.max_inertial_number, r.inertial_number);
        m_summary.peak_deviatoric_load = std::max(m_summary.peak_deviatoric_load, r.deviatoric_load);
        if (r.inertial_number > 1e-3 && !warned) {
          warned = true;
          m_summary.warnings.push_back("inertial number " + std::to_string(r.inertial_number) +
                                       " exceeds 1e-3: the shearing is no longer quasi-static (lower rate_scale)");
        }
        report(stage::shear, std::min<real>(1, stroke / m_p.stroke));
      }
      if (end) break;
      snapshots_due(stroke);
      checkpoint_point();
    }
    while (next < pending.size()) write_snapshot(pending[next++]);  // those at the full stroke
    m_sim.plane(top_platen).velocity = vec3::Zero();
    m_stage = stage::done;
    m_loop_started = false;
    report(stage::done, 1);
  }

  /// The record row of the present state (also used by the stages). `platen_speed` [m/s] gives
  /// the inertial number.
  [[nodiscard]] record_row measure(stage at, real platen_speed) const {
    record_row r;
    r.time = m_sim.time();
    r.at = at;
    r.step = m_sim.step_count();
    r.height = m_sim.plane(top_platen).point.z() - m_sim.plane(bottom_platen).point.z();
    r.stroke = at == stage::shear ? m_top0 - m_sim.plane(top_platen).point.z() : 0;
    r.axial_strain = at == stage::shear ? r.stroke / m_shear_height : 0;
    r.top_force = m_sim.plane_load(top_platen).force.z();
    r.bottom_force = -m_sim.plane_load(bottom_platen).force.z();
    r.applied_pressure = applied_pressure();
    r.deviatoric_load = r.top_force - r.applied_pressure * area();
    r.deviatoric_stress = r.deviatoric_load / area();
    const auto& s = m_sim.particles();
    real rho_sum = 0;
    std::size_t membrane = 0, grains = 0;
    real net = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const std::uint32_t g = s.groups[i];
      if ((g & storage::group_membrane) && !(g & storage::group_fixed)) {
        rho_sum += radial_distance(s, i);
        ++membrane;
      } else if (g & storage::group_glass) {
        ++grains;
        net += s.force(i).norm();
      }
    }
    r.membrane_radius = membrane ? rho_sum / static_cast<real>(membrane) : 0;
    if (membrane) {
      // Against the stage's reference: the membrane as built (confine), the start of shearing
      // (shear). The first includes the membrane sinking into the surface voids of the specimen
      // (membrane penetration, as in a laboratory test), the second is the specimen's own.
      const real rin = r.membrane_radius - m_p.membrane_particle_radius;
      const real rin0 = (at == stage::shear ? m_shear_membrane_radius : m_membrane_radius0) - m_p.membrane_particle_radius;
      const real h0 = at == stage::shear ? m_shear_height : m_summary.initial_height;
      r.volumetric_strain = 1 - (rin * rin * r.height) / (rin0 * rin0 * h0);
    }
    r.kinetic_energy = granulartriax::simulation::kinetic_energy(s);
    if (platen_speed > 0)
      r.inertial_number = platen_speed / r.height * m_summary.mean_diameter *
                          std::sqrt(m_paper.table[m_paper.glass].density / m_p.pressure);
    real contact_force = 0;
    std::size_t grain_contacts = 0, contacts_on_grains = 0;
    granulartriax::simulation::for_each_contact(m_sim, [&](const granulartriax::simulation::contact_view& c) {
      const bool gi = s.groups[c.i] & storage::group_glass, gj = s.groups[c.j] & storage::group_glass;
      if (gi && gj) ++grain_contacts;
      if (gi || gj) {
        contact_force += c.force.norm() * ((gi ? 1 : 0) + (gj ? 1 : 0));
        contacts_on_grains += (gi ? 1 : 0) + (gj ? 1 : 0);
      }
    });
    r.contacts = grain_contacts;
    r.coordination_number = grains ? 2 * static_cast<real>(grain_contacts) / static_cast<real>(grains) : 0;
    if (contacts_on_grains && grains && contact_force > 0)
      r.unbalanced_force_ratio = (net / static_cast<real>(grains)) / (contact_force / static_cast<real>(contacts_on_grains));
    return r;
  }

  /// The confinement applied now [Pa] (0 before the confine stage).
  [[nodiscard]] real applied_pressure() const {
    return std::visit([&](const auto& c) -> real {
      if constexpr (std::is_same_v<std::decay_t<decltype(c)>, std::monostate>) return 0;
      else return c.applied_pressure(m_sim);
    }, m_confinement);
  }

  /// Cross-section of the specimen, pi r0^2 [m^2] (r0 = the membrane's inner surface at the start).
  [[nodiscard]] real area() const { return std::numbers::pi_v<real> * area_radius() * area_radius(); }

  /// Throws instability_error naming the grain when one has left the membrane (its centre beyond
  /// the outermost membrane particle's centre) or the space between the platens.
  void check_leaks() const {
    const auto& s = m_sim.particles();
    real outer = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.groups[i] & storage::group_membrane) outer = std::max(outer, radial_distance(s, i));
    if (outer == 0) return;
    const real z0 = m_sim.plane(bottom_platen).point.z(), z1 = m_sim.plane(top_platen).point.z();
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!(s.groups[i] & storage::group_glass)) continue;
      const real rho = radial_distance(s, i), z = s.position.z[i];
      if (rho > outer || z < z0 || z > z1)
        throw instability_error("granulartriax::triaxial" + label_suffix() + ": grain " + std::to_string(s.id[i]) +
                                " leaked out of the membrane at step " + std::to_string(m_sim.step_count()) +
                                " (t = " + std::to_string(m_sim.time()) + " s): at " + std::to_string(1e3 * rho) +
                                " mm from the axis, z = " + std::to_string(1e3 * z) + " mm; the membrane reaches " +
                                std::to_string(1e3 * outer) + " mm, the platens " + std::to_string(1e3 * z0) + " and " +
                                std::to_string(1e3 * z1) + " mm");
    }
  }

  /// The membrane-grain contacts now: id_i the membrane particle, force on it.
  [[nodiscard]] io::contact_dump membrane_contacts() const {
    io::contact_dump d;
    const auto& s = m_sim.particles();
    granulartriax::simulation::for_each_contact(m_sim, [&](const granulartriax::simulation::contact_view& c) {
      const bool mi = s.groups[c.i] & storage::group_membrane, mj = s.groups[c.j] & storage::group_membrane;
      if (mi == mj) return;
      d.id_i.push_back(mi ? s.id[c.i] : s.id[c.j]);
      d.id_j.push_back(mi ? s.id[c.j] : s.id[c.i]);
      d.point.push_back(c.point);
      d.force.push_back(mi ? c.force : vec3(-c.force));
    });
    return d;
  }

  /// The radial force balance of the free membrane now (after build_membrane(); the confinement
  /// term is 0 before confine()). Uses the forces of the last step: the bonds' as the bond list
  /// keeps them, the contacts re-evaluated on a copy of the history, the policy's recomputed.
  [[nodiscard]] membrane_balance membrane_force_balance() const {
    membrane_balance b;
    const auto& s = m_sim.particles();
    const real ax = m_p.specimen.centre_x, ay = m_p.specimen.centre_y;
    auto outward = [&](std::size_t i, const vec3& f) {  // radial component of f at particle i
      const real dx = s.position.x[i] - ax, dy = s.position.y[i] - ay, rho = std::hypot(dx, dy);
      return rho > 0 ? (f.x() * dx + f.y() * dy) / rho : 0;
    };
    auto is_free = [&](std::size_t i) {
      return (s.groups[i] & storage::group_membrane) && !(s.groups[i] & storage::group_fixed);
    };
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!(s.groups[i] & storage::group_membrane)) continue;
      ++(is_free(i) ? b.free_particles : b.ring_particles);
    }
    granulartriax::simulation::for_each_contact(m_sim, [&](const granulartriax::simulation::contact_view& c) {
      const bool mi = s.groups[c.i] & storage::group_membrane, mj = s.groups[c.j] & storage::group_membrane;
      if (mi && mj) {  // the membrane touching itself; c.force acts on i
        if (is_free(c.i)) b.self_contact_inward -= outward(c.i, c.force);
        if (is_free(c.j)) b.self_contact_inward += outward(c.j, c.force);
        return;
      }
      if (!mi && !mj) return;
      const std::size_t m = mi ? c.i : c.j;
      const real f = outward(m, mi ? c.force : vec3(-c.force));
      (is_free(m) ? b.contact_outward : b.ring_contact_outward) += f;
    });
    const index_t* bi = m_bonds.first_data();
    const index_t* bj = m_bonds.second_data();
    for (std::size_t k = 0; k < m_bonds.size(); ++k) {
      const vec3 f = m_bonds.force(k);  // on i; j feels -f
      if (is_free(bi[k])) b.bond_inward -= outward(bi[k], f);
      if (is_free(bj[k])) b.bond_inward += outward(bj[k], f);
    }
    b.confinement_inward = std::visit([&](const auto& c) -> real {
      using C = std::decay_t<decltype(c)>;
      if constexpr (std::is_same_v<C, std::monostate>) return 0;
      else if constexpr (std::is_same_v<C, confinement::follower_pressure>) return c.radial_inward_force(m_sim, ax, ay);
      else return c.radial_inward_force(m_sim);
    }, m_confinement);
    return b;
  }

private:
  static specimen_params with_material(specimen_params s, material::material_id m) {
    s.material = m;
    return s;
  }

  granulartriax::simulation::simulation_params make_simulation_params() const {
    real dt = m_p.time_step;
    if (dt == 0) {
      const auto& g = m_paper.table[m_paper.glass];
      const auto& mm = m_paper.table[m_paper.membrane];
      real r_min = m_plan.front().radius_min;
      for (const auto& l : m_plan) r_min = std::min(r_min, l.radius_min);
      dt = m_p.time_step_fraction *
           std::min(integrate::rayleigh_time_step(r_min, g.youngs_modulus, g.poisson_ratio, g.density),
                    integrate::rayleigh_time_step(m_p.membrane_particle_radius, mm.youngs_modulus, mm.poisson_ratio, mm.density));
    }
    // A grain that leaves the mould's neighbourhood sideways or falls through the floor stops the
    // test at that step (a grain leaking out of the membrane is caught at the next record row).
    const auto& sp = m_p.specimen;
    const real reach = 2 * sp.mould_radius;
    granulartriax::simulation::simulation_params sp_out{.time_step = dt, .gravity = vec3(0, 0, -m_p.gravity),
                                                        .threads = m_p.threads};
    sp_out.domain_min = vec3(sp.centre_x - reach, sp.centre_y - reach, sp.z_bottom - reach);
    sp_out.domain_max = vec3(sp.centre_x + reach, sp.centre_y + reach, std::numeric_limits<real>::infinity());
    sp_out.max_speed = m_p.max_speed;
    sp_out.max_overlap = m_p.max_overlap;
    return sp_out;
  }

  void validate() const {
    const std::string who = "granulartriax::triaxial: ";
    auto positive = [&](real x, const char* name, const char* unit) {
      if (!(x > 0) || !std::isfinite(x))
        throw config_error(who + name + " must be positive, got " + std::to_string(x) + " " + unit);
    };
    positive(m_p.pressure, "pressure", "Pa");
    positive(m_p.ramp_time, "ramp_time", "s");
    positive(m_p.loading_rate, "loading_rate", "m/s");
    positive(m_p.rate_scale, "rate_scale", "");
    positive(m_p.stroke, "stroke", "m");
    positive(m_p.membrane_particle_radius, "membrane_particle_radius", "m");
    positive(m_p.platen_max_speed, "platen_max_speed", "m/s");
    positive(m_p.platen_servo_band, "platen_servo_band", "");
    positive(m_p.wall_servo_gain, "wall_servo_gain", "m/(s Pa)");
    positive(m_p.wall_max_speed, "wall_max_speed", "m/s");
    positive(m_p.equilibrium_ratio, "equilibrium_ratio", "");
    positive(m_p.axial_tolerance, "axial_tolerance", "");
    positive(m_p.time_step_fraction, "time_step_fraction", "");
    positive(m_p.max_speed, "max_speed", "m/s");
    if (!(m_p.max_overlap > 0 && m_p.max_overlap < 1))
      throw config_error(who + "max_overlap must lie in (0, 1), got " + std::to_string(m_p.max_overlap));
    if (!(m_p.hold_time >= 0)) throw config_error(who + "hold_time must be >= 0");
    if (!(m_p.max_hold_time >= m_p.hold_time))
      throw config_error(who + "max_hold_time must be at least hold_time, got " + std::to_string(m_p.max_hold_time) + " s");
    if (m_p.time_step < 0) throw config_error(who + "time_step must be >= 0 (0: automatic)");
    if (m_p.records_per_stage == 0) throw config_error(who + "records_per_stage must be >= 1");
    if (m_p.stroke >= 0.9 * m_p.specimen.amount && m_p.specimen.basis == amount_basis::height)
      throw config_error(who + "stroke " + std::to_string(m_p.stroke) + " m would crush the specimen of height " +
                         std::to_string(m_p.specimen.amount) + " m");
    for (real s : m_p.snapshot_strokes)
      if (!(s >= 0 && s <= m_p.stroke * (1 + 1e-9)))
        throw config_error(who + "snapshot stroke " + std::to_string(s) + " m lies outside [0, stroke = " +
                           std::to_string(m_p.stroke) + " m]");
    // The paper's rule: larger membrane particles leave gaps through which grains escape.
    real r_min = m_plan.front().radius_min;
    for (const auto& l : m_plan) r_min = std::min(r_min, l.radius_min);
    if (m_p.membrane_particle_radius > r_min / 3 * (1 + 1e-9))
      throw config_error(who + "membrane_particle_radius " + std::to_string(m_p.membrane_particle_radius) +
                         " m exceeds a third of the smallest grain radius " + std::to_string(r_min) + " m");
  }

  /// Times a stage from construction to destruction into m_timings.
  class stage_clock {
  public:
    stage_clock(triaxial_test& t, stage at)
        : m_test(t), m_at(at), m_start(std::chrono::steady_clock::now()), m_profile(t.m_sim.profile()),
          m_exceptions(std::uncaught_exceptions()) {}
    stage_clock(const stage_clock&) = delete;
    stage_clock& operator=(const stage_clock&) = delete;
    ~stage_clock() {
      try {
        stage_timing st;
        st.at = m_at;
        st.wall_seconds = granulartriax::simulation::seconds_between(m_start, std::chrono::steady_clock::now());
        st.particles = m_test.m_sim.particles().size();
        st.steps = m_test.m_sim.profile().since(m_profile);
        st.completed = std::uncaught_exceptions() == m_exceptions;
        m_test.m_timings.push_back(std::move(st));
      } catch (...) {  // timing is a report: never let it replace the error that ends a stage
      }
    }

  private:
    triaxial_test& m_test;
    stage m_at;
    std::chrono::steady_clock::time_point m_start;
    granulartriax::simulation::step_profile m_profile;
    int m_exceptions;
  };

  void expect(stage s, const char* what) const {
    if (m_unusable)
      throw config_error(std::string("granulartriax::triaxial: ") + what + "() on a test whose resume() failed: make a new one");
    if (m_stage != s)
      throw config_error(std::string("granulartriax::triaxial: ") + what + "() called in stage '" + stage_name(m_stage) +
                         "', but it belongs to stage '" + stage_name(s) + "'");
  }

  [[nodiscard]] std::string label_suffix() const { return m_p.label.empty() ? "" : " (" + m_p.label + ")"; }

  void add_mould_and_floor() {
    const auto& sp = m_p.specimen;
    m_sim.add_plane({.name = "bottom_platen", .point = vec3(sp.centre_x, sp.centre_y, sp.z_bottom),
                     .normal = vec3::UnitZ(), .material = m_paper.loading_plate});
    m_sim.add_cylinder({.name = "mould", .centre_x = sp.centre_x, .centre_y = sp.centre_y,
                        .radius = sp.mould_radius, .material = m_paper.loading_plate});
    const auto& s = m_sim.particles();
    m_summary.grains = s.size();
    real d = 0;
    for (std::size_t i = 0; i < s.size(); ++i) d += 2 * s.radius[i];
    m_summary.mean_diameter = d / static_cast<real>(s.size());
    m_summary.time_step = m_sim.time_step();
  }

  /// The top platen on the highest grain, a settle, the consolidated snapshot.
  void finish_consolidation() {
    const auto& s = m_sim.particles();
    if (m_phase != consolidation::platen) {
      real top = m_p.specimen.z_bottom;
      for (std::size_t i = 0; i < s.size(); ++i) top = std::max(top, s.position.z[i] + s.radius[i]);
      m_sim.add_plane({.name = "top_platen", .point = vec3(m_p.specimen.centre_x, m_p.specimen.centre_y, top),
                       .normal = -vec3::UnitZ(), .material = m_paper.loading_plate});
      m_phase = consolidation::platen;
      m_settle_from = {m_sim.time(), m_sim.step_count()};
    }
    settle(m_sim, m_p.platen_settle, m_settle_from, [this] { checkpoint_point(); });
    const real top = m_sim.plane(top_platen).point.z();  // the platen stays where it was laid
    m_summary.initial_height = top - m_p.specimen.z_bottom;
    real volume = 0;
    for (std::size_t i = 0; i < s.size(); ++i) volume += 4.0 / 3.0 * std::numbers::pi_v<real> * std::pow(s.radius[i], 3);
    const real R = m_p.specimen.mould_radius;
    m_summary.packing_fraction = volume / (std::numbers::pi_v<real> * R * R * m_summary.initial_height);
    if (!m_p.output_dir.empty()) {
      const std::string path = file("consolidated.csv");
      io::write_snapshot_csv(path, io::snapshot_of(s),
                             "consolidated specimen" + label_suffix() + ": platens at z = " +
                                 std::to_string(m_p.specimen.z_bottom) + " and " + std::to_string(top) +
                                 " m, mould radius " + std::to_string(R) + " m");
      m_summary.files.push_back(path);
    }
    m_stage = stage::membrane;
    report(stage::consolidate, 1);
  }

  [[nodiscard]] real area_radius() const { return m_membrane_radius0 - m_p.membrane_particle_radius; }

  [[nodiscard]] real radial_distance(const storage::particle_store& s, std::size_t i) const {
    return std::hypot(s.position.x[i] - m_p.specimen.centre_x, s.position.y[i] - m_p.specimen.centre_y);
  }

  /// Sets the top platen's speed from the axial stress error: v = v_max clamp(e / (band P A)),
  /// upwards when the specimen pushes harder than `pressure` asks.
  void servo_top_platen(real pressure) {
    const real target = pressure * area();
    const real error = m_sim.plane_load(top_platen).force.z() - target;
    const real band = m_p.platen_servo_band * m_p.pressure * area();
    m_sim.plane(top_platen).velocity = vec3(0, 0, m_p.platen_max_speed * std::clamp(error / band, real(-1), real(1)));
  }

  /// A servo wall spans the free membrane rings: from half a pitch above the bottom ring to half a
  /// pitch below the top one, which moves with the top platen.
  void follow_platens_with_wall() {
    if (m_p.confinement != confinement_model::servo_cylinder || m_sim.cylinders() == 0) return;
    auto& w = m_sim.cylinder(m_sim.cylinders() - 1);
    const real edge = m_p.membrane_particle_radius + 0.5 * m_membrane_pitch;
    w.z_min = m_sim.plane(bottom_platen).point.z() + edge;
    w.z_max = m_sim.plane(top_platen).point.z() - edge;
  }

  /// Creates record.csv (`listed`: and adds it to the summary's files).
  void open_recorder(bool listed) {
    if (!m_p.output_dir.empty() && !m_recorder.is_open()) {
      m_recorder = recorder(file("record.csv"));
      if (listed) m_summary.files.push_back(m_recorder.path());
    }
  }

  /// Emplaces and installs the chosen confinement, its ramp starting at m_confine_t0.
  void install_confinement() {
    const confinement::linear_ramp ramp{m_confine_t0, m_p.ramp_time};
    if (m_p.confinement == confinement_model::radial_body_force) {
      m_confinement.template emplace<confinement::radial_body_force>(confinement::radial_body_force_params{
          .pressure = m_p.pressure,
          .initial_radius = m_membrane_radius0,
          .initial_height = m_summary.initial_height,
          .loaded_radius = area_radius(),
          .ramp = ramp,
          .axis_x = m_p.specimen.centre_x,
          .axis_y = m_p.specimen.centre_y,
          .top_platen = top_platen,
          .bottom_platen = bottom_platen});
    } else if (m_p.confinement == confinement_model::servo_cylinder) {
      m_confinement.template emplace<confinement::servo_cylinder>(confinement::servo_cylinder_params{
          .pressure = m_p.pressure,
          .gain = m_p.wall_servo_gain,
          .max_speed = m_p.wall_max_speed,
          .ramp = ramp,
          .cylinder = m_sim.cylinders() - 1,
          .top_platen = top_platen,
          .bottom_platen = bottom_platen,
          .surface_offset = 2 * m_p.membrane_particle_radius});
    } else {
      m_confinement.template emplace<confinement::follower_pressure>(
          confinement::follower_pressure_params{.pressure = m_p.pressure, .ramp = ramp,
                                                .area_scale = area_radius() / m_membrane_radius0},
          m_triangles);
    }
    std::visit([&](auto& c) {
      if constexpr (!std::is_same_v<std::decay_t<decltype(c)>, std::monostate>) c.install(m_sim);
    }, m_confinement);
  }

  /// The simulation's warnings (a coarse time step) into the summary, each once.
  void take_simulation_warnings() {
    for (const auto& w : m_sim.warnings())
      if (std::find(m_summary.warnings.begin(), m_summary.warnings.end(), w) == m_summary.warnings.end())
        m_summary.warnings.push_back(w);
  }
  /// Takes the simulation's warnings when a stage ends, normally or by an exception: the tool runs
  /// the stages one by one, then prints the summary's warnings.
  struct warnings_at_exit {
    triaxial_test& test;
    ~warnings_at_exit() { test.take_simulation_warnings(); }
  };

  /// Called at the end of every step of a stage's loop: a checkpoint when one is due or a stop
  /// was asked for (then interrupted_error).
  void checkpoint_point() {
    const bool stop = m_ckpt.stop_requested && m_ckpt.stop_requested();
    bool due = stop;
    if (m_ckpt.every_steps > 0 && m_sim.step_count() % m_ckpt.every_steps == 0) due = true;
    if (m_ckpt.every_seconds > 0 && m_sim.step_count() % 64 == 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - m_ckpt_last).count() >= m_ckpt.every_seconds)
      due = true;
    if (!due) return;
    if (checkpoint_directory().empty()) {
      if (stop)
        throw interrupted_error("granulartriax::triaxial" + label_suffix() + ": stopped on request at step " +
                                std::to_string(m_sim.step_count()) + " (no output folder: no checkpoint written)");
      return;
    }
    const std::string path = write_checkpoint();
    if (stop)
      throw interrupted_error("granulartriax::triaxial" + label_suffix() + ": stopped on request at step " +
                              std::to_string(m_sim.step_count()) + " (t = " + std::to_string(m_sim.time()) +
                              " s, stage " + stage_name(m_stage) + "); checkpoint " + path);
  }

  /// Layout of the test's part of a checkpoint (io::checkpoint_version covers the file).
  static constexpr std::uint32_t triaxial_layout = 2;

  std::string checkpoint_payload() const {
    binary_writer w;
    w.tag("TRIX");
    w.put(triaxial_layout);
    w.put_string(m_ckpt.note);
    w.put_string(parameter_text(m_p, m_sim.time_step()));
    w.put(m_sim.prepared() ? m_sim.threads() : 0);
    w.put(m_stage);
    w.put<std::uint8_t>(m_loop_started ? 1 : 0);
    w.put(m_phase);
    w.put(m_settle_from);
    w.put(m_confine_t0);
    w.put(m_top0);
    w.put(m_shear_height);
    w.put(m_shear_membrane_radius);
    w.put<std::uint64_t>(m_snapshot_next);
    w.put<std::uint8_t>(m_warned ? 1 : 0);
    w.put(m_membrane_radius0);
    w.put(m_membrane_pitch);
    w.put(m_peak_overlap);
    write_summary(w, m_summary);
    write_record_rows(w, m_rows);
    w.put<std::uint64_t>(m_balance_rows);
    std::error_code ec;
    const std::string balance = m_p.output_dir.empty() ? std::string() : file("membrane_balance.csv");
    w.put<std::uint64_t>(m_balance_rows > 0 ? std::filesystem::file_size(balance, ec) : 0);
    w.put<std::uint8_t>(m_recorder.is_open() ? 1 : 0);
    m_sim.save_state(w);
    w.tag("BOND");
    std::vector<particle_id> bond_i, bond_j;
    std::vector<real> bond_rest, bond_spring;
    for (const bond::bond_state& b : m_bonds.state()) {
      bond_i.push_back(b.id_i);
      bond_j.push_back(b.id_j);
      bond_rest.push_back(b.rest_length);
      bond_spring.insert(bond_spring.end(), {b.spring.x(), b.spring.y(), b.spring.z()});
    }
    w.put_array(bond_i);
    w.put_array(bond_j);
    w.put_array(bond_rest);
    w.put_array(bond_spring);
    std::vector<real> bond_force;
    for (std::size_t b = 0; b < m_bonds.size(); ++b) {
      const vec3 f = m_bonds.force(b);
      bond_force.insert(bond_force.end(), {f.x(), f.y(), f.z()});
    }
    w.put_array(bond_force);
    const auto* servo = std::get_if<confinement::servo_cylinder>(&m_confinement);
    w.put<real>(servo ? servo->measured_pressure() : 0);
    w.tag("TRIS");
    // The triangles in use: the follower's (kept right through re-sorts) once installed.
    const auto* follower = std::get_if<confinement::follower_pressure>(&m_confinement);
    const auto& triangles = follower ? follower->triangles() : m_triangles;
    std::vector<std::array<particle_id, 3>> ids;
    const auto& st = m_sim.particles();
    if (follower || (m_stage == stage::confine && !m_loop_started))
      for (const auto& t : triangles) ids.push_back({st.id[t[0]], st.id[t[1]], st.id[t[2]]});
    w.put_array(ids);
    return w.take();
  }

  /// Keeps the largest overlap ratio of the steps since the last record row.
  /// The worst overlap of the steps since the last note (simulation::peak_overlap_ratio()).
  void note_overlap() {
    m_peak_overlap = std::max(m_peak_overlap, m_sim.peak_overlap_ratio());
    m_sim.reset_peak_overlap();
  }

  /// How many steps a stage's loop may run at once (simulation::run(), where each step does the
  /// next one's drift; the same bits as one at a time) before it must look at the specimen: up
  /// to the next record (a step count that `every` divides), the next checkpoint check (every
  /// every_steps, and every 64 steps for every_seconds; a stop request waits at most 64 steps),
  /// and `most` (the steps the loop knows nothing else happens in); at least 1.
  [[nodiscard]] std::size_t steps_before_look(std::size_t every, std::size_t most) const {
    const std::size_t step = m_sim.step_count();
    std::size_t steps = std::min<std::size_t>({most, every - step % every, 64 - step % 64});
    if (m_ckpt.every_steps > 0) steps = std::min(steps, m_ckpt.every_steps - step % m_ckpt.every_steps);
    return std::max<std::size_t>(steps, 1);
  }
  [[nodiscard]] real current_overlap_ratio() const {
    return std::max(m_sim.pair_stats().worst_overlap_ratio, m_sim.wall_stats().worst_overlap_ratio);
  }

  const record_row& record(stage at, real platen_speed) {
    check_leaks();
    m_rows.push_back(measure(at, platen_speed));
    m_rows.back().peak_overlap_ratio = std::max(m_peak_overlap, current_overlap_ratio());
    m_peak_overlap = 0;
    m_summary.peak_overlap_ratio = std::max(m_summary.peak_overlap_ratio, m_rows.back().peak_overlap_ratio);
    m_recorder.write(m_rows.back());
    return m_rows.back();
  }

  void report(stage at, real fraction) {
    if (!m_progress) return;
    progress_info i;
    i.at = at;
    i.fraction = fraction;
    i.time = m_sim.time();
    i.stroke = m_rows.empty() ? 0 : m_rows.back().stroke;
    i.row = m_rows.empty() ? nullptr : &m_rows.back();
    m_progress(i);
  }

  [[nodiscard]] std::string file(const std::string& name) const {
    return (std::filesystem::path(m_p.output_dir) / name).string();
  }

  void write_snapshot(real stroke) {
    if (m_p.output_dir.empty()) return;
    char stem[64];
    std::snprintf(stem, sizeof stem, "stroke_%05.2fmm", 1e3 * stroke);
    const io::snapshot snap = io::snapshot_of(m_sim.particles());
    const std::string comment = "triaxial test" + label_suffix() + " at stroke " + std::to_string(1e3 * stroke) +
                                " mm, t = " + std::to_string(m_sim.time()) + " s; membrane species " +
                                std::to_string(membrane_species);
    const std::string csv = file(std::string("particles_") + stem + ".csv");
    const std::string vtu = file(std::string("particles_") + stem + ".vtu");
    const std::string contacts = file(std::string("membrane_contacts_") + stem + ".csv");
    io::write_snapshot_csv(csv, snap, comment);
    io::write_particles_vtu(vtu, snap);
    io::write_contact_csv(contacts, membrane_contacts(), comment + "; id_i = membrane particle, force on it");
    m_summary.files.insert(m_summary.files.end(), {csv, vtu, contacts});
    append_balance(stroke);
  }

  /// One row of membrane_balance.csv (written with its header at the first snapshot).
  void append_balance(real stroke) {
    const std::string path = file("membrane_balance.csv");
    const bool first = m_balance_rows++ == 0;
    const membrane_balance b = membrane_force_balance();
    std::string row;
    if (first) {
      row = "# triaxial test" + label_suffix() +
            ": radial force balance of the free membrane particles at each snapshot [N] (docs/pressure.md)\n"
            "stroke_mm,time,contact_outward,confinement_inward,bond_inward,self_contact_inward,residual,"
            "ring_contact_outward,free_particles,ring_particles\n";
      m_summary.files.push_back(path);
    }
    char buf[512];
    std::snprintf(buf, sizeof buf, "%.6f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%zu,%zu\n", 1e3 * stroke,
                  m_sim.time(), b.contact_outward, b.confinement_inward, b.bond_inward, b.self_contact_inward,
                  b.residual(), b.ring_contact_outward, b.free_particles, b.ring_particles);
    row += buf;
    std::ofstream out(path, first ? std::ios::trunc : std::ios::app);
    out << row;
    out.close();
    if (!out) throw io_error(path, 0, "", "write failed (disk full?)");
  }

  triaxial_params m_p;
  progress_callback m_progress;
  material::paper_materials m_paper;
  std::vector<layer_plan> m_plan;
  sim_type m_sim;
  bond::bond_list m_bonds;
  std::vector<std::array<index_t, 3>> m_triangles;
  std::variant<std::monostate, confinement::radial_body_force, confinement::follower_pressure,
               confinement::servo_cylinder>
      m_confinement;
  recorder m_recorder;
  std::vector<record_row> m_rows;
  triaxial_summary m_summary;
  std::size_t m_balance_rows = 0;
  stage m_stage = stage::consolidate;
  std::vector<stage_timing> m_timings;
  /// Where consolidate() is: a checkpoint inside it resumes the right settle.
  enum class consolidation : std::uint8_t { not_started, pour, platen };
  consolidation m_phase = consolidation::not_started;
  settle_start m_settle_from;
  bool m_loop_started = false;   ///< the current stage's set-up is done and its loop is running
  real m_confine_t0 = 0;         ///< start of the confinement ramp [s]
  real m_peak_overlap = 0;       ///< largest overlap ratio since the last record row [-]
  std::size_t m_snapshot_next = 0;
  bool m_warned = false;
  checkpoint_options m_ckpt;
  std::chrono::steady_clock::time_point m_ckpt_last = std::chrono::steady_clock::now();
  std::size_t m_checkpoints_written = 0;
  bool m_resumed = false;
  bool m_unusable = false;  ///< a resume() failed half-way
  real m_membrane_radius0 = 0;
  real m_membrane_pitch = 0;  ///< axial distance between membrane rings [m]
  real m_top0 = 0;
  real m_shear_height = 0, m_shear_membrane_radius = 0;  ///< at the start of shearing [m]
};

} // namespace granulartriax::triaxial
