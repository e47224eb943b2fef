// SPDX-License-Identifier: MIT
// The bias of the per-particle estimators under random non-affine displacements, against its
// expectation derived by hand (docs/strain.md, "Bias"):
//   x_a = F X_a + d_a, d_a independent, zero mean, variance s^2 per component.
// For an element with shape-function gradients g_a (rows of Dm^-1, g_0 = -(g_1 + g_2 + g_3)),
// F_e = F + D_e with D_e = sum_a d_a g_a^T, so
//   E_e = E(F) + 1/2 (F^T D_e + D_e^T F) + 1/2 D_e^T D_e,   <D_e^T D_e> = 3 s^2 sum_a g_a g_a^T.
// Element average: <E_p> - E(F) = (3 s^2 / 2) mean_{e at p} sum_a g_a g_a^T   (positive definite).
// F average:       <E_p> - E(F) = (3 s^2 / 2) sum_a gbar_a gbar_a^T, gbar_a = mean_{e at p} g_a
//                  (the g of p's own node nearly cancel around p: the bias is much smaller).
// Both are exact expectations (no small-s approximation). For a regular tetrahedron of edge L,
// sum_a g_a g_a^T = (2 / L^2) I, so the element-average bias is 3 s^2 / L^2 on the diagonal.
#include <granulartriax/strain/strain.hpp>

#include "../../unit/strain/strain_test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace granulartriax;

namespace {

/// Shape-function gradients of kept element e in the reference configuration, computed here.
std::array<vec3, 4> shape_gradients(const strain::delaunay_mesh& mesh, std::size_t e,
                                    const std::vector<vec3>& ref) {
  const auto& n = mesh.nodes(e);
  mat3 dm;
  for (int k = 0; k < 3; ++k) dm.col(k) = ref[n[k + 1]] - ref[n[0]];
  const mat3 g = dm.inverse();  // row k-1 is the gradient of node k's hat function
  std::array<vec3, 4> out;
  out[1] = g.row(0).transpose();
  out[2] = g.row(1).transpose();
  out[3] = g.row(2).transpose();
  out[0] = -(out[1] + out[2] + out[3]);
  return out;
}

struct prediction {
  std::vector<mat3> element_average;  ///< expected bias per particle, divided by s^2
  std::vector<mat3> gradient_average;
};

/// The expected biases per unit variance, per particle (unweighted averages, as the paper).
prediction predict(const strain::delaunay_mesh& mesh, const std::vector<vec3>& ref) {
  const std::size_t n = mesh.num_nodes();
  std::vector<mat3> quad_sum(n, mat3::Zero());
  std::vector<int> count(n, 0);
  // gbar_a at p needs, per particle, a sparse sum over its neighbours a: keep a small map.
  std::vector<std::vector<std::pair<index_t, vec3>>> gsum(n);
  for (std::size_t e = 0; e < mesh.num_elements(); ++e) {
    const auto g = shape_gradients(mesh, e, ref);
    mat3 q = mat3::Zero();
    for (const auto& ga : g) q += ga * ga.transpose();
    const auto& nd = mesh.nodes(e);
    for (int i = 0; i < 4; ++i) {
      const index_t p = nd[i];
      quad_sum[p] += q;
      ++count[p];
      for (int a = 0; a < 4; ++a) {
        auto& list = gsum[p];
        auto it = std::find_if(list.begin(), list.end(), [&](const auto& pr) { return pr.first == nd[a]; });
        if (it == list.end())
          list.emplace_back(nd[a], g[a]);
        else
          it->second += g[a];
      }
    }
  }
  prediction out;
  for (std::size_t p = 0; p < n; ++p) {
    if (count[p] == 0) {
      out.element_average.push_back(mat3::Zero());
      out.gradient_average.push_back(mat3::Zero());
      continue;
    }
    out.element_average.push_back(1.5 * quad_sum[p] / count[p]);
    mat3 q = mat3::Zero();
    for (const auto& [a, gs] : gsum[p]) {
      const vec3 gbar = gs / count[p];
      q += gbar * gbar.transpose();
    }
    out.gradient_average.push_back(1.5 * q);
  }
  return out;
}

/// Mean over the particles with strain of the diagonal of m[i] (a 3-vector).
vec3 mean_diagonal(const std::vector<mat3>& m, const strain::particle_strain& s) {
  vec3 sum = vec3::Zero();
  std::size_t k = 0;
  for (std::size_t i = 0; i < m.size(); ++i)
    if (s.has_strain(i)) {
      sum += m[i].diagonal();
      ++k;
    }
  return sum / static_cast<real>(k);
}

/// Mean over the particles with strain of the off-diagonal (xy, xz, yz) of m[i].
vec3 mean_off_diagonal(const std::vector<mat3>& m, const strain::particle_strain& s) {
  vec3 sum = vec3::Zero();
  std::size_t k = 0;
  for (std::size_t i = 0; i < m.size(); ++i)
    if (s.has_strain(i)) {
      sum += vec3{m[i](0, 1), m[i](0, 2), m[i](1, 2)};
      ++k;
    }
  return sum / static_cast<real>(k);
}

real mean_edge_length(const strain::delaunay_mesh& mesh, const std::vector<vec3>& ref) {
  real sum = 0;
  for (std::size_t e = 0; e < mesh.num_elements(); ++e) {
    const auto& n = mesh.nodes(e);
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) sum += (ref[n[a]] - ref[n[b]]).norm();
  }
  return sum / (6.0 * static_cast<real>(mesh.num_elements()));
}

}  // namespace

TEST_CASE("non-affine noise biases the element average, much less the gradient average",
          "[numeric][strain]") {
  const real r = 1.5e-3;
  const auto p = test::random_packing(3000, r, 0.3, 77);
  const strain::delaunay_mesh mesh(p.id, p.centre);  // paper's filter, aspect ratio <= 5
  mat3 f = mat3::Identity();
  f.diagonal() << 1.01, 1.01, 0.97;
  f(0, 2) = 0.02;
  const mat3 e_true = test::expected_green(f);
  const std::vector<vec3> affine = test::deform(p.centre, f);

  const real ell = mean_edge_length(mesh, p.centre);
  const real sigma = 0.05 * ell;  // non-affine displacement, per component
  const prediction pred = predict(mesh, p.centre);

  // Antithetic pairs (+d, -d) cancel the zero-mean linear term exactly, leaving the quadratic
  // term whose expectation is predicted above; several realisations average its fluctuation.
  const int realisations = 6;
  std::mt19937_64 rng(2718);
  std::normal_distribution<real> g(0, sigma);
  std::vector<mat3> bias_ea(p.id.size(), mat3::Zero()), bias_ga(p.id.size(), mat3::Zero());
  std::vector<mat3> plain_ea, plain_ga;  // first realisation, +d only: what a user would see
  strain::particle_strain shape;
  for (int k = 0; k < realisations; ++k) {
    std::vector<vec3> plus = affine, minus = affine;
    for (std::size_t i = 0; i < plus.size(); ++i) {
      const vec3 d{g(rng), g(rng), g(rng)};
      plus[i] += d;
      minus[i] -= d;
    }
    const auto ea_p = strain::element_average{}.estimate(mesh, plus);
    const auto ea_m = strain::element_average{}.estimate(mesh, minus);
    const auto ga_p = strain::gradient_average{}.estimate(mesh, plus);
    const auto ga_m = strain::gradient_average{}.estimate(mesh, minus);
    for (std::size_t i = 0; i < p.id.size(); ++i) {
      if (!ea_p.has_strain(i)) continue;
      bias_ea[i] += (0.5 * (ea_p.green[i] + ea_m.green[i]) - e_true) / realisations;
      bias_ga[i] += (0.5 * (ga_p.green[i] + ga_m.green[i]) - e_true) / realisations;
    }
    if (k == 0) {
      shape = ea_p;
      for (std::size_t i = 0; i < p.id.size(); ++i) {
        plain_ea.push_back(ea_p.has_strain(i) ? mat3(ea_p.green[i] - e_true) : mat3::Zero());
        plain_ga.push_back(ga_p.has_strain(i) ? mat3(ga_p.green[i] - e_true) : mat3::Zero());
      }
    }
  }

  const real s2 = sigma * sigma;
  const vec3 measured_ea = mean_diagonal(bias_ea, shape);
  const vec3 measured_ga = mean_diagonal(bias_ga, shape);
  const vec3 expected_ea = s2 * mean_diagonal(pred.element_average, shape);
  const vec3 expected_ga = s2 * mean_diagonal(pred.gradient_average, shape);
  const vec3 plain_measured_ea = mean_diagonal(plain_ea, shape);
  const vec3 plain_measured_ga = mean_diagonal(plain_ga, shape);
  std::printf("strain bias: %zu particles (%zu flagged), %zu elements kept of %zu, mean edge L = %.4g m, "
              "sigma = %.3g L\n",
              p.id.size(), shape.num_flagged(), mesh.num_elements(), mesh.num_cells(), ell, sigma / ell);
  std::printf("  element average : measured diag bias %.4e %.4e %.4e, expected %.4e %.4e %.4e "
              "(= %.3f sigma^2/L^2 on average)\n",
              measured_ea.x(), measured_ea.y(), measured_ea.z(), expected_ea.x(), expected_ea.y(),
              expected_ea.z(), expected_ea.mean() / (s2 / (ell * ell)));
  std::printf("  F average       : measured diag bias %.4e %.4e %.4e, expected %.4e %.4e %.4e "
              "(= %.3f sigma^2/L^2 on average)\n",
              measured_ga.x(), measured_ga.y(), measured_ga.z(), expected_ga.x(), expected_ga.y(),
              expected_ga.z(), expected_ga.mean() / (s2 / (ell * ell)));
  std::printf("  one realisation : element average %.4e, F average %.4e (mean diagonal error), "
              "true strain diagonal %.4e %.4e %.4e\n",
              plain_measured_ea.mean(), plain_measured_ga.mean(), e_true(0, 0), e_true(1, 1), e_true(2, 2));

  // The measured mean bias matches the derived expectation, component by component.
  for (int c = 0; c < 3; ++c) {
    CAPTURE(c);
    CHECK(measured_ea[c] == Approx(expected_ea[c]).epsilon(0.05));
    CHECK(measured_ga[c] == Approx(expected_ga[c]).epsilon(0.15));
  }
  // For isotropic noise on an isotropic packing the shear components are not biased on average.
  CHECK(mean_off_diagonal(bias_ea, shape).cwiseAbs().maxCoeff() < 0.05 * measured_ea.mean());
  CHECK(mean_off_diagonal(bias_ga, shape).cwiseAbs().maxCoeff() < 0.05 * measured_ga.mean());
  // The element average's bias is of order sigma^2 / L^2 (3 for regular tetrahedra, more for the
  // irregular ones of a packing); the gradient average's is several times smaller.
  CHECK(expected_ea.mean() > 3 * s2 / (ell * ell));
  CHECK(expected_ea.mean() < 30 * s2 / (ell * ell));
  CHECK(expected_ga.mean() < 0.25 * expected_ea.mean());
  // The same holds for a single plain realisation (linear noise included).
  CHECK(std::abs(plain_measured_ga.mean()) < 0.3 * plain_measured_ea.mean());
  CHECK(plain_measured_ea.mean() == Approx(expected_ea.mean()).epsilon(0.2));
}
