#pragma once
/// Adaptive quadrature over the kernel's ball with GSL, for the kernel_consistency case.
///
/// The integration runs in scaled coordinates xi = x'/h (|xi| = q), in polar (2-D) or spherical (3-D)
/// coordinates, so that every nesting level sees numbers of order one. The radial integral is
/// gsl_integration_qagp with breakpoints at q = 1 and q = 2 (the spline knots and the support edge) and
/// runs a little past q = 2, so that anything a kernel leaks beyond its support is integrated too. The
/// angular integrals are gsl_integration_qag (21-point Gauss-Kronrod). The integrand is a function of the
/// point xi; the kernel's own W and gradW are evaluated there, so the angular structure of gradW counts.
/// Reference: Piessens R. et al. (1983), QUADPACK, Springer; GSL manual, section "Numerical Integration".
#include <sph/core/types.hpp>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace sph::verify::kc {

struct QuadratureOptions {
  double epsabs = 1e-12;    ///< absolute tolerance requested at every nesting level
  double epsrel = 0.0;      ///< relative tolerance requested at every nesting level
  std::size_t limit = 200;  ///< maximum number of subintervals per level
  double q_outer = 2.5;     ///< radial integral runs over q in [0, q_outer]
};

struct QuadratureResult {
  double value = 0.0;
  double error = 0.0;  ///< GSL's estimate for the outermost level
};

class Workspace {
 public:
  explicit Workspace(std::size_t limit) : w_(gsl_integration_workspace_alloc(limit)), limit_(limit) {
    if (!w_) throw std::runtime_error("gsl_integration_workspace_alloc failed");
  }
  ~Workspace() { gsl_integration_workspace_free(w_); }
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;
  gsl_integration_workspace* get() const { return w_; }
  std::size_t limit() const { return limit_; }

 private:
  gsl_integration_workspace* w_;
  std::size_t limit_;
};

namespace detail {

template <class Fn>
double trampoline(double x, void* p) {
  return (*static_cast<Fn*>(p))(x);
}

inline void check_status(int status, const char* what) {
  if (status != GSL_SUCCESS)
    throw std::runtime_error(std::string("GSL quadrature failed (") + what + "): " + gsl_strerror(status));
}

/// Radial integral over q in [0, q_outer] with breakpoints at the knots q = 1 and q = 2.
template <class Fn>
QuadratureResult radial(Fn&& fn, const QuadratureOptions& o, const Workspace& ws) {
  std::array<double, 4> pts{0.0, 1.0, 2.0, o.q_outer};
  gsl_function f{&trampoline<std::remove_reference_t<Fn>>, &fn};
  QuadratureResult r;
  detail::check_status(
      gsl_integration_qagp(&f, pts.data(), pts.size(), o.epsabs, o.epsrel, ws.limit(), ws.get(), &r.value, &r.error),
      "radial");
  return r;
}

/// Smooth angular integral over [a, b].
template <class Fn>
QuadratureResult angular(Fn&& fn, double a, double b, const QuadratureOptions& o, const Workspace& ws) {
  gsl_function f{&trampoline<std::remove_reference_t<Fn>>, &fn};
  QuadratureResult r;
  detail::check_status(
      gsl_integration_qag(&f, a, b, o.epsabs, o.epsrel, ws.limit(), GSL_INTEG_GAUSS21, ws.get(), &r.value, &r.error),
      "angular");
  return r;
}

}  // namespace detail

/// Integral of g(xi) over the ball |xi| <= q_outer in Dim dimensions (g takes the scaled point xi).
/// Multiply by h^Dim for the integral over physical space.
template <int Dim, class G>
QuadratureResult integrate_ball(G&& g, const QuadratureOptions& o) {
  static_assert(Dim >= 1 && Dim <= 3);
  using V = Vec<Dim>;
  Workspace w_r(o.limit);
  if constexpr (Dim == 1) {
    QuadratureResult total;
    for (double s : {-1.0, 1.0}) {
      const auto r = detail::radial([&](double q) { return g(V(s * q)); }, o, w_r);
      total.value += r.value;
      total.error += r.error;
    }
    return total;
  } else if constexpr (Dim == 2) {
    Workspace w_t(o.limit);
    auto over_theta = [&](double t) {
      const V n(std::cos(t), std::sin(t));
      return detail::radial([&](double q) { return q * g(V(q * n)); }, o, w_r).value;
    };
    return detail::angular(over_theta, 0.0, 2.0 * pi, o, w_t);
  } else {
    Workspace w_p(o.limit), w_t(o.limit);
    auto over_theta = [&](double t) {
      const double st = std::sin(t), ct = std::cos(t);
      auto over_phi = [&](double p) {
        const V n(st * std::cos(p), st * std::sin(p), ct);
        return detail::radial([&](double q) { return q * q * g(V(q * n)); }, o, w_r).value;
      };
      return st * detail::angular(over_phi, 0.0, 2.0 * pi, o, w_p).value;
    };
    return detail::angular(over_theta, 0.0, pi, o, w_t);
  }
}

}  // namespace sph::verify::kc
