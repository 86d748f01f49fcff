// Prometheus metrics of diagd (prometheus-cpp), served on --metrics-listen at /metrics.
//
// Recorded as they happen: RPCs by method and code with their latency (Diagnosis and
// DatabaseAdmin alike), answers by bearing, location and range code, the loaded builds.
// Sampled at each scrape (SetSampler): the extractor pool's busy workers and queue, the open
// DiagnoseStreams, and the regeneration jobs of the database (count per state; rows done and
// planned for each job that has not ended, label job_id: Prometheus owns "job"). The README's
// "Deployment and monitoring" lists them; deploy/prometheus-alerts.yml alerts on them.
#ifndef BEARINGDX_SERVER_METRICS_H_
#define BEARINGDX_SERVER_METRICS_H_

#include <prometheus/collectable.h>
#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace bdx {

// Milliseconds from `start` to now on the steady clock: the latency every RPC records.
inline double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

class ServerMetrics {
 public:
  // `diagd_version` labels bearingdx_diagd_info.
  explicit ServerMetrics(const std::string& diagd_version = "");
  ~ServerMetrics();

  // One finished RPC (or one window of a stream): method, gRPC code name, latency in seconds.
  void Record(const std::string& method, const std::string& code, double latency_s);
  void InFlightAdd(double delta) { in_flight_->Increment(delta); }

  // One answered window.
  struct Answer {
    std::string bearing;   // designation
    std::string location;  // engine spelling: none, inner, outer, ball
    int range_code = 0;    // 0 for none
    // For a fault answer (engine/match/matcher.h step 4d); NaN: not measured, not observed.
    double fit_ratio = std::nan("");
    // A window recorded fast was also searched above the analysis band (engine/dsp/wideband.h),
    // and lines_from_wideband when the rules read those lines.
    bool wideband_analysed = false;
    bool lines_from_wideband = false;
    // What decided it (DecisionBasisToString: signature, envelope_line, no_defect_evidence,
    // impulses_without_race_line, impacts_every_second_turn).
    std::string basis = "signature";
  };
  void RecordAnswer(const Answer& a);

  // Replaces the per-build gauges with the loaded active builds.
  struct LoadedBuild {
    std::string version;
    std::string bearing;
    double rows = 0;
  };
  void SetDatabases(const std::vector<LoadedBuild>& builds);

  // What a scrape reads from the running server.
  struct Job {
    std::string id;       // job id
    std::string version;  // the build it writes; empty until created
    std::string state;    // queued, running, succeeded, failed, cancelled
    double rows_done = 0;
    double rows_planned = 0;
  };
  struct Runtime {
    int workers = 0;         // extractor-pool workers (--threads)
    int busy_workers = 0;    // workers analysing a window now
    int queue_depth = 0;     // requests waiting for a worker
    int queue_capacity = 0;  // most that may wait (--max-queue)
    int open_streams = 0;    // DiagnoseStreams open now
    int max_streams = 0;     // most that may be open (--max-streams)
    // false: no job list (a read-only replica runs no jobs and exports no job gauges, or the
    // list could not be read: the job gauges keep their last values).
    bool jobs_known = false;
    std::vector<Job> jobs;  // every job in the database, any state
  };
  // Called (under a lock, on the scraping thread) before each scrape renders; nullptr stops
  // sampling (the server clears it before its parts are destroyed).
  void SetSampler(std::function<void(Runtime*)> sampler);

  // What the Exposer serves: samples, then collects the registry.
  std::shared_ptr<prometheus::Collectable> collectable() const { return collectable_; }
  std::shared_ptr<prometheus::Registry> registry() const { return registry_; }

  // Runs the sampler once and updates the sampled gauges (the collectable calls it).
  void Sample();

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  std::shared_ptr<prometheus::Collectable> collectable_;
  prometheus::Family<prometheus::Counter>* requests_;
  prometheus::Family<prometheus::Histogram>* latency_;
  prometheus::Gauge* in_flight_;
  prometheus::Family<prometheus::Counter>* answers_;
  prometheus::Family<prometheus::Histogram>* fit_ratio_;
  prometheus::Family<prometheus::Counter>* wideband_;
  prometheus::Family<prometheus::Counter>* basis_;
  prometheus::Family<prometheus::Gauge>* db_info_;
  prometheus::Family<prometheus::Gauge>* db_rows_;
  std::vector<prometheus::Gauge*> info_gauges_;  // current children of db_info_
  std::vector<prometheus::Gauge*> rows_gauges_;  // current children of db_rows_

  std::mutex sample_mu_;  // the sampler and every sampled gauge below
  std::function<void(Runtime*)> sampler_;
  prometheus::Gauge* workers_;
  prometheus::Gauge* busy_workers_;
  prometheus::Gauge* queue_depth_;
  prometheus::Gauge* queue_capacity_;
  prometheus::Gauge* open_streams_;
  prometheus::Gauge* max_streams_;
  prometheus::Family<prometheus::Gauge>* jobs_by_state_;
  prometheus::Family<prometheus::Gauge>* job_rows_done_;
  prometheus::Family<prometheus::Gauge>* job_rows_planned_;
  prometheus::Family<prometheus::Gauge>* job_progress_;
  // Current per-job children of the three families above, with their family.
  std::vector<std::pair<prometheus::Family<prometheus::Gauge>*, prometheus::Gauge*>> job_gauges_;
};

// Counts one call in the in-flight gauge for its lifetime.
class InFlight {
 public:
  explicit InFlight(ServerMetrics* m) : m_(m) { m_->InFlightAdd(1); }
  ~InFlight() { m_->InFlightAdd(-1); }
  InFlight(const InFlight&) = delete;
  InFlight& operator=(const InFlight&) = delete;

 private:
  ServerMetrics* m_;
};

}  // namespace bdx

#endif  // BEARINGDX_SERVER_METRICS_H_
