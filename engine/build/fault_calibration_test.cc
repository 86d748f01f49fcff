#include "engine/build/fault_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "engine/core/test_bearing.h"
#include "engine/dsp/band_power.h"
#include "engine/dsp/features.h"
#include "engine/sim/calibration_json.h"
#include "engine/sim/simulate.h"

namespace bdx {
namespace {

constexpr double kRateHz = 12000;
constexpr double kDurationS = 0.5;

using testing::Bearing6205;

constexpr double kNoiseGRms = 0.02;  // the bases' background, g RMS

// A row's raw record simulated with `options` (seed 1), as the fit simulates them, g.
std::vector<double> SimulatedRecord(const SimulatorOptions& options, Location location,
                                    double width_mm, double rpm, double noise_g_rms = kNoiseGRms) {
  SimulationRequest req;
  req.bearing = Bearing6205();
  req.shaft_speed_rpm = rpm;
  req.defects.push_back({location, width_mm, 0.2794, 0});
  req.duration_s = kDurationS;
  req.sample_rate_hz = kRateHz;
  req.noise_g_rms = noise_g_rms;
  req.seed = 1;
  std::vector<double> accel;
  EXPECT_TRUE(SimulateAcceleration(req, options, &accel).ok());
  return accel;
}

// That row's features.
FeatureVector SimulatedFeatures(const SimulatorOptions& options, Location location, double width_mm,
                                double rpm, double noise_g_rms = kNoiseGRms) {
  const std::vector<double> accel = SimulatedRecord(options, location, width_mm, rpm, noise_g_rms);
  FeatureExtractor fx;
  Features f;
  EXPECT_TRUE(fx.Extract(accel.data(), accel.size(), kRateHz, rpm, Bearing6205(), &f).ok());
  return ToFeatureVector(f.indices, f.envelope);
}

// That row's structural band shares.
BandShares SimulatedBands(const SimulatorOptions& options, Location location, double width_mm,
                          double rpm) {
  const std::vector<double> accel = SimulatedRecord(options, location, width_mm, rpm);
  BandShares b;
  EXPECT_TRUE(StructuralBandShares(accel.data(), accel.size(), kRateHz, &b).ok());
  return b;
}

// A reference recording whose "real" features are those `options` simulates (seed 1).
ReferenceFault Reference(const std::string& name, Location location, double width_mm, double rpm,
                         const SimulatorOptions& options, double noise_g_rms = kNoiseGRms) {
  ReferenceFault r;
  r.name = name;
  r.location = location;
  r.width_mm = width_mm;
  r.depth_mm = 0.2794;
  r.shaft_speed_rpm = rpm;
  if (location != Location::kNone)
    r.real = SimulatedFeatures(options, location, width_mm, rpm, noise_g_rms);
  return r;
}

FaultCalibrationOptions QuickOptions() {
  FaultCalibrationOptions o;
  o.seeds = 1;
  o.duration_s = kDurationS;
  o.sample_rate_hz = kRateHz;
  o.global_evaluations = 16;
  o.local_max_evaluations = 24;
  // Clearance and slip held at the start (a box of one point) so the test fits two parameters.
  o.min_clearance_um = o.max_clearance_um = 10;
  o.max_cage_slip_jitter = 0;
  return o;
}

// QuickOptions with no search: the fit evaluates its start only.
FaultCalibrationOptions StartOnlyOptions() {
  FaultCalibrationOptions o = QuickOptions();
  o.global_evaluations = 0;
  o.local_max_evaluations = 0;
  return o;
}

TEST(FaultCalibration, RecoversTheLoadAndDampingThatMadeTheReferences) {
  SimulatorOptions truth;
  truth.machine_radial_load_n = 400;
  truth.contact_damping_n_s_m = 120;
  const std::vector<ReferenceFault> refs = {
      Reference("inner", Location::kInnerRace, 0.3, 1750, truth),
      Reference("outer", Location::kOuterRace, 0.5, 1750, truth)};
  const std::string base = "{\"noise_g_rms\":0.02}";
  FaultCalibrationSummary s;
  ASSERT_TRUE(CalibrateOnReferenceFaults(Bearing6205(), base, refs, QuickOptions(), &s).ok());
  EXPECT_GT(s.objective_start, 0.05);  // the default model is measurably off
  EXPECT_LT(s.objective, 0.25 * s.objective_start);
  // The features move with the load zone and the impact damping; the fit lands near both.
  EXPECT_GT(s.fitted.machine_radial_load_n, 400 / 2.5);
  EXPECT_LT(s.fitted.machine_radial_load_n, 400 * 2.5);
  EXPECT_GT(s.fitted.contact_damping_n_s_m, 120 / 3.0);
  EXPECT_LT(s.fitted.contact_damping_n_s_m, 120 * 3.0);
  EXPECT_DOUBLE_EQ(s.fitted.diametral_clearance_um, 10);
  ASSERT_EQ(s.recordings.size(), 2u);
  EXPECT_EQ(s.recordings[1].features.back(), RaceLineFeature(Location::kOuterRace));
  EXPECT_EQ(s.evaluations, 1 + s.global_evaluations + s.local_evaluations);
}

TEST(FaultCalibration, RecoversTheSupportFromTheBandSharesOfTheImpacts) {
  // A base whose soft support (the healthy fit's 5.2 MN/m) rings the impacts at 1-2 kHz, and
  // references made with it 8x stiffer (2-3 kHz). Only the support is free.
  const std::string base =
      "{\"noise_g_rms\":0.02,\"simulator\":{\"support_radial_stiffness_n_m\":5.2e6,"
      "\"support_tangential_stiffness_n_m\":5.2e6}}";
  SimulatorOptions truth;
  truth.support_radial_stiffness_n_m = truth.support_tangential_stiffness_n_m = 8 * 5.2e6;
  std::vector<ReferenceFault> refs = {Reference("inner", Location::kInnerRace, 0.3, 1750, truth)};
  refs[0].real_bands = SimulatedBands(truth, Location::kInnerRace, 0.3, 1750);
  FaultCalibrationOptions o = QuickOptions();
  o.max_machine_radial_load_n = 0;
  o.min_contact_damping_n_s_m = o.max_contact_damping_n_s_m =
      SimulatorOptions().contact_damping_n_s_m;
  o.support_stiffness_range = 30;
  FaultCalibrationSummary s;
  ASSERT_TRUE(CalibrateOnReferenceFaults(Bearing6205(), base, refs, o, &s).ok());
  EXPECT_DOUBLE_EQ(s.base_support_radial_n_m, 5.2e6);
  EXPECT_GT(s.fitted.support_stiffness_factor, 8 / 1.5);
  EXPECT_LT(s.fitted.support_stiffness_factor, 8 * 1.5);
  ASSERT_EQ(s.recordings.size(), 1u);
  EXPECT_LT(s.recordings[0].band_overlap_start, 0.6);
  EXPECT_GT(s.recordings[0].band_overlap_fitted, 0.9);
  // The written calibration carries the fitted support in N/m.
  std::string json;
  ASSERT_TRUE(FaultCalibrationJson(base, s, refs, &json).ok());
  SimulatorOptions written;
  bool found = false;
  ASSERT_TRUE(SimulatorOptionsFromCalibration(json, &written, &found).ok());
  EXPECT_NEAR(written.support_radial_stiffness_n_m, 5.2e6 * s.fitted.support_stiffness_factor, 1);
  EXPECT_NEAR(written.support_tangential_stiffness_n_m, 5.2e6 * s.fitted.support_stiffness_factor,
              1);
}

TEST(FaultCalibration, RecoversTheFloorUnderTheImpacts) {
  // References whose background is 3x the base's (white here, as the base has no colouring):
  // the impacts stand lower over it, so the impulse factor and the race line fall. Only the
  // gain is free.
  const std::string base = "{\"noise_g_rms\":0.02}";
  const SimulatorOptions model;
  const std::vector<ReferenceFault> refs = {
      Reference("inner", Location::kInnerRace, 0.3, 1750, model, 3 * kNoiseGRms),
      Reference("outer", Location::kOuterRace, 0.5, 1750, model, 3 * kNoiseGRms)};
  FaultCalibrationOptions o = QuickOptions();
  o.max_machine_radial_load_n = 0;
  o.min_contact_damping_n_s_m = o.max_contact_damping_n_s_m = model.contact_damping_n_s_m;
  o.max_background_gain = 10;
  FaultCalibrationSummary s;
  ASSERT_TRUE(CalibrateOnReferenceFaults(Bearing6205(), base, refs, o, &s).ok());
  EXPECT_DOUBLE_EQ(s.base_noise_g_rms, kNoiseGRms);
  EXPECT_DOUBLE_EQ(s.start.background_gain, 1);
  EXPECT_GT(s.objective_start, 0.05);
  EXPECT_LT(s.objective, 0.25 * s.objective_start);
  EXPECT_GT(s.fitted.background_gain, 3 / 1.3);
  EXPECT_LT(s.fitted.background_gain, 3 * 1.3);
  // The written calibration carries the level (g RMS) and says it was fitted.
  std::string json;
  ASSERT_TRUE(FaultCalibrationJson(base, s, refs, &json).ok());
  double noise = 0;
  bool found = false;
  ASSERT_TRUE(CalibrationNoiseGRms(json, &noise, &found).ok());
  EXPECT_NEAR(noise, kNoiseGRms * s.fitted.background_gain, 1e-9);
  EXPECT_NE(json.find("background_gain"), std::string::npos);
}

TEST(FaultCalibration, RecoversTheAxialPreloadThatMadeTheReferences) {
  // References made with a wave spring's 60 N, which loads every ball: an inner pit strikes
  // all round the turn instead of only under the rotor's weight. Only the preload is free.
  SimulatorOptions truth;
  truth.axial_preload_n = 60;
  const std::vector<ReferenceFault> refs = {
      Reference("inner", Location::kInnerRace, 0.3, 1750, truth),
      Reference("ball", Location::kBall, 0.3, 1750, truth)};
  FaultCalibrationOptions o = QuickOptions();
  o.max_machine_radial_load_n = 0;
  o.min_contact_damping_n_s_m = o.max_contact_damping_n_s_m = truth.contact_damping_n_s_m;
  o.max_axial_preload_n = 500;
  const std::string base = "{\"noise_g_rms\":0.02}";
  FaultCalibrationSummary s;
  ASSERT_TRUE(CalibrateOnReferenceFaults(Bearing6205(), base, refs, o, &s).ok());
  EXPECT_DOUBLE_EQ(s.start.axial_preload_n, 0);
  EXPECT_GT(s.objective_start, 0.05);
  EXPECT_LT(s.objective, 0.25 * s.objective_start);
  EXPECT_GT(s.fitted.axial_preload_n, 60 / 2.0);
  EXPECT_LT(s.fitted.axial_preload_n, 60 * 2.0);
  std::string json;
  ASSERT_TRUE(FaultCalibrationJson(base, s, refs, &json).ok());
  SimulatorOptions written;
  bool found = false;
  ASSERT_TRUE(SimulatorOptionsFromCalibration(json, &written, &found).ok());
  EXPECT_DOUBLE_EQ(written.axial_preload_n, s.fitted.axial_preload_n);
  o.max_axial_preload_n = -1;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("max_axial_preload_n"), std::string::npos);
}

TEST(FaultCalibration, ABasePreloadIsKeptWhenThePreloadIsNotFitted) {
  const std::vector<ReferenceFault> refs = {
      Reference("outer", Location::kOuterRace, 0.4, 1797, SimulatorOptions{})};
  FaultCalibrationSummary s;
  ASSERT_TRUE(CalibrateOnReferenceFaults(
                  Bearing6205(), "{\"noise_g_rms\":0.02,\"simulator\":{\"axial_preload_n\":40}}",
                  refs, StartOnlyOptions(), &s)
                  .ok());
  EXPECT_DOUBLE_EQ(s.start.axial_preload_n, 40);
  EXPECT_DOUBLE_EQ(s.fitted.axial_preload_n, 40);
}

TEST(FaultCalibration, RejectsAFloorGainWithoutABackground) {
  const std::vector<ReferenceFault> refs = {
      Reference("inner", Location::kInnerRace, 0.3, 1750, SimulatorOptions{})};
  FaultCalibrationOptions o = QuickOptions();
  o.max_background_gain = 4;
  FaultCalibrationSummary s;
  const Status st = CalibrateOnReferenceFaults(Bearing6205(), "{}", refs, o, &s);
  EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(st.message().find("noise_g_rms"), std::string::npos);
  o.max_background_gain = 0.5;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("max_background_gain"), std::string::npos);
}

TEST(FaultCalibration, ReferencesMadeByTheStartModelAreFittedAtZero) {
  const std::vector<ReferenceFault> refs = {
      Reference("ball", Location::kBall, 0.4, 1797, SimulatorOptions{})};
  FaultCalibrationSummary s;
  ASSERT_TRUE(CalibrateOnReferenceFaults(Bearing6205(), "{\"noise_g_rms\":0.02}", refs,
                                         StartOnlyOptions(), &s)
                  .ok());
  EXPECT_DOUBLE_EQ(s.objective_start, 0);  // same model, same seed: bit-identical features
  for (double l : s.recordings[0].log_start) EXPECT_DOUBLE_EQ(l, 0);
}

TEST(FaultCalibration, RejectsReferencesWithoutAFaultAndInvalidOptions) {
  const std::vector<ReferenceFault> refs = {
      Reference("healthy", Location::kNone, 0.2, 1797, SimulatorOptions{})};
  FaultCalibrationSummary s;
  Status st = CalibrateOnReferenceFaults(Bearing6205(), "", refs, QuickOptions(), &s);
  EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(st.message().find("healthy"), std::string::npos);
  EXPECT_EQ(CalibrateOnReferenceFaults(Bearing6205(), "", {}, QuickOptions(), &s).code(),
            Status::Code::kInvalidArgument);
  FaultCalibrationOptions o;
  std::string error;
  o.seeds = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("seeds"), std::string::npos);
  o = FaultCalibrationOptions{};
  o.min_clearance_um = 30;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("clearance"), std::string::npos);
}

TEST(FaultCalibration, TheWrittenCalibrationCarriesTheFitAndKeepsTheBase) {
  FaultCalibrationSummary s;
  s.fitted.machine_radial_load_n = 321;
  s.fitted.diametral_clearance_um = 4.5;
  s.fitted.contact_damping_n_s_m = 77;
  s.fitted.cage_slip_jitter = 0.012;
  ReferenceFault r;
  r.name = "a \"quoted\" name.mat";
  r.location = Location::kInnerRace;
  r.width_mm = 0.18;
  r.depth_mm = 0.28;
  r.shaft_speed_rpm = 1797;
  const std::string base =
      "{\"kind\":\"bdx_calibration/1\",\"noise_g_rms\":0.07,"
      "\"simulator\":{\"rayleigh_alpha_1_s\":68}}";
  std::string json;
  ASSERT_TRUE(FaultCalibrationJson(base, s, {r}, &json).ok());
  SimulatorOptions o;
  bool found = false;
  ASSERT_TRUE(SimulatorOptionsFromCalibration(json, &o, &found).ok());
  ASSERT_TRUE(found);
  EXPECT_DOUBLE_EQ(o.rayleigh_alpha_1_s, 68);  // the healthy fit is kept
  EXPECT_DOUBLE_EQ(o.machine_radial_load_n, 321);
  EXPECT_DOUBLE_EQ(o.diametral_clearance_um, 4.5);
  EXPECT_DOUBLE_EQ(o.contact_damping_n_s_m, 77);
  EXPECT_DOUBLE_EQ(o.cage_slip_jitter, 0.012);
  double noise = 0;
  ASSERT_TRUE(CalibrationNoiseGRms(json, &noise, &found).ok());
  EXPECT_DOUBLE_EQ(noise, 0.07);
  EXPECT_NE(json.find("bdx_calibration/3"), std::string::npos);
  EXPECT_NE(json.find("reference faults"), std::string::npos);
  EXPECT_EQ(ExtendCalibration("not json", {}, "{}", &json).code(), Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace bdx
