#include "engine/sim/calibration_json.h"

#include <gtest/gtest.h>

namespace bdx {
namespace {

// A calibration's "simulator" object read into *o; `found` as SimulatorOptionsFromCalibration
// gives it.
Status ReadSimulator(const char* json, SimulatorOptions* o, bool* found = nullptr) {
  bool unused = false;
  return SimulatorOptionsFromCalibration(json, o, found != nullptr ? found : &unused);
}

TEST(CalibrationJson, PitContactEllipseIsABooleanModelOption) {
  SimulatorOptions o;
  bool found = false;
  ASSERT_TRUE(ReadSimulator(R"({"simulator":{"pit_contact_ellipse":true}})", &o, &found).ok());
  EXPECT_TRUE(found);
  EXPECT_TRUE(o.pit_contact_ellipse);
  const Status s = ReadSimulator(R"({"simulator":{"pit_contact_ellipse":1}})", &o);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("pit_contact_ellipse"), std::string::npos) << s.ToString();
}

TEST(CalibrationJson, AxialPreloadIsANonNegativeModelOption) {
  SimulatorOptions o;
  ASSERT_TRUE(ReadSimulator(R"({"simulator":{"axial_preload_n":187.5}})", &o).ok());
  EXPECT_DOUBLE_EQ(o.axial_preload_n, 187.5);
  // 0 is a bearing without a spring, which a fit over preloads may choose.
  ASSERT_TRUE(ReadSimulator(R"({"simulator":{"axial_preload_n":0}})", &o).ok());
  EXPECT_DOUBLE_EQ(o.axial_preload_n, 0);
  const Status s = ReadSimulator(R"({"simulator":{"axial_preload_n":-1}})", &o);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("axial_preload_n"), std::string::npos) << s.ToString();
  EXPECT_NE(s.message().find(">= 0"), std::string::npos) << s.ToString();
}

TEST(CalibrationJson, HousingRadiusIsAModelOption) {
  SimulatorOptions o;
  ASSERT_TRUE(ReadSimulator(R"({"simulator":{"housing_outer_radius_mm":29}})", &o).ok());
  EXPECT_DOUBLE_EQ(o.housing_outer_radius_mm, 29);
}

TEST(CalibrationJson, AZeroStiffnessIsRefused) {
  SimulatorOptions o;
  const Status s = ReadSimulator(R"({"simulator":{"support_radial_stiffness_n_m":0}})", &o);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("positive"), std::string::npos) << s.ToString();
}

TEST(CalibrationJson, UnknownSimulatorKeyIsRefusedNamingIt) {
  SimulatorOptions o;
  const Status s = ReadSimulator(R"({"simulator":{"ring_color":2}})", &o);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("ring_color"), std::string::npos) << s.ToString();
}

}  // namespace
}  // namespace bdx
