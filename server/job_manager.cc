#include "server/job_manager.h"

#include <google/protobuf/util/time_util.h>
#include <spdlog/spdlog.h>

#include <cstdlib>

#include "engine/build/calibrated_spec.h"
#include "engine/sim/simulate.h"
#include "server/log_safe.h"
#include "server/regeneration_request.h"

namespace bdx {

namespace pb = bearingdx::v1;

struct JobManager::Live {
  JobRecord record;
  pb::StartRegenerationRequest request;  // defaulted, as stored
  BuildSpec spec;
  std::string version;  // of the build, once created
  std::atomic<bool> cancel{false};
  uint64_t seq = 1;  // bumped on every change (WatchJob)
  double rows_per_s = 0;
  double eta_s = 0;
  int64_t first_done = -1;  // rows done when this process began the job
  std::chrono::steady_clock::time_point began;
};

namespace {

pb::JobState ToProto(JobState s) {
  switch (s) {
    case JobState::kQueued:
      return pb::JOB_STATE_QUEUED;
    case JobState::kRunning:
      return pb::JOB_STATE_RUNNING;
    case JobState::kSucceeded:
      return pb::JOB_STATE_SUCCEEDED;
    case JobState::kFailed:
      return pb::JOB_STATE_FAILED;
    case JobState::kCancelled:
      return pb::JOB_STATE_CANCELLED;
  }
  return pb::JOB_STATE_UNSPECIFIED;
}

bool Ended(JobState s) {
  return s == JobState::kSucceeded || s == JobState::kFailed || s == JobState::kCancelled;
}

void SetTime(const std::string& iso, google::protobuf::Timestamp* out) {
  google::protobuf::Timestamp ts;
  if (!iso.empty() && google::protobuf::util::TimeUtil::FromString(iso, &ts)) *out = ts;
}

}  // namespace

bool JobManagerOptions::IsValid(std::string* error) const {
  if (workers < 1 || workers > 256) {
    *error = "--workers must be in [1, 256], got " + std::to_string(workers);
    return false;
  }
  if (max_jobs < 1 || max_jobs > 64) {
    *error = "--max-jobs must be in [1, 64], got " + std::to_string(max_jobs);
    return false;
  }
  if (batch_rows < 1 || batch_rows > 100000) {
    *error = "--job-batch-rows must be in [1, 100000], got " + std::to_string(batch_rows);
    return false;
  }
  return true;
}

JobManager::JobManager(Database* db, const JobManagerOptions& options, GeneratorOptions backends,
                       std::function<void()> on_activated)
    : db_(db),
      options_(options),
      backends_(std::move(backends)),
      on_activated_(std::move(on_activated)) {}

JobManager::~JobManager() { Shutdown(); }

void JobManager::Shutdown() {
  std::vector<std::thread> threads;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (shut_down_) return;
    shut_down_ = true;
    interrupt_ = true;
    threads.swap(threads_);
  }
  changed_.notify_all();
  for (std::thread& t : threads) t.join();
}

int JobManager::RunningCount() const {
  int n = 0;
  for (const auto& [id, live] : live_) n += Ended(live->record.state) ? 0 : 1;
  return n;
}

Status JobManager::ParseId(const std::string& id, int64_t* out) const {
  char* end = nullptr;
  const long long v = std::strtoll(id.c_str(), &end, 10);
  if (id.empty() || *end != '\0' || v <= 0) {
    return Status::InvalidArgument("job id must be a positive integer, got '" + id + "'");
  }
  *out = v;
  return Status::Ok();
}

Status JobManager::Persist(Live* live) {
  const JobRecord& r = live->record;
  Status s = db_->UpdateJob(r.id, r.state, r.progress_done, r.progress_total, r.error);
  if (!s.ok())
    spdlog::error("job {}: cannot persist its state: {}", r.id, LogSafe(s.ToString(), 1024));
  JobRecord stored;
  if (db_->GetJob(r.id, &stored).ok()) live->record.updated_utc = stored.updated_utc;
  ++live->seq;
  changed_.notify_all();
  return s;
}

void JobManager::PersistEnd(Live* live) {
  if (Persist(live).ok()) return;
  // A full disk: the write-ahead log holds the job's last rows; moving it into the file
  // frees its space. Then the unfinished build's rows, whose pages the file reuses.
  (void)db_->CheckpointWal();
  if (Persist(live).ok() || live->record.build_id == 0 ||
      live->record.state == JobState::kSucceeded) {
    return;
  }
  (void)db_->FinishBuild(live->record.build_id, BuildState::kFailed, live->record.error);
  Status d = db_->DeleteBuild(live->record.build_id, /*reclaim=*/false, nullptr);
  if (d.ok()) d = db_->CheckpointWal();
  if (!d.ok()) {
    spdlog::error("job {}: cannot free its build's rows either: {}", live->record.id,
                  LogSafe(d.ToString(), 1024));
    return;
  }
  live->record.error += " (its unfinished build was deleted to make room for this record)";
  live->record.build_id = 0;
  spdlog::warn("job {}: deleted its unfinished build to record the failure", live->record.id);
  (void)Persist(live);
}

Status JobManager::Describe(int64_t id, pb::Job* job) {
  job->Clear();
  auto it = live_.find(id);
  JobRecord record;
  pb::StartRegenerationRequest request;
  std::string version;
  if (it != live_.end()) {
    record = it->second->record;
    request = it->second->request;
    version = it->second->version;
    job->set_rows_per_second(it->second->rows_per_s);  // this run's rate, kept at the end
    if (record.state == JobState::kRunning) job->set_eta_s(it->second->eta_s);
  } else {
    Status s = db_->GetJob(id, &record);
    if (s.code() == Status::Code::kNotFound) {
      return Status::NotFound("job " + std::to_string(id) + " does not exist");
    }
    BDX_RETURN_IF_ERROR(s);
    if (Status r = RequestFromJson(record.spec_json, &request); !r.ok()) {
      // The record itself is still worth showing; its spec fields stay empty.
      spdlog::warn("job {}: {}", id, LogSafe(r.ToString(), 1024));
    }
    BuildInfo info;
    if (record.build_id != 0 && db_->GetBuild(record.build_id, &info).ok()) version = info.version;
  }
  job->set_id(std::to_string(record.id));
  job->set_state(ToProto(record.state));
  job->set_rows_done(record.progress_done);
  job->set_rows_total(record.progress_total);
  job->set_database_version(version);
  job->set_error_message(record.error);
  SetTime(record.created_utc, job->mutable_created());
  SetTime(record.updated_utc, job->mutable_updated());
  if (Ended(record.state)) SetTime(record.updated_utc, job->mutable_finished());
  *job->mutable_request() = request;
  return Status::Ok();
}

void JobManager::Launch(const std::shared_ptr<Live>& live) {
  live_[live->record.id] = live;
  threads_.emplace_back([this, live] { Run(live); });
}

Status JobManager::Start(const pb::StartRegenerationRequest& request, pb::Job* job) {
  pb::StartRegenerationRequest r = request;
  FillRegenerationDefaults(&r);
  BuildSpec spec;
  BDX_RETURN_IF_ERROR(SpecFromRequest(r, &spec));
  BearingRecord bearing;  // NotFound for a designation the bearings table does not hold
  BDX_RETURN_IF_ERROR(db_->GetBearing(spec.bearing, &bearing));
  spec.bearing = bearing.geometry.designation;  // the stored spelling
  r.set_bearing(spec.bearing);
  {
    GeneratorOptions sim;
    BDX_RETURN_IF_ERROR(GeneratorOptionsForSpec(spec, backends_, &sim));
    double healthy_rms_g = 0;
    BDX_RETURN_IF_ERROR(
        ApplyDefaultBackground(&spec, bearing.geometry, sim.simulate, &healthy_rms_g));
    if (healthy_rms_g > 0) {  // stored with the request, so a resumed job builds the same rows
      r.set_noise_g_rms(spec.noise_g_rms);
      spdlog::info(
          "regeneration of {} without a calibration: white background {:.4g} g RMS "
          "({}x the simulated healthy {:.4g} g)",
          LogSafe(spec.bearing), spec.noise_g_rms, kUncalibratedBackgroundRatio, healthy_rms_g);
    }
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (shut_down_) return Status::FailedPrecondition("diagd is shutting down");
  if (!spec.version.empty()) {
    // Refused now, not when the job would create its build minutes later.
    BuildInfo existing;
    if (db_->GetBuildByVersion(spec.version, &existing).ok()) {
      return Status::AlreadyExists("a build named '" + spec.version + "' exists already (" +
                                   std::string(BuildStateToString(existing.state)) +
                                   "); choose another --version, or db delete it first");
    }
    for (const auto& [job_id, other] : live_) {
      if (!Ended(other->record.state) && other->spec.version == spec.version) {
        return Status::AlreadyExists("job " + std::to_string(job_id) + " is building version '" +
                                     spec.version + "' already");
      }
    }
  }
  if (RunningCount() >= options_.max_jobs) {
    return Status::ResourceExhausted(std::to_string(RunningCount()) +
                                     " regeneration job(s) already running (--max-jobs " +
                                     std::to_string(options_.max_jobs) + "); try again later");
  }
  int64_t id = 0;
  BDX_RETURN_IF_ERROR(db_->CreateJob(RequestToJson(r), &id));
  auto live = std::make_shared<Live>();
  BDX_RETURN_IF_ERROR(db_->GetJob(id, &live->record));
  live->record.progress_total = spec.RowCount();
  live->request = r;
  live->spec = spec;
  (void)Persist(live.get());  // logs its own failure
  spdlog::info("job {}: regeneration of {} ({} rows) started", id, LogSafe(spec.bearing),
               spec.RowCount());
  Launch(live);
  return Describe(id, job);
}

Status JobManager::Recover() {
  std::vector<JobRecord> jobs;
  BDX_RETURN_IF_ERROR(db_->ListJobs(&jobs));
  std::lock_guard<std::mutex> lock(mu_);
  for (auto it = jobs.rbegin(); it != jobs.rend(); ++it) {  // oldest first
    const JobRecord& record = *it;
    if (Ended(record.state)) continue;
    auto live = std::make_shared<Live>();
    live->record = record;
    Status s = RequestFromJson(record.spec_json, &live->request);
    if (s.ok()) s = SpecFromRequest(live->request, &live->spec);
    if (!s.ok()) {
      live->record.state = JobState::kFailed;
      live->record.error = "cannot resume after a restart: " + s.ToString();
      spdlog::error("job {}: {}", record.id, LogSafe(live->record.error, 1024));
      live_[record.id] = live;
      (void)Persist(live.get());  // logs its own failure
      continue;
    }
    spdlog::info("job {}: left {} by a previous diagd ({} of {} rows); resuming", record.id,
                 JobStateToString(record.state), record.progress_done, record.progress_total);
    Launch(live);
  }
  return Status::Ok();
}

void JobManager::Run(const std::shared_ptr<Live>& live) {
  const int64_t id = live->record.id;
  {
    std::lock_guard<std::mutex> lock(mu_);
    live->record.state = JobState::kRunning;
    (void)Persist(live.get());  // logs its own failure
  }
  GeneratorOptions g = backends_;
  g.threads = options_.workers;
  g.batch_rows = options_.batch_rows;
  g.cancel = &live->cancel;
  g.interrupt = &interrupt_;
  g.activate = !live->request.no_activate();
  // A calibration with simulator parameters runs the simulator with them. It was checked when
  // the job was accepted; should it fail now, the job fails rather than run uncalibrated.
  Status s = GeneratorOptionsForSpec(live->spec, g, &g);
  g.progress = [this, live](int64_t done, int64_t total) {
    std::lock_guard<std::mutex> lock(mu_);
    const auto now = std::chrono::steady_clock::now();
    if (live->first_done < 0) {
      live->first_done = done;
      live->began = now;
    }
    const double elapsed_s = std::chrono::duration<double>(now - live->began).count();
    const int64_t computed = done - live->first_done;
    if (computed > 0 && elapsed_s > 0) {
      live->rows_per_s = static_cast<double>(computed) / elapsed_s;
      live->eta_s = static_cast<double>(total - done) / live->rows_per_s;
    }
    live->record.progress_done = done;
    live->record.progress_total = total;
    (void)Persist(live.get());  // logs its own failure
  };

  int64_t build_id = live->record.build_id;
  bool already_complete = false;
  if (s.ok() && build_id == 0) {
    s = StartBuild(db_, live->spec, g, &build_id);
    if (s.ok()) s = db_->SetJobBuild(id, build_id);
  }
  BuildInfo info;
  if (s.ok()) s = db_->GetBuild(build_id, &info);
  if (s.ok()) {
    std::lock_guard<std::mutex> lock(mu_);
    live->record.build_id = build_id;
    live->version = info.version;
    ++live->seq;
    changed_.notify_all();
  }
  if (s.ok() && info.state == BuildState::kComplete) {
    already_complete = true;  // the previous process died between activation and the job update
  } else if (s.ok() && info.state != BuildState::kBuilding) {
    s = Status::FailedPrecondition(
        "build " + info.version + " is " + std::string(BuildStateToString(info.state)) +
        (info.error.empty() ? "" : " (" + info.error + ")") + "; it cannot be resumed");
  }
  GenerateResult result;
  if (s.ok() && !already_complete) s = RunBuild(db_, build_id, live->spec, g, &result);

  if (!s.ok() && s.code() == Status::Code::kCancelled && interrupt_ && !live->cancel) {
    // Shutting down: the job stays running in the file and resumes at the next start.
    spdlog::info("job {}: interrupted by shutdown; it resumes when diagd restarts", id);
    return;
  }
  // Swap the matcher before reporting success.
  if (s.ok() && on_activated_ && !live->request.no_activate()) on_activated_();
  std::lock_guard<std::mutex> lock(mu_);
  if (s.ok()) {
    live->record.state = JobState::kSucceeded;
    live->record.progress_done = live->record.progress_total;
    live->record.error.clear();
    spdlog::info("job {}: build {} complete{}", id, LogSafe(live->version),
                 live->request.no_activate() ? " (left inactive: --no-activate)" : " and active");
  } else if (s.code() == Status::Code::kCancelled && live->cancel) {
    live->record.state = JobState::kCancelled;
    live->record.error = "cancelled by CancelJob";
    spdlog::info("job {}: cancelled after {} of {} rows", id, live->record.progress_done,
                 live->record.progress_total);
  } else {
    live->record.state = JobState::kFailed;
    live->record.error = s.ToString();
    spdlog::error("job {}: failed: {}", id, LogSafe(live->record.error, 1024));
  }
  live->eta_s = 0;
  PersistEnd(live.get());
}

Status JobManager::Activate(const std::string& version, BuildInfo* activated) {
  BDX_RETURN_IF_ERROR(db_->GetBuildByVersion(version, activated));
  BDX_RETURN_IF_ERROR(db_->Activate(activated->id));
  BDX_RETURN_IF_ERROR(db_->GetBuild(activated->id, activated));
  spdlog::info("build {} activated for {}", LogSafe(version),
               LogSafe(activated->bearing.designation));
  if (on_activated_) on_activated_();
  return Status::Ok();
}

Status JobManager::Delete(const std::string& version, int64_t* rows_deleted,
                          int64_t* bytes_reclaimed) {
  BuildInfo info;
  BDX_RETURN_IF_ERROR(db_->GetBuildByVersion(version, &info));
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (const auto& [job_id, live] : live_) {
      if (!Ended(live->record.state) && live->record.build_id == info.id) {
        return Status::FailedPrecondition("job " + std::to_string(job_id) + " is writing build " +
                                          version + "; cancel it first (jobs cancel " +
                                          std::to_string(job_id) + ")");
      }
    }
  }
  BDX_RETURN_IF_ERROR(db_->DeleteBuild(info.id, /*reclaim=*/true, bytes_reclaimed));
  *rows_deleted = info.row_count;
  spdlog::info("build {} deleted ({} rows, {} bytes reclaimed)", LogSafe(version), info.row_count,
               *bytes_reclaimed);
  return Status::Ok();
}

Status JobManager::Get(const std::string& id, pb::Job* job) {
  int64_t n = 0;
  BDX_RETURN_IF_ERROR(ParseId(id, &n));
  std::lock_guard<std::mutex> lock(mu_);
  return Describe(n, job);
}

Status JobManager::List(std::vector<pb::Job>* jobs) {
  std::vector<JobRecord> records;
  BDX_RETURN_IF_ERROR(db_->ListJobs(&records));
  std::lock_guard<std::mutex> lock(mu_);
  jobs->clear();
  for (const JobRecord& r : records) {
    pb::Job job;
    BDX_RETURN_IF_ERROR(Describe(r.id, &job));
    jobs->push_back(std::move(job));
  }
  return Status::Ok();
}

Status JobManager::Cancel(const std::string& id, pb::Job* job) {
  int64_t n = 0;
  BDX_RETURN_IF_ERROR(ParseId(id, &n));
  std::lock_guard<std::mutex> lock(mu_);
  BDX_RETURN_IF_ERROR(Describe(n, job));
  auto it = live_.find(n);
  if (it == live_.end() || Ended(it->second->record.state)) {
    return Status::FailedPrecondition("job " + id + " has already ended (" +
                                      pb::JobState_Name(job->state()) + ")");
  }
  it->second->cancel = true;
  spdlog::info("job {}: cancel requested", n);
  return Status::Ok();
}

Status JobManager::WaitForChange(const std::string& id, uint64_t* seq,
                                 std::chrono::milliseconds timeout, pb::Job* job) {
  int64_t n = 0;
  BDX_RETURN_IF_ERROR(ParseId(id, &n));
  std::unique_lock<std::mutex> lock(mu_);
  auto it = live_.find(n);
  if (it == live_.end()) {  // not run by this process: it does not change
    BDX_RETURN_IF_ERROR(Describe(n, job));
    *seq = 1;
    return Status::Ok();
  }
  std::shared_ptr<Live> live = it->second;
  changed_.wait_for(lock, timeout, [&] { return live->seq != *seq || shut_down_; });
  if (shut_down_ && !Ended(live->record.state)) {
    return Status::Cancelled("diagd is shutting down; job " + id + " resumes when it starts again");
  }
  *seq = live->seq;
  return Describe(n, job);
}

}  // namespace bdx
