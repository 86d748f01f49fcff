// Where tests and benchmarks find the CWRU recordings (DESIGN §4): the environment variable
// BEARINGDX_CWRU_DIR (CTest sets it from the CMake cache variable of the same name), else
// ../shared/data/cwru relative to the working directory's repository root.
#ifndef BEARINGDX_TESTS_CWRU_DATA_H_
#define BEARINGDX_TESTS_CWRU_DATA_H_

#include <cstdlib>
#include <filesystem>
#include <string>

namespace bdx::testing {

inline std::string CwruDir() {
  if (const char* env = std::getenv("BEARINGDX_CWRU_DIR"); env && *env) return env;
  return "../shared/data/cwru";
}

inline bool CwruAvailable() {
  return std::filesystem::exists(std::filesystem::path(CwruDir()) / "MANIFEST.tsv");
}

inline std::string CwruFile(const std::string& name) {
  return (std::filesystem::path(CwruDir()) / name).string();
}

// True under CI (CI=true), where the recordings must be present: a real-data test that
// would be skipped fails instead, so a missing data folder cannot pass green.
inline bool CwruRequired() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

}  // namespace bdx::testing

// Skips (loudly) a test that needs the real recordings when they are absent; fails under CI.
#define BDX_REQUIRE_CWRU()                                                                    \
  do {                                                                                        \
    if (!::bdx::testing::CwruAvailable()) {                                                   \
      if (::bdx::testing::CwruRequired()) {                                                   \
        FAIL() << "CI=true but the CWRU recordings are not at '" << ::bdx::testing::CwruDir() \
               << "' (set BEARINGDX_CWRU_DIR)";                                               \
      }                                                                                       \
      GTEST_SKIP() << "CWRU recordings not found at '" << ::bdx::testing::CwruDir()           \
                   << "' (set BEARINGDX_CWRU_DIR; see README 'Real data')";                   \
    }                                                                                         \
  } while (0)

#endif  // BEARINGDX_TESTS_CWRU_DATA_H_
