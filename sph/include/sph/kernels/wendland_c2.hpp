#pragma once
/// Wendland C2 kernel with support radius 2h.
///
/// Reference: Wendland H. (1995), Piecewise polynomial, positive definite and compactly supported radial
/// functions of minimal degree, Adv. Comput. Math. 4:389-396; normalisations as in Dehnen W. & Aly H.
/// (2012), MNRAS 425:1068-1082, Table 1, with their support H = 2h. With q = r/h, 0 <= q < 2:
///   1-D:  W = 5/(8h)         (1 - q/2)^3 (1 + 3q/2)
///   2-D:  W = 7/(4 pi h^2)   (1 - q/2)^4 (1 + 2q)
///   3-D:  W = 21/(16 pi h^3) (1 - q/2)^4 (1 + 2q)
#include <sph/core/types.hpp>

namespace sph {

template <int Dim>
class WendlandC2 {
 public:
  static constexpr const char* name = "wendland_c2";
  static constexpr Real support_factor = 2.0;

  explicit WendlandC2(Real h) : h_(h), inv_h_(1.0 / h), alpha_(normalisation(h)) {}

  Real h() const { return h_; }
  Real support() const { return support_factor * h_; }

  [[gnu::always_inline]] Real W(Real r) const {
    const Real q = r * inv_h_;
    if (q >= 2.0) return 0.0;
    const Real t = 1.0 - 0.5 * q;
    if constexpr (Dim == 1)
      return alpha_ * t * t * t * (1.0 + 1.5 * q);
    else
      return alpha_ * t * t * t * t * (1.0 + 2.0 * q);
  }

  [[gnu::always_inline]] Real dWdr(Real r) const { return dWdr_over_r(r) * r; }

  /// (dW/dr)/r, finite at r = 0.
  [[gnu::always_inline]] Real dWdr_over_r(Real r) const {
    const Real q = r * inv_h_;
    if (q >= 2.0) return 0.0;
    const Real t = 1.0 - 0.5 * q;
    // 1-D: d/dq[t^3 (1 + 3q/2)] = -3 q t^2 ;  2-D/3-D: d/dq[t^4 (1 + 2q)] = -5 q t^3
    if constexpr (Dim == 1)
      return -3.0 * alpha_ * inv_h_ * inv_h_ * t * t;
    else
      return -5.0 * alpha_ * inv_h_ * inv_h_ * t * t * t;
  }

  [[gnu::always_inline]] Vec<Dim> gradW(const Vec<Dim>& xij, Real r) const { return xij * dWdr_over_r(r); }

  static Real normalisation(Real h) {
    if constexpr (Dim == 1) return 5.0 / (8.0 * h);
    if constexpr (Dim == 2) return 7.0 / (4.0 * pi * h * h);
    if constexpr (Dim == 3) return 21.0 / (16.0 * pi * h * h * h);
  }

 private:
  Real h_, inv_h_, alpha_;
};

}  // namespace sph
