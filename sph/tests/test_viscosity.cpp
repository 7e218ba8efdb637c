// The laminar viscosity (Morris et al. 1997) and its renormalised Laplacian (`viscosity_correction`): on a shear
// wave u_x = A sin(k y) in a doubly periodic box the acceleration is nu u_yy = -nu k^2 u_x; the plain operator is a
// few per cent weak at h/dx = 1.2 (its lattice sum c < 1), the corrected one is not; both conserve momentum.
#include <sph/io/scene.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace {

using sph::Index;
using sph::Real;

// 40 x 40 particles of water at rest density, in a box periodic along both axes, no walls, no gravity.
std::string scene(bool corrected) {
  return std::string(R"(
dimension = 2
gravity = [0.0, 0.0]
[kernel]
name = "cubic_spline"
h_over_dx = 1.2
[domain]
lo = [0.0, 0.0]
hi = [0.04, 0.04]
periodic = [true, true]
[time]
dt = 1e-6
adaptive = false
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
c0 = 1.0
eos = "linear"
nu = 1.0e-3
alpha = 0.0
beta = 0.0
xsph = 0.0
viscosity_correction = )") +
         (corrected ? "true" : "false") + R"(
[[fluid.block]]
box = [0.0, 0.0, 0.04, 0.04]
)";
}

struct Result {
  Real worst_relative = 0.0;  ///< max |a_x - (-nu k^2 u_x)| / (nu k^2 A)
  Real mean_ratio = 0.0;      ///< mean of a_x / (-nu k^2 u_x) where |sin| > 1/2
  Real momentum = 0.0;        ///< |sum m a| / sum m |a|
  Real scale = 0.0;           ///< c of the first particle (0 when the correction is off)
};

Result shear_wave(bool corrected) {
  auto config = sph::io::Config::parse(scene(corrected), "shear_wave.toml");
  auto built = sph::io::build_scene<2>(config, 0.001);
  config.check_all_used();
  auto& sim = *built.sim;
  const Real A = 1e-4, k = 2.0 * M_PI / 0.04, nu = 1e-3;
  auto& p = sim.fluids().front().particles;
  for (Index i = 0; i < p.size(); ++i) p.v[i] = sph::Vec<2>(A * std::sin(k * p.x[i][1]), 0.0);
  sim.initialise();
  sim.step();  // dvdt is the acceleration of the state at the start of the step
  Result r;
  Real n = 0.0, sum_abs = 0.0;
  sph::Vec<2> sum = sph::Vec<2>::Zero();
  for (Index i = 0; i < p.size(); ++i) {
    const Real y = p.x[i][1] - p.v[i][1] * sim.dt();  // where it was (v_y stays ~0)
    const Real s = std::sin(k * y), exact = -nu * k * k * A * s;
    r.worst_relative = std::max(r.worst_relative, std::abs(p.dvdt[i][0] - exact) / (nu * k * k * A));
    if (std::abs(s) > 0.5) {
      r.mean_ratio += p.dvdt[i][0] / exact;
      n += 1.0;
    }
    sum += p.mass[i] * p.dvdt[i];
    sum_abs += p.mass[i] * p.dvdt[i].norm();
  }
  r.mean_ratio /= n;
  r.momentum = sum.norm() / sum_abs;
  const auto& c = sim.fluids().front().viscous_scale;
  r.scale = c.empty() ? 0.0 : c.front();
  return r;
}

TEST(Viscosity, PlainMorrisLaplacianIsWeakOnTheLattice) {
  const Result plain = shear_wave(false);
  // The lattice sum of the Morris operator at h/dx = 1.2 is ~0.98 (and the wave's own truncation error adds a
  // little): the viscous acceleration falls short by more than 1 %.
  EXPECT_LT(plain.mean_ratio, 0.99);
  EXPECT_GT(plain.mean_ratio, 0.95);
  EXPECT_EQ(plain.scale, 0.0);  // no scale kept when the correction is off
  EXPECT_LT(plain.momentum, 1e-12);
}

TEST(Viscosity, RenormalisedLaplacianMatchesTheShearWave) {
  const Result corrected = shear_wave(true);
  const Result plain = shear_wave(false);
  EXPECT_GT(corrected.scale, 0.97);  // c on the regular lattice
  EXPECT_LT(corrected.scale, 0.99);
  // Divided by c, the acceleration matches -nu k^2 u to the wave's truncation error (k h = 0.19 here).
  EXPECT_NEAR(corrected.mean_ratio, 1.0, 0.005);
  EXPECT_LT(corrected.worst_relative, 0.01);
  EXPECT_NEAR(corrected.mean_ratio, plain.mean_ratio / corrected.scale, 1e-9);  // the same sum, scaled
  EXPECT_LT(corrected.momentum, 1e-12);  // (c_a + c_b) / 2 keeps every pair antisymmetric
}

// A channel periodic along x between two no-slip walls (three layers each), the water sheared by a moving top wall:
// with the correction every viscous pair, also against a wall, acts equally and oppositely, so the momentum the water
// gains is what the walls record (their forces are minus the pairs' forces on the water).
TEST(Viscosity, RenormalisedLaplacianKeepsTheWallForcesBalanced) {
  for (const bool corrected : {false, true}) {
    std::string text = scene(corrected);
    auto replace = [&](const std::string& a, const std::string& b) {
      const auto k = text.find(a);
      ASSERT_NE(k, std::string::npos) << a;
      text.replace(k, a.size(), b);
    };
    replace("periodic = [true, true]", "periodic = [true, false]");
    replace("lo = [0.0, 0.0]", "lo = [0.0, -0.01]");
    replace("hi = [0.04, 0.04]", "hi = [0.04, 0.05]");
    text += R"(
[[boundary]]
name = "bottom"
condition = "no_slip"
velocity = [0.0, 0.0]
record_force = true
[[boundary.wall]]
box = [0.0, 0.0, 0.04, 0.0]
pad = [0, 3, 0, 0]
normal = [0.0, 1.0]
[[boundary]]
name = "top"
condition = "no_slip"
velocity = [0.01, 0.0]
record_force = true
[[boundary.wall]]
box = [0.0, 0.04, 0.04, 0.04]
pad = [0, 0, 0, 3]
normal = [0.0, -1.0]
)";
    auto config = sph::io::Config::parse(text, "channel.toml");
    auto built = sph::io::build_scene<2>(config, 0.001);
    config.check_all_used();
    auto& sim = *built.sim;
    auto& p = sim.fluids().front().particles;
    for (Index i = 0; i < p.size(); ++i)
      p.v[i] = sph::Vec<2>(0.01 * p.x[i][1] / 0.04 + 1e-3 * std::sin(157.0 * p.x[i][1]), 0.0);
    sim.initialise();
    sim.step();
    sph::Vec<2> water = sph::Vec<2>::Zero(), walls = sph::Vec<2>::Zero();
    Real scale = 0.0;
    for (Index i = 0; i < p.size(); ++i) {
      water += p.mass[i] * p.dvdt[i];
      scale += p.mass[i] * p.dvdt[i].norm();
    }
    for (const auto& b : sim.boundaries()) walls += b.force;
    EXPECT_GT(scale, 0.0);
    EXPECT_LT((water + walls).norm(), 1e-12 * scale) << "corrected " << corrected;
    if (corrected) {  // the walls complete every kernel: c is the lattice value next to them too
      const auto& c = sim.fluids().front().viscous_scale;
      const auto [lo, hi] = std::minmax_element(c.begin(), c.end());
      EXPECT_NEAR(*lo, *hi, 1e-9);
      EXPECT_GT(*lo, 0.97);
    }
  }
}

}  // namespace
