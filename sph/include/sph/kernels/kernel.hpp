#pragma once
/// Run-time choice of a kernel by name, resolved once outside the pair loop.
///
/// `Kernel<Dim>` is a std::variant of the concrete kernels; hot loops call `std::visit` once and then
/// run with the concrete type, so the pair loop is never dispatched per pair.
#include <sph/kernels/cubic_spline.hpp>
#include <sph/kernels/wendland_c2.hpp>

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>

namespace sph {

template <int Dim>
using Kernel = std::variant<CubicSpline<Dim>, WendlandC2<Dim>>;

inline constexpr std::array<std::string_view, 2> kernel_names{"cubic_spline", "wendland_c2"};

/// Make a kernel from its name; an unknown name is an error listing the valid ones.
template <int Dim>
Kernel<Dim> make_kernel(std::string_view name, Real h) {
  if (!(h > 0.0)) throw std::invalid_argument("kernel smoothing length h must be > 0, got " + std::to_string(h));
  if (name == "cubic_spline") return CubicSpline<Dim>(h);
  if (name == "wendland_c2") return WendlandC2<Dim>(h);
  throw std::invalid_argument("unknown kernel '" + std::string(name) + "'; valid kernels: cubic_spline, wendland_c2");
}

template <int Dim>
Real support_radius(const Kernel<Dim>& k) {
  return std::visit([](const auto& kk) { return kk.support(); }, k);
}

}  // namespace sph
