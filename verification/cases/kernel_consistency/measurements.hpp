#pragma once
/// Point-wise and integral measurements of one kernel in one dimension, for the kernel_consistency case.
///
/// Continuum identities (Monaghan J.J. & Lattanzio J.C. 1985, A&A 149:135; Monaghan J.J. 2005, Rep. Prog.
/// Phys. 68:1703, section 2), with x the particle, x' the integration point and W = W(|x - x'|, h):
///   int W dV' = 1,   int grad_x W dV' = 0,   int (x' - x) (x) grad_x W dV' = +I.
/// The last is the continuum form of the Bonet-Lok matrix sum_j V_j (x_j - x_i) (x) grad_i W_ij; written with
/// the gradient with respect to the integration point, grad_x' W = -grad_x W, it reads int (x'-x)(x)grad' W = -I.
#include "quadrature.hpp"

#include <sph/core/types.hpp>
#include <sph/kernels/cubic_spline.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace sph::verify::kc {

struct MomentRow {
  std::string quantity;  ///< "W", "h*gradW", "moment"
  int a = 0, b = 0;      ///< components (b unused for W and gradW)
  double value = 0.0, reference = 0.0, gsl_error = 0.0;
};

struct Moments {
  double w_error = 0.0;       ///< |int W dV - 1|
  double grad_error = 0.0;    ///< max_a |h int d_a W dV|
  double moment_error = 0.0;  ///< max_ab |int (x'-x)_a d_b W dV - delta_ab|
  double gsl_error = 0.0;     ///< largest GSL error estimate among the integrals
  std::vector<MomentRow> rows;
};

/// Every moment component by nested adaptive quadrature, with the kernel's W and gradW.
template <int Dim, class K>
Moments quadrature_moments(const K& k, const QuadratureOptions& o) {
  const double h = k.h(), hd = std::pow(h, Dim);
  Moments m;
  auto record = [&](std::string what, int a, int b, QuadratureResult r, double ref) {
    m.rows.push_back({std::move(what), a, b, r.value, ref, r.error});
    m.gsl_error = std::max(m.gsl_error, r.error);
    return std::abs(r.value - ref);
  };
  // Particle at x = 0, integration point x' = h xi; x_ij = x - x' = -h xi.
  const auto w = integrate_ball<Dim>([&](const Vec<Dim>& xi) { return hd * k.W(h * xi.norm()); }, o);
  m.w_error = record("W", 0, 0, w, 1.0);
  for (int a = 0; a < Dim; ++a) {
    const auto g = integrate_ball<Dim>(
        [&](const Vec<Dim>& xi) { return h * hd * k.gradW(Vec<Dim>(-h * xi), h * xi.norm())[a]; }, o);
    m.grad_error = std::max(m.grad_error, record("h*gradW", a, 0, g, 0.0));
    for (int b = 0; b < Dim; ++b) {
      const auto mm = integrate_ball<Dim>(
          [&](const Vec<Dim>& xi) { return hd * (h * xi[a]) * k.gradW(Vec<Dim>(-h * xi), h * xi.norm())[b]; }, o);
      m.moment_error = std::max(m.moment_error, record("moment", a, b, mm, a == b ? 1.0 : 0.0));
    }
  }
  return m;
}

/// Largest |W|, h|dW/dr|, h^2|dW/dr / r| and h|gradW| (each times h^Dim) at r = support() and r = q h for
/// every q in `q_samples` (all >= 2): a compactly supported kernel gives exactly 0.
template <int Dim, class K>
double outside_support_max(const K& k, const std::vector<double>& q_samples) {
  const double h = k.h(), hd = std::pow(h, Dim);
  std::vector<double> radii{k.support()};
  for (double q : q_samples) radii.push_back(q * h);
  double worst = 0.0;
  for (double r : radii) {
    Vec<Dim> x = Vec<Dim>::Zero();
    x[0] = r;
    worst = std::max({worst, hd * std::abs(k.W(r)), hd * h * std::abs(k.dWdr(r)),
                      hd * h * h * std::abs(k.dWdr_over_r(r)), hd * h * k.gradW(x, r).norm()});
  }
  return worst;
}

/// Largest jump of W / alpha_d and of h (dW/dr) / alpha_d across the knots, from q - eps to q + eps.
template <class K>
double knot_jump_max(const K& k, const std::vector<double>& knots, double eps) {
  const double h = k.h(), alpha = K::normalisation(h);
  double worst = 0.0;
  for (double q : knots) {
    const double lo = (q - eps) * h, hi = (q + eps) * h;
    worst = std::max({worst, std::abs(k.W(hi) - k.W(lo)) / alpha, h * std::abs(k.dWdr(hi) - k.dWdr(lo)) / alpha});
  }
  return worst;
}

/// What the misprinted Eq. 4 of Islam et al. (2020) integrates to, and its jump / alpha_d at q = 1.
template <int Dim>
struct Misprint {
  double integral = 0.0, gsl_error = 0.0, jump = 0.0;
  /// Closed form: the misprint adds (3/2 - 2/3) alpha_d on q < 1, i.e. 1 + (5/6) alpha_d h^Dim |unit ball|.
  static double closed_form() {
    const double ball = Dim == 1 ? 2.0 : Dim == 2 ? pi : 4.0 * pi / 3.0;
    return 1.0 + 5.0 / 6.0 * CubicSpline<Dim>::normalisation(1.0) * ball;
  }
};

template <int Dim>
Misprint<Dim> misprint(double h, const QuadratureOptions& o, double eps) {
  const CubicSpline<Dim> k(h);
  const double hd = std::pow(h, Dim), alpha = CubicSpline<Dim>::normalisation(h);
  const auto r = integrate_ball<Dim>([&](const Vec<Dim>& xi) { return hd * k.paper_eq4_misprint(h * xi.norm()); }, o);
  Misprint<Dim> m;
  m.integral = r.value;
  m.gsl_error = r.error;
  m.jump = std::abs(k.paper_eq4_misprint((1.0 + eps) * h) - k.paper_eq4_misprint((1.0 - eps) * h)) / alpha;
  return m;
}

/// Exact lattice sums of the 1-D cubic spline on a regular lattice, by Poisson summation (the analysis of
/// Quinlan et al. 2006): sum_j dd f(j dd) = sum_m f^(2 pi m / dd). The M4 spline is the cubic B-spline of knot
/// spacing h, W^(k) = s(u)^4 with s = sin(u)/u, u = k h / 2, so with u_m = pi m h / dd
///   sum_j dd W(x_j)                      = sum_m s_m^4
///   sum_j dd (x_j - x_i) dW(x_i - x_j)/dx_i = sum_m s_m^3 (4 cos u_m - 3 s_m)   (FT of -x W'(x) is W^ + k W^').
/// Truncated at |m| <= terms; the tail is below 7 / ((pi h/dd)^3 terms^2).
struct PoissonSums {
  double pu = 0.0, moment = 0.0, tail_bound = 0.0;
};

inline PoissonSums cubic_spline_1d_poisson(double h_over_dd, long terms) {
  PoissonSums p;
  for (long m = terms; m >= 1; --m) {  // smallest terms first
    const double u = pi * static_cast<double>(m) * h_over_dd, s = std::sin(u) / u;
    p.pu += 2.0 * s * s * s * s;
    p.moment += 2.0 * s * s * s * (4.0 * std::cos(u) - 3.0 * s);
  }
  p.pu += 1.0;
  p.moment += 1.0;
  p.tail_bound = 7.0 / (std::pow(pi * h_over_dd, 3) * static_cast<double>(terms) * static_cast<double>(terms));
  return p;
}

}  // namespace sph::verify::kc
