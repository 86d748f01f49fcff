// Writing a whole database file so that the path never holds a half-built database: the
// content is built in "<path>.building" and renamed over `path` only when it is complete.
#ifndef BEARINGDX_ENGINE_STORE_DATABASE_FILE_H_
#define BEARINGDX_ENGINE_STORE_DATABASE_FILE_H_

#include <functional>
#include <string>

#include "engine/core/status.h"
#include "engine/store/database.h"

namespace bdx {

// What to do with a "<path>.building" left by an earlier run that died or failed.
enum class PartialFile {
  kDiscard,  // start from an empty database (and remove it again on failure)
  kResume,   // open it and let `fill` resume its work (and keep it on failure for a rerun)
};

// Opens the database "<path>.building", runs `fill` on it, closes it, switches it to
// rollback-journal mode and compacts it (VACUUM) so that it is one self-contained file that
// can be read from a read-only place, and renames it over `path`. When `path` exists and
// !replace: FailedPrecondition before anything is done. When `fill` fails its status is
// returned and `path` is untouched.
Status WriteDatabaseFile(const std::string& path, bool replace, PartialFile partial,
                         const std::function<Status(Database*)>& fill);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_STORE_DATABASE_FILE_H_
