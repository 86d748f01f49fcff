// Joining the shard builds of one spec (bdxtool build-shard) into one whole build
// (bdxtool merge-shards), so that a database can be built on many machines (deploy/k8s/build/).
#ifndef BEARINGDX_ENGINE_BUILD_MERGE_SHARDS_H_
#define BEARINGDX_ENGINE_BUILD_MERGE_SHARDS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/store/database.h"

namespace bdx {

struct MergeSummary {
  std::string version;   // the whole build's version (the shards' name without ".shard-I-of-N")
  int64_t build_id = 0;  // in the output database
  int shard_count = 0;
  int64_t conditions = 0;
  int64_t rows = 0;
};

// Reads the shard files (each holding one complete shard build, as bdxtool build-shard writes
// them) and writes their rows as one whole build into `out`, which becomes the active build of
// its bearing. Everything is checked before anything is written: every file holds exactly one
// complete shard build; all share the shard count N, version, spec, simulator, calibration,
// bearing, range table and conditions; the shard indices are 0..N-1 once each; every row's
// grid index belongs to its shard, and together the rows cover each condition's grid without
// a gap or a repeat. InvalidArgument or FailedPrecondition naming the file otherwise.
Status MergeShards(const std::vector<std::string>& shard_paths, Database* out,
                   MergeSummary* summary);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_BUILD_MERGE_SHARDS_H_
