#include <sph/neighbors/cell_list.hpp>
#include <sph/scheme/for_each_pair.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace sph {

template <int Dim>
CellList<Dim>::CellList(const Domain<Dim>& domain, Real radius, const std::vector<Vec<Dim>>& positions)
    : domain_(domain), radius_(radius), positions_(&positions) {
  if (!(radius > 0.0)) throw std::invalid_argument("CellList: search radius must be > 0");
  Index total = 1;
  for (int d = 0; d < Dim; ++d) {
    const Real L = domain.hi[d] - domain.lo[d];
    if (!(L > 0.0)) {
      std::ostringstream msg;
      msg << "CellList: domain axis " << d << " has non-positive length " << L;
      throw std::invalid_argument(msg.str());
    }
    if (domain.periodic[d] && L < 2.0 * radius) {
      std::ostringstream msg;
      msg << "CellList: periodic axis " << d << " of length " << L << " is shorter than twice the search radius "
          << radius << "; a particle would meet its own image";
      throw std::invalid_argument(msg.str());
    }
    // On a periodic axis the cells must tile the period exactly; elsewhere cells may overhang hi.
    // The cells are wider than the radius by a few rounding errors of the cell coordinate (a few ulps of
    // ncell): with cells exactly `radius` wide, two points on lattice nodes at a distance that rounds to just
    // below the radius could be binned two cells apart and missed.
    const Real margin = 1.0 + 8.0 * (std::floor(L / radius) + 2.0) * std::numeric_limits<Real>::epsilon();
    ncell_[d] = std::max<Index>(1, static_cast<Index>(std::floor(L / (radius * margin))));
    cell_width_[d] = L / static_cast<Real>(ncell_[d]);
    total *= ncell_[d];
  }

  // Counting sort of the source points by cell: O(N), stable, so the cell order is deterministic.
  const auto n = positions.size();
  std::vector<Index> cell(n);
  cell_start_.assign(static_cast<std::size_t>(total) + 1, 0);
  for (std::size_t j = 0; j < n; ++j) {
    cell[j] = cell_of(positions[j]);
    ++cell_start_[static_cast<std::size_t>(cell[j]) + 1];
  }
  for (std::size_t c = 0; c < static_cast<std::size_t>(total); ++c) cell_start_[c + 1] += cell_start_[c];
  std::vector<Index> fill(cell_start_.begin(), cell_start_.end() - 1);
  sorted_.resize(n);
  sorted_x_.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const auto slot = static_cast<std::size_t>(fill[static_cast<std::size_t>(cell[j])]++);
    sorted_[slot] = static_cast<Index>(j);
    sorted_x_[slot] = positions[j];
  }
}

template <int Dim>
std::array<Index, Dim> CellList<Dim>::cell_coords(const Vec<Dim>& x) const {
  std::array<Index, Dim> c{};
  for (int d = 0; d < Dim; ++d) {
    Real t = (x[d] - domain_.lo[d]) / cell_width_[d];
    if (domain_.periodic[d]) t -= static_cast<Real>(ncell_[d]) * std::floor(t / static_cast<Real>(ncell_[d]));
    // NaN positions land in cell 0; the integrator reports them, the search must only not crash.
    Index k = std::isfinite(t) ? static_cast<Index>(std::floor(t)) : 0;
    c[d] = std::clamp<Index>(k, 0, ncell_[d] - 1);
  }
  return c;
}

template <int Dim>
Index CellList<Dim>::cell_of(const Vec<Dim>& x) const {
  const auto c = cell_coords(x);
  Index id = 0;
  for (int d = Dim - 1; d >= 0; --d) id = id * ncell_[d] + c[d];
  return id;
}

namespace {

/// The distinct cells within one cell of `c` (3^Dim at most; fewer where a periodic axis has < 3 cells
/// or a non-periodic axis ends). Written in ascending cell order for a deterministic scan.
template <int Dim>
int stencil(const std::array<Index, Dim>& c, const std::array<Index, Dim>& n, const std::array<bool, Dim>& periodic,
            std::array<Index, 27>& out) {
  int count = 0;
  std::array<Index, Dim> off{};
  off.fill(-1);
  while (true) {
    Index id = 0;
    bool inside = true;
    for (int d = Dim - 1; d >= 0; --d) {
      Index k = c[d] + off[d];
      if (periodic[d]) k = (k % n[d] + n[d]) % n[d];
      else if (k < 0 || k >= n[d]) inside = false;
      id = id * n[d] + k;
    }
    if (inside && std::find(out.begin(), out.begin() + count, id) == out.begin() + count) out[count++] = id;
    int d = 0;
    while (d < Dim && off[d] == 1) off[d++] = -1;
    if (d == Dim) break;
    ++off[d];
  }
  std::sort(out.begin(), out.begin() + count);
  return count;
}

}  // namespace

template <int Dim>
NeighborList CellList<Dim>::build_neighbors(const std::vector<Vec<Dim>>& queries) const {
  const auto nq = static_cast<Index>(queries.size());
  const Real r2 = radius_ * radius_;
  std::vector<Index> offsets(static_cast<std::size_t>(nq) + 1, 0);

  bool any_periodic = false;
  for (int d = 0; d < Dim; ++d) any_periodic = any_periodic || domain_.periodic[d];

  // Visit every candidate of query i; `emit(slot_j)` is called for each one within the radius.
  auto scan = [&](Index i, auto&& emit) {
    const Vec<Dim>& xi = queries[static_cast<std::size_t>(i)];
    std::array<Index, 27> cells{};
    const int nc = stencil<Dim>(cell_coords(xi), ncell_, domain_.periodic, cells);
    for (int s = 0; s < nc; ++s) {
      const auto c = static_cast<std::size_t>(cells[static_cast<std::size_t>(s)]);
      for (Index k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const Vec<Dim>& xj = sorted_x_[static_cast<std::size_t>(k)];
        const Real d2 = any_periodic ? domain_.displacement(xi, xj).squaredNorm() : (xi - xj).squaredNorm();
        if (d2 < r2) emit(k);
      }
    }
  };

  // Pass 1: count; pass 2: fill. Each row is written by one thread only: identical for any thread count.
#pragma omp parallel for schedule(static) if (nq >= parallel_threshold)
  for (Index i = 0; i < nq; ++i) {
    Index count = 0;
    scan(i, [&](Index) { ++count; });
    offsets[static_cast<std::size_t>(i) + 1] = count;
  }
  for (Index i = 0; i < nq; ++i) offsets[static_cast<std::size_t>(i) + 1] += offsets[static_cast<std::size_t>(i)];
  std::vector<Index> ids(static_cast<std::size_t>(offsets.back()));
#pragma omp parallel for schedule(static) if (nq >= parallel_threshold)
  for (Index i = 0; i < nq; ++i) {
    Index at = offsets[static_cast<std::size_t>(i)];
    scan(i, [&](Index k) { ids[static_cast<std::size_t>(at++)] = sorted_[static_cast<std::size_t>(k)]; });
  }
  return NeighborList(std::move(offsets), std::move(ids));
}

template class CellList<1>;
template class CellList<2>;
template class CellList<3>;

}  // namespace sph
