#pragma once
/// Artificial viscosity of Monaghan (1992).
///
/// Reference: Monaghan J.J. (1992), Smoothed particle hydrodynamics, Annu. Rev. Astron. Astrophys.
/// 30:543-574, Eq. 4.1. Islam et al. (2020) Eqs. 12-17 with the corrections of REFERENCE.md:
///   Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij   if v_ij . x_ij < 0, else 0
///   mu_ij = h v_ij . x_ij / (r_ij^2 + 0.01 h^2),  c_ij, rho_ij arithmetic means.
/// Pi_ij enters the momentum sum as  - m_j Pi_ij grad_i W_ij.
#include <sph/core/types.hpp>

namespace sph {

struct ArtificialViscosity_Monaghan1992 {
  Real alpha = 0.0;
  Real beta = 0.0;
  Real h = 0.0;

  /// Pi_ij given v_ij . x_ij, r_ij^2, mean sound speed and mean density.
  Real operator()(Real vx, Real r2, Real c_mean, Real rho_mean) const {
    if (vx >= 0.0) return 0.0;
    const Real mu = h * vx / (r2 + 0.01 * h * h);
    return (-alpha * c_mean * mu + beta * mu * mu) / rho_mean;
  }
};

}  // namespace sph
