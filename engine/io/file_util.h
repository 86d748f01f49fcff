// Small file-system helpers shared by the readers and writers of engine/io.
#ifndef BEARINGDX_ENGINE_IO_FILE_UTIL_H_
#define BEARINGDX_ENGINE_IO_FILE_UTIL_H_

#include <cstdint>
#include <string>
#include <string_view>

#include "engine/core/status.h"

namespace bdx {

// OK when `path` names an existing regular file (symlinks followed) and writes its size in
// bytes. NotFound when nothing is there, InvalidArgument for a directory or other non-file,
// IoError when the operating system refuses to tell.
Status CheckRegularFile(const std::string& path, uint64_t* size_bytes);

// A unique sibling of `path` (same folder, so that rename() stays on one file system).
std::string TempPathFor(const std::string& path);

// Flushes `temp_path` to disk and renames it over `final_path`, so readers see either the old
// file or the complete new one. Removes `temp_path` on failure.
Status CommitTempFile(const std::string& temp_path, const std::string& final_path);

// Writes `contents` to a TempPathFor(path) sibling and commits it over `path` (CommitTempFile):
// a crash leaves the old file or the whole new one. IoError naming the file otherwise.
Status WriteFileAtomically(const std::string& path, const std::string& contents);

// The whole of the file at `path`. NotFound or IoError naming it.
Status ReadWholeFile(const std::string& path, std::string* out);

// Lower-cased copy (ASCII).
std::string AsciiLower(std::string s);

// The shaft-speed tag our writers put into CSV comments and WAV comments, so that a simulated
// record diagnoses with no --rpm: "shaft_speed_rpm: 1797" (or "=1797"), anywhere in `text`.
// True and *rpm (finite, > 0) when present.
bool FindShaftSpeedTag(std::string_view text, double* rpm);
// The tag for `rpm` (> 0), as the writers write it.
std::string ShaftSpeedTag(double rpm);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_IO_FILE_UTIL_H_
