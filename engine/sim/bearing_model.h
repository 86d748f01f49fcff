// The rigid-flexible coupling model of a deep-groove ball bearing in its housing
// (DESIGN §1.1, paper §2–4), in three layers:
//   BearingStructure (bearing_structure.h): geometry, material, masses, Hertz stiffness and
//     the reduced ring FE, built once per (geometry, options) and shared by every row;
//   BearingModel: one row's condition on a structure (speed, load, defects, record length
//     and rate, step, anti-alias taps, static equilibrium, cage slip, noise), const and
//     shared by the threads that run it, built in microseconds;
//   SimulationState: per-thread displacements, velocities, accelerations and filter
//     history, every buffer allocated up front.
// Sources: bearing_structure.cc (structure), bearing_model.cc (condition),
// simulation_state.cc (integrator and output), defect_geometry.cc (defect clearance).
//
// Degrees of freedom, all in a fixed frame (x right, y up, angles counter-clockwise from +x;
// gravity and the radial load point to 6:00, θ = −π/2):
//   ring  : the outer ring + housing as curved-beam FE ring (ring_fe.h), reduced to its
//           lowest modes (modal coordinates q, Φᵀ M Φ = I, Rayleigh damping α + β ω²).
//   shaft : rigid inner ring + shaft, 2 DOF (x, y): gravity, radial load, unbalance.
//   balls : 2 DOF each (x, y), the deviation from the ball's nominal place on the pitch
//           circle at the cage angle θ_i = θ_0 + 2πi/Z + ω_c t. In that moving reference the
//           ball also feels m_b ω_c² D_p/2 outward; a cage pocket spring holds it tangentially.
// Contacts (paper eq. 7–11), radial along e_i = (cos θ_i, sin θ_i), Hertz F = K δ^1.5 only
// for δ > 0, plus a small viscous term while closed:
//   δ_in,i  = (u_s − u_b,i)·e_i − P_d/4 − h_in,i(t)
//   δ_out,i = u_b,i·e_i − N(θ_i)·X − P_d/4 − h_out,i(t)
// N(θ)·X is the ring's radial displacement at the contact from the element shape functions
// (eq. 10); the outer contact force enters the ring as N(θ_i)ᵀ F_out,i (eq. 3). h(t) is the
// extra clearance of a defect under the contact (defect_geometry.h: the slot, or the 2-D pit
// against the Hertz ellipse; simulator_options.h, DefectProfile and pit_contact_ellipse).
//
// Integration: Newmark with β = 0, γ = ½ (explicit central difference). The contact force
// depends only on displacements (its small damping term on the predicted velocity), so each
// step is explicit: no Newton iteration, no matrix solve (the mass is diagonal: modal for the
// ring, lumped for the rigid bodies). The step is bounded anyway by the shortest defect
// passage and the ball contact oscillation, far below what would make the implicit average-
// acceleration scheme pay off; γ = ½ has no numerical damping and central difference is
// symplectic, so energy stays bounded without physical damping (bearing_model_test).
#ifndef BEARINGDX_ENGINE_SIM_BEARING_MODEL_H_
#define BEARINGDX_ENGINE_SIM_BEARING_MODEL_H_

#include <algorithm>
#include <complex>
#include <cstdint>
#include <memory>
#include <vector>

#include "engine/core/status.h"
#include "engine/sim/bearing_structure.h"
#include "engine/sim/decimator.h"
#include "engine/sim/hertz.h"
#include "engine/sim/ring_fe.h"
#include "engine/sim/simulate.h"
#include "engine/sim/simulator_options.h"

namespace bdx {

class SimulationState;
class BearingModel;
Status RunSimulation(const BearingModel& model, SimulationState* state,
                     std::vector<double>* accel_g);

class BearingModel {
 public:
  // Builds the condition of `request` on a shared structure (cheap: no FE work). The
  // request's bearing must have the structure's geometry (BearingGeometry::SameGeometry).
  static Status Create(std::shared_ptr<const BearingStructure> structure,
                       const SimulationRequest& request, BearingModel* out);
  // Builds a structure for request.bearing and options, then the condition on it. Gives
  // bit-identical output to the overload above with a structure of the same options.
  static Status Create(const SimulationRequest& request, const SimulatorOptions& options,
                       BearingModel* out);

  const std::shared_ptr<const BearingStructure>& structure() const { return structure_; }
  const SimulationRequest& request() const { return request_; }
  const SimulatorOptions& options() const { return options_; }
  const HertzStiffness& hertz() const { return hertz_; }
  int num_balls() const { return z_; }
  int num_modes() const { return n_modes_; }
  // Degrees of freedom integrated: ring modes + shaft (2) + balls (2 Z).
  int num_dofs() const { return n_modes_ + 2 + 2 * z_; }
  // Degrees of freedom of the unreduced ring FE model.
  int ring_fe_dofs() const { return 4 * options_.ring_elements; }
  double highest_mode_hz() const;
  double step_s() const { return dt_; }
  int steps_per_sample() const { return steps_per_sample_; }
  int64_t transient_steps() const { return transient_steps_; }
  int64_t num_output_samples() const { return n_out_; }
  const std::vector<double>& antialias_taps() const { return taps_; }
  double ball_mass_kg() const { return m_b_; }
  double ring_mass_kg() const { return ring_mass_; }

  // The sensor mount's transmissibility T(i 2π f) (SimulatorOptions::sensor_mount_hz; 1 for a
  // rigid mount), in closed form.
  std::complex<double> SensorMountResponse(double f_hz) const;
  // The cage's clock at time t, s: t + ∫₀ᵗ ε dt' (SimulatorOptions::cage_slip_jitter); the
  // cage angle is θ₀ + ω_c · CageTime(t) and the balls' spin ω_spin · CageTime(t). t without
  // slip.
  double CageTime(double t) const {
    if (cage_delay_.empty()) return t;
    const double u = t / cage_delay_step_;
    const size_t k = std::min(static_cast<size_t>(u), cage_delay_.size() - 2);
    const double f = u - static_cast<double>(k);
    return t + (1 - f) * cage_delay_[k] + f * cage_delay_[k + 1];
  }
  // The linear transfer path from a radial (outward) force on the outer raceway at
  // contact_deg (degrees from the load centre; 0 = 6:00) to the sensor's reading, g/N, at each
  // frequency: Σ_k W_k(sensor) W_k(contact) (−ω²) / (ω_k² − ω² + i ω c_k) · T(iω), over the
  // retained ring modes, before the anti-alias filter (flat in its pass band). This is the
  // path every impact of a defect travels; the calibration fits its shape to the healthy
  // spectrum.
  void ContactToSensorResponse(double contact_deg, const std::vector<double>& f_hz,
                               std::vector<std::complex<double>>* h) const;

 private:
  friend class SimulationState;
  friend Status RunSimulation(const BearingModel&, SimulationState*, std::vector<double>*);

  // One defect in model terms.
  struct Defect {
    Location location;
    double half_width_m;   // l/2 along the rolling surface
    double half_across_m;  // w/2 across it (the 2-D pit, pit_contact_ellipse)
    double depth_m;        // h
    double angle_rad;      // outer: fixed global angle; inner: angle at t = 0; ball: spin phase
    double cos_reach;      // cos of the angular half width on its body (quick reject)
    double cos0, sin0;     // of angle_rad
  };

  // Values below that come from the structure are copied so that the integrator reads one
  // object; the structure is kept for its accessors.
  std::shared_ptr<const BearingStructure> structure_;
  SimulationRequest request_;
  SimulatorOptions options_;
  HertzStiffness hertz_;
  int z_ = 0;
  double ball_d_ = 0, pitch_r_ = 0, inner_race_r_ = 0, outer_race_r_ = 0;
  double gap_in_ = 0, gap_out_ = 0;  // P_d/4 each
  double m_s_ = 0, m_b_ = 0, ring_mass_ = 0;
  double shaft_load_n_ = 0;                          // downward: weight + radial load
  double omega_ = 0, omega_c_ = 0, omega_spin_ = 0;  // rad/s
  double cage_angle0_ = 0, sensor_angle_ = 0;
  std::vector<double> ball_cos_, ball_sin_;  // of 2πi/Z
  std::vector<double> ball_angle_;           // 2πi/Z, rad
  std::vector<Defect> defects_;
  // Ring, reduced.
  int n_modes_ = 0;
  int n_nodes_ = 0;
  double element_angle_ = 0;
  std::vector<double> omega2_;   // ω_m², 1/s²
  std::vector<double> modal_c_;  // α + β ω_m², 1/s
  // Per node j: n_modes radial values W_j,m then n_modes slopes dW_j,m/dθ.
  std::vector<double> node_shape_;
  std::vector<double> sensor_shape_;  // radial shape at the sensor angle, per mode
  // Numerics and output.
  double dt_ = 0;
  int steps_per_sample_ = 1;
  int64_t transient_steps_ = 0;
  int64_t n_out_ = 0;
  std::vector<double> taps_;
  PolyphaseDecimator decimator_;  // the same taps, laid out for RunSimulation's stream
  // Static equilibrium (rigid ring) the state starts from.
  double shaft0_x_ = 0, shaft0_y_ = 0;
  // Sensor mount resonator, bilinear (Tustin, prewarped at ω_n) at the integration rate:
  // y = b0 x + b1 x₋₁ + b2 x₋₂ − a1 y₋₁ − a2 y₋₂. has_mount_ false: y = x.
  // Cage slip: ∫ε dt on a grid of cage_delay_step_ (empty: no slip).
  std::vector<double> cage_delay_;
  double cage_delay_step_ = 1e-4;
  bool has_mount_ = false;
  double mount_b_[3] = {1, 0, 0}, mount_a_[2] = {0, 0};
  // Reciprocals the integrator multiplies by: 1/m_b, 1/(m_s + ½Δt c_s), 1/(1 + ½Δt c_m).
  double inv_ball_mass_ = 0, inv_shaft_mass_ = 0;
  // Hertz ellipse semi-axes across and along the rolling direction per √(approach), m^½, of
  // the inner [0] and outer [1] contact: a = this · √δ (HertzContactEllipse).
  double ellipse_across_per_root_m_[2] = {0, 0}, ellipse_along_per_root_m_[2] = {0, 0};
  std::vector<double> inv_modal_mass_;
};

class SimulationState {
 public:
  explicit SimulationState(const BearingModel& model);

  // Static equilibrium at t = 0: shaft and balls from the load distribution, ring deflected
  // by the static contact forces, velocities zero.
  void Reset();
  // One integration step of model.step_s().
  void Step();
  double time_s() const { return static_cast<double>(step_) * model_.dt_; }
  int64_t step_index() const { return step_; }
  // Radial acceleration of the housing at the sensor, g (outward positive).
  double SensorAccelerationG() const;
  // Kinetic + elastic (ring, Hertz, cage) + potential of the constant forces (gravity, load,
  // centrifugal in the cage frame), J. Conserved when damping, unbalance and rotation vanish.
  double MechanicalEnergyJ() const;
  // Elastic energy stored in all Hertz contacts, Σ (2/5) K δ^(5/2) over the closed ones, J.
  // In an impact the approach's kinetic energy turns into this, so its excess over a healthy
  // bearing at the same instant measures the impact energy.
  double ContactEnergyJ() const;
  // Hertz approach δ of ball i's inner and outer contact, m (≤ 0: the contact is open).
  double inner_approach_m(int ball) const { return approach_[static_cast<size_t>(ball)]; }
  double outer_approach_m(int ball) const {
    return approach_[static_cast<size_t>(model_.z_) + static_cast<size_t>(ball)];
  }
  double shaft_x_m() const { return s_[0]; }
  double shaft_y_m() const { return s_[1]; }
  // Sum of the outer-contact forces of the last step, N (a quick load check).
  double total_outer_force_n() const { return total_outer_force_; }

 private:
  friend Status RunSimulation(const BearingModel&, SimulationState*, std::vector<double>*);
  // cos and sin of a slowly turning angle (the shaft's, the cage's), advanced per step by a
  // rotation through the step's increment Δ instead of two libm calls: the rotation's
  // cos Δ, sin Δ are 5th-order Taylor polynomials (error < Δ⁶/720 ≈ 1e-21 for the
  // |Δ| ≤ 1e-3 rad it is used at; a larger Δ, at high speed and a long step, takes the exact
  // functions), and the pair is recomputed exactly every kExactEvery steps so rounding
  // cannot drift.
  struct Turning {
    double angle = 0, c = 1, s = 0;  // angle unwrapped, rad
    void Set(double a);
    void Advance(double a);
  };
  static constexpr int64_t kExactEvery = 256;
  void Accelerations();
  // Copies the shapes of element's two nodes into ball's lane of node_a_ … slope_b_.
  void GatherNodeShapes(int ball, int element);
  // Per-step angles of the shaft, the cage and the defects (the pit's current angle, the
  // ball pit's spin phase).
  void UpdateAngles();
  // The extra clearance the defects add under each ball's inner and outer contact
  // (extra_in_, extra_out_), from the balls' angles and their approaches without the
  // defects (approach_in0_, approach_out0_).
  void DefectGaps();

  const BearingModel& model_;
  int64_t step_ = 0;
  std::vector<double> q_, qv_, qa_, fq_;  // ring modes
  double s_[2], sv_[2], sa_[2];           // shaft
  // Balls, x of every ball then y of every ball (2 Z): structure of arrays, like the
  // per-ball work below, so that the contact loop runs across the balls in vector lanes.
  std::vector<double> b_, bv_, ba_;
  Turning shaft_, cage_;     // ω t and θ₀ + ω_c CageTime(t)
  double cage_wrapped_ = 0;  // the cage angle in [0, 2π)
  // Per defect: cos, sin and angle (unwrapped, rad) of the pit now (races), or the ball
  // pit's spin phase in [−π, π) (ball).
  std::vector<double> defect_cos_, defect_sin_, defect_angle_;
  // Hertz approach of each ball's inner (i) and outer (Z + i) contact, m, at the state of
  // the last Accelerations() (the current one after Reset() or Step()).
  std::vector<double> approach_;
  // Per-ball work of Accelerations(), Z entries each: the contact direction (cos, sin) and
  // angle θ_i ∈ [0, 2π), rad; the Hermite weights of the ring element under the ball
  // (h1, h3 in rad); the ring's radial displacement (m) and velocity (m/s) there; the contact
  // approaches without the defects and each defect's extra clearance, m; the relative radial
  // velocities across the inner and outer contacts, m/s; the cage pocket force, N; the
  // contact forces, N.
  std::vector<double> ball_c_, ball_s_, ball_theta_, h0_, h1_, h2_, h3_, ring_w_, ring_wv_;
  std::vector<double> approach_in0_, approach_out0_, extra_in_, extra_out_;
  std::vector<double> closing_in_, closing_out_, cage_force_, f_in_, f_out_;
  std::vector<int> element_;  // ring element under each ball
  // Mode-major (num_modes × stride_, ball in the fast index): the radial shape and slope
  // of the two nodes of the element under each ball (node_element_ says which element they
  // were gathered for), and the ring's radial shape at each contact.
  size_t stride_ = 0;  // Z rounded up to whole vector lanes
  std::vector<int> node_element_;
  std::vector<double> node_a_, slope_a_, node_b_, slope_b_, shape_;
  DecimatorStream decimator_;  // the anti-alias filter's outputs in flight
  double total_outer_force_ = 0;
};

// Runs the model from its static equilibrium: discards the transient and returns
// model.num_output_samples() anti-alias-decimated sensor samples (g), with the request's
// measurement noise added. Deterministic: same model + request → bit-identical output.
Status RunSimulation(const BearingModel& model, SimulationState* state,
                     std::vector<double>* accel_g);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_BEARING_MODEL_H_
