#pragma once
/// Net strain of each particle from the particles' displacements since a reference configuration: the
/// "maximum shear strain" of the paper's figures (the movements of the soil particles, paper §6.2, Fig. 22), as
/// against the accumulated plastic shear strain, which also sums deformation that has since been undone.
///
/// Each particle's deformation gradient F is the least-squares fit of its neighbours' relative positions,
/// dx_j = F dX_j, over the neighbours within `radius` in the reference configuration (dX = X_j - X_i,
/// dx = x_j - x_i): F = (sum dx dX^T)(sum dX dX^T)^-1. From it the Green-Lagrange strain E = (F^T F - I) / 2,
/// exact for any homogeneous deformation including large rotations, and the maximum shear strain
/// gamma_max = E_max - E_min, the difference of the largest and smallest principal strains (in 2-D E_1 - E_2, the
/// in-plane diameter of Mohr's circle, (E_xx - E_yy)^2 + (2 E_xy)^2 under the root: the engineering shear strain
/// 2 E_xy of a simple shear to first order). A particle whose reference neighbours' offsets do not span Dim
/// dimensions gets NaN.
#include <sph/neighbors/cell_list.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace sph::verify {

template <int Dim>
std::vector<Real> max_shear_strain(const std::vector<Vec<Dim>>& x0, const std::vector<Vec<Dim>>& x, Real radius) {
  if (x0.size() != x.size()) throw std::invalid_argument("max_shear_strain: x0 and x differ in size");
  if (!(radius > 0.0)) throw std::invalid_argument("max_shear_strain: the radius must be positive");
  std::vector<Real> gamma(x0.size(), std::numeric_limits<Real>::quiet_NaN());
  if (x0.empty()) return gamma;
  Domain<Dim> box;  // the reference configuration's bounding box, not periodic
  box.lo = x0.front();
  box.hi = x0.front();
  for (const auto& p : x0) {
    box.lo = box.lo.cwiseMin(p);
    box.hi = box.hi.cwiseMax(p);
  }
  box.lo.array() -= radius;
  box.hi.array() += radius;
  const NeighborList nl = find_neighbors<Dim>(box, radius, x0, x0);
  using Mat = Eigen::Matrix<Real, Dim, Dim>;
  for (Index i = 0; i < static_cast<Index>(x0.size()); ++i) {
    const auto iu = static_cast<std::size_t>(i);
    Mat A = Mat::Zero(), B = Mat::Zero();  // sum dX dX^T, sum dx dX^T
    const Index* row = nl.row(i);
    for (Index k = 0; k < nl.num_neighbors(i); ++k) {
      const auto j = static_cast<std::size_t>(row[k]);
      if (j == iu) continue;
      const Vec<Dim> dX = x0[j] - x0[iu], dx = x[j] - x[iu];
      A.noalias() += dX * dX.transpose();
      B.noalias() += dx * dX.transpose();
    }
    // Collinear or missing neighbours leave A singular: no strain can be fitted.
    if (!(std::abs(A.determinant()) > 1e-12 * std::pow(A.trace() / Dim, Dim))) continue;
    const Mat F = B * A.inverse();
    const Mat E = 0.5 * (F.transpose() * F - Mat::Identity());
    const auto ev = Eigen::SelfAdjointEigenSolver<Mat>(E, Eigen::EigenvaluesOnly).eigenvalues();  // ascending
    gamma[iu] = ev[Dim - 1] - ev[0];
  }
  return gamma;
}

}  // namespace sph::verify
