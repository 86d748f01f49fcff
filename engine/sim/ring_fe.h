// In-plane curved-beam finite-element model of the outer ring + housing (paper §2).
//
// The ring is a circle of mean radius R cut into equal circular-arc elements. Each element
// interpolates the radial displacement w (outward) and the tangential displacement v
// (counter-clockwise) with cubic Hermite polynomials in the angle, so the element is
// exactly curved (no facets). Kinematics of a thin (Euler–Bernoulli) curved beam:
//   membrane strain   ε = (v' + w) / R,      rotation ψ = (w' − v) / R,
//   curvature change  κ = (w'' − v') / R²,   (' = d/dθ)
// which give zero strain for the three rigid-body motions. Nodal DOF, in this order:
// radial w (m), tangential v (m), rotation ψ (rad), membrane strain ε (–). ψ and ε carry
// the Hermite slopes (w' = Rψ + v, v' = Rε − w); cubic v together with cubic w keeps the
// membrane locking of thin curved elements small (ring_fe_test checks convergence).
// Mass is consistent (same shape functions, translational inertia ρA); stiffness is
// EA ε² + EI κ², integrated by 4-point Gauss quadrature (exact for these polynomials).
#ifndef BEARINGDX_ENGINE_SIM_RING_FE_H_
#define BEARINGDX_ENGINE_SIM_RING_FE_H_

#include <Eigen/Dense>

#include "engine/core/status.h"

namespace bdx {

struct RingSection {
  double mean_radius_m = 0.03;
  double thickness_m = 0.01;  // radial
  double width_m = 0.02;      // axial
  double youngs_modulus_pa = 208e9;
  double density_kg_m3 = 7850;
  double Area() const { return thickness_m * width_m; }
  // Second moment about the axis normal to the ring plane, m^4.
  double SecondMoment() const { return width_m * thickness_m * thickness_m * thickness_m / 12; }
};

// Radial-displacement interpolation at one angle: w(θ) = Σ_k weight[k] · x[dof[k]].
struct RingRadialShape {
  int dof[6];
  double weight[6];
};

class RingMesh {
 public:
  static constexpr int kDofPerNode = 4;
  enum NodeDof { kRadial = 0, kTangential = 1, kRotation = 2, kStrain = 3 };

  // num_elements ≥ 4. Node j sits at θ_j = 2π j / num_elements (θ from +x, counter-clockwise).
  RingMesh(const RingSection& section, int num_elements);

  int num_elements() const { return num_elements_; }
  int num_nodes() const { return num_elements_; }
  int num_dofs() const { return kDofPerNode * num_elements_; }
  double element_angle_rad() const { return element_angle_; }
  const RingSection& section() const { return section_; }
  double mass_kg() const;

  // Global mass and stiffness matrices of the free ring (dense; a few hundred DOF).
  void Assemble(Eigen::MatrixXd* mass, Eigen::MatrixXd* stiffness) const;
  // Hermite weights of the radial displacement at angle theta (any real value).
  RingRadialShape RadialShape(double theta_rad) const;
  int Dof(int node, NodeDof which) const { return kDofPerNode * node + which; }

 private:
  void ElementMatrices(Eigen::Matrix<double, 8, 8>* me, Eigen::Matrix<double, 8, 8>* ke) const;

  RingSection section_;
  int num_elements_;
  double element_angle_;
};

// Mass-normalised modes (Φᵀ M Φ = I) with natural frequencies, lowest first.
struct RingModes {
  Eigen::VectorXd omega_rad_s;
  Eigen::MatrixXd shapes;  // num_dofs × num_modes
};

// Solves K φ = ω² M φ and keeps the modes with ω ≤ max_omega_rad_s (all when ≤ 0).
Status ComputeRingModes(const Eigen::MatrixXd& mass, const Eigen::MatrixXd& stiffness,
                        double max_omega_rad_s, RingModes* out);

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_RING_FE_H_
