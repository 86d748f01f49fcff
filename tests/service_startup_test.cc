// Integration: separate diagd processes on loopback, each with its own flags: the first start
// from the shipped database, environment variables, SIGHUP reload, tokens and TLS, stream
// limits and shutdown under load (tests/service_integration_test.cc shares one server).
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

TEST(ServiceStartup, OfflineBuildCommandsPointToBdxtool) {
  TempDir dir;
  for (const char* command : {"build-shard", "merge-shards"}) {
    CommandResult r = RunCommand(BDX_DIAGD_PATH, {command, "--out", dir.File("x.db")}, dir.path());
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_NE(r.err.find(std::string("bdxtool ") + command), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.File("x.db")));
  }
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
