// footing::motion_under, the footing cases' diagnostic of how the soil under a rough footing moves with it: on the
// sand case's own scene, soil that moves with the footing gives a core velocity of 1 and no slip, soil at rest 0
// and none of its first row stuck to the footing, a first row sliding sideways at its edges is not stuck there,
// and at dx = 0.005 m, where the core's edges fall on particle columns and a row, the core is still symmetric; below a
// bonded base (footing::Contact::bonded) the diagnostics skip the bonded row.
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
  auto m = footing::motion_under(sim, dx, B, 0.0);
  EXPECT_NEAR(m.core_velocity, 1.0, 1e-12);
  EXPECT_EQ(m.base_stuck, 1.0);
  for (Index i = 0; i < p.size(); ++i) p.v[i].setZero();
  m = footing::motion_under(sim, dx, B, 0.0);
  EXPECT_NEAR(m.core_velocity, 0.0, 1e-12);
  EXPECT_EQ(m.base_stuck, 0.0);
}

TEST(FootingMotion, AFirstRowSlidingOutwardAtItsEdgesIsNotStuckThere) {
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
      // moving down with the footing; the outer two on each side also slide away from its axis, at 0.6 V and 0.4 V:
      // |v - v_footing| = 0.6 V (slipping) and 0.4 V (still counted as moving with it, below V / 2)
      const double off = std::abs(p.x[i][0] - xc);
      const double slide = off > 0.025 ? 0.6 : off > 0.015 ? 0.4 : 0.0;
      p.v[i] = Vec<2>(std::copysign(slide * V, p.x[i][0] - xc), -V);
      ++first_row;
    }
  }
  ASSERT_EQ(first_row, 7) << "the 7 soil columns under the 7-particle footing (it stands over them)";
  const auto m = footing::motion_under(sim, dx, B, 0.0);
  EXPECT_EQ(m.row_particles, 7);
  EXPECT_NEAR(m.base_stuck, 5.0 / 7.0, 1e-12);  // the outer ones (x = 0.325, 0.385 m: 0.03 m off the axis) slip
  // The core (within B/4 of the axis, B/4 deep: rows 0.195 and 0.185 at dx = 0.01 m) holds the first row's
  // 3 central particles, moving down at V, and 3 at rest below them.
  EXPECT_EQ(m.core_particles, 6);
  EXPECT_NEAR(m.core_velocity, 0.5, 1e-12);
}

TEST(FootingMotion, TheRegionsAreSymmetricWhereTheirEdgesFallOnParticles) {
  const double dx = 0.005, B = 0.07;  // B/4 = 3.5 dx: the core's edges fall on columns x = 0.3375, 0.3725 m
  auto s = sand_scene(dx);
  auto& sim = *s.scene.sim;
  const auto m = footing::motion_under(sim, dx, B, 0.0);
  EXPECT_EQ(m.core_particles, 8 * 4) << "8 columns (x = 0.3375 ... 0.3725 m) by 4 rows (y = 0.1975 ... 0.1825 m)";
  EXPECT_EQ(m.row_particles, 14) << "14 columns under the footing (its edges fall between columns here)";
}

// Under a bonded base (footing::Contact::bonded) the first row moves with the footing by construction, so the
// diagnostics look below it: the first row under the footing is the one footing::first_row_under gives (the 7
// columns under it, symmetric about its axis), and with contact_depth = dx a first row at rest over soil that moves
// with the footing is all stuck, while with contact_depth = 0 none of it is.
TEST(FootingMotion, BelowABondedRowTheDiagnosticsSkipIt) {
  const double dx = 0.01, B = 0.07;
  auto s = sand_scene(dx);
  auto& sim = *s.scene.sim;
  const Vec<2> v_footing = sim.boundaries().back().velocity;
  const auto span = footing::footing_span(sim, dx);
  const auto row = footing::first_row_under(sim, dx);
  ASSERT_EQ(row.size(), 7u);
  auto& p = sim.soils()[0].particles;
  double offset = 0.0;
  for (const Index i : row) {
    EXPECT_NEAR(p.x[i][1], span.base - 0.5 * dx, 1e-12);
    offset += p.x[i][0] - 0.5 * (span.x0 + span.x1);
  }
  EXPECT_NEAR(offset, 0.0, 1e-12) << "the row is symmetric about the footing's axis";
  for (Index i = 0; i < p.size(); ++i) p.v[i] = v_footing;
  for (const Index i : row) p.v[i].setZero();
  const auto below = footing::motion_under(sim, dx, B, dx);
  EXPECT_EQ(below.row_particles, 7);
  EXPECT_EQ(below.base_stuck, 1.0);
  EXPECT_NEAR(below.core_velocity, 1.0, 1e-12);
  EXPECT_EQ(footing::motion_under(sim, dx, B, 0.0).base_stuck, 0.0);
}

}  // namespace
