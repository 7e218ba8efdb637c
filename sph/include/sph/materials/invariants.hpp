#pragma once
/// Stress invariants and kinematic helpers shared by the soil models.
///
/// Conventions (REFERENCE.md): tension positive; I1 = tr sigma; s = sigma - (I1/3) I; J2 = 1/2 s:s;
/// p = -I1/3 (mean pressure, positive in compression); q = sqrt(3 J2). The velocity gradient is
/// L_ij = d v_i / d x_j; strain rate eps_dot = 1/2 (L + L^T) (Islam et al. 2020 Eq. 20); spin omega = 1/2 (L - L^T).
///
/// Drucker-Prager yield function (Islam, Rahman & Hayano 2020, Eq. 28; the same form in Bui, Fukagawa, Sako &
/// Ohno 2008, IJNAMG 32:1537-1570): f = sqrt(J2) + alpha_phi I1 - k_c. With tension positive a compressive
/// I1 < 0 lowers f, i.e. confinement strengthens the soil; no sign change is needed for this convention.
#include <sph/core/types.hpp>

#include <cmath>

namespace sph {

/// a : b = a_ij b_ij.
inline Real double_dot(const Tensor3& a, const Tensor3& b) { return (a.array() * b.array()).sum(); }

/// I1 = tr sigma (Islam et al. 2020 Eq. 29).
inline Real first_invariant(const Tensor3& sigma) { return sigma.trace(); }

/// s = sigma - (I1/3) I (Islam et al. 2020 Eq. 23).
inline Tensor3 deviator(const Tensor3& sigma) { return sigma - (sigma.trace() / 3.0) * Tensor3::Identity(); }

/// J2 = 1/2 s:s (Islam et al. 2020 Eq. 30); never negative.
inline Real second_deviatoric_invariant(const Tensor3& sigma) {
  const Tensor3 s = deviator(sigma);
  return 0.5 * double_dot(s, s);
}

/// p = -I1/3, positive in compression.
inline Real mean_pressure(const Tensor3& sigma) { return -sigma.trace() / 3.0; }

/// q = sqrt(3 J2) (von Mises equivalent stress; in a triaxial test q = |sigma_axial - sigma_lateral|).
inline Real equivalent_stress(const Tensor3& sigma) { return std::sqrt(3.0 * second_deviatoric_invariant(sigma)); }

/// f = sqrt(J2) + alpha I1 - k (Islam et al. 2020 Eq. 28), tension positive.
inline Real drucker_prager_yield(const Tensor3& sigma, Real alpha, Real k) {
  return std::sqrt(second_deviatoric_invariant(sigma)) + alpha * sigma.trace() - k;
}

/// Strain rate 1/2 (L + L^T) of a velocity gradient L_ij = d v_i / d x_j (Islam et al. 2020 Eq. 20).
inline Tensor3 strain_rate_of(const Tensor3& velocity_gradient) {
  return 0.5 * (velocity_gradient + velocity_gradient.transpose());
}

/// Spin 1/2 (L - L^T) of a velocity gradient L_ij = d v_i / d x_j.
inline Tensor3 spin_of(const Tensor3& velocity_gradient) {
  return 0.5 * (velocity_gradient - velocity_gradient.transpose());
}

/// The rotational terms of the Jaumann rate, sigma omega^T + omega sigma (= omega sigma - sigma omega):
/// Islam et al. 2020 Eq. 35 and Bui et al. 2008, sigma^{a g} omega^{b g} + sigma^{g b} omega^{a g}. A stress that
/// rotates with the material, sigma = R sigma0 R^T with dR/dt = omega R, has exactly this rate.
inline Tensor3 jaumann_spin_terms(const Tensor3& sigma, const Tensor3& spin) {
  return sigma * spin.transpose() + spin * sigma;
}

}  // namespace sph
