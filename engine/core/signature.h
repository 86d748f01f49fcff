// The value types of a window's signature, shared by every layer: the paper's six
// dimensionless indices, the envelope evidence, everything the enhancement chain reports for
// one window (engine/dsp/features.h computes them), and the 12-feature layout of a database
// row (engine/store, engine/match).
#ifndef BEARINGDX_ENGINE_CORE_SIGNATURE_H_
#define BEARINGDX_ENGINE_CORE_SIGNATURE_H_

#include <array>
#include <limits>

#include "engine/core/bearing.h"

namespace bdx {

// The paper's six dimensionless indices (§6.2). Formulas are documented in indices.h.
struct Indices {
  double impulse_factor = 0;     // max|x| / mean|x|
  double margin_factor = 0;      // max|x| / (mean √|x|)²
  double mean_frequency = 0;     // spectral centroid / analysis Nyquist, dimensionless
  double spectral_skewness = 0;  // of the amplitude-spectrum line values
  double spectral_kurtosis = 0;  // of the amplitude-spectrum line values
  double rms_ratio = 0;          // RMS frequency / spectral centroid, dimensionless
  static constexpr int kCount = 6;
  std::array<double, kCount> AsArray() const {
    return {impulse_factor,    margin_factor,     mean_frequency,
            spectral_skewness, spectral_kurtosis, rms_ratio};
  }
};

// Strength of the characteristic lines in the squared-envelope spectrum of the enhanced
// signal, each a dimensionless ratio of the line's peak (searched within a tolerance of the
// expected frequency) to the median of the local background around it. ~1–3 means "no line"
// (the largest noise value in the search interval); details and the harmonic weighting in
// envelope.h.
struct EnvelopeEvidence {
  double bpfo = 0;            // outer-race pass line (harmonics 1..3 combined, weights 1/h)
  double bpfi = 0;            // inner-race pass line (harmonics 1..3 combined)
  double bpfi_sidebands = 0;  // BPFI ± f_r sidebands combined
  double bsf2 = 0;            // 2×BSF (ball defect striking both races), harmonics 1..3
  double ftf = 0;             // cage line
  double shaft = 0;           // f_r line
  static constexpr int kCount = 6;
  std::array<double, kCount> AsArray() const {
    return {bpfo, bpfi, bpfi_sidebands, bsf2, ftf, shaft};
  }
};

// Lines at the shaft's orders in the same squared-envelope spectrum (engine/dsp/envelope.h,
// step 4). Impacts once per turn (a knock, a rub, a loose part) put lines at every integer order
// m·f_r, impacts every second turn (a looseness) at every half order too, and one of those can
// sit inside a race family's slip search and pass for a race line (3.5·f_r at the edge of the
// 6205's BPFO search; 3 and 4·f_r inside the 6203's BPFO and 2×BSF searches). Each comb is
// measured away from the bearing's own lines; where one stands, the race lines are searched
// again without the harmonics that fall on its orders. Never a row feature: the matcher's rules
// read the race lines below (RuleLines).
struct ShaftOrderComb {
  double integer_orders = 0;  // median line strength at m·f_r, m ≥ 2, off the bearing's lines
  double half_orders = 0;     // the same at (m + ½)·f_r, m ≥ 1
  // The standing comb's step, shaft orders: 0.5 when half_orders reaches
  // EnvelopeOptions::shaft_comb_min_ratio, else 1 when integer_orders does, else 0 (none).
  double step_orders = 0;
  // BPFO, BPFI and 2×BSF searched without the harmonics on the standing comb's orders (BPFI
  // alone keeps the integer orders where its own frequency lies on one), never above the plain
  // search's (EnvelopeEvidence); equal to it when none stands. NaN: not measured (the lines are
  // then read as they are).
  double bpfo = std::numeric_limits<double>::quiet_NaN();
  double bpfi = std::numeric_limits<double>::quiet_NaN();
  double bsf2 = std::numeric_limits<double>::quiet_NaN();
  // The integer orders' comb stands and BPFI lies on one of its orders, so BPFI was searched
  // with them: an inner race modulated at f_r and a knock every turn then put the same lines
  // there, which a window this short cannot tell apart (the 6203's BPFI, 4.95 f_r, in 1 s).
  bool bpfi_on_comb = false;
  // A comb stands and took a race line that reached `threshold` below it.
  bool TookRaceLine(const EnvelopeEvidence& lines, double threshold) const;
  // The half orders' comb stands (impacts every second turn).
  bool HalfOrdersStand() const { return step_orders > 0 && step_orders < 1; }
};

// The envelope lines of a window recorded well above the analysis rate, analysed once more at
// (up to) its own rate, so that a band above the analysis rate's envelope limit (4.69 kHz at
// 12 kHz) is searched too (engine/dsp/wideband.h). Never a row feature: the database's rows
// are analysed at the analysis rate; the matcher's rules read these lines (matcher.h, steps
// 0, 4, 4b, 5) where they are stronger.
struct WidebandEvidence {
  double sample_rate_hz = 0;  // rate analysed, Hz; 0: not analysed (window too slow, or off)
  double band_low_hz = 0;     // the band demodulated (kurtogram choice), Hz
  double band_high_hz = 0;
  double kurtosis_residual = 0;  // kurtosis of the AR residual at that rate (3 for Gaussian)
  EnvelopeEvidence lines;        // line strengths, as EnvelopeEvidence
  ShaftOrderComb shaft_comb;     // the shaft's orders in the same spectrum
  bool analysed() const { return sample_rate_hz > 0; }
};

// Everything the chain computes for one window.
struct Features {
  Indices indices;
  EnvelopeEvidence envelope;
  ShaftOrderComb shaft_comb;     // the shaft's orders in the envelope's spectrum
  WidebandEvidence wideband;     // lines above the analysis band (not analysed: rate 0)
  FaultFrequencies frequencies;  // the characteristic frequencies used, Hz
  int ar_order = 0;              // chosen AR order p
  int eva_filter_length = 0;     // chosen EVA equalizer length L
  double kurtosis_input = 0;     // kurtosis of the resampled input (3 for Gaussian)
  double kurtosis_ar = 0;        // kurtosis of the AR residual
  double kurtosis_enhanced = 0;  // kurtosis of the EVA output
};

// The strongest race line of a set of lines: the largest of BPFO, BPFI and 2×BSF.
double StrongestRaceLine(const EnvelopeEvidence& e);
// The lines the matcher's rules read (engine/match/matcher.h, step 0): `envelope` (the row
// features' lines), or the wideband lines when analysed and their strongest race line is
// stronger, each with its race lines as the shaft comb left them (ShaftOrderComb: a line on a
// standing comb's orders is the comb's). *from_wideband (may be null) says which was read.
EnvelopeEvidence RuleLines(const EnvelopeEvidence& envelope, const ShaftOrderComb& comb,
                           const WidebandEvidence& wideband, bool* from_wideband = nullptr);
// `lines` with its race lines lowered to the comb's (the min of each pair).
EnvelopeEvidence WithoutShaftComb(const EnvelopeEvidence& lines, const ShaftOrderComb& comb);

// Feature vector layout of a row: the six indices (Indices::AsArray order) followed by the
// six envelope-evidence ratios (EnvelopeEvidence::AsArray order).
inline constexpr int kIndexFeatureCount = Indices::kCount;                           // 6
inline constexpr int kEnvelopeFeatureCount = EnvelopeEvidence::kCount;               // 6
inline constexpr int kRowFeatureCount = kIndexFeatureCount + kEnvelopeFeatureCount;  // 12
using FeatureVector = std::array<double, kRowFeatureCount>;

// Indices then envelope, in the layout above.
FeatureVector ToFeatureVector(const Indices& indices, const EnvelopeEvidence& envelope);
// The inverse: f (kRowFeatureCount values in that layout) back into indices and envelope.
void FromFeatureVector(const double* f, Indices* indices, EnvelopeEvidence* envelope);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_CORE_SIGNATURE_H_
