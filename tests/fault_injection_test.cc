// Fault injection against the real diagd and diagctl binaries: damaged or too-new database
// files (diagd must refuse them with a clear message and leave them byte-identical), a client
// that vanishes in the middle of a DiagnoseStream, and requests whose deadline expires. After
// each client-side fault the server must still be SERVING and still answer correctly.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bearingdx/v1/diagnosis.grpc.pb.h"
#include "engine/io/signal_writer.h"
#include "engine/store/database.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "tests/service_process.h"
#include "tests/service_test_db.h"
#include "tests/test_build_server.h"

namespace bdx::testing {
namespace {

namespace pb = bearingdx::v1;
using grpc::StatusCode;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// ---- damaged database files ------------------------------------------------------------------

// How a good database file is damaged before diagd sees it.
enum class Damage {
  kTruncatedHalf,    // the first half of the file only (a copy cut short)
  kTruncatedHeader,  // 60 bytes: part of the SQLite header
  kGarbage,          // random bytes of the same size
  kGarbledPages,     // valid header, random bytes from the second page on
  kTextFile,         // a configuration file passed as --db by mistake
  kNewerSchema,      // a valid database whose PRAGMA user_version is newer than this binary
};

struct DamageCase {
  Damage damage;
  const char* name;
  const char* message_part;  // must appear in diagd's stderr
};

// Applies `damage` to the good database at `path`.
void DamageFile(const std::string& path, Damage damage) {
  std::string bytes = ReadBytes(path);
  ASSERT_GT(bytes.size(), 8192u);
  std::mt19937_64 rng(1234);
  auto random_bytes = [&](size_t from) {
    for (size_t i = from; i < bytes.size(); ++i) bytes[i] = static_cast<char>(rng() & 0xff);
  };
  switch (damage) {
    case Damage::kTruncatedHalf:
      bytes.resize(bytes.size() / 2);
      break;
    case Damage::kTruncatedHeader:
      bytes.resize(60);
      break;
    case Damage::kGarbage:
      random_bytes(0);
      break;
    case Damage::kGarbledPages: {
      const int page_size =
          (static_cast<unsigned char>(bytes[16]) << 8) | static_cast<unsigned char>(bytes[17]);
      random_bytes(page_size == 1 ? 65536 : page_size);
      break;
    }
    case Damage::kTextFile:
      bytes = "listen = 127.0.0.1:50051\nthreads = 4\n";
      break;
    case Damage::kNewerSchema: {
      sqlite3* db = nullptr;
      ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
      const std::string sql =
          "PRAGMA user_version = " + std::to_string(Database::LatestSchemaVersion() + 1);
      EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
      sqlite3_close(db);  // checkpoints the WAL into the main file
      return;
    }
  }
  WriteBytes(path, bytes);
}

class DamagedDatabaseTest : public ::testing::TestWithParam<DamageCase> {};

TEST_P(DamagedDatabaseTest, DiagdRefusesToStartAndLeavesTheFileByteIdentical) {
  TempDir dir;
  const std::string db = dir.File("damaged.db");
  Status made = MakeTestDatabase(db);
  ASSERT_TRUE(made.ok()) << made.ToString();
  DamageFile(db, GetParam().damage);
  ASSERT_FALSE(::testing::Test::HasFatalFailure());
  const std::string before = ReadBytes(db);

  // A diagd that wrongly starts would serve forever: timeout(1) bounds it (exit 124).
  CommandResult r = RunCommand("/usr/bin/timeout",
                               {"60", BDX_DIAGD_PATH, "--db", db, "--listen", "127.0.0.1:0",
                                "--default-db", dir.File("no-default.db")},
                               dir.path());
  EXPECT_NE(r.exit_code, 0) << r.err;
  EXPECT_NE(r.exit_code, 124) << "diagd started on a damaged database:\n" << r.err;
  EXPECT_NE(r.exit_code, -1) << "diagd died of a signal:\n" << r.err;
  EXPECT_NE(r.err.find(db), std::string::npos) << "message does not name the file:\n" << r.err;
  EXPECT_NE(r.err.find(GetParam().message_part), std::string::npos) << r.err;
  EXPECT_TRUE(ReadBytes(db) == before) << "diagd modified the refused database file";
  EXPECT_FALSE(std::filesystem::exists(db + "-journal"));
}

INSTANTIATE_TEST_SUITE_P(
    Faults, DamagedDatabaseTest,
    ::testing::Values(DamageCase{Damage::kTruncatedHalf, "TruncatedHalf", "damaged"},
                      DamageCase{Damage::kTruncatedHeader, "TruncatedHeader", "not a valid"},
                      DamageCase{Damage::kGarbage, "Garbage", "not a valid"},
                      DamageCase{Damage::kGarbledPages, "GarbledPages", "damaged"},
                      DamageCase{Damage::kTextFile, "TextFile", "not a valid"},
                      DamageCase{Damage::kNewerSchema, "NewerSchema", "newer than version"}),
    [](const ::testing::TestParamInfo<DamageCase>& info) { return info.param.name; });

// ---- client-side faults against a running server ----------------------------------------------

class ClientFaultTest : public TestBuildServerTest {
 protected:
  // The server is alive, reports SERVING through the health service, and diagnoses a window.
  static void ExpectServerHealthy() {
    ASSERT_EQ(kill(diagd_->pid(), 0), 0) << "diagd is gone:\n" << diagd_->Log();
    auto channel = diagd_->Connect();
    ASSERT_NE(channel, nullptr) << diagd_->Log();
    auto health = grpc::health::v1::Health::NewStub(channel);
    grpc::ClientContext hctx;
    hctx.set_deadline(DeadlineIn(30));
    grpc::health::v1::HealthCheckRequest hreq;
    grpc::health::v1::HealthCheckResponse hresp;
    grpc::Status hs = health->Check(&hctx, hreq, &hresp);
    ASSERT_TRUE(hs.ok()) << hs.error_message();
    EXPECT_EQ(hresp.status(), grpc::health::v1::HealthCheckResponse::SERVING);

    auto stub = pb::Diagnosis::NewStub(channel);
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    pb::DiagnoseRequest req = Window(0.5);
    pb::DiagnoseResponse resp;
    grpc::Status s = stub->Diagnose(&ctx, req, &resp);
    ASSERT_TRUE(s.ok()) << s.error_message();
    EXPECT_EQ(resp.database_version(), "test-build-1");
    EXPECT_NE(resp.location(), pb::LOCATION_UNSPECIFIED);
  }

  // A valid request: `duration_s` of a synthetic outer-race fault at 12 kHz, 1797 rpm.
  static pb::DiagnoseRequest Window(double duration_s) {
    return SyntheticWindowRequest(Location::kOuterRace, 0.3, duration_s);
  }
};

// diagctl streams a long recording (one DiagnoseStream, 0.1 s windows) and is SIGKILLed once
// responses are flowing: its connection vanishes without a goodbye, mid-stream.
TEST_F(ClientFaultTest, ClientKilledMidDiagnoseStreamLeavesServerServing) {
  const std::string wav = dir_->File("long.wav");
  {
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0, 0.05);
    std::vector<double> samples(12000 * 120);  // 120 s at 12 kHz: 1200 windows of 0.1 s
    for (size_t i = 0; i < samples.size(); ++i) {
      samples[i] = static_cast<float>(noise(rng) + ((i % 112) == 0 ? 0.8 : 0.0));
    }
    ASSERT_TRUE(WriteSignalFile(wav, samples, 12000).ok());
  }
  const std::string out = dir_->File("killed.out"), err = dir_->File("killed.err");
  // diagctl's stdout is a file (block-buffered): a non-empty file means many windows answered.
  const pid_t pid = SpawnProcess(BDX_DIAGCTL_PATH,
                                 {"--server", diagd_->address(), "diagnose", wav, "--rpm", "1797",
                                  "--window-s", "0.1", "--json"},
                                 out, err);
  ASSERT_GT(pid, 0);

  bool streaming = false;
  for (int i = 0; i < 60000 && !streaming; ++i) {  // at most 60 s
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      FAIL() << "diagctl ended before it could be killed (status " << status << "):\n"
             << ReadBytes(err);
    }
    struct stat st {};
    streaming = stat(out.c_str(), &st) == 0 && st.st_size > 0;
    if (!streaming) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(streaming) << "no response within 60 s:\n" << ReadBytes(err);
  ASSERT_TRUE(WIFSIGNALED(status)) << "diagctl finished the whole stream before the kill";
  // It was mid-stream: fewer answered windows than the file has.
  const std::string answered = ReadBytes(out);
  EXPECT_LT(std::count(answered.begin(), answered.end(), '\n'), 1200);
  ExpectServerHealthy();

  // Several more vanishing clients in a row: still fine.
  for (int k = 0; k < 3; ++k) {
    auto channel = diagd_->Connect();
    ASSERT_NE(channel, nullptr);
    auto stub = pb::Diagnosis::NewStub(channel);
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(30));
    auto stream = stub->DiagnoseStream(&ctx);
    pb::DiagnoseRequest req = Window(0.5);
    ASSERT_TRUE(stream->Write(req));
    pb::DiagnoseResponse resp;
    ASSERT_TRUE(stream->Read(&resp));
    EXPECT_EQ(resp.error_code(), 0) << resp.error_message();
    ASSERT_TRUE(stream->Write(req));
    ctx.TryCancel();  // goes away with a request in flight
    stream->Finish();
  }
  ExpectServerHealthy();
}

TEST_F(ClientFaultTest, ExpiredDeadlineIsDeadlineExceededAndServerKeepsServing) {
  auto channel = diagd_->Connect();
  ASSERT_NE(channel, nullptr);
  auto stub = pb::Diagnosis::NewStub(channel);
  // A deadline already in the past, and one far shorter than the analysis of the longest
  // window allowed (10 s at 12 kHz) takes.
  const pb::DiagnoseRequest long_window = Window(10.0);
  for (double deadline_s : {-1.0, 1e-3, 1e-3, 1e-3}) {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(deadline_s));
    pb::DiagnoseResponse resp;
    grpc::Status s = stub->Diagnose(&ctx, long_window, &resp);
    EXPECT_EQ(s.error_code(), StatusCode::DEADLINE_EXCEEDED)
        << deadline_s << " s: " << s.error_code() << " " << s.error_message();
  }
  // A stream whose deadline expires while it is open.
  {
    grpc::ClientContext ctx;
    ctx.set_deadline(DeadlineIn(0.2));
    auto stream = stub->DiagnoseStream(&ctx);
    pb::DiagnoseResponse resp;
    for (int i = 0; i < 10000 && stream->Write(long_window) && stream->Read(&resp); ++i) {
    }
    grpc::Status s = stream->Finish();
    EXPECT_EQ(s.error_code(), StatusCode::DEADLINE_EXCEEDED) << s.error_message();
  }
  ExpectServerHealthy();
  // And a normal request with an ample deadline on the same channel succeeds.
  grpc::ClientContext ctx;
  ctx.set_deadline(DeadlineIn(60));
  pb::DiagnoseResponse resp;
  grpc::Status s = stub->Diagnose(&ctx, long_window, &resp);
  EXPECT_TRUE(s.ok()) << s.error_message();
}

}  // namespace
}  // namespace bdx::testing
