// Anti-alias FIR decimation from the integrator's rate to the requested output rate.
// A Kaiser-windowed sinc design (the window from engine/dsp/kaiser.h).
#ifndef BEARINGDX_ENGINE_SIM_DECIMATOR_H_
#define BEARINGDX_ENGINE_SIM_DECIMATOR_H_

#include <cstdint>
#include <vector>

#include "engine/core/status.h"

namespace bdx {

struct DecimatorDesign {
  int factor = 1;              // input rate / output rate, ≥ 1
  double pass_fraction = 0.4;  // pass band edge / output rate
  double stop_fraction = 0.5;  // stop band edge / output rate (≤ 0.5: no aliasing at all)
  double attenuation_db = 80;  // stop band attenuation
  bool IsValid(std::string* error) const;
};

// Linear-phase low-pass taps (odd length, unit DC gain) for decimation by design.factor.
// Group delay (taps − 1)/2 input samples.
Status DesignDecimationFilter(const DecimatorDesign& design, std::vector<double>* taps);

// A whole record decimated by design.factor through design's filter, its delay compensated:
// output k = Σ_t taps[t] · in[k·factor + (taps − 1)/2 − t], centred on input k·factor
// (samples outside the record count as 0), for k = 0 … ceil(n / factor) − 1. For records
// read whole (a recording to calibrate on); streams go through PolyphaseDecimator.
Status DecimateRecord(const std::vector<double>& in, const DecimatorDesign& design,
                      std::vector<double>* out);

// An FIR decimator by `factor` laid out for a stream fed one input sample at a time (const:
// one per model, shared by the threads that stream through it). Output k is
// Σ_j taps[j] x[k·factor + j], j = 0 … taps − 1. ceil(taps / factor) outputs are in flight at
// once; at the input `phase` samples after the newest one started, the output started m
// factors earlier takes tap phase + m·factor, so one contiguous row of the table,
// table[phase · in_flight + m] (0 past the last tap), serves them all in one vectorisable
// update, with no chain of `taps` dependent additions per output.
struct PolyphaseDecimator {
  PolyphaseDecimator() = default;
  // taps non-empty, factor ≥ 1.
  PolyphaseDecimator(const std::vector<double>& taps, int factor);
  int64_t factor = 1;
  int64_t taps = 1;
  int64_t in_flight = 1;              // outputs taking a sample at once
  std::vector<double> table = {1.0};  // factor × in_flight (default: the identity)
};

// The per-thread state of a stream through a PolyphaseDecimator (which must outlive it).
class DecimatorStream {
 public:
  explicit DecimatorStream(const PolyphaseDecimator* d);
  // Nothing fed: the next sample is x[0].
  void Reset();
  // Feeds the next input sample; true when it is the last one output k needs (k = 0, 1, …
  // in order), with that output in *y. Each output is summed tap by tap in order, so it
  // equals the direct convolution bit for bit.
  bool Feed(double x, double* y) {
    if (phase_ == d_->factor) {  // a new output starts: every sum moves one slot on
      phase_ = 0;
      ++started_;
      for (int64_t m = d_->in_flight - 1; m > 0; --m) sums_[m] = sums_[m - 1];
      sums_[0] = 0;
    }
    const double* row = &d_->table[static_cast<size_t>(phase_ * d_->in_flight)];
    const int64_t n = d_->in_flight;
    double* sums = sums_.data();
    for (int64_t m = 0; m < n; ++m) sums[m] += row[m] * x;
    const bool done = phase_ == done_phase_ && started_ >= done_slot_;
    if (done) *y = sums_[done_slot_];
    ++phase_;
    return done;
  }

 private:
  const PolyphaseDecimator* d_;
  int64_t done_phase_, done_slot_;  // where the sum that takes the last tap stands
  int64_t phase_ = 0;               // inputs since the newest output started
  int64_t started_ = 0;             // outputs started, less one
  std::vector<double> sums_;        // slot m: the output started m factors ago
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_DECIMATOR_H_
