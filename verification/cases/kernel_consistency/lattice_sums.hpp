#pragma once
/// Discrete kernel moments on regular and randomly perturbed lattices, for the kernel_consistency case.
///
/// A block of n_side^Dim particles of volume V = dd^Dim, at k * dd (+ an optional perturbation drawn
/// uniformly from [-a dd, a dd] per component); the moments are evaluated at the interior particles, whose
/// unperturbed position is farther than 2h + 2 a dd + dd from every edge of the block (full support):
///   S_i = sum_j V_j W_ij                      (partition of unity, -> 1)
///   G_i = h * |sum_j V_j grad_i W_ij|         (-> 0)
///   M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij  (-> +I)
/// with grad_i W_ij = kernel.gradW(x_i - x_j, r_ij), the library's convention. Neighbours come from the
/// library's cell list and the sums from for_each_particle_row (the code path the solver uses).
/// Reference for the lattice error these sums show: Quinlan N.J., Basa M. & Lastiwka M. (2006),
/// Truncation error in mesh-free particle methods, Int. J. Numer. Meth. Engng 66:2064-2085.
#include <sph/core/types.hpp>
#include <sph/neighbors/cell_list.hpp>
#include <sph/scheme/for_each_pair.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace sph::verify::kc {

struct LatticeStats {
  double pu_max = 0.0;         ///< max_i |S_i - 1|
  double pu_rms = 0.0;         ///< rms_i (S_i - 1)
  double grad_max = 0.0;       ///< max_i G_i
  double moment_max = 0.0;     ///< max_i max_ab |M_i - I|_ab
  double abs_grad_mean = 0.0;  ///< mean_i h * sum_j V_j |grad_i W_ij| (enters the perturbed-lattice bound)
  double pu_mean = 0.0;        ///< mean_i (S_i - 1), signed
  double m00_mean = 0.0;       ///< mean_i (M_i - I)_00, signed
  int n_interior = 0;
};

/// Particle layers outside the interior block needed for full kernel support.
inline int padding_layers(double support, double dd, double amplitude) {
  return static_cast<int>(std::ceil((support + 2.0 * amplitude * dd) / dd)) + 1;
}

template <int Dim, class K>
LatticeStats lattice_sums(const K& kernel, double dd, int interior_side, double amplitude, std::uint64_t seed) {
  const int pad = padding_layers(kernel.support(), dd, amplitude);
  const int n_side = interior_side + 2 * pad;
  const double h = kernel.h(), vol = std::pow(dd, Dim);

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pert(-amplitude * dd, amplitude * dd);
  std::vector<Vec<Dim>> x, queries;
  std::array<int, Dim> k{};
  while (true) {
    Vec<Dim> p;
    bool interior = true;
    for (int d = 0; d < Dim; ++d) {
      p[d] = k[static_cast<std::size_t>(d)] * dd;
      interior =
          interior && k[static_cast<std::size_t>(d)] >= pad && k[static_cast<std::size_t>(d)] < pad + interior_side;
    }
    if (amplitude > 0.0)
      for (int d = 0; d < Dim; ++d) p[d] += pert(rng);
    x.push_back(p);
    if (interior) queries.push_back(p);
    int d = 0;
    while (d < Dim && k[static_cast<std::size_t>(d)] == n_side - 1) k[static_cast<std::size_t>(d++)] = 0;
    if (d == Dim) break;
    ++k[static_cast<std::size_t>(d)];
  }

  Domain<Dim> domain;
  domain.lo = Vec<Dim>::Constant(-dd);
  domain.hi = Vec<Dim>::Constant(n_side * dd);
  const NeighborList nl = find_neighbors(domain, kernel.support(), queries, x);

  const auto nq = queries.size();
  std::vector<double> s(nq), g(nq), m(nq), a(nq), m00(nq);
  for_each_particle_row(nl, [&](Index q, const Index* row, Index count) {
    const Vec<Dim>& xi = queries[static_cast<std::size_t>(q)];
    double sum_w = 0.0, sum_abs = 0.0;
    Vec<Dim> sum_g = Vec<Dim>::Zero();
    Mat<Dim> mom = Mat<Dim>::Zero();
    for (Index c = 0; c < count; ++c) {
      const Vec<Dim>& xj = x[static_cast<std::size_t>(row[c])];
      const Vec<Dim> xij = xi - xj;
      const double r = xij.norm();
      const Vec<Dim> gw = kernel.gradW(xij, r);
      sum_w += vol * kernel.W(r);
      sum_g += vol * gw;
      sum_abs += vol * gw.norm();
      mom += vol * (-xij) * gw.transpose();
    }
    const auto i = static_cast<std::size_t>(q);
    s[i] = sum_w - 1.0;
    g[i] = h * sum_g.norm();
    m[i] = (mom - Mat<Dim>::Identity()).cwiseAbs().maxCoeff();
    m00[i] = mom(0, 0) - 1.0;
    a[i] = h * sum_abs;
  });

  LatticeStats st;
  st.n_interior = static_cast<int>(nq);
  for (std::size_t i = 0; i < nq; ++i) {  // serial reduction: the same bits on any thread count
    st.pu_max = std::max(st.pu_max, std::abs(s[i]));
    st.pu_rms += s[i] * s[i];
    st.grad_max = std::max(st.grad_max, g[i]);
    st.moment_max = std::max(st.moment_max, m[i]);
    st.abs_grad_mean += a[i];
    st.pu_mean += s[i];
    st.m00_mean += m00[i];
  }
  st.pu_rms = std::sqrt(st.pu_rms / static_cast<double>(nq));
  st.abs_grad_mean /= static_cast<double>(nq);
  st.pu_mean /= static_cast<double>(nq);
  st.m00_mean /= static_cast<double>(nq);
  return st;
}

}  // namespace sph::verify::kc
