// Simulator throughput: simulated seconds per CPU second for the default 6205-2RS model
// (DESIGN §1.1). Target (issue 17): a database row, a 1-s record at 12 kHz, in ≤ 0.1 s of
// CPU, so that the paper's 24,200-row database builds in ≈ 20 min on 2 cores
// (BM_DatabaseRow; BM_CreateConditionFromSharedStructure is its model cost). Report the
// median:
//   sim_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "engine/io/file_util.h"
#include "engine/sim/bearing_model.h"
#include "engine/sim/bearing_structure.h"
#include "engine/sim/calibration_json.h"
#include "engine/sim/simulate.h"

namespace bdx {
namespace {

SimulationRequest Request(Location loc, double fs) {
  SimulationRequest r;
  (void)FindBearing("6205-2RS", &r.bearing);  // built in
  r.shaft_speed_rpm = 1797;
  r.duration_s = 1.0;
  r.sample_rate_hz = fs;
  if (loc != Location::kNone) {
    DefectSpec d;
    d.location = loc;  // CWRU 0.007-inch (0.1778 mm) × 0.011-inch (0.2794 mm)
    r.defects.push_back(d);
  }
  return r;
}

// One 1-s record from an existing model (the database builder's inner loop).
void BM_SimulateOneSecond(benchmark::State& state, Location loc, double fs, bool ellipse = false) {
  const SimulationRequest r = Request(loc, fs);
  SimulatorOptions options;
  options.pit_contact_ellipse = ellipse;  // the 2-D pit (issue 12)
  BearingModel model;
  if (!BearingModel::Create(r, options, &model).ok()) {
    state.SkipWithError("model");
    return;
  }
  SimulationState sim(model);
  std::vector<double> y;
  for (auto _ : state) {
    if (!RunSimulation(model, &sim, &y).ok()) state.SkipWithError("run");
    benchmark::DoNotOptimize(y.data());
  }
  const double steps = static_cast<double>(model.transient_steps() +
                                           model.num_output_samples() * model.steps_per_sample());
  state.counters["sim_s_per_cpu_s"] =
      benchmark::Counter(r.duration_s, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["steps_per_s"] =
      benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["dofs"] = model.num_dofs();
  state.counters["ring_modes"] = model.num_modes();
  state.counters["ring_fe_dofs"] = model.ring_fe_dofs();
  state.counters["step_us"] = model.step_s() * 1e6;
}
BENCHMARK_CAPTURE(BM_SimulateOneSecond, outer_12k, Location::kOuterRace, 12000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateOneSecond, healthy_12k, Location::kNone, 12000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateOneSecond, inner_12k, Location::kInnerRace, 12000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateOneSecond, ball_12k, Location::kBall, 12000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateOneSecond, outer_48k, Location::kOuterRace, 48000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateOneSecond, inner_12k_ellipse_pit, Location::kInnerRace, 12000, true)
    ->Unit(benchmark::kMillisecond);

// Building the model from scratch (the per-row cost before the shared structure): structure
// (ring FE assembly + eigen-decomposition) + condition (static equilibrium, taps, ...).
void BM_CreateModel(benchmark::State& state) {
  const SimulationRequest r = Request(Location::kOuterRace, 12000);
  for (auto _ : state) {
    BearingModel model;
    benchmark::DoNotOptimize(BearingModel::Create(r, SimulatorOptions(), &model).ok());
  }
}
BENCHMARK(BM_CreateModel)->Unit(benchmark::kMillisecond);

// The request-independent structure alone (once per bearing and option set in a build).
void BM_CreateStructure(benchmark::State& state) {
  const SimulationRequest r = Request(Location::kOuterRace, 12000);
  for (auto _ : state) {
    std::shared_ptr<const BearingStructure> st;
    benchmark::DoNotOptimize(BearingStructure::Create(r.bearing, SimulatorOptions(), &st).ok());
  }
}
BENCHMARK(BM_CreateStructure)->Unit(benchmark::kMillisecond);

// One row's condition from a shared structure (the per-row model cost of a database build).
void BM_CreateConditionFromSharedStructure(benchmark::State& state, Location loc, double load_n) {
  SimulationRequest r = Request(loc, 12000);
  r.radial_load_n = load_n;
  std::shared_ptr<const BearingStructure> st;
  if (!BearingStructure::Create(r.bearing, SimulatorOptions(), &st).ok()) {
    state.SkipWithError("structure");
    return;
  }
  for (auto _ : state) {
    BearingModel model;
    benchmark::DoNotOptimize(BearingModel::Create(st, r, &model).ok());
  }
}
BENCHMARK_CAPTURE(BM_CreateConditionFromSharedStructure, outer, Location::kOuterRace, 0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CreateConditionFromSharedStructure, outer_500n, Location::kOuterRace, 500)
    ->Unit(benchmark::kMicrosecond);

// Times one database row as the back end computes it: condition from the shared structure
// of `options`, state, the record of `r` (the per-row CPU time of a build, less the features).
void TimeDatabaseRow(benchmark::State& state, const SimulationRequest& r,
                     const SimulatorOptions& options) {
  std::shared_ptr<const BearingStructure> st;
  if (!BearingStructure::Create(r.bearing, options, &st).ok()) {
    state.SkipWithError("structure");
    return;
  }
  std::vector<double> y;
  for (auto _ : state) {
    if (!SimulateAcceleration(st, r, &y).ok()) state.SkipWithError("run");
    benchmark::DoNotOptimize(y.data());
  }
}

// A 1-s 12 kHz row of the default model.
void BM_DatabaseRow(benchmark::State& state, Location loc) {
  TimeDatabaseRow(state, Request(loc, 12000), SimulatorOptions());
}
BENCHMARK_CAPTURE(BM_DatabaseRow, inner_12k, Location::kInnerRace)->Unit(benchmark::kMillisecond);

// The calibration JSON the shipped database is built with (the --calibration= line of
// deploy/default-db.args, relative to the project root); "" when it cannot be read.
std::string ShippedCalibration() {
  const std::string root = BDX_SOURCE_DIR;
  std::ifstream args(root + "/deploy/default-db.args");
  const std::string flag = "--calibration=";
  for (std::string line; std::getline(args, line);) {
    if (line.rfind(flag, 0) != 0) continue;
    std::string json;
    if (!ReadWholeFile(root + "/" + line.substr(flag.size()), &json).ok()) return "";
    return json;
  }
  return "";
}

// A row of the shipped database: its calibration's simulator options (transfer path,
// clearance, cage slip) and AR background, a defect of width_um at the CWRU depth (none for
// healthy). The shipped model keeps all nine balls in contact, so these rows cost more than
// BM_DatabaseRow's default model; their mean over the grid is the build's CPU per row.
void BM_ShippedDatabaseRow(benchmark::State& state, Location loc, double width_um) {
  SimulationRequest r = Request(loc, 12000);
  if (!r.defects.empty()) r.defects[0].width_mm = width_um * 1e-3;
  const std::string cal = ShippedCalibration();
  SimulatorOptions options;
  bool found = false, noise_found = false;
  if (cal.empty() || !SimulatorOptionsFromCalibration(cal, &options, &found).ok() ||
      !CalibrationNoiseGRms(cal, &r.noise_g_rms, &noise_found).ok() ||
      !CalibrationBackgroundForRate(cal, r.sample_rate_hz, &r.noise_ar).ok()) {
    state.SkipWithError("shipped calibration (deploy/default-db.args)");
    return;
  }
  TimeDatabaseRow(state, r, options);
}
BENCHMARK_CAPTURE(BM_ShippedDatabaseRow, healthy, Location::kNone, 0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ShippedDatabaseRow, inner_1mm, Location::kInnerRace, 1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ShippedDatabaseRow, outer_1mm, Location::kOuterRace, 1000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ShippedDatabaseRow, ball_1mm, Location::kBall, 1000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bdx

BENCHMARK_MAIN();
