#include "engine/dsp/envelope.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "engine/core/bearing.h"
#include "engine/dsp/test_signals.h"

namespace bdx {
namespace {

FaultFrequencies Frequencies6205(double rpm) {
  BearingGeometry g;
  EXPECT_TRUE(FindBearing("6205-2RS", &g).ok());
  return ComputeFaultFrequencies(g, rpm);
}

double StrongestOtherFaultLine(const EnvelopeEvidence& e, double* exclude) {
  double m = 0;
  for (double* v : {&const_cast<EnvelopeEvidence&>(e).bpfo, &const_cast<EnvelopeEvidence&>(e).bpfi,
                    &const_cast<EnvelopeEvidence&>(e).bsf2, &const_cast<EnvelopeEvidence&>(e).ftf})
    if (v != exclude) m = std::max(m, *v);
  return m;
}

TEST(Envelope, OuterRaceImpactsShowBpfoWithSlip) {
  const double rpm = 1797;
  const auto ff = Frequencies6205(rpm);
  testing::FaultSignalSpec spec;
  spec.shaft_hz = ff.shaft_hz;
  spec.impact_rate_hz = ff.bpfo_hz * 0.985;  // 1.5 % slip
  const auto x = testing::FaultSignal(spec);
  EnvelopeAnalyzer env(x.size());
  EnvelopeEvidence e;
  env.Compute(x.data(), x.size(), spec.fs_hz, ff, &e);
  EXPECT_GT(e.bpfo, 10.0);
  EXPECT_GT(e.bpfo, 3.0 * StrongestOtherFaultLine(e, &e.bpfo)) << e.bpfi << " " << e.bsf2;
  // The band kept contains the 3 kHz resonance.
  EXPECT_LT(env.band_low_hz(), 3000.0);
  EXPECT_GT(env.band_high_hz(), 3000.0);
}

// Outer-race impacts ringing at 3 kHz, plus three isolated bursts at 5.7 kHz, in the roll-off
// of a 12 kHz recorder's anti-alias filter: alone in their band, the bursts give it the
// highest spectral kurtosis although it holds no fault line.
std::vector<double> ImpactsWithBurstsNearNyquist(const FaultFrequencies& ff, double fs) {
  testing::FaultSignalSpec spec;
  spec.shaft_hz = ff.shaft_hz;
  spec.impact_rate_hz = ff.bpfo_hz;
  std::vector<double> x = testing::FaultSignal(spec);
  for (double t0 : {0.213, 0.517, 0.838}) {
    for (size_t i = static_cast<size_t>(t0 * fs); i < x.size() && i < (t0 + 0.006) * fs; ++i) {
      const double t = static_cast<double>(i) / fs - t0;
      x[i] += 3.0 * std::exp(-t / 0.0006) * std::sin(2 * M_PI * 5700 * t);
    }
  }
  return x;
}

TEST(Envelope, BandStaysUnderTheAliasFreeLimit) {
  const auto ff = Frequencies6205(1797);
  const double fs = 12000;
  const auto x = ImpactsWithBurstsNearNyquist(ff, fs);
  EnvelopeAnalyzer env(x.size());
  EnvelopeEvidence e;
  env.Compute(x.data(), x.size(), fs, ff, &e);
  EXPECT_LE(env.band_high_hz(), fs / 2.56 + 1);
  EXPECT_LT(env.band_low_hz(), 3000.0);
  EXPECT_GT(env.band_high_hz(), 3000.0);
  EXPECT_GT(e.bpfo, 10.0);
}

TEST(Envelope, BandUpToNyquistFollowsIsolatedBurstsAndLosesTheLine) {
  // The failure the limit prevents (a CWRU outer-race window answered "no race line").
  const auto ff = Frequencies6205(1797);
  const double fs = 12000;
  const auto x = ImpactsWithBurstsNearNyquist(ff, fs);
  EnvelopeOptions o;
  o.max_band_fraction = 0.5;
  EnvelopeAnalyzer env(x.size(), o);
  EnvelopeEvidence e;
  env.Compute(x.data(), x.size(), fs, ff, &e);
  EXPECT_GT(env.band_low_hz(), 4500.0);
  EXPECT_LT(e.bpfo, 4.0);
}

TEST(Envelope, RejectsAnAliasFreeLimitAboveNyquist) {
  EnvelopeOptions o;
  std::string error;
  o.max_band_fraction = 0.6;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("max_band_fraction"), std::string::npos);
  o.max_band_fraction = 0;
  EXPECT_FALSE(o.IsValid(&error));
}

TEST(Envelope, InnerRaceImpactsShowBpfiAndShaftSidebands) {
  const double rpm = 1772;
  const auto ff = Frequencies6205(rpm);
  testing::FaultSignalSpec spec;
  spec.shaft_hz = ff.shaft_hz;
  spec.impact_rate_hz = ff.bpfi_hz * 1.01;
  spec.am_depth = 0.8;
  const auto x = testing::FaultSignal(spec);
  EnvelopeAnalyzer env(x.size());
  EnvelopeEvidence e;
  env.Compute(x.data(), x.size(), spec.fs_hz, ff, &e);
  EXPECT_GT(e.bpfi, 10.0);
  EXPECT_GT(e.bpfi, 3.0 * StrongestOtherFaultLine(e, &e.bpfi));
  EXPECT_GT(e.bpfi_sidebands, 5.0);
  // The modulation itself shows at f_r in the squared envelope.
  EXPECT_GT(e.shaft, 5.0);
}

TEST(Envelope, WhiteNoiseShowsNoLines) {
  std::mt19937 rng(12);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(12000);
  for (auto& v : x) v = g(rng);
  EnvelopeAnalyzer env(x.size());
  EnvelopeEvidence e;
  env.Compute(x.data(), x.size(), 12000, Frequencies6205(1797), &e);
  for (double v : e.AsArray()) {
    EXPECT_GT(v, 0.5);
    EXPECT_LT(v, 4.0);
  }
}

TEST(Envelope, SpectrumPeaksAtAnAmplitudeModulationFrequency) {
  // x = (1 + 0.5 cos 2π·37 t) · sin 2π·2000 t: squared envelope has lines at 37 and 74 Hz.
  const double fs = 12000;
  std::vector<double> x(24000);
  for (size_t i = 0; i < x.size(); ++i) {
    const double t = i / fs;
    x[i] = (1 + 0.5 * std::cos(2 * M_PI * 37 * t)) * std::sin(2 * M_PI * 2000 * t);
  }
  EnvelopeOptions opts;
  opts.select_band = false;
  EnvelopeAnalyzer env(x.size(), opts);
  EnvelopeEvidence e;
  env.Compute(x.data(), x.size(), fs, Frequencies6205(1797), &e);
  const double* s = env.spectrum();
  size_t arg = 1;
  for (size_t k = 1; k < env.spectrum_size(); ++k)
    if (s[k] > s[arg]) arg = k;
  EXPECT_NEAR(arg * env.resolution_hz(), 37.0, env.resolution_hz());
  // |x|² envelope = (1 + 0.5 cos)² = 1.125 + cos + 0.125 cos 2·: amplitude ratio 8 at 37 vs 74.
  const double a1 = s[static_cast<size_t>(std::lround(37 / env.resolution_hz()))];
  const double a2 = s[static_cast<size_t>(std::lround(74 / env.resolution_hz()))];
  EXPECT_NEAR(a1 / a2, 8.0, 0.8);
}

// The plain lines of one window at 12 kHz and its shaft-order combs.
struct CombReading {
  EnvelopeEvidence lines;
  ShaftOrderComb comb;
};
CombReading ReadCombs(const std::vector<double>& x, const FaultFrequencies& ff,
                      const EnvelopeOptions& options = {}) {
  EnvelopeAnalyzer env(x.size(), options);
  CombReading r;
  env.Compute(x.data(), x.size(), 12000, ff, &r.lines, &r.comb);
  return r;
}

// A knock every second shaft turn (a looseness): a 3 kHz ring each time, its instant jittered by
// 0.5 ms (RMS), as a knock's is.
testing::FaultSignalSpec EverySecondTurnKnock(const FaultFrequencies& ff, unsigned seed) {
  testing::FaultSignalSpec spec;
  spec.shaft_hz = ff.shaft_hz;
  spec.impact_rate_hz = ff.shaft_hz / 2;
  spec.jitter = 0.5e-3 * spec.impact_rate_hz;  // fraction of the period
  spec.seed = seed;
  return spec;
}

TEST(Envelope, KnockEverySecondTurnIsAHalfOrderCombNotABpfoLine) {
  const auto ff = Frequencies6205(1797);
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto x = testing::FaultSignal(EverySecondTurnKnock(ff, seed));
    const auto [e, comb] = ReadCombs(x, ff);
    // 3.5 f_r lies 2.4 % below the 6205's BPFO, at the edge of its 2 % slip search: the plain
    // search reads it as a line.
    EXPECT_GT(e.bpfo, 5.0) << seed;
    EXPECT_GT(comb.half_orders, 4.0) << seed;
    EXPECT_GT(comb.integer_orders, 4.0) << seed;
    // Below the matcher's line threshold (6); what is left is the comb lines' skirts at the
    // edges of the slip search.
    EXPECT_LT(comb.bpfo, 0.75 * e.bpfo) << seed;
    EXPECT_LT(comb.bpfo, 6.0) << seed;
    EXPECT_LT(comb.bpfi, 6.0) << seed;
    EXPECT_LE(comb.bsf2, e.bsf2) << seed;
  }
}

TEST(Envelope, BpfoTrainKeepsItsLineBesideALooseness) {
  const auto ff = Frequencies6205(1797);
  testing::FaultSignalSpec outer;
  outer.shaft_hz = ff.shaft_hz;
  outer.impact_rate_hz = ff.bpfo_hz * 0.99;
  outer.shaft_amplitude = 0;
  auto x = testing::FaultSignal(outer);
  const auto knock = testing::FaultSignal(EverySecondTurnKnock(ff, 7));
  for (size_t i = 0; i < x.size(); ++i) x[i] += 2.0 * knock[i];
  const auto [e, comb] = ReadCombs(x, ff);
  EXPECT_GT(comb.half_orders, 4.0);
  EXPECT_GT(e.bpfo, 10.0);
  EXPECT_GT(comb.bpfo, 0.9 * e.bpfo);
}

TEST(Envelope, RaceDefectsMakeNoHalfOrderComb) {
  const auto ff = Frequencies6205(1772);
  testing::FaultSignalSpec outer;
  outer.shaft_hz = ff.shaft_hz;
  outer.impact_rate_hz = ff.bpfo_hz * 0.985;
  testing::FaultSignalSpec inner = outer;
  inner.impact_rate_hz = ff.bpfi_hz * 1.01;
  inner.am_depth = 0.8;
  for (const auto& spec : {outer, inner}) {
    const auto x = testing::FaultSignal(spec);
    const auto [e, comb] = ReadCombs(x, ff);
    EXPECT_LT(comb.half_orders, 3.0);
    EXPECT_EQ(comb.bpfo, e.bpfo);
    EXPECT_EQ(comb.bpfi, e.bpfi);
    EXPECT_EQ(comb.bsf2, e.bsf2);
  }
}

FaultFrequencies Frequencies(const char* bearing, double rpm) {
  BearingGeometry g;
  EXPECT_TRUE(FindBearing(bearing, &g).ok());
  return ComputeFaultFrequencies(g, rpm);
}

// A ball defect's train at 2×BSF, modulated at the cage rate as the ball passes the load zone,
// puts lines at k·FTF. A bearing whose cage turns at exactly 3/8 of the shaft would put the 4th
// and the 12th of them on 1.5 and 4.5 f_r, two of the four half orders the comb reads: its
// median must still not stand, or a ball defect without its 2×BSF line would be answered a
// looseness. The 6205 (FTF 0.398 f_r), the 6203 (0.382) and such a bearing (pitch = 4 ball
// diameters: 0.375); regular and jittered impacts.
TEST(Envelope, BallDefectsMakeNoHalfOrderCombEvenWithTheCageAtThreeEighths) {
  BearingGeometry three_eighths;
  ASSERT_TRUE(FindBearing("6205-2RS", &three_eighths).ok());
  three_eighths.pitch_diameter_mm = 4 * three_eighths.ball_diameter_mm;
  std::vector<FaultFrequencies> bearings = {Frequencies("6205-2RS", 1797),
                                            Frequencies("6203-2RS", 1797),
                                            ComputeFaultFrequencies(three_eighths, 1797)};
  EXPECT_NEAR(bearings[2].ftf_hz / bearings[2].shaft_hz, 0.375, 1e-9);
  for (const FaultFrequencies& ff : bearings) {
    for (double jitter : {0.005, 0.03}) {
      for (unsigned seed : {1u, 2u}) {
        testing::FaultSignalSpec spec;
        spec.shaft_hz = ff.ftf_hz;  // the modulation's rate (FaultSignalSpec::am_depth)
        spec.impact_rate_hz = 2 * ff.bsf_hz * 0.99;
        spec.am_depth = 0.9;
        spec.jitter = jitter;
        spec.seed = seed;
        const auto [e, comb] = ReadCombs(testing::FaultSignal(spec), ff);
        EXPECT_GT(e.ftf, 6.0);  // the cage lines are there
        EXPECT_LT(comb.half_orders, 3.0) << "FTF " << ff.ftf_hz / ff.shaft_hz << " f_r";
        EXPECT_EQ(comb.step_orders, 0.0);
        EXPECT_EQ(comb.bsf2, e.bsf2);
      }
    }
  }
}

// Knocks exactly once a turn put lines at every integer order. The 6205's BPFI (5.415 f_r) lies
// off them, so its search drops the orders its harmonics can reach (11 and 16 f_r, 1.6 % and
// 1.5 % from 2x and 3x BPFI); the 6203's BPFO (3.05 f_r) and 2xBSF (3.99 f_r) lie within their
// slip search of 3 and 4 f_r and are dropped too, while its BPFI (4.95 f_r, 1.3 Hz from 5 f_r at
// 1500 rpm) is kept: there a comb and an inner race cannot be told apart in a second.
TEST(Envelope, KnockEveryTurnIsAnIntegerOrderComb) {
  for (const char* bearing : {"6205-2RS", "6203-2RS"}) {
    const auto ff = Frequencies(bearing, bearing[3] == '5' ? 1797 : 1500);
    testing::FaultSignalSpec spec;
    spec.shaft_hz = ff.shaft_hz;
    spec.impact_rate_hz = ff.shaft_hz;
    spec.jitter = 0;
    const auto x = testing::FaultSignal(spec);
    const auto [e, comb] = ReadCombs(x, ff);
    EXPECT_GT(comb.integer_orders, 4.0) << bearing;
    EXPECT_LT(comb.half_orders, 3.0) << bearing;
    EXPECT_LT(comb.bpfo, 6.0) << bearing;
    EXPECT_LT(comb.bsf2, 6.0) << bearing;
    if (bearing[3] == '5') {
      EXPECT_LT(comb.bpfi, 6.0) << bearing;
      EXPECT_FALSE(comb.bpfi_on_comb) << bearing;
    } else {
      EXPECT_GT(e.bpfo, 6.0) << "3 f_r passes for the 6203's BPFO";
      EXPECT_GT(e.bsf2, 6.0) << "4 f_r passes for the 6203's 2xBSF";
      EXPECT_EQ(comb.bpfi, e.bpfi) << bearing;
      EXPECT_TRUE(comb.bpfi_on_comb) << "the 6203's BPFI, 1.3 Hz from 5 f_r, is kept and said so";
    }
  }
  // In 4 s the lines are 0.25 Hz wide, the 6203's BPFI lies off 5 f_r, and its search drops the
  // comb's line (a knock's instant jittered by 0.5 ms, as a real one's wanders).
  const auto ff = Frequencies("6203-2RS", 1500);
  testing::FaultSignalSpec spec;
  spec.shaft_hz = ff.shaft_hz;
  spec.impact_rate_hz = ff.shaft_hz;
  spec.jitter = 0.5e-3 * spec.impact_rate_hz;
  spec.duration_s = 4;
  const auto x = testing::FaultSignal(spec);
  const auto [e, comb] = ReadCombs(x, ff);
  EXPECT_GT(e.bpfi, 6.0);
  EXPECT_LT(comb.bpfi, 6.0);
  EXPECT_FALSE(comb.bpfi_on_comb);
}

// An inner race struck hardest at the bottom of the turn makes an integer-order comb of its own
// (its impacts' height repeats every turn); its BPFI keeps its strength.
TEST(Envelope, InnerRaceInALoadZoneKeepsItsLineBesideItsOwnComb) {
  const auto ff = Frequencies6205(1797);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<double> x(12000);
  for (double& v : x) v = noise(rng);
  const double rate = ff.bpfi_hz * 1.005;
  for (double t = 0.002; t < 1; t += 1 / rate) {
    const double zone = std::pow(0.5 * (1 + std::cos(2 * M_PI * ff.shaft_hz * t)), 3);
    const size_t first = static_cast<size_t>(std::ceil(t * 12000));
    for (size_t i = first; i < first + 80 && i < x.size(); ++i) {
      const double dt = static_cast<double>(i) / 12000 - t;
      x[i] += zone * std::exp(-dt / 0.6e-3) * std::sin(2 * M_PI * 3000 * dt);
    }
  }
  const auto [e, comb] = ReadCombs(x, ff);
  EXPECT_GT(comb.integer_orders, 4.0);
  EXPECT_GT(e.bpfi, 10.0);
  EXPECT_GT(comb.bpfi, 0.9 * e.bpfi);
  EXPECT_FALSE(comb.bpfi_on_comb) << "the 6205's BPFI, 5.415 f_r, lies off the orders";
}

TEST(Envelope, ShaftCombOffReadsTheLinesAsTheyAre) {
  const auto ff = Frequencies6205(1797);
  const auto x = testing::FaultSignal(EverySecondTurnKnock(ff, 1));
  EnvelopeOptions o;
  o.shaft_comb_min_ratio = 0;
  const auto [e, comb] = ReadCombs(x, ff, o);
  EXPECT_GT(comb.half_orders, 4.0);  // still measured
  EXPECT_EQ(comb.bpfo, e.bpfo);
}

TEST(Envelope, RejectsANegativeShaftCombRatio) {
  EnvelopeOptions o;
  o.shaft_comb_min_ratio = -1;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("shaft_comb_min_ratio"), std::string::npos);
}

}  // namespace
}  // namespace bdx
