#pragma once
/// Basic numeric types shared by the whole library.
///
/// `Real` is double by default. A 2-D code still carries a full 3x3 stress (plane strain keeps
/// sigma_zz), so `Tensor3` is always 3x3 whatever the spatial dimension.
#include <Eigen/Core>

#include <cstddef>
#include <cstdint>

namespace sph {

using Real = double;
using Index = std::int32_t;  ///< particle index; 2^31 particles is far beyond a 2-core machine

template <int Dim>
using Vec = Eigen::Matrix<Real, Dim, 1>;

template <int Dim>
using Mat = Eigen::Matrix<Real, Dim, Dim>;

/// Full 3x3 tensor (stress, strain rate, spin), stored also in 2-D plane strain.
using Tensor3 = Eigen::Matrix<Real, 3, 3>;

/// Embed a Dim x Dim tensor into the upper-left block of a 3x3 tensor (zero elsewhere).
template <int Dim>
Tensor3 embed(const Mat<Dim>& a) {
  Tensor3 t = Tensor3::Zero();
  t.template topLeftCorner<Dim, Dim>() = a;
  return t;
}

inline constexpr Real pi = 3.14159265358979323846264338327950288;

}  // namespace sph
