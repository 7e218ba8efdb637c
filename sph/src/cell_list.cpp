#include <sph/neighbors/cell_list.hpp>
#include <sph/scheme/for_each_pair.hpp>

#include <omp.h>

// The vector scan needs AVX-512 F and VL, and FMA so that squared_distance() (domain.hpp) fuses as the vector
// form does; the choice is made when compiling (-march=native on such a processor), not at run time.
#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__FMA__)
#include <immintrin.h>
#define SPH_SCAN_AVX512 1
#else
#define SPH_SCAN_AVX512 0
#endif

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace sph {

template <int Dim>
CellList<Dim>::CellList(const Domain<Dim>& domain, Real radius, const std::vector<Vec<Dim>>& positions)
    : domain_(domain), radius_(radius), any_periodic_(domain.any_periodic()) {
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
  cell_start_.assign(static_cast<std::size_t>(total) + 1, 0);
  rebin(positions);
}

template <int Dim>
void CellList<Dim>::rebin(const std::vector<Vec<Dim>>& positions) {
  // Counting sort of the source points by cell: O(N), stable, so the cell order is deterministic.
  const auto n = positions.size();
  const auto total = cell_start_.size() - 1;
  cell_.resize(n);
  for_each_particle(static_cast<Index>(n), [&](Index j) {
    cell_[static_cast<std::size_t>(j)] = cell_of(positions[static_cast<std::size_t>(j)]);
  });
  std::fill(cell_start_.begin(), cell_start_.end(), 0);
  for (std::size_t j = 0; j < n; ++j) ++cell_start_[static_cast<std::size_t>(cell_[j]) + 1];
  for (std::size_t c = 0; c < total; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  for (auto& axis : sorted_x_) axis.resize(n);
  cursor_.assign(cell_start_.begin(), cell_start_.end() - 1);  // next free slot of each cell
  for (std::size_t j = 0; j < n; ++j) {
    const auto slot = static_cast<std::size_t>(cursor_[static_cast<std::size_t>(cell_[j])]++);
    sorted_[slot] = static_cast<Index>(j);
    for (int d = 0; d < Dim; ++d) sorted_x_[static_cast<std::size_t>(d)][slot] = positions[j][d];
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
      if (periodic[d])
        k = (k % n[d] + n[d]) % n[d];
      else if (k < 0 || k >= n[d])
        inside = false;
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

/// Sinks for `scan`: `one(k)` takes the binned point k (an index into the cell order), `block(k0, mask)` the
/// points k0 + b for every set bit b of an 8-bit mask (the vector scan's output, in ascending order).
namespace {

/// Counts the points (the first pass of a build without a previous list).
struct CountSink {
  Index count = 0;
  void one(Index) { ++count; }
  void block(Index, unsigned mask) { count += std::popcount(mask); }
};

/// Writes the source ids of the points to consecutive places from `out`, while `count < capacity`; counts all.
/// A block may also write scratch in up to 7 places after its last id, never at or past `capacity`: the next ids
/// of the same sink overwrite it, and what is left after the sink's last id lies outside every row (a hint
/// region's tail, which the close-up does not copy, or nothing, where the capacity is the row's length).
struct WriteSink {
  const Index* sorted;
  Index* out;
  std::int64_t capacity;
  std::int64_t count = 0;
  void one(Index k) {
    if (count < capacity) out[count] = sorted[k];
    ++count;
  }
  void block(Index k0, unsigned mask) {
#if SPH_SCAN_AVX512
    if (count + 8 <= capacity) {
      // Compressed in a register and stored whole: a compress-store straight to memory is microcoded on some
      // processors (AMD Zen 4), and on this one (AMD EPYC, family 1Ah) that version was at times slower than the
      // scalar scan.
      static_assert(std::is_same_v<Index, std::int32_t>, "the ids are moved as 32-bit lanes");
      const auto m = static_cast<__mmask8>(mask);
      const __m256i ids = _mm256_maskz_compress_epi32(m, _mm256_maskz_loadu_epi32(m, sorted + k0));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + count), ids);
      count += std::popcount(mask);
      return;
    }
#endif
    for (; mask != 0; mask &= mask - 1) one(k0 + std::countr_zero(mask));
  }
};

}  // namespace

/// Hands every binned point k (index into the cell order) within the radius of xi to `sink` and returns it, in
/// ascending cell order and, within a cell, in binning order. An interior cell (one cell away from every end of every
/// axis) has all 3^Dim neighbour cells without wrapping, and the three cells along axis 0 are consecutive in
/// the cell order: they are scanned as one run (the same points in the same order as cell by cell).
/// In a domain without a periodic axis, and where the compiler targets AVX-512, a run tests eight points at a time
/// and hands the sink a mask: the same points in the same order as the scalar loop, which takes 8 times the
/// instructions and a data-dependent branch per point (timings: benchmarks/README.md).
/// Both round |d|^2 as squared_distance() does, so points at exactly the radius fall alike; the unit tests
/// compare the lists with a brute-force search on random points and on lattices on the cells' edges.
template <int Dim>
template <class Sink>
inline Sink CellList<Dim>::scan(const Vec<Dim>& xi, Sink sink) const {
  // The sink is a local copy and the coordinate arrays are local pointers, so that the loop keeps them in
  // registers: through a reference, the count lived in memory, reloaded and stored after every block's store
  // (which may alias anything), and that chain took 15 % of the scan's time.
  const Real r2 = radius_ * radius_;
  const Real* xs[Dim];
  for (int d = 0; d < Dim; ++d) xs[d] = sorted_x_[static_cast<std::size_t>(d)].data();
  auto run = [&](Index k0, Index k1) {
#if SPH_SCAN_AVX512
    if (!any_periodic_) {
      __m512d xi_v[Dim];
      for (int d = 0; d < Dim; ++d) xi_v[d] = _mm512_set1_pd(xi[d]);
      const __m512d rr = _mm512_set1_pd(r2);
      for (Index k = k0; k < k1; k += 8) {
        const auto left = static_cast<unsigned>(std::min<Index>(8, k1 - k));
        const auto load = static_cast<__mmask8>((1u << left) - 1u);
        __m512d delta[Dim];
        for (int d = 0; d < Dim; ++d) delta[d] = _mm512_sub_pd(xi_v[d], _mm512_maskz_loadu_pd(load, xs[d] + k));
        __m512d d2 = _mm512_mul_pd(delta[0], delta[0]);  // rounded as squared_distance() is
        for (int d = 1; d < Dim; ++d) d2 = _mm512_fmadd_pd(delta[d], delta[d], d2);
        const unsigned mask = _mm512_mask_cmp_pd_mask(load, d2, rr, _CMP_LT_OQ);
        if (mask != 0) sink.block(k, mask);
      }
      return;
    }
#endif
    for (Index k = k0; k < k1; ++k) {
      Vec<Dim> xj;
      for (int d = 0; d < Dim; ++d) xj[d] = xs[d][k];
      const Real d2 = squared_distance<Dim>(any_periodic_ ? domain_.displacement(xi, xj) : Vec<Dim>(xi - xj));
      if (d2 < r2) sink.one(k);
    }
  };
  const auto c = cell_coords(xi);
  bool interior = true;
  for (int d = 0; d < Dim; ++d) interior = interior && c[d] >= 1 && c[d] + 2 <= ncell_[d];
  const Index* start = cell_start_.data();
  if (interior) {
    Index id = 0;
    for (int d = Dim - 1; d >= 0; --d) id = id * ncell_[d] + c[d];
    if constexpr (Dim == 1) {
      run(start[id - 1], start[id + 2]);
    } else if constexpr (Dim == 2) {
      for (int dy = -1; dy <= 1; ++dy) {
        const Index row = id + dy * ncell_[0];
        run(start[row - 1], start[row + 2]);
      }
    } else {
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy) {
          const Index row = id + (dz * ncell_[1] + dy) * ncell_[0];
          run(start[row - 1], start[row + 2]);
        }
    }
    return sink;
  }
  std::array<Index, 27> cells{};
  const int nc = stencil<Dim>(c, ncell_, domain_.periodic, cells);
  for (int s = 0; s < nc; ++s) {
    const auto cell = static_cast<std::size_t>(cells[static_cast<std::size_t>(s)]);
    run(start[cell], start[cell + 1]);
  }
  return sink;
}

template <int Dim>
NeighborList CellList<Dim>::build_neighbors(const std::vector<Vec<Dim>>& queries) const {
  NeighborList out;
  build_neighbors(queries, out);
  return out;
}

namespace {

/// Sizes `ids` to n for a rebuild that overwrites it. Its old contents are not needed, so storage that is too
/// small is released before the new is taken (no copy, no moment with both), and the new has room for a few per
/// cent of growth, so that the next rebuilds reuse it.
void size_for_rebuild(std::vector<Index>& ids, std::size_t n) {
  if (n > ids.capacity()) {
    std::vector<Index>().swap(ids);
    ids.reserve(n + n / 32 + 4096);
  }
  ids.resize(n);
}

}  // namespace

template <int Dim>
void CellList<Dim>::build_neighbors(const std::vector<Vec<Dim>>& queries, NeighborList& out) const {
  const auto nq = static_cast<Index>(queries.size());
  auto& offsets = out.mutable_offsets();
  auto& ids = out.mutable_ids();
  // The ids are written in place, with no buffer per thread: each thread fills a region of `ids` sized from the
  // same rows of the previous build (the list being rebuilt, when it had nq rows) plus a margin, and the regions
  // are then closed up in order. The first build of a list, or one whose rows outgrew a region, counts the rows
  // first and writes each at its final place. Either way row i is the same for any number of threads.
  const bool hint = offsets.size() == static_cast<std::size_t>(nq) + 1 && offsets.front() == 0 &&
                    offsets.back() == static_cast<Index>(ids.size());
  const int nt = nq >= parallel_threshold ? omp_get_max_threads() : 1;
  auto block = [nq](int t, int team) {  // the rows [i0, i1) of thread t
    return std::pair<Index, Index>{static_cast<Index>(static_cast<std::int64_t>(nq) * t / team),
                                   static_cast<Index>(static_cast<std::int64_t>(nq) * (t + 1) / team)};
  };
  if (hint) {
    std::vector<std::int64_t> start(static_cast<std::size_t>(nt) + 1, 0);  // 64-bit: the margins may pass 2^31
    std::vector<Index> used(static_cast<std::size_t>(nt), 0);
    bool overflow = false, too_long = false;
    int team_size = 1;
#pragma omp parallel num_threads(nt) reduction(|| : overflow)
    {
      const int t = omp_get_thread_num(), team = omp_get_num_threads();  // team < nt inside another region
#pragma omp single
      {
        team_size = team;
        for (int b = 0; b < team; ++b) {
          const auto [i0, i1] = block(b, team);
          const std::int64_t previous =
              std::max<std::int64_t>(0, offsets[static_cast<std::size_t>(i1)] - offsets[static_cast<std::size_t>(i0)]);
          start[static_cast<std::size_t>(b) + 1] = start[static_cast<std::size_t>(b)] + previous + previous / 32 + 1024;
        }
        too_long = start[static_cast<std::size_t>(team)] > std::numeric_limits<Index>::max();
        if (!too_long) size_for_rebuild(ids, static_cast<std::size_t>(start[static_cast<std::size_t>(team)]));
      }  // implicit barrier: every region is sized before any row is written
      const auto [i0, i1] = block(t, team);
      Index* region = too_long ? nullptr : ids.data() + start[static_cast<std::size_t>(t)];
      const std::int64_t capacity =
          too_long ? 0 : start[static_cast<std::size_t>(t) + 1] - start[static_cast<std::size_t>(t)];
      WriteSink sink{sorted_.data(), region, capacity};
      for (Index i = too_long ? i1 : i0; i < i1; ++i) {
        sink = scan(queries[static_cast<std::size_t>(i)], sink);
        offsets[static_cast<std::size_t>(i) + 1] = static_cast<Index>(sink.count);  // region-local for now
      }
      used[static_cast<std::size_t>(t)] = static_cast<Index>(sink.count);
      overflow = too_long || sink.count > capacity;
    }
    if (!overflow) {
      Index base = 0;
      for (int t = 0; t < team_size; ++t) {  // in order: a region only moves down, onto rows already moved
        const auto [i0, i1] = block(t, team_size);
        const auto from = static_cast<Index>(start[static_cast<std::size_t>(t)]);
        const Index n = used[static_cast<std::size_t>(t)];
        if (from != base) std::copy(ids.begin() + from, ids.begin() + from + n, ids.begin() + base);
        if (base != 0)
          for (Index i = i0; i < i1; ++i) offsets[static_cast<std::size_t>(i) + 1] += base;
        base += n;
      }
      offsets[0] = 0;
      ids.resize(static_cast<std::size_t>(base));
      return;
    }
  }
  // Count, then write every row at its final place.
  offsets.assign(static_cast<std::size_t>(nq) + 1, 0);
  for_each_particle(nq, [&](Index i) {
    offsets[static_cast<std::size_t>(i) + 1] = scan(queries[static_cast<std::size_t>(i)], CountSink{}).count;
  });
  for (std::size_t i = 0; i < static_cast<std::size_t>(nq); ++i) offsets[i + 1] += offsets[i];
  size_for_rebuild(ids, static_cast<std::size_t>(offsets.back()));
  for_each_particle(nq, [&](Index i) {
    const auto row = static_cast<std::size_t>(i);
    static_cast<void>(
        scan(queries[row], WriteSink{sorted_.data(), ids.data() + offsets[row], offsets[row + 1] - offsets[row]}));
  });
}

template class CellList<1>;
template class CellList<2>;
template class CellList<3>;

}  // namespace sph
