// One full time step of the weakly compressible water model (dam-break setting: a water block in a
// no-slip tank, cubic spline, h/dx = 1.2, double precision), for N = 1e4, 1e5, 1e6 water particles on
// 1 and 2 threads. items_per_second = particle-steps per second (water particles; the wall particles,
// a few percent, are extra work). Arguments: N, threads.
#include <sph/io/case_file.hpp>
#include <sph/io/scene.hpp>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cmath>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

std::unique_ptr<sph::Simulation<2>> dam_break(std::int64_t n) {
  // Water block 2:1 (height:width) of about n particles, dx = 1 mm, in a tank four widths long.
  const double dx = 1e-3;
  const auto nx = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n) / 2.0)));
  const double a = nx * dx, H = 2 * a, L = 4 * a;
  const std::string text = fmt::format(R"(
dimension = 2
gravity = [0.0, -9.81]
[kernel]
name = "cubic_spline"
h_over_dx = 1.2
[domain]
lo = [{lo}, {lo}]
hi = [{Lx}, {Ly}]
periodic = [false, false]
[time]
dt = 1.0
adaptive = true
end = 1.0
cfl = 0.25
viscous = 0.125
body_force = 0.25
[output]
snapshot_every = 0.0
checkpoint_every = 0.0
series_every = 0.0
[[fluid]]
name = "water"
rho0 = 1000.0
c0 = {c0}
eos = "tait"
nu = 1e-6
alpha = 0.05
beta = 0.0
xsph = 0.0
hydrostatic_level = {H}
[[fluid.block]]
box = [0.0, 0.0, {a}, {H}]
[[boundary]]
name = "tank"
condition = "no_slip"
velocity = [0.0, 0.0]
record_force = false
[[boundary.wall]]
box = [0.0, 0.0, {L}, 0.0]
pad = [3, 3, 3, 0]
normal = [0.0, 1.0]
[[boundary.wall]]
box = [0.0, 0.0, 0.0, {Hw}]
pad = [3, 0, 0, 0]
normal = [1.0, 0.0]
[[boundary.wall]]
box = [{L}, 0.0, {L}, {Hw}]
pad = [0, 0, 3, 0]
normal = [-1.0, 0.0]
)",
                                       fmt::arg("lo", -10 * dx), fmt::arg("Lx", L + 10 * dx), fmt::arg("Ly", 3 * H),
                                       fmt::arg("c0", 10 * std::sqrt(2 * 9.81 * H)), fmt::arg("H", H),
                                       fmt::arg("a", a), fmt::arg("L", L), fmt::arg("Hw", 1.5 * H));
  auto config = sph::io::Config::parse(text, "bench_dam_break.toml");
  auto scene = sph::io::build_scene<2>(config, dx);
  scene.sim->initialise();
  return std::move(scene.sim);
}

void BM_WaterStep(benchmark::State& state) {
#ifdef _OPENMP
  omp_set_num_threads(static_cast<int>(state.range(1)));
#endif
  auto sim = dam_break(state.range(0));
  for (int k = 0; k < 3; ++k) sim->step();  // warm up: the column starts to move
  const auto n = sim->fluids()[0].particles.size();
  for (auto _ : state) sim->step();
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["particles"] = static_cast<double>(n);
  state.counters["walls"] = static_cast<double>(sim->boundaries()[0].particles.size());
}

BENCHMARK(BM_WaterStep)
    ->ArgsProduct({{10000, 100000, 1000000}, {1, 2}})
    ->ArgNames({"N", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

}  // namespace
