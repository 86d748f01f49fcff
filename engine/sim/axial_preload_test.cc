#include "engine/sim/axial_preload.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/sim/hertz.h"
#include "engine/sim/load_distribution.h"

namespace bdx {
namespace {

struct Line {
  int z;
  double k;  // series Hertz stiffness, N/m^1.5
  double a;  // groove centre distance, m
};

Line Default6205() {
  BearingGeometry g;
  EXPECT_TRUE(FindBearing("6205-2RS", &g).ok());
  HertzStiffness h;
  EXPECT_TRUE(ComputeHertzStiffness(g, 0.52, 0.52, 208e9, 0.3, &h).ok());
  return {g.num_balls, h.series_n_m15, (0.52 + 0.52 - 1) * g.ball_diameter_mm * 1e-3};
}

TEST(AxialPreload, SmallForceAtZeroClearanceFollowsTheSmallAngleLaw) {
  // P_d = 0: F_a = Z K A^1.5 (1/cos α − 1)^1.5 sin α ≈ Z K A^1.5 α⁴ / 2^1.5 for small α.
  const Line b = Default6205();
  const double fa = 0.5;  // N
  AxialPreloadContact c;
  ASSERT_TRUE(SolveAxialPreload(b.z, b.k, b.a, 0, fa, &c).ok());
  const double alpha = std::pow(std::pow(2, 1.5) * fa / (b.z * b.k * std::pow(b.a, 1.5)), 0.25);
  EXPECT_NEAR(c.contact_angle_rad / alpha, 1, 2e-3);
}

TEST(AxialPreload, ContactLoadBalancesTheForceAndMatchesHertz) {
  const Line b = Default6205();
  for (double pd : {0.0, 0.5e-6, 10e-6}) {
    AxialPreloadContact c;
    ASSERT_TRUE(SolveAxialPreload(b.z, b.k, b.a, pd, 187.5, &c).ok());
    // Σ Q sin α = F_a, and Q is the Hertz load of the normal approach A (cos α₀/cos α − 1).
    EXPECT_NEAR(b.z * c.ball_load_n * std::sin(c.contact_angle_rad) / 187.5, 1, 1e-9);
    const double cos0 = 1 - pd / (2 * b.a);
    const double approach = b.a * (cos0 / std::cos(c.contact_angle_rad) - 1);
    EXPECT_NEAR(b.k * std::pow(approach, 1.5) / c.ball_load_n, 1, 1e-6);
    EXPECT_GT(c.contact_angle_rad, std::acos(cos0));
    // The equivalent interference gives each ball the radial part of Q in the planar law.
    EXPECT_LT(c.equivalent_clearance_m, 0);
    EXPECT_NEAR(b.k * std::pow(-0.5 * c.equivalent_clearance_m, 1.5) /
                    (c.ball_load_n * std::cos(c.contact_angle_rad)),
                1, 1e-9);
  }
}

TEST(AxialPreload, MotorGuideLoadsTheSixTwoZeroFiveAtAboutElevenDegrees) {
  // SKF's motor guide: 7.5 N per mm of bore, 187.5 N for the 25-mm bore; Harris' A = 0.04 D_b.
  BearingGeometry g;
  ASSERT_TRUE(FindBearing("6205-2RS", &g).ok());
  EXPECT_DOUBLE_EQ(MotorAxialPreloadN(g), 187.5);
  const Line b = Default6205();
  AxialPreloadContact c;
  ASSERT_TRUE(SolveAxialPreload(b.z, b.k, b.a, 0.5e-6, MotorAxialPreloadN(g), &c).ok());
  // Each ball then carries several times the rotor weight's peak ball load (12.7 N at 0.5 µm).
  EXPECT_GT(c.contact_angle_rad * 180 / M_PI, 8);
  EXPECT_LT(c.contact_angle_rad * 180 / M_PI, 14);
  EXPECT_GT(c.ball_load_n, 60);
  EXPECT_LT(c.ball_load_n, 200);
}

TEST(AxialPreload, InterferenceLoadsEveryBallUnderALightRadialLoad) {
  // The planar equilibrium with the equivalent interference: the rotor's weight (24.5 N)
  // shifts load between the balls but unloads none, and the balls balance it.
  const Line b = Default6205();
  AxialPreloadContact c;
  ASSERT_TRUE(SolveAxialPreload(b.z, b.k, b.a, 0.5e-6, 187.5, &c).ok());
  StaticBearing sb;
  sb.num_balls = b.z;
  sb.stiffness_n_m15 = b.k;
  sb.diametral_clearance_m = c.equivalent_clearance_m;
  StaticSolution s;
  ASSERT_TRUE(SolveStaticLoadDistribution(sb, 24.5, &s).ok());
  double along = 0;
  for (int j = 0; j < b.z; ++j) {
    EXPECT_GT(s.ball_load_n[j], 0.5 * c.ball_load_n * std::cos(c.contact_angle_rad)) << j;
    along += s.ball_load_n[j] * std::cos(s.ball_angle_rad[j]);
  }
  EXPECT_NEAR(along, 24.5, 1e-6);
}

TEST(AxialPreload, RejectsANonPositiveForceAndImpossibleGeometry) {
  const Line b = Default6205();
  AxialPreloadContact c;
  EXPECT_FALSE(SolveAxialPreload(b.z, b.k, b.a, 0, 0, &c).ok());
  EXPECT_FALSE(SolveAxialPreload(b.z, b.k, b.a, 0, NAN, &c).ok());
  EXPECT_FALSE(SolveAxialPreload(2, b.k, b.a, 0, 100, &c).ok());
  EXPECT_FALSE(SolveAxialPreload(b.z, 0, b.a, 0, 100, &c).ok());
  EXPECT_FALSE(SolveAxialPreload(b.z, b.k, b.a, 2 * b.a, 100, &c).ok());
}

}  // namespace
}  // namespace bdx
