// SPDX-License-Identifier: MIT
// The triaxial protocol (paper §3): consolidate in the mould -> membrane -> confine -> shear,
// over its confinement, membrane builder and bond law, with its recorder and snapshots.
#pragma once

#include <granulartriax/bond/attach.hpp>
#include <granulartriax/bond/bond_list.hpp>
#include <granulartriax/bond/concepts.hpp>
#include <granulartriax/bond/linear_bond.hpp>
#include <granulartriax/confinement/concepts.hpp>
#include <granulartriax/core/error.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/io/snapshot_csv.hpp>
#include <granulartriax/material/presets.hpp>
#include <granulartriax/membrane/concepts.hpp>
#include <granulartriax/membrane/hexagonal_membrane.hpp>
#include <granulartriax/membrane/platen_tie.hpp>
#include <granulartriax/simulation/simulation.hpp>
#include <granulartriax/triaxial/checkpoint_fields.hpp>
#include <granulartriax/triaxial/confine_stage.hpp>
#include <granulartriax/triaxial/consolidation.hpp>
#include <granulartriax/triaxial/measurements.hpp>
#include <granulartriax/triaxial/membrane_stage.hpp>
#include <granulartriax/triaxial/parameters.hpp>
#include <granulartriax/triaxial/protocol_checkpoint.hpp>
#include <granulartriax/triaxial/protocol_setup.hpp>
#include <granulartriax/triaxial/recorder.hpp>
#include <granulartriax/triaxial/settle.hpp>
#include <granulartriax/triaxial/shear_schedule.hpp>
#include <granulartriax/triaxial/snapshot_files.hpp>
#include <granulartriax/triaxial/specimen.hpp>
#include <granulartriax/triaxial/stage_clock.hpp>
#include <granulartriax/triaxial/stage_warnings.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace granulartriax::triaxial {

/// The staged triaxial protocol over its policies: `Confinement` confines the specimen
/// (confinement::ConfinementPolicy), `Membrane` lays out the membrane around it
/// (membrane::CylinderMembraneBuilder), `Bond` bonds the membrane (bond::DescribedBondLaw), and
/// `Policies` composes the simulation. Stages run in order, each once: consolidate() (or
/// use_consolidated()), build_membrane(), confine(), shear(); run() does them all. Not copyable
/// or movable: the simulation's hooks point at its bond list and its confinement.
template <class Confinement, membrane::CylinderMembraneBuilder Membrane = membrane::hexagonal_membrane,
          bond::DescribedBondLaw Bond = bond::linear_bond,
          class Policies = granulartriax::simulation::default_policies>
requires confinement::ConfinementPolicy<Confinement>
class triaxial_protocol {
public:
  using sim_type = granulartriax::simulation::simulation<Policies>;
  using params_type = basic_triaxial_params<Bond>;
  using confinement_type = Confinement;
  using progress_callback = std::function<void(const progress_info&)>;
  static_assert(confinement::ConfinementPolicyFor<Confinement, sim_type>,
                "the confinement policy's members must accept this protocol's simulation");
  static constexpr std::size_t bottom_platen = 0, top_platen = 1;

  /// `confinement`: the policy as the user configured it (install() sets it up from the
  /// specimen when the confine stage begins).
  explicit triaxial_protocol(params_type p, progress_callback progress = {}, Confinement confinement = {})
      : m_p(std::move(p)), m_progress(std::move(progress)),
        m_paper(material::paper_table_1(m_p.youngs_scale)),
        m_plan(plan_specimen(with_material(m_p.specimen, m_paper.glass), m_paper.table)),
        m_sim(m_paper.table, simulation_params_of(m_p, m_paper, m_plan)),
        m_confinement(std::move(confinement)) {
    validate_params(m_p, m_plan);
    m_p.specimen.material = m_paper.glass;
    // Progress while the pour settles (its length is not known beforehand: a fraction that
    // approaches 0.8 with the time constant min_time).
    if (m_progress)
      m_sim.add_observer(1000, [this](const sim_type& s) {
        if (m_s.at == stage::consolidate)
          report(stage::consolidate,
                 0.8 * (1 - std::exp(-s.time() / std::max<real>(m_p.pour.min_time, 1e-3))));
      });
    if (!m_p.output_dir.empty()) std::filesystem::create_directories(m_p.output_dir);
  }
  triaxial_protocol(const triaxial_protocol&) = delete;
  triaxial_protocol& operator=(const triaxial_protocol&) = delete;

  [[nodiscard]] sim_type& sim() noexcept { return m_sim; }
  [[nodiscard]] const sim_type& sim() const noexcept { return m_sim; }
  [[nodiscard]] const params_type& params() const noexcept { return m_p; }
  [[nodiscard]] const triaxial_summary& summary() const noexcept { return m_s.summary; }
  [[nodiscard]] const std::vector<record_row>& rows() const noexcept { return m_s.rows; }
  [[nodiscard]] const bond::bond_list& bonds() const noexcept { return m_bonds; }
  [[nodiscard]] const Confinement& confinement() const noexcept { return m_confinement; }
  [[nodiscard]] stage current_stage() const noexcept { return m_s.at; }
  /// Every stage this process ran (or started), in order, with its wall time by phase.
  [[nodiscard]] const std::vector<stage_timing>& stage_timings() const noexcept { return m_timings; }
  [[nodiscard]] const material::paper_materials& materials() const noexcept { return m_paper; }

  /// All stages (or, after resume(), the rest of them).
  void run() {
    if (m_s.at == stage::consolidate) consolidate();
    if (m_s.at == stage::membrane) build_membrane();
    if (m_s.at == stage::confine) confine();
    if (m_s.at == stage::shear) shear();
  }

  /// Sets when and where checkpoints are written; they are written from within the stages'
  /// loops (the settles of consolidate, confine, shear) at the end of a step. Throws
  /// config_error on keep = 0 or a negative interval.
  void set_checkpoints(checkpoint_options o) {
    if (o.keep == 0) throw config_error("granulartriax::triaxial: checkpoint keep must be >= 1");
    if (!(o.every_seconds >= 0))
      throw config_error("granulartriax::triaxial: checkpoint every_seconds must be >= 0");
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
    if (dir.empty())
      throw config_error("granulartriax::triaxial: no checkpoint directory (no output_dir either)");
    if (m_s.at == stage::consolidate && m_s.phase == consolidation::not_started)
      throw config_error("granulartriax::triaxial: nothing to checkpoint before consolidate()");
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw io_error(dir, 0, "", "cannot create the checkpoint folder: " + ec.message());
    // A new run must not mix its checkpoints with an earlier run's (pruning would keep theirs).
    if (!m_resumed && m_checkpoints_written == 0 && !io::list_checkpoints(dir).empty())
      throw config_error("granulartriax::triaxial" + label_suffix() + ": " + dir +
                         " holds checkpoints of an earlier run (" +
                         io::list_checkpoints(dir).front().filename().string() +
                         "): resume that run, or remove them to start anew");
    const std::string path = store_checkpoint(dir, m_sim.step_count(), checkpoint_payload(), m_ckpt.keep);
    m_ckpt_last = std::chrono::steady_clock::now();
    ++m_checkpoints_written;
    return path;
  }
  /// Checkpoints written by this object.
  [[nodiscard]] std::size_t checkpoints_written() const noexcept { return m_checkpoints_written; }

  /// The note stored in a checkpoint payload (triaxial::checkpoint_note).
  [[nodiscard]] static std::string checkpoint_note(const std::string& payload, const std::string& source) {
    return triaxial::checkpoint_note(payload, source);
  }

  /// Continues from a checkpoint payload (io::read_checkpoint_file): call it on a protocol made
  /// with the same parameters and policies, before any stage, then run() (or the stages still to
  /// come). With the same thread count the rest of the run is bitwise the one the checkpoint
  /// interrupted; record.csv is rewritten to the rows recorded up to the checkpoint and
  /// membrane_balance.csv cut back to them, so neither has a duplicate or missing row. Throws
  /// config_error naming the first parameter that differs, io_error on a payload that does not fit.
  void resume(const std::string& payload, const std::string& source) {
    try {
      resume_from(payload, source);
    } catch (...) {
      m_unusable = true;  // partly restored: no stage may run on it
      throw;
    }
  }
  /// Whether this protocol continues a checkpoint.
  [[nodiscard]] bool resumed() const noexcept { return m_resumed; }

  /// Pours the specimen into the mould under gravity until it settles (m_p.pour; the grains'
  /// friction times m_p.pour_friction_scale), restores Table 1, lays the top platen on the highest
  /// grain, settles again (m_p.platen_settle). Writes consolidated.csv, for use_consolidated().
  void consolidate() {
    const stage_warnings take_warnings(m_s.summary.warnings, m_sim);
    expect(stage::consolidate, "consolidate");
    const stage_clock timing(m_timings, m_sim, stage::consolidate);
    if (m_s.phase == consolidation::not_started) {
      for (const auto& q : insert_specimen(m_p.specimen, m_paper.table)) m_sim.add_particle(q);
      add_mould_and_floor();
      report(stage::consolidate, 0);
      m_s.phase = consolidation::pour;
      m_s.settle_from = {m_sim.time(), m_sim.step_count()};
    }
    if (m_s.phase == consolidation::pour) {  // (a resumed pour lowers it again: not in the state)
      scale_grain_friction(m_sim, m_paper.table, m_paper.glass, m_p.pour_friction_scale);
      settle(m_sim, m_p.pour, m_s.settle_from, [this] { checkpoint_point(); });
    }
    finish_consolidation();
  }

  /// Starts from a consolidated specimen (a snapshot CSV written by consolidate(), or any packing
  /// of grains resting on z = specimen.z_bottom inside the mould): positions, radii and species
  /// from the file, at rest. Then the top platen is laid on it as in consolidate().
  void use_consolidated(const io::snapshot& s, const std::string& source = "snapshot") {
    expect(stage::consolidate, "use_consolidated");
    const stage_clock timing(m_timings, m_sim, stage::consolidate);
    if (m_s.phase != consolidation::not_started)
      throw config_error("granulartriax::triaxial: use_consolidated() after the consolidation began");
    for (const auto& q : consolidated_grains(s, m_p.specimen, m_paper.glass, source)) m_sim.add_particle(q);
    add_mould_and_floor();
    m_s.phase = consolidation::pour;  // (none: the file is the poured specimen)
    finish_consolidation();
  }

  /// Takes the mould away and builds the membrane around the specimen (Membrane: by default
  /// hexagonal close packing of radius-r_m particles on the cylinder just outside the outermost
  /// grain, from the bottom platen to the top one, bonded to their six neighbours), end rings
  /// clamped to the platens, bonds acting with the law m_p.bond.
  void build_membrane() {
    const stage_warnings take_warnings(m_s.summary.warnings, m_sim);
    expect(stage::membrane, "build_membrane");
    const stage_clock timing(m_timings, m_sim, stage::membrane);
    built_membrane m =
        build_membrane_around<Membrane>(m_sim, m_bonds, m_p.bond, m_p.specimen, m_p.membrane_particle_radius,
                                        m_paper.membrane, bottom_platen, top_platen);
    m_triangles = std::move(m.triangles);
    m_s.membrane_pitch = m.ring_pitch;
    m_s.membrane_radius0 = m.radius;
    m_s.summary.initial_radius = area_radius();  // r0: the membrane's inner surface
    m_s.summary.membrane_particles = m.particles;
    m_s.summary.bonds = m.bonds;
    m_s.at = stage::confine;
    report(stage::membrane, 1);
  }

  /// Ramps the confinement up over ramp_time, then holds it until the specimen is in equilibrium
  /// (unbalanced-force ratio <= equilibrium_ratio; with the isotropic servo, the axial stress
  /// within axial_tolerance of P; the policy holding P within axial_tolerance) and hold_time has
  /// passed. convergence_error after max_hold_time.
  void confine() {
    const stage_warnings take_warnings(m_s.summary.warnings, m_sim);
    expect(stage::confine, "confine");
    const stage_clock timing(m_timings, m_sim, stage::confine);
    if (!m_s.loop_started) {
      m_s.confine_t0 = m_sim.time();
      m_confinement.prepare(m_sim, confinement_frame());
      install_confinement();
      open_recorder(true);
      m_s.loop_started = true;
    }
    const real t0 = m_s.confine_t0;
    const real dt = m_sim.time_step();
    const real t_ramp_end = t0 + m_p.ramp_time, t_limit = t_ramp_end + m_p.max_hold_time;
    const auto every =
        std::max<std::size_t>(1, static_cast<std::size_t>((m_p.ramp_time + m_p.hold_time) / dt /
                                                          static_cast<real>(m_p.records_per_stage)));
    // Whether the record of this step shows the specimen in equilibrium.
    auto equilibrated = [&] {
      const record_row& r = record(stage::confine, 0);
      report(stage::confine, std::min<real>(1, (m_sim.time() - t0) / (m_p.ramp_time + m_p.hold_time)));
      if (m_sim.time() < t_ramp_end + m_p.hold_time) return false;
      // A servo-controlled confinement holds P only as well as its control: wait until it does.
      return confine_equilibrium::of(m_p).reached(
          r, area(), m_confinement.holds_pressure(m_sim, m_p.axial_tolerance), m_sim.time(), t_limit,
          "granulartriax::triaxial" + label_suffix());
    };
    // Several steps at a time (steps_before_look()) unless a servo acts after every step.
    const bool servo = m_p.axial == axial_control::isotropic || Confinement::follows_every_step;
    m_sim.reset_peak_overlap();
    for (;;) {
      m_sim.run(servo ? 1 : steps_before_look(every, std::numeric_limits<std::size_t>::max()));
      note_overlap();
      if (m_p.axial == axial_control::isotropic) servo_top_platen(applied_pressure());
      m_confinement.after_steps(m_sim);
      if (m_sim.step_count() % every == 0 && equilibrated()) break;
      checkpoint_point();
    }
    m_sim.plane(top_platen).velocity = vec3::Zero();
    m_s.at = stage::shear;
    m_s.loop_started = false;
  }

  /// Moves the top platen down at loading_rate x rate_scale until the stroke is reached, the
  /// bottom platen fixed, neither rotating; snapshots at the snapshot strokes.
  void shear() {
    const stage_warnings take_warnings(m_s.summary.warnings, m_sim);
    expect(stage::shear, "shear");
    const stage_clock timing(m_timings, m_sim, stage::shear);
    const real v = m_p.loading_rate * m_p.rate_scale;
    const real dt = m_sim.time_step();
    const auto every = std::max<std::size_t>(
        1, static_cast<std::size_t>(m_p.stroke / v / dt / static_cast<real>(m_p.records_per_stage)));
    const shear_schedule schedule(v, dt, m_p.stroke, m_p.snapshot_strokes);
    std::size_t& next = m_s.snapshot_next;
    auto snapshots_due = [&](real stroke) {
      schedule.write_due(stroke, next, [this](real s) { write_snapshot(s); });
    };
    if (!m_s.loop_started) {
      open_recorder(true);
      m_s.top0 = m_sim.plane(top_platen).point.z();
      m_s.shear_height = m_s.top0 - m_sim.plane(bottom_platen).point.z();
      m_s.shear_membrane_radius = measure(stage::confine, 0).membrane_radius;
      m_sim.plane(top_platen).velocity = vec3(0, 0, -v);
      next = 0;
      m_s.warned = false;
      record(stage::shear, v);
      snapshots_due(0);
      m_s.loop_started = true;
    }
    // Several steps at a time (steps_before_look()), all of them short of the next snapshot and
    // of the end (shear_schedule); one at a time when the confinement follows every step.
    m_sim.reset_peak_overlap();
    for (;;) {
      std::size_t steps = 1;
      if (!Confinement::follows_every_step)
        steps = steps_before_look(
            every, schedule.steps_before_event(m_s.top0 - m_sim.plane(top_platen).point.z(), next));
      m_sim.run(steps);
      note_overlap();
      m_confinement.after_steps(m_sim);
      const real stroke = m_s.top0 - m_sim.plane(top_platen).point.z();
      const bool end = schedule.at_end(stroke);
      if (m_sim.step_count() % every == 0 || end) {
        const record_row& r = record(stage::shear, v);
        m_s.summary.max_inertial_number = std::max(m_s.summary.max_inertial_number, r.inertial_number);
        m_s.summary.peak_deviatoric_load = std::max(m_s.summary.peak_deviatoric_load, r.deviatoric_load);
        if (r.inertial_number > 1e-3 && !m_s.warned) {
          m_s.warned = true;
          m_s.summary.warnings.push_back(
              "inertial number " + std::to_string(r.inertial_number) +
              " exceeds 1e-3: the shearing is no longer quasi-static (lower rate_scale)");
        }
        report(stage::shear, std::min<real>(1, stroke / m_p.stroke));
      }
      if (end) break;
      snapshots_due(stroke);
      checkpoint_point();
    }
    schedule.write_rest(next, [this](real s) { write_snapshot(s); });  // those at the full stroke
    m_sim.plane(top_platen).velocity = vec3::Zero();
    m_s.at = stage::done;
    m_s.loop_started = false;
    report(stage::done, 1);
  }

  /// The record row of the present state (also the stages'); `platen_speed` [m/s]: inertial number.
  [[nodiscard]] record_row measure(stage at, real platen_speed) const {
    return measure_record(m_sim, m_p, m_s, bottom_platen, top_platen, m_paper.table[m_paper.glass].density,
                          at, platen_speed, applied_pressure(), area());
  }

  /// The confinement applied now [Pa] (0 before the confine stage installs it).
  [[nodiscard]] real applied_pressure() const {
    return m_installed ? m_confinement.applied_pressure(m_sim) : 0;
  }

  /// Cross-section of the specimen, pi r0^2 [m^2] (r0 = the membrane's inner surface at the start).
  [[nodiscard]] real area() const { return std::numbers::pi_v<real> * area_radius() * area_radius(); }
  [[nodiscard]] real area_radius() const { return m_s.membrane_radius0 - m_p.membrane_particle_radius; }

  [[nodiscard]] real radial_distance(const storage::particle_store& s, std::size_t i) const {
    return triaxial::radial_distance(s, i, m_p.specimen.centre_x, m_p.specimen.centre_y);
  }

  /// Throws instability_error naming the grain when one has left the membrane (its centre beyond
  /// the outermost membrane particle's centre) or the space between the platens.
  void check_leaks() const {
    triaxial::check_leaks(m_sim, m_p.specimen.centre_x, m_p.specimen.centre_y, bottom_platen, top_platen,
                          "granulartriax::triaxial" + label_suffix());
  }

  /// The membrane-grain contacts now: id_i the membrane particle, force on it.
  [[nodiscard]] io::contact_dump membrane_contacts() const { return triaxial::membrane_contacts(m_sim); }

  /// The radial force balance of the free membrane now (after build_membrane(); the confinement
  /// term is 0 before confine()). Uses the forces of the last step: the bonds' as the bond list
  /// keeps them, the contacts re-evaluated on a copy of the history, the policy's recomputed.
  [[nodiscard]] membrane_balance membrane_force_balance() const {
    return triaxial::membrane_force_balance(m_sim, m_bonds, m_p.specimen.centre_x, m_p.specimen.centre_y,
                                            m_installed ? m_confinement.radial_inward_force(m_sim) : 0);
  }

private:
  static specimen_params with_material(specimen_params s, material::material_id m) {
    s.material = m;
    return s;
  }

  /// What the confinement policy is set up from.
  [[nodiscard]] confinement::confinement_frame confinement_frame() const {
    return {.pressure = m_p.pressure,
            .ramp = confinement::linear_ramp{m_s.confine_t0, m_p.ramp_time},
            .membrane_radius = m_s.membrane_radius0,
            .particle_radius = m_p.membrane_particle_radius,
            .initial_height = m_s.summary.initial_height,
            .ring_pitch = m_s.membrane_pitch,
            .axis_x = m_p.specimen.centre_x,
            .axis_y = m_p.specimen.centre_y,
            .bottom_platen = bottom_platen,
            .top_platen = top_platen,
            .wall_material = m_paper.loading_plate,
            .wall_servo_gain = m_p.wall_servo_gain,
            .wall_max_speed = m_p.wall_max_speed,
            .triangles = &m_triangles,
            .surface = m_p.pressure_surface};
  }

  /// Installs the confinement, its ramp starting at the progress's confine_t0.
  void install_confinement() {
    m_confinement.install(m_sim, confinement_frame());
    m_installed = true;
  }

  [[nodiscard]] std::string parameters() const {
    return parameter_text(m_p, m_sim.time_step(), Confinement::parameter_code);
  }

  /// The triangles in use: the policy's (kept right through re-sorts) once it is installed, the
  /// membrane's as built until then.
  std::string checkpoint_payload() const {
    const std::vector<std::array<index_t, 3>>* triangles = nullptr;
    if constexpr (requires { m_confinement.triangles(); })
      if (m_installed) triangles = &m_confinement.triangles();
    if (!triangles && m_s.at == stage::confine && !m_s.loop_started) triangles = &m_triangles;
    std::error_code ec;
    const std::uint64_t balance_bytes =
        m_s.balance_rows > 0 ? std::filesystem::file_size(file("membrane_balance.csv"), ec) : 0;
    return protocol_payload(m_ckpt.note, parameters(), m_sim, m_s, balance_bytes, m_recorder.is_open(),
                            m_bonds, m_confinement, triangles);
  }

  void resume_from(const std::string& payload, const std::string& source) {
    if (m_s.at != stage::consolidate || m_s.phase != consolidation::not_started ||
        m_sim.particles().size() != 0)
      throw config_error("granulartriax::triaxial: resume() must come before any stage");
    restored_payload got =
        read_protocol_payload(payload, source, parameters(), m_sim, m_bonds, m_confinement);
    m_s = std::move(got.progress);
    m_triangles = std::move(got.triangles);

    // The hooks, in the order the stages installed them.
    if (m_s.at > stage::membrane) {
      bond::attach(m_sim, m_bonds, m_p.bond);
      membrane::tie_rings_to_platens(m_sim, bottom_platen, top_platen, false);
    }
    if ((m_s.at == stage::confine && m_s.loop_started) || m_s.at > stage::confine) install_confinement();
    // (A simulation not yet prepared has no thread count of its own yet: nothing to compare.)
    if (m_sim.prepared() && got.threads > 0 && m_sim.threads() != got.threads)
      m_s.summary.warnings.push_back("resumed with " + std::to_string(m_sim.threads()) +
                                     " threads from a checkpoint of " + std::to_string(got.threads) +
                                     ": not bitwise the uninterrupted run");
    // The files as they were at the checkpoint.
    if (!m_p.output_dir.empty()) {
      if (got.recorder_open) {
        open_recorder(false);
        for (const auto& row : m_s.rows) m_recorder.write(row);
      }
      restore_balance_file(file("membrane_balance.csv"), m_s.balance_rows, got.balance_bytes, source);
    }
    m_resumed = true;
  }

  void add_mould_and_floor() {
    triaxial::add_mould_and_floor(m_sim, m_p.specimen, m_paper.loading_plate);
    m_s.summary.grains = m_sim.particles().size();
    m_s.summary.mean_diameter = mean_diameter(m_sim.particles());
    m_s.summary.time_step = m_sim.time_step();
  }

  /// The top platen on the highest grain, a settle, the consolidated snapshot.
  void finish_consolidation() {
    const auto& s = m_sim.particles();
    if (m_s.phase != consolidation::platen) {
      scale_grain_friction(m_sim, m_paper.table, m_paper.glass, 1);  // Table 1 from here on
      lay_top_platen(m_sim, m_p.specimen, m_paper.loading_plate);
      m_s.phase = consolidation::platen;
      m_s.settle_from = {m_sim.time(), m_sim.step_count()};
    }
    settle(m_sim, m_p.platen_settle, m_s.settle_from, [this] { checkpoint_point(); });
    const real top = m_sim.plane(top_platen).point.z();  // the platen stays where it was laid
    measure_consolidated(m_s.summary, m_sim, m_p.specimen, top);
    if (!m_p.output_dir.empty())
      m_s.summary.files.push_back(
          write_consolidated(file("consolidated.csv"), s, m_p.specimen, top, label_suffix()));
    m_s.at = stage::membrane;
    report(stage::consolidate, 1);
  }

  /// Sets the top platen's speed from the axial stress error (axial_servo_speed), upwards when the
  /// specimen pushes harder than `pressure` [Pa] asks.
  void servo_top_platen(real pressure) {
    m_sim.plane(top_platen).velocity =
        vec3(0, 0,
             axial_servo_speed(m_sim.plane_load(top_platen).force.z(), pressure * area(),
                               m_p.platen_servo_band * m_p.pressure * area(), m_p.platen_max_speed));
  }

  /// Creates record.csv (`listed`: and adds it to the summary's files).
  void open_recorder(bool listed) {
    if (!m_p.output_dir.empty() && !m_recorder.is_open()) {
      m_recorder = recorder(file("record.csv"));
      if (listed) m_s.summary.files.push_back(m_recorder.path());
    }
  }

  /// Called at the end of every step of a stage's loop: a checkpoint when one is due or a stop
  /// was asked for (then interrupted_error).
  void checkpoint_point() {
    const bool stop = m_ckpt.stop_requested && m_ckpt.stop_requested();
    if (!checkpoint_due(m_ckpt, m_ckpt_last, m_sim.step_count(), stop)) return;
    const std::string who = "granulartriax::triaxial" + label_suffix() + ": stopped on request at step " +
                            std::to_string(m_sim.step_count());
    if (checkpoint_directory().empty()) {
      if (stop) throw interrupted_error(who + " (no output folder: no checkpoint written)");
      return;
    }
    const std::string path = write_checkpoint();
    if (stop)
      throw interrupted_error(who + " (t = " + std::to_string(m_sim.time()) + " s, stage " +
                              stage_name(m_s.at) + "); checkpoint " + path);
  }

  /// The worst overlap of the steps since the last note (simulation::peak_overlap_ratio()).
  void note_overlap() {
    m_s.peak_overlap = std::max(m_s.peak_overlap, m_sim.peak_overlap_ratio());
    m_sim.reset_peak_overlap();
  }

  /// triaxial::steps_before_look() from the present step.
  [[nodiscard]] std::size_t steps_before_look(std::size_t every, std::size_t most) const {
    return triaxial::steps_before_look(m_ckpt, m_sim.step_count(), every, most);
  }
  [[nodiscard]] real current_overlap_ratio() const {
    return std::max(m_sim.pair_stats().worst_overlap_ratio, m_sim.wall_stats().worst_overlap_ratio);
  }

  const record_row& record(stage at, real platen_speed) {
    check_leaks();
    auto& rows = m_s.rows;
    rows.push_back(measure(at, platen_speed));
    rows.back().peak_overlap_ratio = std::max(m_s.peak_overlap, current_overlap_ratio());
    m_s.peak_overlap = 0;
    m_s.summary.peak_overlap_ratio = std::max(m_s.summary.peak_overlap_ratio, rows.back().peak_overlap_ratio);
    m_recorder.write(rows.back());
    return rows.back();
  }

  void report(stage at, real fraction) {
    if (!m_progress) return;
    const record_row* last = m_s.rows.empty() ? nullptr : &m_s.rows.back();
    m_progress({.at = at,
                .fraction = fraction,
                .time = m_sim.time(),
                .stroke = last ? last->stroke : 0,
                .row = last});
  }

  /// The snapshot files at `stroke` [m] and a row of membrane_balance.csv (with its header at the
  /// first snapshot).
  void write_snapshot(real stroke) {
    if (m_p.output_dir.empty()) return;
    const auto written = write_snapshot_files(m_p.output_dir, label_suffix(), m_sim, stroke);
    m_s.summary.files.insert(m_s.summary.files.end(), written.begin(), written.end());
    const std::string path = file("membrane_balance.csv");
    const bool first = m_s.balance_rows++ == 0;
    const membrane_balance b = membrane_force_balance();
    if (first) m_s.summary.files.push_back(path);
    append_balance_row(path, first, label_suffix(), stroke, m_sim.time(), b);
  }

  void expect(stage s, const char* what) const {
    const std::string who = std::string("granulartriax::triaxial: ") + what + "()";
    if (m_unusable) throw config_error(who + " on a test whose resume() failed: make a new one");
    if (m_s.at != s)
      throw config_error(who + " called in stage '" + stage_name(m_s.at) + "', but it belongs to stage '" +
                         stage_name(s) + "'");
  }

  [[nodiscard]] std::string label_suffix() const { return m_p.label.empty() ? "" : " (" + m_p.label + ")"; }

  [[nodiscard]] std::string file(const std::string& name) const {
    return (std::filesystem::path(m_p.output_dir) / name).string();
  }

  params_type m_p;
  progress_callback m_progress;
  material::paper_materials m_paper;
  std::vector<layer_plan> m_plan;
  sim_type m_sim;
  bond::bond_list m_bonds;
  /// The membrane's triangles as built (slots; after the confinement's install, a policy that
  /// loads them keeps its own copy right).
  std::vector<std::array<index_t, 3>> m_triangles;
  Confinement m_confinement;
  bool m_installed = false;  ///< m_confinement's hooks are in the simulation
  recorder m_recorder;
  protocol_progress m_s;
  std::vector<stage_timing> m_timings;
  checkpoint_options m_ckpt;
  std::chrono::steady_clock::time_point m_ckpt_last = std::chrono::steady_clock::now();
  std::size_t m_checkpoints_written = 0;
  bool m_resumed = false;
  bool m_unusable = false;  ///< a resume() failed half-way
};

}  // namespace granulartriax::triaxial
