#include "server/asset_catalog.h"

#include <utility>

namespace bdx {

Status AssetCatalog::Find(const std::string& asset_id, std::shared_ptr<const AssetBaseline>* out) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (auto it = cache_.find(asset_id); it != cache_.end()) {
      *out = it->second;
      return Status::Ok();
    }
  }
  auto baseline = std::make_shared<AssetBaseline>();
  BDX_RETURN_IF_ERROR(db_->GetAsset(asset_id, baseline.get()));
  std::lock_guard<std::mutex> lock(mu_);
  *out = cache_.emplace(asset_id, std::move(baseline)).first->second;
  return Status::Ok();
}

Status AssetCatalog::Register(const AssetBaseline& baseline,
                              std::shared_ptr<const AssetBaseline>* out) {
  BDX_RETURN_IF_ERROR(db_->RegisterAsset(baseline));
  return Find(baseline.asset_id, out);
}

}  // namespace bdx
