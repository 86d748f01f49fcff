// Helpers shared by the libFuzzer targets: a per-process scratch file that the file readers
// and the database loader read the fuzz input from (their APIs take paths).
#ifndef BEARINGDX_FUZZ_FUZZ_UTIL_H_
#define BEARINGDX_FUZZ_FUZZ_UTIL_H_

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace bdx::fuzz {

// "<TMPDIR or /tmp>/bdx-fuzz-<pid>-<tag><extension>": one per process and target, so parallel
// fuzzing jobs never share a file.
inline std::string ScratchPath(const std::string& tag, const std::string& extension) {
  const char* tmp = std::getenv("TMPDIR");
  return std::string(tmp && *tmp ? tmp : "/tmp") + "/bdx-fuzz-" + std::to_string(getpid()) + "-" +
         tag + extension;
}

// Replaces the file at `path` with exactly `size` bytes of `data`. False when the file system
// refuses (the input is then skipped: that is not a finding).
inline bool WriteScratch(const std::string& path, const uint8_t* data, size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = size == 0 || std::fwrite(data, 1, size, f) == size;
  return std::fclose(f) == 0 && ok;
}

}  // namespace bdx::fuzz

#endif  // BEARINGDX_FUZZ_FUZZ_UTIL_H_
