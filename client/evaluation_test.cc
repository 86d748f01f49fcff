#include "client/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "client/windowing.h"

namespace bdx {
namespace {

TEST(Evaluation, CountsAccuracyCodeWidthErrorFalseAlarmsAndConfusion) {
  Evaluation e;
  // Inner file, code 2 (0.1778 mm): 3 of 4 windows located, 2 of those with the right code.
  e.AddFile("ir", Location::kInnerRace, 0.1778, 2,
            {{Location::kInnerRace, 2, 0.18, 0.15, 0.2},
             {Location::kInnerRace, 2, 0.1778, 0.1778, 0.1778},
             {Location::kInnerRace, 3, 0.30, 0.25, 0.4},
             {Location::kBall, 2, 0.2}},
            0);
  // Ball file located in 1 of 3 windows: file majority wrong.
  e.AddFile("b", Location::kBall, 0.3556, 3,
            {{Location::kOuterRace, 3, 0.3},
             {Location::kOuterRace, 3, 0.3},
             {Location::kBall, 3, 0.3556}},
            1);
  // Healthy file: 1 false alarm in 4.
  e.AddFile("n", Location::kNone, 0, 0,
            {{Location::kNone, 0, 0},
             {Location::kNone, 0, 0},
             {Location::kNone, 0, 0},
             {Location::kOuterRace, 5, 0.55}},
            0);
  EXPECT_DOUBLE_EQ(e.WindowAccuracy(Location::kInnerRace), 0.75);
  EXPECT_DOUBLE_EQ(e.FileAccuracy(Location::kInnerRace), 1.0);
  EXPECT_DOUBLE_EQ(e.WindowAccuracy(Location::kBall), 1.0 / 3);
  EXPECT_DOUBLE_EQ(e.FileAccuracy(Location::kBall), 0.0);
  EXPECT_TRUE(std::isnan(e.WindowAccuracy(Location::kOuterRace)));
  // Codes among the 4 correctly located fault windows: 3 right.
  EXPECT_DOUBLE_EQ(e.RangeCodeAccuracy(), 0.75);
  EXPECT_NEAR(e.MeanWidthErrorMm(), (0.0022 + 0 + 0.1222 + 0) / 4, 1e-12);
  // Intervals: [0.15, 0.2] and the point 0.1778 hold the truth; [0.25, 0.4] and the ball
  // window's empty interval (0, 0) do not.
  EXPECT_DOUBLE_EQ(e.WidthIntervalCoverage(), 0.5);
  // Their widths 0.05, 0, 0.15 and 0 mm: median 0.025 mm.
  EXPECT_NEAR(e.MedianIntervalWidthMm(), 0.025, 1e-12);
  EXPECT_NE(e.ToText().find("(median interval 0.025 mm wide)"), std::string::npos) << e.ToText();
  // Per file: inner median of 0.1778, 0.18, 0.30 = 0.18 mm, codes {2, 2, 3} → 2 (right);
  // ball: its one located window, 0.3556 mm, code 3 (right).
  EXPECT_DOUBLE_EQ(e.FileRangeCodeAccuracy(), 1.0);
  EXPECT_NEAR(e.FileMedianWidthErrorMm(), (0.0022 + 0) / 2, 1e-12);
  EXPECT_DOUBLE_EQ(e.HealthyFalseAlarmRate(), 0.25);
  EXPECT_DOUBLE_EQ(e.OverallWindowAccuracy(), 7.0 / 11);
  EXPECT_EQ(e.FailedWindows(), 1);
  EXPECT_EQ(e.confusion()[LocationIndex(Location::kBall)][LocationIndex(Location::kOuterRace)], 2);
  EXPECT_EQ(e.confusion()[LocationIndex(Location::kNone)][LocationIndex(Location::kNone)], 3);
  EXPECT_NE(e.ToJson().find("\"healthy_false_alarm_rate\":0.25"), std::string::npos);
  EXPECT_NE(e.ToText().find("confusion"), std::string::npos);
}

TEST(Evaluation, CountsHowOftenTheSizeIsDeterminedAndRightWhenItIs) {
  Evaluation e;
  // Located windows: determined & right, determined & wrong, not determined (right code).
  e.AddFile("ir", Location::kInnerRace, 0.1778, 2,
            {{Location::kInnerRace, 2, 0.18, 0.15, 0.19, true},
             {Location::kInnerRace, 7, 0.9, 0.8, 1.0, true},
             {Location::kInnerRace, 2, 0.18, 0.05, 0.9, false},
             {Location::kBall, 2, 0.2, 0.1, 0.3, true}},  // mislocated: not counted
            0);
  EXPECT_DOUBLE_EQ(e.SizeDeterminedRate(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(e.DeterminedRangeCodeAccuracy(), 0.5);
  Evaluation none;
  EXPECT_TRUE(std::isnan(none.DeterminedRangeCodeAccuracy()));
}

TEST(Evaluation, WithinModelRateCountsLocatedWindowsWithAMeasuredFitOfAtMostOne) {
  Evaluation e;
  auto w = [](Location l, double fit) {
    WindowOutcome o;
    o.location = l;
    o.fit_ratio = fit;
    return o;
  };
  e.AddFile("or", Location::kOuterRace, 0.1778, 2,
            {w(Location::kOuterRace, 0.7), w(Location::kOuterRace, 1.0),
             w(Location::kOuterRace, 2.5), w(Location::kOuterRace, std::nan("")),
             w(Location::kInnerRace, 0.1)},  // mislocated: not counted
            0);
  EXPECT_DOUBLE_EQ(e.WithinModelRate(), 2.0 / 3.0);  // unmeasured windows left out
  EXPECT_DOUBLE_EQ(e.MedianFitRatio(), 1.0);
  EXPECT_DOUBLE_EQ(e.MedianFitRatio(Location::kOuterRace), 1.0);
  EXPECT_TRUE(std::isnan(e.MedianFitRatio(Location::kBall)));
  EXPECT_TRUE(std::isnan(Evaluation().WithinModelRate()));
}

TEST(MedianOfWindows, IgnoresAnOutlyingWindowAndTakesTheLowerMedianCode) {
  const MedianSize m = MedianOfWindows({0.087, 0.831, 0.087, 0.098}, {1, 7, 1, 1});
  EXPECT_EQ(m.windows, 4u);
  EXPECT_DOUBLE_EQ(m.width_mm, 0.5 * (0.087 + 0.098));
  EXPECT_EQ(m.range_code, 1);
  const MedianSize odd = MedianOfWindows({0.5, 0.1, 0.3}, {5, 2, 3});
  EXPECT_DOUBLE_EQ(odd.width_mm, 0.3);
  EXPECT_EQ(odd.range_code, 3);
  const MedianSize none = MedianOfWindows({}, {});
  EXPECT_EQ(none.windows, 0u);
  EXPECT_EQ(none.width_mm, 0);
}

TEST(LocatedMedianSize, UsesOnlyWindowsLocatedAsTheTruthAndNoneForHealthy) {
  const std::vector<WindowOutcome> w = {{Location::kInnerRace, 2, 0.18},
                                        {Location::kBall, 7, 1.5},
                                        {Location::kInnerRace, 3, 0.30},
                                        {Location::kInnerRace, 2, 0.17}};
  const MedianSize m = LocatedMedianSize(Location::kInnerRace, w);
  EXPECT_EQ(m.windows, 3u);
  EXPECT_DOUBLE_EQ(m.width_mm, 0.18);
  EXPECT_EQ(m.range_code, 2);
  EXPECT_EQ(LocatedMedianSize(Location::kOuterRace, w).windows, 0u);
  EXPECT_EQ(LocatedMedianSize(Location::kNone, {{Location::kNone, 0, 0}}).windows, 0u);
}

TEST(Evaluation, OuterPositionIsScoredOnlyForLocatedOuterWindowsOfKnownPosition) {
  Evaluation e;
  // Two located outer windows at 3:00, one answered 3:00, one 6:00; one window answered inner.
  e.AddFile("or3", Location::kOuterRace, 0.5334, 4,
            {{Location::kOuterRace, 4, 0.5, 0.4, 0.6, true, 90},
             {Location::kOuterRace, 4, 0.5, 0.4, 0.6, true, 0},
             {Location::kInnerRace, 4, 0.5, 0.4, 0.6, true, 0}},
            0, 90);
  // Position unknown: not scored.
  e.AddFile("or", Location::kOuterRace, 0.1778, 2, {{Location::kOuterRace, 2, 0.2, 0.1, 0.3}}, 0);
  EXPECT_EQ(e.stats()[LocationIndex(Location::kOuterRace)].position_windows, 2);
  EXPECT_DOUBLE_EQ(e.OuterPositionAccuracy(), 0.5);
  EXPECT_NE(e.ToText().find("outer pit position right"), std::string::npos);
  EXPECT_NE(e.ToJson().find("\"outer_position_accuracy\":0.5"), std::string::npos);
  Evaluation none;
  EXPECT_TRUE(std::isnan(none.OuterPositionAccuracy()));
  EXPECT_EQ(none.ToText().find("outer pit position right"), std::string::npos);
}

TEST(Evaluation, ClearLineAgreementCountsWindowsWithADominantLineOfAnyClass) {
  EXPECT_TRUE(CarriesClearLine(2, 48, 3));
  EXPECT_FALSE(CarriesClearLine(5.9, 2, 2));  // below 6
  EXPECT_FALSE(CarriesClearLine(9, 8, 2));    // not 1.5x the next line
  EXPECT_TRUE(CarriesClearLine(8, 5.9, 2));   // the next is no line
  Evaluation e;
  WindowOutcome agree{Location::kInnerRace, 2, 0.2, 0.1, 0.3};
  agree.clear_line = true;
  WindowOutcome disagree = agree;
  disagree.evidence_disagrees = true;
  WindowOutcome no_line{Location::kNone};
  e.AddFile("ir", Location::kInnerRace, 0.1778, 2, {agree, agree, disagree}, 0);
  e.AddFile("n", Location::kNone, 0, 0, {no_line}, 0);
  EXPECT_NEAR(e.ClearLineAgreement(), 2.0 / 3, 1e-12);
  EXPECT_NE(e.ToText().find("indices and envelope agree"), std::string::npos);
}

TEST(Evaluation, CountsWindowsSearchedAboveTheAnalysisBandAndThoseTheyDecided) {
  Evaluation slow;
  slow.AddFile("or", Location::kOuterRace, 0.1778, 2, {{Location::kOuterRace, 2, 0.2}}, 0);
  EXPECT_EQ(slow.ToText().find("above the analysis band"), std::string::npos)
      << "said only when a window was searched there";
  Evaluation e;
  WindowOutcome searched{Location::kOuterRace, 2, 0.2, 0.1, 0.3};
  searched.wideband_analysed = true;
  WindowOutcome decided = searched;
  decided.lines_from_wideband = true;
  e.AddFile("or", Location::kOuterRace, 0.1778, 2, {searched, decided, decided}, 0);
  EXPECT_EQ(e.stats()[LocationIndex(Location::kOuterRace)].wideband_windows, 3);
  EXPECT_EQ(e.stats()[LocationIndex(Location::kOuterRace)].wideband_decided, 2);
  EXPECT_NE(e.ToText().find(
                "searched above the analysis band (recorded at >= 18 kHz): 3; the rules read those "
                "lines (the stronger) in, by true class: none 0/0 inner 0/0 outer 2/3"),
            std::string::npos)
      << e.ToText();
  EXPECT_NE(e.ToJson().find("\"wideband_decided\":2"), std::string::npos) << e.ToJson();
}

}  // namespace
}  // namespace bdx
