/// The independent steady-seepage solver of the sheet-pile case (verification/analytic/steady_seepage.hpp):
/// Harr's closed form for a thin pile, grid convergence, continuity, and its input checks.
#include "steady_seepage.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace sph::verify::analytic {
namespace {

// A thin pile in a layer of thickness T = 1, length 8T (4T on each side: the far field's influence on the
// pile region decays like exp(-pi x / T), below 1e-5 at 4T), on grids of T/N.
SteadySeepage thin_pile(double D, int N) { return solve_sheet_pile({8.0, 1.0, 4.0, 0.0, D, 1.0, 1.0}, 1.0 / N); }

// Harr's values at D/T = 0.25, 0.5, 0.75 (the same function, evaluated by GSL): the solver must reach them
// within 2 % at N = 128 (issue #7). At D/T = 0.5 the discharge is kh/2 exactly, by symmetry.
TEST(SteadySeepage, MatchesHarrThinPileWithinTwoPercent) {
  EXPECT_NEAR(harr_thin_pile(1.0, 0.5, 1.0, 1.0).discharge, 0.5, 1e-12);
  for (const double D : {0.25, 0.5, 0.75}) {
    const auto ref = harr_thin_pile(1.0, D, 1.0, 1.0);
    const auto r = thin_pile(D, 128);
    EXPECT_NEAR(r.exit_gradient / ref.exit_gradient, 1.0, 0.02) << "D/T = " << D;
    EXPECT_NEAR(r.discharge / ref.discharge, 1.0, 0.02) << "D/T = " << D;
  }
}

// Halving the spacing halves the error (first order: the flow turns round the pile tip, where the gradient
// is singular like r^-1/2).
TEST(SteadySeepage, ConvergesToHarrAtFirstOrder) {
  const auto ref = harr_thin_pile(1.0, 0.25, 1.0, 1.0);
  std::vector<double> e_exit, e_q;
  for (const int N : {16, 32, 64}) {
    const auto r = thin_pile(0.25, N);
    e_exit.push_back(std::abs(r.exit_gradient / ref.exit_gradient - 1.0));
    e_q.push_back(std::abs(r.discharge / ref.discharge - 1.0));
  }
  for (std::size_t k = 1; k < e_exit.size(); ++k) {
    EXPECT_NEAR(std::log2(e_exit[k - 1] / e_exit[k]), 1.0, 0.2);
    EXPECT_NEAR(std::log2(e_q[k - 1] / e_q[k]), 1.0, 0.2);
  }
}

// What enters through the upstream surface leaves through the downstream one; the head lies between the
// two surface values; the exit gradient is largest beside the pile.
TEST(SteadySeepage, ConservesWaterAndStaysBetweenTheHeads) {
  const SheetPileSection s{0.58, 0.16, 0.29, 0.02, 0.03, 0.25, 1e-3};  // the paper's section (REFERENCE.md case 5)
  const auto r = solve_sheet_pile(s, 0.0025);
  EXPECT_NEAR(r.inflow / r.discharge, 1.0, 1e-9);
  int pile = 0;
  for (const double h : r.head) {
    if (std::isnan(h)) {
      ++pile;
      continue;
    }
    EXPECT_GT(h, 0.0);
    EXPECT_LT(h, s.head);
  }
  EXPECT_EQ(pile, 8 * 12);  // 0.02 m x 0.03 m of pile in cells of 2.5 mm
  for (const double i : r.surface_gradient) EXPECT_LE(i, r.exit_gradient);
  EXPECT_GT(r.prism_gradient, 0.0);
}

TEST(SteadySeepage, MisalignedOrMisplacedInputIsRefused) {
  using ::testing::HasSubstr;
  auto message = [](const SheetPileSection& s, double dx) {
    try {
      solve_sheet_pile(s, dx);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message({0.58, 0.16, 0.291, 0.02, 0.03, 0.25, 1e-3}, 0.0025), HasSubstr("pile_x - pile_width/2"));
  EXPECT_THAT(message({0.58, 0.16, 0.29, 0.02, 0.0301, 0.25, 1e-3}, 0.0025), HasSubstr("embedment"));
  EXPECT_THAT(message({0.58, 0.16, 0.29, 0.02, 0.2, 0.25, 1e-3}, 0.0025), HasSubstr("must lie in (0, thickness"));
  EXPECT_THAT(message({0.58, 0.16, 0.29, 0.02, 0.03, 0.25, 0.0}, 0.0025), HasSubstr("permeability"));
  EXPECT_THROW(harr_thin_pile(1.0, 1.0, 1.0, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace sph::verify::analytic
