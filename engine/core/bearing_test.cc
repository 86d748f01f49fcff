#include "engine/core/bearing.h"

#include <gtest/gtest.h>

namespace bdx {
namespace {

TEST(Bearing, Cwru6205MultiplesMatchPublishedToFourDigits) {
  BearingGeometry g;
  ASSERT_TRUE(FindBearing("6205-2RS", &g).ok());
  const FaultFrequencies f = ComputeFaultFrequencies(g, 60.0);  // f_r = 1 Hz: multiples
  EXPECT_NEAR(f.bpfi_hz, 5.4152, 5e-4);
  EXPECT_NEAR(f.bpfo_hz, 3.5848, 5e-4);
  EXPECT_NEAR(f.ftf_hz, 0.3983, 5e-4);
  EXPECT_NEAR(f.bsf_hz, 2.357, 5e-4);
  EXPECT_NEAR(2 * f.bsf_hz, 4.7135, 5e-4);  // CWRU's table lists the ball-pass rate 2×BSF
}

// Within the envelope's 2 % slip search and half a percent of a line's width: the 6205's BPFO
// (3.585x) lies 2.4 % above 3.5x, its BPFI (5.415x) 1.6 % below 5.5x; the 6203's BPFO, BPFI and
// 2xBSF 1.6, 1.1 and 0.3 % from 3x, 5x and 4x.
TEST(Bearing, RaceLinesNearShaftOrdersAreFound) {
  BearingGeometry g;
  ASSERT_TRUE(FindBearing("6205-2RS", &g).ok());
  auto c = ShaftOrderCoincidences(g, 0.025);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_STREQ(c[0].line, "BPFO");
  EXPECT_DOUBLE_EQ(c[0].shaft_order, 3.5);
  EXPECT_NEAR(c[0].relative_gap, (c[0].order - 3.5) / c[0].order, 1e-15);
  EXPECT_NEAR(c[0].relative_gap, 0.024, 0.001);
  EXPECT_STREQ(c[1].line, "BPFI");
  EXPECT_DOUBLE_EQ(c[1].shaft_order, 5.5);
  EXPECT_NEAR(c[1].relative_gap, 0.016, 0.001);
  ASSERT_EQ(ShaftOrderCoincidences(g, 0.02).size(), 1u);
  ASSERT_TRUE(FindBearing("6203-2RS", &g).ok());
  c = ShaftOrderCoincidences(g, 0.025);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_DOUBLE_EQ(c[0].shaft_order, 3);
  EXPECT_DOUBLE_EQ(c[1].shaft_order, 5);
  EXPECT_DOUBLE_EQ(c[2].shaft_order, 4);
  EXPECT_NEAR(c[2].relative_gap, 0.003, 0.001);
}

TEST(Bearing, FrequenciesScaleLinearlyWithSpeed) {
  BearingGeometry g;
  ASSERT_TRUE(FindBearing("", &g).ok());
  const FaultFrequencies a = ComputeFaultFrequencies(g, 1797);
  EXPECT_NEAR(a.shaft_hz, 29.95, 1e-9);
  EXPECT_NEAR(a.bpfo_hz, 3.5848 * 29.95, 0.02);
  // Identities that hold for any geometry: BPFO + BPFI = Z f_r, BPFO = Z FTF.
  EXPECT_NEAR(a.bpfo_hz + a.bpfi_hz, g.num_balls * a.shaft_hz, 1e-9);
  EXPECT_NEAR(a.bpfo_hz, g.num_balls * a.ftf_hz, 1e-9);
}

TEST(Bearing, ContactAngleLowersGamma) {
  BearingGeometry g;
  ASSERT_TRUE(FindBearing("6203-2rs", &g).ok());  // case-insensitive
  const double bpfo0 = ComputeFaultFrequencies(g, 1800).bpfo_hz;
  g.contact_angle_rad = 0.3;
  EXPECT_GT(ComputeFaultFrequencies(g, 1800).bpfo_hz, bpfo0);
}

TEST(Bearing, UnknownDesignationIsNotFoundAndListsCatalog) {
  BearingGeometry g;
  const Status s = FindBearing("7210", &g);
  EXPECT_EQ(s.code(), Status::Code::kNotFound);
  EXPECT_NE(s.message().find("6205-2RS"), std::string::npos);
}

TEST(Bearing, RejectsBallsThatDoNotFit) {
  BearingGeometry g;
  g.num_balls = 40;
  std::string err;
  EXPECT_FALSE(g.IsValid(&err));
  EXPECT_NE(err.find("num_balls"), std::string::npos);
}

TEST(Bearing, EstimatedRingDimensionsAreWithinFourPercentOfTheCatalog) {
  for (const std::string& name : CatalogDesignations()) {
    BearingGeometry real;
    ASSERT_TRUE(FindBearing(name, &real).ok());
    BearingGeometry est = real;
    EstimateRingDimensions(&est);
    EXPECT_NEAR(est.bore_mm / real.bore_mm, 1.0, 0.04) << name;
    EXPECT_NEAR(est.outside_diameter_mm / real.outside_diameter_mm, 1.0, 0.04) << name;
    EXPECT_NEAR(est.width_mm / real.width_mm, 1.0, 0.04) << name;
    std::string err;
    EXPECT_TRUE(est.IsValid(&err)) << name << ": " << err;
  }
}

TEST(Bearing, EstimatedRingsOfAnEightBallBearingAreValid) {
  BearingGeometry g;  // 8 × 5.969 mm balls on a 31.623 mm pitch (not in the catalog)
  g.designation = "eight-ball";
  g.num_balls = 8;
  g.ball_diameter_mm = 5.969;
  g.pitch_diameter_mm = 31.623;
  EstimateRingDimensions(&g);
  std::string err;
  EXPECT_TRUE(g.IsValid(&err)) << err;
  EXPECT_NEAR(g.outside_diameter_mm - g.bore_mm, 2 * 1.70 * 5.969, 1e-9);
  EXPECT_NEAR(0.5 * (g.outside_diameter_mm + g.bore_mm), 31.623, 1e-9);
}

}  // namespace
}  // namespace bdx
