// Kernel values at hand-computed points, derivatives, continuity, normalisation and make_kernel errors.
#include <sph/kernels/kernel.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>

namespace {

using sph::pi;
using sph::Real;
using ::testing::HasSubstr;

// Hand-computed shape values f(q) (W = alpha_d f(q)) at q = 0, 0.5, 1, 1.5, 2, 2.5.
//   Cubic spline: 2/3 - q^2 + q^3/2 for q < 1, (2 - q)^3/6 for 1 <= q < 2:
//     q=0: 2/3; q=0.5: 2/3 - 1/4 + 1/16 = 23/48; q=1: 1/6; q=1.5: (1/2)^3/6 = 1/48; q=2, 2.5: 0.
//   Wendland C2 1-D: (1 - q/2)^3 (1 + 3q/2):
//     q=0: 1; q=0.5: (3/4)^3 (7/4) = 189/256; q=1: (1/8)(5/2) = 5/16; q=1.5: (1/64)(13/4) = 13/256; q=2: 0.
//   Wendland C2 2-D/3-D: (1 - q/2)^4 (1 + 2q):
//     q=0: 1; q=0.5: (81/256) 2 = 81/128; q=1: (1/16) 3 = 3/16; q=1.5: (1/256) 4 = 1/64; q=2: 0.
constexpr double kQ[6] = {0.0, 0.5, 1.0, 1.5, 2.0, 2.5};
constexpr double kCubicShape[6] = {2.0 / 3.0, 23.0 / 48.0, 1.0 / 6.0, 1.0 / 48.0, 0.0, 0.0};
constexpr double kWendland1Shape[6] = {1.0, 189.0 / 256.0, 5.0 / 16.0, 13.0 / 256.0, 0.0, 0.0};
constexpr double kWendland23Shape[6] = {1.0, 81.0 / 128.0, 3.0 / 16.0, 1.0 / 64.0, 0.0, 0.0};

// Hand-written normalisations alpha_d(h) (not taken from the kernel classes).
template <class K>
struct Expected;

template <int Dim>
struct Expected<sph::CubicSpline<Dim>> {
  static constexpr int dim = Dim;
  static double alpha(double h) {
    if (Dim == 1) return 1.0 / h;
    if (Dim == 2) return 15.0 / (7.0 * pi * h * h);
    return 3.0 / (2.0 * pi * h * h * h);
  }
  static double shape(int k) { return kCubicShape[k]; }
  static constexpr const char* name = "cubic_spline";
};

template <int Dim>
struct Expected<sph::WendlandC2<Dim>> {
  static constexpr int dim = Dim;
  static double alpha(double h) {
    if (Dim == 1) return 5.0 / (8.0 * h);
    if (Dim == 2) return 7.0 / (4.0 * pi * h * h);
    return 21.0 / (16.0 * pi * h * h * h);
  }
  static double shape(int k) { return Dim == 1 ? kWendland1Shape[k] : kWendland23Shape[k]; }
  static constexpr const char* name = "wendland_c2";
};

template <class K>
class KernelTest : public ::testing::Test {};

using AllKernels = ::testing::Types<sph::CubicSpline<1>, sph::CubicSpline<2>, sph::CubicSpline<3>, sph::WendlandC2<1>,
                                    sph::WendlandC2<2>, sph::WendlandC2<3>>;

class KernelNames {
 public:
  template <class K>
  static std::string GetName(int) {
    return std::string(Expected<K>::name) + "_" + std::to_string(Expected<K>::dim) + "d";
  }
};

TYPED_TEST_SUITE(KernelTest, AllKernels, KernelNames);

constexpr double kHs[3] = {1.0, 0.5, 1.7};

TYPED_TEST(KernelTest, ValuesAtHandComputedPoints) {
  using K = TypeParam;
  for (double h : kHs) {
    const K k(h);
    for (int i = 0; i < 6; ++i) {
      const double expected = Expected<K>::alpha(h) * Expected<K>::shape(i);
      EXPECT_NEAR(k.W(kQ[i] * h), expected, 1e-13 * Expected<K>::alpha(h)) << "h = " << h << ", q = " << kQ[i];
    }
  }
}

TYPED_TEST(KernelTest, SupportIsTwoH) {
  using K = TypeParam;
  const K k(0.3);
  EXPECT_DOUBLE_EQ(k.h(), 0.3);
  EXPECT_DOUBLE_EQ(k.support(), 0.6);
  EXPECT_EQ(k.W(0.6), 0.0);
  EXPECT_GT(k.W(std::nextafter(0.6, 0.0)), 0.0);
  EXPECT_EQ(k.W(10.0), 0.0);
  EXPECT_EQ(k.dWdr(0.6), 0.0);
  EXPECT_EQ(k.dWdr(10.0), 0.0);
  EXPECT_EQ(k.dWdr_over_r(10.0), 0.0);
}

// The kernel integrates to one over its support: 2 int W dr, 2 pi int r W dr, 4 pi int r^2 W dr.
TYPED_TEST(KernelTest, NormalisedToOne) {
  using K = TypeParam;
  constexpr int dim = Expected<K>::dim;
  for (double h : kHs) {
    const K k(h);
    auto integrand = [&](double r) {
      if (dim == 1) return 2.0 * k.W(r);
      if (dim == 2) return 2.0 * pi * r * k.W(r);
      return 4.0 * pi * r * r * k.W(r);
    };
    // Composite Simpson on [0, h] and [h, 2h] separately (the cubic spline changes formula at q = 1).
    auto simpson = [&](double a, double b) {
      const int n = 2000;
      const double dr = (b - a) / n;
      double s = integrand(a) + integrand(std::nextafter(b, a));
      for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * integrand(a + i * dr);
      return s * dr / 3.0;
    };
    EXPECT_NEAR(simpson(0.0, h) + simpson(h, 2.0 * h), 1.0, 1e-10) << "h = " << h;
  }
}

TYPED_TEST(KernelTest, NonNegativeAndNonIncreasing) {
  using K = TypeParam;
  const K k(1.0);
  double prev = k.W(0.0);
  for (int i = 1; i <= 2200; ++i) {
    const double r = i * 1e-3;
    const double w = k.W(r);
    EXPECT_GE(w, 0.0) << "r = " << r;
    EXPECT_LE(w, prev) << "r = " << r;
    EXPECT_LE(k.dWdr(r), 0.0) << "r = " << r;
    prev = w;
  }
}

TYPED_TEST(KernelTest, DerivativeMatchesCentralDifference) {
  using K = TypeParam;
  for (double h : kHs) {
    const K k(h);
    const double scale = Expected<K>::alpha(h) / h;  // magnitude of dW/dr
    for (double q : {0.05, 0.3, 0.5, 0.7, 0.99, 1.01, 1.3, 1.5, 1.7, 1.95}) {
      const double r = q * h;
      const double eps = 1e-6 * h;
      const double fd = (k.W(r + eps) - k.W(r - eps)) / (2.0 * eps);
      EXPECT_NEAR(k.dWdr(r), fd, 1e-7 * scale) << "h = " << h << ", q = " << q;
    }
  }
}

TYPED_TEST(KernelTest, DerivativeOverRTimesREqualsDerivative) {
  using K = TypeParam;
  for (double h : kHs) {
    const K k(h);
    for (int i = 1; i < 250; ++i) {
      const double r = i * 0.01 * h;  // q in (0, 2.5)
      const double d = k.dWdr(r);
      EXPECT_NEAR(k.dWdr_over_r(r) * r, d, 1e-13 * Expected<K>::alpha(h) / h + 1e-13 * std::abs(d)) << "q = " << r / h;
    }
  }
}

TYPED_TEST(KernelTest, DerivativeOverRFiniteAtOrigin) {
  using K = TypeParam;
  const K k(0.8);
  const double at0 = k.dWdr_over_r(0.0);
  EXPECT_TRUE(std::isfinite(at0));
  EXPECT_LT(at0, 0.0);
  // Continuous limit r -> 0.
  EXPECT_NEAR(k.dWdr_over_r(1e-9), at0, 1e-6 * std::abs(at0));
  EXPECT_EQ(k.dWdr(0.0), 0.0);
  using V = sph::Vec<Expected<K>::dim>;
  const V g = k.gradW(V::Zero(), 0.0);
  EXPECT_EQ(g.norm(), 0.0);
}

TYPED_TEST(KernelTest, ContinuousAtQ1AndQ2) {
  using K = TypeParam;
  for (double h : kHs) {
    const K k(h);
    const double a = Expected<K>::alpha(h);
    for (double q : {1.0, 2.0}) {
      const double below = std::nextafter(q * h, 0.0);
      const double above = std::nextafter(q * h, 10.0);
      EXPECT_NEAR(k.W(below), k.W(q * h), 1e-12 * a) << "q = " << q;
      EXPECT_NEAR(k.W(above), k.W(q * h), 1e-12 * a) << "q = " << q;
      EXPECT_NEAR(k.dWdr(below), k.dWdr(above), 1e-12 * a / h) << "q = " << q;
      // A small finite step either side: the jump is of the order of the step.
      const double e = 1e-7 * h;
      EXPECT_NEAR(k.W(q * h - e), k.W(q * h + e), 1e-6 * a) << "q = " << q;
      EXPECT_NEAR(k.dWdr(q * h - e), k.dWdr(q * h + e), 1e-6 * a / h) << "q = " << q;
    }
    // The value at the outer edge goes to zero from below.
    EXPECT_NEAR(k.W(std::nextafter(2.0 * h, 0.0)), 0.0, 1e-12 * a);
  }
}

TYPED_TEST(KernelTest, GradientPointsAlongSeparationTowardsJ) {
  using K = TypeParam;
  constexpr int dim = Expected<K>::dim;
  using V = sph::Vec<dim>;
  const double h = 0.7;
  const K k(h);
  std::mt19937 gen(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    V xij;
    for (int d = 0; d < dim; ++d) xij[d] = u(gen);
    xij *= 1.9 * h / std::max(xij.norm(), 1.0);  // inside the support
    const double r = xij.norm();
    if (r < 1e-3) continue;
    const V g = k.gradW(xij, r);
    // grad_i W = (dW/dr) x_ij / r: anti-parallel to x_ij, magnitude |dW/dr|.
    EXPECT_NEAR(g.norm(), std::abs(k.dWdr(r)), 1e-12 * k.W(0.0) / h);
    EXPECT_NEAR(g.dot(xij) / (g.norm() * r), -1.0, 1e-12);
    // Against a finite-difference gradient of W(|x|).
    for (int d = 0; d < dim; ++d) {
      V xp = xij, xm = xij;
      const double eps = 1e-6 * h;
      xp[d] += eps;
      xm[d] -= eps;
      const double fd = (k.W(xp.norm()) - k.W(xm.norm())) / (2.0 * eps);
      EXPECT_NEAR(g[d], fd, 1e-7 * k.W(0.0) / h) << "axis " << d;
    }
  }
  // Outside the support the gradient is zero.
  V far = V::Constant(3.0 * h);
  EXPECT_EQ(k.gradW(far, far.norm()).norm(), 0.0);
}

TYPED_TEST(KernelTest, MakeKernelByName) {
  using K = TypeParam;
  constexpr int dim = Expected<K>::dim;
  const auto kv = sph::make_kernel<dim>(Expected<K>::name, 0.25);
  ASSERT_TRUE(std::holds_alternative<K>(kv));
  EXPECT_DOUBLE_EQ(std::get<K>(kv).h(), 0.25);
  EXPECT_DOUBLE_EQ(sph::support_radius<dim>(kv), 0.5);
  // The variant evaluates the same kernel.
  const double w = std::visit([](const auto& kk) { return kk.W(0.1); }, kv);
  EXPECT_EQ(w, K(0.25).W(0.1));
}

TYPED_TEST(KernelTest, MakeKernelRejectsNonPositiveH) {
  constexpr int dim = Expected<TypeParam>::dim;
  for (double h : {0.0, -1.0, -0.0, std::numeric_limits<double>::quiet_NaN()}) {
    try {
      (void)sph::make_kernel<dim>(Expected<TypeParam>::name, h);
      ADD_FAILURE() << "no exception for h = " << h;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(std::string(e.what()), HasSubstr("h must be > 0"));
    }
  }
}

TEST(MakeKernel, UnknownNameListsValidNames) {
  for (const char* bad : {"gaussian", "cubic", "Cubic_Spline", ""}) {
    try {
      (void)sph::make_kernel<2>(bad, 1.0);
      ADD_FAILURE() << "no exception for '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_THAT(msg, HasSubstr("'" + std::string(bad) + "'"));
      for (auto name : sph::kernel_names) EXPECT_THAT(msg, HasSubstr(std::string(name)));
    }
  }
}

TEST(MakeKernel, EveryListedNameIsAccepted) {
  for (auto name : sph::kernel_names) {
    EXPECT_NO_THROW((void)sph::make_kernel<1>(name, 1.0)) << name;
    EXPECT_NO_THROW((void)sph::make_kernel<2>(name, 1.0)) << name;
    EXPECT_NO_THROW((void)sph::make_kernel<3>(name, 1.0)) << name;
  }
  EXPECT_EQ(std::string(sph::CubicSpline<2>::name), "cubic_spline");
  EXPECT_EQ(std::string(sph::WendlandC2<2>::name), "wendland_c2");
}

// The cubic spline in closed form at a few points, written out in decimals for 2-D and 3-D with h = 1
// (so that a change of the normalisation constant in the code cannot also change the expected value).
TEST(CubicSplineDecimals, TwoAndThreeD) {
  const sph::CubicSpline<2> k2(1.0);
  const sph::CubicSpline<3> k3(1.0);
  EXPECT_NEAR(k2.W(0.0), 0.45472840883398667, 1e-15);   // 15/(7 pi) * 2/3
  EXPECT_NEAR(k3.W(0.0), 0.31830988618379067, 1e-15);   // 3/(2 pi) * 2/3 = 1/pi
  EXPECT_NEAR(k3.W(1.0), 0.07957747154594767, 1e-15);   // 3/(2 pi) / 6 = 1/(4 pi)
  EXPECT_NEAR(k2.dWdr(1.0), -0.34104630662549, 1e-13);  // 15/(7 pi) * (-1/2)
}

TEST(CubicSpline, PaperMisprintDiffersOnlyInside) {
  const sph::CubicSpline<2> k(1.0);
  EXPECT_NEAR(k.paper_eq4_misprint(0.0) - k.W(0.0), 15.0 / (7.0 * pi) * (1.5 - 2.0 / 3.0), 1e-14);
  EXPECT_EQ(k.paper_eq4_misprint(1.5), k.W(1.5));
}

}  // namespace
