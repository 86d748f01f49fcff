// libFuzzer: arbitrary bytes as a database file, opened the way diagd opens one
// (Database::Open read-write, create_if_missing false: migrations run on an older schema),
// then the active build loaded (Build::LoadActive) and matched once (Matcher). Any Status is
// fine; a crash or sanitizer report is a finding.
#include <unistd.h>

#include <cstdint>
#include <memory>
#include <string>

#include "engine/match/matcher.h"
#include "engine/store/build.h"
#include "engine/store/database.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = bdx::fuzz::ScratchPath("db", ".db");
  for (const char* side : {"-wal", "-shm", "-journal"}) unlink((path + side).c_str());
  if (!bdx::fuzz::WriteScratch(path, data, size)) return 0;
  bdx::DatabaseOptions options;
  options.create_if_missing = false;
  options.busy_timeout_ms = 0;
  std::unique_ptr<bdx::Database> db;
  if (!bdx::Database::Open(path, options, &db).ok()) return 0;
  std::shared_ptr<const bdx::Build> build;
  if (!bdx::Build::LoadActive(db.get(), "", &build).ok()) return 0;
  bdx::Matcher matcher(build);
  bdx::Features features;
  features.indices = {4, 6, 0.3, 2, 8, 1.2};
  features.envelope = {1.5, 1.1, 1.0, 1.0, 1.0, 1.2};
  bdx::MatchQuery query;
  query.shaft_speed_rpm = 1797;
  bdx::MatchResult result;
  matcher.Match(features, query, &result).ok();
  return 0;
}
