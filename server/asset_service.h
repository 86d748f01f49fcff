// bearingdx.v1.Assets on gRPC's synchronous API: register an asset's healthy baseline
// (server/asset_registration.h), read baselines and each asset's diagnosis history.
//
// Access: RegisterAsset writes, so it is guarded like DatabaseAdmin (server/auth.h: open
// without tokens, the admin token otherwise, refused when only a read token is configured);
// the reads admit what Diagnosis admits. On a read-only replica RegisterAsset is
// FAILED_PRECONDITION (and its history writes fail, counted as dropped).
#ifndef BEARINGDX_SERVER_ASSET_SERVICE_H_
#define BEARINGDX_SERVER_ASSET_SERVICE_H_

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "bearingdx/v1/assets.grpc.pb.h"
#include "engine/match/baseline_rule.h"
#include "server/asset_catalog.h"
#include "server/asset_history_writer.h"
#include "server/auth.h"
#include "server/database_registry.h"
#include "server/extractor_pool.h"
#include "server/metrics.h"
#include "server/validation.h"

namespace bdx {

struct AssetServiceOptions {
  // Limits of each baseline window: those of Diagnose's windows.
  WindowLimits limits;
  // How the baseline's distributions become thresholds.
  BaselineRuleOptions rule;
  // Who may register (server/auth.h) and, with kToken, the admin token.
  AdminAccess admin_access = AdminAccess::kOpen;
  std::string admin_token;
  // Tokens that admit the reads (Diagnosis's); none: open.
  std::vector<std::string> read_tokens;
  // A replica serving a file it never writes: RegisterAsset is refused.
  bool read_only = false;
  bool IsValid(std::string* error) const;
};

class AssetService final : public bearingdx::v1::Assets::Service {
 public:
  // None of the pointers is owned; all must outlive the service.
  AssetService(AssetCatalog* catalog, AssetHistoryWriter* history, DatabaseRegistry* registry,
               ExtractorPool* pool, ServerMetrics* metrics, AssetServiceOptions options);

  grpc::Status RegisterAsset(grpc::ServerContext* context,
                             const bearingdx::v1::RegisterAssetRequest* request,
                             bearingdx::v1::Asset* response) override;
  grpc::Status GetAsset(grpc::ServerContext* context, const bearingdx::v1::GetAssetRequest* request,
                        bearingdx::v1::Asset* response) override;
  grpc::Status ListAssets(grpc::ServerContext* context,
                          const bearingdx::v1::ListAssetsRequest* request,
                          bearingdx::v1::ListAssetsResponse* response) override;
  // Waits for the history's pending writes first, so an answer just given is listed.
  grpc::Status GetAssetHistory(grpc::ServerContext* context,
                               const bearingdx::v1::GetAssetHistoryRequest* request,
                               bearingdx::v1::AssetHistory* response) override;

 private:
  grpc::Status AuthorizeRegister(const grpc::ServerContext* context) const;
  grpc::Status Register(const grpc::ServerContext* context,
                        const bearingdx::v1::RegisterAssetRequest& request,
                        std::shared_ptr<const AssetBaseline>* out);
  // Records and logs the call; returns `status`.
  grpc::Status Finish(const grpc::ServerContext* context, const char* method,
                      std::chrono::steady_clock::time_point start, const grpc::Status& status,
                      const std::string& asset_id);

  AssetCatalog* catalog_;
  AssetHistoryWriter* history_;
  DatabaseRegistry* registry_;
  ExtractorPool* pool_;
  ServerMetrics* metrics_;
  AssetServiceOptions options_;
};

// The baseline as the protos give it.
void AssetToProto(const AssetBaseline& baseline, bearingdx::v1::Asset* out);

}  // namespace bdx

#endif  // BEARINGDX_SERVER_ASSET_SERVICE_H_
