#pragma once
/// The axis-aligned box that bounds a simulation, with optional periodic axes.
///
/// Neighbour search bins particles into cells of this box; a periodic axis wraps both the binning and
/// the pair displacement (minimum image), so a pair loop must take x_ij from `displacement`.
#include <sph/core/types.hpp>

#include <array>
#include <cmath>

namespace sph {

/// |d|^2 as every neighbour decision takes it (the cell list's scan, scalar and vector, and the brute-force
/// reference): d_0^2, then each further square fused onto the sum where the target has FMA (the vector scan
/// requires it), else multiplied and added (a processor without FMA cannot contract, and std::fma would be a
/// library call per candidate). One fixed rounding per build, so that points at exactly the search radius are
/// found or not alike everywhere (a pair there has W = 0 and grad W = 0 anyway).
template <int Dim>
[[gnu::always_inline]] inline Real squared_distance(const Vec<Dim>& d) {
  Real s = d[0] * d[0];
  for (int a = 1; a < Dim; ++a) {
#ifdef __FMA__
    s = std::fma(d[a], d[a], s);
#else
    s = s + d[a] * d[a];
#endif
  }
  return s;
}

template <int Dim>
struct Domain {
  Vec<Dim> lo = Vec<Dim>::Zero();
  Vec<Dim> hi = Vec<Dim>::Ones();
  std::array<bool, Dim> periodic{};  ///< all false by default

  Vec<Dim> length() const { return hi - lo; }

  bool contains(const Vec<Dim>& x) const {
    for (int d = 0; d < Dim; ++d)
      if (!periodic[d] && (x[d] < lo[d] || x[d] > hi[d])) return false;
    return true;
  }

  bool any_periodic() const {
    for (int a = 0; a < Dim; ++a)
      if (periodic[a]) return true;
    return false;
  }

  /// x_i - x_j, wrapped to the nearest periodic image along periodic axes.
  ///
  /// Every pair loop calls this, so it is forced inline, the periodic wrap included: left to itself, g++ 12 made it
  /// an out-of-line call in the soil's force loop, and the call's clobbered registers made the loop reload its state
  /// from the stack on every pair. (The wrap was an out-of-line call until it was measured on a periodic case:
  /// inline, the quick channel_flow ran in 58-62 s instead of 69 s, bit-identical.)
  [[gnu::always_inline]] Vec<Dim> displacement(const Vec<Dim>& xi, const Vec<Dim>& xj) const {
    Vec<Dim> d = xi - xj;
    if (any_periodic()) [[unlikely]]
      for (int a = 0; a < Dim; ++a)
        if (periodic[a]) {
          const Real L = hi[a] - lo[a];
          d[a] -= L * std::nearbyint(d[a] / L);
        }
    return d;
  }

  /// Map a position back into the box along periodic axes.
  Vec<Dim> wrap(Vec<Dim> x) const {
    for (int a = 0; a < Dim; ++a) {
      if (periodic[a]) {
        const Real L = hi[a] - lo[a];
        x[a] -= L * std::floor((x[a] - lo[a]) / L);
      }
    }
    return x;
  }
};

}  // namespace sph
