// The metrics an operator alerts on, scraped over HTTP from a real diagd's --metrics-listen on
// loopback: answers by bearing, location and range code; the extractor pool's busy workers and
// queue depth; open DiagnoseStreams; regeneration jobs by state with their progress; diagd's
// version; DatabaseAdmin latency (measured, not 0). Every metric deploy/prometheus-alerts.yml
// uses is exposed, and `promtool check metrics` (when installed) accepts the exposition.
#include <arpa/inet.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bearingdx/v1/database_admin.grpc.pb.h"
#include "bearingdx/v1/diagnosis.grpc.pb.h"
#include "client/recording_diagnosis.h"
#include "engine/dsp/test_signals.h"
#include "tests/service_process.h"
#include "tests/service_test_db.h"

namespace bdx::testing {
namespace {

namespace pb = bearingdx::v1;

// GET http://127.0.0.1:port/metrics, the whole response ("" on failure).
std::string Scrape(int port) { return HttpGet(port, "/metrics"); }

// The value of one series ("name{labels}" as exposed), NaN when absent.
double Sample(const std::string& metrics, const std::string& series) {
  const size_t at = metrics.find("\n" + series + " ");
  return at == std::string::npos ? std::nan("") : std::stod(metrics.substr(at + series.size() + 2));
}

// Scrapes until `pred` holds (up to `timeout_s`); the last scrape.
std::string ScrapeUntil(int port, const std::function<bool(const std::string&)>& pred,
                        double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
  std::string m;
  do {
    m = Scrape(port);
    if (pred(m)) return m;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  } while (std::chrono::steady_clock::now() < deadline);
  return m;
}

// The exposition body of a scrape (after the HTTP headers).
std::string Body(const std::string& scrape) {
  const size_t at = scrape.find("\r\n\r\n");
  return at == std::string::npos ? "" : scrape.substr(at + 4);
}

// Every bearingdx_* name deploy/prometheus-alerts.yml uses.
std::set<std::string> AlertRuleMetrics() {
  std::ifstream in(BDX_DEPLOY_DIR "/prometheus-alerts.yml");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::set<std::string> names;
  const std::regex re("bearingdx_[a-z_]+");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator();
       ++it) {
    names.insert(it->str());
  }
  return names;
}

struct Server {
  TempDir dir;
  DiagdProcess diagd;
  int metrics_port = 0;
  std::shared_ptr<grpc::Channel> channel;

  void Start(const std::vector<std::string>& extra) {
    const std::string db = dir.File("test.db");
    ASSERT_TRUE(MakeTestDatabase(db).ok());
    metrics_port = FreeLoopbackPort();
    std::vector<std::string> args = {"--db", db, "--metrics-listen",
                                     "127.0.0.1:" + std::to_string(metrics_port)};
    args.insert(args.end(), extra.begin(), extra.end());
    std::string error;
    ASSERT_TRUE(diagd.Start(BDX_DIAGD_PATH, args, dir.path(), &error)) << error;
    channel = diagd.Connect();
    ASSERT_NE(channel, nullptr);
  }
};

TEST(MetricsAlerting, AnswersByBearingLocationAndRangeCodeAndTheServersCapacity) {
  Server s;
  ASSERT_NO_FATAL_FAILURE(s.Start({"--threads", "1", "--max-queue", "5", "--max-streams", "7"}));
  std::string m = Scrape(s.metrics_port);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(Sample(m, "bearingdx_extractor_workers"), 1) << m;
  EXPECT_EQ(Sample(m, "bearingdx_extractor_queue_capacity"), 5);
  EXPECT_EQ(Sample(m, "bearingdx_diagnose_streams_max"), 7);
  EXPECT_EQ(Sample(m, "bearingdx_diagnose_streams_open"), 0);
  EXPECT_EQ(Sample(m, "bearingdx_extractor_busy_workers"), 0);
  EXPECT_EQ(Sample(m, "bearingdx_extractor_queue_depth"), 0);
  EXPECT_EQ(Sample(m, "bearingdx_database_active{bearing=\"6205-2RS\",version=\"test-build-1\"}"),
            1);
  EXPECT_NE(m.find("\nbearingdx_diagd_info{version=\""), std::string::npos) << m;

  // Answers: each distinct (location, range code) the server gave is counted under its labels.
  auto stub = pb::Diagnosis::NewStub(s.channel);
  std::map<std::string, int> expected, bases;
  int fits = 0;  // fault answers with a fit ratio: each is one observation of bearingdx_fit_ratio
  const std::vector<std::pair<Location, double>> windows = {{Location::kInnerRace, 0.3},
                                                            {Location::kInnerRace, 0.3},
                                                            {Location::kOuterRace, 0.6},
                                                            {Location::kNone, 0}};
  for (size_t i = 0; i < windows.size(); ++i) {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    pb::DiagnoseResponse resp;
    grpc::Status st = stub->Diagnose(
        &ctx, SyntheticWindowRequest(windows[i].first, windows[i].second, 0.5, i + 1), &resp);
    ASSERT_TRUE(st.ok()) << st.error_message();
    ++expected["bearingdx_diagnoses_total{bearing=\"6205-2RS\",location=\"" +
               LocationName(resp.location()) + "\",range_code=\"" +
               std::to_string(resp.range_code()) + "\"}"];
    ++bases["bearingdx_decision_basis_total{basis=\"" + BasisName(resp.decision_basis()) +
            "\",bearing=\"6205-2RS\"}"];
    if (resp.location() != pb::LOCATION_NONE && resp.has_fit_ratio()) ++fits;
  }
  // A window recorded at 48 kHz whose impacts ring above the analysis band: counted as
  // searched there, with its lines read.
  {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    pb::DiagnoseRequest fast = RequestForSamples(FaultSignal(RingsAboveTheAnalysisBand()));
    fast.mutable_window()->set_sample_rate_hz(48000);
    pb::DiagnoseResponse resp;
    ASSERT_TRUE(stub->Diagnose(&ctx, fast, &resp).ok());
    ASSERT_TRUE(resp.lines_from_wideband());
    ++expected["bearingdx_diagnoses_total{bearing=\"6205-2RS\",location=\"" +
               LocationName(resp.location()) + "\",range_code=\"" +
               std::to_string(resp.range_code()) + "\"}"];
    ++bases["bearingdx_decision_basis_total{basis=\"" + BasisName(resp.decision_basis()) +
            "\",bearing=\"6205-2RS\"}"];
    if (resp.location() != pb::LOCATION_NONE && resp.has_fit_ratio()) ++fits;
  }
  // A rejected window is no answer.
  {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    pb::DiagnoseRequest bad = SyntheticWindowRequest(Location::kNone, 0, 0.5);
    bad.mutable_window()->set_sample_rate_hz(-1);
    pb::DiagnoseResponse resp;
    EXPECT_FALSE(stub->Diagnose(&ctx, bad, &resp).ok());
  }
  m = Scrape(s.metrics_port);
  int total = 0;
  for (const auto& [series, n] : expected) {
    EXPECT_EQ(Sample(m, series), n) << series << "\n" << m;
    total += n;
  }
  EXPECT_EQ(total, 5);
  int decided = 0;  // every answer is counted once under what decided it
  for (const auto& [series, n] : bases) {
    EXPECT_EQ(Sample(m, series), n) << series << "\n" << m;
    decided += n;
  }
  EXPECT_EQ(decided, 5);
  EXPECT_GE(bases.size(), 2u) << "a healthy window and a fault window are decided differently";
  EXPECT_EQ(Sample(m, "bearingdx_wideband_windows_total{bearing=\"6205-2RS\",lines_read=\"true\"}"),
            1)
      << m;
  EXPECT_EQ(m.find("bearingdx_wideband_windows_total{bearing=\"6205-2RS\",lines_read=\"false\"}"),
            std::string::npos)
      << "the 12 kHz windows were not searched there";
  EXPECT_GE(expected.size(), 2u) << "inner-race and healthy windows got one answer";
  size_t answer_series = 0;
  for (size_t at = m.find("\nbearingdx_diagnoses_total{"); at != std::string::npos;
       at = m.find("\nbearingdx_diagnoses_total{", at + 1)) {
    ++answer_series;
  }
  EXPECT_EQ(answer_series, expected.size()) << m;
  EXPECT_GE(fits, 1) << "the inner and outer windows are fault answers";
  EXPECT_EQ(Sample(m, "bearingdx_fit_ratio_count{bearing=\"6205-2RS\"}"), fits) << m;

  // Open streams: two idle DiagnoseStreams are counted while open.
  {
    grpc::ClientContext c1, c2;
    auto s1 = stub->DiagnoseStream(&c1);
    auto s2 = stub->DiagnoseStream(&c2);
    m = ScrapeUntil(
        s.metrics_port,
        [](const std::string& x) { return Sample(x, "bearingdx_diagnose_streams_open") == 2; }, 10);
    EXPECT_EQ(Sample(m, "bearingdx_diagnose_streams_open"), 2) << m;
    s1->WritesDone();
    s2->WritesDone();
    EXPECT_TRUE(s1->Finish().ok());
    EXPECT_TRUE(s2->Finish().ok());
  }
  m = ScrapeUntil(
      s.metrics_port,
      [](const std::string& x) { return Sample(x, "bearingdx_diagnose_streams_open") == 0; }, 10);
  EXPECT_EQ(Sample(m, "bearingdx_diagnose_streams_open"), 0);

  // One worker, six callers sending 10-s windows: a scrape sees the worker busy and callers
  // queued; when they are done, both are 0 again.
  std::atomic<bool> stop{false};
  std::vector<std::thread> callers;
  for (int c = 0; c < 6; ++c) {
    callers.emplace_back([&, c] {
      const pb::DiagnoseRequest req = SyntheticWindowRequest(Location::kBall, 0.4, 10, 100 + c);
      for (int k = 0; k < 4 && !stop; ++k) {
        grpc::ClientContext ctx;
        ctx.set_deadline(DeadlineIn(60));
        pb::DiagnoseResponse resp;
        stub->Diagnose(&ctx, req, &resp);
      }
    });
  }
  m = ScrapeUntil(
      s.metrics_port,
      [](const std::string& x) {
        return Sample(x, "bearingdx_extractor_busy_workers") == 1 &&
               Sample(x, "bearingdx_extractor_queue_depth") >= 1;
      },
      60);
  stop = true;
  EXPECT_EQ(Sample(m, "bearingdx_extractor_busy_workers"), 1) << m;
  EXPECT_GE(Sample(m, "bearingdx_extractor_queue_depth"), 1);
  EXPECT_LE(Sample(m, "bearingdx_extractor_queue_depth"), 5);
  for (std::thread& t : callers) t.join();
  m = Scrape(s.metrics_port);
  EXPECT_EQ(Sample(m, "bearingdx_extractor_busy_workers"), 0);
  EXPECT_EQ(Sample(m, "bearingdx_extractor_queue_depth"), 0);
}

// A regeneration job: counted as running with its planned rows and progress while it runs,
// as cancelled once cancelled (its per-job series gone); every admin call's latency measured.
TEST(MetricsAlerting, RegenerationJobStateProgressAndAdminLatency) {
  Server s;
  ASSERT_NO_FATAL_FAILURE(s.Start({"--workers", "1", "--job-batch-rows", "1"}));
  std::string m = Scrape(s.metrics_port);
  for (const char* state : {"queued", "running", "succeeded", "failed", "cancelled"}) {
    EXPECT_EQ(Sample(m, "bearingdx_regeneration_jobs{state=\"" + std::string(state) + "\"}"), 0)
        << state << "\n"
        << m;
  }
  {  // one answer, so that the per-call series exist too
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    pb::DiagnoseResponse resp;
    ASSERT_TRUE(pb::Diagnosis::NewStub(s.channel)
                    ->Diagnose(&ctx, SyntheticWindowRequest(Location::kInnerRace, 0.3, 0.5), &resp)
                    .ok());
  }
  auto admin = pb::DatabaseAdmin::NewStub(s.channel);
  // 1 healthy + 2 locations × 20 widths = 41 rows: far longer than the test watches.
  const pb::StartRegenerationRequest r = TinyRegenerationRequest("metrics-regen", 2.0);
  pb::Job job;
  {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    grpc::Status st = admin->StartRegeneration(&ctx, r, &job);
    ASSERT_TRUE(st.ok()) << st.error_message();
  }
  const std::string labels = "{job_id=\"" + job.id() + "\",version=\"metrics-regen\"}";
  // Running, with rows written (the first row committed: progress above 0).
  m = ScrapeUntil(
      s.metrics_port,
      [&](const std::string& x) {
        return Sample(x, "bearingdx_regeneration_job_rows_done" + labels) >= 1;
      },
      120);
  EXPECT_EQ(Sample(m, "bearingdx_regeneration_jobs{state=\"running\"}"), 1) << m;
  EXPECT_EQ(Sample(m, "bearingdx_regeneration_job_rows_planned" + labels), 41) << m;
  const double done = Sample(m, "bearingdx_regeneration_job_rows_done" + labels);
  EXPECT_GE(done, 1);
  EXPECT_LT(done, 41);
  EXPECT_NEAR(Sample(m, "bearingdx_regeneration_job_progress_ratio" + labels), done / 41, 1e-9);

  // With a job running every family is populated: each metric the shipped alert rules use is
  // exposed, and promtool's linter (naming: _total, units) accepts the whole exposition.
  const std::set<std::string> used = AlertRuleMetrics();
  EXPECT_GE(used.size(), 8u);
  for (const std::string& name : used) {
    EXPECT_TRUE(m.find("\n" + name + "{") != std::string::npos ||
                m.find("\n" + name + " ") != std::string::npos)
        << "deploy/prometheus-alerts.yml uses " << name << ", which diagd does not expose";
  }
  if (access("/usr/bin/promtool", X_OK) == 0) {
    std::ofstream(s.dir.File("metrics.txt")) << Body(m);
    CommandResult lint = RunCommand(
        "/bin/sh", {"-c", "/usr/bin/promtool check metrics < " + s.dir.File("metrics.txt")},
        s.dir.path());
    EXPECT_EQ(lint.exit_code, 0) << lint.out << lint.err;
  } else {
    std::cout << "promtool not installed (Debian package prometheus): exposition not linted\n";
  }

  {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    pb::CancelJobRequest req;
    req.set_id(job.id());
    ASSERT_TRUE(admin->CancelJob(&ctx, req, &job).ok());
  }
  m = ScrapeUntil(
      s.metrics_port,
      [](const std::string& x) {
        return Sample(x, "bearingdx_regeneration_jobs{state=\"cancelled\"}") == 1;
      },
      120);
  EXPECT_EQ(Sample(m, "bearingdx_regeneration_jobs{state=\"cancelled\"}"), 1) << m;
  EXPECT_EQ(Sample(m, "bearingdx_regeneration_jobs{state=\"running\"}"), 0);
  EXPECT_TRUE(std::isnan(Sample(m, "bearingdx_regeneration_job_rows_done" + labels))) << m;
  EXPECT_TRUE(std::isnan(Sample(m, "bearingdx_regeneration_job_progress_ratio" + labels)));

  // Admin latency: counted per call and measured (StartRegeneration writes the file: > 0).
  EXPECT_EQ(Sample(m, "bearingdx_rpc_latency_seconds_count{method=\"StartRegeneration\"}"), 1);
  EXPECT_GT(Sample(m, "bearingdx_rpc_latency_seconds_sum{method=\"StartRegeneration\"}"), 0) << m;
  EXPECT_GT(Sample(m, "bearingdx_rpc_latency_seconds_sum{method=\"CancelJob\"}"), 0);
  EXPECT_LT(Sample(m, "bearingdx_rpc_latency_seconds_sum{method=\"StartRegeneration\"}"), 30);
  EXPECT_EQ(Sample(m, "bearingdx_rpc_requests_total{code=\"OK\",method=\"StartRegeneration\"}"), 1);
}

// A read-only replica serves the same capacity and build metrics but runs no jobs: it exports no
// job gauges (the writer's are the only ones), and sampling it works without a job manager.
TEST(MetricsAlerting, ReadOnlyReplicaExportsNoJobGauges) {
  Server s;
  ASSERT_NO_FATAL_FAILURE(s.Start({"--read-only=true", "--threads", "1"}));
  for (int i = 0; i < 2; ++i) {  // twice: the second scrape samples an already-sampled server
    const std::string m = Scrape(s.metrics_port);
    EXPECT_EQ(Sample(m, "bearingdx_extractor_workers"), 1) << m;
    EXPECT_EQ(Sample(m, "bearingdx_database_active{bearing=\"6205-2RS\",version=\"test-build-1\"}"),
              1)
        << m;
    EXPECT_EQ(m.find("bearingdx_regeneration_job"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace bdx::testing
