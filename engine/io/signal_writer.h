// Writes a signal for `diagctl simulate` and for round-trip tests of the readers.
#ifndef BEARINGDX_ENGINE_IO_SIGNAL_WRITER_H_
#define BEARINGDX_ENGINE_IO_SIGNAL_WRITER_H_

#include <string>
#include <vector>

#include "engine/core/status.h"

namespace bdx {

// Chooses the format by extension (case-insensitive):
//   .csv  header `time_s,acceleration_g`, then one row per sample, time_s = i / rate; both
//         printed with the shortest digits that round-trip exactly.
//   .wav  mono 32-bit float WAV, values in g as stored (no scaling), rate in the header
//         (rounded to an integer Hz, so the rate must be a whole number).
// Writes to a temporary sibling and renames it into place, so a crash never leaves a
// half-written file at `path`. With shaft_speed_rpm > 0 a WAV carries the speed in its comment
// string ("shaft_speed_rpm: R") and the reader takes it from there, so that diagnosing the file
// needs no --rpm; a CSV keeps the contract's layout and carries none. InvalidArgument for an empty
// or non-finite signal, a rate that is not finite and > 0, or an unknown extension; IoError when
// the file system refuses.
Status WriteSignalFile(const std::string& path, const std::vector<double>& accel_g,
                       double sample_rate_hz, double shaft_speed_rpm = 0);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_IO_SIGNAL_WRITER_H_
