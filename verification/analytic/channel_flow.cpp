#include "channel_flow.hpp"

#include <cmath>
#include <stdexcept>

namespace sph::verify::analytic {
namespace {

void require(const Channel& c, Real y, Real t) {
  if (!(c.L > 0.0 && c.nu > 0.0)) throw std::invalid_argument("channel flow: L and nu must be > 0");
  if (!(y >= 0.0 && y <= c.L)) throw std::invalid_argument("channel flow: y must lie in [0, L]");
  if (!(t >= 0.0)) throw std::invalid_argument("channel flow: t must be >= 0");
}

// Terms until the amplitude bound drops below 1e-17 of the steady maximum; at t = 0 the Couette series (1/n)
// converges slowly, so the sum is capped (at t = 0 the caller may use the initial condition u = 0 directly).
constexpr int max_terms = 200000;

}  // namespace

Real poiseuille_startup(const Channel& c, Real F, Real y, Real t) {
  require(c, y, t);
  const Real L = c.L, a = M_PI * M_PI * c.nu * t / (L * L);
  Real u = F * y * (L - y) / (2.0 * c.nu);
  const Real amp = 4.0 * F * L * L / (c.nu * M_PI * M_PI * M_PI);
  for (int k = 1; k < max_terms; k += 2) {
    const Real term = amp / (static_cast<Real>(k) * k * k) * std::exp(-a * k * k);
    u -= term * std::sin(k * M_PI * y / L);
    if (std::abs(term) <= 1e-17 * std::abs(amp)) break;
  }
  return u;
}

Real couette_startup(const Channel& c, Real U, Real y, Real t) {
  require(c, y, t);
  const Real L = c.L, a = M_PI * M_PI * c.nu * t / (L * L);
  Real u = U * y / L;
  for (int n = 1; n < max_terms; ++n) {
    const Real term = 2.0 * U / (n * M_PI) * std::exp(-a * n * n);
    u += (n % 2 == 0 ? term : -term) * std::sin(n * M_PI * y / L);
    if (std::abs(term) <= 1e-17 * std::abs(U)) break;
  }
  return u;
}

}  // namespace sph::verify::analytic
