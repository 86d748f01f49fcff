#include "server/diagnosis_service.h"

#include <google/protobuf/util/time_util.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <sstream>
#include <utility>

#include "engine/dsp/speed_estimate.h"
#include "engine/match/diagnoser.h"
#include "engine/match/matcher.h"
#include "engine/store/build.h"
#include "proto/bearing_convert.h"
#include "server/diagnose_response.h"
#include "server/log_safe.h"

namespace bdx {
namespace {

namespace pb = bearingdx::v1;
using Clock = std::chrono::steady_clock;

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool DeadlinePassed(const grpc::ServerContextBase* context) {
  return context->deadline() <= std::chrono::system_clock::now();
}

}  // namespace

void DiagnosisService::LogRpc(const char* method, const grpc::ServerContextBase* context,
                              const grpc::Status& status, double latency_ms,
                              const std::string& db_version, const std::string& extra) {
  const std::string code = GrpcCodeName(status.error_code());
  const std::string db = db_version.empty() ? "-" : LogSafe(db_version);
  if (status.ok()) {
    // Per-request success lines are debug: at info a busy server would log every window.
    spdlog::debug("rpc={} peer={} code={} latency_ms={:.2f} db={}{}", method,
                  LogSafe(context->peer()), code, latency_ms, db, extra);
  } else {
    spdlog::warn("rpc={} peer={} code={} latency_ms={:.2f} db={}{} error=\"{}\"", method,
                 LogSafe(context->peer()), code, latency_ms, db, extra,
                 LogSafe(status.error_message(), 1024));
  }
}

DiagnosisService::DiagnosisService(DatabaseRegistry* registry, ExtractorPool* pool,
                                   ServerMetrics* metrics, DiagnosisServiceOptions options)
    : registry_(registry),
      pool_(pool),
      metrics_(metrics),
      options_(std::move(options)),
      streams_(std::make_unique<StreamHub>(this, options_.streams)) {}

DiagnosisService::~DiagnosisService() { streams_->Shutdown(); }

grpc::Status DiagnosisService::Authorize(grpc::ServerContextBase* context, const char* method) {
  grpc::Status auth = CheckBearerToken(context, options_.tokens, "Diagnosis");
  if (!auth.ok()) {
    metrics_->Record(method, GrpcCodeName(auth.error_code()), 0);
    LogRpc(method, context, auth, 0, "");
  }
  return auth;
}

grpc::Status DiagnosisService::DiagnoseOne(grpc::ServerContextBase* context,
                                           const pb::DiagnoseRequest& request,
                                           pb::DiagnoseResponse* response) {
  const Clock::time_point start = Clock::now();
  response->set_sequence(request.sequence());
  if (DeadlinePassed(context)) {
    return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                        "deadline expired before the window was analysed");
  }
  if (context->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled");

  // 1. Every field, before any work.
  const pb::Window& w = request.window();
  WindowView view;
  view.samples = w.samples().data();
  view.num_samples = static_cast<size_t>(w.samples_size());
  view.sample_rate_hz = w.sample_rate_hz();
  view.shaft_speed_rpm = w.shaft_speed_rpm();
  // The window's asset, when it names one (AttachAssets): its baseline serves the window.
  std::shared_ptr<const AssetBaseline> asset;
  if (assets_ != nullptr && !w.asset_id().empty()) {
    if (Status s = assets_->Find(w.asset_id(), &asset); !s.ok()) return ToGrpcStatus(s);
  }
  // No tachometer (speed 0): the nominal speed is checked like a speed, and searched later.
  const bool estimate_speed = w.shaft_speed_rpm() == 0;
  if (estimate_speed) {
    view.shaft_speed_rpm = w.nominal_shaft_speed_rpm() > 0 ? w.nominal_shaft_speed_rpm()
                           : asset != nullptr              ? asset->shaft_speed_rpm
                                                           : 0;
    if (!(view.shaft_speed_rpm > 0)) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                          "window.shaft_speed_rpm is 0 (unknown) and there is no nominal speed "
                          "to search around: set window.nominal_shaft_speed_rpm (diagctl "
                          "--nominal-rpm R) or name a registered asset");
    }
  }
  if (Status s = ValidateWindow(view, options_.limits); !s.ok()) return ToGrpcStatus(s);
  std::string bearing;  // the stored spelling of window.bearing (else the asset's bearing)
  if (Status s = registry_->ResolveBearing(
          w.bearing().empty() && asset != nullptr ? asset->bearing : w.bearing(), &bearing);
      !s.ok()) {
    return ToGrpcStatus(s);
  }
  if (asset != nullptr && Lower(bearing) != Lower(asset->bearing)) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        "window.bearing is " + bearing + ", but asset '" + asset->asset_id +
                            "' was registered with bearing " + asset->bearing);
  }
  if (request.match_mode() != pb::MATCH_MODE_UNSPECIFIED &&
      request.match_mode() != pb::MATCH_MODE_INDICES &&
      request.match_mode() != pb::MATCH_MODE_INDICES_AND_ENVELOPE) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        "match_mode " + std::to_string(request.match_mode()) + " is unknown");
  }

  // 2. The build: a snapshot pointer, so a reload cannot pull it from under us.
  std::shared_ptr<const Matcher> matcher;
  if (!request.database_version().empty()) {
    if (Status s = registry_->ByVersion(request.database_version(), &matcher); !s.ok()) {
      return ToGrpcStatus(s);
    }
    if (Lower(matcher->build().bearing().designation) != Lower(bearing)) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                          "database_version '" + request.database_version() + "' is for bearing " +
                              matcher->build().bearing().designation + ", but window.bearing is " +
                              bearing);
    }
  } else if (Status s = registry_->Active(bearing, &matcher); !s.ok()) {
    return ToGrpcStatus(s);
  }
  response->set_database_version(matcher->build().version());

  // 3. A worker's extractor, within the queue bound and the deadline.
  ExtractorPool::Lease lease;
  switch (pool_->Take(
      context->deadline(), [context] { return context->IsCancelled(); }, &lease)) {
    case ExtractorPool::Acquire::kOk:
      break;
    case ExtractorPool::Acquire::kQueueFull:
      return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                          "server busy: all " + std::to_string(pool_->workers()) +
                              " workers and the wait queue are full; retry with backoff");
    case ExtractorPool::Acquire::kDeadline:
      if (context->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled");
      return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                          "deadline expired while waiting for a worker");
    case ExtractorPool::Acquire::kShutdown:
      return grpc::Status(grpc::StatusCode::UNAVAILABLE, "server is shutting down");
  }
  if (DeadlinePassed(context)) {
    return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                        "deadline expired before the window was analysed");
  }

  // 4. The speed, when not given (engine/dsp/speed_estimate.h); then the features and the
  // nearest signature (engine/match/diagnoser.h).
  if (estimate_speed) {
    SpeedEstimate speed;
    if (Status s = EstimateShaftSpeed(view.samples, view.num_samples, view.sample_rate_hz,
                                      view.shaft_speed_rpm, matcher->build().bearing(),
                                      SpeedEstimateOptions(), &speed);
        !s.ok()) {
      return ToGrpcStatus(s);
    }
    view.shaft_speed_rpm = speed.shaft_speed_rpm;
    response->set_estimated_shaft_speed_rpm(speed.shaft_speed_rpm);
    response->set_speed_estimate_confidence(speed.confidence);
  }
  DiagnoseQuery query;
  query.sample_rate_hz = view.sample_rate_hz;
  query.shaft_speed_rpm = view.shaft_speed_rpm;
  query.mode = request.match_mode() == pb::MATCH_MODE_INDICES ? MatchMode::kPaper
                                                              : MatchMode::kIndicesAndEnvelope;
  query.baseline = asset.get();
  Diagnosis diagnosis;
  if (Status s = Diagnoser(matcher).Diagnose(view.samples, view.num_samples, query, lease.get(),
                                             &diagnosis);
      !s.ok()) {
    return ToGrpcStatus(s);
  }
  // The evidence is read from the worker's buffers, so before the worker goes back.
  if (request.include_evidence()) {
    if (Status s = FillEvidence(*lease.get(), diagnosis, response); !s.ok()) {
      return ToGrpcStatus(s);
    }
  }
  lease = ExtractorPool::Lease();
  FillDiagnoseResponse(diagnosis, response);
  if (asset != nullptr) {
    response->set_asset_baseline_id(asset->asset_id);
    if (history_ != nullptr) {
      history_->Append(HistoryEntryFor(asset->asset_id, diagnosis, view.samples, view.num_samples,
                                       matcher->build().version()));
    }
  }
  response->set_processing_ms(MsSince(start));
  metrics_->RecordAnswer({.bearing = matcher->build().bearing().designation,
                          .location = std::string(LocationToString(diagnosis.match.location)),
                          .range_code = diagnosis.match.range_code,
                          .fit_ratio = diagnosis.match.fit_ratio,
                          .wideband_analysed = diagnosis.features.wideband.analysed(),
                          .lines_from_wideband = diagnosis.match.lines_from_wideband,
                          .basis = DecisionBasisToString(diagnosis.match.basis)});
  return grpc::Status::OK;
}

grpc::Status DiagnosisService::Diagnose(grpc::ServerContext* context,
                                        const pb::DiagnoseRequest* request,
                                        pb::DiagnoseResponse* response) {
  if (grpc::Status auth = Authorize(context, "Diagnose"); !auth.ok()) return auth;
  InFlight in_flight(metrics_);
  const Clock::time_point start = Clock::now();
  grpc::Status status = DiagnoseOne(context, *request, response);
  const double ms = MsSince(start);
  metrics_->Record("Diagnose", GrpcCodeName(status.error_code()), ms / 1000.0);
  LogRpc("Diagnose", context, status, ms, response->database_version(),
         request->window().asset_id().empty()
             ? ""
             : " asset=\"" + LogSafe(request->window().asset_id()) + "\"");
  if (!status.ok()) response->Clear();
  return status;
}

grpc::ServerBidiReactor<pb::DiagnoseRequest, pb::DiagnoseResponse>*
DiagnosisService::DiagnoseStream(grpc::CallbackServerContext* context) {
  return streams_->Open(context);
}

void FillBuildStatus(const BuildInfo& info, pb::DatabaseStatus* out) {
  out->set_version(info.version);
  out->set_bearing(info.bearing.designation);
  out->set_rows(info.row_count);
  out->set_active(info.active);
  out->set_simulator_version(info.simulator_version);
  out->set_description(info.description);
  out->set_spec_json(info.spec_json);
  out->set_calibration_json(info.calibration_json);
  out->set_rows_checksum(info.rows_checksum);
  BearingToProto(info.bearing, out->mutable_bearing_geometry());
  google::protobuf::Timestamp ts;
  if (google::protobuf::util::TimeUtil::FromString(info.created_utc, &ts)) {
    *out->mutable_created() = ts;
  }
  switch (info.state) {
    case BuildState::kBuilding:
      out->set_state(pb::DATABASE_STATE_BUILDING);
      break;
    case BuildState::kComplete:
      out->set_state(pb::DATABASE_STATE_READY);
      break;
    case BuildState::kFailed:
    case BuildState::kCancelled:
      out->set_state(pb::DATABASE_STATE_FAILED);
      out->set_error(info.error);
      break;
  }
}

Status DiagnosisService::FillStatus(const BuildInfo& info, pb::DatabaseStatus* out) {
  FillBuildStatus(info, out);
  // Loaded in memory? Then per-condition row counts come from the loaded build.
  std::shared_ptr<const Matcher> loaded;
  if (info.active && registry_->Active(info.bearing.designation, &loaded).ok() &&
      loaded->build().version() == info.version) {
    out->set_state(pb::DATABASE_STATE_LOADED);
    for (const ConditionRows& c : loaded->build().conditions()) {
      pb::Condition* pc = out->add_conditions();
      pc->set_shaft_speed_rpm(c.condition.shaft_speed_rpm);
      pc->set_radial_load_n(c.condition.radial_load_n);
      pc->set_rows(static_cast<int64_t>(c.size()));
    }
    return Status::Ok();
  }
  std::vector<ConditionInfo> conditions;
  BDX_RETURN_IF_ERROR(registry_->database()->ListConditions(info.id, &conditions));
  for (const ConditionInfo& c : conditions) {
    pb::Condition* pc = out->add_conditions();
    pc->set_shaft_speed_rpm(c.shaft_speed_rpm);
    pc->set_radial_load_n(c.radial_load_n);
    pc->set_rows(c.row_count);  // committed rows: they add up to the build's total
  }
  return Status::Ok();
}

grpc::Status DiagnosisService::ListDatabases(grpc::ServerContext* context,
                                             const pb::ListDatabasesRequest* request,
                                             pb::ListDatabasesResponse* response) {
  if (grpc::Status auth = Authorize(context, "ListDatabases"); !auth.ok()) return auth;
  InFlight in_flight(metrics_);
  const Clock::time_point start = Clock::now();
  std::vector<BuildInfo> builds;
  Status s = registry_->database()->ListBuilds(&builds);
  for (size_t i = 0; s.ok() && i < builds.size(); ++i) {
    s = FillStatus(builds[i], response->add_databases());
  }
  grpc::Status status = ToGrpcStatus(s);
  if (!status.ok()) response->Clear();
  metrics_->Record("ListDatabases", GrpcCodeName(status.error_code()), MsSince(start) / 1000.0);
  LogRpc("ListDatabases", context, status, MsSince(start), "");
  return status;
}

grpc::Status DiagnosisService::GetDatabaseStatus(grpc::ServerContext* context,
                                                 const pb::GetDatabaseStatusRequest* request,
                                                 pb::DatabaseStatus* response) {
  if (grpc::Status auth = Authorize(context, "GetDatabaseStatus"); !auth.ok()) return auth;
  InFlight in_flight(metrics_);
  const Clock::time_point start = Clock::now();
  BuildInfo info;
  Status s;
  if (request->version().empty()) {
    s = registry_->database()->GetActiveBuild("", &info);
  } else {
    s = registry_->database()->GetBuildByVersion(request->version(), &info);
    if (s.code() == Status::Code::kNotFound) {
      s = Status::NotFound("version '" + request->version() + "' is unknown: " + s.message());
    }
  }
  if (s.ok()) s = FillStatus(info, response);
  grpc::Status status = ToGrpcStatus(s);
  if (!status.ok()) response->Clear();
  metrics_->Record("GetDatabaseStatus", GrpcCodeName(status.error_code()), MsSince(start) / 1000.0);
  LogRpc("GetDatabaseStatus", context, status, MsSince(start), response->version());
  return status;
}

}  // namespace bdx
