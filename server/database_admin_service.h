// bearingdx.v1.DatabaseAdmin on gRPC's synchronous API: regeneration jobs and the lifecycle of
// database builds (activate, delete), each call behind the admin access check (server/auth.h).
#ifndef BEARINGDX_SERVER_DATABASE_ADMIN_SERVICE_H_
#define BEARINGDX_SERVER_DATABASE_ADMIN_SERVICE_H_

#include <grpcpp/grpcpp.h>

#include <string>
#include <vector>

#include "bearingdx/v1/database_admin.grpc.pb.h"
#include "server/auth.h"
#include "server/job_manager.h"
#include "server/metrics.h"

namespace bdx {

// Regeneration jobs (server/job_manager.h). Every call checks access first (server/auth.h).
class DatabaseAdminService final : public bearingdx::v1::DatabaseAdmin::Service {
 public:
  // `admin_token` is required when `access` is kToken. `jobs`, `db` and `metrics` are not
  // owned; `jobs` and `db` are null on a read-only replica, whose every call is
  // FAILED_PRECONDITION.
  DatabaseAdminService(JobManager* jobs, Database* db, ServerMetrics* metrics, AdminAccess access,
                       std::string admin_token)
      : jobs_(jobs),
        db_(db),
        metrics_(metrics),
        access_(access),
        admin_tokens_{std::move(admin_token)} {}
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
  grpc::Status ActivateDatabase(grpc::ServerContext* context,
                                const bearingdx::v1::ActivateDatabaseRequest* request,
                                bearingdx::v1::DatabaseStatus* response) override;
  grpc::Status DeleteDatabase(grpc::ServerContext* context,
                              const bearingdx::v1::DeleteDatabaseRequest* request,
                              bearingdx::v1::DeleteDatabaseResponse* response) override;
  grpc::Status AddBearing(grpc::ServerContext* context,
                          const bearingdx::v1::AddBearingRequest* request,
                          bearingdx::v1::Bearing* response) override;

 private:
  // The access check every call starts with (OK, or the refusal to return).
  grpc::Status Authorize(const grpc::ServerContext* context) const;
  // Records the metric and the log line of one call; returns `status`.
  grpc::Status Finish(grpc::ServerContext* context, const char* method, const grpc::Status& status,
                      const std::string& job_id);
  JobManager* jobs_;
  Database* db_;
  ServerMetrics* metrics_;
  AdminAccess access_;
  std::vector<std::string> admin_tokens_;  // one entry: the admin token
};

}  // namespace bdx

#endif  // BEARINGDX_SERVER_DATABASE_ADMIN_SERVICE_H_
