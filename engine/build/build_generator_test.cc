#include "engine/build/build_generator.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>

#include "engine/store/build.h"

namespace bdx {
namespace {

namespace fs = std::filesystem;

std::string TestDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path p = fs::path(::testing::TempDir()) /
               ("bdx_gen_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
  return p.string();
}

struct ScopedDir {
  std::string path = TestDir();
  ScopedDir() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ScopedDir() { fs::remove_all(path); }
  std::string File(const std::string& n) const { return path + "/" + n; }
};

// A cheap deterministic stand-in for the simulator: a shaft tone plus a periodic impact train
// whose amplitude grows with the width and whose period depends on the location, plus seeded
// noise.
Status FakeSimulate(const SimulationRequest& req, std::vector<double>* out) {
  const size_t n = static_cast<size_t>(req.duration_s * req.sample_rate_hz);
  out->assign(n, 0.0);
  uint64_t s = req.seed | 1;
  double period_s = 0;
  double amp = 0;
  if (!req.defects.empty()) {
    const DefectSpec& d = req.defects[0];
    period_s = 1.0 / (static_cast<int>(d.location) * 30.0 + req.shaft_speed_rpm / 60.0);
    amp = 1.0 + 10.0 * d.width_mm;
  }
  for (size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / req.sample_rate_hz;
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    const double noise = (static_cast<double>(s % 2001) - 1000.0) * 1e-4;
    double x = 0.1 * std::sin(2 * M_PI * req.shaft_speed_rpm / 60.0 * t) + noise;
    if (period_s > 0 && std::fmod(t, period_s) < 2.0 / req.sample_rate_hz) x += amp;
    (*out)[i] = x;
  }
  return Status::Ok();
}

// Simple dimensionless statistics of the signal, standing in for the AR-EVA chain.
class FakeFeaturizer : public RowFeaturizer {
 public:
  Status Compute(const std::vector<double>& x, double fs, double rpm, const BearingGeometry&,
                 Features* out) override {
    double peak = 0, mean_abs = 0, ms = 0, m4 = 0;
    for (double v : x) {
      peak = std::max(peak, std::abs(v));
      mean_abs += std::abs(v);
      ms += v * v;
      m4 += v * v * v * v;
    }
    const double n = static_cast<double>(x.size());
    mean_abs /= n;
    ms /= n;
    m4 /= n;
    out->indices = {peak / mean_abs, peak / std::sqrt(ms), m4 / (ms * ms),
                    mean_abs,        std::sqrt(ms),        rpm / 1000};
    out->envelope = {1 + peak, 1 + m4, 1 + ms, 1 + mean_abs, 1, 1 + fs / 1e5};
    return Status::Ok();
  }
};

GeneratorOptions FakeOptions(std::atomic<int>* calls = nullptr) {
  GeneratorOptions o;
  o.threads = 2;
  o.batch_rows = 3;
  o.simulate = [calls](const SimulationRequest& r, std::vector<double>* out) {
    if (calls) ++*calls;
    return FakeSimulate(r, out);
  };
  o.featurizer = [] { return std::make_unique<FakeFeaturizer>(); };
  o.simulator_version = "fake-sim/1";
  return o;
}

BuildSpec SmallSpec() {
  BuildSpec s;
  s.locations = {Location::kInnerRace, Location::kOuterRace};
  s.widths = {0.1, 0.3, 0.1};
  s.shaft_speeds_rpm = {1797, 1730};
  s.duration_s = 0.05;
  s.healthy_rows = 2;
  s.version = "small";
  return s;
}

std::unique_ptr<Database> Open(const std::string& path) {
  std::unique_ptr<Database> db;
  Status s = Database::Open(path, DatabaseOptions(), &db);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return db;
}

TEST(WidthGrid, ParsesAndEnumeratesInclusiveGrids) {
  WidthGrid g;
  ASSERT_TRUE(WidthGrid::Parse("0.05:0.7:0.05", &g).ok());
  const auto v = g.Values();
  ASSERT_EQ(v.size(), 14u);
  EXPECT_EQ(v.front(), 0.05);
  EXPECT_EQ(v[2], 0.15);
  EXPECT_EQ(v.back(), 0.7);
  ASSERT_TRUE(WidthGrid::Parse("0.3", &g).ok());
  EXPECT_EQ(g.Values(), std::vector<double>{0.3});
  EXPECT_EQ(WidthGrid::Parse("0.1:x:0.1", &g).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(WidthGrid::Parse("0.1:0.2", &g).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(WidthGrid::Parse("0.5:0.2:0.1", &g).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(WidthGrid::Parse("0:0.2:0.1", &g).code(), Status::Code::kInvalidArgument);
}

TEST(BuildSpec, RejectsWidthsOutsideTheRangeTableAndDuplicates) {
  BuildSpec s = SmallSpec();
  std::string error;
  ASSERT_TRUE(s.IsValid(&error)) << error;
  EXPECT_EQ(s.RowCount(), 2 * (2 + 2 * 3));
  s.widths = {1.5, 2.5, 0.5};
  EXPECT_FALSE(s.IsValid(&error));
  EXPECT_NE(error.find("outside the range table"), std::string::npos) << error;
  s = SmallSpec();
  s.shaft_speeds_rpm = {1797, 1797};
  EXPECT_FALSE(s.IsValid(&error));
  s = SmallSpec();
  s.locations = {Location::kNone};
  EXPECT_FALSE(s.IsValid(&error));
}

TEST(BuildGenerator, WritesEveryRowAndActivates) {
  ScopedDir dir;
  auto db = Open(dir.File("gen.db"));
  std::atomic<int> calls{0};
  GeneratorOptions o = FakeOptions(&calls);
  std::mutex mu;
  std::vector<std::pair<int64_t, int64_t>> progress;
  o.progress = [&](int64_t done, int64_t total) {
    std::lock_guard<std::mutex> lock(mu);
    progress.emplace_back(done, total);
  };
  const BuildSpec spec = SmallSpec();
  GenerateResult res;
  Status s = GenerateBuild(db.get(), spec, o, &res);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(res.rows_total, 16);
  EXPECT_EQ(res.rows_computed, 16);
  EXPECT_EQ(calls.load(), 16);
  ASSERT_FALSE(progress.empty());
  EXPECT_EQ(progress.front(), (std::pair<int64_t, int64_t>(0, 16)));
  EXPECT_EQ(progress.back(), (std::pair<int64_t, int64_t>(16, 16)));
  for (size_t i = 1; i < progress.size(); ++i) EXPECT_GE(progress[i].first, progress[i - 1].first);

  BuildInfo info;
  ASSERT_TRUE(db->GetActiveBuild("6205-2RS", &info).ok());
  EXPECT_EQ(info.version, "small");
  EXPECT_EQ(info.row_count, 16);
  EXPECT_EQ(info.simulator_version, "fake-sim/1");
  EXPECT_EQ(info.spec_json, spec.ToJson());

  std::shared_ptr<const Build> build;
  ASSERT_TRUE(Build::LoadActive(db.get(), "", &build).ok());
  ASSERT_EQ(build->conditions().size(), 2u);
  for (const ConditionRows& c : build->conditions()) {
    ASSERT_EQ(c.size(), 8u);
    EXPECT_EQ(c.location[0], Location::kNone);
    EXPECT_EQ(c.location[1], Location::kNone);
    EXPECT_EQ(c.range_code[0], 0);
    EXPECT_EQ(c.location[2], Location::kInnerRace);
    EXPECT_EQ(c.width_mm[2], 0.1);
    EXPECT_EQ(c.range_code[2], 2);  // [0.1, 0.2)
    EXPECT_EQ(c.location[7], Location::kOuterRace);
    EXPECT_EQ(c.width_mm[7], 0.3);
    EXPECT_EQ(c.range_code[7], 3);  // [0.2, 0.4)
    EXPECT_EQ(c.depth_mm[7], spec.depth_mm);
    // Healthy rows differ by their seed.
    EXPECT_NE(c.row(0)[3], c.row(1)[3]);
  }
}

TEST(BuildSpec, OuterAnglesMultiplyTheOuterGridOnlyAndAreValidated) {
  BuildSpec s = SmallSpec();
  const std::string single = s.ToJson();
  EXPECT_EQ(single.find("outer_angles_deg"), std::string::npos);  // older specs read back equal
  s.outer_angles_deg = {0, 90, 180};
  std::string error;
  ASSERT_TRUE(s.IsValid(&error)) << error;
  EXPECT_EQ(s.RowCount(), 2 * (2 + 3 + 3 * 3));  // healthy + inner + outer at 3 positions
  EXPECT_NE(s.ToJson().find("\"outer_angles_deg\":[0,90,180]"), std::string::npos);
  s.outer_angles_deg = {0, 360};
  EXPECT_FALSE(s.IsValid(&error));
  EXPECT_NE(error.find("outer_angles_deg: 360"), std::string::npos) << error;
  s.outer_angles_deg = {90, 90};
  EXPECT_FALSE(s.IsValid(&error));
  EXPECT_NE(error.find("twice"), std::string::npos) << error;
}

TEST(BuildGenerator, SimulatesAndStoresEachOuterRowAtItsPosition) {
  ScopedDir dir;
  auto db = Open(dir.File("angles.db"));
  GeneratorOptions o = FakeOptions();
  std::mutex mu;
  std::multiset<std::pair<int, double>> requested;  // (location, angle) of defect requests
  const SimulateFn fake = o.simulate;
  o.simulate = [&](const SimulationRequest& r, std::vector<double>* out) {
    if (!r.defects.empty()) {
      std::lock_guard<std::mutex> lock(mu);
      requested.emplace(static_cast<int>(r.defects[0].location), r.defects[0].angle_deg);
    }
    return fake(r, out);
  };
  BuildSpec spec = SmallSpec();
  spec.shaft_speeds_rpm = {1797};
  spec.outer_angles_deg = {0, 90};
  spec.defect_angle_deg = 45;  // the inner rows' phase, not an outer position
  GenerateResult res;
  ASSERT_TRUE(GenerateBuild(db.get(), spec, o, &res).ok());
  EXPECT_EQ(res.rows_total, 2 + 3 + 2 * 3);
  EXPECT_EQ(requested.count({static_cast<int>(Location::kOuterRace), 0.0}), 3u);
  EXPECT_EQ(requested.count({static_cast<int>(Location::kOuterRace), 90.0}), 3u);
  EXPECT_EQ(requested.count({static_cast<int>(Location::kInnerRace), 45.0}), 3u);
  std::shared_ptr<const Build> build;
  ASSERT_TRUE(Build::LoadActive(db.get(), "", &build).ok());  // its checksum verifies
  const ConditionRows& c = build->conditions().at(0);
  int outer_at_90 = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    if (c.location[i] != Location::kOuterRace) {
      EXPECT_EQ(c.angle_deg[i], 0) << i;
    }
    outer_at_90 += c.location[i] == Location::kOuterRace && c.angle_deg[i] == 90;
  }
  EXPECT_EQ(outer_at_90, 3);
}

TEST(BuildGenerator, CancelStopsAndLeavesThePreviousBuildActive) {
  ScopedDir dir;
  auto db = Open(dir.File("cancel.db"));
  BuildSpec first = SmallSpec();
  first.version = "first";
  GenerateResult res;
  ASSERT_TRUE(GenerateBuild(db.get(), first, FakeOptions(), &res).ok());

  std::atomic<bool> cancel{false};
  std::atomic<int> calls{0};
  GeneratorOptions o = FakeOptions();
  o.cancel = &cancel;
  o.simulate = [&](const SimulationRequest& r, std::vector<double>* out) {
    if (++calls == 5) cancel = true;
    return FakeSimulate(r, out);
  };
  BuildSpec second = SmallSpec();
  second.version = "second";
  Status s = GenerateBuild(db.get(), second, o, &res);
  EXPECT_EQ(s.code(), Status::Code::kCancelled) << s.ToString();
  EXPECT_LT(calls.load(), 16);
  BuildInfo info;
  ASSERT_TRUE(db->GetBuildByVersion("second", &info).ok());
  EXPECT_EQ(info.state, BuildState::kCancelled);
  EXPECT_FALSE(info.active);
  ASSERT_TRUE(db->GetActiveBuild("", &info).ok());
  EXPECT_EQ(info.version, "first");
}

TEST(BuildGenerator, SimulatorErrorFailsTheBuild) {
  ScopedDir dir;
  auto db = Open(dir.File("fail.db"));
  GeneratorOptions o = FakeOptions();
  o.simulate = [](const SimulationRequest& r, std::vector<double>* out) {
    if (!r.defects.empty() && r.defects[0].width_mm > 0.25) {
      return Status::InvalidArgument("defect width exceeds the ball's reach");
    }
    return FakeSimulate(r, out);
  };
  GenerateResult res;
  Status s = GenerateBuild(db.get(), SmallSpec(), o, &res);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("0.3 mm"), std::string::npos) << s.message();
  BuildInfo info;
  ASSERT_TRUE(db->GetBuildByVersion("small", &info).ok());
  EXPECT_EQ(info.state, BuildState::kFailed);
  EXPECT_FALSE(info.active);
  EXPECT_NE(info.error.find("ball's reach"), std::string::npos);
  EXPECT_EQ(db->GetActiveBuild("", &info).code(), Status::Code::kFailedPrecondition);
}

TEST(BuildGenerator, EveryRowGetsTheSpecsBackgroundColouring) {
  ScopedDir dir;
  auto db = Open(dir.File("coloured.db"));
  GeneratorOptions o = FakeOptions();
  BuildSpec spec = SmallSpec();
  spec.noise_g_rms = 0.07;
  spec.noise_ar = {1.2, -0.6};
  std::atomic<int> wrong{0}, calls{0};
  o.simulate = [&](const SimulationRequest& r, std::vector<double>* out) {
    ++calls;
    if (r.noise_ar != spec.noise_ar || r.noise_g_rms != 0.07) ++wrong;
    return FakeSimulate(r, out);
  };
  GenerateResult res;
  ASSERT_TRUE(GenerateBuild(db.get(), spec, o, &res).ok());
  EXPECT_EQ(calls.load(), 16);
  EXPECT_EQ(wrong.load(), 0);
  std::string error;
  spec.noise_ar = {1.5};  // |k| > 1: not a stable filter
  EXPECT_FALSE(spec.IsValid(&error));
  EXPECT_NE(error.find("noise_ar"), std::string::npos) << error;
}

TEST(BuildGenerator, ResumesAfterACrashWithoutRecomputingCommittedRows) {
  ScopedDir dir;
  const std::string path = dir.File("crash.db");
  const BuildSpec spec = SmallSpec();
  // The child process starts the build and dies (no cleanup at all) on its 12th simulation,
  // once at least two batches are committed.
  EXPECT_EXIT(
      {
        auto db = Open(path);
        std::atomic<int> calls{0};
        std::atomic<int64_t> committed{0};
        GeneratorOptions o = FakeOptions();
        o.progress = [&](int64_t done, int64_t) { committed = done; };
        o.simulate = [&](const SimulationRequest& r, std::vector<double>* out) {
          if (++calls == 12) {
            for (int i = 0; i < 5000 && committed < 6; ++i) usleep(1000);
            std::_Exit(7);
          }
          return FakeSimulate(r, out);
        };
        GenerateResult res;
        (void)GenerateBuild(db.get(), spec, o, &res);  // the child is killed mid-build
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(7), "");

  auto db = Open(path);
  BuildInfo info;
  ASSERT_TRUE(db->GetBuildByVersion("small", &info).ok());
  EXPECT_EQ(info.state, BuildState::kBuilding);
  EXPECT_FALSE(info.active);
  EXPECT_EQ(db->GetActiveBuild("", &info).code(), Status::Code::kFailedPrecondition);
  ASSERT_TRUE(db->GetBuildByVersion("small", &info).ok());
  const int64_t committed = info.row_count;
  EXPECT_GE(committed, 6);
  EXPECT_LT(committed, 16);  // the 12th point never finished

  // A different spec may not resume it.
  BuildSpec other = spec;
  other.depth_mm = 0.5;
  GenerateResult res;
  EXPECT_EQ(RunBuild(db.get(), info.id, other, FakeOptions(), &res).code(),
            Status::Code::kFailedPrecondition);

  std::atomic<int> calls{0};
  Status s = RunBuild(db.get(), info.id, spec, FakeOptions(&calls), &res);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(calls.load(), 16 - committed);
  EXPECT_EQ(res.rows_computed, 16 - committed);
  ASSERT_TRUE(db->GetActiveBuild("", &info).ok());
  EXPECT_EQ(info.version, "small");
  EXPECT_EQ(info.row_count, 16);

  // The resumed build equals an uninterrupted one.
  auto ref_db = Open(dir.File("reference.db"));
  ASSERT_TRUE(GenerateBuild(ref_db.get(), spec, FakeOptions(), &res).ok());
  std::shared_ptr<const Build> a, b;
  ASSERT_TRUE(Build::LoadActive(db.get(), "", &a).ok());
  ASSERT_TRUE(Build::LoadActive(ref_db.get(), "", &b).ok());
  ASSERT_EQ(a->conditions().size(), b->conditions().size());
  for (size_t c = 0; c < a->conditions().size(); ++c) {
    EXPECT_EQ(a->conditions()[c].features, b->conditions()[c].features);
    EXPECT_EQ(a->conditions()[c].grid_index, b->conditions()[c].grid_index);
  }
  // A complete build is not run again.
  EXPECT_EQ(RunBuild(db.get(), info.id, spec, FakeOptions(), &res).code(),
            Status::Code::kFailedPrecondition);
}

TEST(BuildGenerator, ShardsPartitionTheGridAndAreNeverActivated) {
  ScopedDir dir;
  const BuildSpec spec = SmallSpec();  // 8 grid points per condition, 2 conditions
  int64_t rows = 0;
  std::set<std::pair<double, int64_t>> seen;
  for (int shard = 0; shard < 3; ++shard) {
    auto db = Open(dir.File("shard" + std::to_string(shard) + ".db"));
    GeneratorOptions o = FakeOptions();
    o.shard_index = shard;
    o.shard_count = 3;
    GenerateResult res;
    Status s = GenerateBuild(db.get(), spec, o, &res);
    ASSERT_TRUE(s.ok()) << s.ToString();
    EXPECT_EQ(res.rows_total, spec.RowCount(shard, 3));
    EXPECT_EQ(res.version, "small.shard-" + std::to_string(shard) + "-of-3");
    BuildInfo info;
    EXPECT_EQ(db->GetActiveBuild("6205-2RS", &info).code(), Status::Code::kFailedPrecondition);
    ASSERT_TRUE(db->GetBuild(res.build_id, &info).ok());
    EXPECT_EQ(info.state, BuildState::kComplete);
    EXPECT_EQ(info.shard_index, shard);
    EXPECT_EQ(info.shard_count, 3);
    EXPECT_FALSE(db->Activate(res.build_id).ok()) << "a shard must not be servable";
    std::vector<ConditionInfo> conds;
    ASSERT_TRUE(db->ListConditions(res.build_id, &conds).ok());
    for (const ConditionInfo& c : conds) {
      std::vector<int64_t> grid;
      ASSERT_TRUE(db->ListGridIndices(c.id, &grid).ok());
      for (int64_t g : grid) {
        EXPECT_EQ(g % 3, shard);
        EXPECT_TRUE(seen.insert({c.shaft_speed_rpm, g}).second);
      }
      rows += static_cast<int64_t>(grid.size());
    }
  }
  EXPECT_EQ(rows, spec.RowCount());  // 3 + 3 + 2 per condition: every point exactly once
}

TEST(BuildGenerator, ShardedVersionIsTheSameInEveryProcessOfOneSpec) {
  BuildSpec a = SmallSpec();
  a.version.clear();
  BuildSpec b = a;
  EXPECT_EQ(ShardedBuildVersion(a), ShardedBuildVersion(b));
  b.seed = 2;
  EXPECT_NE(ShardedBuildVersion(a), ShardedBuildVersion(b));
  EXPECT_EQ(ShardedBuildVersion(SmallSpec()), "small");
}

TEST(BuildGenerator, RejectsAShardIndexOutsideTheCount) {
  GeneratorOptions o = FakeOptions();
  o.shard_count = 2;
  o.shard_index = 2;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("shard_index"), std::string::npos) << error;
}

TEST(BuildGenerator, RequiresBackEnds) {
  ScopedDir dir;
  auto db = Open(dir.File("nobackend.db"));
  GeneratorOptions o;
  GenerateResult res;
  EXPECT_EQ(GenerateBuild(db.get(), SmallSpec(), o, &res).code(), Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace bdx
