// The channel-flow references (analytic/channel_flow.hpp): each series satisfies u_t = nu u_yy + F inside the
// channel (checked by finite differences), the wall conditions, the start from rest and the steady profiles.
#include "channel_flow.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using sph::Real;
namespace an = sph::verify::analytic;

const an::Channel channel{1e-3, 1e-6};  // L = 1 mm, water
constexpr Real F = 2e-4, U = 2.5e-5;    // Morris et al. (1997): u_max = F L^2 / (8 nu) = U

TEST(ChannelFlow, SteadyProfiles) {
  // After many diffusion times L^2 / nu (= 1 s here) the profiles are Poiseuille's parabola and Couette's line.
  for (const Real y : {0.0, 1e-4, 3.3e-4, 5e-4, 8e-4, 1e-3}) {
    EXPECT_NEAR(an::poiseuille_startup(channel, F, y, 20.0), F * y * (1e-3 - y) / (2e-6), 1e-18) << y;
    EXPECT_NEAR(an::couette_startup(channel, U, y, 20.0), U * y / 1e-3, 1e-18) << y;
  }
  EXPECT_NEAR(an::poiseuille_startup(channel, F, 5e-4, 20.0), U, 1e-18);  // F L^2 / (8 nu)
}

TEST(ChannelFlow, StartsFromRestAndKeepsTheWalls) {
  for (const Real y : {1e-4, 5e-4, 9e-4}) {
    EXPECT_NEAR(an::poiseuille_startup(channel, F, y, 0.0), 0.0, 1e-12 * U) << y;
    EXPECT_NEAR(an::couette_startup(channel, U, y, 1e-7), 0.0, 1e-3 * U) << y;  // 1/n series: slow at t = 0
  }
  for (const Real t : {1e-3, 0.0225, 0.3}) {
    EXPECT_NEAR(an::poiseuille_startup(channel, F, 0.0, t), 0.0, 1e-20);
    EXPECT_NEAR(an::poiseuille_startup(channel, F, 1e-3, t), 0.0, 1e-18);
    EXPECT_NEAR(an::couette_startup(channel, U, 0.0, t), 0.0, 1e-20);
    EXPECT_NEAR(an::couette_startup(channel, U, 1e-3, t), U, 1e-18);
  }
}

TEST(ChannelFlow, SatisfiesTheDiffusionEquation) {
  // u_t - nu u_yy - F = 0 by central differences (steps 1e-6 s and 1e-6 m; truncation ~1e-4 of the terms).
  const Real dt = 1e-6, dy = 1e-6;
  for (const Real t : {0.0225, 0.1125}) {
    for (const Real y : {2e-4, 5e-4, 7e-4}) {
      auto residual = [&](auto u, Real force) {
        const Real ut = (u(y, t + dt) - u(y, t - dt)) / (2 * dt);
        const Real uyy = (u(y + dy, t) - 2 * u(y, t) + u(y - dy, t)) / (dy * dy);
        return std::make_pair(ut - channel.nu * uyy - force, std::abs(ut) + std::abs(channel.nu * uyy) + force);
      };
      const auto [rp, sp] = residual([](Real yy, Real tt) { return an::poiseuille_startup(channel, F, yy, tt); }, F);
      EXPECT_LT(std::abs(rp), 1e-4 * sp) << "Poiseuille t " << t << " y " << y;
      const auto [rc, sc] = residual([](Real yy, Real tt) { return an::couette_startup(channel, U, yy, tt); }, 0.0);
      EXPECT_LT(std::abs(rc), 1e-4 * sc) << "Couette t " << t << " y " << y;
    }
  }
}

TEST(ChannelFlow, RejectsPointsOutsideTheChannel) {
  EXPECT_THROW(an::poiseuille_startup(channel, F, -1e-5, 0.1), std::invalid_argument);
  EXPECT_THROW(an::couette_startup(channel, U, 0.5e-3, -1.0), std::invalid_argument);
  EXPECT_THROW(an::couette_startup(an::Channel{0.0, 1e-6}, U, 0.0, 0.1), std::invalid_argument);
}

}  // namespace

namespace {

TEST(ChannelFlow, LinearInTheDrive) {
  // u is linear in F and in U: a reversed drive reverses the flow (the series must not stop early on the sign).
  for (const Real t : {0.0225, 0.2}) {
    for (const Real y : {2e-4, 6e-4}) {
      EXPECT_DOUBLE_EQ(an::poiseuille_startup(channel, -F, y, t), -an::poiseuille_startup(channel, F, y, t));
      EXPECT_DOUBLE_EQ(an::couette_startup(channel, -U, y, t), -an::couette_startup(channel, U, y, t));
      EXPECT_NEAR(an::poiseuille_startup(channel, 2 * F, y, t), 2 * an::poiseuille_startup(channel, F, y, t), 1e-20);
    }
  }
  EXPECT_EQ(an::couette_startup(channel, 0.0, 5e-4, 0.1), 0.0);
}

}  // namespace
