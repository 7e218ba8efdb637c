// Kernel evaluation cost: W(r) and grad W for both kernels in 2-D and 3-D (items = kernel evaluations).
#include <sph/kernels/kernel.hpp>

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

namespace {

using sph::Real;

constexpr std::size_t kSamples = 4096;  // fits in L1/L2: measures arithmetic, not memory

template <int Dim>
struct Samples {
  std::vector<sph::Vec<Dim>> xij;
  std::vector<Real> r;
};

/// Separations uniformly inside the ball of radius 2h (h = 1), as a pair loop sees them.
template <int Dim>
Samples<Dim> samples() {
  std::mt19937_64 gen(12345);
  std::uniform_real_distribution<Real> u(-2.0, 2.0);
  Samples<Dim> s;
  while (s.r.size() < kSamples) {
    sph::Vec<Dim> x;
    for (int d = 0; d < Dim; ++d) x[d] = u(gen);
    if (x.norm() >= 2.0) continue;
    s.xij.push_back(x);
    s.r.push_back(x.norm());
  }
  return s;
}

template <class K, int Dim>
void BM_KernelW(benchmark::State& state) {
  const K k(1.0);
  const auto s = samples<Dim>();
  for (auto _ : state) {
    Real sum = 0;
    for (Real r : s.r) sum += k.W(r);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(s.r.size()));
}

template <class K, int Dim>
void BM_KernelGradW(benchmark::State& state) {
  const K k(1.0);
  const auto s = samples<Dim>();
  for (auto _ : state) {
    sph::Vec<Dim> sum = sph::Vec<Dim>::Zero();
    for (std::size_t i = 0; i < s.r.size(); ++i) sum += k.gradW(s.xij[i], s.r[i]);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(s.r.size()));
}

BENCHMARK_TEMPLATE(BM_KernelW, sph::CubicSpline<2>, 2);
BENCHMARK_TEMPLATE(BM_KernelW, sph::CubicSpline<3>, 3);
BENCHMARK_TEMPLATE(BM_KernelW, sph::WendlandC2<2>, 2);
BENCHMARK_TEMPLATE(BM_KernelW, sph::WendlandC2<3>, 3);
BENCHMARK_TEMPLATE(BM_KernelGradW, sph::CubicSpline<2>, 2);
BENCHMARK_TEMPLATE(BM_KernelGradW, sph::CubicSpline<3>, 3);
BENCHMARK_TEMPLATE(BM_KernelGradW, sph::WendlandC2<2>, 2);
BENCHMARK_TEMPLATE(BM_KernelGradW, sph::WendlandC2<3>, 3);

}  // namespace
