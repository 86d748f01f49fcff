// Database: builds (create, complete, activate, finish, look up) and their range tables.
#include <spdlog/spdlog.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <system_error>

#include "engine/store/database.h"
#include "engine/store/migrations.h"
#include "engine/store/sqlite_util.h"

namespace bdx {

using internal::Exec;
using internal::SqliteError;
using internal::Stmt;
using internal::Transaction;

namespace {

constexpr const char* kBuildColumns =
    "b.id, b.version, b.simulator_version, b.simulator_params_json, b.calibration_json, "
    "b.spec_json, b.created_utc, b.updated_utc, b.state, b.active, b.error, "
    "g.designation, g.num_balls, g.ball_diameter_mm, g.pitch_diameter_mm, "
    "g.contact_angle_rad, g.bore_mm, g.outside_diameter_mm, g.width_mm, "
    "(SELECT count(*) FROM operating_conditions c WHERE c.build_id = b.id), "
    "(SELECT count(*) FROM rows r JOIN operating_conditions c ON r.condition_id = c.id "
    " WHERE c.build_id = b.id), "
    "b.shard_index, b.shard_count, b.rows_checksum, b.description "
    "FROM builds b JOIN bearings g ON b.bearing_id = g.id ";

void ReadBuildRow(const Stmt& st, BuildInfo* out) {
  out->id = st.Int(0);
  out->version = st.Text(1);
  out->simulator_version = st.Text(2);
  out->simulator_params_json = st.Text(3);
  out->calibration_json = st.Text(4);
  out->spec_json = st.Text(5);
  out->created_utc = st.Text(6);
  out->updated_utc = st.Text(7);
  if (!BuildStateFromString(st.Text(8), &out->state)) out->state = BuildState::kFailed;
  out->active = st.Int(9) != 0;
  out->error = st.Text(10);
  out->bearing.designation = st.Text(11);
  out->bearing.num_balls = static_cast<int>(st.Int(12));
  out->bearing.ball_diameter_mm = st.Real(13);
  out->bearing.pitch_diameter_mm = st.Real(14);
  out->bearing.contact_angle_rad = st.Real(15);
  out->bearing.bore_mm = st.Real(16);
  out->bearing.outside_diameter_mm = st.Real(17);
  out->bearing.width_mm = st.Real(18);
  out->condition_count = st.Int(19);
  out->row_count = st.Int(20);
  out->shard_index = static_cast<int>(st.Int(21));
  out->shard_count = static_cast<int>(st.Int(22));
  out->rows_checksum = st.Text(23);
  out->description = st.Text(24);
}

}  // namespace

Status Database::CreateBuild(const NewBuild& build, int64_t* build_id) {
  std::string error;
  if (build.version.empty()) return Status::InvalidArgument("build version is empty");
  if (build.shard_count < 1 || build.shard_index < 0 || build.shard_index >= build.shard_count) {
    return Status::InvalidArgument("shard_index must be in [0, shard_count), got " +
                                   std::to_string(build.shard_index) + " of " +
                                   std::to_string(build.shard_count));
  }
  if (!build.bearing.IsValid(&error)) return Status::InvalidArgument("bearing: " + error);
  if (build.bearing.designation.empty()) {
    return Status::InvalidArgument("bearing.designation is empty");
  }
  if (!build.range_table.IsValid(&error)) return Status::InvalidArgument(error);

  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  {
    Stmt dup(db_, "SELECT 1 FROM builds WHERE version = ?");
    dup.Bind(1, build.version);
    bool row = false;
    BDX_RETURN_IF_ERROR(dup.Step(&row, "looking up build version"));
    if (row) {
      return Status::InvalidArgument("a build with version '" + build.version + "' already exists");
    }
  }
  int64_t bearing_id = 0;
  BDX_RETURN_IF_ERROR(BearingIdForBuildLocked(build.bearing, &bearing_id));
  const std::string now = UtcNowIso8601();
  {
    Stmt ins(db_,
             "INSERT INTO builds (version, bearing_id, simulator_version, simulator_params_json, "
             "calibration_json, spec_json, created_utc, updated_utc, state, active, "
             "shard_index, shard_count, description) "
             "VALUES (?, ?, ?, ?, ?, ?, ?, ?, 'building', 0, ?, ?, ?)");
    ins.Bind(1, build.version);
    ins.Bind(2, bearing_id);
    ins.Bind(3, build.simulator_version);
    ins.Bind(4, build.simulator_params_json);
    ins.Bind(5, build.calibration_json);
    ins.Bind(6, build.spec_json);
    ins.Bind(7, now);
    ins.Bind(8, now);
    ins.Bind(9, build.shard_index);
    ins.Bind(10, build.shard_count);
    ins.Bind(11, build.description);
    BDX_RETURN_IF_ERROR(ins.Run("creating build " + build.version));
  }
  const int64_t id = sqlite3_last_insert_rowid(db_);
  {
    Stmt ins(db_,
             "INSERT INTO range_codes (build_id, code, lower_mm, upper_mm, upper_inclusive) "
             "VALUES (?, ?, ?, ?, ?)");
    for (const RangeCode& c : build.range_table.codes()) {
      ins.Reset();
      ins.Bind(1, id);
      ins.Bind(2, c.code);
      ins.Bind(3, c.lower_mm);
      ins.Bind(4, c.upper_mm);
      ins.Bind(5, c.upper_inclusive ? 1 : 0);
      BDX_RETURN_IF_ERROR(ins.Run("storing range code " + std::to_string(c.code)));
    }
  }
  BDX_RETURN_IF_ERROR(tx.Commit());
  *build_id = id;
  return Status::Ok();
}

Status Database::CompleteAndActivate(int64_t build_id) {
  std::lock_guard<std::mutex> lock(mu_);
  return CompleteLocked(build_id, /*activate=*/true);
}

Status Database::Complete(int64_t build_id) {
  std::lock_guard<std::mutex> lock(mu_);
  return CompleteLocked(build_id, /*activate=*/false);
}

Status Database::CompleteLocked(int64_t build_id, bool activate) {
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  BuildInfo info;
  BDX_RETURN_IF_ERROR(GetBuildLocked(build_id, &info));
  if (info.state != BuildState::kBuilding && info.state != BuildState::kComplete) {
    return Status::FailedPrecondition("build " + info.version + " is " +
                                      std::string(BuildStateToString(info.state)) +
                                      " and cannot be completed");
  }
  if (info.row_count == 0 && info.shard_count == 1) {  // a shard of a small grid may be empty
    return Status::FailedPrecondition("build " + info.version + " has no rows");
  }
  const std::string now = UtcNowIso8601();
  if (info.state == BuildState::kBuilding) {
    // Sealed in the same transaction as the state change: a complete build always has one.
    std::string checksum;
    BDX_RETURN_IF_ERROR(ComputeRowsChecksumLocked(build_id, &checksum));
    Stmt done(db_,
              "UPDATE builds SET state = 'complete', rows_checksum = ?, updated_utc = ? "
              "WHERE id = ?");
    done.Bind(1, checksum);
    done.Bind(2, now);
    done.Bind(3, build_id);
    BDX_RETURN_IF_ERROR(done.Run("completing build " + info.version));
  }
  if (!activate || info.shard_count > 1) return tx.Commit();  // a shard is never served
  Stmt off(db_,
           "UPDATE builds SET active = 0, updated_utc = ? WHERE active = 1 AND bearing_id = "
           "(SELECT bearing_id FROM builds WHERE id = ?) AND id <> ?");
  off.Bind(1, now);
  off.Bind(2, build_id);
  off.Bind(3, build_id);
  BDX_RETURN_IF_ERROR(off.Run("deactivating the previous build"));
  Stmt on(db_, "UPDATE builds SET active = 1, updated_utc = ? WHERE id = ?");
  on.Bind(1, now);
  on.Bind(2, build_id);
  BDX_RETURN_IF_ERROR(on.Run("activating build " + info.version));
  return tx.Commit();
}

Status Database::Activate(int64_t build_id) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    BuildInfo info;
    BDX_RETURN_IF_ERROR(GetBuildLocked(build_id, &info));
    if (info.state != BuildState::kComplete) {
      return Status::FailedPrecondition("build " + info.version + " is " +
                                        std::string(BuildStateToString(info.state)) +
                                        "; only a complete build can be activated");
    }
    if (info.shard_count > 1) {
      return Status::FailedPrecondition("build " + info.version +
                                        " is a shard; merge the shards (bdxtool merge-shards) and "
                                        "activate the merged build");
    }
  }
  // Complete builds are never modified again, so the check above cannot go stale.
  return CompleteAndActivate(build_id);
}

Status Database::FinishBuild(int64_t build_id, BuildState state, const std::string& error) {
  if (state != BuildState::kFailed && state != BuildState::kCancelled) {
    return Status::InvalidArgument("FinishBuild takes failed or cancelled, not " +
                                   std::string(BuildStateToString(state)));
  }
  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  BuildInfo info;
  BDX_RETURN_IF_ERROR(GetBuildLocked(build_id, &info));
  if (info.state != BuildState::kBuilding) {
    return Status::FailedPrecondition("build " + info.version + " is already " +
                                      std::string(BuildStateToString(info.state)));
  }
  Stmt st(db_, "UPDATE builds SET state = ?, error = ?, updated_utc = ? WHERE id = ?");
  st.Bind(1, BuildStateToString(state));
  st.Bind(2, error);
  st.Bind(3, UtcNowIso8601());
  st.Bind(4, build_id);
  BDX_RETURN_IF_ERROR(st.Run("ending build " + info.version));
  return tx.Commit();
}

Status Database::GetBuildLocked(int64_t build_id, BuildInfo* out) {
  Stmt st(db_, (std::string("SELECT ") + kBuildColumns + "WHERE b.id = ?").c_str());
  st.Bind(1, build_id);
  bool row = false;
  BDX_RETURN_IF_ERROR(st.Step(&row, "reading build"));
  if (!row) return Status::NotFound("build id " + std::to_string(build_id) + " does not exist");
  ReadBuildRow(st, out);
  return Status::Ok();
}

Status Database::GetBuild(int64_t build_id, BuildInfo* out) {
  std::lock_guard<std::mutex> lock(mu_);
  return GetBuildLocked(build_id, out);
}

Status Database::GetBuildByVersion(const std::string& version, BuildInfo* out) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt st(db_, (std::string("SELECT ") + kBuildColumns + "WHERE b.version = ?").c_str());
  st.Bind(1, version);
  bool row = false;
  BDX_RETURN_IF_ERROR(st.Step(&row, "reading build"));
  if (row) {
    ReadBuildRow(st, out);
    return Status::Ok();
  }
  std::string known;
  Stmt all(db_, "SELECT version FROM builds ORDER BY id DESC LIMIT 20");
  BDX_RETURN_IF_ERROR(all.ForEachRow("listing builds", [&] {
    known += known.empty() ? "" : ", ";
    known += all.Text(0);
  }));
  return Status::NotFound("database version '" + version + "' does not exist (known: " +
                          (known.empty() ? std::string("none") : known) + ")");
}

Status Database::GetActiveBuild(const std::string& designation, BuildInfo* out) {
  const std::string d = designation.empty() ? "6205-2RS" : designation;
  std::lock_guard<std::mutex> lock(mu_);
  Stmt st(db_, (std::string("SELECT ") + kBuildColumns +
                "WHERE b.active = 1 AND g.designation = ? COLLATE NOCASE")
                   .c_str());
  st.Bind(1, d);
  bool row = false;
  BDX_RETURN_IF_ERROR(st.Step(&row, "reading the active build"));
  if (!row) return Status::FailedPrecondition("bearing " + d + " has no active build");
  ReadBuildRow(st, out);
  return Status::Ok();
}

Status Database::ListBuilds(std::vector<BuildInfo>* out) {
  std::lock_guard<std::mutex> lock(mu_);
  out->clear();
  Stmt st(db_, (std::string("SELECT ") + kBuildColumns + "ORDER BY b.id DESC").c_str());
  return st.ForEachRow("listing builds", [&] { ReadBuildRow(st, &out->emplace_back()); });
}

Status Database::ReadRangeTableLocked(int64_t build_id, RangeTable* out) {
  Stmt st(db_,
          "SELECT code, lower_mm, upper_mm, upper_inclusive FROM range_codes "
          "WHERE build_id = ? ORDER BY code");
  st.Bind(1, build_id);
  std::vector<RangeCode> codes;
  BDX_RETURN_IF_ERROR(st.ForEachRow("reading range codes", [&] {
    codes.push_back({static_cast<int>(st.Int(0)), st.Real(1), st.Real(2), st.Int(3) != 0});
  }));
  *out = RangeTable(std::move(codes));
  std::string error;
  if (!out->IsValid(&error)) {
    return Status::Corruption("build id " + std::to_string(build_id) + ": " + error);
  }
  return Status::Ok();
}

Status Database::ReadRangeTable(int64_t build_id, RangeTable* out) {
  std::lock_guard<std::mutex> lock(mu_);
  return ReadRangeTableLocked(build_id, out);
}

// ---- Jobs -----------------------------------------------------------------------------------

}  // namespace bdx
