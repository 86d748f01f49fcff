// Physics verification of the full simulator (label `physics`): spectra of healthy and
// faulty bearings against kinematics, integrator convergence and energy, defect scaling,
// determinism.
#include "engine/sim/bearing_model.h"

#include <fftw3.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "engine/sim/load_distribution.h"
#include "engine/sim/simulate.h"

namespace bdx {
namespace {

SimulationRequest Request6205(double duration_s) {
  SimulationRequest r;
  EXPECT_TRUE(FindBearing("6205-2RS", &r.bearing).ok());
  r.shaft_speed_rpm = 1797;
  r.duration_s = duration_s;
  r.sample_rate_hz = 12000;
  return r;
}

DefectSpec Defect(Location loc, double width_mm = 0.1778, double depth_mm = 0.2794) {
  DefectSpec d;
  d.location = loc;
  d.width_mm = width_mm;
  d.depth_mm = depth_mm;
  return d;
}

std::vector<double> Simulate(const SimulationRequest& r,
                             const SimulatorOptions& o = SimulatorOptions()) {
  std::vector<double> y;
  const Status s = SimulateAcceleration(r, o, &y);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return y;
}

// Amplitude spectrum (Hann window) of x, bins fs/N.
std::vector<double> AmplitudeSpectrum(const std::vector<double>& x) {
  const int n = static_cast<int>(x.size());
  std::vector<double> in(n);
  std::vector<std::complex<double>> out(n / 2 + 1);
  fftw_plan p = fftw_plan_dft_r2c_1d(n, in.data(), reinterpret_cast<fftw_complex*>(out.data()),
                                     FFTW_ESTIMATE);
  double mean = 0;
  for (double v : x) mean += v / n;
  for (int i = 0; i < n; ++i) in[i] = (x[i] - mean) * (0.5 - 0.5 * std::cos(2 * M_PI * i / n));
  fftw_execute(p);
  fftw_destroy_plan(p);
  std::vector<double> a(out.size());
  for (size_t i = 0; i < out.size(); ++i) a[i] = std::abs(out[i]);
  return a;
}

// Squared-envelope spectrum of x after an ideal high-pass at f_lo (analytic signal by FFT).
std::vector<double> SquaredEnvelopeSpectrum(const std::vector<double>& x, double fs, double f_lo) {
  const int n = static_cast<int>(x.size());
  std::vector<std::complex<double>> buf(n);
  for (int i = 0; i < n; ++i) buf[i] = x[i];
  fftw_complex* b = reinterpret_cast<fftw_complex*>(buf.data());
  fftw_plan fwd = fftw_plan_dft_1d(n, b, b, FFTW_FORWARD, FFTW_ESTIMATE);
  fftw_plan inv = fftw_plan_dft_1d(n, b, b, FFTW_BACKWARD, FFTW_ESTIMATE);
  fftw_execute(fwd);
  for (int k = 0; k < n; ++k) {
    const double f = (k <= n / 2 ? k : k - n) * fs / n;
    // Keep positive frequencies above f_lo, doubled; drop the rest (analytic signal).
    buf[k] *= (f >= f_lo) ? 2.0 : 0.0;
  }
  fftw_execute(inv);
  std::vector<double> env(n);
  for (int i = 0; i < n; ++i) env[i] = std::norm(buf[i] / static_cast<double>(n));
  fftw_destroy_plan(fwd);
  fftw_destroy_plan(inv);
  return AmplitudeSpectrum(env);
}

struct Line {
  double freq_hz;
  double amplitude;
};

// Largest bin within ±tol (relative) of f, its frequency refined by parabolic interpolation.
Line PeakNear(const std::vector<double>& spec, double bin_hz, double f, double tol) {
  const int lo = std::max(1, static_cast<int>(std::floor(f * (1 - tol) / bin_hz)));
  const int hi = std::min(static_cast<int>(spec.size()) - 2,
                          static_cast<int>(std::ceil(f * (1 + tol) / bin_hz)));
  int best = lo;
  for (int i = lo; i <= hi; ++i)
    if (spec[i] > spec[best]) best = i;
  const double a = spec[best - 1], b = spec[best], c = spec[best + 1];
  const double den = a - 2 * b + c;
  const double off = den != 0 ? 0.5 * (a - c) / den : 0;
  return {(best + std::clamp(off, -0.5, 0.5)) * bin_hz, b};
}

// Median of the spectrum in [f − span, f + span] without ±guard around f: the local floor.
double LocalFloor(const std::vector<double>& spec, double bin_hz, double f, double span,
                  double guard) {
  std::vector<double> v;
  for (int i = 1; i < static_cast<int>(spec.size()); ++i) {
    const double fi = i * bin_hz;
    if (std::abs(fi - f) <= span && std::abs(fi - f) > guard) v.push_back(spec[i]);
  }
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double Rms(const std::vector<double>& y) {
  double s = 0;
  for (double v : y) s += v * v;
  return std::sqrt(s / y.size());
}

TEST(BearingSimulator, HealthyBearingShowsVaryingComplianceLineAndHarmonics) {
  const SimulationRequest r = Request6205(2.0);
  const std::vector<double> y = Simulate(r);
  ASSERT_EQ(y.size(), 24000u);
  const std::vector<double> spec = AmplitudeSpectrum(y);
  const double bin = r.sample_rate_hz / y.size();
  const FaultFrequencies ff = ComputeFaultFrequencies(r.bearing, r.shaft_speed_rpm);
  for (int h = 1; h <= 3; ++h) {
    const Line l = PeakNear(spec, bin, h * ff.bpfo_hz, 0.005);
    EXPECT_NEAR(l.freq_hz / (h * ff.bpfo_hz), 1.0, 0.005) << h << " x BPFO";
    EXPECT_GT(l.amplitude, 100 * LocalFloor(spec, bin, h * ff.bpfo_hz, 20, 2)) << h << " x BPFO";
  }
}

// Which of the candidate fault lines is strongest in the squared-envelope spectrum.
struct EnvelopeVerdict {
  double bpfo, bpfi, two_bsf;  // line amplitudes
  Line strongest;
  const char* name;
};

EnvelopeVerdict AnalyseEnvelope(const SimulationRequest& r, const std::vector<double>& y,
                                std::vector<double>* env_out = nullptr) {
  const std::vector<double> env = SquaredEnvelopeSpectrum(y, r.sample_rate_hz, 1000);
  const double bin = r.sample_rate_hz / y.size();
  const FaultFrequencies ff = ComputeFaultFrequencies(r.bearing, r.shaft_speed_rpm);
  const Line o = PeakNear(env, bin, ff.bpfo_hz, 0.005);
  const Line i = PeakNear(env, bin, ff.bpfi_hz, 0.005);
  const Line b = PeakNear(env, bin, 2 * ff.bsf_hz, 0.005);
  EnvelopeVerdict v{o.amplitude, i.amplitude, b.amplitude, o, "BPFO"};
  if (i.amplitude > v.strongest.amplitude) v.strongest = i, v.name = "BPFI";
  if (b.amplitude > v.strongest.amplitude) v.strongest = b, v.name = "2xBSF";
  if (env_out) *env_out = env;
  return v;
}

TEST(BearingSimulator, OuterRaceFaultEnvelopeLineIsBpfo) {
  SimulationRequest r = Request6205(2.0);
  r.defects.push_back(Defect(Location::kOuterRace));
  const EnvelopeVerdict v = AnalyseEnvelope(r, Simulate(r));
  const double bpfo = ComputeFaultFrequencies(r.bearing, r.shaft_speed_rpm).bpfo_hz;
  EXPECT_STREQ(v.name, "BPFO");
  EXPECT_NEAR(v.strongest.freq_hz / bpfo, 1.0, 0.005);
}

TEST(BearingSimulator, InnerRaceFaultEnvelopeLineIsBpfiWithShaftSidebands) {
  SimulationRequest r = Request6205(2.0);
  r.defects.push_back(Defect(Location::kInnerRace));
  const std::vector<double> y = Simulate(r);
  std::vector<double> env;
  const EnvelopeVerdict v = AnalyseEnvelope(r, y, &env);
  const FaultFrequencies ff = ComputeFaultFrequencies(r.bearing, r.shaft_speed_rpm);
  EXPECT_STREQ(v.name, "BPFI");
  EXPECT_NEAR(v.strongest.freq_hz / ff.bpfi_hz, 1.0, 0.005);
  // The defect passes through the load zone once per revolution: BPFI ± f_r sidebands.
  const double bin = r.sample_rate_hz / y.size();
  for (double f : {ff.bpfi_hz - ff.shaft_hz, ff.bpfi_hz + ff.shaft_hz}) {
    const Line l = PeakNear(env, bin, f, 0.005);
    EXPECT_NEAR(l.freq_hz / f, 1.0, 0.005);
    EXPECT_GT(l.amplitude, 10 * LocalFloor(env, bin, f, 8, 1.5)) << "sideband " << f;
  }
}

TEST(BearingSimulator, AxialPreloadSpreadsInnerPitImpactsOverTheWholeTurn) {
  // Under the rotor's weight alone the lower balls carry the load and an inner pit strikes
  // hard only as the shaft turns it through 6:00: the impacts come in one burst a turn, so
  // the envelope's BPFI ± f_r sidebands stand nearly as high as the BPFI line. An axial
  // preload loads every ball about equally (SKF's motor guide: 187.5 N, 87 N a ball at the
  // default 10 µm clearance, against the weight's 23 N on the most loaded ball): the pit then
  // strikes at every ball, the line stays and the sidebands sink.
  SimulationRequest r = Request6205(2.0);
  r.defects.push_back(Defect(Location::kInnerRace));
  const FaultFrequencies ff = ComputeFaultFrequencies(r.bearing, r.shaft_speed_rpm);
  auto sideband_over_line = [&](double preload_n, double* line_over_floor) {
    SimulatorOptions o;
    o.axial_preload_n = preload_n;
    const std::vector<double> y = Simulate(r, o);
    const std::vector<double> env = SquaredEnvelopeSpectrum(y, r.sample_rate_hz, 1000);
    const double bin = r.sample_rate_hz / y.size();
    const Line line = PeakNear(env, bin, ff.bpfi_hz, 0.005);
    *line_over_floor = line.amplitude / LocalFloor(env, bin, ff.bpfi_hz, 8, 1.5);
    const double sidebands = PeakNear(env, bin, ff.bpfi_hz - ff.shaft_hz, 0.005).amplitude +
                             PeakNear(env, bin, ff.bpfi_hz + ff.shaft_hz, 0.005).amplitude;
    return 0.5 * sidebands / line.amplitude;
  };
  double line_free = 0, line_preloaded = 0;
  const double free = sideband_over_line(0, &line_free);
  const double preloaded = sideband_over_line(187.5, &line_preloaded);
  // Measured: sidebands/line 0.97 free, 0.10 preloaded; the line 136 and 2400 times its floor.
  EXPECT_GT(line_free, 10);
  EXPECT_GT(line_preloaded, 10);
  EXPECT_LT(preloaded, 0.5 * free) << free << " " << preloaded;
}

TEST(BearingSimulator, BallFaultEnvelopeLineIsTwiceBallSpin) {
  SimulationRequest r = Request6205(2.0);
  r.defects.push_back(Defect(Location::kBall));
  const EnvelopeVerdict v = AnalyseEnvelope(r, Simulate(r));
  const double two_bsf = 2 * ComputeFaultFrequencies(r.bearing, r.shaft_speed_rpm).bsf_hz;
  EXPECT_STREQ(v.name, "2xBSF") << "BPFO " << v.bpfo << " BPFI " << v.bpfi << " 2BSF " << v.two_bsf;
  EXPECT_NEAR(v.strongest.freq_hz / two_bsf, 1.0, 0.005);
}

TEST(BearingSimulator, CombinedInnerAndOuterFaultsShowBothLines) {
  SimulationRequest r = Request6205(2.0);
  r.defects.push_back(Defect(Location::kOuterRace));
  r.defects.push_back(Defect(Location::kInnerRace));
  const std::vector<double> y = Simulate(r);
  const std::vector<double> env = SquaredEnvelopeSpectrum(y, r.sample_rate_hz, 1000);
  const double bin = r.sample_rate_hz / y.size();
  const FaultFrequencies ff = ComputeFaultFrequencies(r.bearing, r.shaft_speed_rpm);
  for (double f : {ff.bpfo_hz, ff.bpfi_hz}) {
    const Line l = PeakNear(env, bin, f, 0.005);
    EXPECT_GT(l.amplitude, 10 * LocalFloor(env, bin, f, 8, 1.5)) << f << " Hz";
  }
}

TEST(BearingSimulator, OuterPitInTheLoadZoneRingsHarderThanOutsideIt) {
  // With 1 kN down, the balls at 6:00 carry ≈ 500 N; at 12:00 they only touch by centrifugal
  // force (0.2 N) and rattle over the pit. (Under gravity alone the two are of one order:
  // the unloaded ball's bounces off the trailing edge are as strong as a lightly loaded
  // ball's quasi-static passage.)
  // The sensor sits over the pit in both runs so that only the load differs.
  SimulationRequest loaded = Request6205(0.25), unloaded = Request6205(0.25);
  loaded.radial_load_n = unloaded.radial_load_n = 1000;
  loaded.defects.push_back(Defect(Location::kOuterRace));
  DefectSpec top = Defect(Location::kOuterRace);
  top.angle_deg = 180;
  unloaded.defects.push_back(top);
  SimulatorOptions at_bottom, at_top;
  at_bottom.sensor_angle_deg = 0;
  at_top.sensor_angle_deg = 180;
  const double rms_loaded = Rms(Simulate(loaded, at_bottom));
  const double rms_unloaded = Rms(Simulate(unloaded, at_top));
  EXPECT_GT(rms_loaded, 3 * rms_unloaded) << rms_loaded << " vs " << rms_unloaded;
}

TEST(BearingSimulator, UnderAUniformLoadTheSensorReadsTheProjectionOfTheContactForce) {
  // With every ball loaded nearly alike (a 187.5 N axial preload, 113 N a ball, against the
  // rotor's 24.5 N) an outer pit strikes about as hard wherever it sits, so the 12:00 sensor's
  // reading of a pit at θ from 6:00 measures the path. In band the housing ring moves as a
  // rigid body (its first ovalling pair lies near 9 kHz) and the sensor reads the vertical part
  // of the contact force: RMS(θ) / RMS(0) = |cos θ| (docs/calibration.md, "The path's angle").
  // The modes above the band still add their static compliance under a force near the sensor,
  // and the rotor's weight loads the lower balls a little more, so the law holds to ≈ 20 % here
  // (measured with these default options: 0.78, 0.11, 1.16; with the shipped path 0.70, 0.03,
  // 0.96, and with that path on a 2.5 mm wall, whose ovalling modes ring in band, 0.90, 1.10
  // and 4.9).
  SimulatorOptions o;
  o.axial_preload_n = 187.5;
  o.pit_contact_ellipse = true;
  std::vector<double> rms;
  for (double angle_deg : {0.0, 45.0, 90.0, 180.0}) {
    SimulationRequest r = Request6205(0.25);
    DefectSpec d = Defect(Location::kOuterRace, 0.3556);
    d.angle_deg = angle_deg;
    r.defects.push_back(d);
    rms.push_back(Rms(Simulate(r, o)));
  }
  EXPECT_NEAR(rms[1] / rms[0], std::cos(M_PI / 4), 0.1) << rms[1] << " / " << rms[0];
  EXPECT_LT(rms[2] / rms[0], 0.2) << rms[2] << " / " << rms[0];
  EXPECT_NEAR(rms[3] / rms[0], 1.0, 0.25) << rms[3] << " / " << rms[0];
}

TEST(BearingSimulator, HalvingTheStepChangesRmsByLessThanOnePercent) {
  SimulationRequest r = Request6205(0.5);
  r.defects.push_back(Defect(Location::kOuterRace));
  BearingModel coarse;
  ASSERT_TRUE(BearingModel::Create(r, SimulatorOptions(), &coarse).ok());
  SimulatorOptions fine_options;
  fine_options.max_step_s = 0.5 * coarse.step_s();
  BearingModel fine;
  ASSERT_TRUE(BearingModel::Create(r, fine_options, &fine).ok());
  ASSERT_EQ(fine.steps_per_sample(), 2 * coarse.steps_per_sample());
  std::vector<double> a, b;
  SimulationState sa(coarse), sb(fine);
  ASSERT_TRUE(RunSimulation(coarse, &sa, &a).ok());
  ASSERT_TRUE(RunSimulation(fine, &sb, &b).ok());
  EXPECT_NEAR(Rms(a) / Rms(b), 1.0, 0.01);
  EXPECT_GT(Rms(a), 0.05);  // the impacts are there
}

TEST(BearingSimulator, AHeavilyDampedContactShortensTheStepAndStaysStable) {
  // 2000 N·s/m diverged within 0.1 ms at the default step (4.6 µs at 12 kHz: c Δt / m_b ≈ 4.5
  // for the 2.06 g ball); the step now shrinks to m_b / (2c). The lubricant-film default keeps
  // its step.
  SimulationRequest r = Request6205(0.2);
  r.defects.push_back(Defect(Location::kBall));
  SimulatorOptions heavy;
  heavy.contact_damping_n_s_m = 2000;
  BearingModel plain, damped;
  ASSERT_TRUE(BearingModel::Create(r, SimulatorOptions(), &plain).ok());
  ASSERT_TRUE(BearingModel::Create(r, heavy, &damped).ok());
  EXPECT_LE(damped.step_s(), damped.ball_mass_kg() / (2 * 2000) * (1 + 1e-12));
  EXPECT_GT(plain.step_s(), 2 * damped.step_s());
  std::vector<double> y;
  SimulationState st(damped);
  ASSERT_TRUE(RunSimulation(damped, &st, &y).ok());
  for (double v : y) ASSERT_TRUE(std::isfinite(v));
  EXPECT_GT(Rms(y), 0);
}

SimulatorOptions Undamped() {
  SimulatorOptions o;
  o.rayleigh_alpha_1_s = o.rayleigh_beta_s = 0;
  o.shaft_damping_n_s_m = o.contact_damping_n_s_m = o.cage_damping_n_s_m = 0;
  o.unbalance_kg_m = 0;  // a rotating force does work
  return o;
}

// Work scale of the static load: weight × static shaft displacement, J.
double LoadWorkScale(const BearingModel& m, const SimulationState& s) {
  return m.options().shaft_mass_kg * m.options().gravity_m_s2 * std::abs(s.shaft_y_m());
}

TEST(BearingSimulator, EnergyStaysBoundedWithoutDamping) {
  SimulationRequest r = Request6205(0.1);
  BearingModel m;
  ASSERT_TRUE(BearingModel::Create(r, Undamped(), &m).ok());
  SimulationState s(m);
  const double e0 = s.MechanicalEnergyJ(), scale = LoadWorkScale(m, s);
  const int64_t steps = static_cast<int64_t>(0.4 / m.step_s());
  double band_first = 0, band_second = 0;
  for (int64_t n = 1; n <= steps; ++n) {
    s.Step();
    const double de = std::abs(s.MechanicalEnergyJ() - e0);
    (n <= steps / 2 ? band_first : band_second) =
        std::max(n <= steps / 2 ? band_first : band_second, de);
  }
  // Rolling modulates the stored energy (varying compliance) but nothing accumulates.
  EXPECT_LT(band_first, 0.01 * scale);
  EXPECT_LT(band_second, 1.5 * band_first + 1e-6 * scale);
}

TEST(BearingSimulator, EnergyIsConservedWhenNearlyStatic) {
  SimulationRequest r = Request6205(0.1);
  r.shaft_speed_rpm = 30;  // the slowest accepted: the contact geometry hardly moves
  SimulatorOptions o = Undamped();
  o.cage_initial_angle_deg = 7;  // off-symmetric start: a free oscillation to follow
  BearingModel m;
  ASSERT_TRUE(BearingModel::Create(r, o, &m).ok());
  SimulationState s(m);
  const double e0 = s.MechanicalEnergyJ(), scale = LoadWorkScale(m, s);
  double worst = 0;
  for (int64_t n = 1; n <= static_cast<int64_t>(0.3 / m.step_s()); ++n) {
    s.Step();
    worst = std::max(worst, std::abs(s.MechanicalEnergyJ() - e0));
  }
  EXPECT_LT(worst, 1e-3 * scale);
}

// Options that resolve every pit of `widths_mm` with one step (the narrowest pit's), so that
// a healthy run with the same options is the exact reference of each defective one.
SimulatorOptions OneStepFor(const SimulationRequest& r, Location loc,
                            const std::vector<double>& widths_mm, double step_factor = 1) {
  SimulationRequest narrow = r;
  narrow.defects.push_back(Defect(loc, widths_mm.front()));
  SimulatorOptions o;
  o.defect_resolution_min_drop_um = 0;  // resolve even the 0.01 mm pit (2.6 nm drop)
  o.cage_initial_angle_deg = 20;        // no ball over a pit at 6:00 at the start
  BearingModel m;
  EXPECT_TRUE(BearingModel::Create(narrow, o, &m).ok());
  o.max_step_s = step_factor * m.step_s();
  return o;
}

// Impact energy of pits of one depth and growing width at `loc`, J: the largest excess of
// the Hertz contacts' elastic energy over the healthy bearing's at the same instant, over
// `duration_s` (at least one passage of a ball over the pit in the load zone). In an impact
// the relative approach's kinetic energy is stored in the contact at its deepest
// compression, so this is the energy of the exit impact (the entry only unloads).
std::vector<double> ImpactEnergies(Location loc, const std::vector<double>& widths_mm,
                                   double duration_s, double radial_load_n,
                                   double step_factor = 1) {
  SimulationRequest r = Request6205(duration_s);
  r.radial_load_n = radial_load_n;
  const SimulatorOptions o = OneStepFor(r, loc, widths_mm, step_factor);
  BearingModel healthy;
  EXPECT_TRUE(BearingModel::Create(r, o, &healthy).ok());
  std::vector<double> out;
  for (double w : widths_mm) {
    SimulationRequest d = r;
    d.defects.push_back(Defect(loc, w));
    BearingModel pitted;
    EXPECT_TRUE(BearingModel::Create(d, o, &pitted).ok());
    EXPECT_EQ(pitted.step_s(), healthy.step_s());
    SimulationState sh(healthy), sd(pitted);
    double worst = 0;
    while (sd.time_s() < duration_s) {
      sh.Step();
      sd.Step();
      worst = std::max(worst, sd.ContactEnergyJ() - sh.ContactEnergyJ());
    }
    out.push_back(worst);
  }
  return out;
}

const std::vector<double>& WidthsAcrossThePaperGrid() {
  static const std::vector<double> w = {0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0};
  return w;
}

// The growth: the ball sinks into a wider pit for longer (centrifugal push, then the
// neighbours' load through the shaft), so it meets the trailing edge deeper, where the edge
// closes the gap faster (v·√(2 d/R_x)); the 0.2794 mm depth is never reached (curvature
// limit ≤ 0.1 mm at 2 mm). Passage durations: outer pit at 6:00 every 1/BPFO = 9.3 ms; inner
// pit in the load zone once a turn (33 ms); ball pit meeting the loaded races ≈ 85 ms in.
void ExpectImpactEnergyGrowsWithWidth(Location loc, double duration_s, double radial_load_n) {
  const std::vector<double>& widths = WidthsAcrossThePaperGrid();
  const std::vector<double> e = ImpactEnergies(loc, widths, duration_s, radial_load_n);
  EXPECT_GT(e[0], 0);
  std::printf("impact energy, %s pit, %.0f N radial load (width mm: uJ):",
              std::string(LocationToString(loc)).c_str(), radial_load_n);
  for (size_t i = 0; i < widths.size(); ++i) std::printf(" %.2f: %.3g", widths[i], 1e6 * e[i]);
  std::printf("\n");
  for (size_t i = 1; i < widths.size(); ++i)
    EXPECT_GT(e[i], 1.1 * e[i - 1]) << LocationToString(loc) << " width " << widths[i] << " mm";
}

TEST(BearingSimulator, OuterRaceImpactEnergyGrowsWithWidthFrom10MicronsTo2Mm) {
  ExpectImpactEnergyGrowsWithWidth(Location::kOuterRace, 0.025, 0);
}

TEST(BearingSimulator, InnerRaceImpactEnergyGrowsWithWidthFrom10MicronsTo2Mm) {
  ExpectImpactEnergyGrowsWithWidth(Location::kInnerRace, 0.05, 0);
}

TEST(BearingSimulator, BallImpactEnergyGrowsWithWidthFrom10MicronsTo2Mm) {
  ExpectImpactEnergyGrowsWithWidth(Location::kBall, 0.1, 0);
}

TEST(BearingSimulator, ImpactEnergyGrowsWithWidthUnderHeavyRadialLoadToo) {
  ExpectImpactEnergyGrowsWithWidth(Location::kOuterRace, 0.025, 2000);
}

TEST(BearingSimulator, ImpactEnergyIsResolvedByTheStep) {
  // At the step the width tests use (the 0.01 mm pit's), halving it moves the measured
  // impact energy by < 1.5 % from the narrowest to the widest pit.
  const std::vector<double> widths = {0.01, 0.1, 1.0, 2.0};
  const std::vector<double> e = ImpactEnergies(Location::kOuterRace, widths, 0.025, 0);
  const std::vector<double> fine = ImpactEnergies(Location::kOuterRace, widths, 0.025, 0, 0.5);
  for (size_t i = 0; i < widths.size(); ++i)
    EXPECT_NEAR(fine[i] / e[i], 1.0, 0.03) << "width " << widths[i] << " mm";
}

// Energy of the defect's contribution to the sensor record (defective minus healthy record,
// same step) for outer-race pits of one depth and growing width, g²·samples.
std::vector<double> SensorDefectEnergies(const std::vector<double>& widths_mm, double duration_s) {
  const SimulationRequest r = Request6205(duration_s);
  const SimulatorOptions o = OneStepFor(r, Location::kOuterRace, widths_mm);
  const std::vector<double> healthy = Simulate(r, o);
  std::vector<double> out;
  for (double w : widths_mm) {
    SimulationRequest d = r;
    d.defects.push_back(Defect(Location::kOuterRace, w));
    const std::vector<double> y = Simulate(d, o);
    double energy = 0;
    for (size_t i = 0; i < y.size(); ++i) energy += (y[i] - healthy[i]) * (y[i] - healthy[i]);
    out.push_back(energy);
  }
  std::printf("12 kHz record energy of an outer pit's contribution (width mm: g^2 x samples):");
  for (size_t i = 0; i < widths_mm.size(); ++i) std::printf(" %.2f: %.3g", widths_mm[i], out[i]);
  std::printf("\n");
  return out;
}

TEST(BearingSimulator, SensorEnergyGrowsWithWidthWhileTheBallFollowsThePit) {
  // Up to ≈ 0.3 mm the ball's drop l²/(8 R_x) stays below its static Hertz approach
  // (≈ 1.3 µm): it is partly unloaded and reloaded, and the record's energy grows steeply.
  const std::vector<double> widths = {0.01, 0.02, 0.05, 0.1, 0.2, 0.3};
  const std::vector<double> e = SensorDefectEnergies(widths, 0.15);
  for (size_t i = 1; i < widths.size(); ++i)
    EXPECT_GT(e[i], 1.5 * e[i - 1]) << "width " << widths[i] << " mm";
}

TEST(BearingSimulator, SensorEnergyOfWidePitsStaysOfTheSameOrder) {
  // Beyond ≈ 0.3 mm the ball leaves both races over the pit. The 12 kHz record then holds two
  // events, the entry (the ball's whole load, ≈ 12 N, let go) and the exit impact, spaced by
  // l/v (0.3–1.4 ms), which crosses the ≈ 3 kHz housing resonance's period: the two interfere,
  // so the band energy is not monotonic in width even though the impact itself keeps growing
  // (the ImpactEnergyGrows tests). It must neither vanish nor blow up.
  const std::vector<double> widths = {0.5, 0.7, 1.0, 1.5, 2.0};
  const std::vector<double> e = SensorDefectEnergies(widths, 0.15);
  for (size_t i = 1; i < widths.size(); ++i) {
    EXPECT_GT(e[i], 0.2 * e[0]) << "width " << widths[i] << " mm";
    EXPECT_LT(e[i], 5.0 * e[0]) << "width " << widths[i] << " mm";
  }
}

TEST(BearingSimulator, NegligiblyShallowPitKeepsTheBaseStepAndBarelyChangesTheSignal) {
  SimulationRequest healthy = Request6205(0.2), pit = Request6205(0.2);
  pit.defects.push_back(Defect(Location::kOuterRace, 0.001));  // drop 2.6e-5 µm
  BearingModel a, b;
  ASSERT_TRUE(BearingModel::Create(healthy, SimulatorOptions(), &a).ok());
  ASSERT_TRUE(BearingModel::Create(pit, SimulatorOptions(), &b).ok());
  EXPECT_EQ(a.step_s(), b.step_s());
  const std::vector<double> ya = Simulate(healthy), yb = Simulate(pit);
  std::vector<double> diff(ya.size());
  for (size_t i = 0; i < ya.size(); ++i) diff[i] = yb[i] - ya[i];
  EXPECT_LT(Rms(diff), 0.01 * Rms(ya));
  // Asked to, the model still resolves it.
  SimulatorOptions strict;
  strict.defect_resolution_min_drop_um = 0;
  BearingModel c;
  ASSERT_TRUE(BearingModel::Create(pit, strict, &c).ok());
  EXPECT_LT(c.step_s(), 0.1 * a.step_s());
}

TEST(BearingSimulator, FullDepthDropIsHarsherThanCurvatureLimitedDrop) {
  // A 0.1778 mm pit: the ball can only sink l²/(8 R_x) ≈ 0.8 µm, not the 279 µm depth.
  SimulationRequest r = Request6205(0.25);
  r.defects.push_back(Defect(Location::kOuterRace));
  SimulatorOptions full;
  full.defect_profile = DefectProfile::kInstantaneous;
  EXPECT_GT(Rms(Simulate(r, full)), 1.5 * Rms(Simulate(r)));
}

TEST(BearingSimulator, SameRequestAndSeedGiveBitIdenticalOutput) {
  SimulationRequest r = Request6205(0.2);
  r.defects.push_back(Defect(Location::kInnerRace));
  r.defects.push_back(Defect(Location::kOuterRace, 0.3, 0.1));
  r.noise_g_rms = 0.05;
  r.seed = 42;
  const std::vector<double> a = Simulate(r), b = Simulate(r);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  r.seed = 43;
  EXPECT_NE(Simulate(r), a);
}

TEST(BearingSimulator, ThreadsSharingOneModelMatchASingleThread) {
  SimulationRequest r = Request6205(0.1);
  r.defects.push_back(Defect(Location::kBall));
  BearingModel model;
  ASSERT_TRUE(BearingModel::Create(r, SimulatorOptions(), &model).ok());
  std::vector<double> reference;
  {
    SimulationState s(model);
    ASSERT_TRUE(RunSimulation(model, &s, &reference).ok());
  }
  std::vector<std::vector<double>> out(3);
  std::vector<std::thread> threads;
  threads.reserve(out.size());
  for (auto& y : out) {
    threads.emplace_back([&model, &y] {
      SimulationState s(model);
      EXPECT_TRUE(RunSimulation(model, &s, &y).ok());
    });
  }
  for (auto& t : threads) t.join();
  for (const auto& y : out) EXPECT_EQ(y, reference);
}

TEST(BearingSimulator, NoiseHasTheRequestedRms) {
  SimulationRequest r = Request6205(0.5);
  const std::vector<double> clean = Simulate(r);
  r.noise_g_rms = 0.2;
  const std::vector<double> noisy = Simulate(r);
  std::vector<double> diff(clean.size());
  for (size_t i = 0; i < clean.size(); ++i) diff[i] = noisy[i] - clean[i];
  EXPECT_NEAR(Rms(diff), 0.2, 0.01);
}

TEST(BearingSimulator, MeanShaftPositionIsTheStaticEquilibrium) {
  SimulationRequest r = Request6205(0.1);
  r.radial_load_n = 500;
  BearingModel m;
  SimulatorOptions o;
  ASSERT_TRUE(BearingModel::Create(r, o, &m).ok());
  SimulationState s(m);
  double mean_y = 0;
  const int64_t steps = static_cast<int64_t>(0.1 / m.step_s());
  for (int64_t n = 0; n < steps; ++n) {
    s.Step();
    mean_y += s.shaft_y_m() / steps;
  }
  // Rigid-ring continuous theory for the same load and clearance; the housing's support
  // springs add their sag F / k.
  ContinuousLoadZone c;
  const double load = r.radial_load_n + o.shaft_mass_kg * o.gravity_m_s2;
  ASSERT_TRUE(
      SolveContinuousLoadZone(9, m.hertz().series_n_m15, o.diametral_clearance_um * 1e-6, load, &c)
          .ok());
  const double expected = c.shaft_along_load_m + load / o.support_radial_stiffness_n_m;
  EXPECT_NEAR(-mean_y / expected, 1.0, 0.05);
}

TEST(BearingSimulator, RejectsInvalidRequestNamingTheField) {
  SimulationRequest r = Request6205(1);
  r.defects.push_back(Defect(Location::kOuterRace, -1));
  std::vector<double> y;
  Status s = SimulateAcceleration(r, &y);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("defects[0].width_mm"), std::string::npos) << s.message();
  r = Request6205(1);
  r.sample_rate_hz = 10;
  s = SimulateAcceleration(r, &y);
  EXPECT_NE(s.message().find("sample_rate_hz"), std::string::npos) << s.message();
  SimulatorOptions o;
  o.ring_elements = 30;
  s = SimulateAcceleration(Request6205(1), o, &y);
  EXPECT_NE(s.message().find("ring_elements"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace bdx
