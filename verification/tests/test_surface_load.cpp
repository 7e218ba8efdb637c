// The surface traction's shares among the rows (cases/surface_load.hpp): they sum to 1, reach no deeper than the
// kernel, and match the ghost-layer sum computed independently here with the cubic spline's closed form.
#include "surface_load.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using sph::Real;

TEST(SurfaceLoad, SharesSumToOneAndStayWithinTheKernel) {
  const Real dx = 0.01;
  for (const Real ratio : {1.2, 1.3, 1.5}) {
    const auto share = sph::verify::traction_shares<2>(sph::make_kernel<2>("cubic_spline", ratio * dx), dx, 6);
    Real sum = 0;
    for (std::size_t r = 0; r < share.size(); ++r) {
      sum += share[r];
      EXPECT_GE(share[r], 0.0) << r;
      // A row whose centres lie deeper than 2h - dx/2 below the surface has no ghost within the support.
      if ((static_cast<Real>(r) + 0.5) * dx + 0.5 * dx >= 2.0 * ratio * dx) {
        EXPECT_EQ(share[r], 0.0) << "h/dx " << ratio << " row " << r;
      }
    }
    EXPECT_NEAR(sum, 1.0, 1e-14);
    EXPECT_GT(share[0], share[1]);
  }
}

TEST(SurfaceLoad, MatchesTheGhostLayerSumOfTheCubicSpline) {
  // dW/dr of the 2-D cubic spline in units of h = 1: alpha (-2q + 3q^2/2) for q < 1, -alpha (2 - q)^2 / 2 below 2.
  const Real alpha = 15.0 / (7.0 * std::numbers::pi);
  auto dWdr = [&](Real q) {
    return q < 1 ? alpha * (-2 * q + 1.5 * q * q) : q < 2 ? -alpha * 0.5 * (2 - q) * (2 - q) : 0;
  };
  const Real h = 1.2;  // in units of dx
  Real f[2] = {0, 0};
  for (int r = 0; r < 2; ++r)
    for (int g = 0; g < 4; ++g)
      for (int m = -4; m <= 4; ++m) {
        const Real y = -(r + 0.5) - (g + 0.5), d = std::hypot(static_cast<Real>(m), y);
        f[r] += -2.0 * dWdr(d / h) / (h * h * h) * y / d;  // -2 dW/dy per unit q dx, h^-3 for the 2-D units
      }
  const auto share = sph::verify::traction_shares<2>(sph::make_kernel<2>("cubic_spline", 1.2 * 0.01), 0.01, 3);
  EXPECT_NEAR(share[0], f[0] / (f[0] + f[1]), 1e-12);
  EXPECT_NEAR(share[1], f[1] / (f[0] + f[1]), 1e-12);
  EXPECT_NEAR(share[0], 0.9424, 1e-4);      // the numbers the consolidation case's comments quote
  EXPECT_NEAR(f[0] + f[1], -0.9908, 1e-4);  // the lattice's own total before normalisation (downward)
}

}  // namespace
