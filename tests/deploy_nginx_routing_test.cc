// DatabaseAdmin through the shipped nginx configuration (deploy/nginx-grpc.conf, compose
// profile "lb"): calls reach the writer alone, are never replayed on a replica (with the
// writer gone they fail UNAVAILABLE, and Diagnosis goes on); the replicas (--read-only
// --reload-interval-s) serve the build a regeneration through nginx activates, also from a
// read-only mount of the writer's folder. Real nginx and real diagd on loopback; the nginx
// tests are skipped when nginx is absent.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "bearingdx/v1/database_admin.grpc.pb.h"
#include "bearingdx/v1/diagnosis.grpc.pb.h"
#include "tests/nginx_process.h"
#include "tests/service_process.h"
#include "tests/service_test_db.h"

namespace bdx::testing {
namespace {

namespace pb = bearingdx::v1;
using grpc::StatusCode;

constexpr const char* kAdminMethods[] = {"StartRegeneration", "GetJob",    "ListJobs",
                                         "WatchJob",          "CancelJob", "ActivateDatabase",
                                         "DeleteDatabase"};

int AdminCalls(const DiagdProcess& d) {
  int n = 0;
  for (const char* m : kAdminMethods) n += LoggedCalls(d, m);
  return n;
}

class Clients {
 public:
  explicit Clients(const std::string& address)
      : channel_(grpc::CreateChannel(address, grpc::InsecureChannelCredentials())),
        admin_(pb::DatabaseAdmin::NewStub(channel_)),
        diagnosis_(pb::Diagnosis::NewStub(channel_)) {}
  grpc::Status Start(const pb::StartRegenerationRequest& r, pb::Job* job) {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    return admin_->StartRegeneration(&ctx, r, job);
  }
  grpc::Status Get(const std::string& id, pb::Job* job) {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    pb::GetJobRequest req;
    req.set_id(id);
    return admin_->GetJob(&ctx, req, job);
  }
  grpc::Status List(pb::ListJobsResponse* jobs) {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    return admin_->ListJobs(&ctx, pb::ListJobsRequest(), jobs);
  }
  grpc::Status Diagnose(pb::DiagnoseResponse* resp) {
    static const pb::DiagnoseRequest req = SyntheticWindowRequest(Location::kInnerRace, 0.3, 0.5);
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    return diagnosis_->Diagnose(&ctx, req, resp);
  }
  // Polls GetJob until the job ends (up to `timeout_s`); its last state.
  pb::Job WaitForEnd(const std::string& id, double timeout_s) {
    pb::Job job;
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
    while (std::chrono::steady_clock::now() < deadline) {
      if (Get(id, &job).ok() && job.state() != pb::JOB_STATE_QUEUED &&
          job.state() != pb::JOB_STATE_RUNNING) {
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return job;
  }

 private:
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<pb::DatabaseAdmin::Stub> admin_;
  std::unique_ptr<pb::Diagnosis::Stub> diagnosis_;
};

// Writer and replicas on one file. The replicas here are ordinary diagd (they would answer
// DatabaseAdmin): only the routing keeps admin calls off them.
TEST(DeployNginxRouting, AdminCallsReachTheWriterOnlyAndAreNeverReplayed) {
  if (access(kNginxPath, X_OK) != 0) GTEST_SKIP() << "nginx not installed: " << kNginxPath;
  TempDir dir;
  const std::string db = dir.File("shared.db");
  ASSERT_TRUE(MakeTestDatabase(db).ok());
  std::array<std::vector<std::string>, 3> args;
  for (auto& a : args) a = {"--db", db, "--threads", "1", "--workers", "1"};
  LbDeployment lb;
  std::string error;
  ASSERT_TRUE(lb.Start(dir.path(), args, 1.0, &error)) << error;
  Clients through(lb.address());

  pb::Job job;
  grpc::Status s = through.Start(TinyRegenerationRequest("regen-routing", 0.1), &job);
  ASSERT_TRUE(s.ok()) << s.error_code() << " " << s.error_message() << "\n" << lb.nginx.Log();
  for (int i = 0; i < 6; ++i) {
    pb::ListJobsResponse jobs;
    ASSERT_TRUE(through.List(&jobs).ok());
    ASSERT_TRUE(through.Get(job.id(), &job).ok());
  }
  pb::DiagnoseResponse resp;
  for (int i = 0; i < 12; ++i) ASSERT_TRUE(through.Diagnose(&resp).ok()) << i;
  // Every admin call at the writer, none at a replica; Diagnosis at all three.
  EXPECT_EQ(LoggedCalls(lb.diagd[0], "StartRegeneration"), 1) << lb.diagd[0].Log();
  EXPECT_EQ(AdminCalls(lb.diagd[0]), 13);
  for (int i = 0; i < 3; ++i) {
    if (i > 0) {
      EXPECT_EQ(AdminCalls(lb.diagd[i]), 0) << lb.diagd[i].Log();
    }
    EXPECT_GT(LoggedCalls(lb.diagd[i], "Diagnose"), 0) << LbDeployment::kNames[i];
  }
  // One StartRegeneration, one job.
  Clients writer(lb.diagd[0].address());
  pb::ListJobsResponse jobs;
  ASSERT_TRUE(writer.List(&jobs).ok());
  EXPECT_EQ(jobs.jobs_size(), 1);

  // The writer dies: an admin call through nginx fails UNAVAILABLE instead of landing on a
  // replica (which would start a second writer of the file); Diagnosis carries on.
  ASSERT_TRUE(WIFSIGNALED(lb.diagd[0].SignalAndWait(SIGKILL)));
  s = through.Start(TinyRegenerationRequest("regen-after-writer", 0.1), &job);
  EXPECT_EQ(s.error_code(), StatusCode::UNAVAILABLE) << s.error_message();
  EXPECT_NE(s.error_message().find("writer"), std::string::npos) << s.error_message();
  s = through.List(&jobs);
  EXPECT_EQ(s.error_code(), StatusCode::UNAVAILABLE) << s.error_message();
  for (int i = 0; i < 6; ++i) {
    s = through.Diagnose(&resp);
    EXPECT_TRUE(s.ok()) << i << ": " << s.error_code() << " " << s.error_message();
  }
  for (int i = 1; i < 3; ++i) EXPECT_EQ(AdminCalls(lb.diagd[i]), 0) << lb.diagd[i].Log();
}

// The deployment as composed: replicas --read-only --reload-interval-s on the writer's file.
// A regeneration started through nginx runs on the writer; within the reload interval every
// Diagnose through nginx answers from the new build, with no restart. A replica asked directly
// refuses DatabaseAdmin (FAILED_PRECONDITION).
TEST(DeployNginxRouting, ReplicasServeTheBuildTheWriterActivates) {
  if (access(kNginxPath, X_OK) != 0) GTEST_SKIP() << "nginx not installed: " << kNginxPath;
  if (!DiagdHasFlag(BDX_DIAGD_PATH, "read-only") ||
      !DiagdHasFlag(BDX_DIAGD_PATH, "reload-interval-s")) {
    GTEST_SKIP() << "this diagd lacks --read-only / --reload-interval-s (issue 13's database "
                    "lifecycle work)";
  }
  TempDir dir;
  const std::string db = dir.File("shared.db");
  ASSERT_TRUE(MakeTestDatabase(db).ok());
  std::array<std::vector<std::string>, 3> args;
  args[0] = {"--db", db, "--threads", "1", "--workers", "1"};
  for (int i = 1; i < 3; ++i) {
    args[i] = {"--db", db, "--threads", "1", "--read-only=true", "--reload-interval-s", "1"};
  }
  LbDeployment lb;
  std::string error;
  ASSERT_TRUE(lb.Start(dir.path(), args, 1.0, &error)) << error;
  Clients through(lb.address());
  pb::DiagnoseResponse resp;
  ASSERT_TRUE(through.Diagnose(&resp).ok());
  EXPECT_EQ(resp.database_version(), "test-build-1");

  pb::Job job;
  grpc::Status s = through.Start(TinyRegenerationRequest("regen-2", 0.1), &job);
  ASSERT_TRUE(s.ok()) << s.error_code() << " " << s.error_message();
  job = through.WaitForEnd(job.id(), 300);
  ASSERT_EQ(job.state(), pb::JOB_STATE_SUCCEEDED) << job.error_message();

  // Within the reload interval (1 s; allow 10): nine calls in a row on regen-2, three rounds.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  int in_a_row = 0;
  while (in_a_row < 9 && std::chrono::steady_clock::now() < deadline) {
    ASSERT_TRUE(through.Diagnose(&resp).ok());
    in_a_row = resp.database_version() == "regen-2" ? in_a_row + 1 : 0;
    if (in_a_row == 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(in_a_row, 9) << "a replica still serves " << resp.database_version();
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(LoggedCalls(lb.diagd[i], "Diagnose"), 0) << LbDeployment::kNames[i];
  }
  for (int i = 1; i < 3; ++i) {
    Clients direct(lb.diagd[i].address());
    pb::ListJobsResponse jobs;
    s = direct.List(&jobs);
    EXPECT_EQ(s.error_code(), StatusCode::FAILED_PRECONDITION) << s.error_message();
    EXPECT_NE(s.error_message().find("read-only"), std::string::npos) << s.error_message();
  }
}

// The compose replica exactly: the database folder mounted read-only for it (a private mount
// namespace: `unshare --mount`, then a read-only bind mount of the folder over itself) while
// the writer writes it. The replica opens the live WAL file read-only (not as immutable), and
// a build the writer activates is served by the replica within its reload interval.
// Skipped where mount namespaces are not allowed (not root, or a container that forbids it).
TEST(DeployReplicas, ReplicaOnAReadOnlyMountLoadsTheWritersNewBuild) {
  TempDir dir;
  const std::string data = dir.File("data");
  std::filesystem::create_directories(data);
  const std::string db = data + "/shared.db";
  ASSERT_TRUE(MakeTestDatabase(db).ok());
  const std::string ro_mount =
      "mount --bind " + data + " " + data + " && mount -o remount,bind,ro " + data + " && ";
  CommandResult probe = RunCommand(
      "/usr/bin/unshare",
      {"--mount", "--propagation", "private", "/bin/sh", "-c", ro_mount + "! touch " + data + "/x"},
      dir.path());
  if (probe.exit_code != 0) {
    GTEST_SKIP() << "cannot mount a read-only folder in a private mount namespace here: "
                 << probe.err;
  }
  DiagdProcess writer, replica;
  std::string error;
  ASSERT_TRUE(writer.Start(BDX_DIAGD_PATH, {"--db", db, "--threads", "1", "--workers", "1"},
                           dir.path(), &error))
      << error;
  // unshare → sh → exec diagd: the pid DiagdProcess holds is diagd's own.
  ASSERT_TRUE(replica.Start("/usr/bin/unshare",
                            {"--mount", "--propagation", "private", "/bin/sh", "-c",
                             ro_mount + "exec \"$@\"", "sh", BDX_DIAGD_PATH, "--db", db,
                             "--threads", "1", "--read-only=true", "--reload-interval-s", "1"},
                            dir.path(), &error))
      << error;
  EXPECT_EQ(replica.Log().find("immutable"), std::string::npos) << replica.Log();
  Clients to_writer(writer.address()), to_replica(replica.address());
  pb::Job job;
  grpc::Status s = to_writer.Start(TinyRegenerationRequest("regen-ro-mount", 0.1), &job);
  ASSERT_TRUE(s.ok()) << s.error_message();
  job = to_writer.WaitForEnd(job.id(), 300);
  ASSERT_EQ(job.state(), pb::JOB_STATE_SUCCEEDED) << job.error_message();
  pb::DiagnoseResponse resp;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  do {
    ASSERT_TRUE(to_replica.Diagnose(&resp).ok());
    if (resp.database_version() == "regen-ro-mount") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  } while (std::chrono::steady_clock::now() < deadline);
  EXPECT_EQ(resp.database_version(), "regen-ro-mount") << replica.Log();
  pb::ListJobsResponse jobs;
  EXPECT_EQ(to_replica.List(&jobs).error_code(), StatusCode::FAILED_PRECONDITION);
}

}  // namespace
}  // namespace bdx::testing
