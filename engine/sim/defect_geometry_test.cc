// The 2-D pit against the Hertz contact ellipse (issue 12): closed-form limits of the
// unloading fraction and the drop, the Hertz ellipse itself, and the simulator with the
// option on.
#include "engine/sim/defect_geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/sim/bearing_model.h"
#include "engine/sim/hertz.h"
#include "engine/sim/simulate.h"

namespace bdx {
namespace {

// Area of the ellipse over the pit by brute force on a fine grid: the independent check.
double GridFraction(double x, double a, double b, double l, double w) {
  const int n = 1200;
  int64_t inside = 0, over = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double u = -1 + (i + 0.5) * 2.0 / n, v = -1 + (j + 0.5) * 2.0 / n;
      if (u * u + v * v > 1) continue;
      ++inside;
      const double px = x + u * b, py = v * a;  // point of the contact in pit coordinates
      if (std::abs(px) <= 0.5 * l && std::abs(py) <= 0.5 * w) ++over;
    }
  }
  return static_cast<double>(over) / inside;
}

TEST(EllipseOverPit, FractionEqualsAnIndependentlyComputedAreaRatio) {
  const double a = 0.35e-3, b = 0.04e-3;  // the 6205's inner contact near 20 N
  struct Pit {
    double x, l, w;
  };
  const std::vector<Pit> pits = {
      {0, 0.1778e-3, 0.1778e-3},  {0.06e-3, 0.1778e-3, 0.1778e-3}, {0.1e-3, 0.1778e-3, 0.1778e-3},
      {0, 0.5334e-3, 0.5334e-3},  {0.25e-3, 0.5334e-3, 0.5334e-3}, {0, 0.05e-3, 1.0e-3},
      {0.02e-3, 0.03e-3, 0.2e-3}, {-0.03e-3, 2e-3, 0.69e-3},       {0, 2e-3, 0.71e-3}};
  for (const Pit& p : pits) {
    const double f = EllipseOverPitFraction(p.x, a, b, p.l, p.w);
    EXPECT_NEAR(f, GridFraction(p.x, a, b, p.l, p.w), 3e-3)
        << "x " << p.x << " l " << p.l << " w " << p.w;
  }
  // Strip |v| ≤ V across the whole ellipse: (2/π)(V √(1 − V²) + asin V), by hand.
  const double v = 0.3;
  EXPECT_NEAR(EllipseOverPitFraction(0, a, b, 1.0, 2 * v * a),
              2 / M_PI * (v * std::sqrt(1 - v * v) + std::asin(v)), 1e-12);
}

TEST(EllipseOverPit, PitLargerThanTheEllipseInBothDirectionsReproducesTheSlot) {
  const double a = 0.35e-3, b = 0.04e-3, rx = 3.16e-3, h = 0.2794e-3;
  const double half_l = 0.5 * 0.5334e-3;
  for (DefectProfile profile : {DefectProfile::kCurvatureLimited, DefectProfile::kInstantaneous}) {
    // Once the ellipse is inside the pit (|x| ≤ l/2 − b) the drop is the slot's, exactly.
    for (double x : {0.0, 0.05e-3, -0.1e-3, half_l - b}) {
      EXPECT_EQ(EllipseOverPitFraction(x, a, b, 2 * half_l, 3e-3), 1.0);
      EXPECT_DOUBLE_EQ(EllipsePitGap(profile, x, half_l, 1.5e-3, h, rx, a, b, 5e-6),
                       SlotPitGap(profile, x, half_l, h, rx));
    }
    // Near the edges the ellipse straddles them: de-stressing at entry (the part of the
    // contact still on the race carries the ball), never more than the slot, and nothing once
    // the contact centre has left the pit.
    const double x_edge = half_l - 0.5 * b;
    const double slot_edge = SlotPitGap(profile, x_edge, half_l, h, rx);
    const double light = EllipsePitGap(profile, x_edge, half_l, 1.5e-3, h, rx, a, b, 0.02e-6);
    EXPECT_LT(light, slot_edge);
    EXPECT_GT(light, 0);
    EXPECT_LE(EllipsePitGap(profile, x_edge, half_l, 1.5e-3, h, rx, a, b, 5e-6), slot_edge);
    EXPECT_EQ(EllipsePitGap(profile, half_l + 0.5 * b, half_l, 1.5e-3, h, rx, a, b, 5e-6), 0);
  }
}

TEST(EllipseOverPit, PitMuchSmallerThanTheContactDropsTowardZero) {
  const double a = 0.35e-3, b = 0.04e-3, rx = 3.16e-3, h = 0.2794e-3;
  double last = 1;
  for (double w : {0.2e-3, 0.05e-3, 0.01e-3, 0.001e-3}) {
    const double f = EllipseOverPitFraction(0, a, b, 1e-3, w);
    // A strip much narrower than the ellipse: (2/π)(V √(1 − V²) + asin V) ≈ 4V/π, V = w/(2a).
    if (w <= 0.01e-3) {
      EXPECT_NEAR(f, 2 * w / (M_PI * a), 1e-3 * f);
    }
    EXPECT_LT(f, last);
    last = f;
  }
  // A 1 µm wide pit under a 0.7 mm wide contact: the remaining contact barely softens, the
  // clearance is (2/3) f δ with f ≈ 2w/(π a) ≈ 0.2 %, far below the slot's drop.
  const double approach = 0.7e-6;
  const double g =
      EllipsePitGap(DefectProfile::kCurvatureLimited, 0, 0.5e-3, 0.5e-6, h, rx, a, b, approach);
  EXPECT_NEAR(g / approach, 2.0 / 3 * 2 * 1e-6 / (M_PI * a), 1e-6);
  EXPECT_EQ(EllipseOverPitFraction(0.2e-3, a, b, 0.1e-3, 0.1e-3), 0);  // apart
}

TEST(EllipseOverPit, RemainingContactCarriesItsShareOfTheLoad) {
  // A 0.3 mm hole under the middle of a 0.7 mm wide contact: at the approach δ the pitted
  // contact pushes with K (δ − g)^1.5 = (1 − f) K δ^1.5, the ellipse's unsupported share
  // removed, as long as that is above what the slot's edges allow.
  const double a = 0.35e-3, b = 0.04e-3, rx = 3.16e-3, h = 0.2794e-3;
  const double half_l = 0.15e-3, w = 0.3e-3;
  for (double approach : {0.5e-6, 2e-6, 5e-6}) {
    const double f = EllipseOverPitFraction(0, a, b, 2 * half_l, w);
    ASSERT_GT(f, 0.1);
    ASSERT_LT(f, 0.9);
    const double g =
        EllipsePitGap(DefectProfile::kCurvatureLimited, 0, half_l, 0.5 * w, h, rx, a, b, approach);
    EXPECT_NEAR(std::pow(approach - g, 1.5) / std::pow(approach, 1.5), 1 - f, 1e-12);
    EXPECT_LT(g, SlotPitGap(DefectProfile::kCurvatureLimited, 0, half_l, h, rx));
  }
  // Where the edges stop the ball first, the slot's drop bounds it: an approach far larger
  // than the pit's 3.6 µm drop.
  const double slot = SlotPitGap(DefectProfile::kCurvatureLimited, 0, half_l, h, rx);
  EXPECT_EQ(EllipsePitGap(DefectProfile::kCurvatureLimited, 0, half_l, 0.5 * w, h, rx, a, b, 1e-3),
            slot);
}

TEST(HertzEllipse, SemiAxesMatchTheClosedFormAndTheContactAngleScale) {
  BearingGeometry g;
  ASSERT_TRUE(FindBearing("6205-2RS", &g).ok());
  HertzStiffness h;
  ASSERT_TRUE(ComputeHertzStiffness(g, 0.52, 0.52, 208e9, 0.3, &h).ok());
  const double e_prime = 208e9 / (1 - 0.3 * 0.3);
  for (const HertzContact* c : {&h.inner, &h.outer}) {
    const ContactEllipse e = HertzContactEllipse(*c, 20);
    // Hamrock–Brewe by hand: a = (6 κ² 𝓔 Q R / (π E'))^(1/3), b = a / κ.
    const double ell_e = 1.0003 + 0.5968 * c->rx_m / c->ry_m, r = 1 / c->curvature_sum_1_m;
    const double k = c->ellipticity;
    EXPECT_NEAR(e.across_m, std::cbrt(6 * k * k * ell_e * 20 * r / (M_PI * e_prime)), 1e-12);
    EXPECT_NEAR(e.across_m / e.along_m, k, 1e-9 * k);
    // Both axes ∝ Q^(1/3).
    const ContactEllipse e8 = HertzContactEllipse(*c, 160);
    EXPECT_NEAR(e8.across_m / e.across_m, 2.0, 1e-12);
    EXPECT_NEAR(e8.along_m / e.along_m, 2.0, 1e-12);
  }
  // The brief's figure: 2a ≈ 0.6–0.8 mm at the 6205's peak ball loads under its rotor.
  EXPECT_GT(2 * HertzContactEllipse(h.inner, 12).across_m, 0.55e-3);
  EXPECT_LT(2 * HertzContactEllipse(h.inner, 25).across_m, 0.85e-3);
}

std::vector<double> Simulate(Location loc, double width_mm, bool ellipse, double across_mm = 0) {
  SimulationRequest r;
  EXPECT_TRUE(FindBearing("6205-2RS", &r.bearing).ok());
  r.duration_s = 0.1;
  DefectSpec d;
  d.location = loc;
  d.width_mm = width_mm;
  d.across_mm = across_mm;
  r.defects.push_back(d);
  SimulatorOptions o;
  o.pit_contact_ellipse = ellipse;
  std::vector<double> y;
  EXPECT_TRUE(SimulateAcceleration(r, o, &y).ok());
  return y;
}

double Energy(const std::vector<double>& y) {
  double e = 0;
  for (double v : y) e += v * v;
  return e;
}

TEST(EllipsePitSimulation, ARoundPitIsGentlerThanTheSlotAndAGrooveWidePitIsNot) {
  for (Location loc : {Location::kInnerRace, Location::kOuterRace, Location::kBall}) {
    const double slot = Energy(Simulate(loc, 0.1778, false));
    const double round = Energy(Simulate(loc, 0.1778, true));
    const double wide = Energy(Simulate(loc, 0.1778, true, 5.0));  // wider than 2a
    EXPECT_LT(round, 0.9 * slot) << static_cast<int>(loc);
    EXPECT_NEAR(wide / slot, 1.0, 0.2) << static_cast<int>(loc);
  }
}

// Issue 12's measurement, not a check (run with --gtest_also_run_disabled_tests): median
// impulse factor max|x|/mean|x| of 1-s 12 kHz records at the four CWRU speeds, slot vs 2-D
// pit, under deploy/calibration/normal-97-part1.json (path and white background). The
// recorded medians of 1-s windows of the CWRU drive-end files, for comparison: inner
// 7.5/17.0/9.7, outer 8.3/5.0/20.2, ball 4.9/12.4/8.5 (0.1778/0.3556/0.5334 mm).
TEST(EllipsePitSimulation, DISABLED_PrintsImpulseFactorsOfTheCwruPits) {
  SimulatorOptions o;
  o.rayleigh_alpha_1_s = 68.148786;
  o.rayleigh_beta_s = 7.21723927e-07;
  o.support_radial_stiffness_n_m = o.support_tangential_stiffness_n_m = 182590303;
  StructureCache cache;
  for (bool ellipse : {false, true}) {
    o.pit_contact_ellipse = ellipse;
    for (Location loc : {Location::kInnerRace, Location::kOuterRace, Location::kBall}) {
      std::printf("%s %-5s", ellipse ? "ellipse" : "slot   ",
                  std::string(LocationToString(loc)).c_str());
      for (double w : {0.1778, 0.3556, 0.5334}) {
        std::vector<double> factors;
        for (double rpm : {1797.0, 1772.0, 1750.0, 1730.0}) {
          SimulationRequest r;
          ASSERT_TRUE(FindBearing("6205-2RS", &r.bearing).ok());
          r.shaft_speed_rpm = rpm;
          r.noise_g_rms = 0.0691316142;
          r.seed = 1 + static_cast<uint64_t>(rpm);
          DefectSpec d;
          d.location = loc;
          d.width_mm = w;
          r.defects.push_back(d);
          std::vector<double> y;
          ASSERT_TRUE(cache.Simulate(r, o, &y).ok());
          double peak = 0, mean_abs = 0;
          for (double v : y) peak = std::max(peak, std::abs(v)), mean_abs += std::abs(v);
          factors.push_back(peak / (mean_abs / y.size()));
        }
        std::sort(factors.begin(), factors.end());
        std::printf("  %.4f mm: %5.2f", w, 0.5 * (factors[1] + factors[2]));
      }
      std::printf("\n");
    }
  }
}

}  // namespace
}  // namespace bdx
