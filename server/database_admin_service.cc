#include "server/database_admin_service.h"

#include <chrono>

#include "proto/bearing_convert.h"
#include "server/diagnosis_service.h"  // FillBuildStatus, FillBearing, DiagnosisService::LogRpc
#include "server/grpc_status.h"

namespace bdx {
namespace {

namespace pb = bearingdx::v1;
using Clock = std::chrono::steady_clock;

// When the DatabaseAdmin call this thread serves began: every method starts with Authorize
// (which sets it) and ends with Finish (which reads it). The synchronous API serves one call
// on one thread from start to end, so a thread-local is the call's own.
thread_local Clock::time_point g_admin_call_start = Clock::now();

}  // namespace

grpc::Status DatabaseAdminService::Authorize(const grpc::ServerContext* context) const {
  g_admin_call_start = Clock::now();
  grpc::Status auth;
  switch (access_) {
    case AdminAccess::kOpen:
      break;
    case AdminAccess::kToken:
      auth = CheckBearerToken(context, admin_tokens_, "DatabaseAdmin");
      break;
    case AdminAccess::kDisabled:
      return grpc::Status(grpc::StatusCode::PERMISSION_DENIED,
                          "DatabaseAdmin is disabled: diagd was started with --read-token-file "
                          "but without --admin-token-file; restart it with an admin token to "
                          "manage the database");
  }
  if (auth.ok() && jobs_ == nullptr) {
    return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                        "this diagd is a read-only replica (--read-only): manage the database "
                        "through the writer");
  }
  return auth;
}

grpc::Status DatabaseAdminService::Finish(grpc::ServerContext* context, const char* method,
                                          const grpc::Status& status, const std::string& job_id) {
  const double ms = MsSince(g_admin_call_start);
  metrics_->Record(method, GrpcCodeName(status.error_code()), ms / 1000.0);
  DiagnosisService::LogRpc(method, context, status, ms, job_id.empty() ? "" : "job " + job_id);
  return status;
}

grpc::Status DatabaseAdminService::StartRegeneration(grpc::ServerContext* context,
                                                     const pb::StartRegenerationRequest* request,
                                                     pb::Job* response) {
  if (grpc::Status auth = Authorize(context); !auth.ok())
    return Finish(context, "StartRegeneration", auth, "");
  grpc::Status status = ToGrpcStatus(jobs_->Start(*request, response));
  return Finish(context, "StartRegeneration", status, response->id());
}

grpc::Status DatabaseAdminService::GetJob(grpc::ServerContext* context,
                                          const pb::GetJobRequest* request, pb::Job* response) {
  if (grpc::Status auth = Authorize(context); !auth.ok())
    return Finish(context, "GetJob", auth, "");
  return Finish(context, "GetJob", ToGrpcStatus(jobs_->Get(request->id(), response)),
                request->id());
}

grpc::Status DatabaseAdminService::ListJobs(grpc::ServerContext* context,
                                            const pb::ListJobsRequest*,
                                            pb::ListJobsResponse* response) {
  if (grpc::Status auth = Authorize(context); !auth.ok())
    return Finish(context, "ListJobs", auth, "");
  std::vector<pb::Job> jobs;
  grpc::Status status = ToGrpcStatus(jobs_->List(&jobs));
  for (pb::Job& j : jobs) *response->add_jobs() = std::move(j);
  return Finish(context, "ListJobs", status, "");
}

grpc::Status DatabaseAdminService::WatchJob(grpc::ServerContext* context,
                                            const pb::WatchJobRequest* request,
                                            grpc::ServerWriter<pb::Job>* writer) {
  if (grpc::Status auth = Authorize(context); !auth.ok())
    return Finish(context, "WatchJob", auth, "");
  uint64_t seq = 0, written = 0;
  while (!context->IsCancelled()) {
    pb::Job job;
    Status s = jobs_->WaitForChange(request->id(), &seq, std::chrono::milliseconds(500), &job);
    if (!s.ok()) return Finish(context, "WatchJob", ToGrpcStatus(s), request->id());
    if (seq != written) {
      if (!writer->Write(job)) break;  // the client went away
      written = seq;
    }
    if (job.state() == pb::JOB_STATE_SUCCEEDED || job.state() == pb::JOB_STATE_FAILED ||
        job.state() == pb::JOB_STATE_CANCELLED) {
      return Finish(context, "WatchJob", grpc::Status::OK, request->id());
    }
  }
  return Finish(context, "WatchJob",
                grpc::Status(grpc::StatusCode::CANCELLED, "the watch was cancelled"),
                request->id());
}

grpc::Status DatabaseAdminService::ActivateDatabase(grpc::ServerContext* context,
                                                    const pb::ActivateDatabaseRequest* request,
                                                    pb::DatabaseStatus* response) {
  if (grpc::Status auth = Authorize(context); !auth.ok())
    return Finish(context, "ActivateDatabase", auth, "");
  BuildInfo info;
  grpc::Status status = ToGrpcStatus(jobs_->Activate(request->version(), &info));
  if (status.ok()) FillBuildStatus(info, response);
  return Finish(context, "ActivateDatabase", status, "");
}

grpc::Status DatabaseAdminService::DeleteDatabase(grpc::ServerContext* context,
                                                  const pb::DeleteDatabaseRequest* request,
                                                  pb::DeleteDatabaseResponse* response) {
  if (grpc::Status auth = Authorize(context); !auth.ok())
    return Finish(context, "DeleteDatabase", auth, "");
  int64_t rows = 0, bytes = 0;
  grpc::Status status = ToGrpcStatus(jobs_->Delete(request->version(), &rows, &bytes));
  if (status.ok()) {
    response->set_version(request->version());
    response->set_rows_deleted(rows);
    response->set_bytes_reclaimed(bytes);
  }
  return Finish(context, "DeleteDatabase", status, "");
}

grpc::Status DatabaseAdminService::AddBearing(grpc::ServerContext* context,
                                              const pb::AddBearingRequest* request,
                                              pb::Bearing* response) {
  if (grpc::Status auth = Authorize(context); !auth.ok())
    return Finish(context, "AddBearing", auth, "");
  BearingRecord record;
  Status s =
      BearingFromProto(request->bearing(), &record.geometry, &record.ring_dimensions_estimated);
  if (s.ok()) s = db_->AddBearing(record);
  if (s.ok()) s = db_->GetBearing(record.geometry.designation, &record);  // as stored
  if (s.ok()) FillBearing(record, "", response);
  return Finish(context, "AddBearing", ToGrpcStatus(s), "");
}

grpc::Status DatabaseAdminService::CancelJob(grpc::ServerContext* context,
                                             const pb::CancelJobRequest* request,
                                             pb::Job* response) {
  if (grpc::Status auth = Authorize(context); !auth.ok())
    return Finish(context, "CancelJob", auth, "");
  return Finish(context, "CancelJob", ToGrpcStatus(jobs_->Cancel(request->id(), response)),
                request->id());
}

}  // namespace bdx
