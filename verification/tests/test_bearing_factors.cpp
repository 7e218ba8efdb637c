/// The textbook bearing-capacity factors used by bearing_capacity_sand, against published values.
#include "footing.hpp"

#include <gtest/gtest.h>

namespace sph::verify::footing {
namespace {

TEST(BearingFactors, NqIsOneForZeroFriction) { EXPECT_DOUBLE_EQ(bearing_n_q(0.0), 1.0); }

// phi = 35 deg: N_q = 33.30 (Reissner); N_gamma 37.15 (Meyerhof), 33.92 (Hansen), 48.03 (Vesic) as in
// REFERENCE.md case 4 and the usual tables (e.g. Das, Principles of Foundation Engineering, Table 3.3 / 3.4).
TEST(BearingFactors, ThirtyFiveDegreesMatchTables) {
  EXPECT_NEAR(bearing_n_q(35.0), 33.30, 0.005);
  EXPECT_NEAR(n_gamma_meyerhof(35.0), 37.15, 0.005);
  EXPECT_NEAR(n_gamma_hansen(35.0), 33.92, 0.005);
  EXPECT_NEAR(n_gamma_vesic(35.0), 48.03, 0.005);
}

// phi = 30 deg: N_q = 18.40, N_gamma 15.67 (Meyerhof), 15.07 (Hansen), 22.40 (Vesic) (same tables).
TEST(BearingFactors, ThirtyDegreesMatchTables) {
  EXPECT_NEAR(bearing_n_q(30.0), 18.40, 0.005);
  EXPECT_NEAR(n_gamma_meyerhof(30.0), 15.67, 0.005);
  EXPECT_NEAR(n_gamma_hansen(30.0), 15.07, 0.005);
  EXPECT_NEAR(n_gamma_vesic(30.0), 22.40, 0.005);
}

}  // namespace
}  // namespace sph::verify::footing
