// The structure check of a MATLAB .mat file, done before matio sees it (mat_reader.cc), so
// that truncated or garbage files become Corruption instead of a read past the end.
// Internal to engine/io.
#ifndef BEARINGDX_ENGINE_IO_MAT_STRUCTURE_H_
#define BEARINGDX_ENGINE_IO_MAT_STRUCTURE_H_

#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/core/status.h"

namespace bdx::internal {

// Checks the 128-byte header and the top-level elements of the file at `path` (`size` bytes):
// every element inside the file, compressed ones inflating completely, every numeric array's
// data element holding exactly rows × cols values (at most `max_samples`). Sets *is_v73 for
// HDF5-based v7.3 files, whose structure matio (HDF5) checks itself. Corruption naming what
// is wrong.
Status CheckMatStructure(const std::string& path, uint64_t size, size_t max_samples, bool* is_v73);

}  // namespace bdx::internal

#endif  // BEARINGDX_ENGINE_IO_MAT_STRUCTURE_H_
