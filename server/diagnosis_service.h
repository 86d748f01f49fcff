// bearingdx.v1.Diagnosis and bearingdx.v1.DatabaseAdmin on gRPC's synchronous API.
//
// Per window: check the deadline → validate every field (server/validation.h) → pick the
// build (the named database_version, else the active build of the window's bearing) → take a
// worker's FeatureExtractor from the bounded pool (RESOURCE_EXHAUSTED when the queue is full,
// DEADLINE_EXCEEDED when the deadline passes while waiting) → extract features → match.
#ifndef BEARINGDX_SERVER_DIAGNOSIS_SERVICE_H_
#define BEARINGDX_SERVER_DIAGNOSIS_SERVICE_H_

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <string>
#include <string_view>
#include <vector>

#include "bearingdx/v1/database_admin.grpc.pb.h"
#include "bearingdx/v1/diagnosis.grpc.pb.h"
#include "engine/core/status.h"
#include "server/database_registry.h"
#include "server/extractor_pool.h"
#include "server/job_manager.h"
#include "server/metrics.h"
#include "server/validation.h"

namespace bdx {

// bdx::Status → grpc::Status with the same message.
grpc::Status ToGrpcStatus(const Status& s);
// "OK", "INVALID_ARGUMENT", ...
std::string GrpcCodeName(grpc::StatusCode code);

// True when `given` equals `secret`. The time taken depends on the lengths only, never on
// where the strings differ, so a caller cannot find a token byte by byte by timing.
bool ConstantTimeEquals(std::string_view given, std::string_view secret);

// Checks the "authorization: Bearer <token>" metadata against `accepted` (the tokens that
// grant access; empty entries are ignored; none left: everyone is admitted). Every accepted
// token is compared, in constant time, whichever matches. UNAUTHENTICATED when the header is
// missing or malformed, PERMISSION_DENIED when it matches none. `service` names the service
// in the message; tokens never appear in it.
grpc::Status CheckBearerToken(const grpc::ServerContext* context,
                              const std::vector<std::string>& accepted, const std::string& service);

// A token bucket: `rate_per_s` tokens a second, holding at most `burst` (starts full).
// Not thread-safe: one per stream.
class TokenBucket {
 public:
  using Clock = std::chrono::steady_clock;
  TokenBucket(double rate_per_s, double burst, Clock::time_point now)
      : rate_per_s_(rate_per_s), burst_(burst), tokens_(burst), last_(now) {}
  // Takes one token if there is one (after refilling for the time since the last call).
  bool TryTake(Clock::time_point now);

 private:
  double rate_per_s_;
  double burst_;
  double tokens_;
  Clock::time_point last_;
};

struct DiagnosisServiceOptions {
  WindowLimits limits;
  // Bearer tokens that admit Diagnosis calls (the read token and, with it, the admin token);
  // none: Diagnosis is open.
  std::vector<std::string> tokens;
  // Windows one DiagnoseStream may send per second; the bucket holds one second's worth
  // (at least one window). Faster ends the stream with RESOURCE_EXHAUSTED. 0: no limit.
  double max_stream_windows_per_s = 1000;
};

class DiagnosisService final : public bearingdx::v1::Diagnosis::Service {
 public:
  // None of the pointers is owned; all must outlive the service.
  DiagnosisService(DatabaseRegistry* registry, ExtractorPool* pool, ServerMetrics* metrics,
                   DiagnosisServiceOptions options);

  grpc::Status Diagnose(grpc::ServerContext* context, const bearingdx::v1::DiagnoseRequest* request,
                        bearingdx::v1::DiagnoseResponse* response) override;
  // Windows are answered in order, one response per request; a bad window's response carries
  // error_code/error_message and the stream goes on.
  grpc::Status DiagnoseStream(
      grpc::ServerContext* context,
      grpc::ServerReaderWriter<bearingdx::v1::DiagnoseResponse, bearingdx::v1::DiagnoseRequest>*
          stream) override;
  grpc::Status ListDatabases(grpc::ServerContext* context,
                             const bearingdx::v1::ListDatabasesRequest* request,
                             bearingdx::v1::ListDatabasesResponse* response) override;
  grpc::Status GetDatabaseStatus(grpc::ServerContext* context,
                                 const bearingdx::v1::GetDatabaseStatusRequest* request,
                                 bearingdx::v1::DatabaseStatus* response) override;

  // Diagnoses one window (shared by Diagnose and DiagnoseStream); the caller has checked the
  // token. The response's database_version is the build used (empty when none was reached).
  grpc::Status DiagnoseOne(grpc::ServerContext* context,
                           const bearingdx::v1::DiagnoseRequest& request,
                           bearingdx::v1::DiagnoseResponse* response);

 private:
  Status FillStatus(const BuildInfo& info, bearingdx::v1::DatabaseStatus* out);
  // The token check every method starts with; a refusal is recorded and logged here.
  grpc::Status Authorize(grpc::ServerContext* context, const char* method);

  DatabaseRegistry* registry_;
  ExtractorPool* pool_;
  ServerMetrics* metrics_;
  DiagnosisServiceOptions options_;
};

// Regeneration jobs (server/job_manager.h). Every call checks the bearer token first.
class DatabaseAdminService final : public bearingdx::v1::DatabaseAdmin::Service {
 public:
  // `admin_token` empty: no token required. `jobs` and `metrics` are not owned.
  DatabaseAdminService(JobManager* jobs, ServerMetrics* metrics, std::string admin_token)
      : jobs_(jobs), metrics_(metrics), admin_tokens_{std::move(admin_token)} {}
  grpc::Status StartRegeneration(grpc::ServerContext* context,
                                 const bearingdx::v1::StartRegenerationRequest* request,
                                 bearingdx::v1::Job* response) override;
  grpc::Status GetJob(grpc::ServerContext* context, const bearingdx::v1::GetJobRequest* request,
                      bearingdx::v1::Job* response) override;
  grpc::Status ListJobs(grpc::ServerContext* context, const bearingdx::v1::ListJobsRequest* request,
                        bearingdx::v1::ListJobsResponse* response) override;
  // Streams the job on every change until it ends (or the client goes away).
  grpc::Status WatchJob(grpc::ServerContext* context, const bearingdx::v1::WatchJobRequest* request,
                        grpc::ServerWriter<bearingdx::v1::Job>* writer) override;
  grpc::Status CancelJob(grpc::ServerContext* context,
                         const bearingdx::v1::CancelJobRequest* request,
                         bearingdx::v1::Job* response) override;

 private:
  // Records the metric and the log line of one call; returns `status`.
  grpc::Status Finish(grpc::ServerContext* context, const char* method, const grpc::Status& status,
                      const std::string& job_id);
  JobManager* jobs_;
  ServerMetrics* metrics_;
  std::vector<std::string> admin_tokens_;  // one entry; empty string: no token required
};

}  // namespace bdx

#endif  // BEARINGDX_SERVER_DIAGNOSIS_SERVICE_H_
