// The shared, request-independent BearingStructure: a condition built on it must simulate
// exactly what a freshly built model simulates (bit for bit), from any thread, and the
// StructureCache must build each (geometry, options) once.
#include "engine/sim/bearing_structure.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "engine/sim/axial_preload.h"
#include "engine/sim/bearing_model.h"
#include "engine/sim/simulate.h"

namespace bdx {
namespace {

SimulationRequest Request(Location loc, double rpm, double load_n, double duration_s = 0.1) {
  SimulationRequest r;
  EXPECT_TRUE(FindBearing("6205-2RS", &r.bearing).ok());
  r.shaft_speed_rpm = rpm;
  r.radial_load_n = load_n;
  r.duration_s = duration_s;
  r.sample_rate_hz = 12000;
  r.noise_g_rms = 0.02;
  r.seed = 11;
  if (loc != Location::kNone) {
    DefectSpec d;
    d.location = loc;
    d.width_mm = 0.3556;
    d.angle_deg = 10;
    r.defects.push_back(d);
  }
  return r;
}

std::vector<SimulationRequest> Requests() {
  std::vector<SimulationRequest> v;
  for (Location loc :
       {Location::kNone, Location::kInnerRace, Location::kOuterRace, Location::kBall})
    for (double rpm : {1797.0, 1730.0})
      for (double load : {0.0, 800.0}) v.push_back(Request(loc, rpm, load));
  return v;
}

std::vector<double> Fresh(const SimulationRequest& r, const SimulatorOptions& o) {
  BearingModel model;
  const Status s = BearingModel::Create(r, o, &model);
  EXPECT_TRUE(s.ok()) << s.ToString();
  SimulationState state(model);
  std::vector<double> y;
  EXPECT_TRUE(RunSimulation(model, &state, &y).ok());
  return y;
}

// Exact equality, sample by sample (EXPECT_EQ on doubles is bitwise for finite values).
void ExpectSameSamples(const std::vector<double>& a, const std::vector<double>& b,
                       const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  ASSERT_FALSE(a.empty()) << what;
  size_t diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff += a[i] != b[i];
  EXPECT_EQ(diff, 0u) << what << ": " << diff << " of " << a.size() << " samples differ";
}

std::string Name(const SimulationRequest& r) {
  return std::to_string(r.defects.empty() ? 0 : static_cast<int>(r.defects[0].location)) + " at " +
         std::to_string(r.shaft_speed_rpm) + " rpm, " + std::to_string(r.radial_load_n) + " N";
}

TEST(BearingStructure, SharedStructureGivesBitIdenticalSamples) {
  for (bool extras : {false, true}) {
    SimulatorOptions o;
    if (extras) {  // cage slip and the sensor mount: per-row state built from the request
      o.cage_slip_jitter = 0.01;
      o.sensor_mount_hz = 3000;
    }
    std::shared_ptr<const BearingStructure> st;
    ASSERT_TRUE(CreateBearingStructure(Request(Location::kNone, 1797, 0).bearing, o, &st).ok());
    for (const SimulationRequest& r : Requests()) {
      std::vector<double> shared;
      ASSERT_TRUE(SimulateAcceleration(st, r, &shared).ok());
      ExpectSameSamples(shared, Fresh(r, o), Name(r) + (extras ? " (slip, mount)" : ""));
    }
  }
}

TEST(BearingStructure, OneStructureServesEveryOutputRate) {
  // The mode cutoff grows with the output rate: 48 kHz keeps more modes of the same
  // structure, exactly those a reduction with that cutoff keeps.
  std::shared_ptr<const BearingStructure> st;
  SimulationRequest r = Request(Location::kOuterRace, 1797, 0, 0.02);
  ASSERT_TRUE(CreateBearingStructure(r.bearing, SimulatorOptions(), &st).ok());
  for (double fs : {12000.0, 48000.0}) {
    r.sample_rate_hz = fs;
    BearingModel shared, fresh;
    ASSERT_TRUE(BearingModel::Create(st, r, &shared).ok());
    ASSERT_TRUE(BearingModel::Create(r, SimulatorOptions(), &fresh).ok());
    EXPECT_EQ(shared.num_modes(), fresh.num_modes());
    EXPECT_EQ(shared.step_s(), fresh.step_s());
    std::vector<double> y;
    ASSERT_TRUE(SimulateAcceleration(st, r, &y).ok());
    ExpectSameSamples(y, Fresh(r, SimulatorOptions()), "fs " + std::to_string(fs));
  }
  EXPECT_GT(st->num_fe_modes(), 14);
}

TEST(BearingStructure, ThreadsSharingOneStructureMatchASingleThread) {
  std::shared_ptr<const BearingStructure> st;
  const std::vector<SimulationRequest> rs = Requests();
  ASSERT_TRUE(CreateBearingStructure(rs[0].bearing, SimulatorOptions(), &st).ok());
  std::vector<std::vector<double>> out(rs.size());
  std::vector<std::thread> threads;
  threads.reserve(2);
  for (int t = 0; t < 2; ++t) {
    threads.emplace_back([&, t] {
      for (size_t i = t; i < rs.size(); i += 2)
        EXPECT_TRUE(SimulateAcceleration(st, rs[i], &out[i]).ok());
    });
  }
  for (std::thread& t : threads) t.join();
  for (size_t i = 0; i < rs.size(); ++i)
    ExpectSameSamples(out[i], Fresh(rs[i], SimulatorOptions()), Name(rs[i]));
}

TEST(BearingStructure, RejectsARequestOfAnotherGeometry) {
  std::shared_ptr<const BearingStructure> st;
  SimulationRequest r = Request(Location::kNone, 1797, 0);
  ASSERT_TRUE(CreateBearingStructure(r.bearing, SimulatorOptions(), &st).ok());
  r.bearing.ball_diameter_mm += 0.5;
  std::vector<double> y;
  const Status s = SimulateAcceleration(st, r, &y);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("geometry"), std::string::npos) << s.message();
  EXPECT_FALSE(SimulateAcceleration(nullptr, r, &y).ok());
}

TEST(BearingStructure, RejectsInvalidOptionsAndGeometry) {
  BearingGeometry g;
  ASSERT_TRUE(FindBearing("6205-2RS", &g).ok());
  std::shared_ptr<const BearingStructure> st;
  SimulatorOptions o;
  o.ring_elements = 10;
  Status s = CreateBearingStructure(g, o, &st);
  EXPECT_NE(s.message().find("ring_elements"), std::string::npos) << s.message();
  o = SimulatorOptions();
  o.axial_preload_n = -5;
  s = CreateBearingStructure(g, o, &st);
  EXPECT_NE(s.message().find("axial_preload_n"), std::string::npos) << s.message();
  g.contact_angle_rad = 0.2;
  s = CreateBearingStructure(g, SimulatorOptions(), &st);
  EXPECT_NE(s.message().find("contact_angle_rad"), std::string::npos) << s.message();
}

TEST(BearingStructure, AxialPreloadBecomesTheEquivalentInterference) {
  // Without a preload the gaps are the clearance's quarter; with one, the interference of
  // axial_preload.h, the same whatever the unmounted clearance (it only sets α₀).
  BearingGeometry g;
  ASSERT_TRUE(FindBearing("6205-2RS", &g).ok());
  std::shared_ptr<const BearingStructure> free, preloaded;
  SimulatorOptions o;
  ASSERT_TRUE(CreateBearingStructure(g, o, &free).ok());
  EXPECT_DOUBLE_EQ(free->operating_clearance_m(), o.diametral_clearance_um * 1e-6);
  EXPECT_DOUBLE_EQ(free->inner_gap_m(), 0.25 * o.diametral_clearance_um * 1e-6);
  o.axial_preload_n = 187.5;
  ASSERT_TRUE(CreateBearingStructure(g, o, &preloaded).ok());
  AxialPreloadContact c;
  ASSERT_TRUE(SolveAxialPreload(g.num_balls, preloaded->hertz().series_n_m15,
                                0.04 * g.ball_diameter_mm * 1e-3, o.diametral_clearance_um * 1e-6,
                                187.5, &c)
                  .ok());
  // (A = (f_i + f_o − 1) D_b rounds differently from 0.04 D_b.)
  EXPECT_NEAR(preloaded->operating_clearance_m() / c.equivalent_clearance_m, 1, 1e-12);
  EXPECT_LT(preloaded->operating_clearance_m(), 0);
  EXPECT_NEAR((preloaded->inner_gap_m() + preloaded->outer_gap_m()) /
                  (0.5 * preloaded->operating_clearance_m()),
              1, 1e-15);
}

TEST(StructureCache, BuildsEachGeometryAndOptionSetOnceAcrossThreads) {
  StructureCache cache;
  const std::vector<SimulationRequest> rs = Requests();
  std::vector<std::vector<double>> out(rs.size());
  std::vector<std::thread> threads;
  threads.reserve(2);
  for (int t = 0; t < 2; ++t) {
    threads.emplace_back([&, t] {
      for (size_t i = t; i < rs.size(); i += 2)
        EXPECT_TRUE(cache.Simulate(rs[i], SimulatorOptions(), &out[i]).ok());
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(cache.structures_built(), 1);
  for (size_t i = 0; i < rs.size(); ++i)
    ExpectSameSamples(out[i], Fresh(rs[i], SimulatorOptions()), Name(rs[i]));

  // Same geometry under another designation: the same structure. Other options or another
  // geometry: a new one.
  SimulationRequest renamed = rs[0];
  renamed.bearing.designation = "my-6205";
  std::vector<double> y;
  ASSERT_TRUE(cache.Simulate(renamed, SimulatorOptions(), &y).ok());
  EXPECT_EQ(cache.structures_built(), 1);
  SimulatorOptions stiffer;
  stiffer.support_radial_stiffness_n_m *= 2;
  ASSERT_TRUE(cache.Simulate(rs[0], stiffer, &y).ok());
  ExpectSameSamples(y, Fresh(rs[0], stiffer), "stiffer support");
  EXPECT_EQ(cache.structures_built(), 2);
  std::shared_ptr<const BearingStructure> a, b;
  ASSERT_TRUE(cache.Get(rs[0].bearing, SimulatorOptions(), &a).ok());
  ASSERT_TRUE(cache.Get(renamed.bearing, SimulatorOptions(), &b).ok());
  EXPECT_EQ(a.get(), b.get());
}

TEST(StructureCache, KeepsTheMostRecentlyUsedUpToItsCapacity) {
  StructureCache cache(2);
  BearingGeometry g;
  ASSERT_TRUE(FindBearing("6205-2RS", &g).ok());
  SimulatorOptions o[3];
  o[1].rayleigh_alpha_1_s = 70;
  o[2].rayleigh_alpha_1_s = 80;
  std::shared_ptr<const BearingStructure> st;
  for (int i : {0, 1, 0, 2, 0}) ASSERT_TRUE(cache.Get(g, o[i], &st).ok());
  EXPECT_EQ(cache.structures_built(), 3);  // 0 stayed in (recently used), 1 was evicted
  ASSERT_TRUE(cache.Get(g, o[1], &st).ok());
  EXPECT_EQ(cache.structures_built(), 4);
  // A failed build is not cached and reports its error.
  SimulatorOptions bad;
  bad.ring_elements = 7;
  EXPECT_FALSE(cache.Get(g, bad, &st).ok());
  EXPECT_EQ(cache.structures_built(), 4);
}

}  // namespace
}  // namespace bdx
