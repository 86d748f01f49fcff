// A test suite's own diagd on loopback, serving the test build (tests/service_test_db.h), with
// the synthetic recordings and diagctl calls the tests against it need.
#ifndef BEARINGDX_TESTS_TEST_BUILD_SERVER_H_
#define BEARINGDX_TESTS_TEST_BUILD_SERVER_H_

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "tests/service_process.h"
#include "tests/service_test_db.h"

namespace bdx::testing {

class TestBuildServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const std::string db = dir_->File("test.db");
    Status s = MakeTestDatabase(db);
    ASSERT_TRUE(s.ok()) << s.ToString();
    diagd_ = new DiagdProcess();
    std::string error;
    ASSERT_TRUE(diagd_->Start(BDX_DIAGD_PATH, {"--db", db, "--threads", "2"}, dir_->path(), &error))
        << error;
  }
  static void TearDownTestSuite() {
    delete diagd_;
    delete dir_;
    diagd_ = nullptr;
    dir_ = nullptr;
  }
  void SetUp() override { ASSERT_NE(diagd_, nullptr); }

  // The simulated window of the test build's model, written as a one-column CSV; its path.
  static std::string WriteCsv(const std::string& name, Location location, double width_mm,
                              double duration_s, uint64_t seed) {
    const auto request = SyntheticWindowRequest(location, width_mm, duration_s, seed);
    const std::string path = dir_->File(name);
    std::ofstream out(path);
    out << "acceleration_g\n";
    out.precision(9);
    for (float v : request.window().samples()) out << v << "\n";
    return path;
  }

  static CommandResult Diagctl(std::vector<std::string> args) {
    args.insert(args.begin(), {"--server", diagd_->address()});
    return RunCommand(BDX_DIAGCTL_PATH, args, dir_->path());
  }

  static inline TempDir* dir_ = nullptr;
  static inline DiagdProcess* diagd_ = nullptr;
};

}  // namespace bdx::testing

#endif  // BEARINGDX_TESTS_TEST_BUILD_SERVER_H_
