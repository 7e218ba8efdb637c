#pragma once
/// SPH particle approximations of a field and of its gradient on regular lattices, for the
/// approximation_convergence case. With V_j = dd^Dim, W_ij = W(|x_i - x_j|), grad_i W_ij = gradW(x_i - x_j):
///   (1) plain sum        f_i = sum_j V_j f_j W_ij
///   (2) Shepard          f_i = sum_j V_j f_j W_ij / sum_j V_j W_ij            (Shepard 1968)
///   (3) plain gradient   g_i = sum_j V_j (f_j - f_i) grad_i W_ij                (Monaghan 2005, Eq. 2.17 form)
///   (4) corrected        g_i = L_i sum_j V_j (f_j - f_i) grad_i W_ij,
///                        L_i = [sum_j V_j grad_i W_ij (x) (x_j - x_i)]^-1        (Bonet & Lok 1999, CMAME 180:97)
/// A linear f = c + a.x gives sum_j V_j (f_j - f_i) grad_i W_ij = M_i^T a with M_i = sum_j V_j (x_j - x_i) (x)
/// grad_i W_ij, so L_i = (M_i^T)^-1 makes (4) exact for linear fields; for a radial kernel M_i is symmetric.
/// The loops are the library's: neighbours from CellList, sums in for_each_particle_row.
#include <sph/core/types.hpp>
#include <sph/neighbors/cell_list.hpp>
#include <sph/scheme/for_each_pair.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace sph::verify::ac {

/// Cubic lattice of n^Dim points at (k + 1/2) dd, k = -pad .. n + pad - 1 per axis; the points with
/// 0 <= k < n on every axis (inside the box [0, n dd]^Dim) are listed in `inner`.
template <int Dim>
struct Lattice {
  double dd = 0.0;
  std::vector<Vec<Dim>> x;
  std::vector<Index> inner;
  Domain<Dim> domain;
};

template <int Dim>
Lattice<Dim> make_lattice(int n, double dd, int pad) {
  Lattice<Dim> lat;
  lat.dd = dd;
  const int side = n + 2 * pad;
  std::array<int, Dim> k{};
  while (true) {
    Vec<Dim> p;
    bool in = true;
    for (int d = 0; d < Dim; ++d) {
      const int kd = k[static_cast<std::size_t>(d)] - pad;
      p[d] = (kd + 0.5) * dd;
      in = in && kd >= 0 && kd < n;
    }
    if (in) lat.inner.push_back(static_cast<Index>(lat.x.size()));
    lat.x.push_back(p);
    int d = 0;
    while (d < Dim && k[static_cast<std::size_t>(d)] == side - 1) k[static_cast<std::size_t>(d++)] = 0;
    if (d == Dim) break;
    ++k[static_cast<std::size_t>(d)];
  }
  lat.domain.lo = Vec<Dim>::Constant(-pad * dd);
  lat.domain.hi = Vec<Dim>::Constant((n + pad) * dd);
  return lat;
}

/// The four approximations at one particle.
template <int Dim>
struct Approximation {
  double plain = 0.0, shepard = 0.0;
  double pu_error = 0.0;      ///< sum_j V_j W_ij - 1
  double moment_error = 0.0;  ///< max_ab |M_i - I|_ab, M_i = sum_j V_j (x_j - x_i) (x) grad_i W_ij
  Vec<Dim> grad_plain = Vec<Dim>::Zero(), grad_corrected = Vec<Dim>::Zero();
};

/// Evaluate (1)-(4) at the particles `ids` of `lat` (in chunks of `chunk` queries, to bound the memory of the
/// neighbour lists), calling sink(id, approximation) serially in the order of `ids`.
template <int Dim, class K, class Sink>
void approximate(const K& kernel, const Lattice<Dim>& lat, const std::vector<double>& f, const std::vector<Index>& ids,
                 std::size_t chunk, Sink&& sink) {
  const CellList<Dim> cells(lat.domain, kernel.support(), lat.x);
  const double vol = std::pow(lat.dd, Dim);
  std::vector<Vec<Dim>> queries;
  std::vector<Approximation<Dim>> out;
  for (std::size_t begin = 0; begin < ids.size(); begin += chunk) {
    const std::size_t end = std::min(ids.size(), begin + chunk);
    queries.clear();
    for (std::size_t q = begin; q < end; ++q) queries.push_back(lat.x[static_cast<std::size_t>(ids[q])]);
    const NeighborList nl = cells.build_neighbors(queries);
    out.assign(end - begin, Approximation<Dim>{});
    for_each_particle_row(nl, [&](Index q, const Index* row, Index count) {
      const auto i = static_cast<std::size_t>(ids[begin + static_cast<std::size_t>(q)]);
      const Vec<Dim>& xi = lat.x[i];
      const double fi = f[i];
      double s = 0.0, sf = 0.0;
      Vec<Dim> g = Vec<Dim>::Zero();
      Mat<Dim> m = Mat<Dim>::Zero();
      for (Index c = 0; c < count; ++c) {
        const auto j = static_cast<std::size_t>(row[c]);
        const Vec<Dim> xij = xi - lat.x[j];
        const double r = xij.norm(), w = vol * kernel.W(r);
        const Vec<Dim> gw = vol * kernel.gradW(xij, r);
        s += w;
        sf += f[j] * w;
        g += (f[j] - fi) * gw;
        m += (-xij) * gw.transpose();  // (x_j - x_i) (x) grad_i W_ij
      }
      auto& a = out[static_cast<std::size_t>(q)];
      a.plain = sf;
      a.shepard = sf / s;
      a.pu_error = s - 1.0;
      a.moment_error = (m - Mat<Dim>::Identity()).cwiseAbs().maxCoeff();
      a.grad_plain = g;
      a.grad_corrected = m.transpose().inverse() * g;
    });
    for (std::size_t q = begin; q < end; ++q) sink(ids[q], out[q - begin]);
  }
}

/// f = prod_d sin(k x_d + phase_d) (amplitude 1) and its gradient.
template <int Dim>
struct ProductOfSines {
  double k = 0.0;
  std::array<double, 3> phase{};
  double value(const Vec<Dim>& x) const {
    double v = 1.0;
    for (int d = 0; d < Dim; ++d) v *= std::sin(k * x[d] + phase[static_cast<std::size_t>(d)]);
    return v;
  }
  Vec<Dim> gradient(const Vec<Dim>& x) const {
    Vec<Dim> g;
    for (int a = 0; a < Dim; ++a) {
      g[a] = k;
      for (int d = 0; d < Dim; ++d) {
        const double arg = k * x[d] + phase[static_cast<std::size_t>(d)];
        g[a] *= d == a ? std::cos(arg) : std::sin(arg);
      }
    }
    return g;
  }
};

/// Error norms of one approximation over a set of particles: max and root-mean-square.
struct Norms {
  double max = 0.0, sum_sq = 0.0;
  long n = 0;
  void add(double e) {
    max = std::max(max, e);
    sum_sq += e * e;
    ++n;
  }
  double rms() const { return n > 0 ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0; }
};

}  // namespace sph::verify::ac
