// The model's linear transfer path (BearingModel's sensor mount and contact-to-sensor
// response), apart from the time-stepping model in bearing_model.cc.
#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "engine/sim/bearing_model.h"

namespace bdx {
namespace {

constexpr double kStandardGravity = 9.80665;  // m/s² per g, for the output unit
constexpr double kTwoPi = 2 * M_PI;

}  // namespace

std::complex<double> BearingModel::SensorMountResponse(double f_hz) const {
  if (!has_mount_) return 1.0;
  const double w = kTwoPi * options_.sensor_mount_hz, zeta = options_.sensor_mount_damping_ratio;
  const std::complex<double> s(0, kTwoPi * f_hz);
  return (2 * zeta * w * s + w * w) / (s * s + 2 * zeta * w * s + w * w);
}

void BearingModel::ContactToSensorResponse(double contact_deg, const std::vector<double>& f_hz,
                                           std::vector<std::complex<double>>* h) const {
  // Radial shape of every mode at the contact (Hermite in the element, as in the contacts).
  double theta = -M_PI / 2 + contact_deg * M_PI / 180;
  theta -= std::floor(theta / kTwoPi) * kTwoPi;
  double u = theta / element_angle_;
  const int e = std::min(static_cast<int>(u), n_nodes_ - 1);
  const double x = u - e, x2 = x * x, x3 = x2 * x;
  const double h0 = 1 - 3 * x2 + 2 * x3, h1 = (x - 2 * x2 + x3) * element_angle_;
  const double h2 = 3 * x2 - 2 * x3, h3 = (-x2 + x3) * element_angle_;
  const double* a = &node_shape_[static_cast<size_t>(2 * e) * n_modes_];
  const double* b = &node_shape_[static_cast<size_t>(2 * ((e + 1) % n_nodes_)) * n_modes_];
  std::vector<double> gain(n_modes_);
  for (int k = 0; k < n_modes_; ++k)
    gain[k] = sensor_shape_[k] *
              (h0 * a[k] + h1 * a[n_modes_ + k] + h2 * b[k] + h3 * b[n_modes_ + k]) /
              kStandardGravity;
  h->assign(f_hz.size(), 0.0);
  for (size_t j = 0; j < f_hz.size(); ++j) {
    const double w = kTwoPi * f_hz[j];
    std::complex<double> sum = 0;
    for (int k = 0; k < n_modes_; ++k)
      sum += gain[k] * (-w * w) / std::complex<double>(omega2_[k] - w * w, w * modal_c_[k]);
    (*h)[j] = sum * SensorMountResponse(f_hz[j]);
  }
}

}  // namespace bdx
