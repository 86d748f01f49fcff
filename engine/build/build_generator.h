// The build generator: simulate every (condition, location, width) point of a spec, reduce
// each signal to features, and write the rows into a new build, on a worker pool. The core of
// `bdx_make_default_db` and of the server's regeneration jobs.
//
// Life of a build: StartBuild creates it (state building, inactive) with its conditions;
// RunBuild computes the points not yet committed, writes them in batched transactions, and
// when all are in, marks the build complete and active in one transaction. If the process dies
// the build stays in state building with its committed rows; calling RunBuild again with the
// same spec resumes: committed points are not recomputed. Per-point seeds derive from
// (spec.seed, condition, grid index), so a resumed build equals an uninterrupted one.
#ifndef BEARINGDX_ENGINE_BUILD_BUILD_GENERATOR_H_
#define BEARINGDX_ENGINE_BUILD_BUILD_GENERATOR_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/build/build_spec.h"
#include "engine/core/bearing.h"
#include "engine/core/location.h"
#include "engine/core/status.h"
#include "engine/dsp/features.h"
#include "engine/sim/simulate.h"
#include "engine/store/database.h"

namespace bdx {

// Computes the features of one simulated signal. One instance per worker thread.
class RowFeaturizer {
 public:
  virtual ~RowFeaturizer() = default;
  virtual Status Compute(const std::vector<double>& accel_g, double sample_rate_hz,
                         double shaft_speed_rpm, const BearingGeometry& bearing, Features* out) = 0;
};

using SimulateFn = std::function<Status(const SimulationRequest&, std::vector<double>*)>;
using FeaturizerFactory = std::function<std::unique_ptr<RowFeaturizer>()>;

struct GeneratorOptions {
  int threads = 2;      // worker threads (each owns one featurizer)
  int batch_rows = 32;  // rows per insert transaction
  // Called from the coordinating thread after each committed batch (and once at the start):
  // rows done (including those committed before a resume) and total.
  std::function<void(int64_t done, int64_t total)> progress;
  // When set and true, workers stop taking points; RunBuild ends the build as cancelled and
  // returns Cancelled. Not owned.
  const std::atomic<bool>* cancel = nullptr;
  // When set and true, workers stop taking points like `cancel`, but the build stays in state
  // building with its committed rows, so a later RunBuild resumes it (a server shutting down
  // mid-job); RunBuild returns Cancelled. Not owned.
  const std::atomic<bool>* interrupt = nullptr;
  // The simulator and the feature chain. Required: DefaultGeneratorOptions() sets them to
  // SimulateAcceleration and FeatureExtractor; tests inject their own.
  SimulateFn simulate;
  FeaturizerFactory featurizer;
  // Version recorded as the build's simulator version (DefaultGeneratorOptions: the
  // simulator's kSimulatorVersion).
  std::string simulator_version = "unknown";
  // Sharded builds (bdxtool build-shard): this process computes only the points whose grid
  // index ≡ shard_index (mod shard_count), into a shard build that MergeShards joins. Row
  // seeds depend on the grid point alone, so merged shards equal a whole build row for row.
  int shard_index = 0;
  int shard_count = 1;
  // Make the completed build the active one of its bearing; false leaves it inactive.
  bool activate = true;
  bool IsValid(std::string* error) const;
};

// The version the build of `spec` with options.shard_index/shard_count gets: the shard's name
// for a sharded build, spec.version otherwise; empty when the spec leaves it to StartBuild
// ("<bearing>-<UTC time>"). Lets a caller find that build again to resume it.
std::string PlannedBuildVersion(const BuildSpec& spec, const GeneratorOptions& options);

struct GenerateResult {
  int64_t build_id = 0;
  std::string version;
  int64_t rows_total = 0;
  int64_t rows_computed = 0;  // by this call (total minus those found committed)
};

// Creates the build (state building, inactive) and its conditions (a shard build when
// options.shard_count > 1). InvalidArgument for a bad spec, NotFound for an unknown bearing.
Status StartBuild(Database* db, const BuildSpec& spec, const GeneratorOptions& options,
                  int64_t* build_id);
// Computes and commits every missing row of a building build (of its shard, for a shard
// build), then completes and activates it (a shard build is completed, never activated).
// FailedPrecondition when the build is not in state building or its stored spec differs from
// `spec`. On a simulate/feature error the build is marked failed and that error returned.
Status RunBuild(Database* db, int64_t build_id, const BuildSpec& spec,
                const GeneratorOptions& options, GenerateResult* result);
// StartBuild + RunBuild.
Status GenerateBuild(Database* db, const BuildSpec& spec, const GeneratorOptions& options,
                     GenerateResult* result);

// Options with the real back ends: simulate = SimulateAcceleration (bdx_sim) and featurizer =
// one FeatureExtractor per worker built with `features` (bdx_dsp). Defined in
// default_backends.cc, so code that injects its own back ends does not link them.
GeneratorOptions DefaultGeneratorOptions(const FeatureOptions& features = {});
// The default featurizer: a FeatureExtractor.
std::unique_ptr<RowFeaturizer> MakeFeatureExtractorFeaturizer(const FeatureOptions& options);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_BUILD_BUILD_GENERATOR_H_
