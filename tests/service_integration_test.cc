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
#include <random>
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

// A command's standard output, a line each (diagctl --json: a window each, then the file's).
std::vector<std::string> OutputLines(const std::string& out) {
  std::vector<std::string> lines;
  std::stringstream ss(out);
  for (std::string line; std::getline(ss, line);) lines.push_back(line);
  return lines;
}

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
  constexpr size_t kCalls = size_t{kThreads} * kEach;
  std::vector<pb::DiagnoseResponse> results(kCalls);
  std::vector<grpc::Status> statuses(kCalls);
  std::vector<std::thread> threads;
  threads.reserve(kThreads);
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
  const std::vector<std::string> lines = OutputLines(r.out);
  ASSERT_EQ(lines.size(), 3u) << r.out;
  EXPECT_NE(lines[0].find("\"window\":0"), std::string::npos);
  EXPECT_NE(lines[0].find("\"location\":\"outer\""), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("\"range_code\":3"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("\"window\":1"), std::string::npos);
  EXPECT_NE(lines[1].find("\"location\":\"ball\""), std::string::npos) << lines[1];
  for (const char* key : {"\"file\"", "\"width_mm\"", "\"distance\"", "\"confidence\"",
                          "\"fit_ratio\":", "\"db_version\":\"test-build-1\""}) {
    EXPECT_NE(lines[0].find(key), std::string::npos) << key;
  }
  EXPECT_EQ(lines[2].find("\"window\""), std::string::npos) << lines[2];
  EXPECT_NE(lines[2].find("\"windows\":2"), std::string::npos) << lines[2];
  // The file's size is said with how many of its windows determined it.
  EXPECT_NE(lines[2].find("\"size_determined_windows\":"), std::string::npos) << lines[2];
  EXPECT_NE(lines[0].find("\"impacts_at_shaft_rate\":false"), std::string::npos) << lines[0];
  EXPECT_NE(lines[2].find("\"shaft_rate_impact_windows\":0"), std::string::npos) << lines[2];
}

// Impacts once per shaft turn with no race line (a loose part knocking): answered ball, and the
// file's summary says how many windows' impacts repeat at the shaft rate.
// 2 s at 12 kHz of a knock every `turns` shaft turns at 1797 rpm over 0.07 g of Gaussian noise,
// written as a CSV: a 3 kHz ring decaying in 0.6 ms, its instant jittered by 0.5 ms (RMS), as a
// knock's is.
void WriteKnockCsv(const std::string& path, int turns) {
  const double fs_hz = 12000, turn_s = 60 / 1797.0;
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.07);
  std::vector<double> x(static_cast<size_t>(2 * fs_hz));
  for (double& v : x) v = noise(rng);
  std::normal_distribution<double> jitter_s(0.0, 0.5e-3);
  for (int turn = 0; turn * turn_s < 2 - 0.01; turn += turns) {
    const double t0 = std::max(0.0, turn * turn_s + jitter_s(rng));
    const size_t i0 = static_cast<size_t>(std::ceil(t0 * fs_hz));
    for (size_t j = 0; j < 60 && i0 + j < x.size(); ++j) {
      const double t = j / fs_hz;
      x[i0 + j] += 0.7 * std::exp(-t / 0.6e-3) * std::sin(2 * M_PI * 3000 * t);
    }
  }
  std::ofstream out(path);
  out << "acceleration_g\n";
  out.precision(9);
  for (double v : x) out << v << "\n";
}

TEST_F(ServiceTest, DiagctlDiagnoseSaysWhenBallImpactsRepeatOncePerShaftTurn) {
  const std::string csv = dir_->File("knock.csv");
  WriteKnockCsv(csv, 1);
  CommandResult r =
      RunCommand(BDX_DIAGCTL_PATH,
                 {"--server", diagd_->address(), "diagnose", csv, "--fs", "12000", "--rpm", "1797"},
                 dir_->path());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("knock.csv: ball in 2 of 2 windows"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("impacts repeat once per shaft turn"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("impacts once per shaft turn in 2 of 2 windows"), std::string::npos)
      << r.out;
}

// A knock every second turn (a looseness) puts a line at 3.5 f_r, at the edge of the 6205's BPFO
// slip search, and was answered outer race; its half-order comb now takes that line, and the
// impacts, struck every second turn, are answered a looseness: none.
TEST_F(ServiceTest, DiagctlDiagnoseDoesNotTakeALoosenessForAnOuterRace) {
  const std::string csv = dir_->File("loose.csv");
  WriteKnockCsv(csv, 2);
  CommandResult r = RunCommand(
      BDX_DIAGCTL_PATH,
      {"--server", diagd_->address(), "diagnose", csv, "--fs", "12000", "--rpm", "1797", "--json"},
      dir_->path());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const std::vector<std::string> lines = OutputLines(r.out);
  ASSERT_EQ(lines.size(), 3u) << r.out;
  for (int w = 0; w < 2; ++w) {
    EXPECT_NE(lines[w].find("\"location\":\"none\""), std::string::npos) << lines[w];
    EXPECT_NE(lines[w].find("\"basis\":\"impacts_every_second_turn\""), std::string::npos)
        << lines[w];
    EXPECT_NE(lines[w].find("a looseness, not a bearing defect"), std::string::npos) << lines[w];
  }
  // Window 0's plain BPFO search reads the comb line over the threshold (6) and the comb takes
  // it; window 1's stays under the threshold, so there is nothing to take.
  EXPECT_NE(lines[0].find("\"race_line_on_shaft_comb\":true"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("lay on those half orders"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("\"race_line_on_shaft_comb\":false"), std::string::npos) << lines[1];
  EXPECT_NE(lines[0].find("\"inner_line_on_shaft_comb\":false"), std::string::npos) << lines[0];
  EXPECT_NE(lines[2].find("\"shaft_comb_line_windows\":1"), std::string::npos) << lines[2];
  EXPECT_NE(lines[2].find("\"looseness_windows\":2"), std::string::npos) << lines[2];
}

// The 6203's three race lines lie within their slip search of a shaft order: bearing show says
// so, in text and JSON.
TEST_F(ServiceTest, BearingShowNamesTheRaceLinesThatLieOnShaftOrders) {
  CommandResult r =
      RunCommand(BDX_DIAGCTL_PATH, {"--server", diagd_->address(), "bearing", "show", "6203-2RS"},
                 dir_->path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("note:        BPFO 3.0526x lies 1.7 % from 3x shaft: a knock or rub every "
                       "turn puts a line there too"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("2xBSF 3.9854x lies 0.4 % from 4x shaft"), std::string::npos) << r.out;
  r = RunCommand(BDX_DIAGCTL_PATH,
                 {"--server", diagd_->address(), "bearing", "show", "6205-2RS", "--json"},
                 dir_->path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"shaft_order_coincidences\":[{\"line\":\"BPFO\",\"order\":3.58478484,"
                       "\"shaft_order\":3.5,"),
            std::string::npos)
      << r.out;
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

}  // namespace
}  // namespace bdx::testing
