// max_shear_strain (harness/net_strain.hpp) on lattices moved by known deformations: exact for homogeneous ones
// (including a large rotation, which is no strain), local where the deformation is local, NaN where no strain
// can be fitted.
#include "net_strain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using sph::Real;
using V2 = sph::Vec<2>;
using V3 = sph::Vec<3>;

std::vector<V2> lattice2(int nx, int ny, Real dx) {
  std::vector<V2> x;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) x.emplace_back((i + 0.5) * dx, (j + 0.5) * dx);
  return x;
}

TEST(NetStrain, SimpleShearGivesItsGreenLagrangeMaximumShearEverywhere) {
  const Real dx = 0.01, g = 0.3;
  const auto x0 = lattice2(12, 10, dx);
  std::vector<V2> x;
  for (const auto& p : x0) x.emplace_back(p[0] + g * p[1], p[1]);
  const auto gamma = sph::verify::max_shear_strain<2>(x0, x, 1.5 * dx);
  // F = [[1, g], [0, 1]]: E = [[0, g/2], [g/2, g^2/2]], so E_1 - E_2 = sqrt(g^4/4 + g^2).
  const Real exact = std::sqrt(g * g * g * g / 4.0 + g * g);
  for (const Real v : gamma) EXPECT_NEAR(v, exact, 1e-12);
}

TEST(NetStrain, ARigidRotationAndTranslationIsNoStrain) {
  const Real dx = 0.01, a = 1.1;  // 63 degrees
  const auto x0 = lattice2(8, 8, dx);
  std::vector<V2> x;
  for (const auto& p : x0)
    x.emplace_back(0.3 + std::cos(a) * p[0] - std::sin(a) * p[1], -0.2 + std::sin(a) * p[0] + std::cos(a) * p[1]);
  for (const Real v : sph::verify::max_shear_strain<2>(x0, x, 1.5 * dx)) EXPECT_NEAR(v, 0.0, 1e-12);
}

TEST(NetStrain, AStretchIn3DIsTheDifferenceOfItsLargestAndSmallestPrincipalStrains) {
  const Real dx = 0.01, s0 = 1.2, s1 = 1.0, s2 = 0.9;  // three distinct stretches: max - min, not max - middle
  std::vector<V3> x0, x;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) {
        x0.emplace_back(i * dx, j * dx, k * dx);
        x.emplace_back(s0 * i * dx, s1 * j * dx, s2 * k * dx);
      }
  for (const Real v : sph::verify::max_shear_strain<3>(x0, x, 1.5 * dx))
    EXPECT_NEAR(v, 0.5 * (s0 * s0 - s2 * s2), 1e-12);
}

TEST(NetStrain, ALocalDisplacementStrainsOnlyTheNeighboursThatSeeIt) {
  const Real dx = 0.01;
  const auto x0 = lattice2(9, 9, dx);
  auto x = x0;
  const std::size_t moved = 4 * 9 + 4;  // the middle particle, moved by 0.3 dx
  x[moved][0] += 0.3 * dx;
  const auto gamma = sph::verify::max_shear_strain<2>(x0, x, 1.5 * dx);
  // Its own neighbourhood is symmetric, so the fit sees a translation of the centre, no gradient; each neighbour
  // sees one of its own neighbours displaced and is strained; everything further away is not.
  EXPECT_NEAR(gamma[moved], 0.0, 1e-12);
  for (std::size_t i = 0; i < x0.size(); ++i) {
    if (i == moved) continue;
    if ((x0[i] - x0[moved]).norm() < 1.5 * dx)
      EXPECT_GT(gamma[i], 0.02) << i;
    else
      EXPECT_NEAR(gamma[i], 0.0, 1e-12) << i;
  }
}

TEST(NetStrain, NoFitWithoutEnoughNeighboursAndBadArgumentsAreRefused) {
  const std::vector<V2> line{{0.0, 0.0}, {0.01, 0.0}, {0.02, 0.0}};  // collinear: F is not determined
  for (const Real v : sph::verify::max_shear_strain<2>(line, line, 0.015)) EXPECT_TRUE(std::isnan(v));
  EXPECT_THROW(sph::verify::max_shear_strain<2>(line, {line[0]}, 0.015), std::invalid_argument);
  EXPECT_THROW(sph::verify::max_shear_strain<2>(line, line, 0.0), std::invalid_argument);
}

}  // namespace
