// WAV reader (libsndfile). libsndfile scales integer PCM to +-1.0 when reading doubles and
// passes float samples through unchanged.
#include <sndfile.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "engine/io/file_util.h"
#include "engine/io/signal_file.h"

namespace bdx {
namespace {

struct SndfileCloser {
  void operator()(SNDFILE* f) const { sf_close(f); }
};

// Frames per read: bounds the interleaved buffer for many-channel files.
constexpr sf_count_t kChunkFrames = 1 << 16;

uint32_t Le32(const unsigned char* p) {
  return p[0] | (p[1] << 8) | (p[2] << 16) | (uint32_t{p[3]} << 24);
}

// libsndfile quietly shortens a RIFF/WAVE file whose data chunk runs past the end of the file;
// we call that truncation. Streaming writers that leave the size 0 or 0xFFFFFFFF are left to
// libsndfile, as are formats other than little-endian RIFF.
Status CheckRiffDataChunk(const std::string& path, uint64_t size) {
  std::ifstream in(path, std::ios::binary);
  unsigned char head[12];
  if (!in.read(reinterpret_cast<char*>(head), 12)) return Status::Ok();
  if (std::memcmp(head, "RIFF", 4) != 0 || std::memcmp(head + 8, "WAVE", 4) != 0) {
    return Status::Ok();
  }
  uint64_t pos = 12;
  unsigned char chunk[8];
  while (pos + 8 <= size) {
    in.seekg(static_cast<std::streamoff>(pos));
    if (!in.read(reinterpret_cast<char*>(chunk), 8)) return Status::Ok();
    const uint64_t bytes = Le32(chunk + 4);
    if (std::memcmp(chunk, "data", 4) == 0) {
      const uint64_t available = size - pos - 8;
      if (bytes != 0 && bytes != 0xFFFFFFFFu && bytes > available) {
        return Status::Corruption("'" + path + "' is truncated: its data chunk declares " +
                                  std::to_string(bytes) + " bytes but only " +
                                  std::to_string(available) + " follow");
      }
      return Status::Ok();
    }
    pos += 8 + bytes + (bytes & 1);
  }
  return Status::Ok();
}

}  // namespace

Status ReadWavFile(const std::string& path, const ReadOptions& options, Recording* out) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument(error);
  uint64_t size = 0;
  BDX_RETURN_IF_ERROR(CheckRegularFile(path, &size));
  if (size == 0) return Status::Corruption("'" + path + "' is empty (0 bytes), not a WAV file");

  // Channel: a 0-based index, or the default (CWRU "DE") meaning the first channel.
  int channel = 0;
  {
    const std::string& c = options.channel;
    const auto [end, ec] = std::from_chars(c.data(), c.data() + c.size(), channel);
    if (ec != std::errc() || end != c.data() + c.size() || channel < 0) {
      if (c != ReadOptions().channel) {
        return Status::InvalidArgument("'" + path +
                                       "': WAV channels are numbered (0, 1, ...); "
                                       "ReadOptions::channel = '" +
                                       c + "' is not an index");
      }
      channel = 0;
    }
  }

  BDX_RETURN_IF_ERROR(CheckRiffDataChunk(path, size));

  SF_INFO info{};
  std::unique_ptr<SNDFILE, SndfileCloser> file(sf_open(path.c_str(), SFM_READ, &info));
  if (!file) {
    const int code = sf_error(nullptr);
    const std::string why = sf_error_number(code);
    if (code == SF_ERR_SYSTEM) return Status::IoError("'" + path + "': " + why);
    return Status::Corruption("'" + path + "' is not a readable WAV file: " + why);
  }
  if (info.channels <= 0 || info.samplerate <= 0) {
    return Status::Corruption("'" + path + "': header declares " + std::to_string(info.channels) +
                              " channels at " + std::to_string(info.samplerate) + " Hz");
  }
  if (channel >= info.channels) {
    return Status::NotFound("'" + path + "' has " + std::to_string(info.channels) +
                            " channel(s); channel index " + std::to_string(channel) +
                            " does not exist");
  }
  if (info.frames <= 0) return Status::Corruption("'" + path + "' holds no samples");
  if (static_cast<uint64_t>(info.frames) > options.max_samples) {
    return Status::InvalidArgument(
        "'" + path + "' has " + std::to_string(info.frames) +
        " samples, more than ReadOptions::max_samples = " + std::to_string(options.max_samples));
  }

  Recording rec;
  rec.samples_g.reserve(static_cast<size_t>(info.frames));
  std::vector<double> buffer(static_cast<size_t>(kChunkFrames) * info.channels);
  while (static_cast<sf_count_t>(rec.samples_g.size()) < info.frames) {
    const sf_count_t got = sf_readf_double(file.get(), buffer.data(), kChunkFrames);
    if (got <= 0) break;
    for (sf_count_t i = 0; i < got; ++i) {
      const double v = buffer[static_cast<size_t>(i) * info.channels + channel];
      if (!std::isfinite(v)) {
        return Status::Corruption("'" + path + "': sample " + std::to_string(rec.samples_g.size()) +
                                  " of channel " + std::to_string(channel) + " is " +
                                  (std::isnan(v) ? "NaN" : "infinite"));
      }
      rec.samples_g.push_back(v);
    }
  }
  if (sf_error(file.get()) != SF_ERR_NO_ERROR) {
    return Status::Corruption("'" + path + "': read failed after " +
                              std::to_string(rec.samples_g.size()) +
                              " samples: " + sf_strerror(file.get()));
  }
  if (static_cast<sf_count_t>(rec.samples_g.size()) != info.frames) {
    return Status::Corruption("'" + path + "' is truncated: header declares " +
                              std::to_string(info.frames) + " frames, only " +
                              std::to_string(rec.samples_g.size()) + " could be read");
  }
  rec.sample_rate_hz = info.samplerate;
  rec.variable = "channel " + std::to_string(channel);
  // WriteSignalFile puts the shaft speed into the file's comment.
  if (const char* comment = sf_get_string(file.get(), SF_STR_COMMENT); comment != nullptr) {
    double rpm = 0;
    if (FindShaftSpeedTag(comment, &rpm)) rec.shaft_speed_rpm = rpm;
  }
  *out = std::move(rec);
  return Status::Ok();
}

}  // namespace bdx
