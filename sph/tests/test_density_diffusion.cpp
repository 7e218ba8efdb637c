// Density diffusion (physics/density_diffusion.hpp): the pair term moves density without making it
// (antisymmetric), damps particle-scale density noise, and leaves water at rest in hydrostatic balance alone.
#include <sph/io/scene.hpp>
#include <sph/physics/density_diffusion.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace {

using sph::Index;
using sph::Real;
using sph::Simulation;

TEST(DensityDiffusion, PairTermIsAntisymmetric) {
  const sph::DensityDiffusion d{0.1, 0.012, 35.0};
  const Real F = -3.7e4, Vi = 1.1e-4, Vj = 0.9e-4, g_xji = 9.81 * 0.007;
  // V_i D_ij + V_j D_ji = 0, with p_j - p_i and g . (x_j - x_i) both changing sign.
  const Real ij = Vi * d.pair(4000.0, 4350.0, 1000.5, 1.4, g_xji, F, Vj);
  const Real ji = Vj * d.pair(4350.0, 4000.0, 1000.5, 1.4, -g_xji, F, Vi);
  EXPECT_NE(ij, 0.0);
  EXPECT_NEAR(ij + ji, 0.0, 1e-15 * std::abs(ij));
  // A hydrostatic pressure difference diffuses nothing.
  EXPECT_NEAR(d.pair(4000.0, 4000.0 + 1000.5 * g_xji, 1000.5, 2.0, g_xji, F, Vj), 0.0, 1e-12);
  EXPECT_FALSE(sph::DensityDiffusion{}.enabled());
}

std::string water_scene(const std::string& fluid_extra, bool tank) {
  const std::string domain = tank ? R"(
gravity = [0.0, -9.81]
[domain]
lo = [-0.05, -0.05]
hi = [0.25, 0.30]
periodic = [false, false]
)"
                                  : R"(
gravity = [0.0, 0.0]
[domain]
lo = [0.0, 0.0]
hi = [0.1, 0.1]
periodic = [true, true]
)";
  const std::string walls = tank ? R"(
[[boundary]]
name = "tank"
condition = "free_slip"
velocity = [0.0, 0.0]
record_force = false
[[boundary.wall]]
box = [0.0, 0.0, 0.2, 0.0]
pad = [3, 3, 3, 0]
normal = [0.0, 1.0]
[[boundary.wall]]
box = [0.0, 0.0, 0.0, 0.25]
pad = [3, 0, 0, 0]
normal = [1.0, 0.0]
[[boundary.wall]]
box = [0.2, 0.0, 0.2, 0.25]
pad = [0, 0, 3, 0]
normal = [-1.0, 0.0]
)"
                                 : "";
  return "dimension = 2\n" + domain + R"(
[kernel]
name = "cubic_spline"
h_over_dx = 1.2
[time]
dt = 1e-4
adaptive = false
end = 0.1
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
c0 = 20.0
eos = "tait"
nu = 0.0
alpha = 0.0
beta = 0.0
xsph = 0.0
)" + fluid_extra +
         (tank ? "[[fluid.block]]\nbox = [0.0, 0.0, 0.2, 0.2]\n" : "[[fluid.block]]\nbox = [0.0, 0.0, 0.1, 0.1]\n") +
         walls;
}

std::unique_ptr<Simulation<2>> make(const std::string& text) {
  auto config = sph::io::Config::parse(text, "scene.toml");
  auto scene = sph::io::build_scene<2>(config, 0.01);
  config.check_all_used();
  scene.sim->initialise();
  return std::move(scene.sim);
}

// rms of rho - rho0 after 50 steps from a checkerboard density perturbation of 0.1 % at rest.
Real noise_after_steps(const std::string& delta) {
  auto sim = make(water_scene(delta, false));
  auto& p = sim->fluids()[0].particles;
  for (Index i = 0; i < p.size(); ++i) {
    const Real kx = std::numbers::pi * (p.x[i][0] / 0.01 - 0.5), ky = std::numbers::pi * (p.x[i][1] / 0.01 - 0.5);
    p.rho[i] = 1000.0 * (1.0 + 1e-3 * std::cos(kx) * std::cos(ky));
  }
  for (int k = 0; k < 50; ++k) sim->step();
  Real s = 0.0;
  for (Index i = 0; i < p.size(); ++i) s += (p.rho[i] - 1000.0) * (p.rho[i] - 1000.0);
  return std::sqrt(s / static_cast<Real>(p.size()));
}

TEST(DensityDiffusion, DampsParticleScaleNoise) {
  const Real plain = noise_after_steps(""), diffused = noise_after_steps("delta = 0.1\n");
  // Without diffusion the checkerboard is a zero-energy mode of the pressure gradient and survives (~1 kg/m3);
  // delta h c0 (pi/dx)^2 ~ 2400 1/s damps it by far more than 10x over 50 steps of 1e-4 s.
  EXPECT_GT(plain, 0.3);
  EXPECT_LT(diffused, 0.1 * plain);
}

TEST(DensityDiffusion, LeavesHydrostaticWaterAlone) {
  // Water at rest in hydrostatic balance: the first step's density rates with and without diffusion agree.
  // Without the hydrostatic subtraction the free surface alone would give ~ delta h c0 rho0 g dx / c0^2 / dx^2
  // ~ 10 kg/m3/s; subtracting rho0 g . x_ji / c0^2 instead of the pair's own density gives 1.5 kg/m3/s.
  auto plain = make(water_scene("", true));
  auto diffused = make(water_scene("delta = 0.1\n", true));
  for (auto* sim : {plain.get(), diffused.get()}) {
    // dp/dz = rho(p) g with the Tait equation, integrated exactly: p = B ((1 + (gamma - 1) rho0 g z / (gamma B))^
    // (gamma / (gamma - 1)) - 1), B = rho0 c0^2 / gamma (the scene's hydrostatic_level uses rho0 g z).
    auto& f = sim->fluids()[0];
    const Real B = 1000.0 * 20.0 * 20.0 / 7.0;
    for (Index i = 0; i < f.particles.size(); ++i) {
      const Real z = 0.2 - f.particles.x[i][1];
      const Real p = B * (std::pow(1.0 + 6.0 * 1000.0 * 9.81 * z / (7.0 * B), 7.0 / 6.0) - 1.0);
      f.particles.rho[i] = f.water.density(p);
    }
  }
  plain->step();
  diffused->step();
  const auto& a = plain->fluids()[0].particles;
  const auto& b = diffused->fluids()[0].particles;
  Real worst = 0.0;
  for (Index i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a.drhodt[i] - b.drhodt[i]));
  EXPECT_LT(worst, 0.05);
}

}  // namespace
