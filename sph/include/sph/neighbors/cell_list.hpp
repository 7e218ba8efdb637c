#pragma once
/// Uniform cell-linked list: bins the particles of one set into cubic cells at least as wide as the
/// search radius, then builds CSR neighbour lists for any set of query points against it in O(N).
///
/// Several sets may search each other (water in soil, fluid against walls): build a CellList over the
/// source set once per step, and call `build_neighbors` with each destination set's positions.
/// Reference for the method: Hockney R.W. & Eastwood J.W. (1988), Computer Simulation Using Particles,
/// section 8-4 (chaining mesh); CSR layout as in Cabana's neighbour lists.
#include <sph/core/types.hpp>
#include <sph/neighbors/domain.hpp>
#include <sph/neighbors/neighbor_list.hpp>

#include <array>
#include <vector>

namespace sph {

template <int Dim>
class CellList {
 public:
  /// Bin `positions` into cells of width >= `radius` covering `domain`. Points outside a non-periodic
  /// axis of the domain are clamped into the boundary cell (they are still found, only less efficiently);
  /// detecting particles that leave the domain is the integrator's job.
  CellList(const Domain<Dim>& domain, Real radius, const std::vector<Vec<Dim>>& positions);

  /// Bin a new set of positions (same domain and radius), reusing the storage: the per-step call.
  void rebin(const std::vector<Vec<Dim>>& positions);

  /// Neighbours among the binned points of every query point (r < radius, minimum image).
  NeighborList build_neighbors(const std::vector<Vec<Dim>>& queries) const;
  /// The same into `out`, reusing its storage (no allocation once the lists have reached their size).
  void build_neighbors(const std::vector<Vec<Dim>>& queries, NeighborList& out) const;

  Real radius() const { return radius_; }
  const std::array<Index, Dim>& cells_per_axis() const { return ncell_; }
  Index num_cells() const { return static_cast<Index>(cell_start_.size()) - 1; }
  /// Source ids in cell order: cell c holds sorted_ids()[cell_start()[c] .. cell_start()[c+1]).
  const std::vector<Index>& sorted_ids() const { return sorted_; }
  const std::vector<Index>& cell_start() const { return cell_start_; }
  /// Cell index of a point.
  Index cell_of(const Vec<Dim>& x) const;

 private:
  std::array<Index, Dim> cell_coords(const Vec<Dim>& x) const;
  // Inlined into the build's loop over the queries, so that the sink stays in registers from one query to the next:
  // passed and returned by value through an out-of-line call, it went through the stack, and reading it back
  // whole after the callee had written it field by field stalled the loop (a failed store forward per query).
  template <class Sink>
  [[nodiscard, gnu::always_inline]] inline Sink scan(const Vec<Dim>& xi, Sink sink) const;

  Domain<Dim> domain_;
  Real radius_;
  Vec<Dim> cell_width_;
  std::array<Index, Dim> ncell_{};
  bool any_periodic_ = false;
  std::vector<Index> cell_start_;                ///< size num_cells + 1
  std::vector<Index> cell_;                      ///< cell of each source point (scratch of the binning)
  std::vector<Index> cursor_;                    ///< next free slot of each cell (scratch of the binning)
  std::vector<Index> sorted_;                    ///< source ids sorted by cell
  std::array<std::vector<Real>, Dim> sorted_x_;  ///< source coordinates in cell order, one array per axis
};

/// Convenience: neighbours of `queries` among `sources` within `radius`.
template <int Dim>
NeighborList find_neighbors(const Domain<Dim>& domain, Real radius, const std::vector<Vec<Dim>>& queries,
                            const std::vector<Vec<Dim>>& sources) {
  return CellList<Dim>(domain, radius, sources).build_neighbors(queries);
}

}  // namespace sph
