#pragma once
/// One-dimensional consolidation of a saturated layer (Terzaghi 1925), with a compressible pore fluid and a
/// load applied over a ramp: the reference of the `consolidation` case, independent of the SPH solver.
///
/// Layer of thickness H drained at the top (z = 0) and impermeable at the base (z = H), laterally confined, total
/// vertical stress raised by q(t) from t = 0. With m_v = 1 / E_oed the skeleton's compressibility, beta = 1 / K_w
/// the fluid's, incompressible grains and porosity n (Verruijt, Soil Mechanics, Delft University of Technology 2012,
/// the storage equation and Terzaghi's problem; Biot 1941 in one dimension), the excess pore pressure obeys
///   (m_v + n beta) du/dt = (k / gamma_w) d2u/dz2 + m_v dq/dt,   u(0, t) = 0,   du/dz(H, t) = 0,
/// so c_v = k / (gamma_w (m_v + n beta)) and a load step q gives the undrained pressure u0 = q m_v / (m_v + n beta)
/// (u0 = q for incompressible water: Terzaghi). The response to a unit step of u0 is the series
///   f(z, T) = sum_m (2 / M) sin(M z / H) exp(-M^2 T),   M = (2m + 1) pi / 2,   T = c_v t / H^2,
/// with the average degree of consolidation U(T) = 1 - sum_m (2 / M^2) exp(-M^2 T) (T_50 = 0.197, T_90 = 0.848).
/// A load ramp q(t) is superposed by Duhamel's integral, u(z, t) = B int_0^t q'(tau) f(z, T(t - tau)) dtau with
/// B = m_v / (m_v + n beta), evaluated by GSL's adaptive quadrature; the settlement of the top is
///   s(t) = m_v H (q(t) - mean_z u(z, t)).
#include <sph/core/types.hpp>

#include <functional>

namespace sph::verify::analytic {

/// f(z / H, T): excess pore pressure after a unit step of the undrained pressure (z from the drained face).
Real terzaghi_pressure(Real z_over_H, Real T);
/// U(T): average degree of consolidation after a step load.
Real terzaghi_degree(Real T);
/// The Fourier series alone (terzaghi_pressure / terzaghi_degree switch to the short-time image series below
/// T = 0.1, where the Fourier series converges slowly); for the test that the two agree.
Real terzaghi_pressure_fourier(Real z_over_H, Real T);
Real terzaghi_degree_fourier(Real T);

struct Consolidation {
  Real H = 0.0;                         ///< drainage path (layer thickness, drained top, impermeable base) [m]
  Real m_v = 0.0;                       ///< skeleton compressibility 1 / E_oed [1/Pa]
  Real n_beta = 0.0;                    ///< porosity over the fluid's bulk modulus, n / K_w [1/Pa]
  Real k_over_gamma = 0.0;              ///< permeability over the water's unit weight, k / gamma_w [m^2/(Pa s)]
  std::function<Real(Real)> load;       ///< q(t) [Pa], q(0) = 0
  std::function<Real(Real)> load_rate;  ///< q'(t) [Pa/s], zero after the ramp
  Real ramp = 0.0;                      ///< q' = 0 for t > ramp [s]

  Real c_v() const { return k_over_gamma / (m_v + n_beta); }
  Real B() const { return m_v / (m_v + n_beta); }
  Real time_factor(Real t) const { return c_v() * t / (H * H); }
  /// Excess pore pressure at depth z below the drained face [Pa].
  Real pressure(Real z, Real t) const;
  /// Depth-averaged excess pore pressure [Pa].
  Real mean_pressure(Real t) const;
  /// Settlement of the top [m] (compression positive).
  Real settlement(Real t) const;
  /// Downward displacement of a point at depth z0 below the top [m]: m_v int_z0^H (q - u) dz.
  Real settlement_at(Real z0, Real t) const;
};

}  // namespace sph::verify::analytic
