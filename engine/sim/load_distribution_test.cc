#include "engine/sim/load_distribution.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/core/bearing.h"
#include "engine/sim/hertz.h"

namespace bdx {
namespace {

StaticBearing Default6205(double clearance_m) {
  BearingGeometry g;
  EXPECT_TRUE(FindBearing("6205-2RS", &g).ok());
  HertzStiffness h;
  EXPECT_TRUE(ComputeHertzStiffness(g, 0.52, 0.52, 208e9, 0.3, &h).ok());
  StaticBearing b;
  b.num_balls = g.num_balls;
  b.stiffness_n_m15 = h.series_n_m15;
  b.diametral_clearance_m = clearance_m;
  return b;
}

TEST(RadialLoadIntegral, HalfLoadZoneGivesStribeckConstant) {
  // 1 / J_r(0.5) = 4.37 (Harris).
  EXPECT_NEAR(1 / RadialLoadIntegral(0.5), 4.37, 0.01);
}

TEST(StaticLoadDistribution, ZeroClearanceMostLoadedBallCarriesStribeckLoad) {
  const double fr = 2000;
  StaticSolution s;
  ASSERT_TRUE(SolveStaticLoadDistribution(Default6205(0), fr, &s).ok());
  const double q_max = *std::max_element(s.ball_load_n.begin(), s.ball_load_n.end());
  EXPECT_NEAR(q_max / (4.37 * fr / 9), 1.0, 0.03);
  // Force balance along the load.
  double sum = 0;
  for (size_t j = 0; j < s.ball_load_n.size(); ++j)
    sum += s.ball_load_n[j] * std::cos(s.ball_angle_rad[j]);
  EXPECT_NEAR(sum, fr, 1e-6 * fr);
  // With a ball on the load line the solution is symmetric.
  EXPECT_NEAR(s.shaft_across_load_m, 0, 1e-12);
}

TEST(StaticLoadDistribution, ZeroClearanceMatchesDiscreteClosedFormBetweenBalls) {
  // Zero clearance, rigid rings: δ_j = u cos ψ_j, so Q_j = Q_1 (cos ψ_j / cos ψ_1)^1.5 and
  // F = K u^1.5 Σ cos^2.5 ψ_j over the loaded half. Balls straddle the load line at ±20°.
  StaticBearing b = Default6205(0);
  b.ball0_angle_rad = M_PI / 9;
  const double fr = 1000;
  StaticSolution s;
  ASSERT_TRUE(SolveStaticLoadDistribution(b, fr, &s).ok());
  double sum = 0;
  for (int j = 0; j < 9; ++j)
    sum += std::pow(std::max(0.0, std::cos(M_PI / 9 + 2 * M_PI * j / 9)), 2.5);
  const double expected = fr * std::pow(std::cos(M_PI / 9), 1.5) / sum;
  const double q_max = *std::max_element(s.ball_load_n.begin(), s.ball_load_n.end());
  EXPECT_NEAR(q_max, expected, 1e-6 * expected);
  EXPECT_NEAR(s.shaft_along_load_m, std::pow(fr / (b.stiffness_n_m15 * sum), 2.0 / 3.0), 1e-12);
}

TEST(StaticLoadDistribution, LoadZoneWithClearanceMatchesLoadDistributionIntegral) {
  const double pd = 20e-6, fr = 1500;
  const StaticBearing base = Default6205(pd);
  ContinuousLoadZone c;
  ASSERT_TRUE(SolveContinuousLoadZone(9, base.stiffness_n_m15, pd, fr, &c).ok());
  // The integral is the continuum limit of the ball sum; average the discrete solution over
  // the cage position (one ball pitch) to compare like with like.
  double sum_dr = 0;
  const int phases = 16;
  for (int p = 0; p < phases; ++p) {
    StaticBearing b = base;
    b.ball0_angle_rad = (p + 0.5) / phases * 2 * M_PI / 9;
    StaticSolution s;
    ASSERT_TRUE(SolveStaticLoadDistribution(b, fr, &s).ok());
    sum_dr += s.shaft_along_load_m;
  }
  const double psi_l = std::acos(pd / (2 * sum_dr / phases));
  EXPECT_NEAR(psi_l / c.half_angle_rad, 1.0, 0.02)
      << "discrete " << psi_l << " rad, integral " << c.half_angle_rad << " rad";
  // Clearance shrinks the zone below ±90°.
  EXPECT_LT(c.half_angle_rad, M_PI / 2);
  EXPECT_GT(c.half_angle_rad, M_PI / 6);
}

TEST(StaticLoadDistribution, RejectsNonPositiveLoad) {
  StaticSolution s;
  EXPECT_EQ(SolveStaticLoadDistribution(Default6205(0), 0, &s).code(),
            Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace bdx
