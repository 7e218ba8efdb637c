// One full time step of each model, for N = 1e4, 1e5, 1e6 particles on 1 and 2 threads (cubic spline,
// h/dx = 1.2, double precision). items_per_second = particle-steps per second of the moving sets (the wall
// particles, a few percent, are extra work). Arguments: N, threads.
//  - BM_WaterStep: weakly compressible water, dam-break setting (a water block 2:1 in a no-slip tank);
//  - BM_SoilStep: Drucker-Prager soil, column-collapse setting (a soil block 2:1 on a no-slip base, the
//    paper's phi = 19.8 deg, E = 0.84 MPa; it collapses under gravity);
//  - BM_SoilStep3D: the same soil in 3-D (a block 2:1:1 on a no-slip base, free-slip walls; N = 1e4, 1e5);
//  - BM_CoupledStep: soil-water mixture, falling-head setting (a saturated soil block, k = 1 cm/s, n = 0.4,
//    under a water layer of a third of its height, in a tank): N counts soil and water particles together.
#include <sph/io/case_file.hpp>
#include <sph/io/scene.hpp>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

/// The blocks every benchmark scene shares: dimension, gravity, cubic spline with h/dx = 1.2, a non-periodic domain
/// from -10 dx to `hi`, the time step (fixed, or the CFL limit below `dt` when adaptive) and no output.
std::string header(int dim, const std::vector<double>& hi, double dx, double dt, bool adaptive) {
  const std::vector<double> lo(hi.size(), -10 * dx),
      g = dim == 2 ? std::vector<double>{0.0, -9.81} : std::vector<double>{0.0, -9.81, 0.0};
  const std::vector<std::string> periodic(hi.size(), "false");
  return fmt::format(R"(
dimension = {}
gravity = [{}]
[kernel]
name = "cubic_spline"
h_over_dx = 1.2
[domain]
lo = [{}]
hi = [{}]
periodic = [{}]
[time]
dt = {}
adaptive = {}
end = 1.0
cfl = 0.25
viscous = 0.125
body_force = 0.25
[output]
snapshot_every = 0.0
checkpoint_every = 0.0
series_every = 0.0
)",
                     dim, fmt::join(g, ", "), fmt::join(lo, ", "), fmt::join(hi, ", "), fmt::join(periodic, ", "), dt,
                     adaptive);
}

/// A Drucker-Prager soil set (the column-collapse material: phi = 19.8 deg, no cohesion, psi = 0) filling `box`.
std::string soil(double rho0, double E, const std::vector<double>& box) {
  return fmt::format(R"(
[[soil]]
name = "soil"
rho0 = {}
alpha = 0.1
beta = 0.1
xsph = 0.0
damping = 0.0
initial_stress = [0.0, 0.0, 0.0]
[soil.material]
model = "drucker_prager"
E = {}
nu = 0.3
phi = 19.8
c = 0.0
psi = 0.0
fit = "plane_strain_associated"
[[soil.block]]
box = [{}]
)",
                     rho0, E, fmt::join(box, ", "));
}

std::unique_ptr<sph::Simulation<2>> dam_break(std::int64_t n) {
  // Water block 2:1 (height:width) of about n particles, dx = 1 mm, in a tank four widths long.
  const double dx = 1e-3;
  const auto nx = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n) / 2.0)));
  const double a = nx * dx, H = 2 * a, L = 4 * a;
  const std::string text = header(2, {L + 10 * dx, 3 * H}, dx, 1.0, true) +
                           fmt::format(R"(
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
                                       fmt::arg("c0", 10 * std::sqrt(2 * 9.81 * H)), fmt::arg("H", H), fmt::arg("a", a),
                                       fmt::arg("L", L), fmt::arg("Hw", 1.5 * H));
  auto config = sph::io::Config::parse(text, "bench_dam_break.toml");
  auto scene = sph::io::build_scene<2>(config, dx);
  scene.sim->initialise();
  return std::move(scene.sim);
}

/// A soil block of about n particles (width:height 2:1, dx = 1 mm) on a no-slip base with free-slip side walls,
/// optionally saturated (pore water at every soil particle, a water layer above, a free-slip tank) for the
/// coupled step. Returns the initialised simulation.
std::unique_ptr<sph::Simulation<2>> soil_block(std::int64_t n, bool saturated) {
  const double dx = 1e-3;
  // Saturated: n = soil + pore water + water layer = N_soil (2 + 1/3).
  const double n_soil = saturated ? static_cast<double>(n) / (2.0 + 1.0 / 3.0) : static_cast<double>(n);
  const auto ny = static_cast<int>(std::lround(std::sqrt(n_soil / 2.0)));
  const double H = ny * dx, L = 2 * H, Hw = H / 3.0;
  std::string text = header(2, {L + 10 * dx, 2 * H}, dx, saturated ? 5e-6 : 1e-5, false) +
                     soil(saturated ? 1608.0 : 2650.0, saturated ? 3e6 : 0.84e6, {0.0, 0.0, L, H}) +
                     fmt::format(R"(
[[boundary]]
name = "base"
condition = "no_slip"
velocity = [0.0, 0.0]
record_force = false
[[boundary.wall]]
box = [0.0, 0.0, {L}, 0.0]
pad = [3, 3, 3, 0]
normal = [0.0, 1.0]
[[boundary]]
name = "sides"
condition = "free_slip"
velocity = [0.0, 0.0]
record_force = false
[[boundary.wall]]
box = [0.0, 0.0, 0.0, {Ht}]
pad = [3, 0, 0, 0]
normal = [1.0, 0.0]
[[boundary.wall]]
box = [{L}, 0.0, {L}, {Ht}]
pad = [0, 0, 3, 0]
normal = [-1.0, 0.0]
)",
                                 fmt::arg("L", L), fmt::arg("Ht", 1.5 * H));
  if (saturated)
    text += fmt::format(R"(
[soil.seepage]
porosity = 0.4
permeability = 0.01
[[fluid]]
name = "water"
rho0 = 1000.0
c0 = 35.0
eos = "tait"
nu = 0.0
alpha = 0.01
beta = 0.01
xsph = 0.001
delta = 0.1
hydrostatic_level = {top}
[[fluid.block]]
box = [0.0, 0.0, {L}, {top}]
)",
                        fmt::arg("L", L), fmt::arg("top", H + Hw));
  auto config = sph::io::Config::parse(text, saturated ? "bench_coupled.toml" : "bench_soil.toml");
  auto scene = sph::io::build_scene<2>(config, dx);
  scene.sim->initialise();
  return std::move(scene.sim);
}

/// The soil block in 3-D: width x height x depth 2:1:1 of about n particles (dx = 1 mm) on a no-slip base, free-slip
/// walls on the four sides.
std::unique_ptr<sph::Simulation<3>> soil_block_3d(std::int64_t n) {
  const double dx = 1e-3;
  const auto ny = static_cast<int>(std::lround(std::cbrt(static_cast<double>(n) / 2.0)));
  const double H = ny * dx, L = 2 * H, D = H;
  const std::string text = header(3, {L + 10 * dx, 2 * H, D + 10 * dx}, dx, 1e-5, false) +
                           soil(2650.0, 0.84e6, {0.0, 0.0, 0.0, L, H, D}) +
                           fmt::format(R"(
[[boundary]]
name = "base"
condition = "no_slip"
velocity = [0.0, 0.0, 0.0]
record_force = false
[[boundary.wall]]
box = [0.0, 0.0, 0.0, {L}, 0.0, {D}]
pad = [3, 3, 3, 3, 0, 3]
normal = [0.0, 1.0, 0.0]
[[boundary]]
name = "sides"
condition = "free_slip"
velocity = [0.0, 0.0, 0.0]
record_force = false
[[boundary.wall]]
box = [0.0, 0.0, 0.0, 0.0, {Ht}, {D}]
pad = [3, 0, 0, 0, 0, 0]
normal = [1.0, 0.0, 0.0]
[[boundary.wall]]
box = [{L}, 0.0, 0.0, {L}, {Ht}, {D}]
pad = [0, 0, 0, 3, 0, 0]
normal = [-1.0, 0.0, 0.0]
[[boundary.wall]]
box = [0.0, 0.0, 0.0, {L}, {Ht}, 0.0]
pad = [0, 0, 3, 0, 0, 0]
normal = [0.0, 0.0, 1.0]
[[boundary.wall]]
box = [0.0, 0.0, {D}, {L}, {Ht}, {D}]
pad = [0, 0, 0, 0, 0, 3]
normal = [0.0, 0.0, -1.0]
)",
                                       fmt::arg("L", L), fmt::arg("D", D), fmt::arg("Ht", 1.5 * H));
  auto config = sph::io::Config::parse(text, "bench_soil_3d.toml");
  auto scene = sph::io::build_scene<3>(config, dx);
  scene.sim->initialise();
  return std::move(scene.sim);
}

/// A field of /proc/self/status in bytes ("VmRSS": resident now, "VmHWM": peak resident), 0 where unavailable.
double status_bytes(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ":", 0) == 0) return 1024.0 * std::stod(line.substr(key.size() + 1));  // "...: N kB"
  return 0.0;
}

/// Times sim->step(); items = the fluid and soil particles (the moving sets). Counters: the resident set after the
/// steps per particle (the run's memory) and the peak of the whole process per particle (set-up included; with
/// several benchmarks in one process it is the largest so far).
template <int Dim>
void time_steps(benchmark::State& state, sph::Simulation<Dim>& sim) {
  for (int k = 0; k < 3; ++k) sim.step();  // warm up: the sets start to move
  sph::Index n = 0, walls = 0;
  for (const auto& f : sim.fluids()) n += f.particles.size();
  for (const auto& f : sim.soils()) n += f.particles.size();
  for (const auto& b : sim.boundaries()) walls += b.particles.size();
  for (auto _ : state) sim.step();
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["particles"] = static_cast<double>(n);
  state.counters["walls"] = static_cast<double>(walls);
  state.counters["rss_B_per_particle"] = status_bytes("VmRSS") / static_cast<double>(n);
  state.counters["peak_B_per_particle"] = status_bytes("VmHWM") / static_cast<double>(n);
}

void set_threads(benchmark::State& state) {
#ifdef _OPENMP
  omp_set_num_threads(static_cast<int>(state.range(1)));
#else
  (void)state;
#endif
}

void BM_WaterStep(benchmark::State& state) {
  set_threads(state);
  time_steps(state, *dam_break(state.range(0)));
}

void BM_SoilStep(benchmark::State& state) {
  set_threads(state);
  time_steps(state, *soil_block(state.range(0), false));
}

void BM_SoilStep3D(benchmark::State& state) {
  set_threads(state);
  time_steps(state, *soil_block_3d(state.range(0)));
}

void BM_CoupledStep(benchmark::State& state) {
  set_threads(state);
  time_steps(state, *soil_block(state.range(0), true));
}

BENCHMARK(BM_WaterStep)
    ->ArgsProduct({{10000, 100000, 1000000}, {1, 2}})
    ->ArgNames({"N", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);
BENCHMARK(BM_SoilStep)
    ->ArgsProduct({{10000, 100000, 1000000}, {1, 2}})
    ->ArgNames({"N", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);
BENCHMARK(BM_SoilStep3D)
    ->ArgsProduct({{10000, 100000}, {1, 2}})
    ->ArgNames({"N", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);
BENCHMARK(BM_CoupledStep)
    ->ArgsProduct({{10000, 100000, 1000000}, {1, 2}})
    ->ArgNames({"N", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

}  // namespace
