// Integration: regeneration jobs on a real diagd on loopback (bearingdx.v1.DatabaseAdmin and
// diagctl db regenerate / jobs). The jobs run the real simulator and feature chain on tiny
// grids (a few rows of 0.2 s), so each test takes seconds.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "bearingdx/v1/database_admin.grpc.pb.h"
#include "bearingdx/v1/diagnosis.grpc.pb.h"
#include "engine/core/bearing.h"
#include "engine/store/database.h"
#include "tests/service_process.h"
#include "tests/service_test_db.h"

namespace bdx::testing {
namespace {

namespace pb = bearingdx::v1;
using grpc::StatusCode;

// A 0.5 s window of the synthetic inner-race model at 12 kHz.
pb::DiagnoseRequest Window() { return SyntheticWindowRequest(Location::kInnerRace, 0.3, 0.5, 7); }

std::string IntegrityCheck(const std::string& path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return "cannot open";
  }
  std::string result;
  sqlite3_exec(
      db, "PRAGMA integrity_check",
      [](void* out, int, char** values, char**) {
        *static_cast<std::string*>(out) += values[0] ? values[0] : "";
        return 0;
      },
      &result, nullptr);
  sqlite3_close(db);
  return result;
}

class JobsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_path_ = dir_.File("jobs.db");
    Status s = MakeTestDatabase(db_path_, "test-build-1");
    ASSERT_TRUE(s.ok()) << s.ToString();
  }

  void StartDiagd(std::vector<std::string> extra = {}) {
    diagd_ = std::make_unique<DiagdProcess>();
    std::vector<std::string> args = {"--db", db_path_, "--threads", "2", "--workers", "1"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::string error;
    ASSERT_TRUE(diagd_->Start(BDX_DIAGD_PATH, args, dir_.path(), &error)) << error;
    channel_ = diagd_->Connect();
    ASSERT_NE(channel_, nullptr) << diagd_->Log();
    admin_ = pb::DatabaseAdmin::NewStub(channel_);
    diag_ = pb::Diagnosis::NewStub(channel_);
  }

  grpc::Status StartJob(const pb::StartRegenerationRequest& r, pb::Job* job) {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    return admin_->StartRegeneration(&ctx, r, job);
  }
  pb::Job Get(const std::string& id) {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    pb::GetJobRequest req;
    req.set_id(id);
    pb::Job job;
    grpc::Status s = admin_->GetJob(&ctx, req, &job);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return job;
  }
  // Every update WatchJob streams, until the job ends (bounded by a 120 s deadline).
  std::vector<pb::Job> Watch(const std::string& id) {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(120));
    pb::WatchJobRequest req;
    req.set_id(id);
    auto reader = admin_->WatchJob(&ctx, req);
    std::vector<pb::Job> updates;
    pb::Job job;
    while (reader->Read(&job)) updates.push_back(job);
    grpc::Status s = reader->Finish();
    EXPECT_TRUE(s.ok()) << s.error_message();
    return updates;
  }
  std::string ActiveVersion() {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    pb::DatabaseStatus st;
    grpc::Status s = diag_->GetDatabaseStatus(&ctx, pb::GetDatabaseStatusRequest(), &st);
    EXPECT_TRUE(s.ok()) << s.error_message();
    return st.version();
  }
  grpc::Status Diagnose(pb::DiagnoseResponse* resp) {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    return diag_->Diagnose(&ctx, window_, resp);
  }

  TempDir dir_;
  std::string db_path_;
  std::unique_ptr<DiagdProcess> diagd_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<pb::DatabaseAdmin::Stub> admin_;
  std::unique_ptr<pb::Diagnosis::Stub> diag_;
  pb::DiagnoseRequest window_ = Window();
};

TEST_F(JobsTest, JobRunsToCompletionActivatesItsBuildAndDiagnoseUsesIt) {
  StartDiagd();
  ASSERT_EQ(ActiveVersion(), "test-build-1");
  pb::Job job;
  grpc::Status s = StartJob(TinyRegenerationRequest("regen-1"), &job);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_FALSE(job.id().empty());
  EXPECT_EQ(job.rows_total(), 5);  // 1 healthy + 2 locations × 2 widths
  // The stored request carries the defaults it ran with.
  EXPECT_EQ(job.request().sample_rate_hz(), 12000);
  EXPECT_EQ(job.request().seed(), 1u);

  const std::vector<pb::Job> updates = Watch(job.id());
  ASSERT_FALSE(updates.empty());
  int64_t last_done = -1;
  for (const pb::Job& u : updates) {
    EXPECT_GE(u.rows_done(), last_done) << "progress went backwards";
    last_done = u.rows_done();
  }
  const pb::Job& final_job = updates.back();
  EXPECT_EQ(final_job.state(), pb::JOB_STATE_SUCCEEDED) << final_job.error_message();
  EXPECT_EQ(final_job.rows_done(), 5);
  EXPECT_EQ(final_job.database_version(), "regen-1");
  EXPECT_TRUE(final_job.has_finished());

  EXPECT_EQ(ActiveVersion(), "regen-1");
  pb::DiagnoseResponse resp;
  s = Diagnose(&resp);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(resp.database_version(), "regen-1");

  // Listed and described; the old build is still reachable by version.
  grpc::ClientContext ctx;
  pb::ListJobsResponse list;
  ASSERT_TRUE(admin_->ListJobs(&ctx, pb::ListJobsRequest(), &list).ok());
  ASSERT_EQ(list.jobs_size(), 1);
  EXPECT_EQ(list.jobs(0).id(), job.id());
  EXPECT_EQ(Get(job.id()).state(), pb::JOB_STATE_SUCCEEDED);
  CommandResult r = RunCommand(
      BDX_DIAGCTL_PATH, {"--server", diagd_->address(), "jobs", "list", "--json"}, dir_.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"state\":\"succeeded\""), std::string::npos) << r.out;
  r = RunCommand(BDX_DIAGCTL_PATH, {"--server", diagd_->address(), "jobs", "get", job.id()},
                 dir_.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("regen-1"), std::string::npos) << r.out;
  // Cancelling an ended job is refused.
  grpc::ClientContext cctx;
  pb::CancelJobRequest cancel;
  cancel.set_id(job.id());
  pb::Job cancelled;
  EXPECT_EQ(admin_->CancelJob(&cctx, cancel, &cancelled).error_code(),
            StatusCode::FAILED_PRECONDITION);
}

TEST_F(JobsTest, BadRequestsNameTheFieldAndUnknownBearingIsNotFound) {
  StartDiagd();
  pb::StartRegenerationRequest r = TinyRegenerationRequest("bad");
  r.mutable_widths()->set_step_mm(0);
  pb::Job job;
  grpc::Status s = StartJob(r, &job);
  EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("step_mm"), std::string::npos) << s.error_message();
  r = TinyRegenerationRequest("bad");
  r.clear_shaft_speed_rpm();
  s = StartJob(r, &job);
  EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("shaft_speeds_rpm"), std::string::npos) << s.error_message();
  r = TinyRegenerationRequest("bad");
  r.set_bearing("9999-ZZ");
  EXPECT_EQ(StartJob(r, &job).error_code(), StatusCode::NOT_FOUND);
  r = TinyRegenerationRequest("bad");
  r.set_calibration_json("[1,2]");
  EXPECT_EQ(StartJob(r, &job).error_code(), StatusCode::INVALID_ARGUMENT);
  r = TinyRegenerationRequest("bad");
  r.set_calibration_json(R"({"simulator":{"rayleigh_gamma":1}})");
  s = StartJob(r, &job);
  EXPECT_EQ(s.error_code(), StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(s.error_message().find("rayleigh_gamma"), std::string::npos) << s.error_message();
  // Nothing was started.
  grpc::ClientContext ctx;
  pb::ListJobsResponse list;
  ASSERT_TRUE(admin_->ListJobs(&ctx, pb::ListJobsRequest(), &list).ok());
  EXPECT_EQ(list.jobs_size(), 0);
}

TEST_F(JobsTest, CancelStopsTheJobAndThePreviousBuildStaysActive) {
  StartDiagd({"--max-jobs", "1", "--job-batch-rows", "1"});
  pb::Job job;
  // 1 healthy + 2 × 20 widths: far longer than the test waits.
  ASSERT_TRUE(StartJob(TinyRegenerationRequest("long-1", 2.0), &job).ok());
  // A second job beyond --max-jobs is refused while the first runs.
  pb::Job second;
  grpc::Status s = StartJob(TinyRegenerationRequest("long-2"), &second);
  EXPECT_EQ(s.error_code(), StatusCode::RESOURCE_EXHAUSTED) << s.error_message();
  EXPECT_NE(s.error_message().find("--max-jobs"), std::string::npos) << s.error_message();

  for (int i = 0; i < 600 && Get(job.id()).rows_done() < 1; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  CommandResult r = RunCommand(
      BDX_DIAGCTL_PATH, {"--server", diagd_->address(), "jobs", "cancel", job.id()}, dir_.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::vector<pb::Job> updates = Watch(job.id());
  ASSERT_FALSE(updates.empty());
  EXPECT_EQ(updates.back().state(), pb::JOB_STATE_CANCELLED);
  EXPECT_LT(updates.back().rows_done(), updates.back().rows_total());
  EXPECT_EQ(ActiveVersion(), "test-build-1");
  // The job's build is cancelled, not active.
  std::unique_ptr<Database> db;
  DatabaseOptions o;
  o.read_only = true;
  ASSERT_TRUE(Database::Open(db_path_, o, &db).ok());
  BuildInfo info;
  ASSERT_TRUE(db->GetBuildByVersion("long-1", &info).ok());
  EXPECT_EQ(info.state, BuildState::kCancelled);
  EXPECT_FALSE(info.active);
  // A new job may start now.
  EXPECT_TRUE(StartJob(TinyRegenerationRequest("after-cancel", 0.1, 0), &second).ok());
  EXPECT_EQ(Watch(second.id()).back().state(), pb::JOB_STATE_SUCCEEDED);
}

TEST_F(JobsTest, SigkillMidJobLeavesThePreviousBuildActiveAndTheJobResumesOnRestart) {
  StartDiagd({"--job-batch-rows", "1"});
  pb::Job job;
  // 2 healthy + 2 locations × 4 widths = 10 rows.
  ASSERT_TRUE(StartJob(TinyRegenerationRequest("resumed-1", 0.4, 2), &job).ok());
  ASSERT_EQ(job.rows_total(), 10);
  int64_t done = 0;
  for (int i = 0; i < 1200 && (done = Get(job.id()).rows_done()) < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  ASSERT_GE(done, 2);
  diagd_->SignalAndWait(SIGKILL);
  diagd_.reset();

  EXPECT_EQ(IntegrityCheck(db_path_), "ok");
  {
    std::unique_ptr<Database> db;
    DatabaseOptions o;
    o.read_only = true;
    ASSERT_TRUE(Database::Open(db_path_, o, &db).ok());
    BuildInfo active, partial;
    ASSERT_TRUE(db->GetActiveBuild("6205-2RS", &active).ok());
    EXPECT_EQ(active.version, "test-build-1");
    ASSERT_TRUE(db->GetBuildByVersion("resumed-1", &partial).ok());
    EXPECT_EQ(partial.state, BuildState::kBuilding);
    EXPECT_FALSE(partial.active);
    EXPECT_GE(partial.row_count, 2);
    JobRecord record;
    ASSERT_TRUE(db->GetJob(std::stoll(job.id()), &record).ok());
    EXPECT_EQ(record.state, JobState::kRunning);
  }

  StartDiagd({"--job-batch-rows", "1"});
  const std::vector<pb::Job> updates = Watch(job.id());
  ASSERT_FALSE(updates.empty());
  EXPECT_EQ(updates.back().state(), pb::JOB_STATE_SUCCEEDED) << updates.back().error_message();
  EXPECT_EQ(updates.back().rows_done(), 10);
  EXPECT_NE(diagd_->Log().find("already committed"), std::string::npos) << diagd_->Log();
  EXPECT_EQ(ActiveVersion(), "resumed-1");
  diagd_->SignalAndWait(SIGTERM);
  EXPECT_EQ(IntegrityCheck(db_path_), "ok");
  std::unique_ptr<Database> db;
  DatabaseOptions o;
  o.read_only = true;
  ASSERT_TRUE(Database::Open(db_path_, o, &db).ok());
  BuildInfo info;
  ASSERT_TRUE(db->GetBuildByVersion("resumed-1", &info).ok());
  EXPECT_EQ(info.state, BuildState::kComplete);
  EXPECT_EQ(info.row_count, 10);
}

TEST_F(JobsTest, ACalibratedRegenerationStoresItsCalibrationWithTheBuild) {
  StartDiagd();
  pb::StartRegenerationRequest r = TinyRegenerationRequest("calibrated-1", 0.1, 0);
  const std::string calibration =
      R"({"kind":"bdx_calibration/1","fitted_on":"healthy recording",)"
      R"("simulator":{"rayleigh_alpha_1_s":64,"rayleigh_beta_s":7.6e-07,)"
      R"("support_radial_stiffness_n_m":1.8e8,"support_tangential_stiffness_n_m":1.8e8}})";
  r.set_calibration_json(calibration);
  pb::Job job;
  grpc::Status s = StartJob(r, &job);
  ASSERT_TRUE(s.ok()) << s.error_message();
  EXPECT_EQ(Watch(job.id()).back().state(), pb::JOB_STATE_SUCCEEDED);
  diagd_->SignalAndWait(SIGTERM);
  std::unique_ptr<Database> db;
  DatabaseOptions o;
  o.read_only = true;
  ASSERT_TRUE(Database::Open(db_path_, o, &db).ok());
  BuildInfo info;
  ASSERT_TRUE(db->GetBuildByVersion("calibrated-1", &info).ok());
  EXPECT_EQ(info.calibration_json, calibration);
  EXPECT_TRUE(info.active);
}

TEST_F(JobsTest, SigtermMidJobLeavesItResumableAndRestartFinishesIt) {
  StartDiagd({"--job-batch-rows", "1"});
  pb::Job job;
  ASSERT_TRUE(StartJob(TinyRegenerationRequest("interrupted-1", 0.4, 2), &job).ok());
  for (int i = 0; i < 1200 && Get(job.id()).rows_done() < 1; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  const int status = diagd_->SignalAndWait(SIGTERM);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << diagd_->Log();
  diagd_.reset();
  {
    std::unique_ptr<Database> db;
    DatabaseOptions o;
    o.read_only = true;
    ASSERT_TRUE(Database::Open(db_path_, o, &db).ok());
    JobRecord record;
    ASSERT_TRUE(db->GetJob(std::stoll(job.id()), &record).ok());
    EXPECT_EQ(record.state, JobState::kRunning);  // not cancelled: it resumes
    BuildInfo partial;
    ASSERT_TRUE(db->GetBuildByVersion("interrupted-1", &partial).ok());
    EXPECT_EQ(partial.state, BuildState::kBuilding);
  }
  StartDiagd();
  EXPECT_EQ(Watch(job.id()).back().state(), pb::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(ActiveVersion(), "interrupted-1");
}

TEST_F(JobsTest, HotSwapUnderConcurrentDiagnoseLoadFailsNoRequest) {
  StartDiagd();
  pb::Job job;
  ASSERT_TRUE(StartJob(TinyRegenerationRequest("swapped-1"), &job).ok());
  std::atomic<bool> stop{false};
  std::atomic<int> failures{0}, answered{0};
  std::mutex mu;
  std::set<std::string> versions;
  std::vector<std::thread> clients;
  for (int t = 0; t < 3; ++t) {
    clients.emplace_back([&] {
      auto stub = pb::Diagnosis::NewStub(channel_);
      for (int i = 0; i < 100000 && !stop; ++i) {  // bounded
        grpc::ClientContext ctx;
        ctx.set_deadline(DeadlineIn(30));
        pb::DiagnoseResponse resp;
        grpc::Status s = stub->Diagnose(&ctx, window_, &resp);
        if (!s.ok()) {
          ++failures;
          continue;
        }
        ++answered;
        std::lock_guard<std::mutex> lock(mu);
        versions.insert(resp.database_version());
      }
    });
  }
  const std::vector<pb::Job> updates = Watch(job.id());
  // A few more requests on the new build, then stop.
  const int at_end = answered;
  for (int i = 0; i < 400 && answered < at_end + 6; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  stop = true;
  for (auto& c : clients) c.join();
  ASSERT_FALSE(updates.empty());
  EXPECT_EQ(updates.back().state(), pb::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(failures, 0);
  EXPECT_TRUE(versions.count("test-build-1")) << "no request answered before the swap";
  EXPECT_TRUE(versions.count("swapped-1")) << "no request answered after the swap";
}

TEST_F(JobsTest, DiagctlRegenerateWaitExitsZeroWithTheNewBuildActive) {
  StartDiagd();
  for (const char* help : {"db regenerate", "jobs list", "jobs get", "jobs watch", "jobs cancel"}) {
    std::vector<std::string> args;
    std::string word;
    for (const char* c = help;; ++c) {
      if (*c == ' ' || *c == '\0') {
        args.push_back(word);
        word.clear();
        if (*c == '\0') break;
      } else {
        word += *c;
      }
    }
    args.push_back("--help");
    CommandResult r = RunCommand(BDX_DIAGCTL_PATH, args, dir_.path());
    EXPECT_EQ(r.exit_code, 0) << help;
    EXPECT_NE(r.out.find("usage"), std::string::npos) << help << ": " << r.out;
  }
  // Missing --widths is a usage error naming it.
  CommandResult r = RunCommand(
      BDX_DIAGCTL_PATH,
      {"--server", diagd_->address(), "db", "regenerate", "--bearing", "6205-2RS", "--rpm", "1797"},
      dir_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--widths"), std::string::npos) << r.err;
  r = RunCommand(BDX_DIAGCTL_PATH,
                 {"--server", diagd_->address(), "db", "regenerate", "--bearing", "6205-2RS",
                  "--widths", "0.1:0.2:0.1", "--rpm", "1797,1750", "--locations", "ball",
                  "--duration", "0.2", "--healthy-rows", "0", "--version", "cli-1", "--wait"},
                 dir_.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("4/4 rows"), std::string::npos) << r.err;  // the progress bar
  EXPECT_NE(r.out.find("cli-1"), std::string::npos) << r.out;
  EXPECT_EQ(ActiveVersion(), "cli-1");
}

}  // namespace
}  // namespace bdx::testing
