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

// Marks a loop over the balls whose iterations touch only their own ball's entries: GCC
// cannot prove the work arrays apart (they are members) and would otherwise keep it scalar.
#if defined(__GNUC__) && !defined(__clang__)
#define BDX_ACROSS_BALLS _Pragma("GCC ivdep")
#else
#define BDX_ACROSS_BALLS
#endif

// The ring element's Hermite weights at x ∈ [0, 1) along it (eq. 10): its first and second
// node's radial value (h0, h2) and slope, times the element angle (h1, h3, rad).
struct HermiteWeights {
  double h0, h1, h2, h3;
};
inline HermiteWeights Hermite(double x, double element_angle_rad) {
  const double x2 = x * x, x3 = x2 * x;
  return {1 - 3 * x2 + 2 * x3, (x - 2 * x2 + x3) * element_angle_rad, 3 * x2 - 2 * x3,
          (-x2 + x3) * element_angle_rad};
}

// The node after `node` around a ring of `nodes`.
inline int NextNode(int node, int nodes) { return node + 1 == nodes ? 0 : node + 1; }

}  // namespace

void SimulationState::GatherNodeShapes(int ball, int element) {
  const BearingModel& m = model_;
  const size_t nm = static_cast<size_t>(m.n_modes_), i = static_cast<size_t>(ball);
  const int next = NextNode(element, m.n_nodes_);
  const double* a = &m.node_shape_[2 * static_cast<size_t>(element) * nm];
  const double* b = &m.node_shape_[2 * static_cast<size_t>(next) * nm];
  for (size_t k = 0; k < nm; ++k) {
    node_a_[k * stride_ + i] = a[k];
    slope_a_[k * stride_ + i] = a[nm + k];
    node_b_[k * stride_ + i] = b[k];
    slope_b_[k * stride_ + i] = b[nm + k];
  }
  node_element_[i] = element;
}

// The loops below run across the balls in vector lanes: 4 where the CPU has AVX2 (the clone
// is chosen when the program loads), 2 otherwise. Each ball's arithmetic is its own and in
// the same order as a loop ball by ball, and nothing is contracted into FMA
// (-ffp-contract=off, CMakeLists.txt), so every clone gives the same bits; only the sums
// over the balls (shaft and ring forces) stay sequential, in ball order.
__attribute__((target_clones("avx2", "default"))) void SimulationState::Accelerations() {
  const BearingModel& m = model_;
  const SimulatorOptions& o = m.options_;
  const int nm = m.n_modes_, z = m.z_;
  std::fill(fq_.begin(), fq_.end(), 0.0);
  UpdateAngles();
  double* bc = ball_c_.data();
  double* bs = ball_s_.data();
  double* theta = ball_theta_.data();
  double* h0 = h0_.data();
  double* h1 = h1_.data();
  double* h2 = h2_.data();
  double* h3 = h3_.data();
  int* element = element_.data();
  // 1. Each ball's contact direction e_i = (cos θ_i, sin θ_i) by rotating the ball's place in
  // the cage by the cage angle, and the Hermite weights of the ring element under it (eq. 10).
  {
    const double cage = cage_wrapped_, cage_c = cage_.c, cage_s = cage_.s;
    const double ea = m.element_angle_;
    const int last_element = m.n_nodes_ - 1;
    const double* ball_cos = m.ball_cos_.data();
    const double* ball_sin = m.ball_sin_.data();
    const double* ball_angle = m.ball_angle_.data();
    BDX_ACROSS_BALLS
    for (int i = 0; i < z; ++i) {
      bc[i] = cage_c * ball_cos[i] - cage_s * ball_sin[i];
      bs[i] = cage_s * ball_cos[i] + cage_c * ball_sin[i];
      double th = cage + ball_angle[i];
      th -= th >= 2 * M_PI ? 2 * M_PI : 0.0;
      theta[i] = th;
      const double u = th / ea;
      const int e = std::min(static_cast<int>(u), last_element);
      element[i] = e;
      const HermiteWeights hw = Hermite(u - e, ea);
      h0[i] = hw.h0;
      h1[i] = hw.h1;
      h2[i] = hw.h2;
      h3[i] = hw.h3;
    }
  }
  // A ball moves to the next element every few hundred steps.
  for (int i = 0; i < z; ++i)
    if (element[i] != node_element_[i]) GatherNodeShapes(i, element[i]);
  // 2. The ring's radial displacement and velocity under each ball, w = N(θ_i)·q, mode by
  // mode.
  double* w = ring_w_.data();
  double* wv = ring_wv_.data();
  std::fill(w, w + z, 0.0);
  std::fill(wv, wv + z, 0.0);
  for (int k = 0; k < nm; ++k) {
    const size_t row = static_cast<size_t>(k) * stride_;
    const double* na = &node_a_[row];
    const double* na1 = &slope_a_[row];
    const double* nb = &node_b_[row];
    const double* nb1 = &slope_b_[row];
    double* shape = &shape_[row];
    const double qk = q_[k], qvk = qv_[k];
    BDX_ACROSS_BALLS
    for (int i = 0; i < z; ++i) {
      const double sh = h0[i] * na[i] + h1[i] * na1[i] + h2[i] * nb[i] + h3[i] * nb1[i];
      shape[i] = sh;
      w[i] += sh * qk;
      wv[i] += sh * qvk;
    }
  }
  // 3. The contact approaches without the defects, the closing speeds across the contacts
  // and the cage pocket force.
  double* d_in0 = approach_in0_.data();
  double* d_out0 = approach_out0_.data();
  double* closing_in = closing_in_.data();
  double* closing_out = closing_out_.data();
  double* cage_force = cage_force_.data();
  {
    const double* bx = b_.data();
    const double* by = bx + z;
    const double* bvx = bv_.data();
    const double* bvy = bvx + z;
    const double sx = s_[0], sy = s_[1], svx = sv_[0], svy = sv_[1];
    const double gap_in = m.gap_in_, gap_out = m.gap_out_;
    const double k_cage = o.cage_stiffness_n_m, c_cage = o.cage_damping_n_s_m;
    BDX_ACROSS_BALLS
    for (int i = 0; i < z; ++i) {
      const double c = bc[i], s = bs[i];
      const double br = bx[i] * c + by[i] * s, bvr = bvx[i] * c + bvy[i] * s;
      const double bt = -bx[i] * s + by[i] * c, bvt = -bvx[i] * s + bvy[i] * c;
      const double sr = sx * c + sy * s, svr = svx * c + svy * s;
      d_in0[i] = sr - br - gap_in;
      d_out0[i] = br - w[i] - gap_out;
      closing_in[i] = svr - bvr;
      closing_out[i] = bvr - wv[i];
      cage_force[i] = -k_cage * bt - c_cage * bvt;
    }
  }
  // 4. The defects' extra clearance under the balls near them (zero without defects).
  if (!m.defects_.empty()) DefectGaps();
  const double* extra_in = extra_in_.data();
  const double* extra_out = extra_out_.data();
  // 5. Hertz forces while closed (eq. 7–9), with the small contact damping, and the balls'
  // accelerations.
  double* f_in = f_in_.data();
  double* f_out = f_out_.data();
  {
    const double k_in = m.hertz_.inner.stiffness_n_m15, k_out = m.hertz_.outer.stiffness_n_m15;
    const double cc = o.contact_damping_n_s_m;
    const double centrifugal = m.m_b_ * m.omega_c_ * m.omega_c_ * m.pitch_r_;
    const double inv_mb = m.inv_ball_mass_, g = o.gravity_m_s2;
    double* approach_in = approach_.data();
    double* approach_out = approach_in + z;
    double* bax = ba_.data();
    double* bay = bax + z;
    BDX_ACROSS_BALLS
    for (int i = 0; i < z; ++i) {
      const double d_in = d_in0[i] - extra_in[i];
      const double d_out = d_out0[i] - extra_out[i];
      approach_in[i] = d_in;
      approach_out[i] = d_out;
      // √ of the clamped approach, so that an open contact's lane computes no NaN.
      const double root_in = std::sqrt(std::max(d_in, 0.0));
      const double root_out = std::sqrt(std::max(d_out, 0.0));
      // A closed contact only pushes: max(0, Hertz + damping), 0 while open.
      const double raw_in = k_in * d_in * root_in + cc * closing_in[i];
      const double raw_out = k_out * d_out * root_out + cc * closing_out[i];
      const double fi = ((d_in > 0) & (raw_in > 0)) ? raw_in : 0.0;
      const double fo = ((d_out > 0) & (raw_out > 0)) ? raw_out : 0.0;
      f_in[i] = fi;
      f_out[i] = fo;
      const double c = bc[i], s = bs[i], fr = fi - fo + centrifugal, ft = cage_force[i];
      bax[i] = (fr * c - ft * s) * inv_mb;
      bay[i] = (fr * s + ft * c) * inv_mb - g;
    }
  }
  // 6. The sums over the balls, in ball order: the inner contacts push the shaft, the outer
  // ones the ring (N(θ_i)ᵀ F_out,i, eq. 3).
  // Shaft: weight + radial load downward, unbalance rotating with the shaft.
  const double unb = o.unbalance_kg_m * m.omega_ * m.omega_;
  double fs_x = unb * shaft_.c, fs_y = -m.shaft_load_n_ + unb * shaft_.s;
  total_outer_force_ = 0;
  for (int i = 0; i < z; ++i) {
    fs_x -= f_in[i] * bc[i];
    fs_y -= f_in[i] * bs[i];
    if (f_out[i] > 0) {
      for (int k = 0; k < nm; ++k) fq_[k] += f_out[i] * shape_[k * stride_ + i];
      total_outer_force_ += f_out[i];
    }
  }
  // Newmark γ = ½ with the damping implicit on the diagonal: (m + ½Δt c) a = f − c ṽ.
  for (int k = 0; k < nm; ++k)
    qa_[k] = (fq_[k] - m.omega2_[k] * q_[k] - m.modal_c_[k] * qv_[k]) * m.inv_modal_mass_[k];
  const double cs = o.shaft_damping_n_s_m;
  sa_[0] = (fs_x - cs * sv_[0]) * m.inv_shaft_mass_;
  sa_[1] = (fs_y - cs * sv_[1]) * m.inv_shaft_mass_;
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
      defect_cos_(model.defects_.size()),
      defect_sin_(model.defects_.size()),
      defect_angle_(model.defects_.size()),
      approach_(2 * static_cast<size_t>(model.z_)),
      decimator_(&model.decimator_) {
  const size_t z = static_cast<size_t>(model.z_);
  for (std::vector<double>* v :
       {&ball_c_, &ball_s_, &ball_theta_, &h0_, &h1_, &h2_, &h3_, &ring_w_, &ring_wv_,
        &approach_in0_, &approach_out0_, &extra_in_, &extra_out_, &closing_in_, &closing_out_,
        &cage_force_, &f_in_, &f_out_})
    v->assign(z, 0.0);
  element_.assign(z, 0);
  node_element_.assign(z, -1);  // nothing gathered yet
  stride_ = (z + 7) / 8 * 8;
  const size_t modes = static_cast<size_t>(model.n_modes_) * stride_;
  for (std::vector<double>* v : {&node_a_, &slope_a_, &node_b_, &slope_b_, &shape_})
    v->assign(modes, 0.0);
  Reset();
}

void SimulationState::Reset() {
  const BearingModel& m = model_;
  const size_t z = static_cast<size_t>(m.z_);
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
  std::vector<double> load(m.z_), shape(m.n_modes_);
  for (int i = 0; i < m.z_; ++i) {
    const double th = m.cage_angle0_ + m.ball_angle_[i];
    const double c = std::cos(th), s = std::sin(th);
    const double line = s_[0] * c + s_[1] * s - m.gap_in_ - m.gap_out_;
    load[i] = (line > 0 ? m.hertz_.series_n_m15 * std::pow(line, 1.5) : 0) + centrifugal;
  }
  auto shape_at = [&](double th, double* out) {
    double u = th / m.element_angle_;
    u -= std::floor(u / m.n_nodes_) * m.n_nodes_;
    int e = std::min(static_cast<int>(u), m.n_nodes_ - 1);
    const HermiteWeights h = Hermite(u - e, m.element_angle_);
    const double* a = &m.node_shape_[static_cast<size_t>(2 * e) * m.n_modes_];
    const double* b = &m.node_shape_[static_cast<size_t>(2 * NextNode(e, m.n_nodes_)) * m.n_modes_];
    for (int k = 0; k < m.n_modes_; ++k)
      out[k] = h.h0 * a[k] + h.h1 * a[m.n_modes_ + k] + h.h2 * b[k] + h.h3 * b[m.n_modes_ + k];
  };
  for (int i = 0; i < m.z_; ++i) {
    shape_at(m.cage_angle0_ + m.ball_angle_[i], shape.data());
    for (int k = 0; k < m.n_modes_; ++k) q_[k] += load[i] * shape[k] / m.omega2_[k];
  }
  // The ring sagged under the load: move the shaft with it, then seat each ball on the
  // deflected outer race with its Hertz approach.
  shape_at(-M_PI / 2, shape.data());
  double w_bottom = 0;
  for (int k = 0; k < m.n_modes_; ++k) w_bottom += shape[k] * q_[k];
  s_[1] -= w_bottom;
  for (int i = 0; i < m.z_; ++i) {
    const double th = m.cage_angle0_ + m.ball_angle_[i];
    shape_at(th, shape.data());
    double w = 0;
    for (int k = 0; k < m.n_modes_; ++k) w += shape[k] * q_[k];
    const double r = w + m.gap_out_ + std::pow(load[i] / k_out, 2.0 / 3.0);
    b_[i] = r * std::cos(th);
    b_[z + i] = r * std::sin(th);
  }
  Accelerations();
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
    const double d_in = inner_approach_m(i), d_out = outer_approach_m(i);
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
    const size_t ix = static_cast<size_t>(i), iy = ix + static_cast<size_t>(m.z_);  // x, y
    const double th = cage + m.ball_angle_[i];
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
  if (&state->model_ != &model)
    return Status::InvalidArgument("simulation state was made for another model");
  const std::vector<double>& taps = model.antialias_taps();
  const int64_t len = static_cast<int64_t>(taps.size());
  const int64_t half = len / 2;
  const int64_t n_out = model.num_output_samples();
  const int64_t spm = model.steps_per_sample();
  const int64_t first = model.transient_steps();  // output k sits at step first + k·spm
  // The anti-alias filter, fed from the first step output 0 needs (decimator.h).
  DecimatorStream& stream = state->decimator_;
  stream.Reset();
  const int64_t start0 = first + half - (len - 1);
  int64_t k = 0;
  accel_g->assign(n_out, 0.0);
  state->Reset();
  auto feed = [&](int64_t n, double x) {
    double y = 0;
    if (n >= start0 && stream.Feed(x, &y) && k < n_out) (*accel_g)[k++] = y;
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
  feed(0, mount(state->SensorAccelerationG()));
  const int64_t last = first + (n_out - 1) * spm + half;  // the last output's last tap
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
    feed(n, x);
  }
  // The background: white, or coloured by the healthy record's AR model (background.h).
  const SimulationRequest& r = model.request();
  return AddArBackground(r.noise_ar, r.noise_g_rms, r.seed, accel_g);
}

}  // namespace bdx
