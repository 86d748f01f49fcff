// Database: the regeneration jobs table.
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

constexpr const char* kJobColumns =
    "id, spec_json, state, progress_done, progress_total, error, build_id, created_utc, "
    "updated_utc FROM jobs ";

void ReadJobRow(const Stmt& st, JobRecord* out) {
  out->id = st.Int(0);
  out->spec_json = st.Text(1);
  if (!JobStateFromString(st.Text(2), &out->state)) out->state = JobState::kFailed;
  out->progress_done = st.Int(3);
  out->progress_total = st.Int(4);
  out->error = st.Text(5);
  out->build_id = st.IsNull(6) ? 0 : st.Int(6);
  out->created_utc = st.Text(7);
  out->updated_utc = st.Text(8);
}

}  // namespace

Status Database::CreateJob(const std::string& spec_json, int64_t* job_id) {
  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  const std::string now = UtcNowIso8601();
  Stmt st(db_,
          "INSERT INTO jobs (spec_json, state, created_utc, updated_utc) "
          "VALUES (?, 'queued', ?, ?)");
  st.Bind(1, spec_json);
  st.Bind(2, now);
  st.Bind(3, now);
  BDX_RETURN_IF_ERROR(st.Run("creating a job"));
  *job_id = sqlite3_last_insert_rowid(db_);
  return tx.Commit();
}

Status Database::UpdateJob(int64_t job_id, JobState state, int64_t progress_done,
                           int64_t progress_total, const std::string& error) {
  if (progress_done < 0 || progress_total < 0) {
    return Status::InvalidArgument("job progress must be >= 0");
  }
  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  Stmt st(db_,
          "UPDATE jobs SET state = ?, progress_done = ?, progress_total = ?, error = ?, "
          "updated_utc = ? WHERE id = ?");
  st.Bind(1, JobStateToString(state));
  st.Bind(2, progress_done);
  st.Bind(3, progress_total);
  st.Bind(4, error);
  st.Bind(5, UtcNowIso8601());
  st.Bind(6, job_id);
  BDX_RETURN_IF_ERROR(st.Run("updating job"));
  if (sqlite3_changes(db_) == 0) {
    return Status::NotFound("job " + std::to_string(job_id) + " does not exist");
  }
  return tx.Commit();
}

Status Database::SetJobBuild(int64_t job_id, int64_t build_id) {
  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  Stmt st(db_, "UPDATE jobs SET build_id = ?, updated_utc = ? WHERE id = ?");
  st.Bind(1, build_id);
  st.Bind(2, UtcNowIso8601());
  st.Bind(3, job_id);
  BDX_RETURN_IF_ERROR(st.Run("linking job to build"));
  if (sqlite3_changes(db_) == 0) {
    return Status::NotFound("job " + std::to_string(job_id) + " does not exist");
  }
  return tx.Commit();
}

Status Database::GetJob(int64_t job_id, JobRecord* out) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt st(db_, (std::string("SELECT ") + kJobColumns + "WHERE id = ?").c_str());
  st.Bind(1, job_id);
  bool row = false;
  BDX_RETURN_IF_ERROR(st.Step(&row, "reading job"));
  if (!row) return Status::NotFound("job " + std::to_string(job_id) + " does not exist");
  ReadJobRow(st, out);
  return Status::Ok();
}

Status Database::ListJobs(std::vector<JobRecord>* out) {
  std::lock_guard<std::mutex> lock(mu_);
  out->clear();
  Stmt st(db_, (std::string("SELECT ") + kJobColumns + "ORDER BY id DESC").c_str());
  return st.ForEachRow("listing jobs", [&] { ReadJobRow(st, &out->emplace_back()); });
}

}  // namespace bdx
