// The database's life as an operator lives it, through diagctl against a real diagd on a real
// SQLite file: regenerate without activating, refuse a duplicate version, activate (and roll
// back), delete and reclaim space, refuse a damaged build, serve read-only replicas that
// follow their writer, and record a job that fails on a full disk.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bearingdx/v1/diagnosis.grpc.pb.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "tests/service_process.h"
#include "tests/service_test_db.h"

namespace bdx::testing {
namespace {

namespace pb = bearingdx::v1;
using Clock = std::chrono::steady_clock;

CommandResult Ctl(const DiagdProcess& d, std::vector<std::string> args, const std::string& dir) {
  args.insert(args.begin(), {"--server", d.address()});
  return RunCommand(BDX_DIAGCTL_PATH, args, dir);
}

// `db regenerate` of a small grid (outer widths `widths`, 1 healthy row, 0.1-s records) plus
// `extra`.
std::vector<std::string> TinyRegenerate(const std::string& version,
                                        const std::vector<std::string>& extra = {},
                                        const std::string& widths = "0.1:0.2:0.1") {
  std::vector<std::string> a = {"db",          "regenerate", "--bearing",      "6205-2RS",
                                "--widths",    widths,       "--rpm",          "1797",
                                "--locations", "outer",      "--healthy-rows", "1",
                                "--duration",  "0.1",        "--version",      version};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// The database version Diagnose answers with (empty on error).
std::string AnsweringVersion(const DiagdProcess& d) {
  auto stub = pb::Diagnosis::NewStub(d.Connect());
  grpc::ClientContext ctx;
  ctx.set_deadline(DeadlineIn(30));
  pb::DiagnoseResponse resp;
  const grpc::Status st =
      stub->Diagnose(&ctx, SyntheticWindowRequest(Location::kOuterRace, 0.3, 0.2), &resp);
  return st.ok() ? resp.database_version() : "";
}

int64_t FileBytes(const std::string& path) {
  std::error_code ec;
  const auto n = std::filesystem::file_size(path, ec);
  return ec ? -1 : static_cast<int64_t>(n);
}

TEST(DbLifecycle, NoActivateDuplicateActivateRollbackAndDelete) {
  TempDir dir;
  const std::string db = dir.File("test.db");
  ASSERT_TRUE(MakeTestDatabase(db).ok());
  DiagdProcess diagd;
  std::string error;
  ASSERT_TRUE(diagd.Start(BDX_DIAGD_PATH, {"--db", db}, dir.path(), &error)) << error;

  // 60 rows: enough pages that deleting them shrinks the file.
  CommandResult r =
      Ctl(diagd, TinyRegenerate("v2", {"--no-activate", "--wait"}, "0.02:1.18:0.02"), dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("not active"), std::string::npos) << r.out;
  EXPECT_EQ(AnsweringVersion(diagd), "test-build-1");  // the old build still answers

  // The same version again: refused at once, no job started.
  r = Ctl(diagd, TinyRegenerate("v2"), dir.path());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("ALREADY_EXISTS"), std::string::npos) << r.err;
  r = Ctl(diagd, {"jobs", "list", "--json"}, dir.path());
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;  // only the first job

  // Activate, then roll back.
  r = Ctl(diagd, {"db", "activate", "v2"}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(AnsweringVersion(diagd), "v2");
  r = Ctl(diagd, {"db", "info"}, dir.path());
  EXPECT_NE(r.out.find("version:   v2 (active)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("recipe:    outer at 0.02-1.18 mm"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("checksum:  "), std::string::npos) << r.out;
  r = Ctl(diagd, {"db", "activate", "test-build-1"}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(AnsweringVersion(diagd), "test-build-1");
  r = Ctl(diagd, {"db", "activate", "no-such-build"}, dir.path());
  EXPECT_NE(r.err.find("NOT_FOUND"), std::string::npos) << r.err;

  // Delete: not the active build; the inactive one goes and the file shrinks.
  r = Ctl(diagd, {"db", "delete", "test-build-1"}, dir.path());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("FAILED_PRECONDITION"), std::string::npos) << r.err;
  auto on_disk = [&] { return FileBytes(db) + std::max<int64_t>(0, FileBytes(db + "-wal")); };
  const int64_t before = on_disk();
  r = Ctl(diagd, {"db", "delete", "v2", "--json"}, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"rows_deleted\":60"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("\"bytes_reclaimed\":0"), std::string::npos) << r.out;
  EXPECT_LT(on_disk(), before);
  r = Ctl(diagd, {"db", "list"}, dir.path());
  EXPECT_EQ(r.out.find("v2"), std::string::npos) << r.out;
}

// Flips the 8 bytes of one stored feature value (an SQLite REAL, big-endian) inside the file:
// PRAGMA integrity_check still passes, the sealed checksum does not.
TEST(DbLifecycle, ABuildWhoseRowsWereDamagedIsNotServed) {
  TempDir dir;
  const std::string db = dir.File("test.db");
  ASSERT_TRUE(MakeTestDatabase(db).ok());
  double value = 0;
  {
    sqlite3* h = nullptr;
    ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
    sqlite3_exec(h, "PRAGMA wal_checkpoint(TRUNCATE)", nullptr, nullptr, nullptr);
    sqlite3_stmt* st = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(h, "SELECT spectral_kurtosis FROM rows ORDER BY id LIMIT 1", -1,
                                 &st, nullptr),
              SQLITE_OK);
    ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
    value = sqlite3_column_double(st, 0);
    sqlite3_finalize(st);
    sqlite3_close(h);
  }
  std::string bytes;
  {
    std::ifstream in(db, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    bytes = ss.str();
  }
  unsigned char be[8];
  uint64_t bits = 0;
  std::memcpy(&bits, &value, 8);
  for (int i = 0; i < 8; ++i) be[i] = static_cast<unsigned char>(bits >> (56 - 8 * i));
  const size_t at = bytes.find(std::string(reinterpret_cast<char*>(be), 8));
  ASSERT_NE(at, std::string::npos);
  for (int i = 0; i < 8; ++i) bytes[at + i] = static_cast<char>(bytes[at + i] ^ 0x5a);
  {
    std::ofstream out(db, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  DiagdProcess diagd;
  std::string error;
  ASSERT_TRUE(diagd.Start(BDX_DIAGD_PATH, {"--db", db}, dir.path(), &error)) << error;
  auto health = grpc::health::v1::Health::NewStub(diagd.Connect());
  grpc::ClientContext ctx;
  ctx.set_deadline(DeadlineIn(30));
  grpc::health::v1::HealthCheckResponse resp;
  ASSERT_TRUE(health->Check(&ctx, grpc::health::v1::HealthCheckRequest(), &resp).ok());
  EXPECT_EQ(resp.status(), grpc::health::v1::HealthCheckResponse::NOT_SERVING);
  EXPECT_EQ(AnsweringVersion(diagd), "");
  EXPECT_NE(diagd.Log().find("do not match the checksum"), std::string::npos) << diagd.Log();
}

// A replica opens the writer's file read-only, never changes it, refuses DatabaseAdmin, and
// picks up a build the writer activates without a restart.
TEST(DbLifecycle, ReadOnlyReplicaFollowsItsWriterWithoutWriting) {
  TempDir dir;
  const std::string db = dir.File("shared.db");
  ASSERT_TRUE(MakeTestDatabase(db).ok());
  DiagdProcess writer, replica;
  std::string error;
  ASSERT_TRUE(writer.Start(BDX_DIAGD_PATH, {"--db", db}, dir.path(), &error)) << error;
  const std::string rdir = dir.File("replica");
  std::filesystem::create_directories(rdir);
  ASSERT_TRUE(replica.Start(
      BDX_DIAGD_PATH, {"--db", db, "--read-only", "--reload-interval-s", "0.5"}, rdir, &error))
      << error;
  EXPECT_EQ(AnsweringVersion(replica), "test-build-1");
  CommandResult r = Ctl(replica, {"jobs", "list"}, dir.path());
  EXPECT_NE(r.err.find("FAILED_PRECONDITION"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("read-only"), std::string::npos) << r.err;

  r = Ctl(writer, TinyRegenerate("v2", {"--outer-angles-deg", "0,90", "--wait"}), dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string seen;
  for (const Clock::time_point t0 = Clock::now();
       (seen = AnsweringVersion(replica)) != "v2" &&
       std::chrono::duration<double>(Clock::now() - t0).count() < 20;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(seen, "v2") << replica.Log();
  // The replica describes the build it follows, outer pit positions included.
  r = Ctl(replica, {"db", "info"}, dir.path());
  EXPECT_NE(r.out.find("outer pits at 0,90 deg from the load centre"), std::string::npos) << r.out;
}

// A read-only file in a read-only folder (the replica case of a read-only volume) is served.
// Permissions do not bind root, so as root the replica runs as nobody (setpriv).
TEST(DbLifecycle, ReadOnlyFileInAReadOnlyFolderIsServed) {
  TempDir dir;
  namespace fsys = std::filesystem;
  const std::string folder = dir.File("ro");
  fsys::create_directories(folder);
  const std::string db = folder + "/db.db";
  ASSERT_TRUE(MakeTestDatabase(db).ok());
  const auto before = FileBytes(db);
  const std::string run_dir = dir.File("run");  // diagd's port file and log
  fsys::create_directories(run_dir);
  fsys::permissions(run_dir, fsys::perms::all);
  fsys::permissions(dir.path(), fsys::perms::owner_all | fsys::perms::others_exec);
  fsys::permissions(db, fsys::perms::owner_read | fsys::perms::others_read);
  fsys::permissions(folder, fsys::perms::owner_read | fsys::perms::owner_exec |
                                fsys::perms::others_read | fsys::perms::others_exec);
  std::string binary = BDX_DIAGD_PATH;
  std::vector<std::string> args = {"--db", db, "--read-only"};
  if (geteuid() == 0) {
    if (access("/usr/bin/setpriv", X_OK) != 0) GTEST_SKIP() << "running as root without setpriv";
    args.insert(args.begin(), {"--reuid=65534", "--regid=65534", "--clear-groups", binary});
    binary = "/usr/bin/setpriv";
  }
  DiagdProcess diagd;
  std::string error;
  if (!diagd.Start(binary, args, run_dir, &error) && geteuid() == 0) {
    GTEST_SKIP() << "nobody cannot run " << BDX_DIAGD_PATH << " here: " << error;
  }
  EXPECT_EQ(AnsweringVersion(diagd), "test-build-1");
  diagd.SignalAndWait(SIGTERM);
  EXPECT_EQ(FileBytes(db), before);
  EXPECT_FALSE(std::filesystem::exists(db + "-wal"));
  std::filesystem::permissions(folder, std::filesystem::perms::owner_all);
}

// A regeneration on a full file system fails, and the failure is recorded (its unfinished
// build deleted to make room): the next start does not resume it. Needs a tmpfs (root).
TEST(DbLifecycle, JobThatFillsTheDiskFailsAndIsRecordedAsFailed) {
  TempDir dir;
  const std::string mnt = dir.File("small");
  std::filesystem::create_directories(mnt);
  const std::string src = dir.File("test.db");
  ASSERT_TRUE(MakeTestDatabase(src).ok());
  const int64_t size = FileBytes(src);
  // Room for the database and its WAL, not for a few hundred more rows.
  const std::string opts = "size=" + std::to_string(size + 96 * 1024);
  if (mount("tmpfs", mnt.c_str(), "tmpfs", 0, opts.c_str()) != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno)
                 << "); the disk-full path is not exercised";
  }
  struct Unmount {
    std::string at;
    ~Unmount() { umount2(at.c_str(), MNT_DETACH); }
  } unmount{mnt};
  const std::string db = mnt + "/test.db";
  std::filesystem::copy_file(src, db);
  std::string error;
  std::string job_line;
  {
    DiagdProcess diagd;
    ASSERT_TRUE(diagd.Start(BDX_DIAGD_PATH, {"--db", db}, dir.path(), &error)) << error;
    CommandResult r = Ctl(diagd,
                          {"db", "regenerate", "--bearing", "6205-2RS", "--widths", "0.01:2:0.01",
                           "--rpm", "1797", "--duration", "0.1", "--healthy-rows", "0",
                           "--locations", "inner", "--version", "too-big", "--wait"},
                          dir.path());
    EXPECT_NE(r.exit_code, 0) << r.out;
    EXPECT_NE(r.err.find("failed"), std::string::npos) << r.err;
    r = Ctl(diagd, {"jobs", "list"}, dir.path());
    job_line = r.out;
    EXPECT_NE(r.out.find("failed"), std::string::npos) << r.out << diagd.Log();
    EXPECT_EQ(AnsweringVersion(diagd), "test-build-1");  // the old build still answers
  }
  // A restart finds the job failed: nothing is resumed.
  DiagdProcess again;
  ASSERT_TRUE(again.Start(BDX_DIAGD_PATH, {"--db", db}, dir.path(), &error)) << error;
  CommandResult r = Ctl(again, {"jobs", "list"}, dir.path());
  EXPECT_NE(r.out.find("failed"), std::string::npos) << r.out;
  EXPECT_EQ(again.Log().find("resuming"), std::string::npos) << again.Log();
}

}  // namespace
}  // namespace bdx::testing
