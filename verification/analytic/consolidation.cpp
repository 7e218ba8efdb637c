#include "consolidation.hpp"

#include "gsl_errors.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace sph::verify::analytic {

namespace {

/// The Fourier series (fast for T >= 0.1: M^2 T > 40 after a few terms).
template <class Term>
Real fourier(Real T, Term&& term) {
  Real sum = 0.0;
  for (int m = 0; m < 1000; ++m) {
    const Real M = (2.0 * m + 1.0) * pi / 2.0;
    sum += term(M, std::exp(-M * M * T));
    if (M * M * T > 50.0) break;
  }
  return sum;
}

/// ierfc(u) = int_u^inf erfc = exp(-u^2) / sqrt(pi) - u erfc(u).
Real ierfc(Real u) { return std::exp(-u * u) / std::sqrt(pi) - u * std::erfc(u); }

/// Below T = 0.1 the images of the drained face (a layer 2H thick drained on both faces), fast for small T:
///   f = 1 - sum_k (-1)^k [erfc((2k + zeta) / (2 sqrt T)) + erfc((2k + 2 - zeta) / (2 sqrt T))],
///   U = 2 sqrt T sum_k (-1)^k [ierfc(k / sqrt T) - ierfc((k + 1) / sqrt T)].
constexpr Real kShortTime = 0.1;
constexpr int kImages = 8;  // (k / sqrt T)^2 > 600 for k = 8 at T = 0.1: exp(-600) is nothing

}  // namespace

Real terzaghi_pressure(Real z_over_H, Real T) {
  if (T <= 0.0) return z_over_H > 0.0 ? 1.0 : 0.0;
  if (T < kShortTime) {
    const Real a = 2.0 * std::sqrt(T);
    Real sum = 0.0;
    for (int k = 0; k < kImages; ++k)
      sum +=
          (k % 2 == 0 ? 1.0 : -1.0) * (std::erfc((2.0 * k + z_over_H) / a) + std::erfc((2.0 * k + 2.0 - z_over_H) / a));
    return 1.0 - sum;
  }
  return fourier(T, [&](Real M, Real e) { return 2.0 / M * std::sin(M * z_over_H) * e; });
}

Real terzaghi_degree(Real T) {
  if (T <= 0.0) return 0.0;
  if (T < kShortTime) {
    const Real r = std::sqrt(T);
    Real sum = 0.0;
    for (int k = 0; k < kImages; ++k) sum += (k % 2 == 0 ? 1.0 : -1.0) * (ierfc(k / r) - ierfc((k + 1) / r));
    return 2.0 * r * sum;
  }
  return 1.0 - fourier(T, [](Real M, Real e) { return 2.0 / (M * M) * e; });
}

/// The two forms, for the unit test that they agree where they meet.
Real terzaghi_pressure_fourier(Real z_over_H, Real T) {
  return fourier(T, [&](Real M, Real e) { return 2.0 / M * std::sin(M * z_over_H) * e; });
}
Real terzaghi_degree_fourier(Real T) {
  return 1.0 - fourier(T, [](Real M, Real e) { return 2.0 / (M * M) * e; });
}

namespace {

/// GSL's QAGS of g over [a, b] to 1e-10 relative or 1e-11 of the integral's scale `scale` absolute, whichever is met
/// first. A failure is an error, not a silently wrong reference; GSL_EROUND (round-off kept QAGS from its goal) is
/// accepted only when the error estimate is below 1e-9 of `scale`.
Real integrate(const std::function<Real(Real)>& g, Real a, Real b, Real scale) {
  if (!(b > a)) return 0.0;
  verify::gsl_errors_as_status();
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(1000);
  gsl_function F;
  F.function = [](double x, void* p) { return (*static_cast<const std::function<Real(Real)>*>(p))(x); };
  F.params = const_cast<std::function<Real(Real)>*>(&g);
  double result = 0.0, error = 0.0;
  const int status = gsl_integration_qags(&F, a, b, 1e-11 * scale, 1e-10, 1000, w, &result, &error);
  gsl_integration_workspace_free(w);
  if (status != 0 && !(status == GSL_EROUND && error <= 1e-9 * scale))
    throw std::runtime_error(std::string("consolidation reference: GSL quadrature failed: ") + gsl_strerror(status) +
                             " (error estimate " + std::to_string(error) + ")");
  return result;
}

}  // namespace

Real Consolidation::pressure(Real z, Real t) const {
  const Real z_H = z / H;
  return B() * integrate([&](Real tau) { return load_rate(tau) * terzaghi_pressure(z_H, time_factor(t - tau)); }, 0.0,
                         std::min(t, ramp), std::abs(load(t)) + 1.0);
}

Real Consolidation::mean_pressure(Real t) const {
  // mean_z f(z, T) = 1 - U(T).
  return B() * integrate([&](Real tau) { return load_rate(tau) * (1.0 - terzaghi_degree(time_factor(t - tau))); }, 0.0,
                         std::min(t, ramp), std::abs(load(t)) + 1.0);
}

Real Consolidation::settlement(Real t) const { return m_v * H * (load(t) - mean_pressure(t)); }

Real Consolidation::settlement_at(Real z0, Real t) const {
  // int_z0^H u dz = H mean(u) - int_0^z0 u dz; the last by quadrature over z of the Duhamel integral.
  const Real top = integrate([&](Real z) { return pressure(z, t); }, 0.0, z0, (std::abs(load(t)) + 1.0) * z0);
  return m_v * (load(t) * (H - z0) - (H * mean_pressure(t) - top));
}

}  // namespace sph::verify::analytic
