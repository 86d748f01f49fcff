#include "engine/sim/bearing_model.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/sim/background.h"
#include "engine/sim/decimator.h"
#include "engine/sim/load_distribution.h"

namespace bdx {
namespace {

constexpr double kStandardGravity = 9.80665;  // m/s² per g, for the output unit
constexpr double kTwoPi = 2 * M_PI;

// Extra clearance under a contact at distance x (m, along the rolling surface) from the
// centre of a pit of half width a and depth h; rx is the contact's effective radius in the
// rolling direction.
inline double PitGap(DefectProfile profile, double x, double a, double h, double rx) {
  const double e = a - std::abs(x);  // distance to the nearer edge
  if (e <= 0) return 0;
  if (profile == DefectProfile::kInstantaneous) return h;
  return std::min(h, e * e / (2 * rx));
}

}  // namespace

Status BearingModel::Create(const SimulationRequest& request, const SimulatorOptions& options,
                            BearingModel* out) {
  std::string err;
  if (!request.IsValid(&err)) return Status::InvalidArgument("simulation request: " + err);
  if (!options.IsValid(&err)) return Status::InvalidArgument("simulator options: " + err);
  BearingModel& m = *out;
  m = BearingModel();
  m.request_ = request;
  m.options_ = options;
  const BearingGeometry& g = request.bearing;
  BDX_RETURN_IF_ERROR(ComputeHertzStiffness(g, options.inner_conformity, options.outer_conformity,
                                            options.youngs_modulus_pa, options.poisson_ratio,
                                            &m.hertz_));
  m.z_ = g.num_balls;
  m.ball_d_ = g.ball_diameter_mm * 1e-3;
  m.pitch_r_ = 0.5 * g.pitch_diameter_mm * 1e-3;
  m.inner_race_r_ = m.pitch_r_ - 0.5 * m.ball_d_;
  m.outer_race_r_ = m.pitch_r_ + 0.5 * m.ball_d_;
  const double housing_r = options.housing_outer_radius_mm * 1e-3;
  if (!(housing_r > m.outer_race_r_ + 1e-4))
    return Status::InvalidArgument(
        "simulator options: housing_outer_radius_mm must exceed the outer raceway radius (" +
        std::to_string(m.outer_race_r_ * 1e3) + " mm) by 0.1 mm");
  m.gap_in_ = m.gap_out_ = 0.25 * options.diametral_clearance_um * 1e-6;
  m.m_s_ = options.shaft_mass_kg;
  m.m_b_ = options.ball_mass_kg > 0
               ? options.ball_mass_kg
               : options.density_kg_m3 * M_PI / 6 * m.ball_d_ * m.ball_d_ * m.ball_d_;
  m.shaft_load_n_ = m.m_s_ * options.gravity_m_s2 + request.radial_load_n;

  // Kinematics (formulas.md): cage ω_c = ω/2 (1 − γ); ball spin relative to the cage 2π BSF.
  const FaultFrequencies ff = ComputeFaultFrequencies(g, request.shaft_speed_rpm);
  m.omega_ = kTwoPi * ff.shaft_hz;
  m.omega_c_ = kTwoPi * ff.ftf_hz;
  m.omega_spin_ = kTwoPi * ff.bsf_hz;
  const double load_centre = -M_PI / 2;
  m.cage_angle0_ = load_centre + options.cage_initial_angle_deg * M_PI / 180;
  m.sensor_angle_ = load_centre + options.sensor_angle_deg * M_PI / 180;
  for (int i = 0; i < m.z_; ++i) {
    m.ball_cos_.push_back(std::cos(kTwoPi * i / m.z_));
    m.ball_sin_.push_back(std::sin(kTwoPi * i / m.z_));
  }

  // Defects. Passage time of the contact over the pit bounds the step.
  double dt_max = options.max_step_s;
  for (const DefectSpec& d : request.defects) {
    Defect md;
    md.location = d.location;
    md.half_width_m = 0.5 * d.width_mm * 1e-3;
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
    m.defects_.push_back(md);
    // Largest extra clearance the pit can open (the smaller R_x: the deeper drop).
    const double rx = std::min(m.hertz_.inner.rx_m, m.hertz_.outer.rx_m);
    const double drop = options.defect_profile == DefectProfile::kInstantaneous
                            ? md.depth_m
                            : std::min(md.depth_m, md.half_width_m * md.half_width_m / (2 * rx));
    if (drop >= options.defect_resolution_min_drop_um * 1e-6)
      dt_max = std::min(dt_max, 2 * md.half_width_m / speed / options.defect_steps);
  }

  // Ring: assemble, support, reduce.
  RingSection sec;
  sec.thickness_m = housing_r - m.outer_race_r_;
  sec.mean_radius_m = 0.5 * (housing_r + m.outer_race_r_);
  sec.width_m = options.housing_width_mm * 1e-3;
  sec.youngs_modulus_pa = options.youngs_modulus_pa;
  sec.density_kg_m3 = options.density_kg_m3;
  RingMesh mesh(sec, options.ring_elements);
  m.ring_mass_ = mesh.mass_kg();
  Eigen::MatrixXd mass, stiff;
  mesh.Assemble(&mass, &stiff);
  std::vector<int> held;
  for (int j = 0; j < mesh.num_nodes(); ++j) {
    const double th = j * mesh.element_angle_rad();
    if (std::cos(th - load_centre) >= std::cos(0.5 * options.support_arc_deg * M_PI / 180) - 1e-12)
      held.push_back(j);
  }
  if (held.empty()) held.push_back(mesh.num_nodes() * 3 / 4);  // the 6:00 node
  for (int j : held) {
    stiff(mesh.Dof(j, RingMesh::kRadial), mesh.Dof(j, RingMesh::kRadial)) +=
        options.support_radial_stiffness_n_m / held.size();
    stiff(mesh.Dof(j, RingMesh::kTangential), mesh.Dof(j, RingMesh::kTangential)) +=
        options.support_tangential_stiffness_n_m / held.size();
  }
  const double cutoff_hz = std::max(
      options.mode_cutoff_hz, options.mode_cutoff_nyquist_factor * 0.5 * request.sample_rate_hz);
  RingModes modes;
  BDX_RETURN_IF_ERROR(ComputeRingModes(mass, stiff, kTwoPi * cutoff_hz, &modes));
  m.n_modes_ = static_cast<int>(modes.omega_rad_s.size());
  if (m.n_modes_ == 0) return Status::InvalidArgument("no ring mode below mode_cutoff_hz");
  m.n_nodes_ = mesh.num_nodes();
  m.element_angle_ = mesh.element_angle_rad();
  for (int k = 0; k < m.n_modes_; ++k) {
    const double w = modes.omega_rad_s(k);
    m.omega2_.push_back(w * w);
    m.modal_c_.push_back(options.rayleigh_alpha_1_s + options.rayleigh_beta_s * w * w);
  }
  m.node_shape_.assign(static_cast<size_t>(m.n_nodes_) * 2 * m.n_modes_, 0);
  for (int j = 0; j < m.n_nodes_; ++j) {
    for (int k = 0; k < m.n_modes_; ++k) {
      const double w = modes.shapes(mesh.Dof(j, RingMesh::kRadial), k);
      const double v = modes.shapes(mesh.Dof(j, RingMesh::kTangential), k);
      const double psi = modes.shapes(mesh.Dof(j, RingMesh::kRotation), k);
      m.node_shape_[(2 * j) * m.n_modes_ + k] = w;
      m.node_shape_[(2 * j + 1) * m.n_modes_ + k] = sec.mean_radius_m * psi + v;  // dw/dθ
    }
  }
  const RingRadialShape sensor = mesh.RadialShape(m.sensor_angle_);
  m.sensor_shape_.assign(m.n_modes_, 0);
  for (int k = 0; k < m.n_modes_; ++k)
    for (int i = 0; i < 6; ++i)
      m.sensor_shape_[k] += sensor.weight[i] * modes.shapes(sensor.dof[i], k);

  // Static equilibrium with rigid rings, series contact (massless balls).
  StaticBearing sb;
  sb.num_balls = m.z_;
  sb.stiffness_n_m15 = m.hertz_.series_n_m15;
  sb.diametral_clearance_m = options.diametral_clearance_um * 1e-6;
  sb.ball0_angle_rad = options.cage_initial_angle_deg * M_PI / 180;
  double q_max = 0;
  if (m.shaft_load_n_ > 0) {
    StaticSolution st;
    BDX_RETURN_IF_ERROR(SolveStaticLoadDistribution(sb, m.shaft_load_n_, &st));
    // Along the load = −y; across (ψ = +90°) = +x.
    m.shaft0_x_ = st.shaft_across_load_m;
    m.shaft0_y_ = -st.shaft_along_load_m;
    q_max = *std::max_element(st.ball_load_n.begin(), st.ball_load_n.end());
  }
  // Fastest oscillation: highest retained mode, or a ball between its two Hertz contacts
  // (linearised at twice the static peak load, the margin for impacts).
  const double q_ref = std::max(2 * q_max, 1.0);
  auto k_lin = [q_ref](double k) { return 1.5 * k * std::pow(q_ref / k, 1.0 / 3.0); };
  const double omega_ball = std::sqrt(
      (k_lin(m.hertz_.inner.stiffness_n_m15) + k_lin(m.hertz_.outer.stiffness_n_m15)) / m.m_b_);
  const double omega_top = std::max(omega_ball, modes.omega_rad_s(m.n_modes_ - 1));
  dt_max = std::min(dt_max, kTwoPi / omega_top / options.mode_steps);

  // Step: an integer number per output sample.
  const double fs = request.sample_rate_hz;
  m.steps_per_sample_ = std::max(1, static_cast<int>(std::ceil(1.0 / (fs * dt_max) - 1e-9)));
  m.dt_ = 1.0 / (fs * m.steps_per_sample_);
  DecimatorDesign dd;
  dd.factor = m.steps_per_sample_;
  dd.pass_fraction = options.antialias_pass_fraction;
  dd.stop_fraction = options.antialias_stop_fraction;
  dd.attenuation_db = options.antialias_attenuation_db;
  BDX_RETURN_IF_ERROR(DesignDecimationFilter(dd, &m.taps_));
  const int64_t half = static_cast<int64_t>(m.taps_.size() / 2);
  const int64_t spm = m.steps_per_sample_;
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

SimulationState::SimulationState(const BearingModel& model)
    : model_(model),
      q_(model.n_modes_),
      qv_(model.n_modes_),
      qa_(model.n_modes_),
      fq_(model.n_modes_),
      b_(2 * static_cast<size_t>(model.z_)),
      bv_(2 * static_cast<size_t>(model.z_)),
      ba_(2 * static_cast<size_t>(model.z_)),
      shape_(model.n_modes_),
      defect_cos_(model.defects_.size()),
      defect_sin_(model.defects_.size()),
      approach_(2 * static_cast<size_t>(model.z_)) {
  size_t ring = 1;
  while (ring < model.taps_.size()) ring <<= 1;
  history_.assign(2 * ring, 0.0);
  Reset();
}

void SimulationState::Reset() {
  const BearingModel& m = model_;
  step_ = 0;
  std::fill(q_.begin(), q_.end(), 0.0);
  std::fill(qv_.begin(), qv_.end(), 0.0);
  std::fill(bv_.begin(), bv_.end(), 0.0);
  s_[0] = m.shaft0_x_;
  s_[1] = m.shaft0_y_;
  sv_[0] = sv_[1] = 0;
  const double k_out = m.hertz_.outer.stiffness_n_m15;
  const double centrifugal = m.m_b_ * m.omega_c_ * m.omega_c_ * m.pitch_r_;
  // Ball loads of the rigid-ring equilibrium, then the ring's static deflection under them.
  std::vector<double> load(m.z_), ring_w(m.z_, 0.0);
  for (int i = 0; i < m.z_; ++i) {
    const double th = m.cage_angle0_ + 2 * M_PI * i / m.z_;
    const double c = std::cos(th), s = std::sin(th);
    const double line = s_[0] * c + s_[1] * s - m.gap_in_ - m.gap_out_;
    load[i] = (line > 0 ? m.hertz_.series_n_m15 * std::pow(line, 1.5) : 0) + centrifugal;
  }
  auto shape_at = [&](double th, double* out) {
    double u = th / m.element_angle_;
    u -= std::floor(u / m.n_nodes_) * m.n_nodes_;
    int e = std::min(static_cast<int>(u), m.n_nodes_ - 1);
    const double x = u - e, x2 = x * x, x3 = x2 * x;
    const double h0 = 1 - 3 * x2 + 2 * x3, h1 = (x - 2 * x2 + x3) * m.element_angle_;
    const double h2 = 3 * x2 - 2 * x3, h3 = (-x2 + x3) * m.element_angle_;
    const double* a = &m.node_shape_[static_cast<size_t>(2 * e) * m.n_modes_];
    const double* b = &m.node_shape_[static_cast<size_t>(2 * ((e + 1) % m.n_nodes_)) * m.n_modes_];
    for (int k = 0; k < m.n_modes_; ++k)
      out[k] = h0 * a[k] + h1 * a[m.n_modes_ + k] + h2 * b[k] + h3 * b[m.n_modes_ + k];
  };
  for (int i = 0; i < m.z_; ++i) {
    shape_at(m.cage_angle0_ + 2 * M_PI * i / m.z_, shape_.data());
    for (int k = 0; k < m.n_modes_; ++k) q_[k] += load[i] * shape_[k] / m.omega2_[k];
  }
  // The ring sagged under the load: move the shaft with it, then seat each ball on the
  // deflected outer race with its Hertz approach.
  shape_at(-M_PI / 2, shape_.data());
  double w_bottom = 0;
  for (int k = 0; k < m.n_modes_; ++k) w_bottom += shape_[k] * q_[k];
  s_[1] -= w_bottom;
  for (int i = 0; i < m.z_; ++i) {
    const size_t ix = 2 * static_cast<size_t>(i), iy = ix + 1;  // ball i's x, y slots
    const double th = m.cage_angle0_ + 2 * M_PI * i / m.z_;
    shape_at(th, shape_.data());
    double w = 0;
    for (int k = 0; k < m.n_modes_; ++k) w += shape_[k] * q_[k];
    ring_w[i] = w;
    const double r = w + m.gap_out_ + std::pow(load[i] / k_out, 2.0 / 3.0);
    b_[ix] = r * std::cos(th);
    b_[iy] = r * std::sin(th);
  }
  Accelerations();
}

void SimulationState::UpdateDefectAngles() {
  const BearingModel& m = model_;
  const double t = time_s();
  for (size_t k = 0; k < m.defects_.size(); ++k) {
    const BearingModel::Defect& d = m.defects_[k];
    // Outer pits stand still, inner pits turn with the shaft; ball pits are tracked by
    // their spin phase instead (ball 0 only).
    const double angle =
        d.location == Location::kInnerRace ? d.angle_rad + m.omega_ * t : d.angle_rad;
    defect_cos_[k] = std::cos(angle);
    defect_sin_[k] = std::sin(angle);
  }
}

void SimulationState::ExtraGaps(int ball, double theta, double c, double s, double* extra_in,
                                double* extra_out) const {
  const BearingModel& m = model_;
  for (size_t k = 0; k < m.defects_.size(); ++k) {
    const BearingModel::Defect& d = m.defects_[k];
    switch (d.location) {
      case Location::kOuterRace:
      case Location::kInnerRace: {
        // cos(θ − θ_pit) from the cached trig: the exact angle is needed only near the pit.
        if (c * defect_cos_[k] + s * defect_sin_[k] < d.cos_reach) break;
        const double pit = std::atan2(defect_sin_[k], defect_cos_[k]);
        const bool outer = d.location == Location::kOuterRace;
        const double x =
            (outer ? m.outer_race_r_ : m.inner_race_r_) * std::remainder(theta - pit, 2 * M_PI);
        const double gap = PitGap(m.options_.defect_profile, x, d.half_width_m, d.depth_m,
                                  outer ? m.hertz_.outer.rx_m : m.hertz_.inner.rx_m);
        (outer ? *extra_out : *extra_in) += gap;
        break;
      }
      case Location::kBall: {
        if (ball != 0) break;  // the defective ball is ball 0
        const double spin =
            std::remainder(d.angle_rad + m.omega_spin_ * m.CageTime(time_s()), 2 * M_PI);
        const double rb = 0.5 * m.ball_d_;
        // Facing the outer race at spin 0, the inner race half a turn later: 2 × BSF.
        *extra_out += PitGap(m.options_.defect_profile, rb * spin, d.half_width_m, d.depth_m,
                             m.hertz_.outer.rx_m);
        const double back = std::remainder(spin - M_PI, 2 * M_PI);
        *extra_in += PitGap(m.options_.defect_profile, rb * back, d.half_width_m, d.depth_m,
                            m.hertz_.inner.rx_m);
        break;
      }
      default:
        break;
    }
  }
}

void SimulationState::Accelerations() {
  const BearingModel& m = model_;
  const SimulatorOptions& o = m.options_;
  const int nm = m.n_modes_;
  const double t = time_s();
  std::fill(fq_.begin(), fq_.end(), 0.0);
  // Shaft: weight + radial load downward, unbalance rotating with the shaft.
  const double unb = o.unbalance_kg_m * m.omega_ * m.omega_;
  double fs_x = unb * std::cos(m.omega_ * t),
         fs_y = -m.shaft_load_n_ + unb * std::sin(m.omega_ * t);
  const double k_in = m.hertz_.inner.stiffness_n_m15, k_out = m.hertz_.outer.stiffness_n_m15;
  const double cc = o.contact_damping_n_s_m;
  const double centrifugal = m.m_b_ * m.omega_c_ * m.omega_c_ * m.pitch_r_;
  const double cage = std::remainder(m.cage_angle0_ + m.omega_c_ * m.CageTime(t), 2 * M_PI);
  const double cage_c = std::cos(cage), cage_s = std::sin(cage);
  const bool any_defect = !m.defects_.empty();
  if (any_defect) UpdateDefectAngles();
  total_outer_force_ = 0;
  for (int i = 0; i < m.z_; ++i) {
    const size_t ix = 2 * static_cast<size_t>(i), iy = ix + 1;  // ball i's x, y slots
    const double c = cage_c * m.ball_cos_[i] - cage_s * m.ball_sin_[i];
    const double s = cage_s * m.ball_cos_[i] + cage_c * m.ball_sin_[i];
    double theta = cage + 2 * M_PI * i / m.z_;
    if (theta < 0) theta += 2 * M_PI;
    if (theta >= 2 * M_PI) theta -= 2 * M_PI;
    // Ring radial shape at the contact (Hermite in the element, eq. 10).
    double u = theta / m.element_angle_;
    int e = static_cast<int>(u);
    if (e >= m.n_nodes_) e = m.n_nodes_ - 1;
    const double x = u - e, x2 = x * x, x3 = x2 * x;
    const double h0 = 1 - 3 * x2 + 2 * x3, h1 = (x - 2 * x2 + x3) * m.element_angle_;
    const double h2 = 3 * x2 - 2 * x3, h3 = (-x2 + x3) * m.element_angle_;
    const double* na = &m.node_shape_[static_cast<size_t>(2 * e) * nm];
    const double* nb = &m.node_shape_[static_cast<size_t>(2 * ((e + 1) % m.n_nodes_)) * nm];
    double w = 0, wv = 0;
    for (int k = 0; k < nm; ++k) {
      const double sh = h0 * na[k] + h1 * na[nm + k] + h2 * nb[k] + h3 * nb[nm + k];
      shape_[k] = sh;
      w += sh * q_[k];
      wv += sh * qv_[k];
    }
    const double bx = b_[ix], by = b_[iy];
    const double bvx = bv_[ix], bvy = bv_[iy];
    const double br = bx * c + by * s, bvr = bvx * c + bvy * s;
    const double bt = -bx * s + by * c, bvt = -bvx * s + bvy * c;
    const double sr = s_[0] * c + s_[1] * s, svr = sv_[0] * c + sv_[1] * s;
    double extra_in = 0, extra_out = 0;
    if (any_defect) ExtraGaps(i, theta, c, s, &extra_in, &extra_out);
    const double d_in = sr - br - m.gap_in_ - extra_in;
    const double d_out = br - w - m.gap_out_ - extra_out;
    approach_[ix] = d_in;
    approach_[iy] = d_out;
    double f_in = 0, f_out = 0;
    if (d_in > 0) f_in = std::max(0.0, k_in * d_in * std::sqrt(d_in) + cc * (svr - bvr));
    if (d_out > 0) f_out = std::max(0.0, k_out * d_out * std::sqrt(d_out) + cc * (bvr - wv));
    fs_x -= f_in * c;
    fs_y -= f_in * s;
    const double fr = f_in - f_out + centrifugal;
    const double ft = -o.cage_stiffness_n_m * bt - o.cage_damping_n_s_m * bvt;
    ba_[ix] = (fr * c - ft * s) / m.m_b_;
    ba_[iy] = (fr * s + ft * c) / m.m_b_ - o.gravity_m_s2;
    if (f_out > 0) {
      for (int k = 0; k < nm; ++k) fq_[k] += f_out * shape_[k];
      total_outer_force_ += f_out;
    }
  }
  // Newmark γ = ½ with the damping implicit on the diagonal: (m + ½Δt c) a = f − c ṽ.
  const double half_dt = 0.5 * m.dt_;
  for (int k = 0; k < nm; ++k)
    qa_[k] =
        (fq_[k] - m.omega2_[k] * q_[k] - m.modal_c_[k] * qv_[k]) / (1 + half_dt * m.modal_c_[k]);
  const double cs = o.shaft_damping_n_s_m;
  sa_[0] = (fs_x - cs * sv_[0]) / (m.m_s_ + half_dt * cs);
  sa_[1] = (fs_y - cs * sv_[1]) / (m.m_s_ + half_dt * cs);
}

void SimulationState::Step() {
  const double dt = model_.dt_, h = 0.5 * dt, hh = 0.5 * dt * dt;
  const int nm = model_.n_modes_;
  // Predictor: u_{n+1} = u + Δt v + ½Δt² a (β = 0); ṽ = v + ½Δt a.
  for (int k = 0; k < nm; ++k) {
    q_[k] += dt * qv_[k] + hh * qa_[k];
    qv_[k] += h * qa_[k];
  }
  for (int k = 0; k < 2; ++k) {
    s_[k] += dt * sv_[k] + hh * sa_[k];
    sv_[k] += h * sa_[k];
  }
  for (size_t k = 0; k < b_.size(); ++k) {
    b_[k] += dt * bv_[k] + hh * ba_[k];
    bv_[k] += h * ba_[k];
  }
  ++step_;
  Accelerations();
  // Corrector: v_{n+1} = ṽ + ½Δt a_{n+1}.
  for (int k = 0; k < nm; ++k) qv_[k] += h * qa_[k];
  for (int k = 0; k < 2; ++k) sv_[k] += h * sa_[k];
  for (size_t k = 0; k < b_.size(); ++k) bv_[k] += h * ba_[k];
}

double SimulationState::SensorAccelerationG() const {
  double a = 0;
  for (int k = 0; k < model_.n_modes_; ++k) a += model_.sensor_shape_[k] * qa_[k];
  return a / kStandardGravity;
}

double SimulationState::ContactEnergyJ() const {
  const BearingModel& m = model_;
  double e = 0;
  for (int i = 0; i < m.z_; ++i) {
    const size_t ix = 2 * static_cast<size_t>(i), iy = ix + 1;  // ball i's x, y slots
    const double d_in = approach_[ix], d_out = approach_[iy];
    if (d_in > 0) e += 0.4 * m.hertz_.inner.stiffness_n_m15 * d_in * d_in * std::sqrt(d_in);
    if (d_out > 0) e += 0.4 * m.hertz_.outer.stiffness_n_m15 * d_out * d_out * std::sqrt(d_out);
  }
  return e;
}

double SimulationState::MechanicalEnergyJ() const {
  const BearingModel& m = model_;
  const SimulatorOptions& o = m.options_;
  double e = ContactEnergyJ();
  for (int k = 0; k < m.n_modes_; ++k) e += 0.5 * (qv_[k] * qv_[k] + m.omega2_[k] * q_[k] * q_[k]);
  e += 0.5 * m.m_s_ * (sv_[0] * sv_[0] + sv_[1] * sv_[1]) + m.shaft_load_n_ * s_[1];
  const double centrifugal = m.m_b_ * m.omega_c_ * m.omega_c_ * m.pitch_r_;
  const double cage = m.cage_angle0_ + m.omega_c_ * m.CageTime(time_s());
  for (int i = 0; i < m.z_; ++i) {
    const size_t ix = 2 * static_cast<size_t>(i), iy = ix + 1;  // ball i's x, y slots
    const double th = cage + 2 * M_PI * i / m.z_;
    const double c = std::cos(th), s = std::sin(th);
    const double bx = b_[ix], by = b_[iy];
    const double br = bx * c + by * s, bt = -bx * s + by * c;
    e += 0.5 * m.m_b_ * (bv_[ix] * bv_[ix] + bv_[iy] * bv_[iy]);
    e += 0.5 * o.cage_stiffness_n_m * bt * bt + m.m_b_ * o.gravity_m_s2 * by - centrifugal * br;
  }
  return e;
}

Status RunSimulation(const BearingModel& model, SimulationState* state,
                     std::vector<double>* accel_g) {
  const std::vector<double>& taps = model.antialias_taps();
  const int64_t len = static_cast<int64_t>(taps.size());
  const int64_t half = len / 2;
  // Each sample is written twice (at i and i + ring) so the last `len` samples are always
  // contiguous for the convolution.
  std::vector<double>& history = state->history_;
  const int64_t ring = static_cast<int64_t>(history.size() / 2);
  if (ring < len || &state->model_ != &model)
    return Status::InvalidArgument("simulation state was made for another model");
  const int64_t mask = ring - 1;
  const int64_t n_out = model.num_output_samples();
  const int64_t spm = model.steps_per_sample();
  const int64_t first = model.transient_steps();  // output k sits at step first + k·spm
  accel_g->assign(n_out, 0.0);
  state->Reset();
  auto push = [&](int64_t n, double x) {
    history[n & mask] = x;
    history[(n & mask) + ring] = x;
  };
  // The sensor mount (identity when rigid), from rest: the state starts in equilibrium.
  double mx1 = 0, mx2 = 0, my1 = 0, my2 = 0;
  auto mount = [&](double x) {
    if (!model.has_mount_) return x;
    const double y = model.mount_b_[0] * x + model.mount_b_[1] * mx1 + model.mount_b_[2] * mx2 -
                     model.mount_a_[0] * my1 - model.mount_a_[1] * my2;
    mx2 = mx1, mx1 = x, my2 = my1, my1 = y;
    return y;
  };
  push(0, mount(state->SensorAccelerationG()));
  const int64_t last = first + (n_out - 1) * spm + half;
  int64_t k = 0;
  const std::function<bool()>& cancelled = model.request().cancelled;
  for (int64_t n = 1; n <= last; ++n) {
    // A row of a long record takes seconds: a cancel must not wait for its end.
    if ((n & 511) == 0 && cancelled && cancelled()) {
      return Status::Cancelled("simulation cancelled at t = " + std::to_string(state->time_s()) +
                               " s");
    }
    state->Step();
    const double x = mount(state->SensorAccelerationG());
    if (!std::isfinite(x))
      return Status::Internal("simulation diverged at t = " + std::to_string(state->time_s()) +
                              " s");
    push(n, x);
    const int64_t centre = n - half;
    if (centre >= first && (centre - first) % spm == 0) {
      const double* h = &history[(n - len + 1) & mask];
      double y = 0;
      for (int64_t j = 0; j < len; ++j) y += taps[j] * h[j];
      (*accel_g)[k++] = y;
    }
  }
  // The background: white, or coloured by the healthy record's AR model (background.h).
  const SimulationRequest& r = model.request();
  return AddArBackground(r.noise_ar, r.noise_g_rms, r.seed, accel_g);
}

}  // namespace bdx
