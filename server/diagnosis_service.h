// bearingdx.v1.Diagnosis on gRPC's synchronous API (DiagnoseStream on the callback API,
// server/diagnose_stream.h); DatabaseAdmin is server/database_admin_service.h.
//
// Per window: check the deadline → the asset's baseline when the window names one
// (server/asset_catalog.h) → validate every field (server/validation.h) → pick the
// build (the named database_version, else the active build of the window's bearing) → take a
// worker's FeatureExtractor from the bounded pool (RESOURCE_EXHAUSTED when the queue is full,
// DEADLINE_EXCEEDED when the deadline passes while waiting) → extract features → match.
#ifndef BEARINGDX_SERVER_DIAGNOSIS_SERVICE_H_
#define BEARINGDX_SERVER_DIAGNOSIS_SERVICE_H_

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "bearingdx/v1/database_admin.grpc.pb.h"
#include "bearingdx/v1/diagnosis.grpc.pb.h"
#include "engine/core/status.h"
#include "server/asset_catalog.h"
#include "server/asset_history_writer.h"
#include "server/auth.h"
#include "server/database_registry.h"
#include "server/diagnose_stream.h"
#include "server/extractor_pool.h"
#include "server/grpc_status.h"
#include "server/job_manager.h"
#include "server/metrics.h"
#include "server/validation.h"

namespace bdx {

struct DiagnosisServiceOptions {
  WindowLimits limits;
  // Bearer tokens that admit Diagnosis calls (the read token and, with it, the admin token);
  // none: Diagnosis is open.
  std::vector<std::string> tokens;
  // Open streams, their idle timeout, window rate and analysis threads.
  StreamHubOptions streams;
};

class DiagnosisService final : public bearingdx::v1::Diagnosis::WithCallbackMethod_DiagnoseStream<
                                   bearingdx::v1::Diagnosis::Service> {
 public:
  // None of the pointers is owned; all must outlive the service.
  DiagnosisService(DatabaseRegistry* registry, ExtractorPool* pool, ServerMetrics* metrics,
                   DiagnosisServiceOptions options);
  ~DiagnosisService() override;

  grpc::Status Diagnose(grpc::ServerContext* context, const bearingdx::v1::DiagnoseRequest* request,
                        bearingdx::v1::DiagnoseResponse* response) override;
  // Windows are answered in order, one response per request; a bad window's response carries
  // error_code/error_message and the stream goes on (server/diagnose_stream.h).
  grpc::ServerBidiReactor<bearingdx::v1::DiagnoseRequest, bearingdx::v1::DiagnoseResponse>*
  DiagnoseStream(grpc::CallbackServerContext* context) override;
  grpc::Status ListDatabases(grpc::ServerContext* context,
                             const bearingdx::v1::ListDatabasesRequest* request,
                             bearingdx::v1::ListDatabasesResponse* response) override;
  grpc::Status GetDatabaseStatus(grpc::ServerContext* context,
                                 const bearingdx::v1::GetDatabaseStatusRequest* request,
                                 bearingdx::v1::DatabaseStatus* response) override;
  // The bearings table (server/diagnosis_bearings.cc).
  grpc::Status ListBearings(grpc::ServerContext* context,
                            const bearingdx::v1::ListBearingsRequest* request,
                            bearingdx::v1::ListBearingsResponse* response) override;
  grpc::Status GetBearing(grpc::ServerContext* context,
                          const bearingdx::v1::GetBearingRequest* request,
                          bearingdx::v1::Bearing* response) override;

  // Diagnoses one window (shared by Diagnose and DiagnoseStream); the caller has checked the
  // token. The response's database_version is the build used (empty when none was reached).
  grpc::Status DiagnoseOne(grpc::ServerContextBase* context,
                           const bearingdx::v1::DiagnoseRequest& request,
                           bearingdx::v1::DiagnoseResponse* response);
  // The token check every method starts with; a refusal is recorded and logged here.
  grpc::Status Authorize(grpc::ServerContextBase* context, const char* method);
  // One log line per RPC: method, peer, status, latency, database version, `extra`. Every
  // client-supplied string in it is escaped (server/log_safe.h).
  static void LogRpc(const char* method, const grpc::ServerContextBase* context,
                     const grpc::Status& status, double latency_ms, const std::string& db_version,
                     const std::string& extra = "");
  ServerMetrics* metrics() const { return metrics_; }
  // Windows naming an asset_id are then analysed with its baseline (NOT_FOUND for an unknown
  // one) and appended to its history (`history` may be null: none kept). Without this call
  // an asset_id is only logged. Neither is owned; both must outlive the service. Call before
  // serving.
  void AttachAssets(AssetCatalog* catalog, AssetHistoryWriter* history) {
    assets_ = catalog;
    history_ = history;
  }
  // Streams open now.
  int open_streams() const { return streams_->open_streams(); }
  // Stops the stream threads; call after the gRPC server has ended every call.
  void Shutdown() { streams_->Shutdown(); }

 private:
  Status FillStatus(const BuildInfo& info, bearingdx::v1::DatabaseStatus* out);
  // The version of the loaded active build of a bearing; empty when none is loaded.
  std::string LoadedVersion(const std::string& designation) const;

  DatabaseRegistry* registry_;
  ExtractorPool* pool_;
  ServerMetrics* metrics_;
  DiagnosisServiceOptions options_;
  AssetCatalog* assets_ = nullptr;         // AttachAssets
  AssetHistoryWriter* history_ = nullptr;  // AttachAssets
  std::unique_ptr<StreamHub> streams_;
};

// The fields of a DatabaseStatus that the stored build gives (no per-condition rows).
void FillBuildStatus(const BuildInfo& info, bearingdx::v1::DatabaseStatus* out);
// A stored bearing as the RPCs return it, with its active build's version ("" when none).
void FillBearing(const BearingRecord& record, const std::string& active_version,
                 bearingdx::v1::Bearing* out);

}  // namespace bdx

#endif  // BEARINGDX_SERVER_DIAGNOSIS_SERVICE_H_
