// WAV reader on files written here with libsndfile: scaling, channels, damaged files.
#include <gtest/gtest.h>
#include <sndfile.h>

#include <cstdint>
#include <string>
#include <vector>

#include "engine/io/io_test_util.h"
#include "engine/io/signal_file.h"

namespace bdx {
namespace {

using Code = Status::Code;

// Writes interleaved 16-bit PCM.
std::string WritePcm16(const testing::TempDir& dir, const std::string& name, int rate, int channels,
                       const std::vector<int16_t>& interleaved) {
  const std::string path = dir.File(name);
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  EXPECT_NE(f, nullptr) << sf_strerror(nullptr);
  sf_writef_short(f, interleaved.data(), static_cast<sf_count_t>(interleaved.size() / channels));
  sf_close(f);
  return path;
}

TEST(WavReader, Pcm16IsScaledToPlusMinusOneAndRateComesFromHeader) {
  testing::TempDir dir;
  const std::string path = WritePcm16(dir, "a.wav", 44100, 1, {0, 16384, -32768, 32767, -8192});
  ReadOptions options;
  options.sample_rate_hz = 12000;  // ignored: the header carries the rate
  Recording rec;
  ASSERT_TRUE(ReadWavFile(path, options, &rec).ok());
  EXPECT_EQ(rec.sample_rate_hz, 44100);
  ASSERT_EQ(rec.samples_g.size(), 5u);
  EXPECT_EQ(rec.samples_g[0], 0.0);
  EXPECT_EQ(rec.samples_g[1], 0.5);
  EXPECT_EQ(rec.samples_g[2], -1.0);
  EXPECT_DOUBLE_EQ(rec.samples_g[3], 32767.0 / 32768.0);
  EXPECT_EQ(rec.samples_g[4], -0.25);
  EXPECT_EQ(rec.variable, "channel 0");
}

// Every common encoding: integer ones read back scaled to +-1 (within two quanta: libsndfile
// writes with full scale 2^(b-1) - 1 but reads with 2^(b-1)), float ones as written.
TEST(WavReader, ReadsEveryCommonEncoding) {
  struct Format {
    int subtype;
    double quantum;  // one step of the encoding relative to full scale; 0 = exact
  };
  const Format formats[] = {{SF_FORMAT_PCM_U8, 1.0 / 128},
                            {SF_FORMAT_PCM_16, 1.0 / 32768},
                            {SF_FORMAT_PCM_24, 1.0 / (1 << 23)},
                            {SF_FORMAT_PCM_32, 1.0 / (1u << 31)},
                            {SF_FORMAT_FLOAT, 0},
                            {SF_FORMAT_DOUBLE, 0}};
  const std::vector<double> x = {0.0, 0.5, -0.75, 0.123456789, -0.999};
  for (const Format& f : formats) {
    SCOPED_TRACE(f.subtype);
    testing::TempDir dir;
    const std::string path = dir.File("f.wav");
    SF_INFO info{};
    info.samplerate = 22050;
    info.channels = 1;
    info.format = SF_FORMAT_WAV | f.subtype;
    SNDFILE* file = sf_open(path.c_str(), SFM_WRITE, &info);
    ASSERT_NE(file, nullptr) << sf_strerror(nullptr);
    ASSERT_EQ(sf_writef_double(file, x.data(), static_cast<sf_count_t>(x.size())),
              static_cast<sf_count_t>(x.size()));
    sf_close(file);
    Recording rec;
    const Status s = ReadWavFile(path, {}, &rec);
    ASSERT_TRUE(s.ok()) << s.ToString();
    EXPECT_EQ(rec.sample_rate_hz, 22050);
    ASSERT_EQ(rec.samples_g.size(), x.size());
    for (size_t i = 0; i < x.size(); ++i) {
      const double tolerance = f.subtype == SF_FORMAT_FLOAT ? 1e-7 : 2 * f.quantum;
      EXPECT_NEAR(rec.samples_g[i], x[i], tolerance) << i;
    }
  }
}

TEST(WavReader, PicksChannelByIndex) {
  testing::TempDir dir;
  const std::string path = WritePcm16(dir, "st.wav", 8000, 2, {100, -16384, 200, 8192});
  Recording rec;
  ASSERT_TRUE(ReadWavFile(path, {}, &rec).ok());  // default: the first channel
  EXPECT_EQ(rec.samples_g, (std::vector<double>{100 / 32768.0, 200 / 32768.0}));
  ReadOptions options;
  options.channel = "1";
  ASSERT_TRUE(ReadWavFile(path, options, &rec).ok());
  EXPECT_EQ(rec.samples_g, (std::vector<double>{-0.5, 0.25}));
  EXPECT_EQ(rec.variable, "channel 1");
  options.channel = "2";
  EXPECT_EQ(ReadWavFile(path, options, &rec).code(), Code::kNotFound);
  options.channel = "FE";
  EXPECT_EQ(ReadWavFile(path, options, &rec).code(), Code::kInvalidArgument);
}

TEST(WavReader, DamagedFilesGiveErrors) {
  testing::TempDir dir;
  std::vector<int16_t> pcm(2000);
  for (size_t i = 0; i < pcm.size(); ++i) pcm[i] = static_cast<int16_t>(i * 13);
  const std::string good = WritePcm16(dir, "good.wav", 12000, 1, pcm);
  const std::string bytes = testing::ReadBytes(good);
  Recording rec;
  ASSERT_TRUE(ReadWavFile(good, {}, &rec).ok());
  EXPECT_EQ(rec.samples_g.size(), 2000u);
  const Status truncated =
      ReadWavFile(dir.Write("cut.wav", bytes.substr(0, bytes.size() / 2)), {}, &rec);
  EXPECT_EQ(truncated.code(), Code::kCorruption) << truncated.ToString();
  EXPECT_EQ(ReadWavFile(dir.Write("hdr.wav", bytes.substr(0, 20)), {}, &rec).code(),
            Code::kCorruption);
  EXPECT_EQ(ReadWavFile(dir.Write("empty.wav", ""), {}, &rec).code(), Code::kCorruption);
  EXPECT_EQ(ReadWavFile(dir.Write("junk.wav", std::string(1000, 'x')), {}, &rec).code(),
            Code::kCorruption);
  EXPECT_EQ(ReadWavFile(dir.File("absent.wav"), {}, &rec).code(), Code::kNotFound);
  EXPECT_EQ(ReadWavFile(dir.path().string(), {}, &rec).code(), Code::kInvalidArgument);
  // Only the header: no samples.
  const std::string no_data = WritePcm16(dir, "none.wav", 12000, 1, {});
  EXPECT_EQ(ReadWavFile(no_data, {}, &rec).code(), Code::kCorruption);
  ReadOptions options;
  options.max_samples = 1999;
  EXPECT_EQ(ReadWavFile(good, options, &rec).code(), Code::kInvalidArgument);
}

}  // namespace
}  // namespace bdx
