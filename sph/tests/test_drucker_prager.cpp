// Drucker-Prager soil and the linear elastic reference: Hooke's law, the fits, the return to the yield surface
// for every fit (including points beyond the apex), the flow direction set by psi, objectivity of the Jaumann
// rate, and parameter validation. The element tests with the material-point driver are in
// test_material_point.cpp.
#include <sph/materials/drucker_prager.hpp>
#include <sph/materials/invariants.hpp>
#include <sph/materials/linear_elastic.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>

namespace {

using sph::DpFit;
using sph::DpState;
using sph::DruckerPrager;
using sph::DruckerPragerParams;
using sph::Real;
using sph::Tensor3;
using ::testing::AllOf;
using ::testing::HasSubstr;

const Tensor3 kI = Tensor3::Identity();
constexpr DpFit kFits[] = {DpFit::plane_strain_associated, DpFit::plane_strain_nonassociated, DpFit::inner_cone,
                           DpFit::outer_cone};

/// REFERENCE.md case 1 soil: E = 15 MPa, nu = 0.35.
DruckerPragerParams soil(Real phi = 30.0, Real c = 20e3, Real psi = 0.0, DpFit fit = DpFit::plane_strain_associated) {
  DruckerPragerParams p;
  p.E = 15e6;
  p.nu = 0.35;
  p.phi_deg = phi;
  p.c = c;
  p.psi_deg = psi;
  p.fit = fit;
  return p;
}

Tensor3 sym(const Tensor3& a) { return 0.5 * (a + a.transpose()); }

Tensor3 random_symmetric(std::mt19937_64& rng, Real scale) {
  std::uniform_real_distribution<Real> u(-1.0, 1.0);
  Tensor3 a;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a(i, j) = scale * u(rng);
  return sym(a);
}

Tensor3 random_skew(std::mt19937_64& rng, Real scale) {
  const Tensor3 a = random_symmetric(rng, scale);
  Tensor3 w = Tensor3::Zero();
  w(0, 1) = a(0, 1), w(0, 2) = a(0, 2), w(1, 2) = a(1, 2);
  return w - w.transpose();
}

/// A stress with the given I1 and sqrt(J2) and a random deviatoric direction.
Tensor3 stress_with(std::mt19937_64& rng, Real i1, Real sqrt_j2) {
  const Tensor3 s = sph::deviator(random_symmetric(rng, 1.0));
  return sqrt_j2 / std::sqrt(sph::second_deviatoric_invariant(s)) * s + (i1 / 3.0) * kI;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected std::invalid_argument, nothing was thrown";
  return {};
}

// (a) One elastic step is Hooke's law: the strain increment recovered from the stress increment with the
// compliance (1 + nu)/E dsigma - nu/E tr(dsigma) I equals dt * eps_dot. This uses E and nu, not K and G.
// Tolerance: rounding of sigma0 + dsigma (|sigma0| ~ 1e5 Pa, |dsigma| ~ 5 Pa) plus 1e-12 relative.
TEST(LinearElastic, StepIsHookesLaw) {
  const sph::LinearElastic m({15e6, 0.35});
  EXPECT_DOUBLE_EQ(m.shear_modulus(), 15e6 / 2.7);
  EXPECT_DOUBLE_EQ(m.bulk_modulus(), 15e6 / 0.9);
  std::mt19937_64 rng(1);
  sph::ElasticState state;
  for (int k = 0; k < 100; ++k) {
    const Tensor3 s0 = random_symmetric(rng, 2e5);
    const Tensor3 d = random_symmetric(rng, 1e-2);
    const Real dt = 1e-4;
    const Tensor3 ds = m.update(s0, d, Tensor3::Zero(), dt, state) - s0;
    const Tensor3 de = (1.35 * ds - 0.35 * ds.trace() * kI) / 15e6;
    EXPECT_LT((de - dt * d).norm(), 1e-12 * (dt * d).norm() + 1e-15 * s0.norm() / 15e6) << k;
  }
}

TEST(DruckerPrager, ElasticStepInsideTheConeIsHookesLaw) {
  const DruckerPrager m(soil());
  std::mt19937_64 rng(2);
  for (int k = 0; k < 100; ++k) {
    const Tensor3 s0 = stress_with(rng, -450e3, 40e3);  // radius of the cone there: 88.7 kPa
    const Tensor3 d = random_symmetric(rng, 1e-2);
    const Real dt = 1e-4;  // |d sigma| <~ 1.3 kPa
    DpState state;
    const Tensor3 s1 = m.update(s0, d, Tensor3::Zero(), dt, state);
    const Tensor3 expected = s0 + dt * (2.0 * m.shear_modulus() * sph::deviator(d) + m.bulk_modulus() * d.trace() * kI);
    EXPECT_LT((s1 - expected).norm(), 1e-15 * s0.norm()) << k;
    const Tensor3 ds = s1 - s0;
    EXPECT_LT(((1.35 * ds - 0.35 * ds.trace() * kI) / 15e6 - dt * d).norm(), 1e-10 * (dt * d).norm()) << k;
    EXPECT_FALSE(state.plastic);
    EXPECT_FALSE(state.yielded);
    EXPECT_EQ(state.plastic_shear_strain, 0.0);
  }
}

TEST(DruckerPrager, FitConstants) {
  const Real s3 = std::sqrt(3.0);
  // phi = 30 deg, c = 20 kPa: tan^2 = 1/3, sqrt(9 + 12/3) = sqrt(13); sin = 1/2, cos = sqrt(3)/2.
  const auto ps = sph::dp_constants(DpFit::plane_strain_associated, 30.0, 20e3);
  EXPECT_NEAR(ps.alpha, 1.0 / (s3 * std::sqrt(13.0)), 1e-15);
  EXPECT_NEAR(ps.k, 60e3 / std::sqrt(13.0), 1e-9);
  const auto pn = sph::dp_constants(DpFit::plane_strain_nonassociated, 30.0, 20e3);
  EXPECT_NEAR(pn.alpha, 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(pn.k, 10e3 * s3, 1e-9);
  const auto in = sph::dp_constants(DpFit::inner_cone, 30.0, 20e3);
  EXPECT_NEAR(in.alpha, 1.0 / (3.5 * s3), 1e-15);
  EXPECT_NEAR(in.k, 60e3 / 3.5, 1e-9);
  const auto out = sph::dp_constants(DpFit::outer_cone, 30.0, 20e3);
  EXPECT_NEAR(out.alpha, 1.0 / (2.5 * s3), 1e-15);
  EXPECT_NEAR(out.k, 24e3, 1e-9);
  // alpha_psi uses the same fit with psi (paper Eq. 34 for the plane-strain associated fit).
  for (const DpFit fit : kFits) {
    const DruckerPrager m(soil(35.0, 10e3, 12.0, fit));
    EXPECT_EQ(m.alpha_psi(), sph::dp_constants(fit, 12.0, 0.0).alpha) << to_string(fit);
    EXPECT_EQ(m.alpha_phi(), sph::dp_constants(fit, 35.0, 10e3).alpha) << to_string(fit);
    EXPECT_EQ(sph::parse_dp_fit(to_string(fit)), fit);
  }
  const Real t12 = std::tan(12.0 * sph::pi / 180.0);
  EXPECT_NEAR(DruckerPrager(soil(35.0, 10e3, 12.0)).alpha_psi(), t12 / std::sqrt(9.0 + 12.0 * t12 * t12), 1e-15);
  // REFERENCE.md: with psi = 0 the paper's cone acts like Mohr-Coulomb with sin(phi_eff) = 3 alpha: 35 -> 33 deg.
  const Real phi_eff = std::asin(3.0 * DruckerPrager(soil(35.0)).alpha_phi()) * 180.0 / sph::pi;
  EXPECT_NEAR(phi_eff, 33.0, 0.05);
  EXPECT_EQ(DruckerPrager(soil(0.0, 10e3)).alpha_phi(), 0.0);
}

// (b) After the return the stress is on or inside the cone, for every fit, with and without cohesion, from
// random stresses inside, outside and beyond the apex. Tolerance: 1e-10 k_c, or 1e-10 |I1| for c = 0.
TEST(DruckerPrager, ReturnLandsOnTheSurfaceForEveryFit) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<Real> u(0.0, 1.0);
  int inside = 0, outside = 0, beyond_apex = 0;
  for (const DpFit fit : kFits)
    for (const Real phi : {0.0, 20.0, 30.0, 45.0})
      for (const Real c : {0.0, 20e3}) {
        if (phi == 0.0 && c == 0.0) continue;
        const DruckerPrager m(soil(phi, c, phi / 2, fit));
        const Real apex = m.apex_i1();  // +inf for phi = 0
        const Real i1_hi = std::isfinite(apex) ? apex + 3e5 : 3e5;
        for (int k = 0; k < 400; ++k) {
          const Real i1 = -9e5 + (i1_hi + 9e5) * u(rng);
          const Tensor3 sigma = stress_with(rng, i1, 3e5 * u(rng));
          const Tensor3 r = m.return_to_surface(sigma);
          const Real tol = 1e-10 * (c > 0.0 ? m.k_c() : std::abs(r.trace()));
          EXPECT_LE(m.yield_function(r), tol) << to_string(fit) << " phi " << phi << " c " << c;
          if (m.yield_function(sigma) <= 0.0) {
            ++inside;
            EXPECT_EQ(r, sigma);  // unchanged, bit for bit
          } else if (i1 > apex) {
            ++beyond_apex;  // tension cracking, then scaling: the apex itself
            EXPECT_NEAR(r.trace(), apex, 1e-12 * apex);
            EXPECT_LE(std::sqrt(sph::second_deviatoric_invariant(r)), 1e-9 * apex);
          } else {
            ++outside;  // radial: I1 kept, s scaled by 0 <= r < 1
            EXPECT_NEAR(r.trace(), i1, 1e-12 * std::abs(i1) + 1e-9);
            const Tensor3 s = sph::deviator(sigma), sr = sph::deviator(r);
            const Real ratio = sph::double_dot(sr, s) / sph::double_dot(s, s);
            EXPECT_GE(ratio, 0.0);
            EXPECT_LT(ratio, 1.0);
            EXPECT_LT((sr - ratio * s).norm(), 1e-12 * s.norm());
          }
        }
        // A chain of random plastic and elastic steps, with spin and extension beyond the apex.
        Tensor3 sigma = m.return_to_surface(stress_with(rng, -3e5, 2e5));
        DpState state;
        for (int k = 0; k < 200; ++k) {
          const Tensor3 d = random_symmetric(rng, 1.0) + (k % 3 == 0 ? 0.5 : -0.2) * kI;
          const Tensor3 w = random_skew(rng, 1.0);
          const Real dt = (k % 5 == 0 ? 1e-2 : 1e-4) * u(rng);
          sigma = m.update(sigma, d, w, dt, state);
          const Real tol = 1e-10 * (c > 0.0 ? m.k_c() : std::abs(sigma.trace()));
          ASSERT_LE(m.yield_function(sigma), tol) << to_string(fit) << " phi " << phi << " c " << c << " step " << k;
          ASSERT_LE(sigma.trace(), apex * (1 + 1e-12));
        }
        EXPECT_TRUE(state.yielded);
      }
  // Every branch was exercised.
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside, 1000);
  EXPECT_GT(beyond_apex, 500);
}

TEST(DruckerPrager, WithoutTensionCrackingAPointBeyondTheApexKeepsItsTension) {
  auto p = soil();
  p.tension_cracking = false;
  const DruckerPrager m(p);
  std::mt19937_64 rng(4);
  const Tensor3 sigma = stress_with(rng, 2.0 * m.apex_i1(), 5e4);
  const Tensor3 r = m.return_to_surface(sigma);
  EXPECT_DOUBLE_EQ(r.trace(), sigma.trace());
  EXPECT_LT(sph::deviator(r).norm(), 1e-12 * sigma.norm());
  EXPECT_GT(m.yield_function(r), 0.0);
  EXPECT_NEAR(DruckerPrager(soil()).return_to_surface(sigma).trace(), m.apex_i1(), 1e-9);
}

// (c) The plastic correction's isotropic part is 3 K alpha_psi lambda_dot: none for psi = 0, the associated
// one for psi = phi. A stress on the cone (isotropic -p0 plus a shear tau on the surface) is loaded in shear
// with a volumetric part; lambda_dot is recomputed here from the corrected Eq. 36.
TEST(DruckerPrager, PlasticFlowDirectionFollowsPsi) {
  const Real p0 = 150e3, dt = 1e-5;
  for (const Real psi : {0.0, 15.0, 30.0})
    for (const Real volumetric : {0.0, 0.3, -0.05}) {
      const DruckerPrager m(soil(30.0, 20e3, psi));
      const Real K = m.bulk_modulus(), G = m.shear_modulus();
      const Real tau = m.k_c() + 3.0 * m.alpha_phi() * p0;
      Tensor3 sigma = -p0 * kI;
      sigma(0, 1) = sigma(1, 0) = tau;
      ASSERT_NEAR(m.yield_function(sigma), 0.0, 1e-9);
      Tensor3 d = (volumetric / 3.0) * kI;
      d(0, 1) = d(1, 0) = 0.5;  // gamma_dot = 1 /s
      const Real lambda = (3.0 * m.alpha_phi() * K * volumetric + (G / tau) * 2.0 * tau * 0.5) /
                          (9.0 * m.alpha_phi() * m.alpha_psi() * K + G);
      ASSERT_GT(lambda, 0.0);
      DpState state;
      const Tensor3 out = m.update(sigma, d, Tensor3::Zero(), dt, state);
      EXPECT_NEAR(state.lambda_dot, lambda, 1e-12 * lambda);
      EXPECT_NEAR(m.plastic_multiplier(sigma, d), lambda, 1e-12 * lambda);
      // Isotropic part of the stress change: elastic 3 K eps_kk minus plastic 9 K alpha_psi lambda_dot.
      const Real di1 = out.trace() - sigma.trace();
      const Real expected = dt * (3.0 * K * volumetric - 9.0 * K * m.alpha_psi() * lambda);
      EXPECT_NEAR(di1, expected, 1e-9 * std::abs(3.0 * p0)) << "psi " << psi << " eps_kk " << volumetric;
      // Plastic volumetric strain 3 alpha_psi lambda_dot dt: zero without dilatancy.
      EXPECT_NEAR(state.plastic_volumetric_strain, 3.0 * m.alpha_psi() * lambda * dt, 1e-12 * lambda * dt);
      if (psi == 0.0)
        EXPECT_EQ(m.alpha_psi(), 0.0);
      else
        EXPECT_GT(state.plastic_volumetric_strain, 1e-3 * lambda * dt);
      EXPECT_LE(m.yield_function(out), 1e-10 * m.k_c());
      EXPECT_TRUE(state.plastic && state.yielded);
    }
  // Unloading from the surface is elastic: no plastic multiplier.
  const DruckerPrager m(soil());
  Tensor3 sigma = -150e3 * kI;
  sigma(0, 1) = sigma(1, 0) = m.k_c() + 3.0 * m.alpha_phi() * 150e3;
  Tensor3 d = Tensor3::Zero();
  d(0, 1) = d(1, 0) = -0.5;
  DpState state;
  m.update(sigma, d, Tensor3::Zero(), 1e-5, state);
  EXPECT_EQ(state.lambda_dot, 0.0);
  EXPECT_FALSE(state.plastic);
}

// (c') The closest-point return (stress_update = "return_mapping", de Souza Neto et al. 2008, Box 8.9): for every
// fit and psi a trial point outside the cone lands on it (f = 0 to rounding), the correction is the elastic image
// of a plastic strain along the flow direction dg/dsigma = s/(2 sqrt J2) + alpha_psi I of the *trial* point
// (for psi = phi: the closest point in the energy norm), and a point beyond the normal cone at the apex lands
// on the apex. Inside the cone the trial is returned bit for bit.
TEST(DruckerPrager, ClosestPointReturnIsOnTheConeAlongTheFlowDirection) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<Real> u(0.0, 1.0);
  int inside = 0, cone = 0, apex = 0;
  for (const DpFit fit : kFits)
    for (const Real phi : {0.0, 20.0, 35.0})
      for (const Real c : {0.0, 20e3})
        for (const Real psi_frac : {0.0, 0.5, 1.0}) {
          if (phi == 0.0 && c == 0.0) continue;
          auto p = soil(phi, c, psi_frac * phi, fit);
          p.stress_update = sph::DpStressUpdate::return_mapping;
          const DruckerPrager m(p);
          const Real K = m.bulk_modulus(), G = m.shear_modulus();
          const Real i1_hi = std::isfinite(m.apex_i1()) ? m.apex_i1() + 3e5 : 3e5;
          for (int k = 0; k < 300; ++k) {
            const Tensor3 trial = stress_with(rng, -9e5 + (i1_hi + 9e5) * u(rng), 3e5 * u(rng));
            Real dgamma = -1.0;
            const Tensor3 r = m.closest_point_return(trial, dgamma);
            const Real scale = m.k_c() + std::abs(trial.trace()) + trial.norm();
            EXPECT_LE(std::abs(m.yield_function(r)) * (m.yield_function(trial) > 0.0), 1e-12 * scale);
            if (m.yield_function(trial) <= 0.0) {
              ++inside;
              EXPECT_EQ(r, trial);
              EXPECT_EQ(dgamma, 0.0);
              continue;
            }
            EXPECT_GT(dgamma, 0.0);
            const Tensor3 s_tr = sph::deviator(trial);
            const Real sqrt_j2 = std::sqrt(sph::second_deviatoric_invariant(s_tr));
            if (G * dgamma < sqrt_j2) {
              ++cone;
              // sigma = sigma* - D : dgamma dg/dsigma = sigma* - dgamma (G s*/sqrt J2* + 3 K alpha_psi I).
              const Tensor3 expected = trial - dgamma * ((G / sqrt_j2) * s_tr + (3.0 * K * m.alpha_psi()) * kI);
              EXPECT_LT((r - expected).norm(), 1e-12 * scale);
              EXPECT_NEAR(dgamma, m.yield_function(trial) / (G + 9.0 * K * m.alpha_phi() * m.alpha_psi()),
                          1e-14 * scale / G);
            } else {
              ++apex;
              EXPECT_NEAR(r.trace(), m.apex_i1(), 1e-12 * scale);
              EXPECT_LE(sph::deviator(r).norm(), 1e-12 * scale);
            }
          }
        }
  EXPECT_GT(inside, 1000);
  EXPECT_GT(cone, 1000);
  EXPECT_GT(apex, 200);
}

// With the return mapping, an update is the elastic trial (Hooke and Jaumann at sigma_n) followed by the
// closest-point return, and its plastic strain is the elastic image of the correction; it agrees with the rate
// form (bui2008) on an elastic step bit for bit and, on the cone in slow shear, to first order in dt.
TEST(DruckerPrager, ReturnMappingUpdateMatchesTheRateFormToFirstOrder) {
  for (const Real psi : {0.0, 30.0}) {
    auto p = soil(30.0, 20e3, psi);
    const DruckerPrager rate(p);
    p.stress_update = sph::DpStressUpdate::return_mapping;
    const DruckerPrager rm(p);
    const Real p0 = 150e3, tau = rm.k_c() + 3.0 * rm.alpha_phi() * p0;
    Tensor3 on = -p0 * kI;
    on(0, 1) = on(1, 0) = tau;
    Tensor3 d = Tensor3::Zero();
    d(0, 1) = d(1, 0) = 0.5;
    d(0, 0) = 0.3, d(1, 1) = -0.2;  // not coaxial with s: the stress moves on the cone
    // Elastic: inside the cone both are the same forward-Euler Hooke step.
    const Tensor3 inside = -p0 * kI;
    DpState s1, s2;
    EXPECT_EQ(rate.update(inside, d, Tensor3::Zero(), 1e-6, s1), rm.update(inside, d, Tensor3::Zero(), 1e-6, s2));
    EXPECT_FALSE(s2.plastic);
    // Plastic: the two stress increments agree to O(dt^2) relative to the increment.
    Real previous = 0.0;
    for (const Real dt : {1e-5, 5e-6}) {
      DpState a, b;
      const Tensor3 da = rate.update(on, d, Tensor3::Zero(), dt, a) - on;
      const Tensor3 db = rm.update(on, d, Tensor3::Zero(), dt, b) - on;
      const Real rel = (da - db).norm() / (dt * rm.shear_modulus() * d.norm());  // relative to an elastic step
      EXPECT_LT(rel, 0.05) << "psi " << psi << " dt " << dt;
      if (previous > 0.0) {
        EXPECT_LT(rel, 0.6 * previous);  // first order: halves with dt
      }
      previous = rel;
      EXPECT_TRUE(b.plastic && b.yielded);
      EXPECT_NEAR(b.lambda_dot, a.lambda_dot, 0.05 * a.lambda_dot);
      EXPECT_NEAR(b.plastic_volumetric_strain, 3.0 * rm.alpha_psi() * b.lambda_dot * dt, 1e-9 * b.lambda_dot * dt);
      EXPECT_LE(std::abs(rm.yield_function(on + db)), 1e-10 * rm.k_c());
    }
  }
  EXPECT_EQ(sph::parse_dp_stress_update("return_mapping"), sph::DpStressUpdate::return_mapping);
  EXPECT_THAT(message_of([] { sph::parse_dp_stress_update("implicit"); }),
              AllOf(HasSubstr("\"implicit\""), HasSubstr("bui2008, return_mapping")));
}

// (d) Objectivity: a rigid rotation (spin only) by theta = 90 degrees about a skew axis in N steps rotates
// the stress, sigma -> R sigma0 R^T, and keeps I1 (the spin terms are trace-free) and J2. Forward Euler
// grows |s| by at most (1 + 4 (theta/N)^2)^N ~ 1 + 4 theta^2 / N, the stated tolerance; the error is first
// order in dt (halving the step halves it).
struct RotationError {
  Real tensor, j2, i1;
};

template <class Material, class State>
RotationError rotate(const Material& m, const Tensor3& sigma0, int n, State& state) {
  const Real theta = 0.5 * sph::pi;
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 2.0, 3.0).normalized();
  Tensor3 L;  // v = theta_dot axis x x, theta_dot = 1 rad/s
  L << 0, -axis.z(), axis.y(), axis.z(), 0, -axis.x(), -axis.y(), axis.x(), 0;
  EXPECT_EQ(sph::strain_rate_of(L).norm(), 0.0);
  const Tensor3 w = sph::spin_of(L);
  Tensor3 sigma = sigma0;
  for (int k = 0; k < n; ++k) sigma = m.update(sigma, Tensor3::Zero(), w, theta / n, state);
  const Tensor3 R = Eigen::AngleAxisd(theta, axis).toRotationMatrix();
  const Tensor3 expected = R * sigma0 * R.transpose();
  EXPECT_GT((expected - sigma0).norm(), 0.1 * sigma0.norm());  // the rotation is not a near no-op
  const Real j20 = sph::second_deviatoric_invariant(sigma0);
  return {(sigma - expected).norm() / sph::deviator(sigma0).norm(),
          std::abs(sph::second_deviatoric_invariant(sigma) - j20) / j20,
          std::abs(sigma.trace() - sigma0.trace()) / std::abs(sigma0.trace())};
}

Tensor3 skew_stress() {
  Tensor3 s;
  s << -100e3, 30e3, 10e3, 30e3, -200e3, -20e3, 10e3, -20e3, -150e3;
  return s;
}

TEST(LinearElastic, JaumannRateIsObjective) {
  const sph::LinearElastic m({15e6, 0.35});
  sph::ElasticState state;
  const int n = 20000;
  const Real bound = 4.0 * std::pow(0.5 * sph::pi, 2) / n;  // 4.9e-4
  const auto e1 = rotate(m, skew_stress(), n, state);
  const auto e2 = rotate(m, skew_stress(), 2 * n, state);
  std::printf(
      "rotation by 90 deg in %d steps: |sigma - R sigma0 R^T|/|s0| = %.3g, dJ2/J2 = %.3g, dI1/I1 = %.3g "
      "(bound %.3g); in %d steps: %.3g, %.3g\n",
      n, e1.tensor, e1.j2, e1.i1, bound, 2 * n, e2.tensor, e2.j2);
  EXPECT_LT(e1.i1, 1e-12);
  EXPECT_LT(e1.j2, bound);
  EXPECT_LT(e1.tensor, bound);
  EXPECT_NEAR(e1.tensor / e2.tensor, 2.0, 0.1);  // first order
  EXPECT_NEAR(e1.j2 / e2.j2, 2.0, 0.1);
}

TEST(DruckerPrager, RotationOfAYieldedPointIsObjective) {
  const DruckerPrager m(soil());
  const Real p0 = 150e3;
  Tensor3 sigma0 = sph::deviator(skew_stress());
  sigma0 *= (m.k_c() + 3.0 * m.alpha_phi() * p0) / std::sqrt(sph::second_deviatoric_invariant(sigma0));
  sigma0 -= p0 * kI;
  ASSERT_NEAR(m.yield_function(sigma0), 0.0, 1e-9);
  DpState state;
  const int n = 20000;
  const Real bound = 4.0 * std::pow(0.5 * sph::pi, 2) / n;
  const auto e = rotate(m, sigma0, n, state);
  EXPECT_LT(e.i1, 1e-12);
  EXPECT_LT(e.j2, 1e-10);  // Euler's growth of |s| is scaled back onto the cone every step
  EXPECT_LT(e.tensor, bound);
  EXPECT_EQ(state.lambda_dot, 0.0);  // no strain rate, no flow-rule plasticity
  // ... but the scaling books the removed Euler growth as plastic strain: O(theta^2/N) of the elastic strain.
  EXPECT_LT(state.plastic_shear_strain,
            bound * std::sqrt(3.0) * (m.k_c() + 3.0 * m.alpha_phi() * p0) / m.shear_modulus());
}

// (f) Invalid parameters throw, naming the parameter and its value.
// The plane form of the update (the stress, strain rate and spin of a 2-D simulation) takes the steps of the
// general 3 x 3 form on its four components: the same stress and the same state to rounding, in every regime a step
// can be in (inside the cone, on it and loading or unloading, beyond it, beyond the apex with and without tension
// cracking), for every fit and with dilatancy. A state that is not plane (an xz component) takes the general form.
TEST(DruckerPrager, PlaneUpdateMatchesTheGeneralOne) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<Real> u(-1.0, 1.0);
  auto plane = [](Tensor3 t) {
    t(0, 2) = t(2, 0) = t(1, 2) = t(2, 1) = 0.0;
    return t;
  };
  int plastic = 0, cases = 0;
  for (const DpFit fit : kFits)
    for (const bool cracking : {true, false})
      for (const Real psi : {0.0, 10.0}) {
        auto params = soil(30.0, 20e3, psi, fit);
        params.tension_cracking = cracking;
        const DruckerPrager dp(params);
        for (int k = 0; k < 200; ++k) {
          // I1 from well inside compression to beyond the apex; sqrt(J2) from zero to beyond the cone.
          const Real i1 = dp.apex_i1() * (1.5 - 6.0 * (0.5 + 0.5 * u(rng)));
          const Real radius = std::max(Real{0}, dp.k_c() - dp.alpha_phi() * i1);
          const Real r = (k % 4 == 0 ? 1.0 : 1.3 * (0.5 + 0.5 * u(rng))) * (radius > 0 ? radius : 1e4);
          Tensor3 stress = plane(stress_with(rng, i1, r));
          if (k % 4 == 0) stress = dp.return_to_surface(stress);  // exactly on the cone
          Tensor3 rate = plane(random_symmetric(rng, 1e-2));
          rate(2, 2) = 0.0;
          const Tensor3 spin = plane(random_skew(rng, 1e-2));
          const Real dt = 1e-3;
          DpState a, b;
          const Tensor3 fast = dp.update(stress, rate, spin, dt, a);
          const Tensor3 general = dp.update_general(stress, rate, spin, dt, b);
          const Real scale = 1.0 + stress.norm();
          EXPECT_LT((fast - general).norm(), 1e-12 * scale) << "case " << k;
          EXPECT_EQ(fast(0, 2), 0.0);
          EXPECT_EQ(fast(1, 2), 0.0);
          EXPECT_EQ(fast(0, 1), fast(1, 0));
          EXPECT_EQ(a.plastic, b.plastic) << "case " << k;
          EXPECT_EQ(a.yielded, b.yielded) << "case " << k;
          EXPECT_NEAR(a.lambda_dot, b.lambda_dot, 1e-12 * (1.0 + std::abs(b.lambda_dot))) << "case " << k;
          EXPECT_NEAR(a.plastic_shear_strain, b.plastic_shear_strain, 1e-12 * (1.0 + b.plastic_shear_strain));
          EXPECT_NEAR(a.plastic_volumetric_strain, b.plastic_volumetric_strain,
                      1e-12 * (1.0 + std::abs(b.plastic_volumetric_strain)));
          plastic += b.plastic;
          ++cases;
        }
      }
  // The sample reaches the plastic branches (13 % of it), not only the elastic one.
  EXPECT_GT(plastic, cases / 10);
  EXPECT_LT(plastic, cases);
  // Not plane: an xz stress component takes the general form, which keeps it.
  const DruckerPrager dp(soil());
  Tensor3 stress = -100e3 * kI;
  stress(0, 2) = stress(2, 0) = 5e3;
  DpState a, b;
  const Tensor3 rate = plane(random_symmetric(rng, 1e-2));
  EXPECT_EQ(dp.update(stress, rate, Tensor3::Zero(), 1e-3, a),
            dp.update_general(stress, rate, Tensor3::Zero(), 1e-3, b));
}

TEST(DruckerPrager, InvalidParametersAreRejected) {
  auto with = [](auto edit) {
    auto p = soil();
    edit(p);
    return message_of([&] { DruckerPrager{p}; });
  };
  EXPECT_THAT(with([](auto& p) { p.nu = 0.5; }), HasSubstr("nu = 0.5 must be < 0.5"));
  EXPECT_THAT(with([](auto& p) { p.nu = 0.6; }), HasSubstr("nu = 0.6 must be < 0.5"));
  EXPECT_THAT(with([](auto& p) { p.nu = -1.0; }), HasSubstr("nu = -1 must be > -1"));
  EXPECT_THAT(with([](auto& p) { p.E = 0.0; }), HasSubstr("E = 0 must be > 0"));
  EXPECT_THAT(with([](auto& p) { p.E = -1e6; }), HasSubstr("E = -1000000 must be > 0"));
  EXPECT_THAT(with([](auto& p) { p.phi_deg = -1.0; }), HasSubstr("phi_deg = -1 must be >= 0"));
  EXPECT_THAT(with([](auto& p) { p.phi_deg = 90.0; }), HasSubstr("phi_deg = 90 must be < 90"));
  EXPECT_THAT(with([](auto& p) { p.c = -5.0; }), HasSubstr("c = -5 must be >= 0"));
  EXPECT_THAT(with([](auto& p) { p.psi_deg = 31.0; }), HasSubstr("psi_deg = 31 must be <= phi_deg = 30"));
  EXPECT_THAT(with([](auto& p) { p.psi_deg = -2.0; }), HasSubstr("psi_deg = -2 must be >= 0"));
  EXPECT_THAT(with([](auto& p) { p.phi_deg = 0.0, p.psi_deg = 0.0, p.c = 0.0; }), HasSubstr("no shear strength"));
  EXPECT_THAT(message_of([] { DruckerPrager{DruckerPragerParams{}}; }), HasSubstr("E = nan"));  // left unset
  EXPECT_THAT(message_of([] { sph::LinearElastic({1e6, 0.5}); }), HasSubstr("nu = 0.5 must be < 0.5"));
  EXPECT_THAT(message_of([] { sph::parse_dp_fit("mohr_coulomb"); }),
              AllOf(HasSubstr("fit = \"mohr_coulomb\""), HasSubstr("plane_strain_associated"),
                    HasSubstr("plane_strain_nonassociated"), HasSubstr("inner_cone"), HasSubstr("outer_cone")));
  EXPECT_NO_THROW(DruckerPrager{soil(0.0, 10e3)});
  EXPECT_NO_THROW(DruckerPrager{soil(30.0, 0.0, 30.0)});
}

}  // namespace
