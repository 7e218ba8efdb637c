// The time-stepping engine: restart and thread-count bit-identity, stability-limit refusal, invalid
// states stopped with a message naming particle, field, step and time, and bad scene files.
#include <sph/io/run_case.hpp>
#include <sph/io/scene.hpp>
#include <sph/scheme/for_each_pair.hpp>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <tuple>

namespace {

using sph::Index;
using sph::Simulation;
using testing::HasSubstr;

// A small dam break: 10 x 20 water particles in a tank with no-slip walls.
const char* kScene = R"(
dimension = 2
gravity = [0.0, -9.81]
[kernel]
name = "cubic_spline"
h_over_dx = 1.2
[domain]
lo = [-0.05, -0.05]
hi = [0.45, 0.40]
periodic = [false, false]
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
nu = 1e-6
alpha = 0.05
beta = 0.0
xsph = 0.1
hydrostatic_level = 0.2
[[fluid.block]]
box = [0.0, 0.0, 0.1, 0.2]
[[boundary]]
name = "tank"
condition = "no_slip"
velocity = [0.0, 0.0]
record_force = true
[[boundary.wall]]
box = [0.0, 0.0, 0.4, 0.0]
pad = [3, 3, 3, 0]
normal = [0.0, 1.0]
[[boundary.wall]]
box = [0.0, 0.0, 0.0, 0.3]
pad = [3, 0, 0, 0]
normal = [1.0, 0.0]
)";

constexpr double kDx = 0.01;

std::unique_ptr<Simulation<2>> make(const std::string& text = kScene, double dx = kDx) {
  auto config = sph::io::Config::parse(text, "scene.toml");
  auto scene = sph::io::build_scene<2>(config, dx);
  config.check_all_used();
  scene.sim->initialise();
  return std::move(scene.sim);
}

void run_steps(Simulation<2>& sim, int n) {
  for (int k = 0; k < n; ++k) sim.step();
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void expect_identical(const Simulation<2>& a, const Simulation<2>& b) {
  ASSERT_EQ(a.step_count(), b.step_count());
  const double ta = a.time(), tb = b.time();
  EXPECT_EQ(std::memcmp(&ta, &tb, sizeof(double)), 0);
  const auto& p = a.fluids()[0].particles;
  const auto& q = b.fluids()[0].particles;
  EXPECT_TRUE(same_bits(p.x, q.x));
  EXPECT_TRUE(same_bits(p.v, q.v));
  EXPECT_TRUE(same_bits(p.rho, q.rho));
  EXPECT_TRUE(same_bits(p.pressure, q.pressure));
  EXPECT_TRUE(same_bits(p.dvdt, q.dvdt));
  EXPECT_TRUE(same_bits(a.boundaries()[0].particles.pressure, b.boundaries()[0].particles.pressure));
  EXPECT_EQ(std::memcmp(a.boundaries()[0].force.data(), b.boundaries()[0].force.data(), 2 * sizeof(double)), 0);
}

/// The first soil set of two simulations, to the bit: positions, velocities, stresses, plastic strain.
void expect_identical_soil(const Simulation<2>& a, const Simulation<2>& b) {
  ASSERT_EQ(a.step_count(), b.step_count());
  const auto& p = a.soils()[0].particles;
  const auto& q = b.soils()[0].particles;
  EXPECT_TRUE(same_bits(p.x, q.x));
  EXPECT_TRUE(same_bits(p.v, q.v));
  EXPECT_TRUE(same_bits(p.stress, q.stress));
  EXPECT_TRUE(same_bits(p.plastic_strain, q.plastic_strain));
}

TEST(Simulation, MovesAndStaysFinite) {
  auto sim = make();
  const auto y0 = sim->fluids()[0].particles.x[0][1];
  run_steps(*sim, 50);
  EXPECT_GT(sim->kinetic_energy(), 0.0);
  EXPECT_NE(sim->fluids()[0].particles.x[0][1], y0);
  // The tank carries (roughly) the weight of the water at the start of the collapse.
  EXPECT_LT(sim->boundaries()[0].force[1], 0.0);
}

TEST(Simulation, RestartFromCheckpointIsBitIdentical) {
  const auto dir = std::filesystem::temp_directory_path() / "sph_test_restart";
  std::filesystem::create_directories(dir);
  const auto cp = dir / "checkpoint.h5";
  auto straight = make();
  run_steps(*straight, 40);

  auto first = make();
  run_steps(*first, 20);
  sph::io::save_checkpoint(cp, *first, kScene);
  auto resumed = make();
  sph::io::load_checkpoint(cp, *resumed, kScene);
  run_steps(*resumed, 20);
  expect_identical(*straight, *resumed);
  std::filesystem::remove_all(dir);
}

TEST(Simulation, CheckpointOfAnotherCaseFileIsRefused) {
  const auto dir = std::filesystem::temp_directory_path() / "sph_test_restart2";
  std::filesystem::create_directories(dir);
  const auto cp = dir / "checkpoint.h5";
  auto sim = make();
  sph::io::save_checkpoint(cp, *sim, kScene);
  auto other = make();
  try {
    sph::io::load_checkpoint(cp, *other, std::string(kScene) + "\n# changed\n");
    FAIL() << "a checkpoint of another case file was accepted";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("different case file"));
  }
  std::filesystem::remove_all(dir);
}

TEST(Simulation, OneAndTwoThreadsGiveTheSameBits) {
  const int saved = omp_get_max_threads();
  // 50 x 100 = 5000 water particles: above sph::parallel_threshold, so the loops really run on 2 threads.
  const double dx = 0.002;
  std::string text = kScene;
  text.replace(text.find("dt = 1e-4"), 9, "dt = 2e-5");
  ASSERT_GT(make(text, dx)->fluids()[0].particles.size(), sph::parallel_threshold);
  omp_set_num_threads(1);
  auto one = make(text, dx);
  run_steps(*one, 10);
  omp_set_num_threads(2);
  auto two = make(text, dx);
  run_steps(*two, 10);
  omp_set_num_threads(saved);
  expect_identical(*one, *two);
}

TEST(Simulation, TimeStepAboveTheCflLimitIsRefused) {
  std::string text = kScene;
  text.replace(text.find("dt = 1e-4"), 9, "dt = 1e-2");
  try {
    make(text);
    FAIL() << "dt = 1e-2 s was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("exceeds the CFL limit"));
    EXPECT_THAT(e.what(), HasSubstr("c0 = 20"));
  }
}

TEST(Simulation, AdaptiveStepTakesTheLimit) {
  std::string text = kScene;
  text.replace(text.find("dt = 1e-4"), 9, "dt = 1e-2");
  text.replace(text.find("adaptive = false"), 16, "adaptive = true");
  auto sim = make(text);
  EXPECT_NEAR(sim->dt(), 0.25 * 1.2 * kDx / 20.0, 1e-12);
}

TEST(Simulation, NonFiniteStateStopsWithParticleFieldStepAndTime) {
  auto sim = make();
  run_steps(*sim, 3);
  const auto good = sim->fluids()[0].particles.x;
  sim->fluids()[0].particles.v[7][0] = std::nan("");
  try {
    sim->step();
    FAIL() << "a NaN velocity went unnoticed";
  } catch (const sph::SimulationError& e) {
    // The NaN reaches the neighbours of particle 7 within the step; the first bad particle is named.
    EXPECT_THAT(e.what(), HasSubstr("non-finite"));
    EXPECT_THAT(e.what(), HasSubstr("of particle "));
    EXPECT_THAT(e.what(), HasSubstr("set 'water'"));
    EXPECT_THAT(e.what(), HasSubstr("step 4"));
    EXPECT_THAT(e.what(), HasSubstr("t = "));
  }
  sim->restore_last_good();
  EXPECT_EQ(sim->step_count(), 3);
  EXPECT_EQ(sim->fluids()[0].particles.x, good);
}

// Before any step there is no state to go back to: restoring says so instead of emptying the sets.
TEST(Simulation, RestoringBeforeAnyStepThrows) {
  auto sim = make();
  const auto x = sim->fluids()[0].particles.x;
  EXPECT_THROW(sim->restore_last_good(), std::logic_error);
  EXPECT_EQ(sim->fluids()[0].particles.x, x);
}

// A particle that speeds up until the fixed step breaks the CFL limit stops the run, and the message names it.
TEST(Simulation, FastParticleBreakingTheCflLimitIsNamed) {
  auto sim = make();
  run_steps(*sim, 2);
  sim->fluids()[0].particles.v[5] = sph::Vec<2>(0.0, 50.0);  // c0 = 20 m/s: the limit halves and more
  try {
    sim->step();
    FAIL() << "a step above the CFL limit was taken";
  } catch (const sph::SimulationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("exceeds the CFL limit"));
    EXPECT_THAT(e.what(), HasSubstr("the fastest particle is 5 (id 5) of set 'water'"));
  }
}

TEST(Simulation, ParticleLeavingTheDomainStopsTheRun) {
  auto sim = make();
  sim->fluids()[0].particles.x[3] = sph::Vec<2>(0.2, 0.45);  // above the domain's top at y = 0.40
  try {
    sim->step();
    FAIL() << "a particle left the domain unnoticed";
  } catch (const sph::SimulationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("particle 3"));
    EXPECT_THAT(e.what(), HasSubstr("left the domain"));
  }
}

TEST(Scene, BadValuesNameFileKeyAndValue) {
  auto expect_error = [](const std::string& from, const std::string& to, const std::string& what) {
    std::string text = kScene;
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    try {
      make(text);
      FAIL() << "accepted: " << to;
    } catch (const sph::io::CaseFileError& e) {
      EXPECT_THAT(e.what(), HasSubstr("scene.toml"));
      EXPECT_THAT(e.what(), HasSubstr(what));
    }
  };
  expect_error("c0 = 20.0", "c0 = -20.0", "fluid[0].c0");
  expect_error("eos = \"tait\"", "eos = \"ideal_gas\"", "not one of: tait, linear");
  expect_error("h_over_dx = 1.2", "h_over_dx = \"1.2\"", "kernel.h_over_dx");
  expect_error("condition = \"no_slip\"", "condition = \"sticky\"", "boundary[0].condition");
  expect_error("pad = [3, 0, 0, 0]", "pad = [3, 0]", "needs 4 layer counts");
  expect_error("gravity = [0.0, -9.81]", "gravity = [0.0, -9.81, 0.0]", "must have 2 components");
  expect_error("xsph = 0.1", "xsph = 0.1\nxspf = 0.2", "unknown key fluid[0].xspf");
  expect_error("body_force = 0.25", "body_force = 0.25\nkinematics = \"frozen\"", "time.kinematics");
}

// A case's kernel study builds the same scene with another kernel; the case file's [kernel] keys are still checked.
TEST(Scene, KernelChoiceReplacesTheCaseFilesKernel) {
  const auto config = sph::io::Config::parse(kScene, "scene.toml");
  const auto plain = sph::io::build_scene<2>(config, kDx);
  EXPECT_EQ(plain.sim->kernel().index(), 0u);  // cubic_spline, as the file says
  EXPECT_DOUBLE_EQ(plain.sim->h(), 1.2 * kDx);
  const auto study = sph::io::build_scene<2>(config, kDx, sph::io::KernelChoice{"wendland_c2", 1.5});
  EXPECT_EQ(study.sim->kernel().index(), 1u);
  EXPECT_DOUBLE_EQ(study.sim->h(), 1.5 * kDx);
  EXPECT_EQ(study.sim->fluids()[0].particles.size(), plain.sim->fluids()[0].particles.size());
  EXPECT_NO_THROW(config.check_all_used());
  for (const auto& bad : {sph::io::KernelChoice{"gaussian", 1.5}, sph::io::KernelChoice{"wendland_c2", 0.5}}) {
    try {
      (void)sph::io::build_scene<2>(config, kDx, bad);
      FAIL() << "accepted kernel " << bad.name << ", h/dx = " << bad.h_over_dx;
    } catch (const sph::io::CaseFileError& e) {
      EXPECT_THAT(e.what(), HasSubstr("scene.toml"));
      EXPECT_THAT(e.what(), HasSubstr(bad.name == "gaussian" ? "gaussian" : "0.5"));
    }
  }
  // The case file's own keys are validated even when they are replaced.
  std::string text = kScene;
  text.replace(text.find("h_over_dx = 1.2"), 15, "h_over_dx = 9.0");
  try {
    (void)sph::io::build_scene<2>(sph::io::Config::parse(text, "scene.toml"), kDx,
                                  sph::io::KernelChoice{"wendland_c2", 1.5});
    FAIL() << "accepted h_over_dx = 9.0 in the file";
  } catch (const sph::io::CaseFileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scene.toml"));
    EXPECT_THAT(e.what(), HasSubstr("kernel.h_over_dx"));
  }
}

}  // namespace

namespace {

// A weak Drucker-Prager layer sheared by a fast plate: it yields within a few hundred steps.
const char* kShear = R"(
dimension = 2
gravity = [0.0, 0.0]
[kernel]
name = "cubic_spline"
h_over_dx = 1.2
[domain]
lo = [0.0, -0.05]
hi = [0.2, 0.25]
periodic = [true, false]
[time]
dt = 1e-5
adaptive = false
end = 1.0
cfl = 0.25
viscous = 0.125
body_force = 0.25
[output]
snapshot_every = 0.0
checkpoint_every = 0.0
series_every = 0.0
[[soil]]
name = "soil"
rho0 = 1800.0
alpha = 1.0
beta = 1.0
xsph = 0.0
damping = 0.0
initial_stress = [-10.0e3, -10.0e3, -10.0e3]
[soil.material]
model = "drucker_prager"
E = 15.0e6
nu = 0.35
phi = 30.0
c = 1.0e3
psi = 0.0
fit = "plane_strain_associated"
[[soil.block]]
box = [0.0, 0.0, 0.2, 0.2]
[[boundary]]
name = "base"
condition = "no_slip"
velocity = [0.0, 0.0]
record_force = false
[[boundary.wall]]
box = [0.0, 0.0, 0.2, 0.0]
pad = [0, 3, 0, 0]
normal = [0.0, 1.0]
[[boundary]]
name = "plate"
condition = "no_slip"
velocity = [1.0, 0.0]
record_force = true
[[boundary.wall]]
box = [0.0, 0.2, 0.2, 0.2]
pad = [0, 0, 0, 3]
normal = [0.0, -1.0]
)";

// A stress-free soil under gravity with a rigid body resting on it. The body's particles extrapolate their
// stress from the soil with Adami's body-force term, which gives a wall above the soil a tension of about
// rho g r; a body with soil_stress = "mirrored" shows each soil particle its own (zero) stress instead.
std::string resting_body(const std::string& soil_stress) {
  std::string text = kShear;
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("gravity = [0.0, 0.0]", "gravity = [0.0, -9.81]");
  replace("periodic = [true, false]", "periodic = [false, false]");
  replace("initial_stress = [-10.0e3, -10.0e3, -10.0e3]", "initial_stress = [0.0, 0.0, 0.0]");
  replace("velocity = [1.0, 0.0]", "velocity = [0.0, 0.0]");
  replace("name = \"plate\"\n", "name = \"plate\"\nsoil_stress = \"" + soil_stress + "\"\n");
  return text;
}

TEST(SoilSimulation, MirroredWallShowsTheSoilItsOwnStress) {
  auto extrapolated = make(resting_body("extrapolated"), 0.02);
  auto mirrored = make(resting_body("mirrored"), 0.02);
  extrapolated->step();
  mirrored->step();
  // The first step starts at rest: no viscosity, so a stress-free particle feels only gravity and the walls'
  // stress. Compare the top layer (next to the plate, far from the base).
  const auto& pe = extrapolated->soils()[0].particles;
  const auto& pm = mirrored->soils()[0].particles;
  int top = 0;
  for (Index i = 0; i < pm.size(); ++i) {
    if (pm.x[i][1] < 0.18) continue;
    ++top;
    EXPECT_NEAR(pm.dvdt[i][1], -9.81, 1e-12) << "particle " << i;
    EXPECT_GT(std::abs(pe.dvdt[i][1] + 9.81), 1e-3) << "particle " << i << ": the extrapolated wall should pull";
  }
  EXPECT_GT(top, 0);
  EXPECT_NEAR(mirrored->boundaries()[1].force.norm(), 0.0, 1e-12);
  EXPECT_GT(extrapolated->boundaries()[1].force.norm(), 0.0);
}

// Two water columns at rest, levels 0.20 and 0.10 m, on either side of a wall two particles thick (a sheet
// pile); `one_sided` is spliced into the pile's [[boundary]] table.
std::string thin_wall(const std::string& one_sided) {
  std::string text = kScene;
  const auto cut = text.find("[[fluid]]");
  text = text.substr(0, cut);
  auto water = [](const char* name, double level, const char* box) {
    return std::string("[[fluid]]\nname = \"") + name +
           "\"\nrho0 = 1000.0\nc0 = 20.0\neos = \"tait\"\nnu = 0.0\nalpha = 0.0\nbeta = 0.0\nxsph = 0.0\n"
           "hydrostatic_level = " +
           std::to_string(level) + "\n[[fluid.block]]\nbox = " + box + "\n";
  };
  text += water("left", 0.20, "[0.0, 0.0, 0.10, 0.20]");
  text += water("right", 0.10, "[0.12, 0.0, 0.30, 0.10]");
  text += R"([[boundary]]
name = "tank"
condition = "no_slip"
velocity = [0.0, 0.0]
record_force = false
[[boundary.wall]]
box = [0.0, 0.0, 0.3, 0.0]
pad = [3, 3, 3, 0]
normal = [0.0, 1.0]
[[boundary.wall]]
box = [0.0, 0.0, 0.0, 0.3]
pad = [3, 0, 0, 0]
normal = [1.0, 0.0]
[[boundary.wall]]
box = [0.3, 0.0, 0.3, 0.3]
pad = [0, 0, 3, 0]
normal = [-1.0, 0.0]
[[boundary]]
name = "pile"
condition = "no_slip"
velocity = [0.0, 0.0]
record_force = true
)" + one_sided +
          R"(
[[boundary.wall]]
box = [0.10, 0.0, 0.11, 0.3]
pad = [0, 0, 0, 0]
normal = [-1.0, 0.0]
[[boundary.wall]]
box = [0.11, 0.0, 0.12, 0.3]
pad = [0, 0, 0, 0]
normal = [1.0, 0.0]
)";
  return text;
}

TEST(Simulation, OneSidedWallShowsEachFaceItsOwnSidesPressure) {
  auto one = make(thin_wall("one_sided = true"));
  auto two = make(thin_wall(""));
  one->step();
  two->step();
  // Each face should carry the hydrostatic pressure of the water it faces (Adami's extrapolation from one side),
  // rho g (level - y), compared over its wetted height away from the base and the surface.
  auto worst = [](const Simulation<2>& sim) {
    const auto& w = sim.boundaries()[1].particles;
    double err = 0.0;
    for (Index i = 0; i < w.size(); ++i) {
      const double level = w.normal[i][0] < 0.0 ? 0.20 : 0.10;
      const double y = w.x[i][1];
      if (y < 0.03 || y > level - 0.03) continue;
      err = std::max(err, std::abs(w.pressure[i] / (1000.0 * 9.81 * (level - y)) - 1.0));
    }
    return err;
  };
  // Measured: 3e-5 one-sided (the extrapolation is exact for a hydrostatic field), 0.043 without.
  EXPECT_LT(worst(*one), 1e-3);
  EXPECT_GT(worst(*two), 0.02) << "without one_sided the faces should mix the two sides' pressures";
  // The pile holds back the difference of the two hydrostatic thrusts, rho g (0.2^2 - 0.1^2) / 2 = 147 N/m.
  // The first step's force is sampled from the particle pressures; it is checked to 15 % (two layers of wall).
  EXPECT_NEAR(one->boundaries()[1].force[0], 147.15, 0.15 * 147.15);  // pushed towards +x, the low side
}

// Above the low side's water the low face has nothing to face: it then serves the high side's water (a row at
// zero pressure there would let that water leak into the pile), with that water's hydrostatic pressure.
TEST(Simulation, OneSidedWallAboveTheLowWaterServesTheHighSide) {
  auto sim = make(thin_wall("one_sided = true"));
  sim->step();
  const auto& w = sim->boundaries()[1].particles;
  int checked = 0;
  for (Index i = 0; i < w.size(); ++i) {
    const double y = w.x[i][1];
    if (w.normal[i][0] < 0.0 || y < 0.10 + 0.03 || y > 0.20 - 0.03) continue;  // the low face, dry on its side
    // Extrapolated across the pile (from 1.5 dx away rather than 0.5 dx): hydrostatic to within a few percent.
    EXPECT_NEAR(w.pressure[i] / (1000.0 * 9.81 * (0.20 - y)), 1.0, 0.05) << "at y = " << y;
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

// Small-deformation kinematics: the plate pushes the soil (its velocity reaches the soil through the wall's
// mirrored velocity) and the stresses change, but no particle moves and no density changes.
TEST(SoilSimulation, SmallDeformationMovesNothingButLoadsTheSoil) {
  auto sim = make(kShear, 0.02);
  sim->set_small_deformation(true);
  ASSERT_TRUE(sim->small_deformation());
  const auto x0 = sim->soils()[0].particles.x;
  const auto rho0 = sim->soils()[0].particles.rho;
  const auto plate0 = sim->boundaries()[1].particles.x;
  const auto s0 = sim->soils()[0].particles.stress;
  for (int k = 0; k < 20; ++k) sim->step();
  const auto& p = sim->soils()[0].particles;
  double stress_change = 0.0, speed = 0.0;
  for (Index i = 0; i < p.size(); ++i) {
    const auto u = static_cast<std::size_t>(i);
    EXPECT_EQ(p.x[i], x0[u]) << "particle " << i;
    EXPECT_EQ(p.rho[i], rho0[u]) << "particle " << i;
    stress_change = std::max(stress_change, (p.stress[i] - s0[u]).norm());
    speed = std::max(speed, p.v[i].norm());
  }
  const auto& plate = sim->boundaries()[1].particles.x;
  for (std::size_t j = 0; j < plate.size(); ++j) EXPECT_EQ(plate[j], plate0[j]);
  EXPECT_GT(speed, 0.01) << "the plate (1 m/s) should drag the soil beside it";
  EXPECT_GT(stress_change, 1.0) << "the soil should be sheared";
}

// Under small deformation the neighbour lists are built once and kept while no particle moves; a soil or boundary
// particle moved from outside (as a case may do between steps) makes the next step build them again. Large
// deformation rebuilds every step.
TEST(SoilSimulation, SmallDeformationKeepsTheNeighbourListsWhileNothingMoves) {
  auto kept = make(kShear, 0.02);
  kept->set_small_deformation(true);
  for (int k = 0; k < 10; ++k) kept->step();
  EXPECT_EQ(kept->neighbor_builds(), 1);
  kept->soils()[0].particles.x[3][1] += 1e-3;  // still inside the layer
  kept->step();
  EXPECT_EQ(kept->neighbor_builds(), 2) << "a moved soil particle should make the lists be built again";
  kept->step();
  EXPECT_EQ(kept->neighbor_builds(), 2);
  kept->boundaries()[0].particles.x[0][0] += 1e-4;
  kept->step();
  EXPECT_EQ(kept->neighbor_builds(), 3) << "a moved boundary particle should make the lists be built again";

  auto large = make(kShear, 0.02);
  for (int k = 0; k < 5; ++k) large->step();
  EXPECT_EQ(large->neighbor_builds(), 5);
}

// Kept lists give the numbers of rebuilt ones: 10 small-deformation steps straight through (one build) against 5,
// a checkpoint, and 5 more in a fresh simulation loaded from it (which builds its lists anew), to the bit.
TEST(SoilSimulation, SmallDeformationWithKeptListsEqualsRebuiltListsBitForBit) {
  const auto dir = std::filesystem::temp_directory_path() / "sph_test_small_def_lists";
  std::filesystem::create_directories(dir);
  const auto cp = dir / "checkpoint.h5";
  auto straight = make(kShear, 0.02);
  straight->set_small_deformation(true);
  run_steps(*straight, 10);
  ASSERT_EQ(straight->neighbor_builds(), 1);

  auto first = make(kShear, 0.02);
  first->set_small_deformation(true);
  run_steps(*first, 5);
  sph::io::save_checkpoint(cp, *first, kShear);
  auto resumed = make(kShear, 0.02);
  resumed->set_small_deformation(true);
  sph::io::load_checkpoint(cp, *resumed, kShear);
  run_steps(*resumed, 5);
  expect_identical_soil(*straight, *resumed);
  double speed = 0.0;
  for (const auto& v : straight->soils()[0].particles.v) speed = std::max(speed, v.norm());
  EXPECT_GT(speed, 0.0) << "the plate should have set the soil moving";
  std::filesystem::remove_all(dir);
}

// The reaction per soil particle (what a case splits a footing's force by) is the recorded force, pair by pair:
// its sum over the soil equals the set's force to round-off, and only the particles within the kernel's reach of
// the plate contribute.
TEST(SoilSimulation, ReactionPerSoilParticleSumsToTheRecordedForce) {
  auto sim = make(kShear, 0.02);
  for (int k = 0; k < 5; ++k) sim->step();
  const auto& plate = sim->boundaries()[1];
  const auto& p = sim->soils()[0].particles;
  ASSERT_EQ(plate.soil_reaction.size(), 1u);
  ASSERT_EQ(plate.soil_reaction[0].size(), static_cast<std::size_t>(p.size()));
  sph::Vec<2> sum = sph::Vec<2>::Zero();
  int touching = 0;
  for (Index i = 0; i < p.size(); ++i) {
    const auto& f = plate.soil_reaction[0][static_cast<std::size_t>(i)];
    sum += f;
    if (f.norm() > 0.0) {
      ++touching;
      EXPECT_GT(p.x[i][1], 0.2 - 2.0 * 1.2 * 0.02 - 1e-9) << "particle " << i << " is beyond the plate's reach";
    }
  }
  EXPECT_GT(touching, 0);
  EXPECT_GT(plate.force.norm(), 0.0);
  EXPECT_NEAR((sum - plate.force).norm(), 0.0, 1e-12 * plate.force.norm() + 1e-12);
  // The base does not record its force, and so keeps no reaction either.
  EXPECT_TRUE(sim->boundaries()[0].soil_reaction.empty());
}

// Soil particles bonded to a moving plate (a perfectly rough contact) move with it exactly, and the plate's recorded
// force includes what holds them and bears their weight: with every wall recording, the free soil's momentum rate
// plus the walls' recorded forces is the weight of the whole soil, bonded particles included. It fails if the bonded
// particles' share is left out, or if their weight is not the plate's.
TEST(SoilSimulation, BondedParticlesMoveWithTheirBodyWhichRecordsTheForceHoldingThem) {
  std::string text = kShear;
  text.replace(text.find("record_force = false"), 20, "record_force = true");  // the base records too
  text.replace(text.find("gravity = [0.0, 0.0]"), 20, "gravity = [0.0, -9.81]");
  auto sim = make(text, 0.02);
  const auto& p = sim->soils()[0].particles;
  std::vector<Index> top;
  for (Index i = 0; i < p.size(); ++i)
    if (p.x[i][1] > 0.2 - 0.02) top.push_back(i);
  ASSERT_EQ(top.size(), 10u);
  sim->bond(1, 0, top);
  const auto x0 = p.x;
  const int steps = 20;
  for (int k = 0; k < steps; ++k) sim->step();
  const auto& plate = sim->boundaries()[1];
  std::vector<char> bonded(static_cast<std::size_t>(p.size()), 0);
  for (const Index i : top) {
    bonded[static_cast<std::size_t>(i)] = 1;
    EXPECT_EQ(p.v[i], plate.velocity) << "particle " << i;
    const double dx = p.x[i][0] - x0[static_cast<std::size_t>(i)][0], moved = std::remainder(dx, 0.2);
    EXPECT_NEAR(moved, steps * sim->dt() * plate.velocity[0], 1e-12) << "particle " << i;
    EXPECT_EQ(p.x[i][1], x0[static_cast<std::size_t>(i)][1]) << "particle " << i;
  }
  sph::Vec<2> balance = sph::Vec<2>::Zero(), held = sph::Vec<2>::Zero(), weight = sph::Vec<2>::Zero(),
              bonded_weight = sph::Vec<2>::Zero();
  for (Index i = 0; i < p.size(); ++i) {
    const bool b = bonded[static_cast<std::size_t>(i)];
    (b ? held : balance) += p.mass[i] * p.dvdt[i];
    weight += p.mass[i] * sim->gravity();
    if (b) bonded_weight += p.mass[i] * sim->gravity();
  }
  for (const auto& b : sim->boundaries()) balance += b.force;
  ASSERT_GT(held.norm(), 1e-3 * plate.force.norm()) << "the test needs the bonded particles to be held";
  ASSERT_GT(bonded_weight.norm(), 1e-6 * plate.force.norm()) << "and their weight to show";
  EXPECT_NEAR((balance - weight).norm(), 0.0, 1e-9 * plate.force.norm());
  sph::Vec<2> sum = sph::Vec<2>::Zero();  // the per-particle reaction still sums to the recorded force
  for (const auto& f : plate.soil_reaction[0]) sum += f;
  EXPECT_NEAR((sum - plate.force).norm(), 0.0, 1e-12 * plate.force.norm());
  sim->bond(1, 0, {});  // released: they are free soil again
  sim->step();
  EXPECT_NE(p.v[top[0]], plate.velocity);
}

TEST(SoilSimulation, BondingRefusesUnknownSetsAndParticles) {
  auto sim = make(kShear, 0.02);
  const Index n = sim->soils()[0].particles.size();
  auto refused = [&](std::size_t b, std::size_t s, std::vector<Index> ids, const std::string& text) {
    try {
      sim->bond(b, s, std::move(ids));
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr(text));
    }
  };
  refused(2, 0, {0}, "no boundary set 2");
  refused(1, 1, {0}, "no soil set 1");
  refused(1, 0, {n}, fmt::format("no particle {}", n));
  refused(1, 0, {-1}, "no particle -1");
  refused(1, 0, {3, 4, 3}, "particle 3 of soil set 'soil' is listed twice");
  sim->bond(0, 0, {3});
  refused(1, 0, {4, 3}, "particle 3 of soil set 'soil' is bonded to boundary set 'base'");
  sim->soils()[0].fixed = true;
  refused(0, 0, {3}, "soil set 'soil' is held fixed");
}

// A prescribed external acceleration enters the soil's momentum equation: from rest, with no gravity and a uniform
// initial stress, one step moves only the loaded particles' velocity by dt a (the others' by what the stress and
// walls give them, the same as without the load), and a table of the wrong size is refused.
TEST(SoilSimulation, ExternalAccelerationIsAddedToTheLoadedParticles) {
  auto plain = make(kShear, 0.02);
  auto loaded = make(kShear, 0.02);
  auto& S = loaded->soils()[0];
  const auto n = static_cast<std::size_t>(S.particles.size());
  S.external_acceleration.assign(n, sph::Vec<2>::Zero());
  const sph::Vec<2> a(0.0, -250.0);
  S.external_acceleration[3] = a;
  plain->step();
  loaded->step();
  const auto& p = plain->soils()[0].particles;
  const auto& q = S.particles;
  const double dt = loaded->time();
  EXPECT_NEAR((q.v[3] - p.v[3] - dt * a).norm(), 0.0, 1e-12);
  for (std::size_t i = 0; i < n; ++i) {
    if (i != 3) {
      ASSERT_EQ(p.v[static_cast<sph::Index>(i)], q.v[static_cast<sph::Index>(i)]) << i;
    }
  }
  // The load is a body force in the time-step limit: 0.25 sqrt(h / |a|) with h = 0.024 m.
  S.external_acceleration[3] = sph::Vec<2>(0.0, -2.4e6);
  EXPECT_NEAR(loaded->stable_dt().dt, 0.25 * std::sqrt(0.024 / 2.4e6), 1e-12);
  EXPECT_EQ(loaded->stable_dt().name, "body force");
  S.external_acceleration.resize(n - 1);
  EXPECT_THROW(loaded->step(), std::logic_error);
}

// A free elastic block, periodic in x, its surfaces at y = 0 and 0.2 m, compressed by the linear velocity field
// v = (0, -rate (y - 0.1)): the kernel-gradient-corrected velocity gradient (`velocity_gradient = "corrected"`) is
// exact for a linear field, also in the rows whose support the surfaces cut, where the plain sum sees about half.
std::string free_block(const std::string& gradient) {
  std::string text = kShear;
  text = text.substr(0, text.find("[[boundary]]"));
  const auto m = text.find("model = ");
  text = text.substr(0, m) + "model = \"linear_elastic\"\nE = 15.0e6\nnu = 0.3\n" +
         text.substr(text.find("[[soil.block]]"));
  auto swap = [&](const std::string& from, const std::string& to) { text.replace(text.find(from), from.size(), to); };
  swap("initial_stress = [-10.0e3, -10.0e3, -10.0e3]", "initial_stress = [0.0, 0.0, 0.0]");
  swap("alpha = 1.0\nbeta = 1.0", "alpha = 0.0\nbeta = 0.0");  // no viscous force to bend the field in the step
  if (!gradient.empty()) swap("damping = 0.0", "damping = 0.0\nvelocity_gradient = \"" + gradient + "\"");
  return text;
}

TEST(SoilSimulation, CorrectedVelocityGradientIsExactAtAFreeSurface) {
  const double rate = 1.0, E = 15.0e6, nu = 0.3;
  const double G = E / (2.0 * (1.0 + nu)), E_oed = E * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
  // One step from rest in the stress with the velocity field v(x): the ratio of the stress component (a, b) to the
  // exact one, `modulus` x rate x dt, worst over the interior rows and least over the top row (no viscosity; the
  // stress the predictor builds bends the velocity field by far less than the tolerances below).
  struct Ratios {
    double interior = 0.0, surface = 2.0, density = 2.0;
  };
  auto ratios = [&](const std::string& gradient, bool shear) {
    auto sim = make(free_block(gradient), 0.02);
    auto& p = sim->soils()[0].particles;
    const auto rho0 = p.rho;
    for (Index i = 0; i < p.size(); ++i)
      p.v[i] = shear ? sph::Vec<2>(rate * (p.x[i][1] - 0.1), 0.0) : sph::Vec<2>(0.0, -rate * (p.x[i][1] - 0.1));
    sim->step();
    const double dt = sim->time();
    Ratios out;
    int top = 0;
    for (Index i = 0; i < p.size(); ++i) {
      // Compression: sigma_yy = -E_oed rate dt; shear: sigma_xy = G rate dt (strain rate rate / 2).
      const double r = shear ? p.stress[i](0, 1) / (G * rate * dt) : p.stress[i](1, 1) / (-E_oed * rate * dt);
      if (p.x[i][1] > 0.18) {  // the top row, centres at 0.19 m
        out.surface = std::min(out.surface, r), ++top;
        // Compression: the density rises by rho rate dt (drho/dt = -rho div v).
        if (!shear)
          out.density = std::min(out.density, (p.rho[i] / rho0[static_cast<std::size_t>(i)] - 1.0) / (rate * dt));
      } else if (p.x[i][1] > 0.06 && p.x[i][1] < 0.14) {
        out.interior = std::max(out.interior, std::abs(r - 1.0));
      }
    }
    EXPECT_EQ(top, 10);
    return out;
  };
  // Measured: corrected 1e-16 inside and 1.000000 in the top row; plain 0.0092 inside and 0.495 in the top row.
  for (const bool shear : {false, true}) {
    const auto c = ratios("corrected", shear);
    EXPECT_LT(c.interior, 1e-6) << "shear " << shear;
    // Shear tells the order of the product: M^-1 L instead of L M^-1 would give half the shear rate here.
    EXPECT_NEAR(c.surface, 1.0, 1e-6) << "shear " << shear;
    const auto plain = ratios("", shear);                  // the plain sum (the default)
    EXPECT_LT(plain.interior, 0.02) << "shear " << shear;  // the lattice's partition of unity
    EXPECT_LT(plain.surface, 0.7) << "the plain sum should see about half the strain rate in the top row";
    if (!shear) {
      EXPECT_NEAR(c.density, 1.0, 1e-3);  // the density follows the corrected strain rate
      EXPECT_LT(plain.density, 0.7);
    }
  }
  EXPECT_THROW(make(free_block("fancy"), 0.02), std::exception);
}

TEST(SoilSimulation, ShearYieldsAccumulatesPlasticStrainAndRestartsBitIdentically) {
  const auto dir = std::filesystem::temp_directory_path() / "sph_test_soil_restart";
  std::filesystem::create_directories(dir);
  const auto cp = dir / "checkpoint.h5";
  auto straight = make(kShear, 0.02);
  run_steps(*straight, 400);
  const auto& eps = straight->soils()[0].particles.plastic_strain;
  EXPECT_GT(*std::max_element(eps.begin(), eps.end()), 0.0) << "the weak layer should have yielded";
  EXPECT_LT(straight->boundaries()[1].force[0], 0.0);  // the soil holds the plate back: the force on it points -x
  auto first = make(kShear, 0.02);
  run_steps(*first, 200);
  sph::io::save_checkpoint(cp, *first, kShear);
  auto resumed = make(kShear, 0.02);
  sph::io::load_checkpoint(cp, *resumed, kShear);
  run_steps(*resumed, 200);
  expect_identical_soil(*straight, *resumed);
  std::filesystem::remove_all(dir);
}

}  // namespace

namespace {

// Each kind of set carries only the fields the scheme uses; `all` (sets built by hand) carries every field.
TEST(ParticleSet, KindDecidesTheFieldsCarried) {
  using sph::ParticleKind;
  using sph::ParticleSet;
  ParticleSet<2> water("water", ParticleKind::fluid), soil("soil", ParticleKind::soil),
      wall("wall", ParticleKind::boundary), any("any");
  for (auto* p : {&water, &soil, &wall, &any}) p->resize(5);
  EXPECT_TRUE(water.stress.empty() && water.plastic_strain.empty() && water.normal.empty() && water.vbc.empty());
  EXPECT_EQ(water.pressure.size(), 5u);
  EXPECT_EQ(soil.stress.size(), 5u);
  EXPECT_EQ(soil.plastic_strain.size(), 5u);
  EXPECT_TRUE(soil.normal.empty() && soil.vbc.empty());
  EXPECT_EQ(wall.normal.size(), 5u);
  EXPECT_EQ(wall.stress.size(), 5u);
  EXPECT_EQ(any.vbc.size(), 5u);
  EXPECT_EQ(any.stress.size(), 5u);
}

// A scene's sets get their kinds: a water set carries no stress tensor.
TEST(ParticleSet, SceneSetsCarryOnlyTheirFields) {
  auto sim = make();
  ASSERT_FALSE(sim->fluids().empty());
  EXPECT_TRUE(sim->fluids()[0].particles.stress.empty());
  EXPECT_FALSE(sim->boundaries()[0].particles.normal.empty());
}

}  // namespace

namespace {

// kShear's 0.2 x 0.2 m block of soil without viscosity, under a uniform stress off the isotropic one (I1 = -150 kPa,
// sqrt(J2) = 27.25 kPa), either periodic in both axes (no walls) or between kShear's base and its plate held at rest,
// both with mirrored stress and velocity, no-slip or (`free_slip`) free-slip; `material` is the [soil.material] body.
std::string energy_block(const std::string& material, bool between_walls, const std::string& gravity = "0.0",
                         bool free_slip = false) {
  std::string text = kShear;
  auto swap = [&](const std::string& from, const std::string& to) { text.replace(text.find(from), from.size(), to); };
  if (free_slip)
    for (int k = 0; k < 2; ++k) swap("condition = \"no_slip\"", "condition = \"free_slip\"");
  swap("gravity = [0.0, 0.0]", "gravity = [0.0, " + gravity + "]");
  swap("alpha = 1.0\nbeta = 1.0", "alpha = 0.0\nbeta = 0.0");
  swap("initial_stress = [-10.0e3, -10.0e3, -10.0e3]", "initial_stress = [-77.25e3, -22.75e3, -50.0e3]");
  const auto m = text.find("model = ");
  text = text.substr(0, m) + material + "\n" + text.substr(text.find("[[soil.block]]"));
  if (!between_walls) {
    swap("lo = [0.0, -0.05]\nhi = [0.2, 0.25]\nperiodic = [true, false]",
         "lo = [0.0, 0.0]\nhi = [0.2, 0.2]\nperiodic = [true, true]");
    return text.substr(0, text.find("[[boundary]]"));
  }
  swap("velocity = [1.0, 0.0]", "velocity = [0.0, 0.0]");
  const std::string mirrored = "record_force = false\nsoil_stress = \"mirrored\"\nsoil_velocity = \"mirrored\"";
  swap("record_force = false", mirrored);
  swap("record_force = true", mirrored);
  return text;
}

const char* kElastic = "model = \"linear_elastic\"\nE = 10.0e6\nnu = 0.3";
// On the cone (sqrt(J2) = 3 alpha_phi p0 at a = 3 alpha_phi = 0.5445 for phi = 35 deg; the stress above has a =
// 0.545): the first step returns it to the surface, and every later plastic step flows along it.
const char* kAssociated =
    "model = \"drucker_prager\"\nE = 10.0e6\nnu = 0.3\nphi = 35.0\nc = 0.0\npsi = 35.0\nfit = "
    "\"plane_strain_associated\"";

// Sets every soil particle moving at a random velocity of up to 1 mm/s per component (a fixed seed).
void shake(sph::ParticleSet<2>& p) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  for (Index i = 0; i < p.size(); ++i) p.v[i] = sph::Vec<2>(u(rng), u(rng));
}

double total_energy(const Simulation<2>& s) { return s.kinetic_energy() + s.elastic_energy() + s.potential_energy(); }

}  // namespace

TEST(SoilSimulation, ElasticAndPotentialEnergiesOfAUniformBlock) {
  // sigma : C^-1 : sigma / 2 = (tr sigma)^2 / (18 K) + s : s / (4 G) = 150 + 96.53 J/m^3 (K = 8.333 MPa, G = 3.846 MPa)
  // over 0.04 m^2; the potential m_total g y_centroid = 1800 x 0.04 x 9.81 x 0.1 J/m.
  const double K = 10.0e6 / (3.0 * (1.0 - 0.6)), G = 10.0e6 / 2.6;
  const double s_s = 2.0 * 27.25e3 * 27.25e3;
  auto sim = make(energy_block(kElastic, false, "-9.81"), 0.01);
  EXPECT_NEAR(sim->elastic_energy(), 0.04 * (150.0e3 * 150.0e3 / (18.0 * K) + s_s / (4.0 * G)), 1e-9);
  EXPECT_NEAR(sim->potential_energy(), 1800.0 * 0.04 * 9.81 * 0.1, 1e-9);
  EXPECT_EQ(sim->kinetic_energy(), 0.0);
}

// The pair force sum_j m_j (sigma_i + sigma_j) / (rho_i rho_j) . grad_i W and the strain rate from L_i = sum_j V_j
// (v_j - v_i) (x) grad_i W are conjugate: their kinetic and elastic power cancel pair by pair, so a free elastic
// block without viscosity keeps its energy up to the time integration's error, and an associated cohesionless
// Drucker-Prager block, whose plastic flow dissipates nothing (sigma : eps_p_dot = lambda_dot k_c = 0), gains none.
// Walls with soil_stress and soil_velocity "mirrored" (WallVelocity) add no work of their own. Each block is set
// moving at up to 1 mm/s (kinetic energy kin0 = 2.3e-5 J/m against 9.86 J/m of elastic energy) and run 2000 steps;
// `rise` is the largest gain of the total over 200 steps. Measured: periodic elastic block, rise 0.001 kin0 and a
// loss of 0.027 kin0 over the run; between two mirrored no-slip walls 0.039 kin0 and 0.044 kin0 (with the walls'
// extrapolated stress and velocity instead, the rise is 0.41 kin0); between two mirrored free-slip walls 0.037 kin0
// and 0.044 kin0 (with sigma_w = sigma_i there instead of the normal projection of soil_wall_stress, the block blows
// up within 1000 steps: 214 m/s); the associated blocks never rise (they lose 0.26 / 0.30 mJ/m, the first step's
// return to the cone and the plastic flow's scaling back).
TEST(SoilSimulation, ConjugatePairTermsAndAMirroredWallCreateNoEnergy) {
  struct Block {
    const char* material;
    bool between_walls;
    double max_rise;  // / kin0
    bool free_slip = false;
  };
  for (const auto& b :
       {Block{kElastic, false, 0.01}, Block{kElastic, true, 0.1}, Block{kAssociated, false, 1e-9},
        Block{kAssociated, true, 1e-9}, Block{kElastic, true, 0.1, true}, Block{kAssociated, true, 1e-9, true}}) {
    auto sim = make(energy_block(b.material, b.between_walls, "0.0", b.free_slip), 0.01);
    shake(sim->soils()[0].particles);
    const double kin0 = sim->kinetic_energy();
    sim->step();  // the associated block's return to the cone
    const double first = total_energy(*sim);
    double last = first, rise = 0.0;
    for (int block = 0; block < 10; ++block) {
      for (int s = 0; s < 200; ++s) sim->step();
      const double e = total_energy(*sim);
      rise = std::max(rise, e - last);
      last = e;
    }
    const std::string what =
        fmt::format("{}, between walls {}, free-slip {}", b.material, b.between_walls, b.free_slip);
    EXPECT_LE(rise, b.max_rise * kin0) << what;
    EXPECT_LE(last, first) << what;                        // nothing gained over the run
    EXPECT_LT(first - last, 0.1 * kin0 + 1e-3) << what;    // and little lost: no damping crept in
    EXPECT_GT(sim->kinetic_energy(), 0.1 * kin0) << what;  // still moving
  }
  std::string bad = energy_block(kElastic, true);
  bad.replace(bad.find("soil_velocity = \"mirrored\""), 26, "soil_velocity = \"sideways\"");
  EXPECT_THROW(make(bad, 0.01), std::exception);
}
