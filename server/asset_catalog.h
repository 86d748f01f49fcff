// The server's view of the registered assets: their baselines, read from the database on
// first use and kept (a baseline never changes once registered), shared by every request as
// std::shared_ptr<const AssetBaseline>.
#ifndef BEARINGDX_SERVER_ASSET_CATALOG_H_
#define BEARINGDX_SERVER_ASSET_CATALOG_H_

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "engine/core/asset_baseline.h"
#include "engine/core/status.h"
#include "engine/store/database.h"

namespace bdx {

class AssetCatalog {
 public:
  // `db` is not owned and must outlive the catalog.
  explicit AssetCatalog(Database* db) : db_(db) {}

  // The asset's baseline. NotFound naming the id when it is not registered (looked up in the
  // database each time, so an asset registered through another server is found).
  Status Find(const std::string& asset_id, std::shared_ptr<const AssetBaseline>* out);
  // Stores the baseline (Database::RegisterAsset) and returns it as stored.
  Status Register(const AssetBaseline& baseline, std::shared_ptr<const AssetBaseline>* out);

  Database* database() const { return db_; }

 private:
  Database* db_;
  std::mutex mu_;  // guards cache_
  std::map<std::string, std::shared_ptr<const AssetBaseline>> cache_;
};

}  // namespace bdx

#endif  // BEARINGDX_SERVER_ASSET_CATALOG_H_
