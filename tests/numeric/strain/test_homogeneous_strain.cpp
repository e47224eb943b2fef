// SPDX-License-Identifier: MIT
// Homogeneous deformations x = F X of a random packing: every particle's Green strain must be
// 1/2 (F^T F - I) to rounding (reference/verification.md, "Strain"), zero for a rotation.
#include <granulartriax/strain/strain.hpp>

#include "../../unit/strain/strain_test_support.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <utility>
#include <vector>

using namespace granulartriax;

namespace {

struct deformation {
  std::string name;
  mat3 f;
};

std::vector<deformation> deformations() {
  std::vector<deformation> d;
  mat3 stretch = mat3::Zero();
  stretch.diagonal() << 1.05, 0.97, 0.90;  // triaxial-like: extension, lateral, axial shortening
  d.push_back({"stretch", stretch});
  mat3 shear = mat3::Identity();
  shear(0, 2) = 0.3;  // simple shear x += 0.3 z
  d.push_back({"simple shear", shear});
  d.push_back({"finite rotation 50 deg", test::rotation(vec3{1, 2, 3}, 50.0 * 3.141592653589793 / 180)});
  d.push_back({"rotation 170 deg", test::rotation(vec3{-1, 0.5, 0.1}, 170.0 * 3.141592653589793 / 180)});
  mat3 big = mat3::Zero();
  big.diagonal() << 1.2, 1.2, 0.6;  // 40 % axial compression with bulging
  d.push_back({"large compression", test::rotation(vec3{0, 0, 1}, 0.3) * big * shear});
  return d;
}

template <class Estimator>
void check_homogeneous(const test::packing& p, const strain::delaunay_mesh& mesh, const Estimator& est,
                       real tolerance) {
  for (const auto& [name, f] : deformations()) {
    INFO(Estimator::name << ", " << name);
    const mat3 expected = test::expected_green(f);
    const vec3 shift{0.01, -0.02, 0.5};  // a rigid translation changes nothing
    std::vector<vec3> x = test::deform(p.centre, f);
    for (auto& v : x) v += shift;
    const auto s = est.estimate(mesh, mesh.match(p.id, x));
    REQUIRE(s.size() == p.id.size());
    real worst = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (!s.has_strain(i)) continue;
      worst = std::max(worst, (s.green[i] - expected).cwiseAbs().maxCoeff());
    }
    INFO("worst deviation " << std::scientific << worst);
    CHECK(worst <= tolerance);
    if (f.isUnitary(1e-14)) CHECK(expected.cwiseAbs().maxCoeff() < 1e-15);  // rotation: E = 0
    CHECK(s.num_flagged() < s.size() / 50);  // almost every particle has elements
  }
}

}  // namespace

TEST_CASE("homogeneous deformation: every particle's Green strain is exact", "[numeric][strain]") {
  const auto p = test::random_packing(2000, 1.5e-3, 0.3, 2024);  // 3 mm beads, metres
  // With the paper's filter (aspect ratio <= 5) the strain is exact to 1e-12. Without it (limit
  // 1e6) the slivers' ill-conditioned Dm^-1 amplify rounding (measured: 3e-14 with the filter,
  // 1.6e-12 without, on this packing).
  for (const auto& [limit, tolerance] : {std::pair{5.0, 1e-12}, std::pair{1e6, 1e-10}}) {
    const strain::delaunay_mesh mesh(p.id, p.centre, {.max_aspect_ratio = limit});
    INFO("max aspect ratio " << limit << ", " << mesh.num_elements() << " elements");
    check_homogeneous(p, mesh, strain::element_average{}, tolerance);
    check_homogeneous(p, mesh, strain::element_average{strain::element_weight::volume}, tolerance);
    check_homogeneous(p, mesh, strain::gradient_average{}, tolerance);
    check_homogeneous(p, mesh, strain::gradient_average{strain::element_weight::volume}, tolerance);
  }
}
