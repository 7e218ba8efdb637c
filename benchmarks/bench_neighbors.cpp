// Neighbour search: list build (CellList + build_neighbors) and list iteration (pair loop, density-like row
// loop), on square / cubic lattices of N particles with h/dx in {1.2, 1.5} and radius 2h, on 1 and 2 threads.
//
// Arguments: N, 10 h/dx, threads. items_per_second counts particles; "nbr/particle" is the mean row length
// (self included) and "pairs/s" the neighbour entries visited per second. Times are wall-clock (UseRealTime),
// so the thread scaling shows.
#include <sph/kernels/cubic_spline.hpp>
#include <sph/neighbors/cell_list.hpp>
#include <sph/scheme/for_each_pair.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

using sph::Index;
using sph::Real;

void set_threads(int n) {
#ifdef _OPENMP
  omp_set_num_threads(n);
#else
  (void)n;
#endif
}

template <int Dim>
struct Lattice {
  sph::Domain<Dim> domain;
  std::vector<sph::Vec<Dim>> x;
  Real h = 0;
  Real radius = 0;
};

/// About n particles at spacing dx = 1 on a square (2-D) or cubic (3-D) lattice, h = ratio dx, radius 2h.
template <int Dim>
Lattice<Dim> make_lattice(int64_t n, Real ratio) {
  const auto side = static_cast<int>(std::lround(std::pow(static_cast<Real>(n), 1.0 / Dim)));
  Lattice<Dim> lat;
  lat.domain.lo = sph::Vec<Dim>::Zero();
  lat.domain.hi = sph::Vec<Dim>::Constant(side);
  lat.h = ratio;
  lat.radius = 2.0 * ratio;
  std::array<int, Dim> ijk{};
  while (true) {
    sph::Vec<Dim> p;
    for (int d = 0; d < Dim; ++d) p[d] = ijk[static_cast<std::size_t>(d)] + 0.5;
    lat.x.push_back(p);
    int d = 0;
    while (d < Dim && ijk[static_cast<std::size_t>(d)] == side - 1) ijk[static_cast<std::size_t>(d++)] = 0;
    if (d == Dim) break;
    ++ijk[static_cast<std::size_t>(d)];
  }
  return lat;
}

/// The last lattice and its neighbour list, kept between the iteration benchmarks of one configuration.
template <int Dim>
struct Cached {
  int64_t n = -1;
  int64_t ratio10 = -1;
  Lattice<Dim> lat;
  sph::NeighborList nl;
};

template <int Dim>
const Cached<Dim>& cached(int64_t n, int64_t ratio10) {
  static Cached<Dim> c;
  if (c.n != n || c.ratio10 != ratio10) {
    c.nl = sph::NeighborList();
    c.lat = make_lattice<Dim>(n, 0.1 * static_cast<Real>(ratio10));
    c.nl = sph::find_neighbors<Dim>(c.lat.domain, c.lat.radius, c.lat.x, c.lat.x);
    c.n = n;
    c.ratio10 = ratio10;
  }
  return c;
}

void counters(benchmark::State& state, Index particles, Index entries) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * particles);
  state.counters["particles"] = particles;
  state.counters["nbr/particle"] = static_cast<double>(entries) / std::max<Index>(particles, 1);
  state.counters["pairs/s"] =
      benchmark::Counter(static_cast<double>(entries), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = static_cast<double>(state.range(2));
}

/// CellList construction + build_neighbors into a new list, every iteration (counts the rows, then writes them).
template <int Dim>
void BM_NeighborBuild(benchmark::State& state) {
  const auto lat = make_lattice<Dim>(state.range(0), 0.1 * static_cast<Real>(state.range(1)));
  set_threads(static_cast<int>(state.range(2)));
  Index entries = 0;
  for (auto _ : state) {
    const sph::CellList<Dim> cells(lat.domain, lat.radius, lat.x);
    const auto nl = cells.build_neighbors(lat.x);
    entries = nl.total();
    benchmark::DoNotOptimize(nl.ids().data());
    benchmark::ClobberMemory();
  }
  counters(state, static_cast<Index>(lat.x.size()), entries);
}

/// Rebinning and rebuilding into the same cell list and neighbour list, every iteration: what a time step does
/// (the list's rows are written in place, in regions sized from its previous rows).
template <int Dim>
void BM_NeighborRebuild(benchmark::State& state) {
  const auto lat = make_lattice<Dim>(state.range(0), 0.1 * static_cast<Real>(state.range(1)));
  set_threads(static_cast<int>(state.range(2)));
  sph::CellList<Dim> cells(lat.domain, lat.radius, lat.x);
  sph::NeighborList nl;
  cells.build_neighbors(lat.x, nl);
  for (auto _ : state) {
    cells.rebin(lat.x);
    cells.build_neighbors(lat.x, nl);
    benchmark::DoNotOptimize(nl.ids().data());
    benchmark::ClobberMemory();
  }
  counters(state, static_cast<Index>(lat.x.size()), nl.total());
}

/// for_each_pair summing m W(r_ij) into rho_i (the generic pair form).
template <int Dim>
void BM_NeighborIteratePairs(benchmark::State& state) {
  const auto& c = cached<Dim>(state.range(0), state.range(1));
  set_threads(static_cast<int>(state.range(2)));
  const sph::CubicSpline<Dim> k(c.lat.h);
  const auto& x = c.lat.x;
  std::vector<Real> rho(x.size());
  for (auto _ : state) {
    std::fill(rho.begin(), rho.end(), 0.0);
    sph::for_each_pair(c.nl, [&](Index i, Index j) {
      const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
      rho[ui] += k.W((x[ui] - x[uj]).norm());
    });
    benchmark::DoNotOptimize(rho.data());
    benchmark::ClobberMemory();
  }
  counters(state, c.nl.size(), c.nl.total());
}

/// Density summation with the accumulator in a register (for_each_particle_row), m = 1.
template <int Dim>
void BM_NeighborIterateDensity(benchmark::State& state) {
  const auto& c = cached<Dim>(state.range(0), state.range(1));
  set_threads(static_cast<int>(state.range(2)));
  const sph::CubicSpline<Dim> k(c.lat.h);
  const auto& x = c.lat.x;
  std::vector<Real> rho(x.size());
  for (auto _ : state) {
    sph::for_each_particle_row(c.nl, [&](Index i, const Index* row, Index m) {
      const auto& xi = x[static_cast<std::size_t>(i)];
      Real s = 0;
      for (Index q = 0; q < m; ++q) s += k.W((xi - x[static_cast<std::size_t>(row[q])]).norm());
      rho[static_cast<std::size_t>(i)] = s;
    });
    benchmark::DoNotOptimize(rho.data());
    benchmark::ClobberMemory();
  }
  counters(state, c.nl.size(), c.nl.total());
}

template <int Dim>
void register_dim() {
  const std::string d = std::to_string(Dim) + "d";
  for (int64_t n : {1000, 10000, 100000, 1000000}) {
    for (int64_t ratio10 : {12, 15}) {
      // Build and both iteration kinds of one configuration together, so the cached list is reused.
      for (auto [name, fn] : {std::pair{"NeighborBuild/", &BM_NeighborBuild<Dim>},
                              std::pair{"NeighborRebuild/", &BM_NeighborRebuild<Dim>},
                              std::pair{"NeighborIteratePairs/", &BM_NeighborIteratePairs<Dim>},
                              std::pair{"NeighborIterateDensity/", &BM_NeighborIterateDensity<Dim>}}) {
        for (int64_t threads : {1, 2}) {
          auto* b = benchmark::RegisterBenchmark((name + d).c_str(), fn);
          b->Args({n, ratio10, threads})->ArgNames({"N", "h_dx_x10", "threads"});
          b->Unit(n >= 100000 ? benchmark::kMillisecond : benchmark::kMicrosecond)->UseRealTime();
          if (n >= 1000000)
            b->Iterations(Dim == 3 ? 2 : 3);
          else
            b->MinTime(0.2);
        }
      }
    }
  }
}

[[maybe_unused]] const bool registered = [] {
  register_dim<2>();
  register_dim<3>();
  return true;
}();

}  // namespace
