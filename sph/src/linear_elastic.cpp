#include <sph/materials/invariants.hpp>
#include <sph/materials/linear_elastic.hpp>

#include <fmt/format.h>

#include <stdexcept>

namespace sph {

ElasticModuli elastic_moduli(Real E, Real nu, const char* model) {
  // Written as !(x > lo) so that NaN (a parameter left unset) fails too.
  if (!(E > 0.0)) throw std::invalid_argument(fmt::format("{}: E = {} must be > 0", model, E));
  if (!(nu > -1.0)) throw std::invalid_argument(fmt::format("{}: nu = {} must be > -1", model, nu));
  if (!(nu < 0.5)) throw std::invalid_argument(fmt::format("{}: nu = {} must be < 0.5", model, nu));
  return {E / (3.0 * (1.0 - 2.0 * nu)), E / (2.0 * (1.0 + nu))};
}

Tensor3 hooke_rate(const Tensor3& strain_rate, const ElasticModuli& m) {
  const Real volumetric = strain_rate.trace();
  return 2.0 * m.G * deviator(strain_rate) + (m.K * volumetric) * Tensor3::Identity();
}

LinearElastic::LinearElastic(const LinearElasticParams& p) : params_(p), moduli_(elastic_moduli(p.E, p.nu, name)) {}

Tensor3 LinearElastic::update(const Tensor3& stress, const Tensor3& strain_rate, const Tensor3& spin, Real dt,
                              ElasticState& /*state*/) const {
  return stress + dt * (hooke_rate(strain_rate, moduli_) + jaumann_spin_terms(stress, spin));
}

}  // namespace sph
