#include "engine/build/clearance_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "engine/core/test_bearing.h"
#include "engine/sim/calibration_json.h"

namespace bdx {
namespace {

constexpr double kRateHz = 12000;
constexpr double kDurationS = 0.5;
// White background, g RMS: the default model's own healthy vibration shows through it.
const char kBase[] = "{\"noise_g_rms\":0.004}";

using testing::Bearing6205;

ClearanceFitOptions QuickOptions() {
  ClearanceFitOptions o;
  o.clearances_um = {1, 5, 20};
  o.seeds = 2;
  o.duration_s = kDurationS;
  o.sample_rate_hz = kRateHz;
  return o;
}

// A healthy "recording" whose features are the median of 4 rows the base model simulates with
// `clearance_um` and `preload_n` (seeds 1..4: not the fit's 1..2 alone).
ReferenceFault HealthyRecording(double clearance_um, double rpm, double preload_n = 0) {
  std::unique_ptr<ReferenceRowSimulator> rows;
  EXPECT_TRUE(
      ReferenceRowSimulator::Create(Bearing6205(), kBase, 4, kDurationS, kRateHz, 2, &rows).ok());
  ReferenceFault r;
  r.name = "healthy";
  r.location = Location::kNone;
  r.shaft_speed_rpm = rpm;
  SimulatorOptions so = rows->base_options();
  so.diametral_clearance_um = clearance_um;
  so.axial_preload_n = preload_n;
  std::vector<FeatureVector> medians;
  EXPECT_TRUE(rows->Medians(so, {r}, &medians).ok());
  r.real = medians[0];
  return r;
}

TEST(ClearanceFit, RecoversTheClearanceThatMadeTheHealthyRecording) {
  for (double truth : {1.0, 20.0}) {
    ClearanceFitSummary s;
    ASSERT_TRUE(FitClearanceToHealthyRecordings(Bearing6205(), kBase,
                                                {HealthyRecording(truth, 1797)}, QuickOptions(), &s)
                    .ok());
    EXPECT_DOUBLE_EQ(s.clearance_um(), truth) << s.FullReport();
    ASSERT_EQ(s.score.size(), 3u);
    for (double score : s.score) EXPECT_GE(score, s.score[s.chosen]);
    // A record of 1 um and one of 20 um are told apart beyond the rows' noise.
    ASSERT_EQ(s.score_se.size(), 3u);
    for (double se : s.score_se) EXPECT_TRUE(std::isfinite(se) && se >= 0) << se;
    const int other = s.clearances_um[0] == truth ? 2 : 0;
    EXPECT_FALSE(s.WithinOneSe(other)) << s.FullReport();
    EXPECT_TRUE(s.WithinOneSe(s.chosen));
    EXPECT_DOUBLE_EQ(s.start_clearance_um, SimulatorOptions().diametral_clearance_um);
    EXPECT_FALSE(s.preload_fitted);
    EXPECT_DOUBLE_EQ(s.preload_n(), SimulatorOptions().axial_preload_n);  // the base's
  }
}

// Without a preload a 20-um bearing hands the rotor's weight from ball to ball abruptly (a BPFO
// train); 20 N of preload keeps every ball loaded. The scan tells the two apart both ways.
TEST(ClearanceFit, ScansTheAxialPreloadBesideTheClearance) {
  for (double truth_n : {0.0, 20.0}) {
    ClearanceFitOptions o = QuickOptions();
    o.clearances_um = {20};
    o.preloads_n = {0, 20};
    ClearanceFitSummary s;
    ASSERT_TRUE(FitClearanceToHealthyRecordings(Bearing6205(), kBase,
                                                {HealthyRecording(20, 1797, truth_n)}, o, &s)
                    .ok());
    EXPECT_TRUE(s.preload_fitted);
    ASSERT_EQ(s.score.size(), 2u);
    EXPECT_EQ(s.preloads_n, (std::vector<double>{0, 20}));
    EXPECT_DOUBLE_EQ(s.preload_n(), truth_n) << s.FullReport();
    EXPECT_FALSE(s.WithinOneSe(1 - s.chosen)) << s.FullReport();
    EXPECT_NE(s.BriefReport().find("axial preload"), std::string::npos) << s.BriefReport();
    std::string json;
    const Status js = ClearanceFitJson(kBase, s, &json);
    ASSERT_TRUE(js.ok()) << js.ToString();
    SimulatorOptions so;
    bool found = false;
    ASSERT_TRUE(SimulatorOptionsFromCalibration(json, &so, &found).ok()) << json;
    EXPECT_DOUBLE_EQ(so.axial_preload_n, truth_n) << json;
  }
}

TEST(ClearanceFit, RejectsFaultRecordingsAndInvalidOptions) {
  ReferenceFault fault = HealthyRecording(5, 1797);
  fault.location = Location::kInnerRace;
  ClearanceFitSummary s;
  Status st = FitClearanceToHealthyRecordings(Bearing6205(), kBase, {fault}, QuickOptions(), &s);
  EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(st.message().find("healthy"), std::string::npos) << st.ToString();
  st = FitClearanceToHealthyRecordings(Bearing6205(), kBase, {}, QuickOptions(), &s);
  EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);

  ClearanceFitOptions o = QuickOptions();
  std::string error;
  o.clearances_um = {2, 1};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("ascending"), std::string::npos) << error;
  o.clearances_um = {0, 1};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("clearances_um"), std::string::npos) << error;
  o = QuickOptions();
  o.preloads_n = {10, 5};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("preloads_n"), std::string::npos) << error;
  o.preloads_n = {-1};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("preloads_n"), std::string::npos) << error;
  o = QuickOptions();
  o.seeds = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("seeds"), std::string::npos) << error;
}

TEST(ClearanceFit, JsonCarriesTheFittedClearanceAndTheGrid) {
  ClearanceFitSummary s;
  s.clearances_um = {1, 5};
  s.preloads_n = {0, 0};
  s.score = {0.5, 2.0};
  s.score_se = {0.1, 0.1};
  s.recordings = {"normal.mat"};
  s.start_clearance_um = 10;
  s.chosen = 0;  // 1 um
  std::string json;
  ASSERT_TRUE(
      ClearanceFitJson("{\"noise_g_rms\":0.01,\"simulator\":{\"rayleigh_alpha_1_s\":70}}", s, &json)
          .ok());
  SimulatorOptions so;
  bool found = false;
  ASSERT_TRUE(SimulatorOptionsFromCalibration(json, &so, &found).ok()) << json;
  EXPECT_DOUBLE_EQ(so.diametral_clearance_um, 1);
  EXPECT_DOUBLE_EQ(so.rayleigh_alpha_1_s, 70);                         // the base's path is kept
  EXPECT_EQ(json.find("axial_preload_n"), std::string::npos) << json;  // not scanned
  EXPECT_NE(json.find("\"clearance_fit\""), std::string::npos) << json;
  EXPECT_NE(json.find("normal.mat"), std::string::npos) << json;
  EXPECT_NE(json.find("\"score_se\":0.1"), std::string::npos) << json;
  EXPECT_NE(json.find("\"within_one_se\":false"), std::string::npos) << json;  // 2.0 > 0.5 + 0.1
}

// The one-standard-error set: the best's error, not each candidate's own, sets the margin.
TEST(ClearanceFit, CandidatesWithinTheBestsStandardErrorAreNotToldApart) {
  ClearanceFitSummary s;
  s.clearances_um = {1, 2, 3};
  s.preloads_n = {0, 0, 0};
  s.score = {1.0, 1.15, 1.3};
  s.score_se = {0.2, 0.01, 0.5};
  s.chosen = 0;
  EXPECT_TRUE(s.WithinOneSe(0));
  EXPECT_TRUE(s.WithinOneSe(1));   // 1.15 <= 1.0 + 0.2
  EXPECT_FALSE(s.WithinOneSe(2));  // 1.3 > 1.2, whatever its own error
  EXPECT_NE(s.BriefReport().find("2 of 3 candidates, 1.00-2.00 um"), std::string::npos)
      << s.BriefReport();
  s.score_se = {NAN, NAN, NAN};  // not estimated: only the answer itself
  EXPECT_FALSE(s.WithinOneSe(1));
  EXPECT_EQ(s.BriefReport().find("standard error"), std::string::npos) << s.BriefReport();
}

}  // namespace
}  // namespace bdx
