#include "engine/build/build_generator.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "engine/build/build_plan.h"
#include "engine/core/limits.h"
#include "engine/sim/background.h"

namespace bdx {
namespace {

using internal::PendingTasks;
using internal::RowRequest;
using internal::Task;

std::string Num(double v) { return SpecNumber(v); }
std::string Short(double v) { return ShortNumber(v); }

std::string CompactUtcNow() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y%m%dT%H%M%SZ", &tm);
  return buf;
}

// The same status with `context` in front of its message.
Status WithContext(const Status& s, const std::string& context) { return s.WithContext(context); }

// Checks that build `build_id` can be run (or resumed) with `spec` and `options`; its record.
Status CheckRunnable(Database* db, int64_t build_id, const BuildSpec& spec,
                     const GeneratorOptions& options, BuildInfo* out) {
  std::string error;
  if (!spec.IsValid(&error)) return Status::InvalidArgument("build spec: " + error);
  if (!options.IsValid(&error)) return Status::InvalidArgument("generator options: " + error);
  BDX_RETURN_IF_ERROR(db->GetBuild(build_id, out));
  if (out->state != BuildState::kBuilding) {
    return Status::FailedPrecondition("build " + out->version + " is " +
                                      std::string(BuildStateToString(out->state)) +
                                      "; only a build in state building can be run or resumed");
  }
  if (out->shard_index != options.shard_index || out->shard_count != options.shard_count) {
    return Status::FailedPrecondition(
        "build " + out->version + " is shard " + std::to_string(out->shard_index) + " of " +
        std::to_string(out->shard_count) + ", not " + std::to_string(options.shard_index) + " of " +
        std::to_string(options.shard_count));
  }
  if (out->spec_json != spec.ToJson()) {
    return Status::FailedPrecondition("build " + out->version +
                                      " was started with a different spec; resume it with the "
                                      "spec stored in the build");
  }
  return Status::Ok();
}

// Simulates one point and reduces it to its row (features, location, size, seed).
Status ComputeRow(const BuildInfo& info, const BuildSpec& spec, const GeneratorOptions& options,
                  const Task& task, const std::function<bool()>& cancelled,
                  RowFeaturizer* featurizer, std::vector<double>* accel, RowRecord* row) {
  SimulationRequest req = RowRequest(info, spec, task);
  req.cancelled = cancelled;
  const std::string what = std::string(LocationToString(task.row.location)) + " " +
                           Short(task.row.width_mm) + " mm at " + Short(req.shaft_speed_rpm) +
                           " rpm";
  Status s = WithContext(options.simulate(req, accel), "simulating " + what);
  Features f;
  if (s.ok()) {
    s = featurizer ? featurizer->Compute(*accel, spec.sample_rate_hz, req.shaft_speed_rpm,
                                         info.bearing, &f)
                   : Status::Internal("featurizer factory returned null");
    s = WithContext(s, "features of " + what);
  }
  BDX_RETURN_IF_ERROR(s);
  *row = task.row;
  row->indices = f.indices;
  row->envelope = f.envelope;
  return Status::Ok();
}

// Records how a run ended: failed (with its first error), interrupted (left building to be
// resumed), cancelled, or complete (and active when options.activate).
Status FinishRun(Database* db, const BuildInfo& info, const GeneratorOptions& options, bool failed,
                 Status first_error, bool interrupted, int64_t done, int64_t total) {
  const int64_t build_id = info.id;
  if (failed) {
    if (Status f = db->FinishBuild(build_id, BuildState::kFailed, first_error.ToString());
        !f.ok()) {
      first_error = first_error.WithNote("marking the build failed: " + f.message());
    }
    spdlog::error("build {} failed: {}", info.version, first_error.ToString());
    return first_error;
  }
  if (done < total && interrupted) {  // left building: a later RunBuild resumes it
    spdlog::info("build {} interrupted after {} of {} rows; resumable", info.version, done, total);
    return Status::Cancelled("build " + info.version + " interrupted after " +
                             std::to_string(done) + " of " + std::to_string(total) + " rows");
  }
  if (done < total) {  // only a cancel stops early without an error
    if (Status f = db->FinishBuild(build_id, BuildState::kCancelled, "cancelled"); !f.ok()) {
      return f.WithContext("build " + info.version + " cancelled, but not recorded as such");
    }
    return Status::Cancelled("build " + info.version + " cancelled after " + std::to_string(done) +
                             " of " + std::to_string(total) + " rows");
  }
  BDX_RETURN_IF_ERROR(options.activate ? db->CompleteAndActivate(build_id)
                                       : db->Complete(build_id));
  spdlog::info("build {} complete{}: {} rows", info.version,
               options.shard_count > 1 ? " (a shard: merge the shards to serve it)"
               : options.activate      ? " and active"
                                       : " (not activated)",
               total);
  return Status::Ok();
}

}  // namespace

std::string PlannedBuildVersion(const BuildSpec& spec, const GeneratorOptions& options) {
  if (options.shard_count <= 1) return spec.version;
  return ShardedBuildVersion(spec) + ShardVersionSuffix(options.shard_index, options.shard_count);
}

bool GeneratorOptions::IsValid(std::string* error) const {
  if (threads < 1 || threads > 256) {
    *error = "threads must be in [1, 256], got " + std::to_string(threads);
    return false;
  }
  if (batch_rows < 1 || batch_rows > 100000) {
    *error = "batch_rows must be in [1, 100000], got " + std::to_string(batch_rows);
    return false;
  }
  if (shard_count < 1 || shard_count > 10000 || shard_index < 0 || shard_index >= shard_count) {
    *error = "shard_index must be in [0, shard_count) and shard_count in [1, 10000], got " +
             std::to_string(shard_index) + " of " + std::to_string(shard_count);
    return false;
  }
  if (!simulate || !featurizer) {
    *error = "simulate and featurizer must be set (DefaultGeneratorOptions() sets both)";
    return false;
  }
  return true;
}

Status StartBuild(Database* db, const BuildSpec& spec, const GeneratorOptions& options,
                  int64_t* build_id) {
  std::string error;
  if (!spec.IsValid(&error)) return Status::InvalidArgument("build spec: " + error);
  NewBuild nb;
  BearingRecord bearing;  // the file's bearings table: built in or added by a user
  BDX_RETURN_IF_ERROR(db->GetBearing(spec.bearing, &bearing));
  nb.bearing = bearing.geometry;
  nb.simulator_version = options.simulator_version;
  std::ostringstream params;
  params << "{\"duration_s\":" << Num(spec.duration_s)
         << ",\"sample_rate_hz\":" << Num(spec.sample_rate_hz)
         << ",\"noise_g_rms\":" << Num(spec.noise_g_rms)
         << ",\"radial_load_n\":" << Num(spec.radial_load_n)
         << ",\"depth_mm\":" << Num(spec.depth_mm)
         << ",\"defect_angle_deg\":" << Num(spec.defect_angle_deg) << ",\"seed\":" << spec.seed
         << "}";
  nb.simulator_params_json = params.str();
  nb.calibration_json = spec.calibration_json.empty() ? "{}" : spec.calibration_json;
  nb.spec_json = spec.ToJson();
  nb.range_table = spec.range_table;
  nb.shard_index = options.shard_index;
  nb.shard_count = options.shard_count;
  nb.description = spec.description;
  const std::string planned = PlannedBuildVersion(spec, options);
  const bool auto_version = planned.empty();
  const std::string base = auto_version ? nb.bearing.designation + "-" + CompactUtcNow() : planned;
  Status s;
  for (int attempt = 0; attempt < 100; ++attempt) {
    nb.version = attempt == 0 ? base : base + "-" + std::to_string(attempt + 1);
    s = db->CreateBuild(nb, build_id);
    // Only a generated name may be varied to dodge a clash.
    if (s.ok() || !auto_version || s.code() != Status::Code::kInvalidArgument) break;
  }
  BDX_RETURN_IF_ERROR(s);
  for (double rpm : spec.shaft_speeds_rpm) {
    int64_t cond = 0;
    Status c = db->AddCondition(*build_id, rpm, spec.radial_load_n, &cond);
    if (!c.ok()) {
      const Status f = db->FinishBuild(*build_id, BuildState::kFailed, c.message());
      return f.ok() ? c : c.WithNote("marking the build failed: " + f.message());
    }
  }
  return Status::Ok();
}

Status RunBuild(Database* db, int64_t build_id, const BuildSpec& spec,
                const GeneratorOptions& options, GenerateResult* result) {
  BuildInfo info;
  BDX_RETURN_IF_ERROR(CheckRunnable(db, build_id, spec, options, &info));
  std::vector<Task> pending;
  BDX_RETURN_IF_ERROR(PendingTasks(db, info, spec, options, &pending));
  const int64_t total = spec.RowCount(options.shard_index, options.shard_count);
  int64_t done = total - static_cast<int64_t>(pending.size());
  result->build_id = build_id;
  result->version = info.version;
  result->rows_total = total;
  result->rows_computed = 0;
  if (options.progress) options.progress(done, total);
  if (done > 0) {
    spdlog::info("build {}: resuming, {} of {} rows already committed", info.version, done, total);
  }

  // Workers compute; this thread commits. The queue holds finished rows.
  std::mutex mu;
  std::condition_variable cv;
  std::vector<std::pair<int64_t, RowRecord>> finished;  // (condition id, row)
  Status first_error;
  bool failed = false;
  size_t next = 0;
  int running = 0;
  auto interrupted = [&] { return options.interrupt != nullptr && options.interrupt->load(); };
  auto cancelled = [&] {
    return (options.cancel != nullptr && options.cancel->load()) || interrupted();
  };

  const int n_threads =
      static_cast<int>(std::min<size_t>(static_cast<size_t>(options.threads), pending.size()));
  std::vector<std::thread> workers;
  running = n_threads;
  for (int t = 0; t < n_threads; ++t) {
    workers.emplace_back([&] {
      std::unique_ptr<RowFeaturizer> featurizer = options.featurizer();
      std::vector<double> accel;
      for (;;) {
        size_t i;
        {
          std::lock_guard<std::mutex> lock(mu);
          if (failed || next >= pending.size() || cancelled()) break;
          i = next++;
        }
        RowRecord row;
        const Status s =
            ComputeRow(info, spec, options, pending[i], cancelled, featurizer.get(), &accel, &row);
        std::lock_guard<std::mutex> lock(mu);
        if (!s.ok() && s.code() == Status::Code::kCancelled && cancelled()) break;  // not a failure
        if (!s.ok()) {
          if (!failed) first_error = s;
          failed = true;
          break;
        }
        finished.emplace_back(pending[i].condition_id, row);
        cv.notify_one();
      }
      std::lock_guard<std::mutex> lock(mu);
      --running;
      cv.notify_one();
    });
  }

  // Commits rows of `batch` grouped by condition, one transaction per condition.
  auto commit = [&](std::vector<std::pair<int64_t, RowRecord>>* batch) -> Status {
    std::map<int64_t, std::vector<RowRecord>> by_cond;
    for (auto& [cond, row] : *batch) by_cond[cond].push_back(row);
    for (auto& [cond, rows] : by_cond) BDX_RETURN_IF_ERROR(db->InsertRows(cond, rows));
    done += static_cast<int64_t>(batch->size());
    result->rows_computed += static_cast<int64_t>(batch->size());
    batch->clear();
    if (options.progress) options.progress(done, total);
    return Status::Ok();
  };
  Status commit_error;
  std::vector<std::pair<int64_t, RowRecord>> batch;
  for (;;) {
    bool workers_done = false;
    {
      std::unique_lock<std::mutex> lock(mu);
      cv.wait(lock, [&] {
        return running == 0 || failed || finished.size() >= static_cast<size_t>(options.batch_rows);
      });
      workers_done = running == 0;
      if (failed) break;
      batch.insert(batch.end(), std::make_move_iterator(finished.begin()),
                   std::make_move_iterator(finished.end()));
      finished.clear();
    }
    if (cancelled()) break;
    // Full batches now; the remainder once the workers are done.
    while (batch.size() >= static_cast<size_t>(options.batch_rows) ||
           (workers_done && !batch.empty())) {
      const size_t n = std::min(batch.size(), static_cast<size_t>(options.batch_rows));
      std::vector<std::pair<int64_t, RowRecord>> part(batch.begin(), batch.begin() + n);
      batch.erase(batch.begin(), batch.begin() + n);
      commit_error = commit(&part);
      if (!commit_error.ok()) break;
    }
    if (!commit_error.ok()) {
      std::lock_guard<std::mutex> lock(mu);
      failed = true;
      first_error = commit_error;
      break;
    }
    if (workers_done) break;
  }
  for (auto& w : workers) w.join();

  return FinishRun(db, info, options, failed, first_error, interrupted(), done, total);
}

Status GenerateBuild(Database* db, const BuildSpec& spec, const GeneratorOptions& options,
                     GenerateResult* result) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("generator options: " + error);
  int64_t id = 0;
  BDX_RETURN_IF_ERROR(StartBuild(db, spec, options, &id));
  return RunBuild(db, id, spec, options, result);
}

}  // namespace bdx
