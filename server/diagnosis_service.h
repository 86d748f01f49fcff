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
#include <string>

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

class DiagnosisService final : public bearingdx::v1::Diagnosis::Service {
 public:
  // None of the pointers is owned; all must outlive the service.
  DiagnosisService(DatabaseRegistry* registry, ExtractorPool* pool, ServerMetrics* metrics,
                   const WindowLimits& limits);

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

  // Diagnoses one window (shared by Diagnose and DiagnoseStream). `db_version` gets the build
  // used (empty when none was reached).
  grpc::Status DiagnoseOne(grpc::ServerContext* context,
                           const bearingdx::v1::DiagnoseRequest& request,
                           bearingdx::v1::DiagnoseResponse* response);

 private:
  Status FillStatus(const BuildInfo& info, bearingdx::v1::DatabaseStatus* out);

  DatabaseRegistry* registry_;
  ExtractorPool* pool_;
  ServerMetrics* metrics_;
  WindowLimits limits_;
};

// Checks "authorization: Bearer <token>" metadata. An empty expected token admits everyone.
// UNAUTHENTICATED when the header is missing or malformed, PERMISSION_DENIED when wrong.
grpc::Status CheckBearerToken(const grpc::ServerContext* context, const std::string& token);

// Regeneration jobs (server/job_manager.h). Every call checks the bearer token first.
class DatabaseAdminService final : public bearingdx::v1::DatabaseAdmin::Service {
 public:
  // `admin_token` empty: no token required. `jobs` and `metrics` are not owned.
  DatabaseAdminService(JobManager* jobs, ServerMetrics* metrics, std::string admin_token)
      : jobs_(jobs), metrics_(metrics), admin_token_(std::move(admin_token)) {}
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
  std::string admin_token_;
};

}  // namespace bdx

#endif  // BEARINGDX_SERVER_DIAGNOSIS_SERVICE_H_
