// observed_order and grid_convergence (Roache 1994) on synthetic data with known answers.
#include "convergence.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace {

using sph::verify::grid_convergence;
using sph::verify::observed_order;

std::vector<double> errors(const std::vector<double>& dx, double c, double p) {
  std::vector<double> e;
  for (double h : dx) e.push_back(c * std::pow(h, p));
  return e;
}

TEST(ObservedOrder, RecoversThePowerOfSyntheticErrors) {
  const std::vector<double> dx = {0.1, 0.05, 0.025, 0.0125};
  for (double p : {1.0, 2.0, 4.0})
    for (double c : {1.0, 3.7, 1e-4}) EXPECT_NEAR(observed_order(dx, errors(dx, c, p)), p, 1e-10) << "p " << p;
  // Non-uniform spacings and just two levels.
  const std::vector<double> dx2 = {0.3, 0.07, 0.011};
  EXPECT_NEAR(observed_order(dx2, errors(dx2, 2.0, 2.0)), 2.0, 1e-10);
  EXPECT_NEAR(observed_order({0.2, 0.1}, {0.04, 0.01}), 2.0, 1e-12);
  // Errors that grow with refinement give a negative order.
  EXPECT_NEAR(observed_order(dx, errors(dx, 1.0, -1.0)), -1.0, 1e-10);
}

TEST(ObservedOrder, IsTheLeastSquaresSlope) {
  // Three points off a straight line: (x, y) = (ln dx, ln e) = (0, 0), (a, a), (2a, 4a) with a = ln 2. By hand,
  // n = 3, Sx = 3a, Sy = 5a, Sxx = 5a^2, Sxy = 9a^2, slope = (n Sxy - Sx Sy) / (n Sxx - Sx^2) = (27 - 15) / (15 - 9)
  // = 2.
  const double a = std::log(2.0);
  const std::vector<double> dx = {1.0, 2.0, 4.0};
  const std::vector<double> e = {1.0, std::exp(a), std::exp(4.0 * a)};
  EXPECT_NEAR(observed_order(dx, e), 2.0, 1e-12);
}

TEST(ObservedOrder, IgnoresNonPositiveErrorsAndSpacings) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> dx = {0.1, 0.08, 0.05, 0.03, 0.025, 0.0125, 0.01, 0.0};
  std::vector<double> e = errors(dx, 2.0, 2.0);
  e[1] = 0.0;    // an exact result: no information on the order
  e[3] = -1e-3;  // a signed error by mistake
  e[6] = nan;
  e[7] = 5.0;  // dx = 0 is ignored too
  EXPECT_NEAR(observed_order(dx, e), 2.0, 1e-10);
}

TEST(ObservedOrder, TooFewLevelsOrBadInput) {
  EXPECT_TRUE(std::isnan(observed_order({0.1}, {0.01})));
  EXPECT_TRUE(std::isnan(observed_order({0.1, 0.05}, {0.01, 0.0})));
  EXPECT_TRUE(std::isnan(observed_order({}, {})));
  // Two levels at the same spacing: the slope is undefined.
  EXPECT_TRUE(std::isnan(observed_order({0.1, 0.1}, {0.01, 0.02})));
  EXPECT_THROW((void)observed_order({0.1, 0.05}, {0.01}), std::invalid_argument);
}

// Roache (1994) three-grid study of f = 1 + dx^2 on dx = 1 (fine), 2, 4 with ratio r = 2:
//   f1 = 2, f2 = 5, f3 = 17; p = ln((17 - 5) / (5 - 2)) / ln 2 = ln 4 / ln 2 = 2;
//   extrapolated = f1 + (f1 - f2) / (r^p - 1) = 2 - 3/3 = 1 (the exact f at dx = 0);
//   GCI_fine = 1.25 |(f1 - f2) / f1| / (r^p - 1) = 1.25 * 1.5 / 3 = 0.625.
TEST(GridConvergence, HandComputedRoacheExample) {
  const auto g = grid_convergence(2.0, 5.0, 17.0, 2.0);
  EXPECT_NEAR(g.order, 2.0, 1e-14);
  EXPECT_NEAR(g.extrapolated, 1.0, 1e-14);
  EXPECT_NEAR(g.gci_fine, 0.625, 1e-14);
  EXPECT_TRUE(g.monotone);
}

// f = 3 - 0.5 dx on dx = 0.1, 0.15, 0.225 (ratio 1.5): first order, decreasing towards the limit 3.
//   f1 = 2.95, f2 = 2.925, f3 = 2.8875; p = ln(0.0375 / 0.025) / ln 1.5 = 1;
//   extrapolated = 2.95 + 0.025 / 0.5 = 3; GCI = 1.25 * (0.025 / 2.95) / 0.5 = 0.0211864406779661.
TEST(GridConvergence, FirstOrderNonIntegerRatio) {
  const auto g = grid_convergence(2.95, 2.925, 2.8875, 1.5);
  EXPECT_NEAR(g.order, 1.0, 1e-9);
  EXPECT_NEAR(g.extrapolated, 3.0, 1e-9);
  EXPECT_NEAR(g.gci_fine, 0.0211864406779661, 1e-9);
  EXPECT_TRUE(g.monotone);
}

TEST(GridConvergence, OscillatoryAndConverged) {
  const auto osc = grid_convergence(1.0, 2.0, 1.5, 2.0);  // f2 - f1 = 1, f3 - f2 = -0.5: oscillatory
  EXPECT_FALSE(osc.monotone);
  EXPECT_NEAR(osc.order, -1.0, 1e-14);  // ln(0.5) / ln 2
  // Converged on the two finest grids: no order, the fine value is the estimate, no uncertainty.
  const auto flat = grid_convergence(4.0, 4.0, 4.5, 2.0);
  EXPECT_TRUE(std::isnan(flat.order));
  EXPECT_EQ(flat.extrapolated, 4.0);
  EXPECT_EQ(flat.gci_fine, 0.0);
  EXPECT_FALSE(flat.monotone);
}

TEST(GridConvergence, RatioMustExceedOne) {
  EXPECT_THROW((void)grid_convergence(1.0, 2.0, 3.0, 1.0), std::invalid_argument);
  EXPECT_THROW((void)grid_convergence(1.0, 2.0, 3.0, 0.5), std::invalid_argument);
  EXPECT_THROW((void)grid_convergence(1.0, 2.0, 3.0, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

}  // namespace
