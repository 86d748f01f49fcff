// The build generator with the real simulator and feature chain: a small build is generated,
// loaded and matched against re-simulations of its own points.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "engine/build/build_generator.h"
#include "engine/dsp/features.h"
#include "engine/match/matcher.h"
#include "engine/sim/simulate.h"
#include "engine/store/build.h"

namespace bdx {
namespace {

namespace fs = std::filesystem;

TEST(DbGeneratorIntegration, RealBuildMatchesResimulatedPointsExactly) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("bdx_db_integration_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open((dir / "real.db").string(), DatabaseOptions(), &db).ok());

  BuildSpec spec;
  spec.widths = {0.2, 0.4, 0.2};
  spec.shaft_speeds_rpm = {1797, 1730};
  spec.duration_s = 0.5;
  spec.noise_g_rms = 0.02;
  spec.healthy_rows = 1;
  spec.version = "integration";
  GeneratorOptions options = DefaultGeneratorOptions();
  options.threads = 2;
  options.batch_rows = 4;
  GenerateResult res;
  Status s = GenerateBuild(db.get(), spec, options, &res);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(res.rows_total, 2 * (1 + 3 * 2));

  std::shared_ptr<const Build> build;
  ASSERT_TRUE(Build::LoadActive(db.get(), "6205-2RS", &build).ok());
  ASSERT_EQ(build->row_count(), 14u);
  // Each re-simulated point must find its own row: the nearest row's width, not the median
  // of several (2 widths per location here).
  MatcherOptions nearest_row;
  nearest_row.size_neighbours = 1;
  const Matcher matcher(build, nearest_row);

  // Re-simulate every point of the 1797 rpm condition with the seed stored in its row: the
  // simulator is deterministic per seed, so the features and the match must be exact.
  const ConditionRows& c = build->conditions()[1];
  ASSERT_EQ(c.condition.shaft_speed_rpm, 1797);
  std::vector<RowRecord> rows;
  ASSERT_TRUE(db->ReadRows(c.condition.id, &rows).ok());
  FeatureExtractor extractor;
  for (size_t i = 0; i < rows.size(); ++i) {
    SimulationRequest req;
    req.bearing = build->bearing();
    req.shaft_speed_rpm = 1797;
    req.duration_s = spec.duration_s;
    req.sample_rate_hz = spec.sample_rate_hz;
    req.noise_g_rms = spec.noise_g_rms;
    req.seed = rows[i].seed;
    if (rows[i].location != Location::kNone) {
      DefectSpec d;
      d.location = rows[i].location;
      d.width_mm = rows[i].width_mm;
      d.depth_mm = rows[i].depth_mm;
      req.defects.push_back(d);
    }
    std::vector<double> accel;
    ASSERT_TRUE(SimulateAcceleration(req, &accel).ok());
    Features f;
    ASSERT_TRUE(
        extractor
            .Extract(accel.data(), accel.size(), spec.sample_rate_hz, 1797, build->bearing(), &f)
            .ok());
    MatchResult m;
    ASSERT_TRUE(matcher.Match(f, {1797, NAN, MatchMode::kIndicesAndEnvelope}, &m).ok());
    EXPECT_EQ(m.location, rows[i].location) << i;
    EXPECT_EQ(m.width_mm, rows[i].width_mm) << i;
    EXPECT_EQ(m.range_code, rows[i].range_code) << i;
    EXPECT_EQ(m.distance, 0.0) << i;
    EXPECT_GT(m.confidence, 0.0) << i;
  }
  db.reset();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace bdx
