// Prometheus metrics of diagd (prometheus-cpp), served on --metrics-listen at /metrics.
#ifndef BEARINGDX_SERVER_METRICS_H_
#define BEARINGDX_SERVER_METRICS_H_

#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <memory>
#include <string>
#include <vector>

namespace bdx {

class ServerMetrics {
 public:
  ServerMetrics();

  // One finished RPC (or one window of a stream): method, gRPC code name, latency.
  void Record(const std::string& method, const std::string& code, double latency_s);
  void InFlightAdd(double delta) { in_flight_->Increment(delta); }

  // Replaces the per-build gauges with the loaded active builds.
  struct LoadedBuild {
    std::string version;
    std::string bearing;
    double rows = 0;
  };
  void SetDatabases(const std::vector<LoadedBuild>& builds);

  std::shared_ptr<prometheus::Registry> registry() const { return registry_; }

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>* requests_;
  prometheus::Family<prometheus::Histogram>* latency_;
  prometheus::Gauge* in_flight_;
  prometheus::Family<prometheus::Gauge>* db_info_;
  prometheus::Family<prometheus::Gauge>* db_rows_;
  std::vector<prometheus::Gauge*> info_gauges_;  // current children of db_info_
  std::vector<prometheus::Gauge*> rows_gauges_;  // current children of db_rows_
};

}  // namespace bdx

#endif  // BEARINGDX_SERVER_METRICS_H_
