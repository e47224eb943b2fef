// SPDX-License-Identifier: MIT
// Checkpoints under the other confinement policies and between stages: each a reference run and a
// resumed one (about 20 s each in a release build; left out of the sanitizer presets, whose
// reliability tests resume the same code through the radial body force).
#include "../checkpoint_test_support.hpp"

using namespace granulartriax;
using namespace granulartriax::checkpoint_test;

TEST_CASE("triaxial protocol: resumed bitwise under the follower pressure and the servo-controlled wall",
          "[checkpoint][triaxial]") {
  auto check = [&]<class Confinement>(std::type_identity<Confinement>) {
    using protocol = triaxial::triaxial_protocol<Confinement>;
    CAPTURE(Confinement::parameter_code);
    const fs::path ref_dir = fresh_dir("reference_model");
    auto p = tiny_test(ref_dir);
    const reference_run ref = run_reference<protocol>(p);
    const auto& at = ref.stage_steps;
    const fs::path dir = fresh_dir("resumed_model");
    p.output_dir = dir.string();
    const bool same_final_state =
        run_with_stops<protocol>(p, {at[0] + (at[1] - at[0]) / 3, (at[1] + at[2]) / 2}) == ref.final_state;
    REQUIRE(same_final_state);
    require_same_files(ref, dir);
    fs::remove_all(ref_dir);
    fs::remove_all(dir);
  };
  check(std::type_identity<confinement::follower_pressure>{});
  check(std::type_identity<confinement::servo_cylinder>{});
}

TEST_CASE("triaxial protocol: checkpoints written between stages resume bitwise too",
          "[checkpoint][triaxial]") {
  auto check = [&]<class Confinement>(std::type_identity<Confinement>) {
    using protocol = triaxial::triaxial_protocol<Confinement>;
    CAPTURE(Confinement::parameter_code);
    const fs::path ref_dir = fresh_dir("reference_between");
    auto p = tiny_test(ref_dir);
    const reference_run ref = run_reference<protocol>(p);
    const fs::path dir = fresh_dir("between");
    p.output_dir = dir.string();
    std::string payload;
    auto newest = [&](const protocol& t) {
      const auto g = io::newest_good_checkpoint(t.checkpoint_directory());
      REQUIRE(g);
      return g->payload;
    };
    {
      protocol t(p);
      t.consolidate();
      t.write_checkpoint();  // before the membrane
    }
    {
      protocol t(p);
      t.resume(newest(t), "before the membrane");
      t.build_membrane();
      t.write_checkpoint();  // membrane built, confinement not yet
    }
    {
      protocol t(p);
      t.resume(newest(t), "before the confinement");
      t.confine();
      t.write_checkpoint();  // confined, shear not yet begun
    }
    std::string final_state;
    {
      protocol t(p);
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
  };
  check(std::type_identity<confinement::radial_body_force>{});
  check(std::type_identity<confinement::servo_cylinder>{});
}
