// The request-independent part of the rigid-flexible bearing model (DESIGN §1.1): everything
// that depends only on the bearing's geometry and the simulator options, i.e. not on the
// operating condition (speed, load), the defects or the record (rate, length, noise).
//
//   geometry   : ball count, ball and raceway radii, clearance, masses;
//   contacts   : Hertz stiffness and contact-ellipse data of the inner and outer contact;
//   ring       : the curved-beam FE ring + housing (ring_fe.h) with its supports, assembled and
//                reduced to ALL its modes once (ascending ω, Φᵀ M Φ = I), with the Hermite
//                node shapes (radial w and dw/dθ at each node) and the sensor's radial shape
//                per mode. A condition keeps the leading modes up to its cutoff (which
//                depends on the output rate); the generalized eigen-decomposition is the
//                same whatever the cutoff, so the kept modes are bit-identical to a
//                reduction with that cutoff.
//
// Built once (the FE assembly and eigen-decomposition: ≈ 10 ms for 48 elements) and shared
// read-only (std::shared_ptr<const BearingStructure>) by every row and thread of a database
// build; BearingModel (bearing_model.h) adds one row's condition to it in microseconds.
#ifndef BEARINGDX_ENGINE_SIM_BEARING_STRUCTURE_H_
#define BEARINGDX_ENGINE_SIM_BEARING_STRUCTURE_H_

#include <memory>
#include <vector>

#include "engine/core/bearing.h"
#include "engine/core/status.h"
#include "engine/sim/hertz.h"
#include "engine/sim/simulator_options.h"

namespace bdx {

class BearingStructure {
 public:
  // InvalidArgument for an invalid geometry (or a non-zero contact angle) or options.
  static Status Create(const BearingGeometry& bearing, const SimulatorOptions& options,
                       std::shared_ptr<const BearingStructure>* out);

  const BearingGeometry& bearing() const { return bearing_; }
  const SimulatorOptions& options() const { return options_; }
  const HertzStiffness& hertz() const { return hertz_; }
  int num_balls() const { return z_; }
  double ball_diameter_m() const { return ball_d_; }
  double pitch_radius_m() const { return pitch_r_; }
  double inner_race_radius_m() const { return inner_race_r_; }
  double outer_race_radius_m() const { return outer_race_r_; }
  // The planar model's diametral clearance, m: P_d, or with an axial preload its equivalent
  // interference (negative; axial_preload.h).
  double operating_clearance_m() const { return clearance_m_; }
  double inner_gap_m() const { return gap_in_; }   // operating clearance / 4
  double outer_gap_m() const { return gap_out_; }  // operating clearance / 4
  double shaft_mass_kg() const { return m_s_; }
  double ball_mass_kg() const { return m_b_; }
  double ring_mass_kg() const { return ring_mass_; }
  // Angle of ball 0 at t = 0 and of the sensor, rad from +x (load centre at −π/2).
  double cage_angle0_rad() const { return cage_angle0_; }
  double sensor_angle_rad() const { return sensor_angle_; }
  // cos and sin of 2πi/Z, i = 0 … Z − 1.
  const std::vector<double>& ball_cos() const { return ball_cos_; }
  const std::vector<double>& ball_sin() const { return ball_sin_; }

  // Ring FE, every mode of the supported ring, lowest first.
  int ring_fe_dofs() const { return 4 * options_.ring_elements; }
  int num_ring_nodes() const { return n_nodes_; }
  double element_angle_rad() const { return element_angle_; }
  int num_fe_modes() const { return static_cast<int>(omega_.size()); }
  double mode_omega_rad_s(int k) const { return omega_[k]; }
  // Number of leading modes with ω ≤ max_omega_rad_s (ComputeRingModes' rule).
  int NumModesUpTo(double max_omega_rad_s) const;
  // Radial shape W_j,k and slope dW_j,k/dθ of mode k at node j, m per unit modal coordinate.
  double node_radial(int node, int mode) const {
    return node_shape_[(2 * static_cast<size_t>(node)) * omega_.size() + mode];
  }
  double node_slope(int node, int mode) const {
    return node_shape_[(2 * static_cast<size_t>(node) + 1) * omega_.size() + mode];
  }
  // Radial shape of mode k at the sensor angle.
  double sensor_shape(int mode) const { return sensor_shape_[mode]; }

 private:
  BearingGeometry bearing_;
  SimulatorOptions options_;
  HertzStiffness hertz_;
  int z_ = 0;
  double ball_d_ = 0, pitch_r_ = 0, inner_race_r_ = 0, outer_race_r_ = 0;
  double clearance_m_ = 0;  // operating_clearance_m(), m
  double gap_in_ = 0, gap_out_ = 0;
  double m_s_ = 0, m_b_ = 0, ring_mass_ = 0;
  double cage_angle0_ = 0, sensor_angle_ = 0;
  std::vector<double> ball_cos_, ball_sin_;
  int n_nodes_ = 0;
  double element_angle_ = 0;
  std::vector<double> omega_;         // ω_k, rad/s, ascending
  std::vector<double> node_shape_;    // per node j: all radial values, then all slopes
  std::vector<double> sensor_shape_;  // per mode
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_BEARING_STRUCTURE_H_
