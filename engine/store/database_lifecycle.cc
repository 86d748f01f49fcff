// Database: the end of a build's life (checksums that seal complete builds, deletion).
#include <spdlog/spdlog.h>

#include <vector>

#include "engine/store/database.h"
#include "engine/store/rows_checksum.h"
#include "engine/store/sqlite_util.h"

namespace bdx {

using internal::Exec;
using internal::Stmt;
using internal::Transaction;

Status Database::ComputeRowsChecksum(int64_t build_id, std::string* hex) {
  std::lock_guard<std::mutex> lock(mu_);
  return ComputeRowsChecksumLocked(build_id, hex);
}

Status Database::ComputeRowsChecksumLocked(int64_t build_id, std::string* hex) {
  std::vector<ConditionInfo> conditions;
  BDX_RETURN_IF_ERROR(ListConditionsLocked(build_id, &conditions));
  RowsChecksum sum;
  std::vector<RowRecord> rows;
  for (const ConditionInfo& c : conditions) {
    sum.AddCondition(c);
    BDX_RETURN_IF_ERROR(ReadRowsLocked(c.id, &rows));
    for (const RowRecord& r : rows) sum.AddRow(r);
  }
  *hex = sum.Hex();
  return Status::Ok();
}

Status Database::SealUnsealedBuilds() {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<int64_t> ids;
  {
    Stmt st(db_, "SELECT id FROM builds WHERE state = 'complete' AND rows_checksum = ''");
    BDX_RETURN_IF_ERROR(
        st.ForEachRow("listing unsealed builds", [&] { ids.push_back(st.Int(0)); }));
  }
  for (int64_t id : ids) {
    Transaction tx(db_);
    BDX_RETURN_IF_ERROR(tx.status());
    std::string checksum;
    BDX_RETURN_IF_ERROR(ComputeRowsChecksumLocked(id, &checksum));
    Stmt up(db_, "UPDATE builds SET rows_checksum = ? WHERE id = ?");
    up.Bind(1, checksum);
    up.Bind(2, id);
    BDX_RETURN_IF_ERROR(up.Run("sealing build " + std::to_string(id)));
    BDX_RETURN_IF_ERROR(tx.Commit());
  }
  if (!ids.empty()) {
    spdlog::info("database {}: sealed {} complete build(s) with a rows checksum", path_,
                 ids.size());
  }
  return Status::Ok();
}

namespace {

// The file's size in pages × page size, bytes.
Status FileBytes(sqlite3* db, int64_t* bytes) {
  int64_t pages = 0, page_size = 0;
  {
    Stmt st(db, "PRAGMA page_count");
    bool row = false;
    BDX_RETURN_IF_ERROR(st.Step(&row, "reading the page count"));
    pages = row ? st.Int(0) : 0;
  }
  {
    Stmt st(db, "PRAGMA page_size");
    bool row = false;
    BDX_RETURN_IF_ERROR(st.Step(&row, "reading the page size"));
    page_size = row ? st.Int(0) : 0;
  }
  *bytes = pages * page_size;
  return Status::Ok();
}

}  // namespace

Status Database::CheckpointWal() {
  std::lock_guard<std::mutex> lock(mu_);
  return Exec(db_, "PRAGMA wal_checkpoint(TRUNCATE)", "checkpointing " + path_);
}

Status Database::DeleteBuild(int64_t build_id, bool reclaim, int64_t* bytes_reclaimed) {
  std::lock_guard<std::mutex> lock(mu_);
  int64_t before = 0, after = 0;
  BDX_RETURN_IF_ERROR(FileBytes(db_, &before));
  {
    Transaction tx(db_);
    BDX_RETURN_IF_ERROR(tx.status());
    BuildInfo info;
    BDX_RETURN_IF_ERROR(GetBuildLocked(build_id, &info));
    if (info.active) {
      return Status::FailedPrecondition("build " + info.version + " is the active build of " +
                                        info.bearing.designation +
                                        "; activate another build first");
    }
    if (info.state == BuildState::kBuilding) {
      return Status::FailedPrecondition("build " + info.version +
                                        " is still building; cancel its job first");
    }
    // Jobs keep their history; only their link to the build goes.
    Stmt unlink_jobs(db_, "UPDATE jobs SET build_id = NULL WHERE build_id = ?");
    unlink_jobs.Bind(1, build_id);
    BDX_RETURN_IF_ERROR(unlink_jobs.Run("unlinking the jobs of build " + info.version));
    // Rows, conditions and range codes go with it (ON DELETE CASCADE).
    Stmt del(db_, "DELETE FROM builds WHERE id = ?");
    del.Bind(1, build_id);
    BDX_RETURN_IF_ERROR(del.Run("deleting build " + info.version));
    BDX_RETURN_IF_ERROR(tx.Commit());
  }
  if (reclaim) {
    // Gives the freed pages back to the file system (outside any transaction), and the log
    // that VACUUM wrote with them.
    BDX_RETURN_IF_ERROR(Exec(db_, "VACUUM", "vacuuming " + path_));
    BDX_RETURN_IF_ERROR(Exec(db_, "PRAGMA wal_checkpoint(TRUNCATE)", "checkpointing " + path_));
  }
  BDX_RETURN_IF_ERROR(FileBytes(db_, &after));
  if (bytes_reclaimed != nullptr) *bytes_reclaimed = before - after;
  return Status::Ok();
}

}  // namespace bdx
