// CellList / find_neighbors against the O(N^2) reference, periodic axes, edge cases and thread determinism.
#include <sph/kernels/cubic_spline.hpp>
#include <sph/neighbors/brute_force.hpp>
#include <sph/neighbors/cell_list.hpp>
#include <sph/scheme/for_each_pair.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

using sph::Index;
using sph::NeighborList;
using sph::Real;
using ::testing::HasSubstr;

template <int Dim>
using Points = std::vector<sph::Vec<Dim>>;

template <int Dim>
sph::Domain<Dim> box(Real lo, Real hi, std::array<bool, Dim> periodic = {}) {
  sph::Domain<Dim> d;
  d.lo = sph::Vec<Dim>::Constant(lo);
  d.hi = sph::Vec<Dim>::Constant(hi);
  d.periodic = periodic;
  return d;
}

template <int Dim>
Points<Dim> random_points(std::size_t n, const sph::Domain<Dim>& dom, unsigned seed, Real margin = 0.0) {
  std::mt19937_64 gen(seed);
  Points<Dim> p(n);
  for (auto& x : p)
    for (int d = 0; d < Dim; ++d) {
      std::uniform_real_distribution<Real> u(dom.lo[d] - margin, dom.hi[d] + margin);
      x[d] = u(gen);
    }
  return p;
}

std::vector<Index> sorted_row(const NeighborList& nl, Index i) {
  std::vector<Index> r(nl.row(i), nl.row(i) + nl.num_neighbors(i));
  std::sort(r.begin(), r.end());
  return r;
}

/// Same rows as the reference: counts per row, then sorted ids per row; and no id twice in a row.
void expect_same_lists(const NeighborList& got, const NeighborList& ref, const std::string& what) {
  ASSERT_EQ(got.size(), ref.size()) << what;
  EXPECT_EQ(got.total(), ref.total()) << what;
  int bad_rows = 0;
  for (Index i = 0; i < ref.size() && bad_rows < 5; ++i) {
    const auto g = sorted_row(got, i), r = sorted_row(ref, i);
    if (got.num_neighbors(i) != ref.num_neighbors(i) || g != r) {
      ++bad_rows;
      ADD_FAILURE() << what << ": row " << i << " has " << got.num_neighbors(i) << " neighbours, reference has "
                    << ref.num_neighbors(i) << ": " << ::testing::PrintToString(g) << " vs "
                    << ::testing::PrintToString(r);
    }
    EXPECT_TRUE(std::adjacent_find(g.begin(), g.end()) == g.end()) << what << ": duplicate id in row " << i;
  }
}

template <int Dim>
void compare(const sph::Domain<Dim>& dom, Real radius, const Points<Dim>& queries, const Points<Dim>& sources,
             const std::string& what) {
  const auto ref = sph::brute_force_neighbors<Dim>(dom, radius, queries, sources);
  const auto got = sph::find_neighbors<Dim>(dom, radius, queries, sources);
  expect_same_lists(got, ref, what);
}

template <class T>
class NeighborsTest : public ::testing::Test {};

template <int D>
using DimC = std::integral_constant<int, D>;
using Dims = ::testing::Types<DimC<1>, DimC<2>, DimC<3>>;

class DimNames {
 public:
  template <class T>
  static std::string GetName(int) {
    return std::to_string(T::value) + "d";
  }
};

TYPED_TEST_SUITE(NeighborsTest, Dims, DimNames);

TYPED_TEST(NeighborsTest, RandomPointsMatchBruteForce) {
  constexpr int Dim = TypeParam::value;
  const std::size_t n = Dim == 1 ? 300 : 700;
  for (unsigned seed : {1u, 2u, 3u, 17u}) {
    for (Real radius : {0.03, 0.07, 0.15, 0.31}) {
      for (auto [lo, hi] : {std::pair<Real, Real>{0.0, 1.0}, std::pair<Real, Real>{-1.3, 0.77}}) {
        const auto dom = box<Dim>(lo, hi);
        const auto p = random_points<Dim>(n, dom, seed);
        compare<Dim>(
            dom, radius, p, p,
            "seed " + std::to_string(seed) + " radius " + std::to_string(radius) + " lo " + std::to_string(lo));
      }
    }
  }
}

TYPED_TEST(NeighborsTest, SelfIsItsOwnNeighbor) {
  constexpr int Dim = TypeParam::value;
  const auto dom = box<Dim>(0.0, 1.0);
  const auto p = random_points<Dim>(200, dom, 5);
  const auto nl = sph::find_neighbors<Dim>(dom, 0.1, p, p);
  for (Index i = 0; i < nl.size(); ++i) {
    const auto r = sorted_row(nl, i);
    EXPECT_TRUE(std::binary_search(r.begin(), r.end(), i)) << "row " << i;
  }
}

/// Points on a lattice whose nodes lie exactly on cell faces: spacing equal to the radius, and the radius an
/// exact multiple of the spacing. Spacings that are (0.125) and are not (0.1) representable in binary.
TYPED_TEST(NeighborsTest, LatticeOnCellEdges) {
  constexpr int Dim = TypeParam::value;
  for (Real dx : {0.125, 0.1, 0.05}) {
    for (Real lo : {0.0, -0.3, 1.7}) {
      for (int mult : {1, 2, 3}) {
        const int nside = Dim == 3 ? std::min(11, static_cast<int>(1.0 / dx) + 1) : static_cast<int>(1.0 / dx) + 1;
        const Real hi = lo + (nside - 1) * dx;
        const auto dom = box<Dim>(lo, hi);
        Points<Dim> p;
        std::array<int, Dim> ijk{};
        while (true) {
          sph::Vec<Dim> x;
          for (int d = 0; d < Dim; ++d) x[d] = lo + ijk[d] * dx;
          p.push_back(x);
          int d = 0;
          while (d < Dim && ijk[d] == nside - 1) ijk[d++] = 0;
          if (d == Dim) break;
          ++ijk[d];
        }
        const Real radius = mult * dx;
        compare<Dim>(
            dom, radius, p, p,
            "dx " + std::to_string(dx) + " lo " + std::to_string(lo) + " radius " + std::to_string(mult) + " dx");
        // A radius a hair larger than the spacing multiple takes in the lattice neighbours at that distance.
        compare<Dim>(dom, radius * (1.0 + 1e-9), p, p, "radius just above multiple of dx");
      }
    }
  }
}

TYPED_TEST(NeighborsTest, QueriesAgainstADifferentSet) {
  constexpr int Dim = TypeParam::value;
  const auto dom = box<Dim>(-0.5, 1.5);
  for (unsigned seed : {7u, 8u}) {
    const auto sources = random_points<Dim>(Dim == 1 ? 200 : 600, dom, seed);
    const auto queries = random_points<Dim>(Dim == 1 ? 80 : 250, dom, seed + 100);
    for (Real radius : {0.05, 0.2, 0.45}) {
      compare<Dim>(dom, radius, queries, sources, "queries != sources, radius " + std::to_string(radius));
      compare<Dim>(dom, radius, sources, queries, "sources as queries, radius " + std::to_string(radius));
    }
    // Queries (and sources) a little outside a non-periodic box are clamped into the boundary cells and still found.
    const auto outside_q = random_points<Dim>(120, dom, seed + 200, 0.4);
    const auto outside_s = random_points<Dim>(300, dom, seed + 300, 0.4);
    compare<Dim>(dom, 0.2, outside_q, outside_s, "points outside a non-periodic box");
  }
}

TYPED_TEST(NeighborsTest, EmptySourceSet) {
  constexpr int Dim = TypeParam::value;
  const auto dom = box<Dim>(0.0, 1.0);
  const Points<Dim> none;
  const auto queries = random_points<Dim>(50, dom, 3);
  const auto nl = sph::find_neighbors<Dim>(dom, 0.2, queries, none);
  EXPECT_EQ(nl.size(), 50);
  EXPECT_EQ(nl.total(), 0);
  for (Index i = 0; i < nl.size(); ++i) EXPECT_EQ(nl.num_neighbors(i), 0);
  // No queries either: an empty list with a valid offsets array.
  const auto nl0 = sph::find_neighbors<Dim>(dom, 0.2, none, none);
  EXPECT_EQ(nl0.size(), 0);
  EXPECT_EQ(nl0.total(), 0);
  // Sources but no queries.
  const auto nl1 = sph::find_neighbors<Dim>(dom, 0.2, none, queries);
  EXPECT_EQ(nl1.size(), 0);
  EXPECT_EQ(nl1.total(), 0);
}

TYPED_TEST(NeighborsTest, FewerThanThreeCellsPerAxis) {
  constexpr int Dim = TypeParam::value;
  const auto p = random_points<Dim>(Dim == 1 ? 100 : 400, box<Dim>(0.0, 1.0), 11);
  // Non-periodic: one cell (radius > L) and two cells.
  for (Real radius : {0.4, 0.6, 1.2, 3.0}) {
    const auto dom = box<Dim>(0.0, 1.0);
    sph::CellList<Dim> cl(dom, radius, p);
    for (int d = 0; d < Dim; ++d) EXPECT_LE(cl.cells_per_axis()[static_cast<std::size_t>(d)], 2);
    expect_same_lists(cl.build_neighbors(p), sph::brute_force_neighbors<Dim>(dom, radius, p, p),
                      "non-periodic, radius " + std::to_string(radius));
  }
  // Periodic on every axis with two cells (L = 2 r exactly, and L slightly above 2 r).
  for (Real radius : {0.5, 0.45, 0.34}) {
    std::array<bool, Dim> all{};
    all.fill(true);
    const auto dom = box<Dim>(0.0, 1.0, all);
    sph::CellList<Dim> cl(dom, radius, p);
    for (int d = 0; d < Dim; ++d) EXPECT_LE(cl.cells_per_axis()[static_cast<std::size_t>(d)], 2);
    expect_same_lists(cl.build_neighbors(p), sph::brute_force_neighbors<Dim>(dom, radius, p, p),
                      "periodic, radius " + std::to_string(radius));
  }
}

TYPED_TEST(NeighborsTest, OnePeriodicAxis) {
  constexpr int Dim = TypeParam::value;
  constexpr int axis = Dim - 1;  // the last axis is periodic (the only one in 1-D)
  std::array<bool, Dim> per{};
  per[axis] = true;
  const auto dom = box<Dim>(-1.0, 1.0, per);
  for (unsigned seed : {21u, 22u, 23u}) {
    auto p = random_points<Dim>(Dim == 1 ? 200 : 600, dom, seed);
    // Crowd points near both ends of the periodic axis, a few just outside the box on that axis.
    std::mt19937_64 gen(seed);
    std::uniform_real_distribution<Real> edge(0.0, 0.08);
    for (std::size_t k = 0; k < p.size(); k += 3)
      p[k][axis] = (k % 2 ? dom.lo[axis] + edge(gen) : dom.hi[axis] - edge(gen));
    for (std::size_t k = 1; k < p.size(); k += 17) p[k][axis] = dom.hi[axis] + 0.5 * edge(gen);
    for (std::size_t k = 2; k < p.size(); k += 19) p[k][axis] = dom.lo[axis] - 0.5 * edge(gen);
    for (Real radius : {0.05, 0.1, 0.3})
      compare<Dim>(dom, radius, p, p, "one periodic axis, radius " + std::to_string(radius));
    const auto q = random_points<Dim>(100, dom, seed + 50);
    compare<Dim>(dom, 0.1, q, p, "one periodic axis, queries != sources");
  }
}

TEST(Neighbors, PeriodicPairAcrossTheBoundaryIsFound) {
  sph::Domain<2> dom;
  dom.lo = {0.0, 0.0};
  dom.hi = {1.0, 1.0};
  dom.periodic = {true, false};
  const Points<2> p = {{0.01, 0.5}, {0.99, 0.5}, {0.5, 0.5}, {0.01, 0.01}, {0.01, 0.99}};
  const auto nl = sph::find_neighbors<2>(dom, 0.05, p, p);
  EXPECT_EQ(sorted_row(nl, 0), (std::vector<Index>{0, 1}));  // 0.02 apart through the periodic x boundary
  EXPECT_EQ(sorted_row(nl, 1), (std::vector<Index>{0, 1}));
  EXPECT_EQ(sorted_row(nl, 2), (std::vector<Index>{2}));
  EXPECT_EQ(sorted_row(nl, 3), (std::vector<Index>{3}));  // y is not periodic: 3 and 4 are 0.98 apart
  EXPECT_EQ(sorted_row(nl, 4), (std::vector<Index>{4}));
}

// Regression: with L / radius an integer the cells were exactly `radius` wide. On [-0.3, 0.7] with radius 0.1,
// x = 0.4 gets the cell coordinate (0.4 + 0.3) / 0.1 = 6.999999999999999 (cell 6) and x = 0.5 gets 8.0 (cell 8),
// yet 0.5 - 0.4 = 0.09999999999999998 < 0.1: the pair was missed. Also with FMA-generated lattice nodes.
TEST(Neighbors, PairJustInsideTheRadiusAcrossTwoCellFaces) {
  const auto dom = box<1>(-0.3, 0.7);
  const Points<1> p = {sph::Vec<1>{0.4}, sph::Vec<1>{0.5}};
  ASSERT_LT((p[1] - p[0]).squaredNorm(), 0.1 * 0.1);  // the premise: a neighbour pair in floating point
  const auto nl = sph::find_neighbors<1>(dom, 0.1, p, p);
  EXPECT_EQ(sorted_row(nl, 0), (std::vector<Index>{0, 1}));
  EXPECT_EQ(sorted_row(nl, 1), (std::vector<Index>{0, 1}));
  for (bool fused : {false, true}) {
    Points<2> q;
    for (int i = 0; i <= 10; ++i)
      for (int j = 0; j <= 10; ++j)
        q.push_back(fused ? sph::Vec<2>{std::fma(i, 0.1, -0.3), std::fma(j, 0.1, -0.3)}
                          : sph::Vec<2>{-0.3 + i * 0.1, -0.3 + j * 0.1});
    compare<2>(box<2>(-0.3, 0.7), 0.1, q, q, fused ? "fma lattice" : "plain lattice");
  }
}

TEST(Neighbors, StrictlyInsideTheRadius) {
  const auto dom = box<1>(0.0, 1.0);
  const Points<1> p = {sph::Vec<1>{0.25}, sph::Vec<1>{0.5}, sph::Vec<1>{0.75}};
  const auto nl = sph::find_neighbors<1>(dom, 0.25, p, p);  // exactly 0.25 apart: not neighbours
  for (Index i = 0; i < 3; ++i) EXPECT_EQ(sorted_row(nl, i), (std::vector<Index>{i}));
  const auto nl2 = sph::find_neighbors<1>(dom, 0.2500001, p, p);
  EXPECT_EQ(sorted_row(nl2, 1), (std::vector<Index>{0, 1, 2}));
}

TEST(Neighbors, CellBinningIsAPermutationConsistentWithCellOf) {
  const auto dom = box<3>(-0.2, 0.9);
  const auto p = random_points<3>(2000, dom, 99, 0.1);
  sph::CellList<3> cl(dom, 0.13, p);
  ASSERT_EQ(cl.cell_start().size(), static_cast<std::size_t>(cl.num_cells()) + 1);
  EXPECT_EQ(cl.cell_start().front(), 0);
  EXPECT_EQ(cl.cell_start().back(), static_cast<Index>(p.size()));
  std::vector<Index> seen = cl.sorted_ids();
  std::sort(seen.begin(), seen.end());
  for (Index i = 0; i < static_cast<Index>(p.size()); ++i) ASSERT_EQ(seen[static_cast<std::size_t>(i)], i);
  for (Index c = 0; c < cl.num_cells(); ++c)
    for (Index k = cl.cell_start()[static_cast<std::size_t>(c)]; k < cl.cell_start()[static_cast<std::size_t>(c) + 1];
         ++k)
      EXPECT_EQ(cl.cell_of(p[static_cast<std::size_t>(cl.sorted_ids()[static_cast<std::size_t>(k)])]), c);
  // Cells are at least as wide as the radius: floor(1.1 / 0.13) = 8 per axis.
  for (auto n : cl.cells_per_axis()) EXPECT_EQ(n, 8);
}

TEST(Neighbors, PeriodicAxisShorterThanTwiceTheRadiusThrows) {
  const auto p = random_points<2>(10, box<2>(0.0, 1.0), 1);
  sph::Domain<2> dom = box<2>(0.0, 1.0);
  dom.hi = {3.0, 1.0};
  dom.periodic = {false, true};
  try {
    sph::CellList<2> cl(dom, 0.51, p);
    ADD_FAILURE() << "no exception for a periodic axis of length 1 with radius 0.51";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("periodic axis 1"));
    EXPECT_THAT(std::string(e.what()), HasSubstr("twice the search radius"));
  }
  // The same radius on the non-periodic axis is fine, and L = 2 r exactly is allowed.
  dom.periodic = {false, false};
  EXPECT_NO_THROW(sph::CellList<2>(dom, 0.51, p));
  dom.periodic = {false, true};
  EXPECT_NO_THROW(sph::CellList<2>(dom, 0.5, p));
  EXPECT_THROW((void)sph::find_neighbors<2>(dom, 0.6, p, p), std::invalid_argument);
}

TEST(Neighbors, BadRadiusOrDomainThrows) {
  const auto p = random_points<2>(10, box<2>(0.0, 1.0), 1);
  EXPECT_THROW(sph::CellList<2>(box<2>(0.0, 1.0), 0.0, p), std::invalid_argument);
  EXPECT_THROW(sph::CellList<2>(box<2>(0.0, 1.0), -0.1, p), std::invalid_argument);
  EXPECT_THROW(sph::CellList<2>(box<2>(1.0, 1.0), 0.1, p), std::invalid_argument);
}

#ifdef _OPENMP
/// Restores the OpenMP thread count on scope exit.
struct ThreadCount {
  int saved = omp_get_max_threads();
  ~ThreadCount() { omp_set_num_threads(saved); }
};
#endif

template <int Dim>
std::vector<Real> density_sum(const NeighborList& nl, const Points<Dim>& x, const sph::Domain<Dim>& dom, Real h) {
  const sph::CubicSpline<Dim> k(h);
  std::vector<Real> rho(x.size(), 0.0);
  sph::for_each_pair(nl, [&](Index i, Index j) {
    const auto r = dom.displacement(x[static_cast<std::size_t>(i)], x[static_cast<std::size_t>(j)]).norm();
    rho[static_cast<std::size_t>(i)] += (1.0 + 1e-3 * j) * k.W(r);  // mass varies so that the order matters
  });
  return rho;
}

TEST(Neighbors, ResultsAreBitIdenticalOnOneAndTwoThreads) {
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP";
#else
  ThreadCount restore;
  std::array<bool, 3> per{true, false, true};
  const auto dom = box<3>(0.0, 1.0, per);
  const auto p = random_points<3>(6000, dom, 1234);
  const Real h = 0.04;

  omp_set_num_threads(1);
  const auto nl1 = sph::find_neighbors<3>(dom, 2.0 * h, p, p);
  const auto rho1 = density_sum<3>(nl1, p, dom, h);
  Real row_sum1 = 0;
  std::vector<Real> rows1(p.size());
  sph::for_each_particle_row(nl1, [&](Index i, const Index* row, Index m) {
    Real s = 0;
    for (Index k = 0; k < m; ++k)
      s += dom.displacement(p[static_cast<std::size_t>(i)], p[static_cast<std::size_t>(row[k])]).norm();
    rows1[static_cast<std::size_t>(i)] = s;
  });
  for (Real v : rows1) row_sum1 += v;

  omp_set_num_threads(2);
  const auto nl2 = sph::find_neighbors<3>(dom, 2.0 * h, p, p);
  const auto rho2 = density_sum<3>(nl2, p, dom, h);
  const auto rho12 = density_sum<3>(nl1, p, dom, h);
  std::vector<Real> rows2(p.size());
  sph::for_each_particle_row(nl2, [&](Index i, const Index* row, Index m) {
    Real s = 0;
    for (Index k = 0; k < m; ++k)
      s += dom.displacement(p[static_cast<std::size_t>(i)], p[static_cast<std::size_t>(row[k])]).norm();
    rows2[static_cast<std::size_t>(i)] = s;
  });
  Real row_sum2 = 0;
  for (Real v : rows2) row_sum2 += v;

  // The lists themselves are identical (same order in every row), and so are the sums, bit for bit.
  EXPECT_EQ(nl1.offsets(), nl2.offsets());
  EXPECT_EQ(nl1.ids(), nl2.ids());
  ASSERT_EQ(rho1.size(), rho2.size());
  EXPECT_EQ(std::memcmp(rho1.data(), rho2.data(), rho1.size() * sizeof(Real)), 0);
  EXPECT_EQ(std::memcmp(rho1.data(), rho12.data(), rho1.size() * sizeof(Real)), 0);
  EXPECT_EQ(std::memcmp(rows1.data(), rows2.data(), rows1.size() * sizeof(Real)), 0);
  EXPECT_EQ(row_sum1, row_sum2);
  // Sanity: the density sums are not trivially zero.
  EXPECT_GT(*std::min_element(rho1.begin(), rho1.end()), 0.0);

  // for_each_particle visits each index exactly once on two threads.
  std::vector<int> hits(10000, 0);
  sph::for_each_particle(10000, [&](Index i) { ++hits[static_cast<std::size_t>(i)]; });
  EXPECT_EQ(std::count(hits.begin(), hits.end(), 1), 10000);
#endif
}

}  // namespace

TEST(Neighbors, RebuildingAListInPlaceGivesTheFreshListOnOneAndTwoThreads) {
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP";
#else
  // A list rebuilt into its own storage writes each thread's rows into a region sized from the previous rows and
  // closes the regions up; rows that outgrow a region fall back to counting first. Every path must give exactly
  // the list a fresh build gives (same rows, same order), whatever the thread counts of the two builds.
  ThreadCount restore;
  const auto dom = box<2>(0.0, 1.0);
  const Real radius = 0.03;
  auto p = random_points<2>(8000, dom, 77);
  auto moved = p;  // a small displacement: the rows change a little, the hinted regions suffice
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<Real> jiggle(-0.002, 0.002);
  for (auto& x : moved) x += sph::Vec<2>(jiggle(gen), jiggle(gen));
  auto crowded = p;  // a quarter of the points gathered in one corner: the rows of one thread grow many-fold
  for (std::size_t k = 0; k < crowded.size(); k += 4) crowded[k] *= 0.1;
  for (int first : {1, 2})
    for (int second : {1, 2})
      for (const auto* next : {&moved, &crowded, &p}) {
        omp_set_num_threads(first);
        sph::CellList<2> cl(dom, radius, p);
        NeighborList nl;
        cl.build_neighbors(p, nl);  // the first build: counted
        omp_set_num_threads(second);
        cl.rebin(*next);
        cl.build_neighbors(*next, nl);  // a rebuild: in place, or counted when a region is outgrown
        omp_set_num_threads(1);
        const auto fresh = cl.build_neighbors(*next);
        const std::string what = "threads " + std::to_string(first) + " then " + std::to_string(second) +
                                 (next == &moved     ? ", moved"
                                  : next == &crowded ? ", crowded"
                                                     : ", unchanged");
        EXPECT_EQ(nl.offsets(), fresh.offsets()) << what;
        EXPECT_EQ(nl.ids(), fresh.ids()) << what;
        expect_same_lists(nl, sph::brute_force_neighbors<2>(dom, radius, *next, *next), what);
      }
#endif
}

namespace {

// A list with rows of the given lengths, of random ids in [0, 100).
NeighborList rows_of(const std::vector<Index>& lengths, std::mt19937& gen) {
  std::vector<Index> offsets = {0}, ids;
  std::uniform_int_distribution<Index> pick(0, 99);
  for (const Index m : lengths) {
    for (Index k = 0; k < m; ++k) ids.push_back(pick(gen));
    offsets.push_back(static_cast<Index>(ids.size()));
  }
  return NeighborList(offsets, ids);
}

// add_over_row evaluates a row's terms in blocks of pair_block, several lanes at a time, and must still add them to
// the accumulator one by one in row order, component by component, for rows shorter, as long as and longer than a
// block. Terms of very different sizes make the order visible: 1e16 + 1 - 1e16 is 0 in one order and 1 in another.
TEST(AddOverRow, AddsEveryTermInRowOrderAcrossBlocks) {
  const std::vector<Index> lengths = {
      0, 1, 7, sph::pair_block - 1, sph::pair_block, sph::pair_block + 1, 2 * sph::pair_block + 5};
  std::mt19937 gen(7);
  const NeighborList nl = rows_of(lengths, gen);
  std::vector<Real> value(100);
  std::uniform_real_distribution<Real> u(-1.0, 1.0);
  for (Index j = 0; j < 100; ++j) value[static_cast<std::size_t>(j)] = u(gen) * (j % 3 == 0 ? 1e16 : 1.0);
  const Real* v = value.data();
  for (Index i = 0; i < nl.size(); ++i) {
    Real acc[2] = {0.5, -0.25};
    sph::add_over_row<2>(nl, i, acc, [=](Index j, Real* out) {
      out[0] = v[j];
      out[sph::pair_block] = -3.0 * v[j];
    });
    Real expect[2] = {0.5, -0.25};
    for (Index k = 0; k < nl.num_neighbors(i); ++k) {
      expect[0] += v[nl.neighbor(i, k)];
      expect[1] += -3.0 * v[nl.neighbor(i, k)];
    }
    EXPECT_EQ(acc[0], expect[0]) << "row of " << nl.num_neighbors(i);
    EXPECT_EQ(acc[1], expect[1]) << "row of " << nl.num_neighbors(i);
  }
}

// accumulate_over_row hands each neighbour's lane-computed terms to the scalar pair function in row order, with the
// accumulator it returns at the end, across blocks: the same sum as the plain loop, term for term.
TEST(AccumulateOverRow, PassesEveryNeighbourInRowOrderWithItsTerms) {
  const std::vector<Index> lengths = {0, 1, sph::pair_block, sph::pair_block + 1, 2 * sph::pair_block + 5};
  std::mt19937 gen(11);
  const NeighborList nl = rows_of(lengths, gen);
  std::vector<Real> value(100);
  std::uniform_real_distribution<Real> u(1.0, 2.0);
  for (auto& x : value) x = u(gen);
  const Real* v = value.data();
  for (Index i = 0; i < nl.size(); ++i) {
    struct Sums {
      Real a = 0.25;
      std::vector<Index> seen;
    };
    const Sums got = sph::accumulate_over_row<2>(
        nl, i, Sums{},
        [=](Index j, Real* out) {
          out[0] = std::sqrt(v[j]);
          out[sph::pair_block] = 1.0 / v[j];
        },
        [&](Index j, const Real* t, Sums& sum) {
          sum.a += t[0] * t[sph::pair_block];
          sum.seen.push_back(j);
        });
    Real expect = 0.25;
    std::vector<Index> row;
    for (Index k = 0; k < nl.num_neighbors(i); ++k) {
      const Index j = nl.neighbor(i, k);
      expect += std::sqrt(v[j]) * (1.0 / v[j]);
      row.push_back(j);
    }
    EXPECT_EQ(got.seen, row) << "row of " << nl.num_neighbors(i);
    EXPECT_EQ(got.a, expect) << "row of " << nl.num_neighbors(i);
  }
}

// AdaptiveSplit gives every index to exactly one thread whatever the cost along the range, and its split stays a
// partition of [0, 1] in which every thread keeps a share, while it follows a cost that is twenty times higher in
// the first tenth of the range. (Where the split settles depends on timing, which a test does not assert.)
TEST(AdaptiveSplit, VisitsEveryIndexOnceAndKeepsAPartition) {
  sph::AdaptiveSplit split;
  const Index n = 20000;
  std::vector<int> visits(static_cast<std::size_t>(n));
  std::vector<Real> sink(static_cast<std::size_t>(n));
  for (int round = 0; round < 8; ++round) {
    std::fill(visits.begin(), visits.end(), 0);
    split.for_each(n, [&](Index i) {
      ++visits[static_cast<std::size_t>(i)];
      Real x = 1.0 + 1e-3 * static_cast<Real>(i);
      for (int k = 0; k < (i < n / 10 ? 200 : 10); ++k) x = std::sqrt(x + 1.0);
      sink[static_cast<std::size_t>(i)] = x;
    });
    EXPECT_EQ(std::count(visits.begin(), visits.end(), 1), n) << "round " << round;
    const auto& b = split.bounds();
    if (b.empty()) continue;  // one thread: no split
    EXPECT_EQ(b.front(), 0.0);
    EXPECT_EQ(b.back(), 1.0);
    const double least = 0.5 / static_cast<double>(b.size() - 1) / 1.5;  // half an equal share, after normalising
    for (std::size_t t = 0; t + 1 < b.size(); ++t) EXPECT_GT(b[t + 1] - b[t], least) << "thread " << t;
  }
  // Fewer indices than the parallel threshold run in order on the calling thread.
  std::vector<Index> order;
  split.for_each(5, [&](Index i) { order.push_back(i); });
  EXPECT_EQ(order, (std::vector<Index>{0, 1, 2, 3, 4}));
}

}  // namespace
