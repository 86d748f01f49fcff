// The development recordings brought to other sample rates, as another recorder would have
// taken them, must keep their answers: every window is resampled to the analysis rate by the
// chain, and a window at 18 kHz or more is analysed once more for its lines at its own rate
// (engine/dsp/wideband.h), so a 48 kHz or 25.6 kHz copy of a 12 kHz recording takes a path its
// original never takes. The copies are made here by band-limited interpolation in the
// frequency domain (the record's spectrum zero-padded: exact for a periodic record and
// independent of the chain's windowed-sinc resampler), from the 12 kHz record, so they hold
// nothing above 6 kHz and the answer should not move. The default mode through the shipped
// database, window by window against the same window at 12 kHz.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "client/windowing.h"
#include "engine/core/location.h"
#include "engine/dsp/fft.h"
#include "engine/io/manifest.h"
#include "engine/io/signal_file.h"
#include "engine/match/diagnoser.h"
#include "engine/match/matcher.h"
#include "engine/store/build.h"
#include "tests/cwru_data.h"
#include "tests/cwru_features.h"  // kCwruWindowS, LoadBuildFromCopy

#ifndef BDX_SOURCE_DIR
#error "BDX_SOURCE_DIR must name the repository root"
#endif

namespace bdx {
namespace {

// x (n samples) at `up`/`down` times its rate, by zero-padding its spectrum: the record is
// first cut to a multiple of `down` samples so that the new length n·up/down is whole. The
// Nyquist bin of the shorter record is split between its two images, as a real signal's is.
std::vector<double> SpectralResample(const std::vector<double>& x, int up, int down) {
  const size_t n = x.size() / down * down, m = n / down * up;
  AlignedVector<double> in(x.begin(), x.begin() + static_cast<ptrdiff_t>(n)), out(m);
  AlignedVector<Complex> spectrum(m / 2 + 1, Complex(0, 0));  // bins above n/2 stay 0
  RealFft(n).Forward(in.data(), spectrum.data());
  const double scale = 1.0 / static_cast<double>(n);  // unnormalised both ways
  for (size_t k = 0; k <= n / 2; ++k) spectrum[k] *= scale;
  if (n % 2 == 0) spectrum[n / 2] *= 0.5;
  RealFft(m).Inverse(spectrum.data(), out.data());
  return std::vector<double>(out.begin(), out.end());
}

TEST(SpectralResample, InterpolatesABandLimitedToneExactly) {
  // A 1 kHz tone at 12 kHz, whole periods long, brought to 48 kHz and to 25.6 kHz.
  const double f_hz = 1000, fs_hz = 12000;
  std::vector<double> x(1200);
  for (size_t i = 0; i < x.size(); ++i) x[i] = std::sin(2 * M_PI * f_hz * i / fs_hz);
  for (const auto& [up, down] : {std::pair{4, 1}, std::pair{32, 15}}) {
    const std::vector<double> y = SpectralResample(x, up, down);
    const double rate_hz = fs_hz * up / down;
    ASSERT_EQ(y.size(), x.size() / down * up);
    double worst = 0;
    for (size_t i = 0; i < y.size(); ++i) {
      worst = std::max(worst, std::fabs(y[i] - std::sin(2 * M_PI * f_hz * i / rate_hz)));
    }
    EXPECT_LT(worst, 1e-9) << up << "/" << down;
  }
}

struct RateCheck {
  int up, down;
  double rate_hz;
};

TEST(ResampledRecordings, KeepTheirAnswersAt48kHzAnd25_6kHz) {
  BDX_REQUIRE_CWRU();
  std::vector<ManifestEntry> manifest;
  ASSERT_TRUE(ReadManifest(testing::CwruFile("MANIFEST.tsv"), &manifest).ok());
  std::shared_ptr<const Build> build;
  const Status loaded = testing::LoadBuildFromCopy(
      (std::filesystem::path(BDX_SOURCE_DIR) / "deploy" / "default.db").string(), &build);
  ASSERT_TRUE(loaded.ok()) << loaded.ToString();
  const Diagnoser diagnoser(std::make_shared<const Matcher>(build));
  FeatureExtractor workspace;

  const RateCheck rates[] = {{4, 1, 48000}, {32, 15, 25600}};
  constexpr int kRates = 2;
  int windows[kRates] = {}, same[kRates] = {}, files = 0, files_same[kRates] = {};
  const int kLocations = static_cast<int>(Location::kBall) + 1;
  for (const ManifestEntry& entry : manifest) {
    if (entry.sample_rate_hz != 12000) continue;  // the copies are made from 12 kHz records
    Recording rec;
    DiagnoseQuery query;
    ASSERT_TRUE(testing::ReadCwruRecording(entry, &rec, &query.shaft_speed_rpm).ok()) << entry.file;
    query.sample_rate_hz = rec.sample_rate_hz;
    // The 12 kHz answers, once per file.
    const std::vector<WindowSpan> spans =
        CutWindows(rec.samples_g.size(), rec.sample_rate_hz, testing::kCwruWindowS);
    std::vector<Diagnosis> originals(spans.size());
    std::vector<int> original_votes;
    for (size_t w = 0; w < spans.size(); ++w) {
      ASSERT_TRUE(diagnoser
                      .Diagnose(rec.samples_g.data() + spans[w].start, spans[w].length, query,
                                &workspace, &originals[w])
                      .ok());
      original_votes.push_back(static_cast<int>(originals[w].match.location));
    }
    const int original_majority = MajorityVote(original_votes, kLocations);
    ++files;
    for (int k = 0; k < kRates; ++k) {
      const RateCheck& rate = rates[k];
      const std::vector<double> copy = SpectralResample(rec.samples_g, rate.up, rate.down);
      DiagnoseQuery copy_query = query;
      copy_query.sample_rate_hz = rate.rate_hz;
      // The copy is cut to a multiple of `down` samples first: never more windows than the
      // original (the same ones, unless the cut took a whole window's tail).
      const std::vector<WindowSpan> copy_spans =
          CutWindows(copy.size(), rate.rate_hz, testing::kCwruWindowS);
      ASSERT_LE(copy_spans.size(), spans.size()) << entry.file;
      std::vector<int> copy_votes;
      for (size_t w = 0; w < copy_spans.size(); ++w) {
        Diagnosis resampled;
        ASSERT_TRUE(diagnoser
                        .Diagnose(copy.data() + copy_spans[w].start, copy_spans[w].length,
                                  copy_query, &workspace, &resampled)
                        .ok());
        const Diagnosis& original = originals[w];
        ++windows[k];
        same[k] += original.match.location == resampled.match.location;
        copy_votes.push_back(static_cast<int>(resampled.match.location));
        if (original.match.location != resampled.match.location) {
          // What the enhancement made of each copy: where it settled decides the answer.
          std::printf("  %s window %zu at %.0f Hz: %s -> %s\n", entry.file.c_str(), w, rate.rate_hz,
                      std::string(LocationToString(original.match.location)).c_str(),
                      std::string(LocationToString(resampled.match.location)).c_str());
          const Diagnosis* both[] = {&original, &resampled};
          for (const Diagnosis* d : both) {
            const Features& f = d->features;
            std::printf(
                "    AR order %d, EVA %d taps (kurtosis %.2f), BPFO %.2f BPFI %.2f 2xBSF "
                "%.2f, residual kurtosis %.3f\n",
                f.ar_order, f.eva_filter_length, f.kurtosis_enhanced, f.envelope.bpfo,
                f.envelope.bpfi, f.envelope.bsf2, f.kurtosis_ar);
          }
        }
      }
      const int copy_majority = MajorityVote(copy_votes, kLocations);
      files_same[k] += original_majority == copy_majority;
      EXPECT_EQ(original_majority, copy_majority) << entry.file << " at " << rate.rate_hz << " Hz";
    }
  }
  for (int k = 0; k < kRates; ++k) {
    ASSERT_GT(windows[k], 0);
    const double agreement = static_cast<double>(same[k]) / windows[k];
    std::printf("at %.0f Hz: %d of %d windows (%.1f %%) and %d of %d files answered as at 12 kHz\n",
                rates[k].rate_hz, same[k], windows[k], 100 * agreement, files_same[k], files);
    // Measured on grid-9: 175 of 180 (97.2 %) at both rates, every file's majority unchanged
    // (grid-8's chain, the AR order by the plain maximum: 172, 95.6 %). The windows that move
    // lie in the files with no signature of their fault (ball 0.007 inch, outer 0.014 inch:
    // README, "What it can and cannot see") and the 0.021-inch ball fault; their EVA stage
    // settles on another length or optimum (the lines printed above). The floor is that level
    // less 3 windows.
    EXPECT_GE(agreement, 0.955) << rates[k].rate_hz << " Hz";
  }
}

}  // namespace
}  // namespace bdx
