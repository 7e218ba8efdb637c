#pragma once
/// Neighbour lists in compressed sparse row (CSR) form.
///
/// Row i lists every source particle j with |x_i - x_j| < radius (strictly), measured with the
/// domain's minimum-image displacement. When the destination and source are the same set, i itself is
/// in its own row (r = 0): density summation and Shepard filters need it, and gradient terms vanish for
/// it. Rows are in the deterministic order of the cell scan, independent of the thread count.
#include <sph/core/types.hpp>

#include <cassert>
#include <vector>

namespace sph {

class NeighborList {
 public:
  NeighborList() = default;
  NeighborList(std::vector<Index> offsets, std::vector<Index> ids)
      : offsets_(std::move(offsets)), ids_(std::move(ids)) {}

  Index size() const { return offsets_.empty() ? 0 : static_cast<Index>(offsets_.size() - 1); }
  Index num_neighbors(Index i) const { return offsets_[i + 1] - offsets_[i]; }
  Index neighbor(Index i, Index k) const {
    assert(k >= 0 && k < num_neighbors(i));
    return ids_[offsets_[i] + k];
  }
  /// Pointer to the first id of row i (row length num_neighbors(i)).
  const Index* row(Index i) const { return ids_.data() + offsets_[i]; }
  Index total() const { return static_cast<Index>(ids_.size()); }

  const std::vector<Index>& offsets() const { return offsets_; }
  const std::vector<Index>& ids() const { return ids_; }
  std::vector<Index>& mutable_offsets() { return offsets_; }
  std::vector<Index>& mutable_ids() { return ids_; }

 private:
  std::vector<Index> offsets_;
  std::vector<Index> ids_;
};

}  // namespace sph
