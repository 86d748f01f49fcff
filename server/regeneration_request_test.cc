#include "server/regeneration_request.h"

#include <gtest/gtest.h>

#include "engine/sim/calibration_json.h"

namespace bdx {
namespace {

namespace pb = bearingdx::v1;

pb::StartRegenerationRequest Minimal() {
  pb::StartRegenerationRequest r;
  r.mutable_widths()->set_start_mm(0.1);
  r.mutable_widths()->set_stop_mm(0.3);
  r.mutable_widths()->set_step_mm(0.1);
  r.add_shaft_speed_rpm(1797);
  return r;
}

TEST(RegenerationRequest, DefaultsAreFilledSoTheStoredRequestDeterminesTheBuild) {
  pb::StartRegenerationRequest r = Minimal();
  FillRegenerationDefaults(&r);
  EXPECT_EQ(r.bearing(), "6205-2RS");
  EXPECT_EQ(r.locations_size(), 3);
  EXPECT_EQ(r.sample_rate_hz(), 12000);
  EXPECT_EQ(r.seed(), 1u);
  ASSERT_TRUE(r.has_healthy_rows());
  EXPECT_EQ(r.healthy_rows(), 2);
  BuildSpec spec;
  ASSERT_TRUE(SpecFromRequest(r, &spec).ok());
  EXPECT_EQ(spec.RowCount(), 2 + 3 * 3);

  // The JSON round trip gives the identical spec (what a resume after a crash relies on).
  pb::StartRegenerationRequest back;
  ASSERT_TRUE(RequestFromJson(RequestToJson(r), &back).ok());
  BuildSpec again;
  ASSERT_TRUE(SpecFromRequest(back, &again).ok());
  EXPECT_EQ(again.ToJson(), spec.ToJson());
  EXPECT_EQ(RequestFromJson("{not json", &back).code(), Status::Code::kCorruption);
}

TEST(RegenerationRequest, ErrorsNameTheField) {
  pb::StartRegenerationRequest r = Minimal();
  FillRegenerationDefaults(&r);
  r.add_radial_load_n(10);
  r.add_radial_load_n(20);
  BuildSpec spec;
  Status s = SpecFromRequest(r, &spec);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("radial_load_n"), std::string::npos) << s.message();
  r = Minimal();
  FillRegenerationDefaults(&r);
  r.add_locations(pb::LOCATION_NONE);
  s = SpecFromRequest(r, &spec);
  EXPECT_NE(s.message().find("locations"), std::string::npos) << s.message();
}

TEST(RegenerationRequest, CalibrationSimulatorParametersAreAppliedAndChecked) {
  SimulatorOptions o;
  bool found = true;
  ASSERT_TRUE(SimulatorOptionsFromCalibration("{}", &o, &found).ok());
  EXPECT_FALSE(found);
  ASSERT_TRUE(SimulatorOptionsFromCalibration(
                  R"({"simulator":{"rayleigh_alpha_1_s":64,"support_radial_stiffness_n_m":2e8}})",
                  &o, &found)
                  .ok());
  EXPECT_TRUE(found);
  EXPECT_EQ(o.rayleigh_alpha_1_s, 64);
  EXPECT_EQ(o.support_radial_stiffness_n_m, 2e8);
  EXPECT_EQ(o.rayleigh_beta_s, SimulatorOptions().rayleigh_beta_s);  // untouched
  EXPECT_FALSE(
      SimulatorOptionsFromCalibration(R"({"simulator":{"rayleigh_beta_s":-1}})", &o, &found).ok());
  EXPECT_FALSE(SimulatorOptionsFromCalibration(R"({"simulator":{"x":1}})", &o, &found).ok());
  EXPECT_FALSE(SimulatorOptionsFromCalibration("[]", &o, &found).ok());
}

TEST(RegenerationRequest, CalibrationBackgroundColoursTheBuildsNoise) {
  pb::StartRegenerationRequest r = Minimal();
  FillRegenerationDefaults(&r);
  r.set_calibration_json(
      R"({"kind":"bdx_calibration/2","noise_g_rms":0.06,"simulator":{"sensor_mount_hz":3000,)"
      R"("sensor_mount_damping_ratio":0.1},"background":{"model":"ar","sample_rate_hz":12000,)"
      R"("ar_coefficients":[1.2,-0.6]}})");
  BuildSpec spec;
  ASSERT_TRUE(SpecFromRequest(r, &spec).ok());
  EXPECT_EQ(spec.noise_g_rms, 0.06);
  EXPECT_EQ(spec.noise_ar, (std::vector<double>{1.2, -0.6}));
  EXPECT_NE(spec.ToJson().find("\"noise_ar\":[1.2,-0.59999999999999998]"), std::string::npos)
      << spec.ToJson();
  SimulatorOptions o;
  bool found = false;
  ASSERT_TRUE(SimulatorOptionsFromCalibration(r.calibration_json(), &o, &found).ok());
  EXPECT_EQ(o.sensor_mount_hz, 3000);
  EXPECT_EQ(o.sensor_mount_damping_ratio, 0.1);
  ASSERT_TRUE(
      SimulatorOptionsFromCalibration(
          R"({"simulator":{"cage_slip_jitter":0.015,"diametral_clearance_um":2}})", &o, &found)
          .ok());
  EXPECT_EQ(o.cage_slip_jitter, 0.015);
  EXPECT_EQ(o.diametral_clearance_um, 2);

  // A white calibration (kind 1) leaves the spec as it always was: no noise_ar key.
  r.set_calibration_json(R"({"kind":"bdx_calibration/1","noise_g_rms":0.06})");
  ASSERT_TRUE(SpecFromRequest(r, &spec).ok());
  EXPECT_TRUE(spec.noise_ar.empty());
  EXPECT_EQ(spec.ToJson().find("noise_ar"), std::string::npos);

  // Fitted at another rate, unstable, or not an AR model: refused, saying why.
  r.set_noise_g_rms(0.05);
  r.set_sample_rate_hz(48000);
  r.set_calibration_json(
      R"({"background":{"model":"ar","sample_rate_hz":12000,"ar_coefficients":[0.5]}})");
  Status s = SpecFromRequest(r, &spec);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("12000"), std::string::npos) << s.message();
  // With no background to colour (noise 0) the model's rate does not matter.
  r.set_noise_g_rms(0);
  ASSERT_TRUE(SpecFromRequest(r, &spec).ok());
  EXPECT_TRUE(spec.noise_ar.empty());
  r.set_sample_rate_hz(12000);
  r.set_calibration_json(
      R"({"background":{"model":"ar","sample_rate_hz":12000,"ar_coefficients":[1.5]}})");
  EXPECT_EQ(SpecFromRequest(r, &spec).code(), Status::Code::kInvalidArgument);
  r.set_calibration_json(R"({"background":{"model":"psd","sample_rate_hz":12000}})");
  EXPECT_EQ(SpecFromRequest(r, &spec).code(), Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace bdx
