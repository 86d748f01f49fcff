#include "server/metrics.h"

#include <mutex>

namespace bdx {
namespace {
std::mutex g_db_gauges_mu;  // SetDatabases may race with itself on concurrent reloads
}  // namespace

ServerMetrics::ServerMetrics() : registry_(std::make_shared<prometheus::Registry>()) {
  requests_ = &prometheus::BuildCounter()
                   .Name("bearingdx_rpc_requests_total")
                   .Help("Finished RPCs (stream windows counted one each) by method and code")
                   .Register(*registry_);
  latency_ = &prometheus::BuildHistogram()
                  .Name("bearingdx_rpc_latency_seconds")
                  .Help("Server-side latency of an RPC (or stream window), seconds")
                  .Register(*registry_);
  in_flight_ = &prometheus::BuildGauge()
                    .Name("bearingdx_rpc_in_flight")
                    .Help("RPCs being served now")
                    .Register(*registry_)
                    .Add({});
  db_info_ = &prometheus::BuildGauge()
                  .Name("bearingdx_database_active")
                  .Help("1 for each loaded active database build")
                  .Register(*registry_);
  db_rows_ = &prometheus::BuildGauge()
                  .Name("bearingdx_database_rows")
                  .Help("Rows (signatures) of each loaded active database build")
                  .Register(*registry_);
}

void ServerMetrics::Record(const std::string& method, const std::string& code, double latency_s) {
  requests_->Add({{"method", method}, {"code", code}}).Increment();
  static const prometheus::Histogram::BucketBoundaries kBuckets = {
      0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10};
  latency_->Add({{"method", method}}, kBuckets).Observe(latency_s);
}

void ServerMetrics::SetDatabases(const std::vector<LoadedBuild>& builds) {
  std::lock_guard<std::mutex> lock(g_db_gauges_mu);
  for (prometheus::Gauge* g : info_gauges_) db_info_->Remove(g);
  for (prometheus::Gauge* g : rows_gauges_) db_rows_->Remove(g);
  info_gauges_.clear();
  rows_gauges_.clear();
  for (const LoadedBuild& b : builds) {
    prometheus::Gauge& info = db_info_->Add({{"version", b.version}, {"bearing", b.bearing}});
    info.Set(1);
    prometheus::Gauge& rows = db_rows_->Add({{"version", b.version}, {"bearing", b.bearing}});
    rows.Set(b.rows);
    info_gauges_.push_back(&info);
    rows_gauges_.push_back(&rows);
  }
}

}  // namespace bdx
