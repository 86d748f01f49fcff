#include "engine/dsp/band_power.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/dsp/fft.h"

namespace bdx {

BandShares NanBandShares() {
  BandShares b;
  b.fill(std::nan(""));
  return b;
}

double BandOverlap(const BandShares& a, const BandShares& b) {
  double overlap = 0;
  for (int i = 0; i < kStructuralBandCount; ++i) {
    if (std::isnan(a[i]) || std::isnan(b[i])) return std::nan("");
    overlap += std::min(a[i], b[i]);
  }
  return overlap;
}

Status WelchPower(const double* x, size_t n, size_t segment, size_t lo_bin, size_t hi_bin,
                  std::vector<double>* psd) {
  if (segment < 2 || (segment & (segment - 1)) != 0)
    return Status::InvalidArgument("Welch segment must be a power of two >= 2");
  if (n < segment) return Status::InvalidArgument("signal shorter than one Welch segment");
  if (lo_bin > hi_bin || hi_bin > segment / 2)
    return Status::InvalidArgument("Welch bins out of order or above the Nyquist bin");
  psd->assign(hi_bin - lo_bin + 1, 0.0);
  const RealFft fft(segment);
  AlignedVector<double> frame(segment);
  AlignedVector<Complex> bins(fft.bins());
  int segments = 0;
  for (size_t start = 0; start + segment <= n; start += segment / 2, ++segments) {
    double mean = 0;
    for (size_t i = 0; i < segment; ++i) mean += x[start + i] / segment;
    for (size_t i = 0; i < segment; ++i)
      frame[i] = (x[start + i] - mean) * (0.5 - 0.5 * std::cos(2 * M_PI * i / segment));
    fft.Forward(frame.data(), bins.data());
    for (size_t k = lo_bin; k <= hi_bin; ++k) (*psd)[k - lo_bin] += std::norm(bins[k]);
  }
  for (double& p : *psd) p /= segments;
  return Status::Ok();
}

Status StructuralBandShares(const double* x, size_t n, double fs_hz, BandShares* out) {
  const double top_hz = kStructuralBandEdgesHz.back();
  if (!(fs_hz > 2 * top_hz))
    return Status::InvalidArgument("band shares need a sample rate above " +
                                   std::to_string(2 * top_hz) + " Hz");
  // Lines of ≈ 11.7 Hz whatever the rate (1024 samples at 12 kHz).
  const size_t segment = size_t{1} << static_cast<int>(std::lround(std::log2(fs_hz / 11.71875)));
  const size_t lo =
      static_cast<size_t>(std::ceil(kStructuralBandEdgesHz.front() * segment / fs_hz));
  const size_t hi = static_cast<size_t>(std::ceil(top_hz * segment / fs_hz)) - 1;
  std::vector<double> psd;
  BDX_RETURN_IF_ERROR(WelchPower(x, n, segment, lo, hi, &psd));
  out->fill(0);
  double total = 0;
  int band = 0;
  for (size_t k = lo; k <= hi; ++k) {
    const double f_hz = k * fs_hz / segment;
    while (f_hz >= kStructuralBandEdgesHz[band + 1]) ++band;
    (*out)[band] += psd[k - lo];
    total += psd[k - lo];
  }
  if (!(total > 0) || !std::isfinite(total))
    return Status::InvalidArgument("no power between 500 and 5500 Hz");
  for (double& s : *out) s /= total;
  return Status::Ok();
}

}  // namespace bdx
