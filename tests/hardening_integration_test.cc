// Security and denial-of-service hardening of diagd (issue "operations you can trust"), each
// tried against a real diagd on loopback as an attacker or a careless operator would:
// DatabaseAdmin with only a read token, idle DiagnoseStreams, the stream bounds, a second
// diagd on a port in use, forged log lines, token files others can read, and regeneration
// rows that are too large or must stop at once.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <chrono>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bearingdx/v1/database_admin.grpc.pb.h"
#include "bearingdx/v1/diagnosis.grpc.pb.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "tests/service_process.h"
#include "tests/service_test_db.h"

namespace bdx::testing {
namespace {

namespace pb = bearingdx::v1;
using grpc::StatusCode;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// A diagd on a fresh test database with `extra` flags.
struct Served {
  TempDir dir;
  DiagdProcess diagd;
  std::shared_ptr<grpc::Channel> channel;
};

void Serve(const std::vector<std::string>& extra, Served* s) {
  const std::string db = s->dir.File("test.db");
  ASSERT_TRUE(MakeTestDatabase(db).ok());
  std::vector<std::string> args = {"--db", db};
  args.insert(args.end(), extra.begin(), extra.end());
  std::string error;
  ASSERT_TRUE(s->diagd.Start(BDX_DIAGD_PATH, args, s->dir.path(), &error)) << error;
  s->channel = s->diagd.Connect();
  ASSERT_NE(s->channel, nullptr) << s->diagd.Log();
}

grpc::Status DiagnoseOnce(pb::Diagnosis::Stub* stub, const pb::DiagnoseRequest& req) {
  grpc::ClientContext ctx;
  ctx.set_deadline(DeadlineIn(60));
  pb::DiagnoseResponse resp;
  return stub->Diagnose(&ctx, req, &resp);
}

// An open DiagnoseStream that has had one window answered and now sends nothing.
struct IdleStream {
  grpc::ClientContext ctx;
  std::unique_ptr<grpc::ClientReaderWriter<pb::DiagnoseRequest, pb::DiagnoseResponse>> stream;
  // Sends `window` and reads its answer; false when the stream is refused or broken.
  bool Open(pb::Diagnosis::Stub* stub, const pb::DiagnoseRequest& window) {
    ctx.set_deadline(DeadlineIn(600));
    stream = stub->DiagnoseStream(&ctx);
    pb::DiagnoseResponse resp;
    return stream->Write(window) && stream->Read(&resp) && resp.error_code() == 0;
  }
  grpc::Status Close() {
    stream->WritesDone();
    pb::DiagnoseResponse resp;
    while (stream->Read(&resp)) {
    }
    return stream->Finish();
  }
};

TEST(AdminAccess, ReadTokenWithoutAdminTokenDisablesDatabaseAdmin) {
  Served s;
  const std::string read_file = s.dir.File("read-token");
  std::ofstream(read_file) << "r3ad-t0ken\n";
  ASSERT_EQ(chmod(read_file.c_str(), 0644), 0);  // readable by every local user
  ASSERT_NO_FATAL_FAILURE(Serve({"--read-token-file", read_file}, &s));
  auto admin = pb::DatabaseAdmin::NewStub(s.channel);
  for (const char* authorization : {static_cast<const char*>(nullptr), "Bearer r3ad-t0ken"}) {
    SCOPED_TRACE(authorization ? authorization : "no token");
    {
      grpc::ClientContext ctx;
      ctx.set_deadline(DeadlineIn(30));
      if (authorization) ctx.AddMetadata("authorization", authorization);
      pb::ListJobsResponse resp;
      const grpc::Status st = admin->ListJobs(&ctx, pb::ListJobsRequest(), &resp);
      EXPECT_EQ(st.error_code(), StatusCode::PERMISSION_DENIED);
      EXPECT_NE(st.error_message().find("--admin-token-file"), std::string::npos)
          << st.error_message();
    }
    {
      // The call that made a build active for everyone without credentials.
      grpc::ClientContext ctx;
      ctx.set_deadline(DeadlineIn(30));
      if (authorization) ctx.AddMetadata("authorization", authorization);
      pb::StartRegenerationRequest r;
      r.mutable_widths()->set_start_mm(0.1);
      r.mutable_widths()->set_stop_mm(0.1);
      r.mutable_widths()->set_step_mm(0.1);
      r.add_shaft_speed_rpm(1797);
      pb::Job job;
      EXPECT_EQ(admin->StartRegeneration(&ctx, r, &job).error_code(),
                StatusCode::PERMISSION_DENIED);
    }
  }
  // Diagnosis still works with the read token.
  auto stub = pb::Diagnosis::NewStub(s.channel);
  grpc::ClientContext ctx;
  ctx.set_deadline(DeadlineIn(30));
  ctx.AddMetadata("authorization", "Bearer r3ad-t0ken");
  pb::ListDatabasesResponse dbs;
  EXPECT_TRUE(stub->ListDatabases(&ctx, pb::ListDatabasesRequest(), &dbs).ok());
  const std::string log = s.diagd.Log();
  EXPECT_NE(log.find("DatabaseAdmin is disabled"), std::string::npos) << log;
  EXPECT_NE(log.find("mode 0644"), std::string::npos) << log;  // the world-readable warning
  EXPECT_EQ(log.find("r3ad-t0ken"), std::string::npos) << "a token reached the log";
}

// The sync API gave every open stream one of the server's threads (here 2 workers + 8 queue
// + 16 = 26): 200 idle streams made every Diagnose fail RESOURCE_EXHAUSTED. On the callback
// API an idle stream holds no thread.
TEST(Streams, TwoHundredIdleStreamsLeaveDiagnoseServed) {
  Served s;
  ASSERT_NO_FATAL_FAILURE(Serve({"--threads", "2", "--max-queue", "8"}, &s));
  auto stub = pb::Diagnosis::NewStub(s.channel);
  const pb::DiagnoseRequest window = SyntheticWindowRequest(Location::kOuterRace, 0.3, 0.2);
  constexpr int kIdle = 200;
  std::vector<std::unique_ptr<IdleStream>> idle;
  for (int i = 0; i < kIdle; ++i) {
    idle.push_back(std::make_unique<IdleStream>());
    ASSERT_TRUE(idle.back()->Open(stub.get(), window)) << "stream " << i << "\n" << s.diagd.Log();
  }
  // Unary calls from 4 threads at once, while every stream stays open.
  std::atomic<int> ok{0}, failed{0};
  std::string first_error;
  std::mutex mu;
  std::vector<std::thread> callers;
  for (int t = 0; t < 4; ++t) {
    callers.emplace_back([&] {
      for (int i = 0; i < 10; ++i) {
        const grpc::Status st = DiagnoseOnce(stub.get(), window);
        if (st.ok()) {
          ++ok;
        } else {
          ++failed;
          std::lock_guard<std::mutex> lock(mu);
          if (first_error.empty()) first_error = st.error_message();
        }
      }
    });
  }
  for (std::thread& t : callers) t.join();
  EXPECT_EQ(ok.load(), 40);
  EXPECT_EQ(failed.load(), 0) << first_error;
  // Health answers too, and each idle stream still ends cleanly.
  auto health = grpc::health::v1::Health::NewStub(s.channel);
  grpc::ClientContext hctx;
  hctx.set_deadline(DeadlineIn(30));
  grpc::health::v1::HealthCheckResponse hresp;
  ASSERT_TRUE(health->Check(&hctx, grpc::health::v1::HealthCheckRequest(), &hresp).ok());
  EXPECT_EQ(hresp.status(), grpc::health::v1::HealthCheckResponse::SERVING);
  for (auto& st : idle) EXPECT_TRUE(st->Close().ok());
}

TEST(Streams, OneMoreThanMaxStreamsIsRefusedNamingTheFlag) {
  Served s;
  ASSERT_NO_FATAL_FAILURE(Serve({"--max-streams", "3"}, &s));
  auto stub = pb::Diagnosis::NewStub(s.channel);
  const pb::DiagnoseRequest window = SyntheticWindowRequest(Location::kInnerRace, 0.3, 0.2);
  std::vector<std::unique_ptr<IdleStream>> open;
  for (int i = 0; i < 3; ++i) {
    open.push_back(std::make_unique<IdleStream>());
    ASSERT_TRUE(open.back()->Open(stub.get(), window)) << i;
  }
  IdleStream extra;
  EXPECT_FALSE(extra.Open(stub.get(), window));
  const grpc::Status refused = extra.Close();
  EXPECT_EQ(refused.error_code(), StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(refused.error_message().find("--max-streams"), std::string::npos)
      << refused.error_message();
  // Closing one makes room (the server counts it out once the call has ended).
  EXPECT_TRUE(open.back()->Close().ok());
  open.pop_back();
  bool served = false;
  for (const Clock::time_point t0 = Clock::now(); !served && SecondsSince(t0) < 10;) {
    IdleStream again;
    served = again.Open(stub.get(), window);
    again.Close();
    if (!served) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_TRUE(served);
  for (auto& st : open) EXPECT_TRUE(st->Close().ok());
}

TEST(Streams, IdleStreamIsClosedAfterTheTimeoutButABusyOneIsNot) {
  Served s;
  ASSERT_NO_FATAL_FAILURE(Serve({"--stream-idle-timeout-s", "1"}, &s));
  auto stub = pb::Diagnosis::NewStub(s.channel);
  const pb::DiagnoseRequest window = SyntheticWindowRequest(Location::kBall, 0.3, 0.2);
  IdleStream idle, busy;
  ASSERT_TRUE(idle.Open(stub.get(), window));
  ASSERT_TRUE(busy.Open(stub.get(), window));
  // The busy stream sends a window every 0.4 s for 3 s: never idle for 1 s.
  const Clock::time_point t0 = Clock::now();
  while (SecondsSince(t0) < 3) {
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    pb::DiagnoseResponse resp;
    ASSERT_TRUE(busy.stream->Write(window) && busy.stream->Read(&resp)) << SecondsSince(t0);
  }
  EXPECT_TRUE(busy.Close().ok());
  pb::DiagnoseResponse resp;
  EXPECT_FALSE(idle.stream->Read(&resp));  // the server has ended it by now
  const grpc::Status st = idle.stream->Finish();
  EXPECT_EQ(st.error_code(), StatusCode::DEADLINE_EXCEEDED);
  EXPECT_NE(st.error_message().find("--stream-idle-timeout-s"), std::string::npos)
      << st.error_message();
}

// gRPC sets SO_REUSEPORT on Linux by default: a second diagd started on the same port and
// clients alternated between two databases.
TEST(Listen, SecondDiagdOnAPortInUseRefusesToStart) {
  Served s;
  ASSERT_NO_FATAL_FAILURE(Serve({}, &s));
  const std::string db2 = s.dir.File("second.db");
  ASSERT_TRUE(MakeTestDatabase(db2).ok());
  const std::string out = s.dir.File("second.out"), err = s.dir.File("second.err");
  const pid_t pid =
      SpawnProcess(BDX_DIAGD_PATH, {"--db", db2, "--listen", s.diagd.address()}, out, err);
  ASSERT_GT(pid, 0);
  int status = 0;
  pid_t done = 0;
  for (const Clock::time_point t0 = Clock::now(); done == 0 && SecondsSince(t0) < 30;) {
    done = waitpid(pid, &status, WNOHANG);
    if (done == 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (done == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    FAIL() << "the second diagd kept running on " << s.diagd.address();
  }
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0);
  std::ifstream in(err);
  std::stringstream log;
  log << in.rdbuf();
  EXPECT_NE(log.str().find("address in use"), std::string::npos) << log.str();
}

// Every line diagd writes starts with its timestamp: a client string with a newline must not
// start a line of its own.
TEST(Logs, ClientStringsCannotForgeALogLine) {
  Served s;
  ASSERT_NO_FATAL_FAILURE(Serve({"--log-level", "debug"}, &s));
  auto stub = pb::Diagnosis::NewStub(s.channel);
  const std::string forged = "rpc=Diagnose peer=ipv4:10.0.0.1:1 code=OK forged=1";
  pb::DiagnoseRequest req = SyntheticWindowRequest(Location::kOuterRace, 0.3, 0.2);
  req.mutable_window()->set_asset_id("pump-7\n" + forged);  // not registered: its error quotes it
  EXPECT_EQ(DiagnoseOnce(stub.get(), req).error_code(), StatusCode::NOT_FOUND);
  req.mutable_window()->set_asset_id("");
  req.mutable_window()->set_bearing("6205\n" + forged);  // unknown: its error quotes it
  EXPECT_EQ(DiagnoseOnce(stub.get(), req).error_code(), StatusCode::NOT_FOUND);
  req.mutable_window()->set_bearing("");
  req.set_database_version("v1\r\n" + forged);
  EXPECT_EQ(DiagnoseOnce(stub.get(), req).error_code(), StatusCode::NOT_FOUND);
  std::stringstream log(s.diagd.Log());
  int lines = 0, escaped = 0;
  for (std::string line; std::getline(log, line);) {
    if (line.empty()) continue;
    ++lines;
    // spdlog's pattern starts every line with the UTC time ("2026-...").
    EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(line[0]))) << "a forged line: " << line;
    escaped += line.find("\\n" + forged) != std::string::npos;
  }
  EXPECT_GT(lines, 3);
  EXPECT_EQ(escaped, 3) << s.diagd.Log();  // each one logged, escaped, on its own line
}

pb::StartRegenerationRequest SlowRowRequest(double duration_s, double rate_hz) {
  // An inner pit at 30,000 rpm on a 100 kHz record: small steps over a fast pit and many
  // retained ring modes make one row take tens of seconds.
  pb::StartRegenerationRequest r;
  r.mutable_widths()->set_start_mm(0.5);
  r.mutable_widths()->set_stop_mm(0.5);
  r.mutable_widths()->set_step_mm(0.1);
  r.add_shaft_speed_rpm(30000);
  r.add_locations(pb::LOCATION_INNER_RACE);
  r.set_healthy_rows(0);
  r.set_duration_s(duration_s);
  r.set_sample_rate_hz(rate_hz);
  return r;
}

TEST(Regeneration, RowBeyondTheSampleCapIsRefusedNamingTheFields) {
  Served s;
  ASSERT_NO_FATAL_FAILURE(Serve({}, &s));
  auto admin = pb::DatabaseAdmin::NewStub(s.channel);
  grpc::ClientContext ctx;
  ctx.set_deadline(DeadlineIn(30));
  pb::Job job;
  // 30 s at 100 kHz: 3 M samples a row (the 60-s 1-MHz row took 1 GB).
  const grpc::Status st = admin->StartRegeneration(&ctx, SlowRowRequest(30, 100000), &job);
  EXPECT_EQ(st.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("duration_s * sample_rate_hz"), std::string::npos)
      << st.error_message();
  grpc::ClientContext ctx2;
  ctx2.set_deadline(DeadlineIn(30));
  pb::ListJobsResponse jobs;
  ASSERT_TRUE(admin->ListJobs(&ctx2, pb::ListJobsRequest(), &jobs).ok());
  EXPECT_EQ(jobs.jobs_size(), 0);
}

// A row in progress stops at CancelJob and at SIGTERM, instead of running to its end.
TEST(Regeneration, CancelAndShutdownStopARowInProgress) {
  Served s;
  ASSERT_NO_FATAL_FAILURE(Serve({"--workers", "1", "--shutdown-grace-s", "1"}, &s));
  auto admin = pb::DatabaseAdmin::NewStub(s.channel);
  auto start = [&](pb::Job* job) {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    return admin->StartRegeneration(&ctx, SlowRowRequest(20, 100000), job);
  };
  auto get = [&](const std::string& id) {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    pb::GetJobRequest req;
    req.set_id(id);
    pb::Job job;
    EXPECT_TRUE(admin->GetJob(&ctx, req, &job).ok());
    return job;
  };
  pb::Job job;
  ASSERT_TRUE(start(&job).ok());
  std::this_thread::sleep_for(std::chrono::seconds(1));  // the row is being simulated
  {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    pb::CancelJobRequest req;
    req.set_id(job.id());
    pb::Job resp;
    ASSERT_TRUE(admin->CancelJob(&ctx, req, &resp).ok());
  }
  const Clock::time_point cancelled_at = Clock::now();
  while (get(job.id()).state() == pb::JOB_STATE_RUNNING && SecondsSince(cancelled_at) < 30) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(get(job.id()).state(), pb::JOB_STATE_CANCELLED);
  EXPECT_LT(SecondsSince(cancelled_at), 3.0) << "the cancel waited for the row";

  // SIGTERM while the next such row runs: diagd exits within the grace and a little more.
  pb::Job second;
  ASSERT_TRUE(start(&second).ok());
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const Clock::time_point term_at = Clock::now();
  const int status = s.diagd.SignalAndWait(SIGTERM);
  ASSERT_TRUE(WIFEXITED(status)) << s.diagd.Log();
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_LT(SecondsSince(term_at), 4.0) << "shutdown waited for the row";
}

}  // namespace
}  // namespace bdx::testing
