#include "engine/io/signal_writer.h"

#include <sndfile.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "engine/io/file_util.h"

namespace bdx {
namespace {

// Appends the shortest decimal form of `v` that parses back to exactly `v`.
void AppendDouble(double v, std::string* out) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, ec == std::errc() ? end : buf);
}

Status WriteCsv(const std::string& temp, const std::vector<double>& x, double rate_hz) {
  std::FILE* f = std::fopen(temp.c_str(), "wb");
  if (f == nullptr) return Status::IoError("'" + temp + "': cannot create");
  // The interface contract fixes the CSV layout (a header, then time_s,acceleration_g rows,
  // nothing else), so a CSV carries no speed; the reader still takes a "# shaft_speed_rpm: R"
  // comment from files written elsewhere.
  std::string chunk = "time_s,acceleration_g\n";
  bool ok = true;
  for (size_t i = 0; i < x.size() && ok; ++i) {
    AppendDouble(static_cast<double>(i) / rate_hz, &chunk);
    chunk.push_back(',');
    AppendDouble(x[i], &chunk);
    chunk.push_back('\n');
    if (chunk.size() > (1 << 16) || i + 1 == x.size()) {
      ok = std::fwrite(chunk.data(), 1, chunk.size(), f) == chunk.size();
      chunk.clear();
    }
  }
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) {
    std::remove(temp.c_str());
    return Status::IoError("'" + temp + "': write failed (disk full?)");
  }
  return Status::Ok();
}

Status WriteWav(const std::string& temp, const std::vector<double>& x, double rate_hz,
                double shaft_speed_rpm) {
  SF_INFO info{};
  info.samplerate = static_cast<int>(rate_hz);
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
  SNDFILE* f = sf_open(temp.c_str(), SFM_WRITE, &info);
  if (f == nullptr) {
    return Status::IoError("'" + temp + "': cannot create WAV: " + sf_strerror(nullptr));
  }
  // No PEAK chunk: it carries a timestamp, and the same samples must give the same bytes.
  sf_command(f, SFC_SET_ADD_PEAK_CHUNK, nullptr, SF_FALSE);
  if (shaft_speed_rpm > 0) sf_set_string(f, SF_STR_COMMENT, ShaftSpeedTag(shaft_speed_rpm).c_str());
  const sf_count_t n = static_cast<sf_count_t>(x.size());
  const bool ok = sf_writef_double(f, x.data(), n) == n;
  const std::string why = ok ? "" : sf_strerror(f);
  const bool closed = sf_close(f) == 0;
  if (!ok || !closed) {
    std::remove(temp.c_str());
    return Status::IoError("'" + temp + "': WAV write failed: " + why);
  }
  return Status::Ok();
}

}  // namespace

Status WriteSignalFile(const std::string& path, const std::vector<double>& accel_g,
                       double sample_rate_hz, double shaft_speed_rpm) {
  if (!std::isfinite(sample_rate_hz) || sample_rate_hz <= 0) {
    return Status::InvalidArgument("sample_rate_hz = " + std::to_string(sample_rate_hz) +
                                   " must be finite and > 0");
  }
  if (accel_g.empty()) return Status::InvalidArgument("accel_g is empty: nothing to write");
  for (size_t i = 0; i < accel_g.size(); ++i) {
    if (!std::isfinite(accel_g[i])) {
      return Status::InvalidArgument("accel_g[" + std::to_string(i) + "] is not finite");
    }
  }
  const std::string ext = AsciiLower(std::filesystem::path(path).extension().string());
  const std::string temp = TempPathFor(path);
  if (ext == ".csv") {
    BDX_RETURN_IF_ERROR(WriteCsv(temp, accel_g, sample_rate_hz));
  } else if (ext == ".wav") {
    if (sample_rate_hz != std::round(sample_rate_hz) ||
        sample_rate_hz > std::numeric_limits<int>::max()) {
      return Status::InvalidArgument("sample_rate_hz = " + std::to_string(sample_rate_hz) +
                                     ": a WAV header holds a whole number of Hz");
    }
    if (accel_g.size() > static_cast<size_t>(std::numeric_limits<uint32_t>::max() / 4 - 64)) {
      return Status::InvalidArgument("accel_g has " + std::to_string(accel_g.size()) +
                                     " samples, more than a WAV file (4 GiB) can hold");
    }
    BDX_RETURN_IF_ERROR(WriteWav(temp, accel_g, sample_rate_hz, shaft_speed_rpm));
  } else {
    return Status::InvalidArgument("'" + path + "': unknown extension '" + ext +
                                   "' (expected .csv or .wav)");
  }
  return CommitTempFile(temp, path);
}

}  // namespace bdx
