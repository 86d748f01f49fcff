// DiagnosisService's bearing calls: the database file's bearings table, each entry with the
// build that serves it.
#include <chrono>
#include <vector>

#include "proto/bearing_convert.h"
#include "server/diagnosis_service.h"
#include "server/grpc_status.h"

namespace bdx {
namespace {

namespace pb = bearingdx::v1;
using Clock = std::chrono::steady_clock;

}  // namespace

void FillBearing(const BearingRecord& record, const std::string& active_version, pb::Bearing* out) {
  BearingToProto(record.geometry, out);
  out->set_builtin(record.builtin);
  out->set_ring_dimensions_estimated(record.ring_dimensions_estimated);
  out->set_added_utc(record.added_utc);
  out->set_active_database_version(active_version);
}

std::string DiagnosisService::LoadedVersion(const std::string& designation) const {
  std::shared_ptr<const Matcher> m;
  return registry_->Active(designation, &m).ok() ? m->build().version() : std::string();
}

grpc::Status DiagnosisService::ListBearings(grpc::ServerContext* context,
                                            const pb::ListBearingsRequest* /*request*/,
                                            pb::ListBearingsResponse* response) {
  if (grpc::Status auth = Authorize(context, "ListBearings"); !auth.ok()) return auth;
  InFlight in_flight(metrics_);
  const Clock::time_point start = Clock::now();
  std::vector<BearingRecord> bearings;
  grpc::Status status = ToGrpcStatus(registry_->database()->ListBearings(&bearings));
  for (const BearingRecord& b : bearings) {
    FillBearing(b, LoadedVersion(b.geometry.designation), response->add_bearings());
  }
  metrics_->Record("ListBearings", GrpcCodeName(status.error_code()), MsSince(start) / 1000.0);
  LogRpc("ListBearings", context, status, MsSince(start), "");
  return status;
}

grpc::Status DiagnosisService::GetBearing(grpc::ServerContext* context,
                                          const pb::GetBearingRequest* request,
                                          pb::Bearing* response) {
  if (grpc::Status auth = Authorize(context, "GetBearing"); !auth.ok()) return auth;
  InFlight in_flight(metrics_);
  const Clock::time_point start = Clock::now();
  BearingRecord b;
  grpc::Status status = ToGrpcStatus(registry_->database()->GetBearing(request->designation(), &b));
  if (status.ok()) FillBearing(b, LoadedVersion(b.geometry.designation), response);
  metrics_->Record("GetBearing", GrpcCodeName(status.error_code()), MsSince(start) / 1000.0);
  LogRpc("GetBearing", context, status, MsSince(start), response->active_database_version());
  return status;
}

}  // namespace bdx
