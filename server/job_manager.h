// diagd's regeneration jobs: each job runs the build generator (engine/build/build_generator.h)
// into a new build on `workers` threads, persists its state and progress in the jobs table,
// and when the build completes (RunBuild activates it in one transaction) tells the server to
// swap its matcher. At most `max_jobs` jobs run at once.
//
// Crash safety: Recover() (at start) takes every job left queued or running by a dead process
// and resumes it with RunBuild on its stored build and identical spec (committed rows are kept),
// or marks it failed with the reason when that is impossible. An incomplete build is never
// active: activation is part of the build's completing transaction.
#ifndef BEARINGDX_SERVER_JOB_MANAGER_H_
#define BEARINGDX_SERVER_JOB_MANAGER_H_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bearingdx/v1/database_admin.pb.h"
#include "engine/build/build_generator.h"
#include "engine/core/status.h"
#include "engine/store/database.h"

namespace bdx {

struct JobManagerOptions {
  int workers = 2;      // generator threads per job (diagd: --workers, default the CPU count)
  int max_jobs = 1;     // jobs running at once; one more is RESOURCE_EXHAUSTED (--max-jobs)
  int batch_rows = 16;  // rows per insert transaction (--job-batch-rows)
  bool IsValid(std::string* error) const;
};

class JobManager {
 public:
  // `db` is not owned and must outlive the manager. `backends` supplies simulate + featurizer
  // (DefaultGeneratorOptions() in diagd); a job whose calibration carries simulator parameters
  // simulates with SimulateAcceleration and those parameters instead. `on_activated` runs on the
  // job's thread after its build became active (the server reloads its matchers there).
  JobManager(Database* db, const JobManagerOptions& options, GeneratorOptions backends,
             std::function<void()> on_activated);
  // Interrupts running jobs (their builds stay resumable) and joins them.
  ~JobManager();

  // Resumes (or fails, with the reason) every job a previous process left queued or running.
  Status Recover();

  // Validates, persists and starts a job. InvalidArgument / NotFound for a bad request,
  // AlreadyExists for a version that a build or a running job has already, ResourceExhausted
  // when max_jobs are running.
  Status Start(const bearingdx::v1::StartRegenerationRequest& request, bearingdx::v1::Job* job);
  // NotFound for an unknown id (the message names it).
  Status Get(const std::string& id, bearingdx::v1::Job* job);
  // Every job, newest first.
  Status List(std::vector<bearingdx::v1::Job>* jobs);
  // Asks a running job to stop; returns the job as it is then. FailedPrecondition when it has
  // already ended.
  Status Cancel(const std::string& id, bearingdx::v1::Job* job);
  // Waits until the job changes (its sequence number passes *seq) or `timeout` passes; fills
  // the job and its new sequence number. For WatchJob.
  Status WaitForChange(const std::string& id, uint64_t* seq, std::chrono::milliseconds timeout,
                       bearingdx::v1::Job* job);

  // Makes the complete build `version` the active one of its bearing, then runs on_activated.
  // NotFound / FailedPrecondition as Database::Activate.
  Status Activate(const std::string& version, BuildInfo* activated);
  // Deletes build `version` (Database::DeleteBuild); FailedPrecondition while a job of this
  // process writes it.
  Status Delete(const std::string& version, int64_t* rows_deleted, int64_t* bytes_reclaimed);

  // Interrupts running jobs (left resumable) and joins their threads. Safe to call twice.
  void Shutdown();

 private:
  struct Live;  // a job this process runs

  Status ParseId(const std::string& id, int64_t* out) const;
  Status Describe(int64_t id, bearingdx::v1::Job* job);  // mu_ held
  void Launch(const std::shared_ptr<Live>& live);        // mu_ held
  void Run(const std::shared_ptr<Live>& live);
  // Writes the job's state (mu_ held); the write's status (also logged when it fails).
  Status Persist(Live* live);
  // Records a job's end; when the write fails (a full disk) and its build did not complete,
  // deletes that build's rows to make room and writes again, so a restart does not retry
  // a job that ended (mu_ held).
  void PersistEnd(Live* live);
  int RunningCount() const;  // mu_ held

  Database* db_;
  JobManagerOptions options_;
  GeneratorOptions backends_;
  std::function<void()> on_activated_;
  std::atomic<bool> interrupt_{false};

  std::mutex mu_;
  std::condition_variable changed_;
  std::map<int64_t, std::shared_ptr<Live>> live_;
  std::vector<std::thread> threads_;
  bool shut_down_ = false;
};

}  // namespace bdx

#endif  // BEARINGDX_SERVER_JOB_MANAGER_H_
