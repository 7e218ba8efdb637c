#pragma once
/// O(N^2) reference neighbour search. For tests only: it defines what the cell list must return.
#include <sph/neighbors/domain.hpp>
#include <sph/neighbors/neighbor_list.hpp>

#include <vector>

namespace sph {

template <int Dim>
NeighborList brute_force_neighbors(const Domain<Dim>& domain, Real radius, const std::vector<Vec<Dim>>& queries,
                                   const std::vector<Vec<Dim>>& sources) {
  std::vector<Index> offsets{0};
  std::vector<Index> ids;
  const Real r2 = radius * radius;
  for (const auto& xi : queries) {
    for (std::size_t j = 0; j < sources.size(); ++j)
      if (squared_distance<Dim>(domain.displacement(xi, sources[j])) < r2) ids.push_back(static_cast<Index>(j));
    offsets.push_back(static_cast<Index>(ids.size()));
  }
  return NeighborList(std::move(offsets), std::move(ids));
}

}  // namespace sph
