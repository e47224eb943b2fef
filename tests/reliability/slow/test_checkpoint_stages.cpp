// SPDX-License-Identifier: MIT
// Checkpoints under the other confinement models and between stages: each a reference run and a
// resumed one (about 20 s each in a release build; left out of the sanitizer presets, whose
// reliability tests resume the same code through the radial body force).
#include "../checkpoint_test_support.hpp"

using namespace granulartriax;
using namespace granulartriax::checkpoint_test;

TEST_CASE("triaxial test: resumed bitwise under the follower pressure and the servo-controlled wall",
          "[checkpoint][triaxial]") {
  for (const auto model : {triaxial::confinement_model::follower_pressure, triaxial::confinement_model::servo_cylinder}) {
    CAPTURE(static_cast<int>(model));
    const fs::path ref_dir = fresh_dir("reference_model");
    auto p = tiny_test(ref_dir);
    p.confinement = model;
    const reference_run ref = run_reference(p);
    const auto& at = ref.stage_steps;
    const fs::path dir = fresh_dir("resumed_model");
    p.output_dir = dir.string();
    const bool same_final_state = run_with_stops(p, {at[0] + (at[1] - at[0]) / 3, (at[1] + at[2]) / 2}) == ref.final_state;
    REQUIRE(same_final_state);
    require_same_files(ref, dir);
    fs::remove_all(ref_dir);
    fs::remove_all(dir);
  }
}

TEST_CASE("triaxial test: checkpoints written between stages resume bitwise too", "[checkpoint][triaxial]") {
  for (const auto model : {triaxial::confinement_model::radial_body_force, triaxial::confinement_model::servo_cylinder}) {
    CAPTURE(static_cast<int>(model));
    const fs::path ref_dir = fresh_dir("reference_between");
    auto p = tiny_test(ref_dir);
    p.confinement = model;
    const reference_run ref = run_reference(p);
    const fs::path dir = fresh_dir("between");
    p.output_dir = dir.string();
    std::string payload;
    auto newest = [&](const triaxial::triaxial_test<>& t) {
      const auto g = io::newest_good_checkpoint(t.checkpoint_directory());
      REQUIRE(g);
      return g->payload;
    };
    {
      triaxial::triaxial_test<> t(p);
      t.consolidate();
      t.write_checkpoint();  // before the membrane
    }
    {
      triaxial::triaxial_test<> t(p);
      t.resume(newest(t), "before the membrane");
      t.build_membrane();
      t.write_checkpoint();  // membrane built, confinement not yet
    }
    {
      triaxial::triaxial_test<> t(p);
      t.resume(newest(t), "before the confinement");
      t.confine();
      t.write_checkpoint();  // confined, shear not yet begun
    }
    std::string final_state;
    {
      triaxial::triaxial_test<> t(p);
      t.resume(newest(t), "before the shear");
      REQUIRE(t.current_stage() == triaxial::stage::shear);
      t.run();
      REQUIRE(unexpected_warnings(t.summary().warnings).empty());
      binary_writer w;
      t.sim().save_state(w);
      final_state = w.take();
    }
    const bool same_final_state = final_state == ref.final_state;
    REQUIRE(same_final_state);
    require_same_files(ref, dir);
    fs::remove_all(ref_dir);
    fs::remove_all(dir);
  }
}

