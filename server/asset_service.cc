#include "server/asset_service.h"

#include <google/protobuf/util/time_util.h>

#include <utility>

#include "proto/location_convert.h"
#include "server/asset_registration.h"
#include "server/diagnosis_service.h"
#include "server/grpc_status.h"
#include "server/log_safe.h"

namespace bdx {
namespace {

namespace pb = bearingdx::v1;
using Clock = std::chrono::steady_clock;

void SetTime(const std::string& utc, google::protobuf::Timestamp* out) {
  google::protobuf::Timestamp ts;
  if (google::protobuf::util::TimeUtil::FromString(utc, &ts)) *out = ts;
}

// A worker's extractor within the call's deadline (as Diagnose takes one).
grpc::Status TakeWorker(ExtractorPool* pool, const grpc::ServerContext* context,
                        ExtractorPool::Lease* lease) {
  switch (pool->Take(
      context->deadline(), [context] { return context->IsCancelled(); }, lease)) {
    case ExtractorPool::Acquire::kOk:
      return grpc::Status::OK;
    case ExtractorPool::Acquire::kQueueFull:
      return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                          "server busy: every worker and the wait queue are full; retry later");
    case ExtractorPool::Acquire::kDeadline:
      return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                          "deadline expired while waiting for a worker");
    case ExtractorPool::Acquire::kShutdown:
      break;
  }
  return grpc::Status(grpc::StatusCode::UNAVAILABLE, "server is shutting down");
}

}  // namespace

bool AssetServiceOptions::IsValid(std::string* error) const {
  if (!limits.IsValid(error)) return false;
  if (!rule.IsValid(error)) return false;
  if (admin_access == AdminAccess::kToken && admin_token.empty()) {
    *error = "admin_token is required when admin_access is kToken";
    return false;
  }
  return true;
}

void AssetToProto(const AssetBaseline& b, pb::Asset* out) {
  out->set_id(b.asset_id);
  out->set_bearing(b.bearing);
  out->set_database_version(b.database_version);
  out->set_sample_rate_hz(b.sample_rate_hz);
  out->set_shaft_speed_rpm(b.shaft_speed_rpm);
  out->set_window_s(b.window_s);
  out->set_window_count(b.windows);
  out->set_flagged_windows(b.flagged_windows);
  for (double a : b.ar_coefficients) out->add_ar_coefficients(a);
  out->set_detection_kurtosis(b.detection_kurtosis);
  out->set_envelope_line_min_ratio(b.envelope_line_min_ratio);
  for (int k = 0; k < kBaselineFeatureCount; ++k) {
    pb::FeatureSpread* f = out->add_features();
    f->set_feature(BaselineFeatureNames()[k]);
    f->set_median(b.features[k].median);
    f->set_mad(b.features[k].mad);
    f->set_p99(b.features[k].p99);
  }
  SetTime(b.created_utc, out->mutable_created());
}

AssetService::AssetService(AssetCatalog* catalog, AssetHistoryWriter* history,
                           DatabaseRegistry* registry, ExtractorPool* pool, ServerMetrics* metrics,
                           AssetServiceOptions options)
    : catalog_(catalog),
      history_(history),
      registry_(registry),
      pool_(pool),
      metrics_(metrics),
      options_(std::move(options)) {}

grpc::Status AssetService::Finish(const grpc::ServerContext* context, const char* method,
                                  Clock::time_point start, const grpc::Status& status,
                                  const std::string& asset_id) {
  const double ms = MsSince(start);
  metrics_->Record(method, GrpcCodeName(status.error_code()), ms / 1000.0);
  DiagnosisService::LogRpc(method, context, status, ms, "",
                           asset_id.empty() ? "" : " asset=\"" + LogSafe(asset_id) + "\"");
  return status;
}

grpc::Status AssetService::AuthorizeRegister(const grpc::ServerContext* context) const {
  switch (options_.admin_access) {
    case AdminAccess::kOpen:
      break;
    case AdminAccess::kToken:
      if (grpc::Status auth = CheckBearerToken(context, {options_.admin_token}, "Assets");
          !auth.ok()) {
        return auth;
      }
      break;
    case AdminAccess::kDisabled:
      return grpc::Status(grpc::StatusCode::PERMISSION_DENIED,
                          "RegisterAsset is disabled: diagd was started with --read-token-file "
                          "but without --admin-token-file");
  }
  if (options_.read_only) {
    return grpc::Status(grpc::StatusCode::FAILED_PRECONDITION,
                        "this diagd is a read-only replica (--read-only): register assets "
                        "through the writer");
  }
  return grpc::Status::OK;
}

grpc::Status AssetService::Register(const grpc::ServerContext* context,
                                    const pb::RegisterAssetRequest& request,
                                    std::shared_ptr<const AssetBaseline>* out) {
  if (Status s = ValidateBaselineWindows(request, options_.limits); !s.ok()) {
    return ToGrpcStatus(s);
  }
  std::shared_ptr<const AssetBaseline> existing;
  if (catalog_->Find(request.id(), &existing).ok()) {
    return grpc::Status(grpc::StatusCode::ALREADY_EXISTS,
                        "asset '" + request.id() + "' is registered already");
  }
  std::shared_ptr<const Matcher> matcher;
  std::string bearing;  // its stored spelling
  Status s = registry_->ResolveBearing(request.bearing(), &bearing);
  if (s.ok()) s = registry_->Active(bearing, &matcher);
  if (!s.ok()) return ToGrpcStatus(s);
  ExtractorPool::Lease lease;
  if (grpc::Status taken = TakeWorker(pool_, context, &lease); !taken.ok()) return taken;
  AssetBaseline baseline;
  s = ComputeBaseline(request, std::move(matcher), options_.rule, lease.get(), &baseline);
  lease = ExtractorPool::Lease();
  if (s.ok()) s = catalog_->Register(baseline, out);
  return ToGrpcStatus(s);
}

grpc::Status AssetService::RegisterAsset(grpc::ServerContext* context,
                                         const pb::RegisterAssetRequest* request,
                                         pb::Asset* response) {
  const Clock::time_point start = Clock::now();
  grpc::Status status = AuthorizeRegister(context);
  std::shared_ptr<const AssetBaseline> baseline;
  if (status.ok()) status = Register(context, *request, &baseline);
  if (status.ok()) AssetToProto(*baseline, response);
  return Finish(context, "RegisterAsset", start, status, request->id());
}

grpc::Status AssetService::GetAsset(grpc::ServerContext* context,
                                    const pb::GetAssetRequest* request, pb::Asset* response) {
  const Clock::time_point start = Clock::now();
  grpc::Status status = CheckBearerToken(context, options_.read_tokens, "Assets");
  std::shared_ptr<const AssetBaseline> baseline;
  if (status.ok()) status = ToGrpcStatus(catalog_->Find(request->id(), &baseline));
  if (status.ok()) AssetToProto(*baseline, response);
  return Finish(context, "GetAsset", start, status, request->id());
}

grpc::Status AssetService::ListAssets(grpc::ServerContext* context,
                                      const pb::ListAssetsRequest* /*request*/,
                                      pb::ListAssetsResponse* response) {
  const Clock::time_point start = Clock::now();
  grpc::Status status = CheckBearerToken(context, options_.read_tokens, "Assets");
  std::vector<AssetBaseline> assets;
  if (status.ok()) status = ToGrpcStatus(catalog_->database()->ListAssets(&assets));
  for (size_t i = 0; status.ok() && i < assets.size(); ++i) {
    AssetToProto(assets[i], response->add_assets());
  }
  return Finish(context, "ListAssets", start, status, "");
}

grpc::Status AssetService::GetAssetHistory(grpc::ServerContext* context,
                                           const pb::GetAssetHistoryRequest* request,
                                           pb::AssetHistory* response) {
  const Clock::time_point start = Clock::now();
  grpc::Status status = CheckBearerToken(context, options_.read_tokens, "Assets");
  if (status.ok() && request->limit() < 0) {
    status = grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "limit must be >= 0");
  }
  std::vector<AssetHistoryEntry> entries;
  if (status.ok()) {
    history_->Flush();
    status = ToGrpcStatus(
        catalog_->database()->ReadAssetHistory(request->id(), request->limit(), &entries));
  }
  if (status.ok()) {
    response->set_id(request->id());
    response->set_dropped_since_start(history_->dropped());
    for (const AssetHistoryEntry& e : entries) {
      pb::AssetDiagnosis* d = response->add_diagnoses();
      SetTime(e.time_utc, d->mutable_time());
      d->set_location(LocationToProto(e.location));
      d->set_range_code(e.range_code);
      d->set_width_mm(e.width_mm);
      d->set_confidence(e.confidence);
      d->set_rms_g(e.rms_g);
      d->set_database_version(e.database_version);
    }
  }
  return Finish(context, "GetAssetHistory", start, status, request->id());
}

}  // namespace bdx
