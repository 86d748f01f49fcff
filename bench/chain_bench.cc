// The whole enhancement chain (resample if needed, AR, EVA, indices, envelope) on 1-s windows,
// one thread: prints the median and 90th-percentile time per window, ms.
//
//   chain_bench [FILE.mat] [--fs HZ] [--repeat N]      (--fs: the file's rate, default 12000)
// FILE defaults to the CWRU inner-race record 12k_Drive_End_IR007_0_105.mat when the build has
// engine/io and the recordings are present; otherwise a synthetic 12 kHz outer-race signal.
// A second line times 48 kHz windows (the resampling path) from a synthetic signal.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "engine/core/bearing.h"
#include "engine/dsp/features.h"
#ifdef BDX_CHAIN_BENCH_HAVE_IO
#include "engine/io/signal_file.h"
#endif

namespace {

std::vector<double> Synthetic(double fs, double seconds, double rpm) {
  bdx::BearingGeometry g;
  (void)bdx::FindBearing("6205-2RS", &g);  // built in
  const auto ff = bdx::ComputeFaultFrequencies(g, rpm);
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.2);
  const size_t n = static_cast<size_t>(fs * seconds);
  std::vector<double> x(n);
  for (size_t i = 0; i < n; ++i)
    x[i] = 0.5 * std::sin(2 * M_PI * ff.shaft_hz * i / fs) + noise(rng);
  for (double t = 0.001; t < seconds; t += 1.0 / (ff.bpfo_hz * 0.99)) {
    const size_t first = static_cast<size_t>(std::ceil(t * fs));
    for (size_t i = first; i < first + static_cast<size_t>(0.006 * fs) && i < n; ++i) {
      const double dt = i / fs - t;
      x[i] += std::exp(-dt / 0.0006) * std::sin(2 * M_PI * 3000 * dt);
    }
  }
  return x;
}

struct Timing {
  double median_ms = 0, p90_ms = 0;  // wall clock
  double median_cpu_ms = 0;          // this thread's CPU time (robust to a loaded machine)
  size_t windows = 0;
};

double ThreadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

Timing Time(const std::vector<double>& x, double fs, double rpm, int repeat) {
  bdx::BearingGeometry g;
  (void)bdx::FindBearing("6205-2RS", &g);  // built in
  bdx::FeatureExtractor fx;
  const size_t w = static_cast<size_t>(fs);  // 1 s
  std::vector<double> ms, cpu;
  bdx::Features f;
  for (int r = 0; r < repeat; ++r)
    for (size_t start = 0; start + w <= x.size(); start += w) {
      const double c0 = ThreadCpuMs();
      const auto t0 = std::chrono::steady_clock::now();
      const bdx::Status s = fx.Extract(x.data() + start, w, fs, rpm, g, &f);
      const auto t1 = std::chrono::steady_clock::now();
      cpu.push_back(ThreadCpuMs() - c0);
      if (!s.ok()) {
        std::fprintf(stderr, "Extract failed: %s\n", s.ToString().c_str());
        std::exit(1);
      }
      ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
  std::sort(ms.begin(), ms.end());
  std::sort(cpu.begin(), cpu.end());
  Timing t;
  if (!cpu.empty()) t.median_cpu_ms = cpu[cpu.size() / 2];
  t.windows = ms.size();
  if (!ms.empty()) {
    t.median_ms = ms[ms.size() / 2];
    t.p90_ms = ms[std::min(ms.size() - 1, ms.size() * 9 / 10)];
  }
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  std::string file;
  int repeat = 5;
  double fs = 12000;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) {
      repeat = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--fs") && i + 1 < argc) {
      fs = std::atof(argv[++i]);
    } else {
      file = argv[i];
    }
  }
  std::vector<double> x;
  double rpm = 1797;
  std::string what = "synthetic 12 kHz outer-race signal";
#ifdef BDX_CHAIN_BENCH_HAVE_IO
  if (file.empty()) {
    const char* dir = std::getenv("BEARINGDX_CWRU_DIR");
    file = std::string(dir && *dir ? dir : BDX_CWRU_DIR) + "/12k_Drive_End_IR007_0_105.mat";
  }
  bdx::ReadOptions ro;
  ro.sample_rate_hz = fs;
  bdx::Recording rec;
  const bdx::Status s = bdx::ReadMatFile(file, ro, &rec);
  if (s.ok()) {
    x = rec.samples_g;
    rpm = rec.shaft_speed_rpm > 0 ? rec.shaft_speed_rpm : rpm;
    what = file;
  } else {
    std::fprintf(stderr, "note: %s; using a synthetic signal\n", s.ToString().c_str());
  }
#else
  if (!file.empty())
    std::fprintf(stderr, "note: built without engine/io; ignoring %s\n", file.c_str());
#endif
  if (x.empty()) {
    fs = 12000;
    x = Synthetic(fs, 10, rpm);
  }
  const Timing t12 = Time(x, fs, rpm, repeat);
  std::printf(
      "chain %g Hz 1-s windows (%s): median %.2f ms (CPU %.2f ms), p90 %.2f ms over %zu "
      "windows\n",
      fs, what.c_str(), t12.median_ms, t12.median_cpu_ms, t12.p90_ms, t12.windows);
  const auto x48 = Synthetic(48000, 5, 1797);
  const Timing t48 = Time(x48, 48000, 1797, std::max(1, repeat / 2));
  std::printf(
      "chain 48 kHz 1-s windows (synthetic, resampled to 12 kHz): median %.2f ms "
      "(CPU %.2f ms), p90 %.2f ms over %zu windows\n",
      t48.median_ms, t48.median_cpu_ms, t48.p90_ms, t48.windows);
  return 0;
}
