#pragma once
/// The one pair loop of the library.
///
/// Gather form: the loop runs over destination particles i, and the functor sums over the neighbours j
/// of i, writing only to i's own outputs. No two threads write the same memory, no atomics are needed,
/// and the summation order of every i is the CSR row order, so results are bit-identical on any number
/// of threads. Reference for the design: Cabana's neighbor_parallel_for (Slattery et al. 2022, JOSS 7:4115).
#include <sph/neighbors/neighbor_list.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace sph {

/// Loops over fewer items than this run on one thread: below it the cost of waking the team exceeds the
/// work (a few microseconds per parallel region, much more when the machine is oversubscribed). Measured on
/// 2 threads: lowering it from 4096 to 1024 made 2500-3200-particle soil cases 1.3-1.8 times faster; 256 gained
/// nothing more.
inline constexpr Index parallel_threshold = 1024;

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
/// Flattened: `fn` and what it calls are inlined into the loop. An out-of-line call per pair (g++ 12 left the
/// soil's force lambda and the kernel's derivative as calls) clobbers every vector register, and the loop then
/// reloads its state from the stack on every pair.
template <class Fn>
[[gnu::flatten]] inline void for_each_neighbor(const NeighborList& nl, Index i, Fn&& fn) {
  const Index* row = nl.row(i);
  const Index m = nl.num_neighbors(i);
  for (Index k = 0; k < m; ++k) fn(row[k]);
}

/// Neighbours evaluated at a time by `accumulate_over_row` and `add_over_row`: one block covers a 2-D row (about 21
/// neighbours at h = 1.2 dx) or a 3-D one (about 57); longer rows take several.
inline constexpr Index pair_block = 64;

/// For each neighbour j of particle i, in row order, `pair(j, t, acc)` with the N reals t[a * pair_block] (a < N)
/// that `term(j, out)` computed for j, the terms computed eight neighbours at a time (SIMD lanes, their fields
/// gathered); returns acc after the last pair. The divisions and square roots of a pair go to the lanes, and the
/// rest of the pair (tensor algebra, branches) stays scalar in `pair`, which adds to acc. `term` writes component a
/// to out[a * pair_block] and must be plain scalar arithmetic (no Eigen expressions, no calls that cannot be inlined,
/// no aggregate it returns or builds from its result: g++ 12 then leaves the loop scalar), capturing by value what it
/// reads. A term may differ from the scalar one in the last bit where the compiler fuses a multiply and an add
/// differently; a square root or a division is correctly rounded in a lane as in scalar code.
/// acc is passed by value and returned, not captured: a sum captured by reference stays in memory, stored and
/// reloaded on every pair (measured: the soil's force loop then waited on that store for a sixth of its samples).
template <int N, class Acc, class Term, class Pair>
[[gnu::flatten]] inline Acc accumulate_over_row(const NeighborList& nl, Index i, Acc acc, Term term, Pair&& pair) {
  alignas(64) Real buf[N * pair_block];  // component a of the k-th term at a * pair_block + k: one array, so that
                                         // out[a * pair_block] stays inside it
  const Index* row = nl.row(i);
  const Index m = nl.num_neighbors(i);
  for (Index k0 = 0; k0 < m; k0 += pair_block) {
    const Index n = std::min(pair_block, m - k0);
    const Index* block = row + k0;
#pragma omp simd simdlen(8)
    for (Index k = 0; k < n; ++k) term(block[k], buf + k);
    for (Index k = 0; k < n; ++k) pair(block[k], static_cast<const Real*>(buf + k), acc);
  }
  return acc;
}

/// acc[a] += t_a(j), a < N, for each neighbour j of particle i, in row order, with the terms computed eight neighbours
/// at a time (`term` as in `accumulate_over_row`). The terms of a block go to a buffer and are then added one by one in
/// row order, so the sum is the sum the scalar loop `for_each_neighbor` takes. What it gains: the scalar pair loops are
/// bound by the divider's and the square root's throughput (several divisions per pair), and the lanes divide several
/// pairs at once (benchmarks/README.md, "Vectorised pair terms").
template <int N, class Term>
[[gnu::flatten]] inline void add_over_row(const NeighborList& nl, Index i, Real* acc, Term term) {
  // The block loop of accumulate_over_row, written out again: expressed through it (the sum as a std::array passed
  // by value, or a pointer captured by the pair function), the water step was 6-9 % slower (2026-12-25).
  alignas(64) Real buf[N * pair_block];
  const Index* row = nl.row(i);
  const Index m = nl.num_neighbors(i);
  for (Index k0 = 0; k0 < m; k0 += pair_block) {
    const Index n = std::min(pair_block, m - k0);
    const Index* block = row + k0;
#pragma omp simd simdlen(8)
    for (Index k = 0; k < n; ++k) term(block[k], buf + k);
    for (Index k = 0; k < n; ++k)
      for (int a = 0; a < N; ++a) acc[a] += buf[a * pair_block + k];
  }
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

/// A split of [0, n) into one contiguous range per thread that follows the measured cost: after each loop the ranges
/// move so that each thread's count is proportional to the speed it had on its range (half way there per loop, so
/// that one noisy measurement does not swing the split). For the loops whose cost per particle varies along the set:
/// in the soil's, the first half of a column (its base, the walls' neighbours, more plastic points) cost one thread
/// 12-31 % more than the other's half, and the other waited. Contiguous ranges keep each thread on roughly the
/// particles that the plain static loops give it, so the data stays in its cache from one phase to the next (chunks
/// dealt round-robin balanced the threads but made the soil's rate loop a third slower: half of what it read had
/// just been written by the other core). Each i is computed whole by one thread, so the results do not depend on the
/// split or on the number of threads.
class AdaptiveSplit {
 public:
  template <class Fn>
  void for_each(Index n, Fn&& fn) {
#ifdef _OPENMP
    const int team = omp_get_max_threads();
    if (n < parallel_threshold || team == 1 || omp_in_parallel()) {
      for (Index i = 0; i < n; ++i) fn(i);
      return;
    }
    if (bounds_.size() != static_cast<std::size_t>(team) + 1) {
      bounds_.resize(static_cast<std::size_t>(team) + 1);
      for (int t = 0; t <= team; ++t) bounds_[static_cast<std::size_t>(t)] = static_cast<double>(t) / team;
    }
    std::vector<double> seconds(static_cast<std::size_t>(team), 0.0);
    std::vector<Index> first(static_cast<std::size_t>(team) + 1);
    for (int t = 0; t <= team; ++t)
      first[static_cast<std::size_t>(t)] = static_cast<Index>(std::lround(bounds_[static_cast<std::size_t>(t)] * n));
    bool whole_team = true;
#pragma omp parallel num_threads(team)
    {
      const int t = omp_get_thread_num();
      if (omp_get_num_threads() != team) {  // fewer threads than asked: an equal static split, no measurement
#pragma omp single
        whole_team = false;
#pragma omp for schedule(static)
        for (Index i = 0; i < n; ++i) fn(i);
      } else {
        const double start = omp_get_wtime();
        for (Index i = first[static_cast<std::size_t>(t)]; i < first[static_cast<std::size_t>(t) + 1]; ++i) fn(i);
        seconds[static_cast<std::size_t>(t)] = omp_get_wtime() - start;
      }
    }
    if (whole_team) rebalance(first, seconds);
#else
    for (Index i = 0; i < n; ++i) fn(i);
#endif
  }

  /// The fraction of [0, n) before thread t's range (t = 0 ... team).
  const std::vector<double>& bounds() const { return bounds_; }

 private:
  void rebalance(const std::vector<Index>& first, const std::vector<double>& seconds) {
    const std::size_t team = seconds.size();
    std::vector<double> speed(team), share(team);
    double total_speed = 0.0;
    for (std::size_t t = 0; t < team; ++t) {
      const auto count = static_cast<double>(first[t + 1] - first[t]);
      if (!(seconds[t] > 0.0) || count == 0.0) return;  // nothing measured: keep the split
      speed[t] = count / seconds[t];
      total_speed += speed[t];
    }
    // Half way to the counts proportional to the speeds; every thread keeps at least half an equal share.
    double total_share = 0.0;
    for (std::size_t t = 0; t < team; ++t) {
      share[t] =
          std::max(0.5 / static_cast<double>(team), 0.5 * (bounds_[t + 1] - bounds_[t] + speed[t] / total_speed));
      total_share += share[t];
    }
    for (std::size_t t = 0; t < team; ++t) bounds_[t + 1] = bounds_[t] + share[t] / total_share;
    bounds_[team] = 1.0;
  }

  std::vector<double> bounds_;
};

/// The largest `fn(i)` over i in [0, n) (0 for n = 0; fn >= 0), parallel. A maximum does not depend on the order
/// in which it is taken, so the result is the same on any number of threads. NaN values are ignored (callers that
/// must see them check the state separately).
template <class Fn>
Real max_over_particles(Index n, Fn&& fn) {
  Real m = 0.0;
#pragma omp parallel for schedule(static) reduction(max : m) if (n >= parallel_threshold)
  for (Index i = 0; i < n; ++i) m = std::max(m, fn(i));
  return m;
}

/// Whether `pred(i)` holds for some i in [0, n), parallel (all i are tested).
template <class Pred>
bool any_particle(Index n, Pred&& pred) {
  bool found = false;
#pragma omp parallel for schedule(static) reduction(|| : found) if (n >= parallel_threshold)
  for (Index i = 0; i < n; ++i) found = found || pred(i);
  return found;
}

}  // namespace sph
