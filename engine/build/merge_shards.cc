#include "engine/build/merge_shards.h"

#include <algorithm>
#include <memory>

namespace bdx {
namespace {

// One shard file's build, conditions and rows (rows[c] for conditions[c]).
struct Shard {
  std::string path;
  BuildInfo build;
  BearingRecord bearing;  // the build's row of the file's bearings table
  RangeTable range_table;
  std::vector<ConditionInfo> conditions;
  std::vector<std::vector<RowRecord>> rows;
};

// "<version>.shard-<i>-of-<n>" → "<version>"; empty when the name is not a shard's.
std::string WholeVersion(const BuildInfo& b) {
  const std::string suffix = ShardVersionSuffix(b.shard_index, b.shard_count);
  if (b.version.size() <= suffix.size() ||
      b.version.compare(b.version.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return "";
  }
  return b.version.substr(0, b.version.size() - suffix.size());
}

Status ReadShard(const std::string& path, Shard* out) {
  DatabaseOptions o;
  o.create_if_missing = false;
  o.read_only = true;
  std::unique_ptr<Database> db;
  Status s = Database::Open(path, o, &db);
  if (!s.ok()) return Status::InvalidArgument(path + ": " + s.message());
  std::vector<BuildInfo> builds;
  BDX_RETURN_IF_ERROR(db->ListBuilds(&builds));
  std::vector<BuildInfo> shards;
  for (const BuildInfo& b : builds) {
    if (b.shard_count > 1) shards.push_back(b);
  }
  if (shards.size() != 1) {
    return Status::InvalidArgument(path + ": holds " + std::to_string(shards.size()) +
                                   " shard builds; a shard file holds exactly one");
  }
  out->path = path;
  out->build = shards[0];
  BDX_RETURN_IF_ERROR(db->GetBearing(out->build.bearing.designation, &out->bearing));
  if (out->build.state != BuildState::kComplete) {
    return Status::FailedPrecondition(path + ": shard build " + out->build.version + " is " +
                                      std::string(BuildStateToString(out->build.state)) +
                                      "; finish it first (rerun build-shard)");
  }
  if (WholeVersion(out->build).empty()) {
    return Status::InvalidArgument(path + ": shard build " + out->build.version +
                                   " is not named <version>.shard-<index>-of-<count>");
  }
  BDX_RETURN_IF_ERROR(db->ReadRangeTable(out->build.id, &out->range_table));
  BDX_RETURN_IF_ERROR(db->ListConditions(out->build.id, &out->conditions));
  std::sort(out->conditions.begin(), out->conditions.end(),
            [](const ConditionInfo& a, const ConditionInfo& b) { return a.id < b.id; });
  out->rows.resize(out->conditions.size());
  for (size_t c = 0; c < out->conditions.size(); ++c) {
    BDX_RETURN_IF_ERROR(db->ReadRows(out->conditions[c].id, &out->rows[c]));
    for (const RowRecord& r : out->rows[c]) {
      if (r.grid_index % out->build.shard_count != out->build.shard_index) {
        return Status::Corruption(path + ": grid index " + std::to_string(r.grid_index) +
                                  " does not belong to shard " +
                                  std::to_string(out->build.shard_index));
      }
    }
  }
  return Status::Ok();
}

// Everything but the shard index and the rows must agree with the first shard.
Status CheckCompatible(const Shard& first, const Shard& s) {
  auto differs = [&](const std::string& what) {
    return Status::InvalidArgument(s.path + ": " + what + " differs from " + first.path +
                                   "'s; shards must come from one spec");
  };
  if (s.build.shard_count != first.build.shard_count) return differs("shard count");
  if (WholeVersion(s.build) != WholeVersion(first.build)) return differs("build version");
  if (s.build.spec_json != first.build.spec_json) return differs("build spec");
  if (s.build.simulator_version != first.build.simulator_version) return differs("simulator");
  if (s.build.simulator_params_json != first.build.simulator_params_json) {
    return differs("simulator parameters");
  }
  if (s.build.calibration_json != first.build.calibration_json) return differs("calibration");
  if (s.build.bearing.designation != first.build.bearing.designation ||
      !s.build.bearing.SameGeometry(first.build.bearing)) {
    return differs("bearing");
  }
  if (s.range_table.codes() != first.range_table.codes()) return differs("range table");
  if (s.conditions.size() != first.conditions.size()) return differs("condition list");
  for (size_t c = 0; c < s.conditions.size(); ++c) {
    if (s.conditions[c].shaft_speed_rpm != first.conditions[c].shaft_speed_rpm ||
        s.conditions[c].radial_load_n != first.conditions[c].radial_load_n) {
      return differs("condition list");
    }
  }
  return Status::Ok();
}

}  // namespace

Status MergeShards(const std::vector<std::string>& shard_paths, Database* out,
                   MergeSummary* summary) {
  if (shard_paths.empty()) return Status::InvalidArgument("no shard files given");
  std::vector<Shard> shards(shard_paths.size());
  for (size_t i = 0; i < shard_paths.size(); ++i) {
    BDX_RETURN_IF_ERROR(ReadShard(shard_paths[i], &shards[i]));
    if (i > 0) BDX_RETURN_IF_ERROR(CheckCompatible(shards[0], shards[i]));
  }
  const int n = shards[0].build.shard_count;
  std::vector<const Shard*> by_index(static_cast<size_t>(n), nullptr);
  for (const Shard& s : shards) {
    const Shard*& slot = by_index[static_cast<size_t>(s.build.shard_index)];
    if (slot != nullptr) {
      return Status::InvalidArgument(s.path + " and " + slot->path + " are both shard " +
                                     std::to_string(s.build.shard_index));
    }
    slot = &s;
  }
  for (int i = 0; i < n; ++i) {
    if (by_index[static_cast<size_t>(i)] == nullptr) {
      return Status::InvalidArgument("shard " + std::to_string(i) + " of " + std::to_string(n) +
                                     " is missing");
    }
  }
  // Join each condition's rows in grid order; the grid must be covered exactly once.
  const Shard& first = shards[0];
  std::vector<std::vector<RowRecord>> joined(first.conditions.size());
  for (size_t c = 0; c < joined.size(); ++c) {
    for (const Shard& s : shards)
      joined[c].insert(joined[c].end(), s.rows[c].begin(), s.rows[c].end());
    std::sort(joined[c].begin(), joined[c].end(),
              [](const RowRecord& a, const RowRecord& b) { return a.grid_index < b.grid_index; });
    for (size_t k = 0; k < joined[c].size(); ++k) {
      if (joined[c][k].grid_index != static_cast<int64_t>(k)) {
        return Status::FailedPrecondition("the shards do not cover the grid of the condition at " +
                                          std::to_string(first.conditions[c].shaft_speed_rpm) +
                                          " rpm: grid index " + std::to_string(k) +
                                          " is missing or repeated");
      }
    }
  }

  NewBuild nb;
  nb.version = WholeVersion(first.build);
  nb.bearing = first.build.bearing;
  nb.simulator_version = first.build.simulator_version;
  nb.simulator_params_json = first.build.simulator_params_json;
  nb.calibration_json = first.build.calibration_json;
  nb.spec_json = first.build.spec_json;
  nb.range_table = first.range_table;
  // A user bearing keeps its record (whether its ring dimensions were estimated); CreateBuild
  // would store the bare geometry.
  if (!first.bearing.builtin) BDX_RETURN_IF_ERROR(out->EnsureBearing(first.bearing));
  int64_t build_id = 0;
  BDX_RETURN_IF_ERROR(out->CreateBuild(nb, &build_id));
  int64_t rows = 0;
  Status s;
  for (size_t c = 0; c < joined.size() && s.ok(); ++c) {
    int64_t cond = 0;
    s = out->AddCondition(build_id, first.conditions[c].shaft_speed_rpm,
                          first.conditions[c].radial_load_n, &cond);
    if (s.ok()) s = out->InsertRows(cond, joined[c]);
    rows += static_cast<int64_t>(joined[c].size());
  }
  if (s.ok()) s = out->CompleteAndActivate(build_id);
  if (!s.ok()) {
    const Status f = out->FinishBuild(build_id, BuildState::kFailed, s.message());
    return f.ok() ? s : s.WithNote("marking the merged build failed: " + f.message());
  }
  summary->version = nb.version;
  summary->build_id = build_id;
  summary->shard_count = n;
  summary->conditions = static_cast<int64_t>(joined.size());
  summary->rows = rows;
  return Status::Ok();
}

}  // namespace bdx
