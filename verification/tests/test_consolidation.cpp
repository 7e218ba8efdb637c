// The consolidation reference (analytic/consolidation.hpp): the short-time image series and the Fourier series
// agree where they meet, the textbook time factors T_50 = 0.197 and T_90 = 0.848, the boundary conditions, and
// Duhamel's superposition of a load ramp (a short ramp approaches the step response, the undrained pressure is
// B q, the final settlement m_v q H).
#include "consolidation.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using sph::Real;
namespace an = sph::verify::analytic;

TEST(Consolidation, ShortTimeAndFourierSeriesAgree) {
  for (const Real T : {0.02, 0.05, 0.1, 0.15, 0.3}) {
    EXPECT_NEAR(an::terzaghi_degree(T), an::terzaghi_degree_fourier(T), 1e-12) << T;
    for (const Real z : {0.05, 0.3, 0.7, 1.0}) {
      EXPECT_NEAR(an::terzaghi_pressure(z, T), an::terzaghi_pressure_fourier(z, T), 1e-10) << "T " << T << " z " << z;
    }
  }
  // The image series itself at T = 0.05 against the Fourier series (the switch is at 0.1).
  EXPECT_NEAR(an::terzaghi_pressure(0.4, 0.05), an::terzaghi_pressure_fourier(0.4, 0.05), 1e-10);
}

TEST(Consolidation, TextbookTimeFactorsAndLimits) {
  // Terzaghi's U(T): T_50 = 0.197, T_90 = 0.848 (e.g. Craig's Soil Mechanics, Table 7.1; three figures).
  EXPECT_NEAR(an::terzaghi_degree(0.197), 0.5, 1e-3);
  EXPECT_NEAR(an::terzaghi_degree(0.848), 0.9, 1e-3);
  EXPECT_NEAR(an::terzaghi_degree(0.01), 2.0 * std::sqrt(0.01 / M_PI), 1e-12);  // U = 2 sqrt(T / pi) early
  EXPECT_EQ(an::terzaghi_degree(0.0), 0.0);
  // Drained face at zero, the base still undisturbed early, everything dissipated late.
  EXPECT_NEAR(an::terzaghi_pressure(0.0, 0.2), 0.0, 1e-14);
  EXPECT_NEAR(an::terzaghi_pressure(1.0, 0.01), 1.0 - 2.0 * std::erfc(5.0), 1e-15);  // the first image only
  EXPECT_LT(an::terzaghi_pressure(1.0, 3.0), 1e-3);
  // mean_z f = 1 - U (Simpson's rule over z).
  for (const Real T : {0.03, 0.2, 0.8}) {
    const int n = 2000;
    Real s = 0.0;
    for (int i = 0; i <= n; ++i) s += (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) * an::terzaghi_pressure(Real(i) / n, T);
    EXPECT_NEAR(s / (3.0 * n), 1.0 - an::terzaghi_degree(T), 1e-7) << T;
  }
}

an::Consolidation layer(Real ramp) {
  an::Consolidation c;
  c.H = 0.3, c.m_v = 7.4e-7, c.n_beta = 1.6e-7, c.k_over_gamma = 2e-3 / 9810.0, c.ramp = ramp;
  const Real q = 2e4;
  c.load = [=](Real t) { return t >= ramp ? q : q * 0.5 * (1.0 - std::cos(M_PI * t / ramp)); };
  c.load_rate = [=](Real t) { return t >= ramp ? 0.0 : q * 0.5 * M_PI / ramp * std::sin(M_PI * t / ramp); };
  return c;
}

TEST(Consolidation, RampSuperposition) {
  const Real q = 2e4;
  const auto step_like = layer(1e-6);
  const Real B = step_like.B();
  EXPECT_NEAR(B, 7.4 / 9.0, 1e-12);
  // A ramp much shorter than the consolidation time is a step.
  for (const Real t : {0.02, 0.1, 0.3}) {
    const Real T = step_like.time_factor(t);
    EXPECT_NEAR(step_like.pressure(0.3, t), B * q * an::terzaghi_pressure(1.0, T), 1e-4 * q) << t;
    EXPECT_NEAR(step_like.settlement(t), 7.4e-7 * 0.3 * q * (1.0 - B * (1.0 - an::terzaghi_degree(T))),
                1e-4 * 7.4e-7 * 0.3 * q)
        << t;
  }
  // A 0.04 s ramp: at its end the base's pressure lies below B q (drainage during the ramp) and above the step's,
  // which has had longer to drain; long after it, everything has dissipated and the settlement is m_v q H.
  const auto ramp = layer(0.04);
  EXPECT_LT(ramp.pressure(0.3, 0.04), B * q);
  EXPECT_GT(ramp.pressure(0.3, 0.04), step_like.pressure(0.3, 0.04));
  EXPECT_NEAR(ramp.settlement(20.0), 7.4e-7 * 0.3 * q, 1e-9);
  EXPECT_NEAR(ramp.pressure(0.0, 0.2), 0.0, 1e-9 * q);
}

}  // namespace
