// The server's view of the damage database: the SQLite file, and the builds loaded into
// memory as immutable matchers. Requests take a std::shared_ptr<const Matcher> snapshot, so a
// reload swaps the pointer atomically and requests in flight finish on the build they began
// with.
#ifndef BEARINGDX_SERVER_DATABASE_REGISTRY_H_
#define BEARINGDX_SERVER_DATABASE_REGISTRY_H_

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/match/matcher.h"
#include "engine/store/database.h"

namespace bdx {

// When `db_path` does not exist, copies `default_db_path` there atomically (temporary sibling,
// fsync, rename), creating the parent folder. OK (and *copied = false) when it exists.
// NotFound naming both paths when the default is missing too.
Status EnsureDatabaseFile(const std::string& db_path, const std::string& default_db_path,
                          bool* copied);

class DatabaseRegistry {
 public:
  // Opens (and migrates) the database file; loads nothing yet. `read_only`: opened without
  // ever writing (no migration; the file or its folder may be read-only).
  static Status Open(const std::string& path, bool read_only,
                     std::unique_ptr<DatabaseRegistry>* out);

  // Loads the active build of every bearing that has one and swaps them in. Builds that fail
  // to load keep their previous matcher; the first error is returned. OK with nothing loaded
  // when the file has no active build.
  Status ReloadActive();

  // A window's bearing designation ("" means 6205-2RS) in its stored spelling: from the loaded
  // active builds without touching SQLite, else from the file's bearings table. NotFound
  // naming window.bearing and the known designations when the table lacks it.
  Status ResolveBearing(const std::string& designation, std::string* canonical) const;
  // The active build for a bearing designation (already resolved, e.g. "6205-2RS").
  // FailedPrecondition when that bearing has no loaded active build.
  Status Active(const std::string& designation, std::shared_ptr<const Matcher>* out) const;
  // A complete build by version (loaded on first use and kept). NotFound for an unknown
  // version, FailedPrecondition for an incomplete one.
  Status ByVersion(const std::string& version, std::shared_ptr<const Matcher>* out);

  // Every loaded active matcher (for metrics and status).
  std::vector<std::shared_ptr<const Matcher>> ActiveMatchers() const;
  // True when at least one active build is loaded.
  bool HasActive() const;

  Database* database() { return db_.get(); }

 private:
  explicit DatabaseRegistry(std::unique_ptr<Database> db) : db_(std::move(db)) {}

  std::unique_ptr<Database> db_;
  mutable std::mutex mu_;  // guards the maps (the pointers they hold are immutable)
  // Lower-case designation → active matcher.
  std::map<std::string, std::shared_ptr<const Matcher>> active_;
  // Version → matcher, for requests naming a version.
  std::map<std::string, std::shared_ptr<const Matcher>> by_version_;
};

}  // namespace bdx

#endif  // BEARINGDX_SERVER_DATABASE_REGISTRY_H_
