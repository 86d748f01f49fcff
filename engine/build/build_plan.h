// The plan of a build run: the grid points of a spec (with their per-row seeds), those of a
// shard not yet committed, and the simulator request of each. Internal to engine/build.
#ifndef BEARINGDX_ENGINE_BUILD_BUILD_PLAN_H_
#define BEARINGDX_ENGINE_BUILD_BUILD_PLAN_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/build/build_generator.h"
#include "engine/build/build_spec.h"
#include "engine/sim/simulate.h"
#include "engine/store/database.h"

namespace bdx {
namespace internal {

// One point to compute.
struct Task {
  size_t condition = 0;  // index into the spec's speeds
  int64_t condition_id = 0;
  RowRecord row;  // everything but the features
};

// The rows of one condition, in grid-index order: healthy rows, then each location's widths;
// features empty, seeds from (spec.seed, condition, grid index) so that any order, shard or
// resume gives the same rows.
std::vector<RowRecord> GridOf(const BuildSpec& spec, size_t condition);

// Every point of the build's shard not yet committed, in grid order per condition.
Status PendingTasks(Database* db, const BuildInfo& info, const BuildSpec& spec,
                    const GeneratorOptions& options, std::vector<Task>* pending);

// The simulator request of one point (without its cancel hook).
SimulationRequest RowRequest(const BuildInfo& info, const BuildSpec& spec, const Task& task);

}  // namespace internal
}  // namespace bdx

#endif  // BEARINGDX_ENGINE_BUILD_BUILD_PLAN_H_
