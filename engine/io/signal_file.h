// Readers for the recordings users bring: CWRU MATLAB .mat, CSV, WAV.
// Contract shared with diagctl and the tests; implementations beside it.
#ifndef BEARINGDX_ENGINE_IO_SIGNAL_FILE_H_
#define BEARINGDX_ENGINE_IO_SIGNAL_FILE_H_

#include <string>
#include <vector>

#include "engine/core/status.h"

namespace bdx {

// What a reader returns. Units: WAV carries no unit, so its values (integer PCM scaled to
// +-1.0, float as stored) are taken as g.
struct Recording {
  std::vector<double> samples_g;  // acceleration, g
  double sample_rate_hz = 0;      // 0 when neither the file nor the options tell
  double shaft_speed_rpm = 0;     // from the file (CWRU X<nnn>RPM) when present, else 0
  // Where the samples came from: "X173_DE_time" (.mat), a CSV column name or "column 2"
  // (1-based, as in error messages, when the CSV has no header), "channel 0" (WAV).
  std::string variable;
};

struct ReadOptions {
  // Which signal: for .mat the CWRU channel suffix "DE" (drive end), "FE" (fan end) or "BA"
  // (base), case-insensitive; for CSV a column name or 0-based index; for WAV a 0-based
  // index. The default "DE" also means "the obvious one" in CSV and WAV (see below).
  std::string channel = "DE";
  // Used when the file carries no rate (CWRU .mat, CSV without a time column); 0 = unknown.
  double sample_rate_hz = 0;
  // .mat only: the variable holding the signal, by its exact name (empty: the CWRU naming,
  // else the file's only numeric vector); the scalar variables holding the sample rate, Hz,
  // and the shaft speed, rpm (empty: none, or CWRU's X<nnn>RPM). Struct fields ("bearing.gs")
  // are refused with a message saying to save the field as a variable of its own.
  std::string variable;
  std::string fs_variable;
  std::string rpm_variable;
  // Refuse files with more samples than this (protects memory against garbage headers).
  size_t max_samples = 50'000'000;

  // False (and a message naming the field) when a field is out of range.
  bool IsValid(std::string* error) const;
};

// Chooses the reader by extension (.mat; .csv, .txt, .tsv; .wav; case-insensitive). Errors name the
// file and what is wrong with it (NotFound, IoError, Corruption, InvalidArgument); never crashes on
// bad files.
Status ReadSignalFile(const std::string& path, const ReadOptions& options, Recording* out);

// MATLAB v5 (CWRU; v7.3 is handed to matio unchecked). The signal: options.variable when given;
// else the variable X<nnn>_<channel>_time, matched by suffix (file 174 holds X173_*; with several,
// the one whose <nnn> matches an X<nnn>RPM variable, else the first); else the file's only
// numeric vector. Otherwise NotFound listing the variables and how to select one. Rpm from
// options.rpm_variable, else X<nnn>RPM when present. The rate from options.fs_variable, else
// options.sample_rate_hz (0 when not given): CWRU files carry none.
Status ReadMatFile(const std::string& path, const ReadOptions& options, Recording* out);

// CSV (also tab- or semicolon-separated): one numeric column, or a header naming the columns.
// Column choice: the one named `channel` (case-insensitive), else a 0-based index when
// `channel` is a number; for the default channel "DE" only, falling back to
// `acceleration_g`, then the last column other than `time_s`. A `time_s` column (uniform
// spacing checked; also named `time` or `t`, in seconds) gives the rate, overriding
// options.sample_rate_hz; without one the rate is
// options.sample_rate_hz. '#' starts a comment. Every field must be a finite number.
Status ReadCsvFile(const std::string& path, const ReadOptions& options, Recording* out);

// WAV (any PCM or float encoding libsndfile reads): channel 0, or `channel` as a 0-based
// index when it is a number. Rate from the header. Integer PCM is scaled to +-1.0; float
// samples are taken as stored. WAV has no unit: the values are taken as g.
Status ReadWavFile(const std::string& path, const ReadOptions& options, Recording* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_IO_SIGNAL_FILE_H_
