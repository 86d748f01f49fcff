#include "engine/sim/ring_fe.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace bdx {
namespace {

// A thin steel ring (t/R = 0.02) so that the inextensional thin-ring formula holds.
RingSection ThinRing() {
  RingSection s;
  s.mean_radius_m = 0.1;
  s.thickness_m = 0.002;
  s.width_m = 0.01;
  s.youngs_modulus_pa = 208e9;
  s.density_kg_m3 = 7850;
  return s;
}

// ω_n = √(EI/(ρAR⁴)) · n(n²−1)/√(n²+1) (formulas.md).
double AnalyticBending(const RingSection& s, int n) {
  const double base = std::sqrt(s.youngs_modulus_pa * s.SecondMoment() /
                                (s.density_kg_m3 * s.Area() * std::pow(s.mean_radius_m, 4)));
  return base * n * (n * n - 1) / std::sqrt(n * n + 1.0);
}

// Free-ring frequencies: three rigid-body modes, then the bending pairs n = 2, 3, ...
std::vector<double> BendingFrequencies(int elements) {
  RingMesh mesh(ThinRing(), elements);
  Eigen::MatrixXd m, k;
  mesh.Assemble(&m, &k);
  RingModes modes;
  EXPECT_TRUE(ComputeRingModes(m, k, 0, &modes).ok());
  std::vector<double> out;
  for (int n = 2; n <= 5; ++n) out.push_back(modes.omega_rad_s(3 + 2 * (n - 2)));
  // The pair partner must be degenerate (ring symmetry).
  for (int n = 2; n <= 5; ++n)
    EXPECT_NEAR(modes.omega_rad_s(3 + 2 * (n - 2)), modes.omega_rad_s(4 + 2 * (n - 2)),
                1e-6 * modes.omega_rad_s(4 + 2 * (n - 2)));
  return out;
}

TEST(RingFe, RigidBodyModesHaveNearZeroFrequency) {
  RingMesh mesh(ThinRing(), 48);
  Eigen::MatrixXd m, k;
  mesh.Assemble(&m, &k);
  RingModes modes;
  ASSERT_TRUE(ComputeRingModes(m, k, 0, &modes).ok());
  const double w2 = AnalyticBending(ThinRing(), 2);
  for (int i = 0; i < 3; ++i) EXPECT_LT(modes.omega_rad_s(i), 1e-3 * w2) << "mode " << i;
  EXPECT_GT(modes.omega_rad_s(3), 0.9 * w2);
}

TEST(RingFe, FreeRingBendingFrequenciesMatchThinRingTheory) {
  const std::vector<double> fe = BendingFrequencies(48);
  for (int n = 2; n <= 5; ++n) {
    const double exact = AnalyticBending(ThinRing(), n);
    EXPECT_NEAR(fe[n - 2] / exact, 1.0, 0.01) << "n = " << n;
  }
}

TEST(RingFe, BendingFrequenciesConvergeWithElementCount) {
  double previous[4] = {1e9, 1e9, 1e9, 1e9};
  for (int elements : {12, 24, 48}) {
    const std::vector<double> fe = BendingFrequencies(elements);
    for (int n = 2; n <= 5; ++n) {
      const double err = std::abs(fe[n - 2] / AnalyticBending(ThinRing(), n) - 1);
      EXPECT_LT(err, previous[n - 2] + 1e-6) << "n = " << n << ", " << elements << " elements";
      previous[n - 2] = err;
    }
  }
  for (int n = 2; n <= 5; ++n) EXPECT_LT(previous[n - 2], 0.002) << "n = " << n;
}

TEST(RingFe, MassMatrixCarriesTheRingMassInEachDirection) {
  RingMesh mesh(ThinRing(), 24);
  Eigen::MatrixXd m, k;
  mesh.Assemble(&m, &k);
  // Rigid translation along x: w = cos θ, v = −sin θ, ψ = (w' − v)/R = 0, ε = 0.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(mesh.num_dofs());
  for (int j = 0; j < mesh.num_nodes(); ++j) {
    const double th = j * mesh.element_angle_rad();
    x(mesh.Dof(j, RingMesh::kRadial)) = std::cos(th);
    x(mesh.Dof(j, RingMesh::kTangential)) = -std::sin(th);
  }
  EXPECT_NEAR(x.dot(m * x), mesh.mass_kg(), 1e-4 * mesh.mass_kg());
  // ... and stores almost no strain energy (cos θ is not exactly cubic): its Rayleigh
  // quotient is < 1e-4 of the n = 2 bending mode.
  EXPECT_LT(x.dot(k * x), 1e-4 * AnalyticBending(ThinRing(), 2) * AnalyticBending(ThinRing(), 2) *
                              mesh.mass_kg());
}

TEST(RingFe, RadialShapeInterpolatesNodalValues) {
  RingMesh mesh(ThinRing(), 24);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(mesh.num_dofs());
  // w = cos 2θ, v = −sin 2θ / 2 (inextensional n = 2 shape).
  for (int j = 0; j < mesh.num_nodes(); ++j) {
    const double th = j * mesh.element_angle_rad();
    const double w = std::cos(2 * th), dw = -2 * std::sin(2 * th), v = -std::sin(2 * th) / 2;
    x(mesh.Dof(j, RingMesh::kRadial)) = w;
    x(mesh.Dof(j, RingMesh::kTangential)) = v;
    x(mesh.Dof(j, RingMesh::kRotation)) = (dw - v) / mesh.section().mean_radius_m;
  }
  for (double th : {0.0, 0.1, 1.0, 2.5, 6.2, -0.3}) {
    const RingRadialShape s = mesh.RadialShape(th);
    double w = 0;
    for (int k = 0; k < 6; ++k) w += s.weight[k] * x(s.dof[k]);
    EXPECT_NEAR(w, std::cos(2 * th), 2e-4) << "theta " << th;
  }
}

}  // namespace
}  // namespace bdx
