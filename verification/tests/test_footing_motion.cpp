// footing::motion_under, the footing cases' diagnostic of how the soil under a rough footing moves with it: on the
// sand case's own scene, soil that moves with the footing gives a core velocity of 1 and no slip, soil at rest 0
// and a slip of 1, and a first row sliding sideways slips by its sliding speed while the core below it is unmoved.
#include "footing.hpp"

#include <sph/io/case_file.hpp>
#include <sph/io/scene.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace {

using sph::Index;
using sph::Vec;
using namespace sph::verify;

struct Scene {
  sph::io::Config config;
  sph::io::Scene<2> scene;
};

Scene sand_scene(double dx) {
  const auto file =
      std::filesystem::path(SPH_SOURCE_DIR) / "verification" / "cases" / "bearing_capacity_sand" / "case.toml";
  auto config = sph::io::Config::load(file);
  auto scene = sph::io::build_scene<2>(config, dx);
  return {std::move(config), std::move(scene)};
}

TEST(FootingMotion, SoilMovingWithTheFootingOrAtRest) {
  const double dx = 0.01, B = 0.07;
  auto s = sand_scene(dx);
  auto& sim = *s.scene.sim;
  const Vec<2> v_footing = sim.boundaries().back().velocity;
  ASSERT_LT(v_footing[1], 0.0);
  auto& p = sim.soils()[0].particles;
  for (Index i = 0; i < p.size(); ++i) p.v[i] = v_footing;
  auto [core, slip] = footing::motion_under(sim, dx, B);
  EXPECT_NEAR(core, 1.0, 1e-12);
  EXPECT_NEAR(slip, 0.0, 1e-12);
  for (Index i = 0; i < p.size(); ++i) p.v[i].setZero();
  std::tie(core, slip) = footing::motion_under(sim, dx, B);
  EXPECT_NEAR(core, 0.0, 1e-12);
  EXPECT_NEAR(slip, 1.0, 1e-12);
}

TEST(FootingMotion, AFirstRowSlidingOutwardSlipsWhileTheCoreStaysPut) {
  const double dx = 0.01, B = 0.07;
  auto s = sand_scene(dx);
  auto& sim = *s.scene.sim;
  const double V = sim.boundaries().back().velocity.norm();
  const auto span = footing::footing_span(sim, dx);
  const double xc = 0.5 * (span.x0 + span.x1);
  auto& p = sim.soils()[0].particles;
  int first_row = 0;
  for (Index i = 0; i < p.size(); ++i) {
    p.v[i].setZero();
    if (p.x[i][1] > span.base - dx && p.x[i][0] > span.x0 && p.x[i][0] < span.x1) {
      // moving down with the footing and sliding away from its axis at 3 V: |v - v_footing| = 3 V
      p.v[i] = Vec<2>(std::copysign(3.0 * V, p.x[i][0] - xc), -V);
      ++first_row;
    }
  }
  ASSERT_EQ(first_row, 6) << "the soil columns under a 7-particle footing (its edges fall on soil columns)";
  const auto [core, slip] = footing::motion_under(sim, dx, B);
  EXPECT_NEAR(slip, 3.0, 1e-12);
  // The core (within B/4 of the axis, B/4 deep: rows 0.195 and 0.185 at dx = 0.01 m) holds the first row's
  // 4 central particles, moving down at V, and 4 at rest below them.
  EXPECT_NEAR(core, 0.5, 1e-12);
}

}  // namespace
