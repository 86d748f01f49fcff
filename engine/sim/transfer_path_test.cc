// The linear transfer path of the model: the modal contact-to-sensor response against a direct
// solve of the unreduced ring, and the sensor mount resonator against its closed form.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <vector>

#include "engine/sim/bearing_model.h"
#include "engine/sim/calibration.h"
#include "engine/sim/ring_fe.h"

namespace bdx {
namespace {

SimulationRequest Request() {
  SimulationRequest r;
  EXPECT_TRUE(FindBearing("6205-2RS", &r.bearing).ok());
  r.duration_s = 0.5;
  return r;
}

// (K + iωC − ω²M) X = F at the 6:00 node's radial DOF, C = αM + βK, on the full FE ring held
// as BearingModel holds it; the sensor (12:00 node) reads −ω² X_radial / g.
std::complex<double> DirectAccelerance(const SimulationRequest& r, const SimulatorOptions& o,
                                       double f_hz) {
  const double outer_race_r =
      0.5 * (r.bearing.pitch_diameter_mm + r.bearing.ball_diameter_mm) * 1e-3;
  const double housing_r = o.housing_outer_radius_mm * 1e-3;
  RingSection sec;
  sec.thickness_m = housing_r - outer_race_r;
  sec.mean_radius_m = 0.5 * (housing_r + outer_race_r);
  sec.width_m = o.housing_width_mm * 1e-3;
  sec.youngs_modulus_pa = o.youngs_modulus_pa;
  sec.density_kg_m3 = o.density_kg_m3;
  RingMesh mesh(sec, o.ring_elements);
  Eigen::MatrixXd m, k;
  mesh.Assemble(&m, &k);
  std::vector<int> held;
  for (int j = 0; j < mesh.num_nodes(); ++j) {
    const double th = j * mesh.element_angle_rad();
    if (std::cos(th + M_PI / 2) >= std::cos(0.5 * o.support_arc_deg * M_PI / 180) - 1e-12)
      held.push_back(j);
  }
  for (int j : held) {
    k(mesh.Dof(j, RingMesh::kRadial), mesh.Dof(j, RingMesh::kRadial)) +=
        o.support_radial_stiffness_n_m / held.size();
    k(mesh.Dof(j, RingMesh::kTangential), mesh.Dof(j, RingMesh::kTangential)) +=
        o.support_tangential_stiffness_n_m / held.size();
  }
  const double w = 2 * M_PI * f_hz;
  const Eigen::MatrixXcd a =
      (k.cast<std::complex<double>>() +
       std::complex<double>(0, w) * (o.rayleigh_alpha_1_s * m + o.rayleigh_beta_s * k) -
       std::complex<double>(w * w) * m.cast<std::complex<double>>());
  Eigen::VectorXcd f = Eigen::VectorXcd::Zero(mesh.num_dofs());
  const int bottom = mesh.num_nodes() * 3 / 4, top = mesh.num_nodes() / 4;
  f(mesh.Dof(bottom, RingMesh::kRadial)) = 1.0;
  const Eigen::VectorXcd x = a.partialPivLu().solve(f);
  return -w * w * x(mesh.Dof(top, RingMesh::kRadial)) / 9.80665;
}

TEST(TransferPath, ModalResponseMatchesTheDirectSolveOfTheFullRing) {
  const SimulationRequest r = Request();
  SimulatorOptions o;
  o.rayleigh_alpha_1_s = 200;
  o.rayleigh_beta_s = 2e-6;
  BearingModel model;
  ASSERT_TRUE(BearingModel::Create(r, o, &model).ok());
  std::vector<double> f;
  for (double v = 500; v <= 5500; v += 250) f.push_back(v);
  std::vector<std::complex<double>> h;
  model.ContactToSensorResponse(0, f, &h);
  double top = 0;
  for (size_t j = 0; j < f.size(); ++j)
    top = std::max(top, std::abs(DirectAccelerance(r, o, f[j])));
  for (size_t j = 0; j < f.size(); ++j) {
    const std::complex<double> want = DirectAccelerance(r, o, f[j]);
    // The modes above the cutoff (25 kHz) are left out: a quasi-static residual, small here.
    EXPECT_LT(std::abs(h[j] - want), 0.02 * std::abs(want) + 1e-3 * top) << f[j] << " Hz";
  }
}

TEST(TransferPath, SensorMountIsTheClosedFormResonator) {
  const SimulationRequest r = Request();
  SimulatorOptions o;
  o.sensor_mount_hz = 3000;
  o.sensor_mount_damping_ratio = 0.1;
  BearingModel model;
  ASSERT_TRUE(BearingModel::Create(r, o, &model).ok());
  EXPECT_NEAR(std::abs(model.SensorMountResponse(0)), 1, 1e-12);
  // At resonance |T| = √(1 + 4ζ²) / (2ζ).
  EXPECT_NEAR(std::abs(model.SensorMountResponse(3000)), std::sqrt(1 + 0.04) / 0.2, 1e-9);
  BearingModel rigid;
  ASSERT_TRUE(BearingModel::Create(r, SimulatorOptions(), &rigid).ok());
  EXPECT_EQ(rigid.SensorMountResponse(3000), std::complex<double>(1.0));
}

// The simulated record through the mount is the rigid-mount record filtered by T: the ratio of
// their Welch spectra is |T(f)| within 5 % over 500–4500 Hz (an impulsive outer-race fault
// gives both broadband content).
TEST(TransferPath, SimulatedRecordIsFilteredByTheMount) {
  SimulationRequest r = Request();
  r.defects.push_back({Location::kOuterRace, 0.3, 0.2794, 0});
  SimulatorOptions rigid, mounted;
  mounted.sensor_mount_hz = 2500;
  mounted.sensor_mount_damping_ratio = 0.08;
  std::vector<double> y0, y1;
  ASSERT_TRUE(SimulateAcceleration(r, rigid, &y0).ok());
  ASSERT_TRUE(SimulateAcceleration(r, mounted, &y1).ok());
  BearingModel model;
  ASSERT_TRUE(BearingModel::Create(r, mounted, &model).ok());
  CalibrationOptions co;
  co.min_hz = 500;
  co.max_hz = 4500;
  co.floor_fraction = 1e-12;
  std::vector<double> s0, s1;
  ASSERT_TRUE(BandSpectrum(y0, r.sample_rate_hz, co, &s0).ok());
  ASSERT_TRUE(BandSpectrum(y1, r.sample_rate_hz, co, &s1).ok());
  const double df = r.sample_rate_hz / co.segment;
  const double f0 = std::ceil(co.min_hz / df) * df;
  for (size_t j = 0; j < s0.size(); j += 8) {
    const double t = std::abs(model.SensorMountResponse(f0 + j * df));
    EXPECT_NEAR(s1[j] / s0[j], t, 0.05 * t) << f0 + j * df << " Hz";
  }
}

// Cage slip: the cage clock's rate 1 + ε has ε of the requested RMS, is seeded, and off by
// default (the clock is t, the record unchanged).
TEST(CageSlip, ClockRateHasTheRequestedJitterAndIsSeeded) {
  SimulationRequest r = Request();
  r.duration_s = 4;
  SimulatorOptions o;
  BearingModel rigid;
  ASSERT_TRUE(BearingModel::Create(r, o, &rigid).ok());
  EXPECT_EQ(rigid.CageTime(0.123), 0.123);
  o.cage_slip_jitter = 0.015;
  o.cage_slip_correlation_s = 0.02;
  BearingModel a, b, c;
  ASSERT_TRUE(BearingModel::Create(r, o, &a).ok());
  ASSERT_TRUE(BearingModel::Create(r, o, &b).ok());
  r.seed = 2;
  ASSERT_TRUE(BearingModel::Create(r, o, &c).ok());
  double sum = 0, sum2 = 0;
  int n = 0;
  const double h = 1e-3;
  for (double t = 0; t + h < 4; t += h, ++n) {
    const double e = (a.CageTime(t + h) - a.CageTime(t)) / h - 1;
    sum += e, sum2 += e * e;
  }
  const double mean = sum / n, rms = std::sqrt(sum2 / n - mean * mean);
  // 4 s hold 200 correlation times: the RMS within 20 %, the mean near 0.
  EXPECT_NEAR(rms, 0.015, 0.003);
  EXPECT_LT(std::fabs(mean), 0.005);
  EXPECT_EQ(a.CageTime(1.5), b.CageTime(1.5));
  EXPECT_NE(a.CageTime(1.5), c.CageTime(1.5));
}

// With slip an outer-race fault's impacts are no longer a strict BPFO train: the record
// differs from the rigid one, and the envelope's BPFO line is lower (energy spread into
// neighbouring bins) while the impact count stays.
TEST(CageSlip, SmearsTheOuterRaceImpactTrain) {
  SimulationRequest r = Request();
  r.duration_s = 2;
  r.defects.push_back({Location::kOuterRace, 0.3, 0.2794, 0});
  SimulatorOptions o;
  std::vector<double> rigid, slip;
  ASSERT_TRUE(SimulateAcceleration(r, o, &rigid).ok());
  o.cage_slip_jitter = 0.02;
  ASSERT_TRUE(SimulateAcceleration(r, o, &slip).ok());
  ASSERT_EQ(rigid.size(), slip.size());
  EXPECT_NE(rigid, slip);
  // |x|² envelope proxy, DFT at BPFO (one bin of a 2-s record: 0.5 Hz).
  const double bpfo = ComputeFaultFrequencies(r.bearing, r.shaft_speed_rpm).bpfo_hz;
  auto line = [&](const std::vector<double>& x) {
    std::complex<double> acc = 0;
    double total = 0;
    for (size_t i = 0; i < x.size(); ++i) {
      const double e = x[i] * x[i];
      acc += e * std::polar(1.0, -2 * M_PI * bpfo * i / r.sample_rate_hz);
      total += e;
    }
    return std::abs(acc) / total;
  };
  EXPECT_LT(line(slip), 0.7 * line(rigid)) << "rigid " << line(rigid) << " slip " << line(slip);
}

}  // namespace
}  // namespace bdx
