#include "engine/io/signal_file.h"

#include <cmath>
#include <filesystem>

#include "engine/io/file_util.h"

namespace bdx {

bool ReadOptions::IsValid(std::string* error) const {
  if (channel.empty()) {
    *error = "ReadOptions::channel is empty (use DE, FE, BA or a column name/index)";
    return false;
  }
  if (!std::isfinite(sample_rate_hz) || sample_rate_hz < 0) {
    *error = "ReadOptions::sample_rate_hz = " + std::to_string(sample_rate_hz) +
             " must be finite and >= 0 (0 = unknown)";
    return false;
  }
  if (max_samples == 0) {
    *error = "ReadOptions::max_samples must be > 0";
    return false;
  }
  return true;
}

Status ReadSignalFile(const std::string& path, const ReadOptions& options, Recording* out) {
  const std::string ext = AsciiLower(std::filesystem::path(path).extension().string());
  if (ext == ".mat") return ReadMatFile(path, options, out);
  if (ext == ".csv" || ext == ".txt" || ext == ".tsv") return ReadCsvFile(path, options, out);
  if (ext == ".wav") return ReadWavFile(path, options, out);
  return Status::InvalidArgument("'" + path + "': unknown extension '" + ext +
                                 "' (expected .mat, .csv, .txt, .tsv or .wav)");
}

}  // namespace bdx
