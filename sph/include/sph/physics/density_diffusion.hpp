#pragma once
/// Density diffusion (delta-SPH) in the continuity equation of weakly compressible water.
///
/// References: Molteni D. & Colagrossi A. (2009), Comput. Phys. Commun. 180:861-872, Eq. 11; with the
/// hydrostatic part subtracted as in Fourtakas G., Dominguez J.M., Vacondio R. & Rogers B.D. (2019), Comput.
/// Fluids 190:346-361, Eq. 12 (linearised: the density difference of a hydrostatic column between the two
/// particles).
///
/// The continuity equation of particle i gains
///   D_i = (delta h / c0) sum_j (n_i + n_j) (p_j - p_i - rho*_ij g . (x_j - x_i)) (-F_ij) V_j,
///   F_ij = (dW/dr)/r at r_ij (grad_i W_ij = F_ij x_ij), V_j = m_j / rho_j, rho*_ij = (rho*_i + rho*_j) / 2,
/// with g the gravity vector, rho* = rho / n the water's true density and n the porosity at the particle (1 in
/// free water). In free water and with the linearised equation of state, p_j - p_i = c0^2 (rho_j - rho_i), this
/// is Molteni & Colagrossi's delta h c0 sum_j 2 (rho_j - rho_i)(-F_ij) V_j. Written with the pressure, the
/// hydrostatic part rho*_ij g . x_ji is subtracted with the pair's own density, which is exact to second order
/// for any equation of state: a fluid at rest in hydrostatic balance diffuses nothing, also where its kernel is
/// truncated by a free surface or a wall. (Subtracting rho0 g . x_ji / c0^2 from rho_j - rho_i, as Fourtakas et
/// al. do, leaves the Tait equation's curvature: measured, ~1.5 kg/m3/s at the bottom of a 0.2 m tank with
/// c0 = 20 m/s.) Inside a coupled soil (physics/seepage.hpp) rho is the apparent density n rho_w and p comes from
/// the true density: the term diffuses the pore water's pressure through the pore space, the pair's porosity
/// weighting the flux, and never spreads the jump of the apparent density at the soil's surface.
///
/// The pair term is antisymmetric: sum_i V_i D_i = 0, so the diffused density is moved, not made. A linear
/// pressure field (hydrostatic or steady seepage) has no Laplacian: in the interior the term vanishes. It acts on
/// the particle-scale pressure noise of weakly compressible SPH, damping a wavelength of 2 dx at a rate of about
/// delta h c0 (pi / dx)^2. delta = 0.1 is the usual value; 0 switches it off (bit-identical to no term).
/// As a diffusion with coefficient delta h c0 its explicit limit is about h^2 / (2 d delta h c0) = h / (4 delta c0)
/// in 2-D: within the CFL limit 0.25 h / c0 for delta <= 1, the range the case file accepts.
/// Only pairs of one fluid set diffuse (two sets may hold fluids of different densities); walls take no part.
#include <sph/core/types.hpp>

namespace sph {

struct DensityDiffusion {
  Real delta = 0.0;  ///< dimensionless coefficient; 0 = off
  Real h = 0.0;      ///< smoothing length [m]
  Real c0 = 0.0;     ///< reference sound speed [m/s]

  bool enabled() const { return delta > 0.0; }

  /// The contribution of neighbour j to D_i. `rho_mean` = (rho*_i + rho*_j) / 2, `n_sum` = n_i + n_j, `g_xji` =
  /// g . (x_j - x_i), F = (dW/dr)/r at r_ij, Vj = m_j / rho_j.
  Real pair(Real p_i, Real p_j, Real rho_mean, Real n_sum, Real g_xji, Real F, Real Vj) const {
    return -(delta * h / c0) * n_sum * (p_j - p_i - rho_mean * g_xji) * F * Vj;
  }
};

}  // namespace sph
