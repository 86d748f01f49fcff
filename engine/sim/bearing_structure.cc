#include "engine/sim/bearing_structure.h"

#include <cmath>
#include <string>

#include "engine/sim/axial_preload.h"
#include "engine/sim/ring_fe.h"

namespace bdx {
namespace {

constexpr double kTwoPi = 2 * M_PI;

}  // namespace

int BearingStructure::NumModesUpTo(double max_omega_rad_s) const {
  int keep = 0;
  for (double w : omega_) {
    if (max_omega_rad_s > 0 && w > max_omega_rad_s) break;
    ++keep;
  }
  return keep;
}

Status BearingStructure::Create(const BearingGeometry& bearing, const SimulatorOptions& options,
                                std::shared_ptr<const BearingStructure>* out) {
  std::string err;
  if (!bearing.IsValid(&err)) return Status::InvalidArgument("bearing." + err);
  if (bearing.contact_angle_rad != 0)
    return Status::InvalidArgument(
        "bearing.contact_angle_rad must be 0 (radial deep-groove model)");
  if (!options.IsValid(&err)) return Status::InvalidArgument("simulator options: " + err);
  auto built = std::make_shared<BearingStructure>();
  BearingStructure& m = *built;
  m.bearing_ = bearing;
  m.options_ = options;
  const BearingGeometry& g = bearing;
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
  // The operating clearance, or with an axial preload its planar equivalent (an interference).
  m.clearance_m_ = options.diametral_clearance_um * 1e-6;
  if (options.axial_preload_n > 0) {
    AxialPreloadContact preload;
    const double groove_distance_m =
        (options.inner_conformity + options.outer_conformity - 1) * m.ball_d_;
    BDX_RETURN_IF_ERROR(SolveAxialPreload(m.z_, m.hertz_.series_n_m15, groove_distance_m,
                                          m.clearance_m_, options.axial_preload_n, &preload));
    m.clearance_m_ = preload.equivalent_clearance_m;
  }
  m.gap_in_ = m.gap_out_ = 0.25 * m.clearance_m_;
  m.m_s_ = options.shaft_mass_kg;
  m.m_b_ = options.ball_mass_kg > 0
               ? options.ball_mass_kg
               : options.density_kg_m3 * M_PI / 6 * m.ball_d_ * m.ball_d_ * m.ball_d_;
  const double load_centre = -M_PI / 2;
  m.cage_angle0_ = load_centre + options.cage_initial_angle_deg * M_PI / 180;
  m.sensor_angle_ = load_centre + options.sensor_angle_deg * M_PI / 180;
  for (int i = 0; i < m.z_; ++i) {
    m.ball_cos_.push_back(std::cos(kTwoPi * i / m.z_));
    m.ball_sin_.push_back(std::sin(kTwoPi * i / m.z_));
  }

  // Ring: assemble, support, reduce (every mode; a condition keeps those below its cutoff).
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
  RingModes modes;
  BDX_RETURN_IF_ERROR(ComputeRingModes(mass, stiff, /*max_omega_rad_s=*/0, &modes));
  const int n_modes = static_cast<int>(modes.omega_rad_s.size());
  m.n_nodes_ = mesh.num_nodes();
  m.element_angle_ = mesh.element_angle_rad();
  m.omega_.assign(modes.omega_rad_s.data(), modes.omega_rad_s.data() + n_modes);
  m.node_shape_.assign(static_cast<size_t>(m.n_nodes_) * 2 * n_modes, 0);
  for (int j = 0; j < m.n_nodes_; ++j) {
    for (int k = 0; k < n_modes; ++k) {
      const double w = modes.shapes(mesh.Dof(j, RingMesh::kRadial), k);
      const double v = modes.shapes(mesh.Dof(j, RingMesh::kTangential), k);
      const double psi = modes.shapes(mesh.Dof(j, RingMesh::kRotation), k);
      m.node_shape_[(2 * j) * n_modes + k] = w;
      m.node_shape_[(2 * j + 1) * n_modes + k] = sec.mean_radius_m * psi + v;  // dw/dθ
    }
  }
  const RingRadialShape sensor = mesh.RadialShape(m.sensor_angle_);
  m.sensor_shape_.assign(n_modes, 0);
  for (int k = 0; k < n_modes; ++k)
    for (int i = 0; i < 6; ++i)
      m.sensor_shape_[k] += sensor.weight[i] * modes.shapes(sensor.dof[i], k);
  *out = std::move(built);
  return Status::Ok();
}

}  // namespace bdx
