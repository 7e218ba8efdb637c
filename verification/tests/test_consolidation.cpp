// The consolidation reference (analytic/consolidation.hpp): the short-time image series and the Fourier series
// agree where they meet, the textbook time factors T_50 = 0.197 and T_90 = 0.848, the boundary conditions, and
// Duhamel's superposition of a load ramp (a short ramp approaches the step response, the undrained pressure is
// B q, the final settlement m_v q H).
#include "consolidation.hpp"

#include <gtest/gtest.h>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <cmath>
#include <vector>

namespace {

using sph::Real;
namespace an = sph::verify::analytic;

TEST(Consolidation, ShortTimeAndFourierSeriesAgree) {
  // Below T = 0.1 terzaghi_* use the image series: compare them with the Fourier series there.
  for (const Real T : {0.01, 0.02, 0.05, 0.08}) {
    EXPECT_NEAR(an::terzaghi_degree(T), an::terzaghi_degree_fourier(T), 1e-12) << T;
    for (const Real z : {0.05, 0.3, 0.7, 1.0})
      EXPECT_NEAR(an::terzaghi_pressure(z, T), an::terzaghi_pressure_fourier(z, T), 1e-10) << "T " << T << " z " << z;
  }
  // Continuous across the switch.
  EXPECT_NEAR(an::terzaghi_pressure(0.6, 0.1 - 1e-12), an::terzaghi_pressure(0.6, 0.1), 1e-10);
  EXPECT_NEAR(an::terzaghi_degree(0.1 - 1e-12), an::terzaghi_degree(0.1), 1e-10);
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
  EXPECT_LT(ramp.pressure(0.003, 0.2), 0.05 * ramp.pressure(0.3, 0.2));  // near the drained face
}

// The case's own layer (k = 1 mm/s, 0.1 s ramp) at every output time of its finer level: the nested quadrature of
// settlement_at (over z, of the Duhamel integral over tau) converges, also inside the ramp and at the top row's depth
// dx/2 = 0.0025 m (a first version, with no absolute goal, ran out of subdivisions there).
TEST(Consolidation, NestedQuadratureConvergesAtTheCasesOutputTimes) {
  auto c = layer(0.1);
  c.k_over_gamma = 1e-3 / 9810.0;
  for (int j = 1; j <= 100; ++j) {
    const Real t = 0.01 * j;
    Real s = 0.0;
    ASSERT_NO_THROW(s = c.settlement_at(0.0025, t)) << t;
    EXPECT_LE(s, c.settlement(t) + 1e-15) << t;  // a point below the top settles less than the top
    EXPECT_GT(s, 0.0) << t;
  }
}

// An independent solution of the same equation, (m_v + n beta) u_t = (k / gamma_w) u_zz + m_v q'(t) with u(0) = 0 and
// u_z(H) = 0, by Crank-Nicolson finite differences (Eigen's sparse Cholesky), against the series with Duhamel's
// integral: the base's pressure and the settlements of the top and of a point dx/2 below it.
TEST(Consolidation, RampReferenceAgreesWithFiniteDifferences) {
  const auto c = layer(0.04);
  const int N = 600;
  const Real dz = c.H / N, dt = 2e-5, S = c.m_v + c.n_beta, D = c.k_over_gamma;
  // Unknowns u_1 .. u_N (u_0 = 0); the base node's control volume is half a cell (the mirror node u_{N+1} = u_{N-1},
  // halved), which keeps the system symmetric: Eigen's sparse Cholesky.
  auto laplacian = [&](std::vector<Eigen::Triplet<Real>>& t, Real scale) {
    const Real w = scale * D / (dz * dz);
    for (int i = 0; i < N; ++i) {
      t.emplace_back(i, i, i == N - 1 ? -w : -2.0 * w);
      if (i > 0) t.emplace_back(i, i - 1, w);
      if (i < N - 1) t.emplace_back(i, i + 1, w);
    }
  };
  auto volume = [&](int i) { return i == N - 1 ? 0.5 : 1.0; };
  std::vector<Eigen::Triplet<Real>> ta, tb;
  laplacian(ta, -0.5);
  laplacian(tb, 0.5);
  for (int i = 0; i < N; ++i) ta.emplace_back(i, i, volume(i) * S / dt), tb.emplace_back(i, i, volume(i) * S / dt);
  Eigen::SparseMatrix<Real> A(N, N), Bm(N, N);
  A.setFromTriplets(ta.begin(), ta.end());
  Bm.setFromTriplets(tb.begin(), tb.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<Real>> lu(A);
  ASSERT_EQ(lu.info(), Eigen::Success);
  Eigen::VectorXd vol(N);
  for (int i = 0; i < N; ++i) vol[i] = volume(i);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(N);
  const Real q = 2e4;
  Real t = 0.0;
  for (const Real t_out : {0.02, 0.04, 0.1, 0.3}) {
    while (t < t_out - 1e-12) {
      const Eigen::VectorXd rhs = Bm * u + (c.m_v * c.load_rate(t + 0.5 * dt)) * vol;
      u = lu.solve(rhs);
      t += dt;
    }
    // Settlement m_v int_z0^H (q(t) - u) dz by the trapezoidal rule (u_0 = 0 at z = 0).
    auto settle = [&](int i0) {
      Real s = 0.0;
      for (int i = i0; i < N; ++i) {
        const Real a = i == 0 ? 0.0 : u[i - 1], b = u[i];
        s += 0.5 * dz * ((c.load(t) - a) + (c.load(t) - b));
      }
      return c.m_v * s;
    };
    EXPECT_NEAR(u[N - 1], c.pressure(c.H, t), 2e-4 * q) << "t " << t;
    EXPECT_NEAR(u[N / 2 - 1], c.pressure(0.5 * c.H, t), 2e-4 * q) << "t " << t;
    EXPECT_NEAR(settle(0), c.settlement(t), 2e-4 * c.m_v * q * c.H) << "t " << t;
    EXPECT_NEAR(settle(N / 60), c.settlement_at(c.H / 60.0, t), 2e-4 * c.m_v * q * c.H) << "t " << t;
  }
}

}  // namespace
