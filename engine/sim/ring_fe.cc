#include "engine/sim/ring_fe.h"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace bdx {
namespace {

// Cubic Hermite basis on ξ ∈ [0, 1] and its first two derivatives in ξ.
void Hermite(double x, double h[4], double dh[4], double ddh[4]) {
  const double x2 = x * x, x3 = x2 * x;
  h[0] = 1 - 3 * x2 + 2 * x3;
  h[1] = x - 2 * x2 + x3;
  h[2] = 3 * x2 - 2 * x3;
  h[3] = -x2 + x3;
  dh[0] = -6 * x + 6 * x2;
  dh[1] = 1 - 4 * x + 3 * x2;
  dh[2] = 6 * x - 6 * x2;
  dh[3] = -2 * x + 3 * x2;
  ddh[0] = -6 + 12 * x;
  ddh[1] = -4 + 6 * x;
  ddh[2] = 6 - 12 * x;
  ddh[3] = -2 + 6 * x;
}

}  // namespace

RingMesh::RingMesh(const RingSection& section, int num_elements)
    : section_(section), num_elements_(num_elements), element_angle_(2 * M_PI / num_elements) {}

double RingMesh::mass_kg() const {
  return section_.density_kg_m3 * section_.Area() * 2 * M_PI * section_.mean_radius_m;
}

void RingMesh::ElementMatrices(Eigen::Matrix<double, 8, 8>* me,
                               Eigen::Matrix<double, 8, 8>* ke) const {
  const double r = section_.mean_radius_m;
  const double phi = element_angle_;
  const double ea = section_.youngs_modulus_pa * section_.Area();
  const double ei = section_.youngs_modulus_pa * section_.SecondMoment();
  const double rho_a = section_.density_kg_m3 * section_.Area();
  // Derivative DOF: [w_a, w'_a, v_a, v'_a, w_b, w'_b, v_b, v'_b], ' = d/dθ.
  static const double kGaussX[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                    0.8611363115940526};
  static const double kGaussW[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                    0.3478548451374538};
  Eigen::Matrix<double, 8, 8> md = Eigen::Matrix<double, 8, 8>::Zero();
  Eigen::Matrix<double, 8, 8> kd = Eigen::Matrix<double, 8, 8>::Zero();
  for (int g = 0; g < 4; ++g) {
    const double xi = 0.5 * (kGaussX[g] + 1);
    const double weight = 0.5 * kGaussW[g] * r * phi;  // ds = R φ dξ
    double h[4], dh[4], ddh[4];
    Hermite(xi, h, dh, ddh);
    // Shape rows in θ: the slope DOF multiply φ·H, derivatives divide by φ per order.
    Eigen::Matrix<double, 1, 8> nw, nv, dw, dv, ddw;
    nw.setZero();
    nv.setZero();
    dw.setZero();
    dv.setZero();
    ddw.setZero();
    const double scale[4] = {1, phi, 1, phi};
    const int wpos[4] = {0, 1, 4, 5};
    const int vpos[4] = {2, 3, 6, 7};
    for (int k = 0; k < 4; ++k) {
      nw(wpos[k]) = scale[k] * h[k];
      nv(vpos[k]) = scale[k] * h[k];
      dw(wpos[k]) = scale[k] * dh[k] / phi;
      dv(vpos[k]) = scale[k] * dh[k] / phi;
      ddw(wpos[k]) = scale[k] * ddh[k] / (phi * phi);
    }
    const Eigen::Matrix<double, 1, 8> b_eps = (dv + nw) / r;
    const Eigen::Matrix<double, 1, 8> b_kap = (ddw - dv) / (r * r);
    kd += weight * (ea * b_eps.transpose() * b_eps + ei * b_kap.transpose() * b_kap);
    md += weight * rho_a * (nw.transpose() * nw + nv.transpose() * nv);
  }
  // Derivative DOF = T · nodal DOF [w, v, ψ, ε]: w' = Rψ + v, v' = Rε − w.
  Eigen::Matrix<double, 8, 8> t = Eigen::Matrix<double, 8, 8>::Zero();
  for (int n = 0; n < 2; ++n) {
    const int d0 = 4 * n, q0 = 4 * n;
    t(d0 + 0, q0 + kRadial) = 1;
    t(d0 + 1, q0 + kRotation) = r;
    t(d0 + 1, q0 + kTangential) = 1;
    t(d0 + 2, q0 + kTangential) = 1;
    t(d0 + 3, q0 + kStrain) = r;
    t(d0 + 3, q0 + kRadial) = -1;
  }
  *me = t.transpose() * md * t;
  *ke = t.transpose() * kd * t;
}

void RingMesh::Assemble(Eigen::MatrixXd* mass, Eigen::MatrixXd* stiffness) const {
  const int n = num_dofs();
  mass->setZero(n, n);
  stiffness->setZero(n, n);
  Eigen::Matrix<double, 8, 8> me, ke;
  ElementMatrices(&me, &ke);  // every element is the same arc, rotated
  for (int e = 0; e < num_elements_; ++e) {
    const int nodes[2] = {e, (e + 1) % num_elements_};
    for (int a = 0; a < 2; ++a) {
      for (int b = 0; b < 2; ++b) {
        mass->block<4, 4>(4 * nodes[a], 4 * nodes[b]) += me.block<4, 4>(4 * a, 4 * b);
        stiffness->block<4, 4>(4 * nodes[a], 4 * nodes[b]) += ke.block<4, 4>(4 * a, 4 * b);
      }
    }
  }
}

RingRadialShape RingMesh::RadialShape(double theta_rad) const {
  double u = theta_rad / element_angle_;
  u -= std::floor(u / num_elements_) * num_elements_;
  int e = static_cast<int>(u);
  if (e >= num_elements_) e = num_elements_ - 1;
  const double xi = u - e;
  double h[4], dh[4], ddh[4];
  Hermite(xi, h, dh, ddh);
  const double r = section_.mean_radius_m;
  const double phi = element_angle_;
  const int na = e, nb = (e + 1) % num_elements_;
  // w = H1 w_a + φ H2 (Rψ_a + v_a) + H3 w_b + φ H4 (Rψ_b + v_b).
  RingRadialShape s;
  s.dof[0] = Dof(na, kRadial);
  s.weight[0] = h[0];
  s.dof[1] = Dof(na, kRotation);
  s.weight[1] = phi * h[1] * r;
  s.dof[2] = Dof(na, kTangential);
  s.weight[2] = phi * h[1];
  s.dof[3] = Dof(nb, kRadial);
  s.weight[3] = h[2];
  s.dof[4] = Dof(nb, kRotation);
  s.weight[4] = phi * h[3] * r;
  s.dof[5] = Dof(nb, kTangential);
  s.weight[5] = phi * h[3];
  return s;
}

Status ComputeRingModes(const Eigen::MatrixXd& mass, const Eigen::MatrixXd& stiffness,
                        double max_omega_rad_s, RingModes* out) {
  if (mass.rows() != stiffness.rows() || mass.rows() != mass.cols() || mass.rows() == 0)
    return Status::InvalidArgument("ring mass and stiffness must be square and the same size");
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(stiffness, mass);
  if (solver.info() != Eigen::Success)
    return Status::Internal("ring eigenvalue problem did not converge");
  const Eigen::VectorXd& lambda = solver.eigenvalues();  // ascending
  int keep = 0;
  for (int i = 0; i < lambda.size(); ++i) {
    const double omega = std::sqrt(std::max(lambda(i), 0.0));
    if (max_omega_rad_s > 0 && omega > max_omega_rad_s) break;
    ++keep;
  }
  out->omega_rad_s.resize(keep);
  for (int i = 0; i < keep; ++i) out->omega_rad_s(i) = std::sqrt(std::max(lambda(i), 0.0));
  // Eigen normalises the generalized eigenvectors so that Φᵀ M Φ = I.
  out->shapes = solver.eigenvectors().leftCols(keep);
  return Status::Ok();
}

}  // namespace bdx
