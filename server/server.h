// diagd assembled: database registry, worker pool, services, health, reflection, metrics.
// diagd_main.cc adds flags, logging and signals around it; tests may embed it directly.
#ifndef BEARINGDX_SERVER_SERVER_H_
#define BEARINGDX_SERVER_SERVER_H_

#include <grpcpp/grpcpp.h>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/core/status.h"
#include "server/metrics.h"
#include "server/options.h"

namespace prometheus {
class Exposer;
}

namespace bdx {

class DatabaseRegistry;
class ExtractorPool;
class DiagnosisService;
class DatabaseAdminService;
class JobManager;
class AssetCatalog;
class AssetHistoryWriter;
class AssetService;

// The project version, e.g. "0.1.0".
const char* DiagdVersion();

class DiagServer {
 public:
  DiagServer();
  ~DiagServer();

  // Creates --db from --default-db when missing, opens it, loads the active builds, starts
  // serving, then resumes the regeneration jobs a previous process left running. Health is SERVING
  // only when a build is loaded. Errors name the flag at fault.
  Status Start(const ServerOptions& options);
  // The bound gRPC port (useful with port 0).
  int port() const { return port_; }

  // Reloads the active builds from the file (SIGHUP, and a regeneration job that activated its
  // build); health follows. Requests in flight finish on the matcher they began with.
  Status Reload();

  // Health NOT_SERVING, stop accepting RPCs, give in-flight work `grace_s` to finish, then
  // cancel what is left. Safe to call twice.
  void Shutdown(double grace_s);

 private:
  void UpdateHealthAndMetrics();
  // What a metrics scrape reads: the pool, the streams and the jobs (ServerMetrics::Sample).
  void SampleRuntime(int max_queue, int max_streams, ServerMetrics::Runtime* rt);
  // The versions of the loaded active builds, sorted.
  std::vector<std::string> ActiveVersions() const;
  // --reload-interval-s: reloads when the file's active builds change, until Shutdown.
  void PollActiveBuilds(double period_s);

  std::unique_ptr<ServerMetrics> metrics_;
  std::unique_ptr<prometheus::Exposer> exposer_;
  std::unique_ptr<DatabaseRegistry> registry_;
  std::unique_ptr<ExtractorPool> pool_;
  std::unique_ptr<DiagnosisService> diagnosis_;
  std::unique_ptr<JobManager> jobs_;
  std::unique_ptr<DatabaseAdminService> admin_;
  std::unique_ptr<AssetCatalog> assets_;
  std::unique_ptr<AssetHistoryWriter> asset_history_;
  std::unique_ptr<AssetService> asset_service_;
  std::mutex reload_mu_;  // Reload from SIGHUP and from a finished job
  std::unique_ptr<grpc::Server> server_;
  std::thread poller_;
  std::mutex poll_mu_;
  std::condition_variable poll_cv_;
  bool poll_stop_ = false;
  int port_ = 0;
  bool shut_down_ = false;
};

}  // namespace bdx

#endif  // BEARINGDX_SERVER_SERVER_H_
