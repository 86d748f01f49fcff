// The Kaiser window and Kaiser's design formulas (Kaiser 1974; Oppenheim & Schafer, Discrete-
// Time Signal Processing, §7.5.3), shared by the resampler (engine/dsp) and the simulator's
// output decimator (engine/sim).
#ifndef BEARINGDX_ENGINE_DSP_KAISER_H_
#define BEARINGDX_ENGINE_DSP_KAISER_H_

namespace bdx {

// Modified Bessel function of the first kind, order 0 (power series to 1e-17 relative).
double BesselI0(double x);

// Shape parameter β for a stopband attenuation of `attenuation_db` dB:
// 0.1102 (A − 8.7) above 50 dB, 0.5842 (A − 21)^0.4 + 0.07886 (A − 21) from 21 to 50 dB.
double KaiserBeta(double attenuation_db);

// Window value at u = position / half-length: I0(β √(1 − u²)) / I0(β) for |u| < 1, else 0.
// `i0_beta` is BesselI0(beta), passed in because a filter design evaluates many points.
double KaiserWindow(double u, double beta, double i0_beta);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_DSP_KAISER_H_
