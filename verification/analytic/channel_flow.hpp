#pragma once
/// Start-up of laminar flow between two parallel plates a distance L apart (walls at y = 0 and y = L, fluid at
/// rest at t = 0): the reference of the `channel_flow` case, independent of the SPH solver. The velocity u(y, t)
/// along the plates obeys u_t = nu u_yy + F with u(0, t) = 0 and u(L, t) = U (the top plate's speed).
///
/// Poiseuille start-up (body force F, both plates at rest; Morris, Fox & Zhu 1997, J. Comput. Phys. 136:214-226,
/// Eq. 21, written with y measured from one wall):
///   u(y, t) = F y (L - y) / (2 nu) - sum_{k odd} 4 F L^2 / (nu pi^3 k^3) sin(k pi y / L) exp(-k^2 pi^2 nu t / L^2).
/// Couette start-up (F = 0, top plate moving at U from t = 0; Morris et al. 1997, Eq. 22):
///   u(y, t) = U y / L + sum_{n >= 1} 2 U (-1)^n / (n pi) sin(n pi y / L) exp(-n^2 pi^2 nu t / L^2).
/// Both series follow from the sine series of the steady profile (y (L - y) = sum_{k odd} 8 L^2 / (pi^3 k^3)
/// sin(k pi y / L), y / L = sum_n 2 (-1)^(n+1) / (n pi) sin(n pi y / L)); each is summed until its terms fall
/// below 1e-17 of the steady maximum, which at t > 0 takes a few terms (exp(-n^2 pi^2 nu t / L^2)).
#include <sph/core/types.hpp>

namespace sph::verify::analytic {

struct Channel {
  Real L = 0.0;   ///< plate distance [m]
  Real nu = 0.0;  ///< kinematic viscosity [m^2/s]
};

/// Poiseuille start-up under the body force F [m/s^2].
Real poiseuille_startup(const Channel& c, Real F, Real y, Real t);
/// Couette start-up with the top plate at U [m/s].
Real couette_startup(const Channel& c, Real U, Real y, Real t);

}  // namespace sph::verify::analytic
