// The outer pit's position as an axis of the database (issue 12 item 2). A pit away from the
// load centre carries less load and strikes differently: a database that simulated outer pits
// at 6:00 only sizes a 3:00 pit from the wrong signatures. Two small real builds (simulator and
// feature chain, no fakes) of the same grid, one at 6:00 only and one at 6:00 and 3:00, diagnose
// held-out records of 3:00 pits (new seeds).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "engine/build/build_generator.h"
#include "engine/dsp/features.h"
#include "engine/match/matcher.h"
#include "engine/sim/simulate.h"
#include "engine/store/build.h"
#include "engine/store/database.h"

namespace bdx {
namespace {

namespace fs = std::filesystem;

constexpr double kRpm = 1797;
constexpr double kNoiseG = 0.02;
constexpr double kWidthsMm[] = {0.31, 0.71};  // held-out pits, between grid points

BuildSpec GridSpec(std::vector<double> outer_angles_deg, const std::string& version) {
  BuildSpec s;
  s.bearing = "6205-2RS";
  s.locations = {Location::kOuterRace, Location::kInnerRace};
  s.widths = {0.05, 1.05, 0.025};
  s.shaft_speeds_rpm = {kRpm};
  s.duration_s = 1;
  s.noise_g_rms = kNoiseG;
  s.healthy_rows = 4;
  s.outer_angles_deg = std::move(outer_angles_deg);
  s.version = version;
  return s;
}

class OuterPosition : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("bdx-outerpos-" + std::to_string(getpid())));
    fs::create_directories(*dir_);
    std::unique_ptr<Database> db;
    ASSERT_TRUE(Database::Open((*dir_ / "db.db").string(), DatabaseOptions(), &db).ok());
    GeneratorOptions go = DefaultGeneratorOptions();
    go.threads = 2;
    go.activate = false;
    for (const auto& [angles, version, out] :
         {std::tuple{std::vector<double>{}, "six", &six_}, {{0.0, 90.0}, "six-three", &both_}}) {
      GenerateResult res;
      const Status s = GenerateBuild(db.get(), GridSpec(angles, version), go, &res);
      ASSERT_TRUE(s.ok()) << s.ToString();
      std::shared_ptr<const Build> b;
      ASSERT_TRUE(Build::LoadVersion(db.get(), version, &b).ok());
      *out = new std::shared_ptr<const Build>(b);
    }
  }
  static void TearDownTestSuite() {
    delete six_;
    delete both_;
    fs::remove_all(*dir_);
    delete dir_;
  }

  // Diagnoses held-out 3:00 records of each width; the matches in order.
  static std::vector<MatchResult> Diagnose(const Build& build) {
    Matcher matcher(std::make_shared<const Build>(build));
    FeatureExtractor fx;
    std::vector<MatchResult> out;
    for (double w : kWidthsMm) {
      for (uint64_t seed : {101, 102}) {
        SimulationRequest req;
        SetBearing(req);
        req.shaft_speed_rpm = kRpm;
        DefectSpec d;
        d.location = Location::kOuterRace;
        d.width_mm = w;
        d.angle_deg = 90;
        req.defects.push_back(d);
        req.noise_g_rms = kNoiseG;
        req.seed = seed;
        std::vector<double> accel;
        EXPECT_TRUE(SimulateAcceleration(req, &accel).ok());
        Features f;
        EXPECT_TRUE(
            fx.Extract(accel.data(), accel.size(), req.sample_rate_hz, kRpm, req.bearing, &f).ok());
        MatchResult m;
        EXPECT_TRUE(matcher.Match(f, {kRpm, NAN, MatchMode::kIndicesAndEnvelope}, &m).ok());
        out.push_back(m);
      }
    }
    return out;
  }
  static void SetBearing(SimulationRequest& req) {
    EXPECT_TRUE(FindBearing("6205-2RS", &req.bearing).ok());
  }

  static fs::path* dir_;
  static std::shared_ptr<const Build>* six_;
  static std::shared_ptr<const Build>* both_;
};
fs::path* OuterPosition::dir_ = nullptr;
std::shared_ptr<const Build>* OuterPosition::six_ = nullptr;
std::shared_ptr<const Build>* OuterPosition::both_ = nullptr;

TEST_F(OuterPosition, EachOuterWidthIsSimulatedAtEveryPosition) {
  const ConditionRows& six = (*six_)->conditions().at(0);
  const ConditionRows& both = (*both_)->conditions().at(0);
  EXPECT_EQ(six.size(), 4u + 2 * 41);
  EXPECT_EQ(both.size(), 4u + 3 * 41);
  int at_three = 0;
  for (size_t i = 0; i < both.size(); ++i) {
    if (both.angle_deg[i] == 90) {
      EXPECT_EQ(both.location[i], Location::kOuterRace);
      ++at_three;
    }
  }
  EXPECT_EQ(at_three, 41);
  for (double a : six.angle_deg) EXPECT_EQ(a, 0);
}

TEST_F(OuterPosition, APitAtThreeOClockIsSizedFromTheRowsOfItsPosition) {
  const std::vector<MatchResult> six = Diagnose(**six_);
  const std::vector<MatchResult> both = Diagnose(**both_);
  double err_six = 0, err_both = 0;
  int at_three = 0, inside = 0;
  for (size_t i = 0; i < both.size(); ++i) {
    const double truth = kWidthsMm[i / 2];
    EXPECT_EQ(six[i].location, Location::kOuterRace) << i;
    ASSERT_EQ(both[i].location, Location::kOuterRace) << i;
    err_six += std::abs(six[i].width_mm - truth);
    err_both += std::abs(both[i].width_mm - truth);
    at_three += both[i].outer_angle_deg == 90;
    inside += truth >= both[i].width_low_mm && truth <= both[i].width_high_mm;
    EXPECT_EQ(six[i].outer_angles_spanned, std::vector<double>{0});
    // How many positions the answering build simulated: the 6:00-only build measures none.
    EXPECT_EQ(six[i].outer_positions_in_build, 1);
    EXPECT_EQ(both[i].outer_positions_in_build, 2);
    std::printf(
        "  %.2f mm at 3:00: six %.3f [%.3f, %.3f] d=%.3f; both %.3f [%.3f, %.3f] at %g (%zu "
        "positions) d=%.3f\n",
        truth, six[i].width_mm, six[i].width_low_mm, six[i].width_high_mm, six[i].distance,
        both[i].width_mm, both[i].width_low_mm, both[i].width_high_mm, both[i].outer_angle_deg,
        both[i].outer_angles_spanned.size(), both[i].distance);
  }
  const double n = static_cast<double>(both.size());
  std::printf(
      "3:00 pits: width error %.3f mm with 6:00 rows only, %.3f mm with 6:00 and 3:00 "
      "rows; position 3:00 in %d of %zu, interval holds the width in %d\n",
      err_six / n, err_both / n, at_three, both.size(), inside);
  // Measured: 0.33 mm with 6:00 rows only, 0.07 mm with both, position right 4 of 4.
  EXPECT_LT(err_both, 0.5 * err_six);
  EXPECT_GE(at_three, 3);
  EXPECT_GE(inside, 3);
}

}  // namespace
}  // namespace bdx
