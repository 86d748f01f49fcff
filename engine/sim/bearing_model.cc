// One row's condition on a shared BearingStructure (bearing_model.h): kinematics, defects,
// step, anti-alias taps, static equilibrium, cage slip and sensor mount.
#include "engine/sim/bearing_model.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/sim/background.h"
#include "engine/sim/bearing_structure.h"
#include "engine/sim/decimator.h"
#include "engine/sim/load_distribution.h"

namespace bdx {
namespace {

constexpr double kTwoPi = 2 * M_PI;

}  // namespace

Status BearingModel::Create(const SimulationRequest& request, const SimulatorOptions& options,
                            BearingModel* out) {
  std::string err;
  if (!request.IsValid(&err)) return Status::InvalidArgument("simulation request: " + err);
  std::shared_ptr<const BearingStructure> structure;
  BDX_RETURN_IF_ERROR(BearingStructure::Create(request.bearing, options, &structure));
  return Create(std::move(structure), request, out);
}

Status BearingModel::Create(std::shared_ptr<const BearingStructure> structure,
                            const SimulationRequest& request, BearingModel* out) {
  if (structure == nullptr) return Status::InvalidArgument("bearing structure is null");
  std::string err;
  if (!request.IsValid(&err)) return Status::InvalidArgument("simulation request: " + err);
  const BearingStructure& st = *structure;
  if (!request.bearing.SameGeometry(st.bearing()))
    return Status::InvalidArgument("simulation request: bearing '" + request.bearing.designation +
                                   "' differs from the structure's geometry ('" +
                                   st.bearing().designation + "')");
  const SimulatorOptions& options = st.options();
  BearingModel& m = *out;
  m = BearingModel();
  m.structure_ = std::move(structure);
  m.request_ = request;
  m.options_ = options;
  const BearingGeometry& g = request.bearing;
  m.hertz_ = st.hertz();
  m.z_ = st.num_balls();
  m.ball_d_ = st.ball_diameter_m();
  m.pitch_r_ = st.pitch_radius_m();
  m.inner_race_r_ = st.inner_race_radius_m();
  m.outer_race_r_ = st.outer_race_radius_m();
  m.gap_in_ = st.inner_gap_m();
  m.gap_out_ = st.outer_gap_m();
  m.m_s_ = st.shaft_mass_kg();
  m.m_b_ = st.ball_mass_kg();
  m.ring_mass_ = st.ring_mass_kg();
  m.shaft_load_n_ =
      m.m_s_ * options.gravity_m_s2 + options.machine_radial_load_n + request.radial_load_n;

  // Kinematics (formulas.md): cage ω_c = ω/2 (1 − γ); ball spin relative to the cage 2π BSF.
  const FaultFrequencies ff = ComputeFaultFrequencies(g, request.shaft_speed_rpm);
  m.omega_ = kTwoPi * ff.shaft_hz;
  m.omega_c_ = kTwoPi * ff.ftf_hz;
  m.omega_spin_ = kTwoPi * ff.bsf_hz;
  const double load_centre = -M_PI / 2;
  m.cage_angle0_ = st.cage_angle0_rad();
  m.sensor_angle_ = st.sensor_angle_rad();
  m.ball_cos_ = st.ball_cos();
  m.ball_sin_ = st.ball_sin();
  for (int i = 0; i < m.z_; ++i) m.ball_angle_.push_back(2 * M_PI * i / m.z_);

  // Defects. Passage time of the contact over the pit bounds the step.
  double dt_max = options.max_step_s;
  for (const DefectSpec& d : request.defects) {
    Defect md;
    md.location = d.location;
    md.half_width_m = 0.5 * d.width_mm * 1e-3;
    md.half_across_m = 0.5 * (d.across_mm > 0 ? d.across_mm : d.width_mm) * 1e-3;
    md.depth_m = d.depth_mm * 1e-3;
    const double phase = d.angle_deg * M_PI / 180;
    double body_r = 0, speed = 0;
    switch (d.location) {
      case Location::kOuterRace:
        md.angle_rad = load_centre + phase;
        body_r = m.outer_race_r_;
        speed = m.omega_c_ * m.outer_race_r_;
        break;
      case Location::kInnerRace:
        md.angle_rad = load_centre + phase;
        body_r = m.inner_race_r_;
        speed = (m.omega_ - m.omega_c_) * m.inner_race_r_;
        break;
      case Location::kBall:
        md.angle_rad = phase;
        body_r = 0.5 * m.ball_d_;
        speed = m.omega_spin_ * 0.5 * m.ball_d_;
        break;
      default:
        return Status::InvalidArgument("defect location must be inner, outer or ball");
    }
    const double reach = md.half_width_m / body_r;
    if (reach >= M_PI / 2)
      return Status::InvalidArgument("defect width_mm " + std::to_string(d.width_mm) +
                                     " is too wide for its surface");
    md.cos_reach = std::cos(reach * 1.001);
    md.cos0 = std::cos(md.angle_rad);
    md.sin0 = std::sin(md.angle_rad);
    m.defects_.push_back(md);
    // Largest extra clearance the pit can open (the smaller R_x: the deeper drop).
    const double rx = std::min(m.hertz_.inner.rx_m, m.hertz_.outer.rx_m);
    const double drop = options.defect_profile == DefectProfile::kInstantaneous
                            ? md.depth_m
                            : std::min(md.depth_m, md.half_width_m * md.half_width_m / (2 * rx));
    if (drop >= options.defect_resolution_min_drop_um * 1e-6)
      dt_max = std::min(dt_max, 2 * md.half_width_m / speed / options.defect_steps);
  }

  // Ring: the structure's leading modes up to the cutoff, which depends on the output rate.
  const double cutoff_hz = std::max(
      options.mode_cutoff_hz, options.mode_cutoff_nyquist_factor * 0.5 * request.sample_rate_hz);
  m.n_modes_ = st.NumModesUpTo(kTwoPi * cutoff_hz);
  if (m.n_modes_ == 0) return Status::InvalidArgument("no ring mode below mode_cutoff_hz");
  m.n_nodes_ = st.num_ring_nodes();
  m.element_angle_ = st.element_angle_rad();
  for (int k = 0; k < m.n_modes_; ++k) {
    const double w = st.mode_omega_rad_s(k);
    m.omega2_.push_back(w * w);
    m.modal_c_.push_back(options.rayleigh_alpha_1_s + options.rayleigh_beta_s * w * w);
  }
  m.node_shape_.assign(static_cast<size_t>(m.n_nodes_) * 2 * m.n_modes_, 0);
  for (int j = 0; j < m.n_nodes_; ++j) {
    for (int k = 0; k < m.n_modes_; ++k) {
      m.node_shape_[(2 * j) * m.n_modes_ + k] = st.node_radial(j, k);
      m.node_shape_[(2 * j + 1) * m.n_modes_ + k] = st.node_slope(j, k);
    }
  }
  m.sensor_shape_.assign(m.n_modes_, 0);
  for (int k = 0; k < m.n_modes_; ++k) m.sensor_shape_[k] = st.sensor_shape(k);

  // Static equilibrium with rigid rings, series contact (massless balls).
  StaticBearing sb;
  sb.num_balls = m.z_;
  sb.stiffness_n_m15 = m.hertz_.series_n_m15;
  sb.diametral_clearance_m = st.operating_clearance_m();
  sb.ball0_angle_rad = options.cage_initial_angle_deg * M_PI / 180;
  double q_max = 0;
  if (m.shaft_load_n_ > 0) {
    StaticSolution sol;
    BDX_RETURN_IF_ERROR(SolveStaticLoadDistribution(sb, m.shaft_load_n_, &sol));
    // Along the load = −y; across (ψ = +90°) = +x.
    m.shaft0_x_ = sol.shaft_across_load_m;
    m.shaft0_y_ = -sol.shaft_along_load_m;
    q_max = *std::max_element(sol.ball_load_n.begin(), sol.ball_load_n.end());
  }
  // Fastest oscillation actually present: the highest retained ring mode, or a ball between
  // its two Hertz contacts (the stiffest rigid-body mode; the shaft on 9 balls is slower),
  // linearised at twice the static peak load: dQ/dδ = 1.5 K^(2/3) Q^(1/3) per contact.
  // Central difference (Newmark β = 0, γ = ½) is stable while ω Δt < 2; ω Δt = 2π/mode_steps
  // here (1.05 at the default 6), and ω grows as Q^(1/6), so impacts up to ≈ 48× the
  // reference load stay stable (simulator_options.h). Balls outside the load zone have no
  // contact stiffness (and a lower ω); the cage spring (3e5 N/m) is far softer.
  const double q_ref = std::max(2 * q_max, 1.0);
  auto k_lin = [q_ref](double k) { return 1.5 * k * std::pow(q_ref / k, 1.0 / 3.0); };
  const double omega_ball = std::sqrt(
      (k_lin(m.hertz_.inner.stiffness_n_m15) + k_lin(m.hertz_.outer.stiffness_n_m15)) / m.m_b_);
  const double omega_top = std::max(omega_ball, st.mode_omega_rad_s(m.n_modes_ - 1));
  dt_max = std::min(dt_max, kTwoPi / omega_top / options.mode_steps);
  // The contact damping acts on the last step's closing velocity (explicit): a dashpot c on a
  // mass m is stable in central difference while c Δt / m < 2. A ball between two closed
  // contacts has 2c, so Δt ≤ m_b / (2c) keeps a factor 2 inside the limit; lubricant-film
  // values (≈ 20 N·s/m: 51 µs) never bind, but a fit that tries 1000 N·s/m no longer diverges.
  if (options.contact_damping_n_s_m > 0)
    dt_max = std::min(dt_max, m.m_b_ / (2 * options.contact_damping_n_s_m));

  // Step: an integer number per output sample.
  const double fs = request.sample_rate_hz;
  m.steps_per_sample_ = std::max(1, static_cast<int>(std::ceil(1.0 / (fs * dt_max) - 1e-9)));
  m.dt_ = 1.0 / (fs * m.steps_per_sample_);
  const double half_dt = 0.5 * m.dt_;
  m.inv_ball_mass_ = 1 / m.m_b_;
  const HertzContact* contacts[2] = {&m.hertz_.inner, &m.hertz_.outer};
  for (int side = 0; side < 2; ++side) {
    const double k13 = std::cbrt(contacts[side]->stiffness_n_m15);  // Q^(1/3) = K^(1/3) √δ
    m.ellipse_across_per_root_m_[side] = contacts[side]->across_semi_axis_m_n13 * k13;
    m.ellipse_along_per_root_m_[side] = contacts[side]->along_semi_axis_m_n13 * k13;
  }
  m.inv_shaft_mass_ = 1 / (m.m_s_ + half_dt * options.shaft_damping_n_s_m);
  for (double c : m.modal_c_) m.inv_modal_mass_.push_back(1 / (1 + half_dt * c));
  DecimatorDesign dd;
  dd.factor = m.steps_per_sample_;
  dd.pass_fraction = options.antialias_pass_fraction;
  dd.stop_fraction = options.antialias_stop_fraction;
  dd.attenuation_db = options.antialias_attenuation_db;
  BDX_RETURN_IF_ERROR(DesignDecimationFilter(dd, &m.taps_));
  const int64_t half = static_cast<int64_t>(m.taps_.size() / 2);
  const int64_t spm = m.steps_per_sample_;
  m.decimator_ = PolyphaseDecimator(m.taps_, m.steps_per_sample_);
  int64_t transient = static_cast<int64_t>(std::ceil(options.transient_s / m.dt_));
  transient = std::max(transient, half);
  m.transient_steps_ = (transient + spm - 1) / spm * spm;
  m.n_out_ = static_cast<int64_t>(std::llround(request.duration_s * fs));
  if (m.n_out_ < 1) return Status::InvalidArgument("duration_s * sample_rate_hz must be >= 1");

  // Cage slip: ε by the exact OU recursion on a 0.1 ms grid (stationary start), integrated
  // by the trapezoid rule; its own stream of the request's seed (not the background's draws).
  if (options.cage_slip_jitter > 0) {
    const double h = m.cage_delay_step_;
    // (The balls ride in the cage frame; its angular acceleration ω_c σ / T ≈ 75 rad/s² at
    // σ = 2 %, T = 20 ms adds < 2 m/s² of frame force: neglected.)
    const double total = static_cast<double>(m.transient_steps_ + (m.n_out_ + 1) * spm +
                                             static_cast<int64_t>(m.taps_.size())) *
                         m.dt_;
    const size_t n = static_cast<size_t>(std::ceil(total / h)) + 2;
    const double a = std::exp(-h / options.cage_slip_correlation_s);
    const double sigma = options.cage_slip_jitter, drive = sigma * std::sqrt(1 - a * a);
    GaussianSource gauss(request.seed ^ 0x9e3779b97f4a7c15ull);
    m.cage_delay_.assign(n, 0.0);
    double eps = sigma * gauss.Next();
    for (size_t k = 1; k < n; ++k) {
      const double next = a * eps + drive * gauss.Next();
      m.cage_delay_[k] = m.cage_delay_[k - 1] + 0.5 * h * (eps + next);
      eps = next;
    }
  }

  // Sensor mount: T(s) = (2ζω s + ω²) / (s² + 2ζω s + ω²), s = K (1 − z⁻¹)/(1 + z⁻¹) with
  // K = ω / tan(ω Δt / 2), so that the digital resonance sits exactly at ω_n.
  if (options.sensor_mount_hz > 0) {
    const double w = kTwoPi * options.sensor_mount_hz;
    if (!(w * m.dt_ < 0.5 * M_PI))
      return Status::InvalidArgument(
          "simulator options: sensor_mount_hz must be below a quarter "
          "of the integration rate");
    const double k = w / std::tan(0.5 * w * m.dt_), c = 2 * options.sensor_mount_damping_ratio * w;
    const double w2 = w * w, d0 = k * k + c * k + w2;
    m.has_mount_ = true;
    m.mount_b_[0] = (c * k + w2) / d0;
    m.mount_b_[1] = 2 * w2 / d0;
    m.mount_b_[2] = (w2 - c * k) / d0;
    m.mount_a_[0] = (2 * w2 - 2 * k * k) / d0;
    m.mount_a_[1] = (k * k - c * k + w2) / d0;
  }
  return Status::Ok();
}

double BearingModel::highest_mode_hz() const {
  return omega2_.empty() ? 0 : std::sqrt(omega2_.back()) / kTwoPi;
}

}  // namespace bdx
