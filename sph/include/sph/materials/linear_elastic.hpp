#pragma once
/// Isotropic linear elasticity (Hooke) with the Jaumann stress rate: the reference solid and the elastic
/// predictor of the Drucker-Prager model.
///
///   d sigma / dt = 2 G e_dot + K eps_dot_kk I + sigma omega^T + omega sigma
///
/// (Islam, Rahman & Hayano 2020, Eq. 35 without the plastic term; Bui, Fukagawa, Sako & Ohno 2008,
/// IJNAMG 32:1537-1570, Jaumann stress rate), e_dot = eps_dot - (eps_dot_kk / 3) I, K = E / (3 (1 - 2 nu)),
/// G = E / (2 (1 + nu)). `update` integrates it over one step with forward Euler,
/// sigma_{n+1} = sigma_n + dt * rate(sigma_n): first order in dt, so a rigid rotation by an angle theta in
/// N steps changes J2 by a factor of at most (1 + 4 (theta / N)^2)^N (about 1 + 4 theta^2 / N); I1 is kept
/// to rounding because the spin terms are trace-free.
/// Conventions: tension positive; strain_rate = 1/2 (L + L^T), spin = 1/2 (L - L^T), L_ij = d v_i / d x_j.
#include <sph/core/types.hpp>

#include <limits>

namespace sph {

/// Bulk and shear moduli from Young's modulus and Poisson's ratio.
struct ElasticModuli {
  Real K;  ///< bulk modulus [Pa]
  Real G;  ///< shear modulus [Pa]
};

/// Validates E > 0 and -1 < nu < 0.5 (std::invalid_argument naming `model`, the parameter and its value)
/// and returns K = E / (3 (1 - 2 nu)), G = E / (2 (1 + nu)).
ElasticModuli elastic_moduli(Real E, Real nu, const char* model);

/// Elastic (Hooke) stress rate 2 G e_dot + K eps_dot_kk I for a strain rate (no spin terms).
Tensor3 hooke_rate(const Tensor3& strain_rate, const ElasticModuli& m);

struct LinearElasticParams {
  Real E = std::numeric_limits<Real>::quiet_NaN();   ///< Young's modulus [Pa]
  Real nu = std::numeric_limits<Real>::quiet_NaN();  ///< Poisson's ratio [-]
};

/// A linear elastic point has no internal variables.
struct ElasticState {};

class LinearElastic {
 public:
  using Params = LinearElasticParams;
  using State = ElasticState;
  static constexpr const char* name = "linear_elastic";

  /// Throws std::invalid_argument unless E > 0 and -1 < nu < 0.5.
  explicit LinearElastic(const LinearElasticParams& p);

  const LinearElasticParams& params() const { return params_; }
  Real bulk_modulus() const { return moduli_.K; }
  Real shear_modulus() const { return moduli_.G; }

  /// One forward-Euler step of the Hooke-Jaumann rate above; `state` is unused (same interface as the
  /// plastic models).
  Tensor3 update(const Tensor3& stress, const Tensor3& strain_rate, const Tensor3& spin, Real dt,
                 ElasticState& state) const;

 private:
  LinearElasticParams params_;
  ElasticModuli moduli_;
};

}  // namespace sph
