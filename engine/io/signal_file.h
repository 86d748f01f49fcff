// Readers for the recordings users bring: CWRU MATLAB .mat, CSV, WAV.
// Contract shared with diagctl and the tests; implementations beside it.
#ifndef BEARINGDX_ENGINE_IO_SIGNAL_FILE_H_
#define BEARINGDX_ENGINE_IO_SIGNAL_FILE_H_

#include <string>
#include <vector>

#include "engine/core/status.h"

namespace bdx {

struct Recording {
  std::vector<double> samples_g;  // acceleration, g
  double sample_rate_hz = 0;      // 0 when neither the file nor the options tell
  double shaft_speed_rpm = 0;     // from the file (CWRU X<nnn>RPM) when present, else 0
  std::string variable;           // where the samples came from, e.g. "X173_DE_time", "column 2"
};

struct ReadOptions {
  // CWRU channel suffix: "DE" (drive end), "FE" (fan end) or "BA" (base).
  std::string channel = "DE";
  // Used when the file carries no rate (CWRU .mat, CSV without a time column); 0 = unknown.
  double sample_rate_hz = 0;
  // Refuse files with more samples than this (protects memory against garbage headers).
  size_t max_samples = 50'000'000;
};

// Chooses the reader by extension (.mat, .csv/.txt, .wav). Errors name the file and what is
// wrong with it (NotFound, IoError, Corruption, InvalidArgument); never crashes on bad files.
Status ReadSignalFile(const std::string& path, const ReadOptions& options, Recording* out);

Status ReadMatFile(const std::string& path, const ReadOptions& options, Recording* out);
Status ReadCsvFile(const std::string& path, const ReadOptions& options, Recording* out);
Status ReadWavFile(const std::string& path, const ReadOptions& options, Recording* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_IO_SIGNAL_FILE_H_
