#include "server/metrics.h"

#include <prometheus/metric_family.h>

#include <cmath>
#include <mutex>

namespace bdx {
namespace {

std::mutex g_db_gauges_mu;  // SetDatabases may race with itself on concurrent reloads

// Every job state, so that a state with no job reads 0 rather than vanishing (once a job
// manager has been sampled: replicas export none).
constexpr const char* kJobStates[] = {"queued", "running", "succeeded", "failed", "cancelled"};

// The registry, sampled first: what the Exposer scrapes.
class SampledCollectable : public prometheus::Collectable {
 public:
  explicit SampledCollectable(ServerMetrics* metrics) : metrics_(metrics) {}
  std::vector<prometheus::MetricFamily> Collect() const override {
    metrics_->Sample();
    return metrics_->registry()->Collect();
  }

 private:
  ServerMetrics* metrics_;
};

prometheus::Gauge* PlainGauge(prometheus::Registry& r, const std::string& name,
                              const std::string& help) {
  return &prometheus::BuildGauge().Name(name).Help(help).Register(r).Add({});
}

}  // namespace

ServerMetrics::ServerMetrics(const std::string& diagd_version)
    : registry_(std::make_shared<prometheus::Registry>()) {
  collectable_ = std::make_shared<SampledCollectable>(this);
  requests_ = &prometheus::BuildCounter()
                   .Name("bearingdx_rpc_requests_total")
                   .Help("Finished RPCs (stream windows counted one each) by method and code")
                   .Register(*registry_);
  latency_ = &prometheus::BuildHistogram()
                  .Name("bearingdx_rpc_latency_seconds")
                  .Help("Server-side latency of an RPC (or stream window), seconds")
                  .Register(*registry_);
  in_flight_ = PlainGauge(*registry_, "bearingdx_rpc_in_flight", "RPCs being served now");
  answers_ = &prometheus::BuildCounter()
                  .Name("bearingdx_diagnoses_total")
                  .Help(
                      "Answered windows (Diagnose and DiagnoseStream) by bearing, location "
                      "(none, inner, outer, ball) and defect-range code")
                  .Register(*registry_);
  wideband_ = &prometheus::BuildCounter()
                   .Name("bearingdx_wideband_windows_total")
                   .Help(
                       "Answered windows recorded at 18 kHz or more, also searched for envelope "
                       "lines above the 12 kHz analysis band, by bearing and whether the rules "
                       "read those lines (lines_read: they were the stronger)")
                   .Register(*registry_);
  basis_ = &prometheus::BuildCounter()
                .Name("bearingdx_decision_basis_total")
                .Help(
                    "Answered windows by bearing and what decided them (signature, envelope_line, "
                    "no_defect_evidence, impulses_without_race_line, impacts_every_second_turn: a "
                    "looseness)")
                .Register(*registry_);
  fit_ratio_ = &prometheus::BuildHistogram()
                    .Name("bearingdx_fit_ratio")
                    .Help(
                        "Fault answers' distance to their nearest signature over the model's own "
                        "scatter, by bearing: above 1 the database's model does not describe the "
                        "machine and the size is not determined")
                    .Register(*registry_);
  db_info_ = &prometheus::BuildGauge()
                  .Name("bearingdx_database_active")
                  .Help("1 for each loaded active database build")
                  .Register(*registry_);
  db_rows_ = &prometheus::BuildGauge()
                  .Name("bearingdx_database_rows")
                  .Help("Rows (signatures) of each loaded active database build")
                  .Register(*registry_);
  prometheus::BuildGauge()
      .Name("bearingdx_diagd_info")
      .Help("1, labelled with the diagd version")
      .Register(*registry_)
      .Add({{"version", diagd_version}})
      .Set(1);
  workers_ = PlainGauge(*registry_, "bearingdx_extractor_workers",
                        "Workers analysing windows (--threads)");
  busy_workers_ = PlainGauge(*registry_, "bearingdx_extractor_busy_workers",
                             "Workers analysing a window at the scrape");
  queue_depth_ = PlainGauge(*registry_, "bearingdx_extractor_queue_depth",
                            "Requests waiting for a free worker at the scrape");
  queue_capacity_ = PlainGauge(*registry_, "bearingdx_extractor_queue_capacity",
                               "Requests that may wait for a worker (--max-queue); one more is "
                               "RESOURCE_EXHAUSTED");
  open_streams_ = PlainGauge(*registry_, "bearingdx_diagnose_streams_open",
                             "DiagnoseStreams open at the scrape");
  max_streams_ = PlainGauge(*registry_, "bearingdx_diagnose_streams_max",
                            "DiagnoseStreams that may be open at once (--max-streams)");
  jobs_by_state_ =
      &prometheus::BuildGauge()
           .Name("bearingdx_regeneration_jobs")
           .Help("Regeneration jobs in the database by state (the writer; replicas run none)")
           .Register(*registry_);
  job_rows_done_ = &prometheus::BuildGauge()
                        .Name("bearingdx_regeneration_job_rows_done")
                        .Help("Rows written so far by each queued or running regeneration job")
                        .Register(*registry_);
  job_rows_planned_ = &prometheus::BuildGauge()
                           .Name("bearingdx_regeneration_job_rows_planned")
                           .Help("Rows each queued or running regeneration job will write")
                           .Register(*registry_);
  job_progress_ = &prometheus::BuildGauge()
                       .Name("bearingdx_regeneration_job_progress_ratio")
                       .Help("Rows done / rows planned (0..1) of each queued or running job")
                       .Register(*registry_);
}

ServerMetrics::~ServerMetrics() = default;

void ServerMetrics::Record(const std::string& method, const std::string& code, double latency_s) {
  requests_->Add({{"method", method}, {"code", code}}).Increment();
  static const prometheus::Histogram::BucketBoundaries kBuckets = {
      0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10};
  latency_->Add({{"method", method}}, kBuckets).Observe(latency_s);
}

void ServerMetrics::RecordAnswer(const Answer& a) {
  answers_
      ->Add({{"bearing", a.bearing},
             {"location", a.location},
             {"range_code", std::to_string(a.range_code)}})
      .Increment();
  basis_->Add({{"bearing", a.bearing}, {"basis", a.basis}}).Increment();
  if (a.wideband_analysed) {
    wideband_
        ->Add({{"bearing", a.bearing}, {"lines_read", a.lines_from_wideband ? "true" : "false"}})
        .Increment();
  }
  if (a.location != "none" && std::isfinite(a.fit_ratio)) {
    static const prometheus::Histogram::BucketBoundaries kBuckets = {0.5, 1, 1.5, 2, 3, 5, 10};
    fit_ratio_->Add({{"bearing", a.bearing}}, kBuckets).Observe(a.fit_ratio);
  }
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

void ServerMetrics::SetSampler(std::function<void(Runtime*)> sampler) {
  std::lock_guard<std::mutex> lock(sample_mu_);
  sampler_ = std::move(sampler);
}

void ServerMetrics::Sample() {
  std::lock_guard<std::mutex> lock(sample_mu_);
  if (!sampler_) return;
  Runtime rt;
  sampler_(&rt);
  workers_->Set(rt.workers);
  busy_workers_->Set(rt.busy_workers);
  queue_depth_->Set(rt.queue_depth);
  queue_capacity_->Set(rt.queue_capacity);
  open_streams_->Set(rt.open_streams);
  max_streams_->Set(rt.max_streams);
  if (!rt.jobs_known) return;
  for (const char* state : kJobStates) {
    double n = 0;
    for (const Job& j : rt.jobs) n += j.state == state ? 1 : 0;
    jobs_by_state_->Add({{"state", state}}).Set(n);
  }
  for (const auto& [family, gauge] : job_gauges_) family->Remove(gauge);
  job_gauges_.clear();
  for (const Job& j : rt.jobs) {
    if (j.state != "queued" && j.state != "running") continue;
    const prometheus::Labels labels = {{"job_id", j.id}, {"version", j.version}};
    prometheus::Gauge& done = job_rows_done_->Add(labels);
    prometheus::Gauge& planned = job_rows_planned_->Add(labels);
    prometheus::Gauge& progress = job_progress_->Add(labels);
    done.Set(j.rows_done);
    planned.Set(j.rows_planned);
    progress.Set(j.rows_planned > 0 ? j.rows_done / j.rows_planned : 0);
    job_gauges_.push_back({job_rows_done_, &done});
    job_gauges_.push_back({job_rows_planned_, &planned});
    job_gauges_.push_back({job_progress_, &progress});
  }
}

}  // namespace bdx
