#include "cli/bearing_flags.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace bdx {
namespace {

const CommandSpec kSpec = {"bearing add", "NAME", "test", BearingGeometryFlags()};

ParsedArgs Parse(const std::vector<std::string>& args) {
  ParsedArgs a;
  EXPECT_TRUE(ParseCommandArgs(args, kSpec, &a).ok());
  return a;
}

TEST(BearingFlags, RequireTheBallSetAndNameTheMissingFlag) {
  const ParsedArgs a = Parse({"--balls", "8", "--ball-diameter-mm", "5.969"});
  EXPECT_TRUE(HasBearingGeometryFlags(a));
  EXPECT_FALSE(HasBearingGeometryFlags(Parse({})));
  BearingFlagValues v;
  const Status s = BearingFlagValuesFromArgs(a, &v);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("--pitch-diameter-mm"), std::string::npos) << s.message();
  EXPECT_EQ(BearingFlagValuesFromArgs(
                Parse({"--balls", "2", "--ball-diameter-mm", "5", "--pitch-diameter-mm", "30"}), &v)
                .code(),
            Status::Code::kInvalidArgument);  // fewer than 3 balls
}

TEST(BearingFlags, EstimateMissingRingDimensionsFromTheBallSetAsTheServerDoes) {
  BearingFlagValues v;
  ASSERT_TRUE(BearingFlagValuesFromArgs(
                  Parse({"--balls", "8", "--ball-diameter-mm", "5.969", "--pitch-diameter-mm",
                         "31.623", "--contact-angle-deg", "15"}),
                  &v)
                  .ok());
  BearingGeometry g;
  bool estimated = false;
  ASSERT_TRUE(BearingGeometryFromFlagValues(v, "EIGHT-BALL", &g, &estimated).ok());
  EXPECT_TRUE(estimated);
  EXPECT_EQ(g.designation, "EIGHT-BALL");
  EXPECT_EQ(g.num_balls, 8);
  // The 62xx proportions: radial section 1.70 d about the pitch circle, width 1.83 d.
  EXPECT_NEAR(g.bore_mm, 31.623 - 1.70 * 5.969, 1e-12);
  EXPECT_NEAR(g.outside_diameter_mm, 31.623 + 1.70 * 5.969, 1e-12);
  EXPECT_NEAR(g.width_mm, 1.83 * 5.969, 1e-12);
  EXPECT_NEAR(g.contact_angle_rad, 15 * M_PI / 180, 1e-15);
  // Given ring dimensions stay; an impossible one is refused naming the field.
  v.bore_mm = 20;
  v.outside_diameter_mm = 44;
  v.width_mm = 12;
  ASSERT_TRUE(BearingGeometryFromFlagValues(v, "EIGHT-BALL", &g, &estimated).ok());
  EXPECT_FALSE(estimated);
  EXPECT_EQ(g.bore_mm, 20);
  v.outside_diameter_mm = 30;  // inside the pitch circle
  const Status s = BearingGeometryFromFlagValues(v, "EIGHT-BALL", &g, &estimated);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(s.message().rfind("bearing.", 0), 0u) << s.message();
  EXPECT_FALSE(BearingGeometryFromFlagValues(v, "", &g, &estimated).ok());
}

}  // namespace
}  // namespace bdx
