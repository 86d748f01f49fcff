#include "engine/match/diagnoser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "engine/match/synthetic_build.h"

namespace bdx {
namespace {

// A window's features taken from the outer row of width 0.3 mm at `rpm`.
Features RowFeatures(double rpm) {
  const FeatureVector f = SyntheticFeatures(Location::kOuterRace, 0.3, rpm);
  Features out;
  out.indices = {f[0], f[1], f[2], f[3], f[4], f[5]};
  out.envelope = {f[6], f[7], f[8], f[9], f[10], f[11]};
  out.kurtosis_ar = NAN;  // detection off: the signature alone decides
  return out;
}

Diagnoser TwoSpeedDiagnoser() {
  const RangeTable t = RangeTable::PaperDefault();
  return Diagnoser(std::make_shared<const Matcher>(
      MakeBuild({MakeCondition(1, 1730, 0, t), MakeCondition(2, 1797, 0, t)})));
}

TEST(Diagnoser, DecidesAsTheMatcherAndReportsTheMatchedCondition) {
  const Diagnoser d = TwoSpeedDiagnoser();
  DiagnoseQuery q;
  q.shaft_speed_rpm = 1797;
  q.mode = MatchMode::kPaper;
  Diagnosis out;
  ASSERT_TRUE(d.Decide(RowFeatures(1797), q, &out).ok());
  EXPECT_EQ(out.match.location, Location::kOuterRace);
  EXPECT_DOUBLE_EQ(out.matched_shaft_speed_rpm, 1797);
  EXPECT_DOUBLE_EQ(out.matched_load_n, 0);
  MatchResult direct;
  ASSERT_TRUE(d.matcher().Match(RowFeatures(1797), {1797, NAN, MatchMode::kPaper}, &direct).ok());
  EXPECT_EQ(direct.row_index, out.match.row_index);
  EXPECT_DOUBLE_EQ(direct.distance, out.match.distance);
}

TEST(Diagnoser, SpeedOutsideTheBuildAndItsMarginIsRefusedNamingTheRange) {
  const Diagnoser d = TwoSpeedDiagnoser();
  EXPECT_DOUBLE_EQ(d.min_speed_rpm(), 1730);
  EXPECT_DOUBLE_EQ(d.max_speed_rpm(), 1797);
  DiagnoseQuery q;
  Diagnosis out;
  // Inside the margin on both sides: answered.
  for (double rpm :
       {1730 * (1 - kSpeedMarginFraction) + 1, 1797 * (1 + kSpeedMarginFraction) - 1}) {
    q.shaft_speed_rpm = rpm;
    EXPECT_TRUE(d.Decide(RowFeatures(1797), q, &out).ok()) << rpm;
  }
  for (double rpm : {30000.0, 1797 * (1 + kSpeedMarginFraction) + 1, 600.0}) {
    q.shaft_speed_rpm = rpm;
    const Status s = d.Decide(RowFeatures(1797), q, &out);
    EXPECT_EQ(s.code(), Status::Code::kFailedPrecondition) << rpm;
    EXPECT_NE(s.message().find("1730-1797 rpm"), std::string::npos) << s.ToString();
  }
}

TEST(Diagnoser, NonFiniteSpeedIsAnInvalidArgument) {
  const Diagnoser d = TwoSpeedDiagnoser();
  DiagnoseQuery q;
  q.shaft_speed_rpm = NAN;
  Diagnosis out;
  EXPECT_EQ(d.Decide(RowFeatures(1797), q, &out).code(), Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace bdx
