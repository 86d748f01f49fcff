// The integrator (Newmark β = 0, γ = ½) and the sampled output of SimulationState
// (bearing_model.h).
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "engine/sim/background.h"
#include "engine/sim/bearing_model.h"

namespace bdx {
namespace {

constexpr double kStandardGravity = 9.80665;  // m/s² per g, for the output unit

}  // namespace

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
      defect_angle_(model.defects_.size()),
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

void SimulationState::Accelerations() {
  const BearingModel& m = model_;
  const SimulatorOptions& o = m.options_;
  const int nm = m.n_modes_;
  std::fill(fq_.begin(), fq_.end(), 0.0);
  UpdateAngles();
  // Shaft: weight + radial load downward, unbalance rotating with the shaft.
  const double unb = o.unbalance_kg_m * m.omega_ * m.omega_;
  double fs_x = unb * shaft_.c, fs_y = -m.shaft_load_n_ + unb * shaft_.s;
  const double k_in = m.hertz_.inner.stiffness_n_m15, k_out = m.hertz_.outer.stiffness_n_m15;
  const double cc = o.contact_damping_n_s_m;
  const double centrifugal = m.m_b_ * m.omega_c_ * m.omega_c_ * m.pitch_r_;
  const double cage = cage_wrapped_;
  const double cage_c = cage_.c, cage_s = cage_.s;
  const bool any_defect = !m.defects_.empty();
  const double inv_mb = m.inv_ball_mass_;
  total_outer_force_ = 0;
  for (int i = 0; i < m.z_; ++i) {
    const size_t ix = 2 * static_cast<size_t>(i), iy = ix + 1;  // ball i's x, y slots
    const double c = cage_c * m.ball_cos_[i] - cage_s * m.ball_sin_[i];
    const double s = cage_s * m.ball_cos_[i] + cage_c * m.ball_sin_[i];
    double theta = cage + 2 * M_PI * i / m.z_;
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
    const double d_in0 = sr - br - m.gap_in_, d_out0 = br - w - m.gap_out_;
    if (any_defect) ExtraGaps(i, theta, c, s, d_in0, d_out0, &extra_in, &extra_out);
    const double d_in = d_in0 - extra_in;
    const double d_out = d_out0 - extra_out;
    approach_[ix] = d_in;
    approach_[iy] = d_out;
    double f_in = 0, f_out = 0;
    if (d_in > 0) f_in = std::max(0.0, k_in * d_in * std::sqrt(d_in) + cc * (svr - bvr));
    if (d_out > 0) f_out = std::max(0.0, k_out * d_out * std::sqrt(d_out) + cc * (bvr - wv));
    fs_x -= f_in * c;
    fs_y -= f_in * s;
    const double fr = f_in - f_out + centrifugal;
    const double ft = -o.cage_stiffness_n_m * bt - o.cage_damping_n_s_m * bvt;
    ba_[ix] = (fr * c - ft * s) * inv_mb;
    ba_[iy] = (fr * s + ft * c) * inv_mb - o.gravity_m_s2;
    if (f_out > 0) {
      for (int k = 0; k < nm; ++k) fq_[k] += f_out * shape_[k];
      total_outer_force_ += f_out;
    }
  }
  // Newmark γ = ½ with the damping implicit on the diagonal: (m + ½Δt c) a = f − c ṽ.
  for (int k = 0; k < nm; ++k)
    qa_[k] = (fq_[k] - m.omega2_[k] * q_[k] - m.modal_c_[k] * qv_[k]) * m.inv_modal_mass_[k];
  const double cs = o.shaft_damping_n_s_m;
  sa_[0] = (fs_x - cs * sv_[0]) * m.inv_shaft_mass_;
  sa_[1] = (fs_y - cs * sv_[1]) * m.inv_shaft_mass_;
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
  int64_t due = first + half;  // the step of the next output
  while (due < 1) due += spm;  // (the loop starts at step 1)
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
    // Output k is centred on step first + k·spm, i.e. due at n = first + k·spm + half.
    if (n == due) {
      due += spm;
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
