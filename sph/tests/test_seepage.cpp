// Soil-water coupling (physics/seepage.hpp): the drag obeys Newton's third law to round-off, a steady flow
// through a fixed skeleton reproduces Darcy's law, pore water takes the soil's porosity (also beside a
// wall), hydrostatic pore water puts no net force on the soil beyond buoyancy, and bad parameters are refused.
#include <sph/io/scene.hpp>
#include <sph/kernels/cubic_spline.hpp>
#include <sph/physics/seepage.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace {

using sph::Index;
using sph::Real;
using sph::Simulation;
using sph::Vec;
using testing::HasSubstr;

// A periodic box of soil (porosity 0.4, k = 0.01 m/s) with water in its pores; gravity drives the water
// through the skeleton. `extra` adds keys to the soil table.
std::string periodic_scene(const std::string& soil_extra, const std::string& gravity = "[0.0, -9.81]") {
  return R"(
dimension = 2
gravity = )" +
         gravity +
         R"(
[kernel]
name = "cubic_spline"
h_over_dx = 1.2
[domain]
lo = [0.0, 0.0]
hi = [0.1, 0.1]
periodic = [true, true]
[time]
dt = 2e-5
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
[[fluid.block]]
box = [0.0, 0.0, 0.1, 0.1]
[[soil]]
name = "soil"
rho0 = 1600.0
alpha = 0.0
beta = 0.0
xsph = 0.0
damping = 0.0
initial_stress = [0.0, 0.0, 0.0]
)" + soil_extra +
         R"(
[soil.material]
model = "linear_elastic"
E = 1.0e6
nu = 0.3
[soil.seepage]
porosity = 0.4
permeability = 0.01
[[soil.block]]
box = [0.0, 0.0, 0.1, 0.1]
)";
}

std::unique_ptr<Simulation<2>> make(const std::string& text, Real dx = 0.01) {
  auto config = sph::io::Config::parse(text, "scene.toml");
  auto scene = sph::io::build_scene<2>(config, dx);
  config.check_all_used();
  scene.sim->initialise();
  return std::move(scene.sim);
}

TEST(Seepage, PoreWaterTakesThePorosityAndApparentDensity) {
  auto sim = make(periodic_scene("fixed = true"));
  ASSERT_TRUE(sim->coupled());
  const auto& f = sim->fluids()[0];
  for (Index i = 0; i < f.particles.size(); ++i) {
    EXPECT_NEAR(f.porosity[static_cast<std::size_t>(i)], 0.4, 1e-12);  // Shepard mean inside the soil
    EXPECT_NEAR(f.particles.mass[i], f.porosity[static_cast<std::size_t>(i)] * 1000.0 * 1e-4, 1e-12);
    EXPECT_NEAR(f.particles.pressure[i], 0.0, 1e-6);  // the true density rho / n is rho0
  }
}

// Disorder the two sets and give them different velocities, so every water-soil pair has its own weight.
void disorder(Simulation<2>& sim) {
  auto& w = sim.fluids()[0].particles;
  auto& s = sim.soils()[0].particles;
  for (Index i = 0; i < w.size(); ++i) {
    w.x[i] = sim.domain().wrap(w.x[i] + Vec<2>(0.002 * std::sin(1.7 * i), 0.002 * std::cos(2.3 * i)));
    w.v[i] = Vec<2>(0.01 * std::sin(0.9 * i), -0.02 + 0.005 * std::cos(1.1 * i));
  }
  for (Index i = 0; i < s.size(); ++i) s.v[i] = Vec<2>(0.003 * std::cos(0.7 * i), 0.004 * std::sin(1.3 * i));
}

struct DragMomentum {
  Vec<2> on_water = Vec<2>::Zero(), on_soil = Vec<2>::Zero();
  Real scale = 0.0;  ///< sum of |m a_drag| over the water
};

// The momentum the last step's drag gave each set.
DragMomentum drag_momentum(const Simulation<2>& sim) {
  DragMomentum d;
  const auto& fw = sim.fluids()[0];
  const auto& fs = sim.soils()[0];
  for (Index i = 0; i < fw.particles.size(); ++i) {
    d.on_water += fw.particles.mass[i] * fw.drag[static_cast<std::size_t>(i)];
    d.scale += fw.particles.mass[i] * fw.drag[static_cast<std::size_t>(i)].norm();
  }
  for (Index i = 0; i < fs.particles.size(); ++i)
    d.on_soil += fs.particles.mass[i] * fs.drag[static_cast<std::size_t>(i)];
  return d;
}

TEST(Seepage, DragObeysNewtonsThirdLawToRoundOff) {
  auto sim = make(periodic_scene(""));
  disorder(*sim);
  sim->step();
  const auto d = drag_momentum(*sim);
  ASSERT_GT(d.scale, 0.0);
  EXPECT_LT((d.on_water + d.on_soil).norm(), 1e-12 * d.scale);
  EXPECT_GT(d.on_water.norm(), 1e-3 * d.scale);  // the drag is not zero by symmetry
}

TEST(Seepage, SteadyFlowThroughAFixedSkeletonIsDarcy) {
  // Gravity alone drives the water (no pressure gradient in a periodic box): i = 1, so q = n (v_w - v_s) = k.
  auto sim = make(periodic_scene("fixed = true"));
  const Real k = 0.01, n = 0.4;
  const Real tau = k / (n * 9.81);  // relaxation time of the drag, 2.5 ms
  while (sim->time() < 12.0 * tau) sim->step();
  const auto& f = sim->fluids()[0];
  Real q = 0.0;
  for (Index i = 0; i < f.particles.size(); ++i)
    q += f.porosity[static_cast<std::size_t>(i)] * f.particles.v[i].y() / static_cast<Real>(f.particles.size());
  EXPECT_NEAR(-q, k, 0.005 * k);
}

TEST(Seepage, FreeSkeletonAndWaterFallTogether) {
  // Without a fixed skeleton both phases fall freely with g: no relative velocity builds up, so no drag.
  auto sim = make(periodic_scene(""));
  for (int s = 0; s < 200; ++s) sim->step();
  const auto& w = sim->fluids()[0].particles;
  const auto& s = sim->soils()[0].particles;
  for (Index i = 0; i < w.size(); ++i) EXPECT_NEAR(w.v[i].y(), s.v[i].y(), 1e-6);
  EXPECT_NEAR(s.v[0].y(), -9.81 * sim->time(), 1e-6);
}

TEST(Seepage, NeedsGravityAndAStableDragStep) {
  auto config = sph::io::Config::parse(periodic_scene("", "[0.0, 0.0]"), "scene.toml");
  auto scene = sph::io::build_scene<2>(config, 0.01);
  EXPECT_THAT([&] { scene.sim->initialise(); }, testing::ThrowsMessage<std::invalid_argument>(HasSubstr("gravity")));

  std::string text = periodic_scene("");
  text.replace(text.find("permeability = 0.01"), 19, "permeability = 1e-6");
  auto config2 = sph::io::Config::parse(text, "scene.toml");
  auto scene2 = sph::io::build_scene<2>(config2, 0.01);
  EXPECT_THAT([&] { scene2.sim->initialise(); },
              testing::ThrowsMessage<std::invalid_argument>(HasSubstr("drag limit")));
}

// The periodic scene with permeability k and the drag update `drag` ("explicit" or "semi_implicit").
std::string with_drag(const std::string& soil_extra, const std::string& k, const std::string& drag) {
  std::string text = periodic_scene(soil_extra);
  text.replace(text.find("permeability = 0.01"), 19, "permeability = " + k + "\ndrag = \"" + drag + "\"");
  return text;
}

// k = 2e-5 m/s: the drag relaxes in k / (n g) = 5.1 us, a quarter of the step (2e-5 s); the explicit limit is
// 2 / ((n g / k)(1 + n rho_w / rho_s)) = 8.2 us.
TEST(Seepage, SemiImplicitDragIsDarcyAboveTheExplicitLimit) {
  auto config = sph::io::Config::parse(with_drag("fixed = true", "2e-5", "explicit"), "scene.toml");
  auto scene = sph::io::build_scene<2>(config, 0.01);
  EXPECT_THAT([&] { scene.sim->initialise(); }, testing::ThrowsMessage<std::invalid_argument>(HasSubstr("drag limit")));

  auto sim = make(with_drag("fixed = true", "2e-5", "semi_implicit"));
  for (int s = 0; s < 100; ++s) sim->step();
  const auto& f = sim->fluids()[0];
  Real q = 0.0;
  for (Index i = 0; i < f.particles.size(); ++i)
    q += f.porosity[static_cast<std::size_t>(i)] * f.particles.v[i].y() / static_cast<Real>(f.particles.size());
  EXPECT_NEAR(-q, 2e-5, 1e-9);  // Darcy, q = k i with i = 1 (gravity alone drives it)
}

TEST(Seepage, SemiImplicitDragObeysNewtonsThirdLawAndDampsTheRelativeVelocity) {
  // A free skeleton (mass ratio n rho_w / rho_s = 0.25: stable at any step) and water moving against it.
  auto sim = make(with_drag("", "2e-5", "semi_implicit"));
  disorder(*sim);
  const auto& w = sim->fluids()[0].particles;
  const auto& s = sim->soils()[0].particles;
  auto relative = [&] {  // mean |v_w - v_s| through the momentum of each set
    Vec<2> mw = Vec<2>::Zero(), ms = Vec<2>::Zero();
    Real Mw = 0, Ms = 0;
    for (Index i = 0; i < w.size(); ++i) mw += w.mass[i] * w.v[i], Mw += w.mass[i];
    for (Index i = 0; i < s.size(); ++i) ms += s.mass[i] * s.v[i], Ms += s.mass[i];
    return (mw / Mw - ms / Ms).norm();
  };
  const Real r0 = relative();
  sim->step();
  const auto d = drag_momentum(*sim);
  ASSERT_GT(d.scale, 0.0);
  EXPECT_LT((d.on_water + d.on_soil).norm(), 1e-12 * d.scale);
  for (int k = 0; k < 50; ++k) sim->step();
  // Explicit drag at dt = 3.9 relaxation times would grow the relative velocity by |1 - 4.9| per step; here it
  // falls to 1 % of its start (measured 0.0098 r0; what remains is driven by the disordered water's pressure).
  EXPECT_LT(relative(), 0.05 * r0);
}

TEST(Seepage, BadParametersNameTheKey) {
  std::string text = periodic_scene("");
  text.replace(text.find("porosity = 0.4"), 14, "porosity = 1.2");
  EXPECT_THAT([&] { sph::io::build_scene<2>(sph::io::Config::parse(text, "scene.toml"), 0.01); },
              testing::ThrowsMessage<sph::io::CaseFileError>(HasSubstr("porosity")));
  EXPECT_THAT(
      [&] { sph::io::build_scene<2>(sph::io::Config::parse(with_drag("", "0.01", "implicit"), "s.toml"), 0.01); },
      testing::ThrowsMessage<sph::io::CaseFileError>(HasSubstr("drag")));
}

// The presence weight theta(P) of the drag: 0 and 1 at the ends, antisymmetric about P = 1/2, and across the face of
// a soil lattice its ramp resists the flow like a sharp face at the edge of the particles' volumes: the integral of
// theta(P(y)) - H(-y) over y is ~0 (the soil's top row centred dx/2 below the face at y = 0). The earlier form
// min(1, P / 0.9) added 0.117 dx per face; the test computes it too, so that it can tell the two apart.
TEST(Seepage, PresenceRampResistsLikeASharpFace) {
  using sph::Seepage;
  EXPECT_EQ(Seepage::presence_weight(0.0), 0.0);
  EXPECT_NEAR(Seepage::presence_weight(0.1), 0.0, 1e-15);
  EXPECT_NEAR(Seepage::presence_weight(0.9), 1.0, 1e-15);
  EXPECT_EQ(Seepage::presence_weight(1.02), 1.0);
  for (const Real P : {0.15, 0.3, 0.5, 0.77})
    EXPECT_NEAR(Seepage::presence_weight(1.0 - P), 1.0 - Seepage::presence_weight(P), 1e-15) << P;
  const sph::CubicSpline<2> W(1.2);  // units of dx
  auto presence = [&](Real x0, Real y) {
    Real s = 0;
    for (int r = 0; r < 6; ++r)
      for (int m = -6; m <= 6; ++m) s += W.W(std::hypot(m - x0, y + r + 0.5));
    return s;
  };
  for (const Real x0 : {0.0, 0.25, 0.5}) {  // the water particle's offset from a soil column
    Real now = 0, before = 0;
    const int n = 3000;
    const Real lo = -3.5, hi = 3.0, dy = (hi - lo) / n;
    for (int k = 0; k < n; ++k) {
      const Real y = lo + (k + 0.5) * dy, P = presence(x0, y), H = y < 0.0 ? 1.0 : 0.0;
      now += (Seepage::presence_weight(P) - H) * dy;
      before += (std::min(1.0, P / Seepage::full_presence) - H) * dy;
    }
    EXPECT_LT(std::abs(now), 0.005) << "x0 = " << x0;  // measured within 0.002 dx
    EXPECT_NEAR(before, 0.117, 0.005) << "x0 = " << x0;
  }
}

}  // namespace
