// libFuzzer: one signal-file reader on arbitrary bytes. Built three times with
// BDX_FUZZ_READER = 0 (ReadMatFile), 1 (ReadCsvFile), 2 (ReadWavFile). The readers take a
// path, so the input goes to a per-process scratch file first. Any Status is fine; a crash,
// a sanitizer report, or an OK result with non-finite samples or a bad rate is a finding.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "engine/io/signal_file.h"
#include "fuzz/fuzz_util.h"

#ifndef BDX_FUZZ_READER
#error "define BDX_FUZZ_READER (0 mat, 1 csv, 2 wav)"
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const char* kExt[] = {".mat", ".csv", ".wav"};
  static const std::string path = bdx::fuzz::ScratchPath("reader", kExt[BDX_FUZZ_READER]);
  if (!bdx::fuzz::WriteScratch(path, data, size)) return 0;
  bdx::ReadOptions options;
  options.sample_rate_hz = 12000;   // .mat and rate-less CSV take it from here
  options.max_samples = 4'000'000;  // bounded memory per input
  bdx::Recording rec;
  bdx::Status s;
  switch (BDX_FUZZ_READER) {
    case 0:
      s = bdx::ReadMatFile(path, options, &rec);
      break;
    case 1:
      s = bdx::ReadCsvFile(path, options, &rec);
      break;
    default:
      s = bdx::ReadWavFile(path, options, &rec);
      break;
  }
  if (!s.ok()) return 0;
  if (rec.samples_g.size() > options.max_samples) std::abort();
  // WAV/CSV carry a rate; .mat gets options.sample_rate_hz.
  if (!(std::isfinite(rec.sample_rate_hz) && rec.sample_rate_hz >= 0)) std::abort();
  if (BDX_FUZZ_READER != 2) {  // CSV: "every field must be a finite number"
    for (double v : rec.samples_g) {
      if (!std::isfinite(v)) std::abort();
    }
  }
  return 0;
}
