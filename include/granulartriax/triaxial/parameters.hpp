// SPDX-License-Identifier: MIT
// What a triaxial protocol is given and what it gives back besides its record: every parameter
// (the paper's values as defaults), the summary, the stage timings, the checkpoint options and
// the membrane's force balance. SI units.
#pragma once

#include <granulartriax/bond/linear_bond.hpp>
#include <granulartriax/confinement/concepts.hpp>
#include <granulartriax/core/types.hpp>
#include <granulartriax/simulation/step_profile.hpp>
#include <granulartriax/triaxial/recorder.hpp>
#include <granulartriax/triaxial/settle.hpp>
#include <granulartriax/triaxial/specimen.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace granulartriax::triaxial {

/// What holds the top platen while the confinement ramps up.
enum class axial_control {
  isotropic,  ///< a servo keeps the axial stress equal to the applied pressure (isotropic consolidation)
  fixed,      ///< the platen stays where it is
};

/// The radial force balance of the free (not clamped) membrane particles at one instant, each
/// term the sum over them of the radial components of one kind of force [N] (docs/pressure.md).
/// Quasi-statically contact_outward = confinement_inward + bond_inward + self_contact_inward; the
/// residual is the membrane's inertia. What the grains feel (contact_outward) falls short of the
/// applied confinement by the membrane's own load: stretched bonds pull in (> 0), a hoop
/// compressed until its particles touch pushes out (self_contact_inward < 0). Contacts on the
/// clamped end rings are listed apart: the platens hold them.
struct membrane_balance {
  real contact_outward = 0;       ///< membrane-grain contact forces on the free particles, outward
  real confinement_inward = 0;    ///< the confinement policy's forces on them, inward
  real bond_inward = 0;           ///< the bonds' forces on them, inward
  real self_contact_inward = 0;   ///< membrane-membrane contact forces on them, inward
  real ring_contact_outward = 0;  ///< membrane-grain contact forces on the clamped rings, outward
  std::size_t free_particles = 0;
  std::size_t ring_particles = 0;
  /// contact_outward - confinement_inward - bond_inward - self_contact_inward [N].
  [[nodiscard]] real residual() const {
    return contact_outward - confinement_inward - bond_inward - self_contact_inward;
  }
};

/// Species written for the membrane particles in snapshots (the grains carry their layer index).
inline constexpr std::int32_t membrane_species = 100;

/// Every parameter of a triaxial test but its policies' types (the protocol's template
/// arguments), with the bond law's parameters as `Bond` holds them. SI units; the defaults are
/// the paper's (§2-3, Table 1).
template <class Bond>
struct basic_triaxial_params {
  specimen_params specimen;  ///< layers, amount, mould (default: 3 mm beads, 80 mm, R = 19 mm)
  real youngs_scale =
      1;  ///< multiplies the glass's Young's modulus (softening; membrane and plate keep theirs) [-]
  real time_step = 0;             ///< [s]; 0: time_step_fraction of the smallest Rayleigh step
  real time_step_fraction = 0.4;  ///< [-]
  real gravity = 9.81;            ///< [m/s^2], along -z
  int threads = 0;                ///< OpenMP threads (0: the simulation's default)
  /// A particle faster than this stops the test at that step (an explosion; the pour reaches
  /// about sqrt(2 g h), 1.5 m/s for the paper's specimens) [m/s].
  real max_speed = 50;
  /// An overlap above this fraction of the smaller radius stops the test at that step as unstable
  /// (simulation_params::max_overlap) [-].
  real max_overlap = 0.2;

  // consolidate: pour under gravity in the mould, then the top platen is laid on the specimen
  settle_criterion pour{.energy_ratio = 1e-4, .min_time = 0.1, .max_time = 3.0, .check_every = 200};
  settle_criterion platen_settle{.energy_ratio = 1e-4, .min_time = 0.01, .max_time = 1.0, .check_every = 200};
  /// Densification: multiplies the grains' sliding and rolling friction (with each other and with
  /// the walls) during the pour; Table 1 is restored before the top platen is laid and the
  /// specimen settles again under it. 1: Table 1 throughout; 0: a frictionless deposition, the
  /// densest a pour gives [-], in [0, 1].
  real pour_friction_scale = 1;

  // membrane
  real membrane_particle_radius = 0.5e-3;  ///< r_m [m] (paper: a third of the smallest bead radius)
  Bond bond{};                             ///< linear_bond: 300 N/m normal, 150 N/m tangential (paper §3.2)

  // confine
  real pressure = 100e3;          ///< P [Pa]
  real ramp_time = 1.0;           ///< the confinement grows linearly over this time [s] (paper: 1 s)
  real hold_time = 0.05;          ///< at least this long at full pressure before shearing [s]
  real max_hold_time = 2.0;       ///< equilibrium must be reached within this time after the ramp [s]
  real equilibrium_ratio = 0.01;  ///< unbalanced-force ratio below which the specimen is in equilibrium [-]
  real axial_tolerance = 0.02;    ///< isotropic: |sigma_a - P| / P allowed at the end of the stage [-]
  axial_control axial = axial_control::isotropic;
  real platen_max_speed = 5e-3;  ///< the axial servo never moves the platen faster [m/s]
  real platen_servo_band = 0.1;  ///< the servo reaches max speed at an error of this fraction of P A [-]
  real wall_servo_gain = 4e-8;   ///< servo-controlled walls: speed per pascal of pressure error [m/(s Pa)]
  real wall_max_speed = 0.01;    ///< servo-controlled walls: the wall never moves faster [m/s]
  confinement::pressure_surface pressure_surface = confinement::pressure_surface::specimen;  ///< where P acts

  // shear
  real loading_rate = 5e-3 / 60;  ///< top platen speed [m/s] (paper: 5 mm/min)
  real rate_scale = 1;            ///< multiplies loading_rate [-]
  real stroke = 10e-3;            ///< total travel of the top platen [m] (paper: 10 mm)

  // records
  std::size_t records_per_stage = 200;                 ///< rows of the record over confine and over shear
  std::vector<real> snapshot_strokes{0, 5e-3, 10e-3};  ///< [m]; 0 = the start of shearing
  std::string output_dir;                              ///< where the record and snapshots go ("" = no files)
  std::string label;                                   ///< name of the specimen in messages and files
};

/// The parameters with the paper's bond law.
using triaxial_params = basic_triaxial_params<bond::linear_bond>;

/// What the progress callback receives at every record.
struct progress_info {
  stage at = stage::consolidate;
  real fraction = 0;                ///< of the stage [0, 1]
  real time = 0;                    ///< simulated time [s]
  real stroke = 0;                  ///< [m]
  const record_row* row = nullptr;  ///< the last record row (confine and shear)
};

/// What the test measured besides the record.
struct triaxial_summary {
  std::size_t grains = 0, membrane_particles = 0, bonds = 0;
  real time_step = 0;
  real initial_height = 0;    ///< h0, platen separation after consolidation [m]
  real initial_radius = 0;    ///< r0 of the specimen (membrane inner surface) [m]
  real packing_fraction = 0;  ///< grain volume / (pi R^2 h0), R the mould's radius [-]
  /// The solid fraction of the bulk: the cylinder 2 mean diameters inside the mould and the
  /// platens (bulk_packing_fraction) [-]
  real bulk_packing_fraction = 0;
  /// The stress the consolidation leaves, before any confinement: the grains' mean normal stress
  /// on the mould's wall and on the bottom platen at the end of the platen's settle [Pa] (the
  /// self-weight's, about 1 kPa at the paper's size; the mould's friction carries the rest of
  /// the weight, Janssen).
  real consolidated_radial_stress = 0;
  real consolidated_axial_stress = 0;
  real mean_diameter = 0;         ///< [m]
  real max_inertial_number = 0;   ///< over the shear stage [-]
  real peak_deviatoric_load = 0;  ///< [N]
  /// Largest overlap of any contact over the smaller radius in the confine and shear stages [-]
  /// (the run stops above the simulation's max_overlap)
  real peak_overlap_ratio = 0;
  std::vector<std::string> warnings;
  std::vector<std::string> files;  ///< every file written
};

/// The wall time of one stage as this process ran it (a resumed stage counts from the resume).
struct stage_timing {
  stage at = stage::consolidate;
  double wall_seconds = 0;    ///< from the stage's start to its end (or the error that ended it) [s]
  std::size_t particles = 0;  ///< in the simulation at the end of the stage
  granulartriax::simulation::step_profile steps;  ///< the stage's steps, phase by phase
  bool completed = false;                         ///< false when an error or an interrupt ended the stage
};

/// When and where a test writes checkpoints, and how it is asked to stop (docs/checkpoints.md).
struct checkpoint_options {
  std::string directory;        ///< "" : output_dir/checkpoints (no checkpoints without either)
  std::size_t every_steps = 0;  ///< a checkpoint every so many steps (0: not by step count)
  double every_seconds = 0;     ///< a checkpoint every so many seconds of wall time (0: not by time)
  std::size_t keep = 2;         ///< newest checkpoints kept (>= 1); older ones are deleted
  std::string note;             ///< stored in every checkpoint (the tool keeps its command line there)
  /// Polled after every step (keep it cheap: an atomic flag). When it returns true the test
  /// writes a checkpoint and throws interrupted_error.
  std::function<bool()> stop_requested;
};

}  // namespace granulartriax::triaxial
