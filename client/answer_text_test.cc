#include "client/answer_text.h"

#include <gtest/gtest.h>

namespace bdx {
namespace {

namespace pb = bearingdx::v1;

pb::DiagnoseResponse InnerRaceAnswer() {
  pb::DiagnoseResponse r;
  r.set_location(pb::LOCATION_INNER_RACE);
  r.set_confidence(0.4);
  r.set_kurtosis_residual(6.35);
  r.set_matched_shaft_speed_rpm(1797);
  r.set_decision_basis(pb::DECISION_BASIS_ENVELOPE_LINE);
  pb::EnvelopeEvidence* e = r.mutable_envelope();
  e->set_bpfo_hz(107.36);
  e->set_bpfo(9.7);
  e->set_bpfi_hz(162.19);
  e->set_bpfi(48.0);
  e->set_bsf_hz(70.58);
  e->set_bsf2(4.8);
  return r;
}

TEST(AnswerText, EvidenceGivesEachFrequencyInHzWithItsLineStrength) {
  const std::string t = EvidenceText(InnerRaceAnswer());
  EXPECT_NE(t.find("BPFI 162.2 Hz 48.0x"), std::string::npos) << t;
  EXPECT_NE(t.find("2xBSF 141.2 Hz 4.8x"), std::string::npos) << t;
  EXPECT_NE(t.find("residual kurtosis 6.35"), std::string::npos) << t;
  EXPECT_NE(t.find("matched 1797 rpm"), std::string::npos) << t;
}

TEST(AnswerText, ReasonNamesWhatDecided) {
  pb::DiagnoseResponse r = InnerRaceAnswer();
  EXPECT_NE(ReasonText(r).find("BPFI line (48.0x"), std::string::npos) << ReasonText(r);
  r.set_decision_basis(pb::DECISION_BASIS_NO_DEFECT_EVIDENCE);
  r.set_kurtosis_residual(3.19);
  EXPECT_NE(ReasonText(r).find("not impulsive (kurtosis 3.19)"), std::string::npos)
      << ReasonText(r);
  r.set_decision_basis(pb::DECISION_BASIS_IMPULSES_WITHOUT_RACE_LINE);
  EXPECT_NE(ReasonText(r).find("ball defect"), std::string::npos) << ReasonText(r);
}

TEST(AnswerText, ABallAnswerWithImpactsOncePerTurnSaysWhatElseMakesThem) {
  pb::DiagnoseResponse r = InnerRaceAnswer();
  r.set_location(pb::LOCATION_BALL);
  r.set_decision_basis(pb::DECISION_BASIS_IMPULSES_WITHOUT_RACE_LINE);
  r.mutable_envelope()->set_shaft(13.0);
  EXPECT_EQ(ReasonText(r).find("shaft turn"), std::string::npos) << "not flagged";
  r.set_impacts_at_shaft_rate(true);
  const std::string t = ReasonText(r);
  EXPECT_NE(t.find("taken as a ball defect; but the impacts repeat once per shaft turn (shaft "
                   "line 13.0x)"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("loose or rubbing part"), std::string::npos) << t;
}

TEST(AnswerText, ALineTakenByTheHalfOrderCombIsSaidWithTheCombsStrength) {
  pb::DiagnoseResponse r = InnerRaceAnswer();
  r.set_location(pb::LOCATION_BALL);
  r.set_decision_basis(pb::DECISION_BASIS_IMPULSES_WITHOUT_RACE_LINE);
  r.mutable_shaft_comb()->set_half_orders(9.2);
  r.mutable_shaft_comb()->set_step_orders(0.5);
  EXPECT_EQ(ReasonText(r).find("half orders"), std::string::npos) << "not flagged";
  r.set_race_line_on_shaft_comb(true);
  const std::string t = ReasonText(r);
  EXPECT_NE(t.find("lay on the shaft's half orders (their median 9.2x) and was not read as a "
                   "race line: impacts every second shaft turn, as a looseness makes them"),
            std::string::npos)
      << t;
  // Read from the wideband set when the rules read those lines.
  r.set_lines_from_wideband(true);
  r.mutable_wideband()->mutable_shaft_comb()->set_integer_orders(5.5);
  r.mutable_wideband()->mutable_shaft_comb()->set_step_orders(1);
  EXPECT_NE(ReasonText(r).find("integer orders (their median 5.5x) and was not read as a race "
                               "line: impacts every shaft turn, as a knock, a rub or a loose part"),
            std::string::npos)
      << ReasonText(r);
}

TEST(AnswerText, AnInnerLineOnTheShaftsIntegerOrdersSaysAKnockMakesItTooAndHowLongToListen) {
  // The 6203 at 1500 rpm: BPFI 123.68 Hz, 1.32 Hz from 5 f_r (125 Hz).
  pb::DiagnoseResponse r = InnerRaceAnswer();
  r.mutable_envelope()->set_bpfi_hz(123.68);
  r.mutable_envelope()->set_shaft_hz(25.0);
  r.mutable_shaft_comb()->set_integer_orders(7.4);
  r.mutable_shaft_comb()->set_step_orders(1);
  r.mutable_shaft_comb()->set_bpfi_on_comb(true);
  EXPECT_EQ(ReasonText(r).find("knock"), std::string::npos) << "not flagged";
  r.set_inner_line_on_shaft_comb(true);
  const std::string t = ReasonText(r);
  EXPECT_NE(t.find("; but BPFI lies 1.32 Hz from 5x the shaft speed, where the shaft's integer "
                   "orders stand (their median 7.4x): a knock or a rub every shaft turn makes "
                   "the same lines, and only windows of 2 s or more"),
            std::string::npos)
      << t;
  EvidenceFlagTally tally;
  tally.Add(r);
  tally.Add(InnerRaceAnswer());
  EXPECT_NE(tally.Text(2).find("an inner-race BPFI on the shaft's standing integer orders (a "
                               "knock every turn makes it too) in 1 of 2 windows"),
            std::string::npos)
      << tally.Text(2);
  JsonObject summary;
  tally.AddJson(&summary);
  EXPECT_NE(summary.str().find("\"inner_line_on_shaft_comb_windows\":1"), std::string::npos)
      << summary.str();
}

TEST(AnswerText, ALoosenessIsNamedAsWhatTheNoneRestsOn) {
  pb::DiagnoseResponse r = InnerRaceAnswer();
  r.set_location(pb::LOCATION_NONE);
  r.set_decision_basis(pb::DECISION_BASIS_NO_DEFECT_EVIDENCE);
  EXPECT_STREQ(NoneText(r), "no defect evidence");
  r.set_decision_basis(pb::DECISION_BASIS_IMPACTS_EVERY_SECOND_TURN);
  r.set_kurtosis_residual(9.1);
  r.mutable_shaft_comb()->set_half_orders(8.6);
  r.mutable_shaft_comb()->set_step_orders(0.5);
  r.set_race_line_on_shaft_comb(true);
  EXPECT_STREQ(NoneText(r), "a looseness: impacts every second shaft turn");
  EXPECT_EQ(ReasonText(r),
            "impulsive (residual kurtosis 9.10) with no race line, struck every second shaft "
            "turn (the shaft's half orders 8.6x): a looseness, not a bearing defect; check the "
            "fits and the mounting; a line in a race's slip search lay on those half orders and "
            "was not read as a race line");
}

TEST(AnswerText, WidebandLinesAreShownAndNamedWhenTheyDecided) {
  pb::DiagnoseResponse r = InnerRaceAnswer();
  EXPECT_EQ(EvidenceText(r).find("at 48000 Hz"), std::string::npos) << "not analysed";
  pb::WidebandEvidence* w = r.mutable_wideband();
  w->set_sample_rate_hz(48000);
  w->set_band_low_hz(7500);
  w->set_band_high_hz(10500);
  w->set_bpfo(21.9);
  w->set_bpfi(3.1);
  w->set_bsf2(2.0);
  w->set_kurtosis_residual(3.98);
  const std::string t = EvidenceText(r);
  EXPECT_NE(t.find("at 48000 Hz (band 7500-10500 Hz): BPFO 21.9x"), std::string::npos) << t;
  EXPECT_NE(ReasonText(r).find("BPFI line (48.0x its background)"), std::string::npos)
      << "the analysis band's lines decided: " << ReasonText(r);
  r.set_lines_from_wideband(true);
  EXPECT_NE(ReasonText(r).find("BPFO line (21.9x its background in the 7500-10500 Hz band at "
                               "48000 Hz)"),
            std::string::npos)
      << ReasonText(r);
}

TEST(AnswerText, BaselineNamesTheAssetThatServedAndIsEmptyWithout) {
  pb::DiagnoseResponse r = InnerRaceAnswer();
  EXPECT_EQ(BaselineText(r), "");
  r.set_asset_baseline_id("pump-7");
  EXPECT_EQ(BaselineText(r), "asset pump-7 (its AR model and thresholds)");
}

TEST(AnswerText, LowConfidenceFlagsOnlyWeakFaultAnswers) {
  pb::DiagnoseResponse r = InnerRaceAnswer();
  EXPECT_FALSE(LowConfidence(r));
  r.set_confidence(0.02);
  EXPECT_TRUE(LowConfidence(r));
  r.set_location(pb::LOCATION_NONE);
  EXPECT_FALSE(LowConfidence(r));  // "none" makes no claim to act on
}

TEST(AnswerText, ClockPositionCountsFromTheLoadCentreAtSix) {
  EXPECT_EQ(ClockPosition(0), "6:00");
  EXPECT_EQ(ClockPosition(90), "3:00");
  EXPECT_EQ(ClockPosition(180), "12:00");
  EXPECT_EQ(ClockPosition(270), "9:00");
  EXPECT_EQ(ClockPosition(-90), "9:00");
  EXPECT_EQ(ClockPosition(15), "5:30");
}

TEST(AnswerText, OuterPositionIsShownOnlyForOuterAnswersAwayFromSixOrUndetermined) {
  bearingdx::v1::DiagnoseResponse r;
  r.set_location(bearingdx::v1::LOCATION_OUTER_RACE);
  r.add_outer_positions_spanned_deg(0);
  EXPECT_EQ(OuterPositionText(r), "");
  r.set_outer_position_deg(90);
  r.clear_outer_positions_spanned_deg();
  r.add_outer_positions_spanned_deg(90);
  EXPECT_EQ(OuterPositionText(r), "outer pit at 3:00");
  r.add_outer_positions_spanned_deg(180);
  EXPECT_NE(OuterPositionText(r).find("not determined: 3:00, 12:00"), std::string::npos);
  r.set_location(bearingdx::v1::LOCATION_INNER_RACE);
  EXPECT_EQ(OuterPositionText(r), "");
}

TEST(AnswerText, SixOClockIsShownWhenTheBuildSimulatedOtherPositions) {
  bearingdx::v1::DiagnoseResponse r;
  r.set_location(bearingdx::v1::LOCATION_OUTER_RACE);
  r.add_outer_positions_spanned_deg(0);
  r.set_outer_positions_in_build(1);  // 6:00 only: not a measurement
  EXPECT_EQ(OuterPositionText(r), "");
  r.set_outer_positions_in_build(3);  // 6:00, 3:00, 12:00: 6:00 told apart from the others
  EXPECT_EQ(OuterPositionText(r), "outer pit at 6:00");
}

TEST(AnswerText, OuterPositionTallySaysWhereTheWindowsPutThePit) {
  pb::DiagnoseResponse r;
  r.set_location(pb::LOCATION_OUTER_RACE);
  r.set_outer_positions_in_build(1);
  r.add_outer_positions_spanned_deg(0);
  OuterPositionTally single;
  single.Add(r);
  EXPECT_EQ(single.Text(), "");  // a 6:00-only build measures no position
  r.set_outer_positions_in_build(3);
  OuterPositionTally tally;
  tally.Add(r);  // 6:00
  r.set_outer_position_deg(180);
  r.set_outer_positions_spanned_deg(0, 180);
  tally.Add(r);  // 12:00
  tally.Add(r);  // 12:00
  r.add_outer_positions_spanned_deg(90);
  tally.Add(r);  // not determined
  pb::DiagnoseResponse inner;
  inner.set_location(pb::LOCATION_INNER_RACE);
  tally.Add(inner);  // not an outer window
  EXPECT_EQ(tally.Text(), "outer pit at 12:00 in 2, 6:00 in 1 of 4 windows");
  EXPECT_EQ(tally.undetermined(), 1);
  OuterPositionTally none_placed;
  none_placed.Add(r);
  EXPECT_EQ(none_placed.Text(), "outer pit position not determined in any of 1 windows");
}

TEST(AnswerText, ModelFitIsShownOnlyForFaultAnswersOutsideTheModel) {
  pb::DiagnoseResponse r;
  r.set_location(pb::LOCATION_INNER_RACE);
  EXPECT_EQ(ModelFitText(r), "") << "not measured";
  r.set_fit_ratio(0.8);
  EXPECT_EQ(ModelFitText(r), "") << "within the model's scatter";
  r.set_fit_ratio(3.66);
  const std::string t = ModelFitText(r);
  EXPECT_NE(t.find("outside the model: 3.7x"), std::string::npos) << t;
  EXPECT_NE(t.find("size is not known"), std::string::npos) << t;
  r.set_location(pb::LOCATION_NONE);
  EXPECT_EQ(ModelFitText(r), "") << "no size to doubt";
}

}  // namespace
}  // namespace bdx
