#pragma once
/// Cubic B-spline kernel.
///
/// Reference: Monaghan J.J. & Lattanzio J.C. (1985), A refined particle method for astrophysical
/// problems, Astron. Astrophys. 149:135-143, Eq. 2.6 (the M4 spline). With q = r/h:
///   W = alpha_d * (2/3 - q^2 + q^3/2)   for 0 <= q < 1
///   W = alpha_d * (2 - q)^3 / 6          for 1 <= q < 2
///   W = 0                                for q >= 2
/// alpha_d = 1/h, 15/(7 pi h^2), 3/(2 pi h^3) in 1, 2, 3 dimensions.
/// Islam, Rahman & Hayano (2020) print 1.5 - q^2 + 0.5 q^3 in their Eq. 4: that misprint integrates to
/// about 2.79 in 2-D and jumps at q = 1 (see `paper_eq4_misprint` below and the kernel_consistency case).
#include <sph/core/types.hpp>

namespace sph {

template <int Dim>
class CubicSpline {
 public:
  static constexpr const char* name = "cubic_spline";
  static constexpr Real support_factor = 2.0;  ///< support radius = 2 h

  explicit CubicSpline(Real h) : h_(h), inv_h_(1.0 / h), alpha_(normalisation(h)) {}

  Real h() const { return h_; }
  Real support() const { return support_factor * h_; }

  /// Kernel value W(r, h).
  [[gnu::always_inline]] Real W(Real r) const {
    const Real q = r * inv_h_;
    if (q < 1.0) return alpha_ * (2.0 / 3.0 - q * q + 0.5 * q * q * q);
    if (q < 2.0) {
      const Real t = 2.0 - q;
      return alpha_ * t * t * t / 6.0;
    }
    return 0.0;
  }

  /// Radial derivative dW/dr.
  [[gnu::always_inline]] Real dWdr(Real r) const {
    const Real q = r * inv_h_;
    if (q < 1.0) return alpha_ * inv_h_ * (-2.0 * q + 1.5 * q * q);
    if (q < 2.0) {
      const Real t = 2.0 - q;
      return -alpha_ * inv_h_ * 0.5 * t * t;
    }
    return 0.0;
  }

  /// (dW/dr)/r, finite at r = 0; the gradient is grad_i W_ij = x_ij * dWdr_over_r(r_ij).
  [[gnu::always_inline]] Real dWdr_over_r(Real r) const {
    const Real q = r * inv_h_;
    if (q < 1.0) return alpha_ * inv_h_ * inv_h_ * (-2.0 + 1.5 * q);
    if (q < 2.0) {
      const Real t = 2.0 - q;
      return -alpha_ * inv_h_ * inv_h_ * 0.5 * t * t / q;
    }
    return 0.0;
  }

  /// Gradient with respect to x_i of W(|x_i - x_j|), given x_ij = x_i - x_j.
  [[gnu::always_inline]] Vec<Dim> gradW(const Vec<Dim>& xij, Real r) const { return xij * dWdr_over_r(r); }

  static Real normalisation(Real h) {
    if constexpr (Dim == 1) return 1.0 / h;
    if constexpr (Dim == 2) return 15.0 / (7.0 * pi * h * h);
    if constexpr (Dim == 3) return 3.0 / (2.0 * pi * h * h * h);
  }

  /// The kernel as printed in Islam et al. (2020) Eq. 4 (inner branch 1.5 - q^2 + 0.5 q^3), kept only so
  /// that the verification report can show what the misprint integrates to. Never used by the solver.
  Real paper_eq4_misprint(Real r) const {
    const Real q = r * inv_h_;
    if (q < 1.0) return alpha_ * (1.5 - q * q + 0.5 * q * q * q);
    return W(r);
  }

 private:
  Real h_, inv_h_, alpha_;
};

}  // namespace sph
