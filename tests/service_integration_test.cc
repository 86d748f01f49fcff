// Integration: a real diagd on loopback against a temporary database built through the
// database API (tests/service_test_db.h), driven by gRPC stubs and by diagctl.
#include <arpa/inet.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "bearingdx/v1/database_admin.grpc.pb.h"
#include "bearingdx/v1/diagnosis.grpc.pb.h"
#include "engine/core/range_table.h"
#include "engine/store/database.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "service_reflection.grpc.pb.h"
#include "tests/service_process.h"
#include "tests/service_test_db.h"

namespace bdx::testing {
namespace {

namespace pb = bearingdx::v1;
using grpc::StatusCode;

// The signal the build generator simulated for one row, regenerated from its stored seed.
struct RowSignal {
  RowRecord row;
  std::vector<double> samples;
};

class ServiceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    db_path_ = dir_->File("test.db");
    Status s = MakeTestDatabase(db_path_);
    ASSERT_TRUE(s.ok()) << s.ToString();
    diagd_ = new DiagdProcess();
    std::string error;
    ASSERT_TRUE(diagd_->Start(
        BDX_DIAGD_PATH,
        {"--db", db_path_, "--threads", "2", "--max-queue", "64", "--log-level", "info"},
        dir_->path(), &error))
        << error;
  }
  static void TearDownTestSuite() {
    delete diagd_;
    delete dir_;
  }

  void SetUp() override {
    ASSERT_NE(diagd_, nullptr);
    channel_ = diagd_->Connect();
    ASSERT_NE(channel_, nullptr) << diagd_->Log();
    stub_ = pb::Diagnosis::NewStub(channel_);
  }

  // The test build's row at (location, width), with its simulated signal.
  static RowSignal Row(Location loc, double width_mm) {
    std::unique_ptr<Database> db;
    DatabaseOptions o;
    o.create_if_missing = false;
    RowSignal out;
    EXPECT_TRUE(Database::Open(db_path_, o, &db).ok());
    BuildInfo info;
    EXPECT_TRUE(db->GetBuildByVersion("test-build-1", &info).ok());
    std::vector<ConditionInfo> conditions;
    EXPECT_TRUE(db->ListConditions(info.id, &conditions).ok());
    std::vector<RowRecord> rows;
    EXPECT_TRUE(db->ReadRows(conditions.at(0).id, &rows).ok());
    for (const RowRecord& r : rows) {
      if (r.location == loc && std::abs(r.width_mm - width_mm) < 1e-9) out.row = r;
    }
    EXPECT_EQ(out.row.location, loc);
    const BuildSpec spec = TestBuildSpec();
    SimulationRequest req;
    EXPECT_TRUE(FindBearing(spec.bearing, &req.bearing).ok());
    req.shaft_speed_rpm = conditions.at(0).shaft_speed_rpm;
    req.duration_s = spec.duration_s;
    req.sample_rate_hz = spec.sample_rate_hz;
    req.seed = out.row.seed;
    if (loc != Location::kNone) {
      DefectSpec d;
      d.location = loc;
      d.width_mm = out.row.width_mm;
      d.depth_mm = out.row.depth_mm;
      req.defects.push_back(d);
    }
    EXPECT_TRUE(SyntheticSimulate(req, &out.samples).ok());
    return out;
  }

  static pb::DiagnoseRequest RequestFor(const std::vector<double>& samples) {
    return RequestForSamples(samples);
  }

  grpc::Status Diagnose(const pb::DiagnoseRequest& req, pb::DiagnoseResponse* resp,
                        double timeout_s = 60) {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(timeout_s));
    return stub_->Diagnose(&ctx, req, resp);
  }

  grpc::health::v1::HealthCheckResponse::ServingStatus Health(const std::string& service = "") {
    auto health = grpc::health::v1::Health::NewStub(channel_);
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(10));
    grpc::health::v1::HealthCheckRequest req;
    req.set_service(service);
    grpc::health::v1::HealthCheckResponse resp;
    grpc::Status s = health->Check(&ctx, req, &resp);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return resp.status();
  }

  static TempDir* dir_;
  static std::string db_path_;
  static DiagdProcess* diagd_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<pb::Diagnosis::Stub> stub_;
};

TempDir* ServiceTest::dir_ = nullptr;
std::string ServiceTest::db_path_;
DiagdProcess* ServiceTest::diagd_ = nullptr;

TEST_F(ServiceTest, HealthIsServingWithADatabaseLoaded) {
  EXPECT_EQ(Health(), grpc::health::v1::HealthCheckResponse::SERVING);
  EXPECT_EQ(Health("bearingdx.v1.Diagnosis"), grpc::health::v1::HealthCheckResponse::SERVING);
}

TEST_F(ServiceTest, ReflectionListsTheServices) {
  auto refl = grpc::reflection::v1alpha::ServerReflection::NewStub(channel_);
  grpc::ClientContext ctx;
  ctx.set_deadline(DeadlineIn(10));
  auto stream = refl->ServerReflectionInfo(&ctx);
  grpc::reflection::v1alpha::ServerReflectionRequest req;
  req.set_list_services("*");
  ASSERT_TRUE(stream->Write(req));
  grpc::reflection::v1alpha::ServerReflectionResponse resp;
  ASSERT_TRUE(stream->Read(&resp));
  stream->WritesDone();
  EXPECT_TRUE(stream->Finish().ok());
  std::set<std::string> names;
  for (const auto& s : resp.list_services_response().service()) names.insert(s.name());
  for (const char* want : {"bearingdx.v1.Diagnosis", "bearingdx.v1.DatabaseAdmin",
                           "grpc.health.v1.Health", "grpc.reflection.v1alpha.ServerReflection"}) {
    EXPECT_TRUE(names.count(want)) << want;
  }
}

// A window identical to a database row's signal must land on that row (distance 0): the
// wire, validation, feature chain and matcher together lose nothing.
TEST_F(ServiceTest, DiagnoseOfARowsOwnSignalReturnsThatRow) {
  for (auto [loc, want] : {std::pair{Location::kOuterRace, pb::LOCATION_OUTER_RACE},
                           std::pair{Location::kInnerRace, pb::LOCATION_INNER_RACE},
                           std::pair{Location::kBall, pb::LOCATION_BALL}}) {
    RowSignal row = Row(loc, 0.3);
    pb::DiagnoseRequest req = RequestFor(row.samples);
    req.set_sequence(42);
    pb::DiagnoseResponse resp;
    grpc::Status s = Diagnose(req, &resp);
    ASSERT_TRUE(s.ok()) << s.error_message();
    EXPECT_EQ(resp.location(), want) << LocationToString(loc);
    EXPECT_NEAR(resp.width_mm(), 0.3, 1e-9);
    EXPECT_EQ(resp.range_code(), 3);  // 0.3 mm is in [0.2, 0.4)
    EXPECT_DOUBLE_EQ(resp.range_min_mm(), 0.2);
    EXPECT_DOUBLE_EQ(resp.range_max_mm(), 0.4);
    EXPECT_LT(resp.distance(), 1e-4);
    EXPECT_GT(resp.confidence(), 0.5);
    EXPECT_EQ(resp.database_version(), "test-build-1");
    EXPECT_EQ(resp.sequence(), 42u);
    // Equal up to rounding (FFT plans may differ between processes in the last bits).
    EXPECT_NEAR(resp.indices().impulse_factor(), row.row.indices.impulse_factor,
                1e-6 * std::abs(row.row.indices.impulse_factor));
    EXPECT_NEAR(resp.envelope().bpfo_hz(), 3.5848 * 1797 / 60, 0.01);
    EXPECT_GT(resp.processing_ms(), 0);
  }
}

TEST_F(ServiceTest, HealthyRowSignalIsDiagnosedHealthyWithCodeZero) {
  RowSignal row = Row(Location::kNone, 0);
  pb::DiagnoseResponse resp;
  ASSERT_TRUE(Diagnose(RequestFor(row.samples), &resp).ok());
  EXPECT_EQ(resp.location(), pb::LOCATION_NONE);
  EXPECT_EQ(resp.range_code(), 0);
}

struct BadCase {
  const char* name;
  std::function<void(pb::DiagnoseRequest*)> mutate;
  StatusCode code;
  const char* substring;
};

TEST_F(ServiceTest, BadRequestsGetTheirCodeAndAMessageAndTheServerKeepsServing) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const BadCase cases[] = {
      {"nan", [&](auto* r) { r->mutable_window()->set_samples(100, nan); },
       StatusCode::INVALID_ARGUMENT, "samples[100] is NaN"},
      {"inf", [&](auto* r) { r->mutable_window()->set_samples(7, -inf); },
       StatusCode::INVALID_ARGUMENT, "samples[7] is infinite"},
      {"empty", [](auto* r) { r->mutable_window()->clear_samples(); }, StatusCode::INVALID_ARGUMENT,
       "window.samples is empty"},
      {"too_short", [](auto* r) { r->mutable_window()->mutable_samples()->Truncate(600); },
       StatusCode::INVALID_ARGUMENT, "too short"},
      {"too_long",
       [](auto* r) {
         for (int i = 0; i < 12000 * 10; ++i) r->mutable_window()->add_samples(0.01f);
       },
       StatusCode::INVALID_ARGUMENT, "too long"},
      {"rate_zero", [](auto* r) { r->mutable_window()->set_sample_rate_hz(0); },
       StatusCode::INVALID_ARGUMENT, "window.sample_rate_hz"},
      {"rate_absurd", [](auto* r) { r->mutable_window()->set_sample_rate_hz(5e7); },
       StatusCode::INVALID_ARGUMENT, "window.sample_rate_hz must be in"},
      {"rpm_negative", [](auto* r) { r->mutable_window()->set_shaft_speed_rpm(-1797); },
       StatusCode::INVALID_ARGUMENT, "window.shaft_speed_rpm"},
      {"rpm_zero", [](auto* r) { r->mutable_window()->set_shaft_speed_rpm(0); },
       StatusCode::INVALID_ARGUMENT, "window.shaft_speed_rpm"},
      {"rpm_absurd", [](auto* r) { r->mutable_window()->set_shaft_speed_rpm(1e7); },
       StatusCode::INVALID_ARGUMENT, "window.shaft_speed_rpm must be in"},
      {"bearing", [](auto* r) { r->mutable_window()->set_bearing("NOPE-42"); },
       StatusCode::NOT_FOUND, "window.bearing 'NOPE-42'"},
      {"db_version", [](auto* r) { r->set_database_version("no-such-build"); },
       StatusCode::NOT_FOUND, "no-such-build"},
  };
  const RowSignal row = Row(Location::kOuterRace, 0.1);
  for (const BadCase& c : cases) {
    pb::DiagnoseRequest req = RequestFor(row.samples);
    c.mutate(&req);
    pb::DiagnoseResponse resp;
    grpc::Status s = Diagnose(req, &resp);
    EXPECT_EQ(s.error_code(), c.code) << c.name << ": " << s.error_message();
    EXPECT_NE(s.error_message().find(c.substring), std::string::npos)
        << c.name << ": " << s.error_message();
  }
  EXPECT_EQ(Health(), grpc::health::v1::HealthCheckResponse::SERVING);
  pb::DiagnoseResponse resp;
  EXPECT_TRUE(Diagnose(RequestFor(row.samples), &resp).ok());
}

TEST_F(ServiceTest, DiagnoseStreamAnswersEveryWindowAndMarksBadOnesWithoutEndingTheStream) {
  const RowSignal row = Row(Location::kOuterRace, 0.5);
  grpc::ClientContext ctx;
  ctx.set_deadline(DeadlineIn(120));
  auto stream = stub_->DiagnoseStream(&ctx);
  for (uint64_t i = 0; i < 4; ++i) {
    pb::DiagnoseRequest req = RequestFor(row.samples);
    req.set_sequence(100 + i);
    if (i == 1) req.mutable_window()->set_samples(3, std::numeric_limits<float>::quiet_NaN());
    if (i == 2) req.mutable_window()->set_bearing("NOPE-42");
    ASSERT_TRUE(stream->Write(req));
  }
  stream->WritesDone();
  std::vector<pb::DiagnoseResponse> got;
  pb::DiagnoseResponse resp;
  while (stream->Read(&resp)) got.push_back(resp);
  ASSERT_TRUE(stream->Finish().ok());
  ASSERT_EQ(got.size(), 4u);
  for (uint64_t i = 0; i < 4; ++i) EXPECT_EQ(got[i].sequence(), 100 + i);
  EXPECT_EQ(got[0].error_code(), 0);
  EXPECT_EQ(got[0].location(), pb::LOCATION_OUTER_RACE);
  EXPECT_EQ(got[1].error_code(), static_cast<int>(StatusCode::INVALID_ARGUMENT));
  EXPECT_NE(got[1].error_message().find("samples[3] is NaN"), std::string::npos);
  EXPECT_EQ(got[2].error_code(), static_cast<int>(StatusCode::NOT_FOUND));
  EXPECT_EQ(got[3].error_code(), 0);
  EXPECT_EQ(got[3].location(), got[0].location());
  EXPECT_EQ(got[3].distance(), got[0].distance());
}

TEST_F(ServiceTest, DatabaseStatusDescribesTheLoadedBuild) {
  grpc::ClientContext ctx;
  pb::DatabaseStatus st;
  ASSERT_TRUE(stub_->GetDatabaseStatus(&ctx, pb::GetDatabaseStatusRequest(), &st).ok());
  EXPECT_EQ(st.version(), "test-build-1");
  EXPECT_EQ(st.state(), pb::DATABASE_STATE_LOADED);
  EXPECT_TRUE(st.active());
  EXPECT_EQ(st.bearing(), "6205-2RS");
  EXPECT_EQ(st.rows(), TestBuildSpec().RowCount());  // 1 × (2 + 3 × 3) = 11
  ASSERT_EQ(st.conditions_size(), 1);
  EXPECT_DOUBLE_EQ(st.conditions(0).shaft_speed_rpm(), 1797);
  EXPECT_EQ(st.conditions(0).rows(), 11);
  EXPECT_GT(st.created().seconds(), 1700000000);

  grpc::ClientContext ctx2;
  pb::ListDatabasesResponse list;
  ASSERT_TRUE(stub_->ListDatabases(&ctx2, pb::ListDatabasesRequest(), &list).ok());
  ASSERT_EQ(list.databases_size(), 1);
  EXPECT_EQ(list.databases(0).version(), "test-build-1");

  grpc::ClientContext ctx3;
  pb::GetDatabaseStatusRequest unknown;
  unknown.set_version("nope");
  EXPECT_EQ(stub_->GetDatabaseStatus(&ctx3, unknown, &st).error_code(), StatusCode::NOT_FOUND);
}

TEST_F(ServiceTest, DatabaseAdminAnswersWithNoJobsAndNamesAnUnknownJob) {
  auto admin = pb::DatabaseAdmin::NewStub(channel_);
  grpc::ClientContext ctx;
  pb::ListJobsResponse resp;
  grpc::Status s = admin->ListJobs(&ctx, pb::ListJobsRequest(), &resp);
  EXPECT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(resp.jobs_size(), 0);
  grpc::ClientContext ctx2;
  pb::GetJobRequest get;
  get.set_id("42");
  pb::Job job;
  s = admin->GetJob(&ctx2, get, &job);
  EXPECT_EQ(s.error_code(), StatusCode::NOT_FOUND);
  EXPECT_NE(s.error_message().find("42"), std::string::npos) << s.error_message();
}

TEST_F(ServiceTest, ManyConcurrentClientsGetTheSameAnswerAsOne) {
  const RowSignal row = Row(Location::kInnerRace, 0.1);
  const pb::DiagnoseRequest req = RequestFor(row.samples);
  pb::DiagnoseResponse single;
  ASSERT_TRUE(Diagnose(req, &single).ok());
  constexpr int kThreads = 8, kEach = 3;
  std::vector<pb::DiagnoseResponse> results(kThreads * kEach);
  std::vector<grpc::Status> statuses(kThreads * kEach);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      // Each thread its own channel: separate connections, like separate clients.
      grpc::ChannelArguments args;
      args.SetInt("bdx.test.client", t);
      auto ch =
          grpc::CreateCustomChannel(diagd_->address(), grpc::InsecureChannelCredentials(), args);
      auto stub = pb::Diagnosis::NewStub(ch);
      for (int k = 0; k < kEach; ++k) {
        grpc::ClientContext ctx;
        ctx.set_deadline(DeadlineIn(120));
        statuses[t * kEach + k] = stub->Diagnose(&ctx, req, &results[t * kEach + k]);
      }
    });
  }
  for (auto& th : threads) th.join();
  for (size_t i = 0; i < results.size(); ++i) {
    ASSERT_TRUE(statuses[i].ok()) << statuses[i].error_message();
    EXPECT_EQ(results[i].location(), single.location());
    EXPECT_EQ(results[i].range_code(), single.range_code());
    EXPECT_EQ(results[i].width_mm(), single.width_mm());
    EXPECT_EQ(results[i].distance(), single.distance());
    EXPECT_EQ(results[i].indices().SerializeAsString(), single.indices().SerializeAsString());
    EXPECT_EQ(results[i].envelope().SerializeAsString(), single.envelope().SerializeAsString());
  }
}

// ---- diagctl against the same server -------------------------------------------------------

TEST_F(ServiceTest, DiagctlHealthAndDbInfoSucceed) {
  CommandResult r =
      RunCommand(BDX_DIAGCTL_PATH, {"--server", diagd_->address(), "health"}, dir_->path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "SERVING\n");
  r = RunCommand(BDX_DIAGCTL_PATH, {"--server", diagd_->address(), "db", "info", "--json"},
                 dir_->path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"version\":\"test-build-1\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"rows\":11"), std::string::npos) << r.out;
}

TEST_F(ServiceTest, DiagctlDiagnoseJsonHasOneObjectPerWindowAndASummaryWithoutWindowKey) {
  // Two row signals back to back: 1 s at 12 kHz → two 0.5 s windows.
  const RowSignal a = Row(Location::kOuterRace, 0.3), b = Row(Location::kBall, 0.5);
  const std::string csv = dir_->File("two_windows.csv");
  {
    std::ofstream out(csv);
    out << "acceleration_g\n";
    out.precision(9);
    for (double v : a.samples) out << v << "\n";
    for (double v : b.samples) out << v << "\n";
  }
  CommandResult r = RunCommand(BDX_DIAGCTL_PATH,
                               {"--server", diagd_->address(), "diagnose", csv, "--fs", "12000",
                                "--rpm", "1797", "--window-s", "0.5", "--json"},
                               dir_->path());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  std::vector<std::string> lines;
  std::stringstream ss(r.out);
  for (std::string line; std::getline(ss, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u) << r.out;
  EXPECT_NE(lines[0].find("\"window\":0"), std::string::npos);
  EXPECT_NE(lines[0].find("\"location\":\"outer\""), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("\"range_code\":3"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("\"window\":1"), std::string::npos);
  EXPECT_NE(lines[1].find("\"location\":\"ball\""), std::string::npos) << lines[1];
  for (const char* key : {"\"file\"", "\"width_mm\"", "\"distance\"", "\"confidence\"",
                          "\"db_version\":\"test-build-1\""}) {
    EXPECT_NE(lines[0].find(key), std::string::npos) << key;
  }
  EXPECT_EQ(lines[2].find("\"window\""), std::string::npos) << lines[2];
  EXPECT_NE(lines[2].find("\"windows\":2"), std::string::npos) << lines[2];
}

TEST_F(ServiceTest, DiagctlExitCodesSeparateUsageFailureAndUnreachable) {
  // Usage: unknown flag → 2.
  EXPECT_EQ(RunCommand(BDX_DIAGCTL_PATH, {"diagnose", "--bogus"}, dir_->path()).exit_code, 2);
  EXPECT_EQ(RunCommand(BDX_DIAGCTL_PATH, {"frobnicate"}, dir_->path()).exit_code, 2);
  // Help on every command → 0.
  for (const char* cmd : {"health", "diagnose", "db", "evaluate", "bench", "jobs"}) {
    EXPECT_EQ(RunCommand(BDX_DIAGCTL_PATH, {cmd, "--help"}, dir_->path()).exit_code, 0) << cmd;
  }
  // A file without a rate and no --fs → failure 1 naming --fs.
  const std::string csv = dir_->File("norate.csv");
  {
    std::ofstream out(csv);
    out << "acceleration_g\n";
    for (int i = 0; i < 3000; ++i) out << 0.01 * (i % 7) << "\n";
  }
  CommandResult r =
      RunCommand(BDX_DIAGCTL_PATH,
                 {"--server", diagd_->address(), "diagnose", csv, "--rpm", "1797"}, dir_->path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--fs"), std::string::npos) << r.err;
  // Nothing listens on port 1 → 3.
  r = RunCommand(BDX_DIAGCTL_PATH, {"--server", "127.0.0.1:1", "--timeout-s", "1", "health"},
                 dir_->path());
  EXPECT_EQ(r.exit_code, 3) << r.err;
  // A job that does not exist → 1.
  EXPECT_EQ(RunCommand(BDX_DIAGCTL_PATH, {"--server", diagd_->address(), "jobs", "get", "999"},
                       dir_->path())
                .exit_code,
            1);
}

// The integer after "key": in a one-line JSON object (-1 when absent).
int64_t JsonInt(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  size_t at = json.find(k);
  return at == std::string::npos ? -1 : std::stoll(json.substr(at + k.size()));
}

// bench with 5 % malformed windows: each is counted and refused with INVALID_ARGUMENT, the good
// ones all succeed, the counts add up, and the exit code says so.
TEST_F(ServiceTest, DiagctlBenchCountsMalformedWindowsSeparatelyFromGoodOnes) {
  CommandResult r = RunCommand(BDX_DIAGCTL_PATH,
                               {"--server", diagd_->address(), "bench", "--concurrency", "16",
                                "--duration-s", "3", "--malformed-fraction", "0.05", "--json"},
                               dir_->path());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const int64_t requests = JsonInt(r.out, "requests"), ok = JsonInt(r.out, "ok");
  const int64_t malformed = JsonInt(r.out, "malformed_sent");
  EXPECT_GT(ok, 20) << r.out;
  EXPECT_EQ(JsonInt(r.out, "errors"), 0) << r.out;
  // Every 20th request, exactly: floor(requests × 0.05) of them.
  EXPECT_EQ(malformed, requests / 20) << r.out;
  EXPECT_GT(malformed, 0) << r.out;
  EXPECT_EQ(JsonInt(r.out, "malformed_invalid_argument"), malformed) << r.out;
  EXPECT_EQ(JsonInt(r.out, "malformed_other"), 0) << r.out;
  EXPECT_EQ(ok + malformed, requests) << r.out;

  // Good windows that fail (too short for the server: 0.05 s < 0.1 s) make the exit 1.
  r = RunCommand(BDX_DIAGCTL_PATH,
                 {"--server", diagd_->address(), "bench", "--concurrency", "2", "--duration-s",
                  "0.5", "--window-s", "0.05", "--json"},
                 dir_->path());
  EXPECT_EQ(r.exit_code, 1) << r.err << r.out;
  EXPECT_GT(JsonInt(r.out, "errors"), 0) << r.out;
  EXPECT_NE(r.out.find("\"INVALID_ARGUMENT\":"), std::string::npos) << r.out;
  // And the text form names the malformed counts.
  r = RunCommand(BDX_DIAGCTL_PATH,
                 {"--server", diagd_->address(), "bench", "--concurrency", "2", "--duration-s",
                  "0.5", "--malformed-fraction", "0.5"},
                 dir_->path());
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("malformed windows:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("answered otherwise"), std::string::npos) << r.out;
}

// ---- separate servers: first start from the default database, shutdown under load --------

TEST(ServiceStartup, MissingDbIsCreatedFromTheDefaultDatabaseAndServesWithMetrics) {
  TempDir dir;
  const std::string default_db = dir.File("default.db");
  Status made = MakeTestDatabase(default_db, "default-build");
  ASSERT_TRUE(made.ok()) << made.ToString();
  const std::string db = dir.File("var/sub/new.db");
  const int metrics_port = FreeLoopbackPort();
  DiagdProcess diagd;
  std::string error;
  ASSERT_TRUE(diagd.Start(BDX_DIAGD_PATH,
                          {"--db", db, "--default-db", default_db, "--metrics-listen",
                           "127.0.0.1:" + std::to_string(metrics_port)},
                          dir.path(), &error))
      << error;
  EXPECT_TRUE(std::filesystem::exists(db));
  CommandResult r =
      RunCommand(BDX_DIAGCTL_PATH, {"--server", diagd.address(), "db", "info"}, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("default-build"), std::string::npos) << r.out;
  const std::string metrics = HttpGet(metrics_port, "/metrics");
  // Sample value after "<name>{<labels>} ", or NaN when the series is absent.
  auto sample = [&](const std::string& series) {
    size_t at = metrics.find(series + " ");
    return at == std::string::npos ? std::nan("") : std::stod(metrics.substr(at + series.size()));
  };
  // db info with no --version lists the builds to show every active one.
  EXPECT_EQ(sample("bearingdx_rpc_requests_total{code=\"OK\",method=\"ListDatabases\"}"), 1)
      << metrics;
  EXPECT_EQ(sample("bearingdx_database_rows{bearing=\"6205-2RS\",version=\"default-build\"}"), 11)
      << metrics;
  EXPECT_NE(metrics.find("bearingdx_rpc_latency_seconds_bucket"), std::string::npos);
  const int status = diagd.SignalAndWait(SIGINT);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(ServiceStartup, EnvironmentVariablesConfigureDiagdAndBadFlagsExitTwo) {
  TempDir dir;
  EXPECT_EQ(RunCommand(BDX_DIAGD_PATH, {"--no-such-flag"}, dir.path()).exit_code, 2);
  EXPECT_EQ(
      RunCommand(BDX_DIAGD_PATH, {"--db", dir.File("x.db")}, dir.path(), {"BEARINGDX_THREADS=zero"})
          .exit_code,
      2);
  CommandResult help = RunCommand(BDX_DIAGD_PATH, {"--help"}, dir.path());
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("BEARINGDX_MAX_QUEUE"), std::string::npos);
  // No default database to copy from → start-up failure 1, naming --default-db.
  CommandResult r = RunCommand(BDX_DIAGD_PATH,
                               {"--db", dir.File("absent.db"), "--default-db",
                                dir.File("also-absent.db"), "--listen", "127.0.0.1:0"},
                               dir.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--default-db"), std::string::npos) << r.err;
}

// SIGHUP reloads the active build: a new build activated in the file (by another process,
// through the database API) is served after the reload, without a restart.
TEST(ServiceReload, SighupSwapsInTheNewlyActivatedBuild) {
  TempDir dir;
  const std::string db = dir.File("test.db");
  Status made = MakeTestDatabase(db, "build-a");
  ASSERT_TRUE(made.ok()) << made.ToString();
  DiagdProcess diagd;
  std::string error;
  ASSERT_TRUE(diagd.Start(BDX_DIAGD_PATH, {"--db", db}, dir.path(), &error)) << error;
  auto version = [&] {
    auto ch = grpc::CreateChannel(diagd.address(), grpc::InsecureChannelCredentials());
    auto stub = pb::Diagnosis::NewStub(ch);
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    pb::DatabaseStatus st;
    grpc::Status s = stub->GetDatabaseStatus(&ctx, pb::GetDatabaseStatusRequest(), &st);
    return s.ok() ? st.version() + "/" + std::to_string(st.state()) : s.error_message();
  };
  // Built by append, not "/" + ...: GCC 12 warns a false -Wrestrict on the operator+ form.
  const std::string loaded = std::string(1, '/').append(std::to_string(pb::DATABASE_STATE_LOADED));
  EXPECT_EQ(version(), "build-a" + loaded);
  made = MakeTestDatabase(db, "build-b");  // same file: adds build-b and makes it active
  ASSERT_TRUE(made.ok()) << made.ToString();
  // Active in the file but not yet in memory: READY, not LOADED.
  EXPECT_EQ(version(), "build-b/" + std::to_string(pb::DATABASE_STATE_READY));
  kill(diagd.pid(), SIGHUP);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (version() != "build-b" + loaded && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(version(), "build-b" + loaded) << diagd.Log();
  const int status = diagd.SignalAndWait(SIGTERM);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(ServiceSecurity, AdminTokenGuardsDatabaseAdminButNotDiagnosis) {
  TempDir dir;
  const std::string db = dir.File("test.db");
  ASSERT_TRUE(MakeTestDatabase(db).ok());
  const std::string token_file = dir.File("token");
  std::ofstream(token_file) << "s3cret-token\n";
  DiagdProcess diagd;
  std::string error;
  ASSERT_TRUE(diagd.Start(BDX_DIAGD_PATH, {"--db", db, "--admin-token-file", token_file},
                          dir.path(), &error))
      << error;
  auto ch = grpc::CreateChannel(diagd.address(), grpc::InsecureChannelCredentials());
  auto admin = pb::DatabaseAdmin::NewStub(ch);
  auto call = [&](const char* authorization) {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    if (authorization) ctx.AddMetadata("authorization", authorization);
    pb::ListJobsResponse resp;
    return admin->ListJobs(&ctx, pb::ListJobsRequest(), &resp).error_code();
  };
  EXPECT_EQ(call(nullptr), StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(call("Basic abc"), StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(call("Bearer wrong-token!"), StatusCode::PERMISSION_DENIED);
  EXPECT_EQ(call("Bearer s3cret-token"), StatusCode::OK);  // past the auth check
  // Diagnosis needs no token.
  CommandResult r =
      RunCommand(BDX_DIAGCTL_PATH, {"--server", diagd.address(), "db", "info"}, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// The read token guards every Diagnosis method, checked before any work; the admin token
// reads too (an operator's token works everywhere); health and reflection stay open; the
// tokens never reach the log.
TEST(ServiceSecurity, ReadTokenGuardsEveryDiagnosisMethodAndTheAdminTokenAlsoReads) {
  TempDir dir;
  const std::string db = dir.File("test.db");
  ASSERT_TRUE(MakeTestDatabase(db).ok());
  const std::string read_file = dir.File("read-token"), admin_file = dir.File("admin-token");
  std::ofstream(read_file) << "r3ad-t0ken\n";
  std::ofstream(admin_file) << "adm1n-t0ken\n";
  DiagdProcess diagd;
  std::string error;
  ASSERT_TRUE(diagd.Start(BDX_DIAGD_PATH,
                          {"--db", db, "--read-token-file", read_file, "--admin-token-file",
                           admin_file, "--log-level", "debug"},
                          dir.path(), &error))
      << error;
  auto channel = diagd.Connect();
  ASSERT_NE(channel, nullptr) << diagd.Log();
  auto stub = pb::Diagnosis::NewStub(channel);
  const pb::DiagnoseRequest window = SyntheticWindowRequest(Location::kOuterRace, 0.3, 0.5);
  auto context = [](grpc::ClientContext* ctx, const char* authorization) {
    ctx->set_deadline(DeadlineIn(30));
    if (authorization) ctx->AddMetadata("authorization", authorization);
  };
  // Each Diagnosis method, called with `authorization` (nullptr: no header).
  const std::vector<std::pair<const char*, std::function<StatusCode(const char*)>>> methods = {
      {"Diagnose",
       [&](const char* auth) {
         grpc::ClientContext ctx;
         context(&ctx, auth);
         pb::DiagnoseResponse resp;
         return stub->Diagnose(&ctx, window, &resp).error_code();
       }},
      {"DiagnoseStream",
       [&](const char* auth) {
         grpc::ClientContext ctx;
         context(&ctx, auth);
         auto stream = stub->DiagnoseStream(&ctx);
         pb::DiagnoseResponse resp;
         if (stream->Write(window)) stream->Read(&resp);
         stream->WritesDone();
         while (stream->Read(&resp)) {
         }
         return stream->Finish().error_code();
       }},
      {"ListDatabases",
       [&](const char* auth) {
         grpc::ClientContext ctx;
         context(&ctx, auth);
         pb::ListDatabasesResponse resp;
         return stub->ListDatabases(&ctx, pb::ListDatabasesRequest(), &resp).error_code();
       }},
      {"GetDatabaseStatus",
       [&](const char* auth) {
         grpc::ClientContext ctx;
         context(&ctx, auth);
         pb::DatabaseStatus resp;
         return stub->GetDatabaseStatus(&ctx, pb::GetDatabaseStatusRequest(), &resp).error_code();
       }},
  };
  for (const auto& [name, call] : methods) {
    EXPECT_EQ(call(nullptr), StatusCode::UNAUTHENTICATED) << name;
    EXPECT_EQ(call("Basic r3ad-t0ken"), StatusCode::UNAUTHENTICATED) << name;
    EXPECT_EQ(call("Bearer wrong"), StatusCode::PERMISSION_DENIED) << name;
    EXPECT_EQ(call("Bearer r3ad-t0ke"), StatusCode::PERMISSION_DENIED) << name;  // a prefix
    EXPECT_EQ(call("Bearer r3ad-t0ken"), StatusCode::OK) << name;
    EXPECT_EQ(call("Bearer adm1n-t0ken"), StatusCode::OK) << name;
  }
  // A refused Diagnose did no work: its log line reached no database build.
  {
    std::stringstream log(diagd.Log());
    int refused = 0;
    for (std::string line; std::getline(log, line);) {
      if (line.find("rpc=Diagnose ") == std::string::npos ||
          line.find("code=UNAUTHENTICATED") == std::string::npos)
        continue;
      ++refused;
      EXPECT_NE(line.find(" db=- "), std::string::npos) << line;
    }
    EXPECT_EQ(refused, 2);
  }
  // The read token does not open DatabaseAdmin.
  {
    auto admin = pb::DatabaseAdmin::NewStub(channel);
    grpc::ClientContext ctx;
    context(&ctx, "Bearer r3ad-t0ken");
    pb::ListJobsResponse resp;
    EXPECT_EQ(admin->ListJobs(&ctx, pb::ListJobsRequest(), &resp).error_code(),
              StatusCode::PERMISSION_DENIED);
  }
  // Health needs no token.
  {
    auto health = grpc::health::v1::Health::NewStub(channel);
    grpc::ClientContext ctx;
    context(&ctx, nullptr);
    grpc::health::v1::HealthCheckResponse resp;
    ASSERT_TRUE(health->Check(&ctx, grpc::health::v1::HealthCheckRequest(), &resp).ok());
    EXPECT_EQ(resp.status(), grpc::health::v1::HealthCheckResponse::SERVING);
  }
  // diagctl: refused without a token (naming the code), served with --token-file or
  // BEARINGDX_TOKEN, for db info and diagnose alike.
  CommandResult r =
      RunCommand(BDX_DIAGCTL_PATH, {"--server", diagd.address(), "db", "info"}, dir.path());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("UNAUTHENTICATED"), std::string::npos) << r.err;
  r = RunCommand(BDX_DIAGCTL_PATH,
                 {"--server", diagd.address(), "--token-file", read_file, "db", "info"},
                 dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = dir.File("window.csv");
  {
    std::ofstream out(csv);
    out << "acceleration_g\n";
    for (float v : window.window().samples()) out << v << "\n";
  }
  const std::vector<std::string> diagnose = {"--server", diagd.address(), "diagnose", csv,
                                             "--fs",     "12000",         "--rpm",    "1797"};
  EXPECT_EQ(RunCommand(BDX_DIAGCTL_PATH, diagnose, dir.path()).exit_code, 1);
  r = RunCommand(BDX_DIAGCTL_PATH, diagnose, dir.path(), {"BEARINGDX_TOKEN=adm1n-t0ken"});
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  const std::vector<std::string> bench = {"--server",     diagd.address(), "bench",
                                          "--duration-s", "0.3",           "--json"};
  r = RunCommand(BDX_DIAGCTL_PATH, bench, dir.path());
  EXPECT_EQ(r.exit_code, 1) << r.err << r.out;
  EXPECT_NE(r.out.find("\"UNAUTHENTICATED\":"), std::string::npos) << r.out;
  r = RunCommand(BDX_DIAGCTL_PATH, bench, dir.path(), {"BEARINGDX_TOKEN=r3ad-t0ken"});
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
  r = RunCommand(BDX_DIAGCTL_PATH, {"--server", diagd.address(), "health"}, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string log = diagd.Log();
  EXPECT_EQ(log.find("r3ad-t0ken"), std::string::npos) << "a token reached the log";
  EXPECT_EQ(log.find("adm1n-t0ken"), std::string::npos) << "a token reached the log";
  EXPECT_NE(log.find("code=PERMISSION_DENIED"), std::string::npos) << log;
}

// A stream sending windows faster than --max-stream-windows-per-s is ended with
// RESOURCE_EXHAUSTED naming the flag; one within the rate is served to the end.
TEST(ServiceLimits, StreamFasterThanTheWindowRateEndsResourceExhaustedNamingTheFlag) {
  TempDir dir;
  const std::string db = dir.File("test.db");
  ASSERT_TRUE(MakeTestDatabase(db).ok());
  DiagdProcess diagd;
  std::string error;
  ASSERT_TRUE(diagd.Start(BDX_DIAGD_PATH, {"--db", db, "--max-stream-windows-per-s", "5"},
                          dir.path(), &error))
      << error;
  auto channel = diagd.Connect();
  ASSERT_NE(channel, nullptr) << diagd.Log();
  auto stub = pb::Diagnosis::NewStub(channel);
  // Cheap windows (no samples: refused by validation in microseconds) as fast as possible.
  {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    auto stream = stub->DiagnoseStream(&ctx);
    pb::DiagnoseRequest empty;
    empty.mutable_window()->set_sample_rate_hz(12000);
    empty.mutable_window()->set_shaft_speed_rpm(1797);
    for (int i = 0; i < 40 && stream->Write(empty); ++i) {
    }
    stream->WritesDone();
    int answered = 0;
    pb::DiagnoseResponse resp;
    while (stream->Read(&resp)) {
      ++answered;
      EXPECT_EQ(resp.error_code(), static_cast<int>(StatusCode::INVALID_ARGUMENT));
    }
    grpc::Status s = stream->Finish();
    EXPECT_EQ(s.error_code(), StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
    EXPECT_NE(s.error_message().find("--max-stream-windows-per-s"), std::string::npos)
        << s.error_message();
    EXPECT_GE(answered, 5);  // the one-second burst
    EXPECT_LE(answered, 8);
  }
  // Within the rate: 4 real windows in one stream (the bucket is full again after a pause).
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(60));
    auto stream = stub->DiagnoseStream(&ctx);
    const pb::DiagnoseRequest window = SyntheticWindowRequest(Location::kInnerRace, 0.3, 0.5);
    int answered = 0;
    pb::DiagnoseResponse resp;
    for (int i = 0; i < 4 && stream->Write(window) && stream->Read(&resp); ++i) {
      EXPECT_EQ(resp.error_code(), 0) << resp.error_message();
      ++answered;
    }
    stream->WritesDone();
    grpc::Status s = stream->Finish();
    EXPECT_TRUE(s.ok()) << s.error_message();
    EXPECT_EQ(answered, 4);
  }
}

TEST(ServiceLimits, HelpListsEveryLimitWithItsDefault) {
  TempDir dir;
  CommandResult help = RunCommand(BDX_DIAGD_PATH, {"--help"}, dir.path());
  ASSERT_EQ(help.exit_code, 0);
  for (const char* flag :
       {"--max-message-mb MB", "--max-window-s S", "--min-window-s S", "--max-queue N",
        "--max-jobs N", "--max-stream-windows-per-s R", "--read-token-file PATH",
        "BEARINGDX_READ_TOKEN_FILE", "BEARINGDX_MAX_STREAM_WINDOWS_PER_S"}) {
    EXPECT_NE(help.out.find(flag), std::string::npos) << flag << "\n" << help.out;
  }
  EXPECT_NE(help.out.find("[1000]"), std::string::npos) << help.out;
  EXPECT_EQ(RunCommand(BDX_DIAGD_PATH,
                       {"--db", dir.File("x.db"), "--max-stream-windows-per-s", "-1"}, dir.path())
                .exit_code,
            2);
}

// TLS with a throw-away CA made by the openssl command (skipped when it is absent).
TEST(ServiceSecurity, TlsServesClientsThatTrustTheCaOnly) {
  if (std::system("openssl version > /dev/null 2>&1") != 0) GTEST_SKIP() << "no openssl";
  TempDir dir;
  const std::string d = dir.path();
  const std::string cmd =
      "cd " + d +
      " && openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=bdx-test-ca"
      " -keyout ca.key -out ca.pem >/dev/null 2>&1"
      " && openssl req -newkey rsa:2048 -nodes -subj /CN=localhost -keyout server.key"
      " -out server.csr >/dev/null 2>&1"
      " && printf 'subjectAltName=IP:127.0.0.1,DNS:localhost' > san.ext"
      " && openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial -days 2"
      " -extfile san.ext -out server.pem >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string db = dir.File("test.db");
  ASSERT_TRUE(MakeTestDatabase(db).ok());
  DiagdProcess diagd;
  std::string error;
  ASSERT_TRUE(diagd.Start(
      BDX_DIAGD_PATH,
      {"--db", db, "--tls-cert", dir.File("server.pem"), "--tls-key", dir.File("server.key")}, d,
      &error))
      << error;
  CommandResult ok = RunCommand(
      BDX_DIAGCTL_PATH, {"--server", diagd.address(), "--tls-ca", dir.File("ca.pem"), "health"}, d);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(ok.out, "SERVING\n");
  // A plaintext client cannot talk to it.
  CommandResult plain =
      RunCommand(BDX_DIAGCTL_PATH, {"--server", diagd.address(), "--timeout-s", "2", "health"}, d);
  EXPECT_EQ(plain.exit_code, 3) << plain.err;
}

TEST(ServiceShutdown, SigtermDuringLoadDrainsAndExitsZero) {
  TempDir dir;
  const std::string db = dir.File("test.db");
  Status made = MakeTestDatabase(db);
  ASSERT_TRUE(made.ok()) << made.ToString();
  DiagdProcess diagd;
  std::string error;
  ASSERT_TRUE(
      diagd.Start(BDX_DIAGD_PATH,
                  {"--db", db, "--threads", "2", "--max-queue", "64", "--shutdown-grace-s", "30"},
                  dir.path(), &error))
      << error;
  const pb::DiagnoseRequest req =
      SyntheticWindowRequest(Location::kOuterRace, DefectSpec{}.width_mm, 0.5);

  std::atomic<bool> shutdown_sent{false};
  std::atomic<int> ok_before{0}, ok_after{0}, bad{0};
  std::vector<std::string> bad_messages;
  std::mutex mu;
  std::vector<std::thread> clients;
  for (int t = 0; t < 6; ++t) {
    clients.emplace_back([&] {
      auto ch = grpc::CreateChannel(diagd.address(), grpc::InsecureChannelCredentials());
      auto stub = pb::Diagnosis::NewStub(ch);
      for (int k = 0; k < 400; ++k) {
        grpc::ClientContext ctx;
        ctx.set_deadline(DeadlineIn(60));
        pb::DiagnoseResponse resp;
        const bool after = shutdown_sent.load();
        grpc::Status s = stub->Diagnose(&ctx, req, &resp);
        if (s.ok()) {
          (after ? ok_after : ok_before)++;
          continue;
        }
        // Once shutdown has begun, only "the server is going away" answers are acceptable.
        if (shutdown_sent.load() && (s.error_code() == StatusCode::UNAVAILABLE ||
                                     s.error_code() == StatusCode::CANCELLED)) {
          return;
        }
        std::lock_guard<std::mutex> lock(mu);
        ++bad;
        bad_messages.push_back(std::to_string(s.error_code()) + " " + s.error_message());
        return;
      }
    });
  }
  while (ok_before.load() < 6) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  shutdown_sent = true;
  const int status = diagd.SignalAndWait(SIGTERM);
  for (auto& c : clients) c.join();
  ASSERT_TRUE(WIFEXITED(status)) << "status " << status << "\n" << diagd.Log();
  EXPECT_EQ(WEXITSTATUS(status), 0) << diagd.Log();
  EXPECT_EQ(bad.load(), 0) << (bad_messages.empty() ? "" : bad_messages[0]);
  EXPECT_NE(diagd.Log().find("shutdown complete"), std::string::npos) << diagd.Log();
}

}  // namespace
}  // namespace bdx::testing
