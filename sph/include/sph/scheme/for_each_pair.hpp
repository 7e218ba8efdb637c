#pragma once
/// The one pair loop of the library.
///
/// Gather form: the loop runs over destination particles i, and the functor sums over the neighbours j
/// of i, writing only to i's own outputs. No two threads write the same memory, no atomics are needed,
/// and the summation order of every i is the CSR row order, so results are bit-identical on any number
/// of threads. Reference for the design: Cabana's neighbor_parallel_for (Slattery et al. 2022, JOSS 7:4115).
#include <sph/neighbors/neighbor_list.hpp>

namespace sph {

/// Loops over fewer items than this run on one thread: below it the cost of waking the team exceeds the
/// work (a few microseconds per parallel region, much more when the machine is oversubscribed).
inline constexpr Index parallel_threshold = 4096;

/// Calls `pair(i, j)` for every neighbour j of every i, in row order; parallel over i.
template <class PairFn>
void for_each_pair(const NeighborList& nl, PairFn&& pair) {
  const Index n = nl.size();
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (Index i = 0; i < n; ++i) {
    const Index* row = nl.row(i);
    const Index m = nl.num_neighbors(i);
    for (Index k = 0; k < m; ++k) pair(i, row[k]);
  }
}

/// Calls `fn(j)` for each neighbour j of particle i, in row order (the inner loop of a gather term).
template <class Fn>
inline void for_each_neighbor(const NeighborList& nl, Index i, Fn&& fn) {
  const Index* row = nl.row(i);
  const Index m = nl.num_neighbors(i);
  for (Index k = 0; k < m; ++k) fn(row[k]);
}

/// Calls `particle(i, row, count)` once per destination particle: the functor loops over its own row
/// and keeps its accumulators in registers (the form hot physics terms use).
template <class ParticleFn>
void for_each_particle_row(const NeighborList& nl, ParticleFn&& particle) {
  const Index n = nl.size();
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (Index i = 0; i < n; ++i) particle(i, nl.row(i), nl.num_neighbors(i));
}

/// Calls `fn(i)` for i in [0, n), parallel (per-particle updates: EOS, integrator, constitutive law).
template <class Fn>
void for_each_particle(Index n, Fn&& fn) {
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (Index i = 0; i < n; ++i) fn(i);
}

}  // namespace sph
