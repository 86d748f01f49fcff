// The load-balanced deployment (compose profile "lb") on loopback: Debian's nginx running the
// shipped deploy/nginx-grpc.conf (its host names mapped to loopback) in front of three real
// diagd (the writer and two replicas). Diagnose is spread over all three and survives the
// loss of one; an idle DiagnoseStream outlives every nginx timeout and is ended by diagd's
// idle timeout, with diagd's status. Skipped when nginx is absent.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>

#include "bearingdx/v1/diagnosis.grpc.pb.h"
#include "tests/nginx_process.h"
#include "tests/service_process.h"
#include "tests/service_test_db.h"

namespace bdx::testing {
namespace {

namespace pb = bearingdx::v1;
using grpc::StatusCode;
using Clock = std::chrono::steady_clock;

#define SKIP_WITHOUT_NGINX()                                                                     \
  if (access(kNginxPath, X_OK) != 0) {                                                           \
    GTEST_SKIP() << "nginx not installed (Debian package nginx-light or nginx): " << kNginxPath; \
  }

TEST(DeployNginx, LoadBalancerSpreadsDiagnoseAndSurvivesTheLossOfOneReplica) {
  SKIP_WITHOUT_NGINX();
  TempDir dir;
  std::array<std::vector<std::string>, 3> args;
  for (int i = 0; i < 3; ++i) {
    const std::string db = dir.File("db" + std::to_string(i) + ".db");
    ASSERT_TRUE(MakeTestDatabase(db).ok());
    args[i] = {"--db", db, "--threads", "1"};
  }
  LbDeployment lb;
  std::string error;
  ASSERT_TRUE(lb.Start(dir.path(), args, 1.0, &error)) << error;

  const pb::DiagnoseRequest req = SyntheticWindowRequest(Location::kInnerRace, 0.3, 0.5);
  auto stub =
      pb::Diagnosis::NewStub(grpc::CreateChannel(lb.address(), grpc::InsecureChannelCredentials()));
  // One Diagnose through nginx, retried on UNAVAILABLE at most `max_tries` times.
  int retries = 0;
  auto diagnose = [&](int max_tries) {
    grpc::Status s;
    for (int t = 0; t < max_tries; ++t) {
      grpc::ClientContext ctx;
      ctx.set_deadline(DeadlineIn(30));
      pb::DiagnoseResponse resp;
      s = stub->Diagnose(&ctx, req, &resp);
      if (s.ok()) {
        EXPECT_EQ(resp.location(), pb::LOCATION_INNER_RACE);
        EXPECT_EQ(resp.database_version(), "test-build-1");
        return s;
      }
      if (s.error_code() != StatusCode::UNAVAILABLE) return s;
      ++retries;
    }
    return s;
  };

  for (int i = 0; i < 12; ++i) {
    grpc::Status s = diagnose(1);
    ASSERT_TRUE(s.ok()) << i << ": " << s.error_code() << " " << s.error_message() << "\n"
                        << lb.nginx.Log();
  }
  // Round robin: the writer and both replicas served.
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(LoggedCalls(lb.diagd[i], "Diagnose"), 0) << LbDeployment::kNames[i];
  }

  // Replica 1 dies without warning; every request is still answered, by the other two.
  const int before = LoggedCalls(lb.diagd[0], "Diagnose") + LoggedCalls(lb.diagd[2], "Diagnose");
  const int status = lb.diagd[1].SignalAndWait(SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(status));
  for (int i = 0; i < 12; ++i) {
    grpc::Status s = diagnose(3);
    ASSERT_TRUE(s.ok()) << i << ": " << s.error_code() << " " << s.error_message() << "\n"
                        << lb.nginx.Log();
  }
  EXPECT_LE(retries, 3) << "nginx should fail over by itself (grpc_next_upstream)";
  EXPECT_GE(LoggedCalls(lb.diagd[0], "Diagnose") + LoggedCalls(lb.diagd[2], "Diagnose") - before,
            12);
}

// deploy/nginx-grpc.conf (what the compose "lb" profile mounts into nginx:1.22) is accepted by
// `nginx -t` once its replica host names point at loopback.
TEST(DeployNginx, ShippedConfigIsAcceptedByNginx) {
  SKIP_WITHOUT_NGINX();
  TempDir dir;
  std::string conf, error;
  ASSERT_TRUE(ShippedNginxServerConf(BDX_DEPLOY_DIR "/nginx-grpc.conf",
                                     {{"diagd", "127.0.0.1:1"},
                                      {"diagd-replica-1", "127.0.0.1:2"},
                                      {"diagd-replica-2", "127.0.0.1:3"}},
                                     FreeLoopbackPort(), 1.0, &conf, &error))
      << error;
  std::ofstream(dir.File("default.conf")) << conf;
  {
    std::ofstream out(dir.File("nginx.conf"));
    out << "pid " << dir.path() << "/nginx.pid;\nerror_log " << dir.path() << "/err.log;\n"
        << "events {}\nhttp {\n  include " << dir.File("default.conf") << ";\n}\n";
  }
  CommandResult r = RunCommand(
      kNginxPath, {"-t", "-e", dir.File("err.log"), "-p", dir.path(), "-c", dir.File("nginx.conf")},
      dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

// An idle DiagnoseStream through nginx lives until diagd's --stream-idle-timeout-s ends it.
// Time runs 100 times faster: every timeout of the shipped file, and nginx's defaults for the
// ones it leaves unset (60 s → 0.6 s), are scaled by 1/100, and diagd's idle timeout is the
// compose file's 300 s scaled (3 s). The stream idles 2.5 s (250 s: past every 60-s default),
// answers again, and then ends with diagd's DEADLINE_EXCEEDED, not an nginx error.
TEST(DeployNginx, IdleStreamOutlivesNginxTimeoutsAndEndsWithDiagdsIdleTimeout) {
  SKIP_WITHOUT_NGINX();
  constexpr double kScale = 0.01;
  TempDir dir;
  const std::string db = dir.File("test.db");
  ASSERT_TRUE(MakeTestDatabase(db).ok());
  std::array<std::vector<std::string>, 3> args;
  for (auto& a : args) a = {"--db", db, "--threads", "1", "--stream-idle-timeout-s", "3"};
  LbDeployment lb;
  std::string error;
  ASSERT_TRUE(lb.Start(dir.path(), args, kScale, &error)) << error;

  auto stub =
      pb::Diagnosis::NewStub(grpc::CreateChannel(lb.address(), grpc::InsecureChannelCredentials()));
  grpc::ClientContext ctx;
  ctx.set_deadline(DeadlineIn(60));
  auto stream = stub->DiagnoseStream(&ctx);
  pb::DiagnoseRequest req = SyntheticWindowRequest(Location::kInnerRace, 0.3, 0.5);
  pb::DiagnoseResponse resp;
  for (int i = 0; i < 2; ++i) {
    req.set_sequence(i + 1);
    ASSERT_TRUE(stream->Write(req)) << i << "\n" << lb.nginx.Log();
    ASSERT_TRUE(stream->Read(&resp)) << i << "\n" << lb.nginx.Log();
    EXPECT_EQ(resp.error_code(), 0) << resp.error_message();
    EXPECT_EQ(resp.sequence(), i + 1);
    EXPECT_EQ(resp.location(), pb::LOCATION_INNER_RACE);
    if (i == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  }
  // Now idle until diagd closes the stream (3 s, checked every 0.75 s: by 3.75 s).
  const Clock::time_point idle_since = Clock::now();
  EXPECT_FALSE(stream->Read(&resp));
  const double idle_s = std::chrono::duration<double>(Clock::now() - idle_since).count();
  grpc::Status s = stream->Finish();
  EXPECT_EQ(s.error_code(), StatusCode::DEADLINE_EXCEEDED)
      << s.error_code() << " " << s.error_message() << "\n"
      << lb.nginx.Log();
  EXPECT_NE(s.error_message().find("--stream-idle-timeout-s"), std::string::npos)
      << s.error_message();
  EXPECT_GE(idle_s, 2.9);
  EXPECT_LE(idle_s, 6.0);
}

}  // namespace
}  // namespace bdx::testing
