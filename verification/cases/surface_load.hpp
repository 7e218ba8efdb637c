#pragma once
/// A traction on the free surface of a particle lattice, shared among the rows below it the way the SPH momentum
/// sum takes it (the consolidation case's load).
#include <sph/kernels/kernel.hpp>

#include <cmath>
#include <variant>
#include <vector>

namespace sph::verify {

/// Fraction of a normal surface traction (q dx per column of a square lattice of spacing dx whose top row's centres
/// lie dx/2 below the surface) carried by each of the top `rows` rows: the force that a layer of ghost particles
/// above the surface, continuing the lattice and carrying the load's stress sigma_nn = -q, would exert on a particle
/// of row r through the momentum equation's pair sum,
///   F_r = -2 q dx^2 sum_ghosts dx^2 dW/dn (x_r - x_g),
/// normalised so that the fractions sum to 1 (the load per column is q dx exactly; the lattice sum alone gives
/// 0.991 for the cubic spline at h = 1.2 dx, the same sum with which the lattice passes a uniform stress across a
/// row). With these forces a uniform sigma_nn = -q / 0.991 is an equilibrium of the discrete equations, spread over
/// the rows as the continuing stress would be (loading the top row alone is not). Cubic spline, h = 1.2 dx: 0.942 on
/// the top row, 0.058 on the next, 0 below (row r's nearest ghost is (r + 1) dx away, beyond 2h from row 2 on).
/// Laterally periodic or infinite lattice, so the fractions depend on the row only.
template <int Dim>
std::vector<Real> traction_shares(const Kernel<Dim>& kernel, Real dx, int rows) {
  static_assert(Dim == 2, "traction_shares: 2-D lattices only");
  const Real R = support_radius(kernel);
  const int reach = static_cast<int>(std::ceil(R / dx)) + 1;
  std::vector<Real> share(static_cast<std::size_t>(rows), 0.0);
  Real total = 0;
  for (int r = 0; r < rows; ++r) {
    Real f = 0;
    for (int g = 0; g <= reach; ++g)           // ghost rows, centres (g + 1/2) dx above the surface
      for (int m = -reach; m <= reach; ++m) {  // their columns, offset m dx
        const Vec<Dim> xig(-m * dx, -(r + 0.5) * dx - (g + 0.5) * dx);
        const Real d = xig.norm();
        f += std::visit([&](const auto& k) { return k.gradW(xig, d)[1]; }, kernel);
      }
    share[static_cast<std::size_t>(r)] = -2.0 * dx * dx * f;
    total += share[static_cast<std::size_t>(r)];
  }
  for (auto& v : share) v /= total;
  return share;
}

}  // namespace sph::verify
