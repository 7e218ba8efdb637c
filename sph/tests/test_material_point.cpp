// Element tests of the Drucker-Prager soil with the material-point driver (simple shear, triaxial,
// oedometer), the case-file reader of `sph point`, the example file and the CSV writer.
#include <sph/io/case_file.hpp>
#include <sph/materials/drucker_prager.hpp>
#include <sph/materials/material_point.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

namespace {

using sph::DruckerPrager;
using sph::MaterialPointRow;
using sph::Real;
using sph::StrainPath;
using sph::StrainPathKind;
using sph::Tensor3;
using ::testing::AllOf;
using ::testing::HasSubstr;

/// REFERENCE.md case 1 soil: E = 15 MPa, nu = 0.35, phi = 30, c = 20 kPa, psi = 0, the paper's fit.
DruckerPrager soil(Real psi = 0.0) {
  sph::DruckerPragerParams p;
  p.E = 15e6, p.nu = 0.35, p.phi_deg = 30.0, p.c = 20e3, p.psi_deg = psi;
  return DruckerPrager(p);
}

StrainPath path(StrainPathKind kind, Real rate, std::int64_t steps, Real p0, Real dt = 1e-5) {
  StrainPath s;
  s.kind = kind, s.rate = rate, s.steps = steps, s.dt = dt;
  s.initial_stress = -p0 * Tensor3::Identity();
  return s;
}

Real gamma_of(const MaterialPointRow& r) { return 2.0 * r.strain(0, 1); }

// (e) Simple shear, elastic part: dtau/dgamma = G at gamma -> 0 within 1e-9. With the Jaumann rate the exact
// elastic response is tau = G sin(gamma), (sxx - syy)/2 = G (1 - cos(gamma)); the secant slope falls by
// gamma^2/6 (4e-5 at yield), which the driver reproduces to Euler's accuracy (relative gamma dgamma / 2 ~ 1e-7 for
// tau).
TEST(MaterialPoint, SimpleShearElasticSlopeIsG) {
  const auto m = soil();
  const Real G = 15e6 / (2.0 * 1.35);
  const auto rows = sph::run_material_point(m, path(StrainPathKind::simple_shear, 1.0, 5000, 150e3));
  ASSERT_EQ(rows.size(), 5001u);
  EXPECT_NEAR((rows[2].stress(0, 1) - rows[0].stress(0, 1)) / (gamma_of(rows[2]) - gamma_of(rows[0])), G, 1e-9 * G);
  int elastic = 0;
  for (const auto& r : rows) {
    if (r.yielded) break;
    ++elastic;
    const Real g = gamma_of(r);
    EXPECT_NEAR(r.stress(0, 1), G * std::sin(g), 1e-6 * G * g + 1e-9);
    // Forward Euler lags the normal-stress difference by one step: error G gamma dgamma / 2.
    EXPECT_NEAR(0.5 * (r.stress(0, 0) - r.stress(1, 1)), G * (1.0 - std::cos(g)), G * g * 1e-5 + 1e-9);
  }
  const Real gamma_y = gamma_of(rows[static_cast<std::size_t>(elastic - 1)]);
  EXPECT_NEAR(gamma_y, (m.k_c() + 3.0 * m.alpha_phi() * 150e3) / G, 2e-5);  // yield at tau_y / G
  EXPECT_GT(G * gamma_y - rows[static_cast<std::size_t>(elastic - 1)].stress(0, 1), 1e-5 * G * gamma_y);
}

// (e) Plateau tau_y = k_c + 3 alpha_phi p0 for psi = 0: REFERENCE.md's 88.70 / 124.73 / 160.76 kPa.
// p stays at p0 exactly: the trace of the rate is 3 K eps_kk - 9 K alpha_psi lambda_dot = 0 (isochoric, psi = 0),
// the spin terms are trace-free and the scaling keeps I1; s_zz stays 0, so sigma_zz = -p0 too. On the cone
// sqrt(J2) = tau_y exactly, but the Jaumann terms build a normal-stress difference d = (sxx - syy)/2 (d -> tau_y^2/G),
// so tau = sqrt(tau_y^2 - d^2) sits a little (~1e-4) below tau_y.
TEST(MaterialPoint, SimpleShearPlateauIsDruckerPragerStrength) {
  const auto m = soil();
  const Real p0s[] = {150e3, 225e3, 300e3};
  const Real reference[] = {88.70e3, 124.73e3, 160.76e3};
  for (int i = 0; i < 3; ++i) {
    const Real p0 = p0s[i];
    const Real tau_y = m.k_c() + 3.0 * m.alpha_phi() * p0;
    EXPECT_NEAR(tau_y, reference[i], 5.0);  // the REFERENCE.md numbers are rounded to 0.01 kPa
    const auto rows = sph::run_material_point(m, path(StrainPathKind::simple_shear, 1.0, 5000, p0));
    const auto& last = rows.back();
    EXPECT_NEAR(gamma_of(last), 0.05, 1e-12);
    EXPECT_TRUE(last.yielded && last.plastic);
    const Real tau = last.stress(0, 1);
    std::printf(
        "simple shear p0 = %.0f kPa: plateau tau = %.4f kPa, sqrt(J2) = %.4f kPa, k_c + 3 alpha p0 = %.4f kPa\n",
        p0 / 1e3, tau / 1e3, last.sqrt_j2 / 1e3, tau_y / 1e3);
    EXPECT_NEAR(tau, tau_y, 0.01 * tau_y);
    EXPECT_LT(tau, tau_y);
    EXPECT_GT(tau, (1.0 - 1e-3) * tau_y);
    EXPECT_NEAR(last.sqrt_j2, tau_y, 1e-9 * tau_y);
    for (const auto& r : rows) {
      ASSERT_NEAR(r.p, p0, 1e-9 * p0);
      ASSERT_NEAR(r.stress(2, 2), -p0, 1e-9 * p0);
      ASSERT_LE(r.f, 1e-10 * m.k_c());
      ASSERT_NEAR(r.plastic_volumetric_strain, 0.0, 1e-15);
    }
    // A plateau: tau varies by less than 0.1 % over gamma in [0.03, 0.05].
    Real lo = tau, hi = tau;
    for (const auto& r : rows) {
      if (gamma_of(r) >= 0.03) lo = std::min(lo, r.stress(0, 1)), hi = std::max(hi, r.stress(0, 1));
    }
    EXPECT_LT(hi - lo, 1e-3 * tau_y);
    // Plastic shear strain ~ gamma - gamma_y.
    EXPECT_NEAR(last.plastic_shear_strain, 0.05 - tau_y / m.shear_modulus(), 2e-3);
  }
}

// With psi = phi the plastic flow dilates; simple shear holds the volume, so the elastic part compresses and p
// rises, and the strength follows the cone: sqrt(J2) = k_c + 3 alpha_phi p.
TEST(MaterialPoint, DilatantSimpleShearRaisesTheMeanPressure) {
  const auto m = soil(30.0);
  const auto rows = sph::run_material_point(m, path(StrainPathKind::simple_shear, 1.0, 5000, 150e3));
  const auto& last = rows.back();
  EXPECT_GT(last.p, 1.2 * 150e3);
  EXPECT_GT(last.plastic_volumetric_strain, 0.0);
  for (const auto& r : rows) {
    if (!r.plastic) continue;
    ASSERT_NEAR(r.sqrt_j2, m.k_c() + 3.0 * m.alpha_phi() * r.p, 1e-9 * r.sqrt_j2);
  }
}

// The implicit return mapping (stress_update = "return_mapping") integrates the same constitutive law: in
// dilatant simple shear (psi = phi, strain steps of 1e-5) its stress path stays on the cone at every plastic
// step and its final mean pressure and shear stress agree with the rate form's to 0.1 %.
TEST(MaterialPoint, ReturnMappingFollowsTheRateFormInDilatantSimpleShear) {
  sph::DruckerPragerParams p;
  p.E = 15e6, p.nu = 0.35, p.phi_deg = 30.0, p.c = 20e3, p.psi_deg = 30.0;
  const DruckerPrager rate(p);
  p.stress_update = sph::DpStressUpdate::return_mapping;
  const DruckerPrager rm(p);
  const auto a = sph::run_material_point(rate, path(StrainPathKind::simple_shear, 1.0, 5000, 150e3));
  const auto b = sph::run_material_point(rm, path(StrainPathKind::simple_shear, 1.0, 5000, 150e3));
  EXPECT_GT(b.back().p, 1.2 * 150e3);
  EXPECT_NEAR(b.back().p, a.back().p, 1e-3 * a.back().p);
  EXPECT_NEAR(b.back().stress(0, 1), a.back().stress(0, 1), 1e-3 * a.back().stress(0, 1));
  EXPECT_NEAR(b.back().plastic_volumetric_strain, a.back().plastic_volumetric_strain,
              1e-2 * a.back().plastic_volumetric_strain);
  for (const auto& r : b) {
    if (!r.plastic) continue;
    ASSERT_NEAR(r.sqrt_j2, rm.k_c() + 3.0 * rm.alpha_phi() * r.p, 1e-9 * r.sqrt_j2);
  }
}

// Triaxial compression at constant lateral stress: elastic dsigma_yy/deps_yy = E and eps_xx/eps_yy = -nu; the
// limit q = (k_c + 3 alpha_phi sigma_c) / (1/sqrt(3) - alpha_phi) from f = 0 with sqrt(J2) = q/sqrt(3),
// I1 = -3 sigma_c - q; with psi = 0 the volume stops changing once the stress is at the limit.
TEST(MaterialPoint, TriaxialCompressionAtConstantLateralStress) {
  const Real sc = 100e3;
  const auto le =
      sph::run_material_point(sph::LinearElastic({15e6, 0.35}), path(StrainPathKind::triaxial, -1.0, 200, sc));
  for (const auto& r : le) {
    ASSERT_NEAR(r.stress(0, 0), -sc, 1e-6);
    ASSERT_NEAR(r.stress(2, 2), -sc, 1e-6);
  }
  const auto& e = le.back();
  EXPECT_NEAR((e.stress(1, 1) + sc) / e.strain(1, 1), 15e6, 1e-9 * 15e6);
  EXPECT_NEAR(e.strain(0, 0) / e.strain(1, 1), -0.35, 1e-9);
  EXPECT_NEAR(e.strain(2, 2) / e.strain(1, 1), -0.35, 1e-9);
  EXPECT_TRUE(std::isnan(e.f));

  const auto m = soil();
  const auto rows = sph::run_material_point(m, path(StrainPathKind::triaxial, -1.0, 3000, sc));
  const Real q_f = (m.k_c() + 3.0 * m.alpha_phi() * sc) / (1.0 / std::sqrt(3.0) - m.alpha_phi());
  const auto& last = rows.back();
  EXPECT_TRUE(last.yielded);
  EXPECT_NEAR(last.q, q_f, 1e-9 * q_f);
  EXPECT_NEAR(-(last.stress(1, 1) + sc), q_f, 1e-6 * q_f);
  EXPECT_NEAR(last.stress(0, 0), -sc, 1e-6);
  const auto& mid = rows[2500];
  ASSERT_TRUE(mid.plastic);
  EXPECT_NEAR(last.strain.trace(), mid.strain.trace(), 1e-9);
}

// Oedometer: constrained modulus M = K + 4G/3 and K0 = nu / (1 - nu) for the lateral stress increments.
TEST(MaterialPoint, OedometerIsConstrainedCompression) {
  const sph::LinearElastic m({15e6, 0.35});
  const auto rows = sph::run_material_point(m, path(StrainPathKind::oedometer, -1.0, 1000, 50e3));
  const auto& r = rows.back();
  const Real M = 15e6 * 0.65 / (1.35 * 0.3);
  EXPECT_NEAR((r.stress(1, 1) + 50e3) / r.strain(1, 1), M, 1e-12 * M);
  EXPECT_NEAR((r.stress(0, 0) + 50e3) / (r.stress(1, 1) + 50e3), 0.35 / 0.65, 1e-12);
  EXPECT_EQ(r.strain(0, 0), 0.0);
  EXPECT_EQ(r.strain(2, 2), 0.0);
}

constexpr const char* kFile = R"(
[material]
model = "drucker_prager"
E = 15.0e6
nu = 0.35
phi = 30.0
c = 20.0e3
psi = 0.0
fit = "plane_strain_associated"
[path]
kind = "simple_shear"
rate = 1.0
dt = 1.0e-5
steps = 100
initial_stress = [-150.0e3, -150.0e3, -150.0e3]
)";

std::string with(const std::string& from, const std::string& to) {
  std::string s = kFile;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    sph::read_material_point(sph::io::Config::parse(text, "point.toml"));
  } catch (const sph::io::CaseFileError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected CaseFileError";
  return {};
}

TEST(MaterialPoint, ReaderReadsEveryKey) {
  const auto setup = sph::read_material_point(sph::io::Config::parse(kFile, "point.toml"));
  const auto& m = std::get<DruckerPrager>(setup.material);
  EXPECT_EQ(m.params().fit, sph::DpFit::plane_strain_associated);
  EXPECT_TRUE(m.params().tension_cracking);
  EXPECT_EQ(m.params().stress_update, sph::DpStressUpdate::bui2008);  // the default
  EXPECT_EQ(m.params().c, 20e3);
  const auto rm = sph::read_material_point(sph::io::Config::parse(
      with("\"plane_strain_associated\"", "\"plane_strain_associated\"\nstress_update = \"return_mapping\""),
      "point.toml"));
  EXPECT_EQ(std::get<DruckerPrager>(rm.material).params().stress_update, sph::DpStressUpdate::return_mapping);
  EXPECT_EQ(setup.path.kind, StrainPathKind::simple_shear);
  EXPECT_EQ(setup.path.steps, 100);
  EXPECT_EQ(setup.path.initial_stress(1, 1), -150e3);
  EXPECT_EQ(setup.path.output_every, 1);
  const auto le = sph::read_material_point(sph::io::Config::parse(
      "[material]\nmodel = \"linear_elastic\"\nE = 1e7\nnu = 0.3\n[path]\nkind = \"oedometer\"\nrate = -1\n"
      "dt = 1e-5\nsteps = 3\ninitial_stress = [0, 0, 0]\noutput_every = 2\n",
      "le.toml"));
  EXPECT_EQ(std::get<sph::LinearElastic>(le.material).params().E, 1e7);
  EXPECT_EQ(sph::run_material_point(le.material, le.path).size(), 3u);  // t = 0, step 2, last step 3
}

// (f) and (g): invalid values and misspelt keys are reported with the file and the key.
TEST(MaterialPoint, ReaderRejectsBadValuesAndMisspeltKeys) {
  EXPECT_THAT(error_of(with("nu = 0.35", "nu = 0.5")),
              AllOf(HasSubstr("point.toml"), HasSubstr("'material.nu'"), HasSubstr("0.5")));
  EXPECT_THAT(error_of(with("E = 15.0e6", "E = 0.0")), HasSubstr("'material.E'"));
  EXPECT_THAT(error_of(with("phi = 30.0", "phi = -1.0")), HasSubstr("'material.phi'"));
  EXPECT_THAT(error_of(with("psi = 0.0", "psi = 35.0")), AllOf(HasSubstr("'material.psi'"), HasSubstr("<= phi = 30")));
  EXPECT_THAT(error_of(with("\"plane_strain_associated\"", "\"mohr_coulomb\"")),
              AllOf(HasSubstr("'material.fit'"), HasSubstr("mohr_coulomb"), HasSubstr("plane_strain_nonassociated"),
                    HasSubstr("inner_cone"), HasSubstr("outer_cone")));
  EXPECT_THAT(
      error_of(with("\"plane_strain_associated\"", "\"plane_strain_associated\"\nstress_update = \"implicit\"")),
      AllOf(HasSubstr("'material.stress_update'"), HasSubstr("implicit"), HasSubstr("return_mapping")));
  EXPECT_THAT(error_of(with("\"drucker_prager\"", "\"cam_clay\"")),
              AllOf(HasSubstr("'material.model'"), HasSubstr("linear_elastic")));
  EXPECT_THAT(error_of(with("\"simple_shear\"", "\"shear\"")), AllOf(HasSubstr("'path.kind'"), HasSubstr("triaxial")));
  EXPECT_THAT(error_of(with("steps = 100", "steps = 0")), HasSubstr("'path.steps'"));
  EXPECT_THAT(error_of(with("rate = 1.0", "rate = 0.0")), HasSubstr("'path.rate'"));
  EXPECT_THAT(error_of(with("[-150.0e3, -150.0e3, -150.0e3]", "[-150.0e3, -150.0e3]")),
              HasSubstr("'path.initial_stress'"));
  // Misspelt: the key that should be there is missing ...
  EXPECT_THAT(error_of(with("c = 20.0e3", "cohesion = 20.0e3")),
              AllOf(HasSubstr("'material.c'"), HasSubstr("missing")));
  EXPECT_THAT(error_of(with("steps = 100", "step = 100")), AllOf(HasSubstr("'path.steps'"), HasSubstr("missing")));
  // ... or, when it is there as well, the stray key is reported as unknown.
  EXPECT_THAT(error_of(with("c = 20.0e3", "c = 20.0e3\ncohesion = 20.0e3")),
              AllOf(HasSubstr("unknown key"), HasSubstr("material.cohesion")));
  EXPECT_THAT(error_of(with("model = \"drucker_prager\"", "model = \"linear_elastic\"")),
              AllOf(HasSubstr("unknown key"), HasSubstr("material.phi"), HasSubstr("material.fit")));
}

// The example file of `sph point` reaches gamma = 0.05 and the plateau of REFERENCE.md case 1.
TEST(MaterialPoint, ExampleFileReachesThePlateau) {
  const auto file = std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "verification" /
                    "materials" / "simple_shear_c20.toml";
  const auto setup = sph::load_material_point(file);
  const auto rows = sph::run_material_point(setup.material, setup.path);
  EXPECT_NEAR(gamma_of(rows.back()), 0.05, 1e-12);
  EXPECT_NEAR(rows.back().stress(0, 1), 88.70e3, 0.01 * 88.70e3);
  EXPECT_EQ(rows.size(), 501u);  // output_every = 10
}

TEST(MaterialPoint, CsvHasTheHeaderAndRoundTripsEveryValue) {
  const auto rows = sph::run_material_point(soil(), path(StrainPathKind::simple_shear, 1.0, 2000, 150e3));
  const auto file = std::filesystem::temp_directory_path() / "sph_test_material_point.csv";
  sph::write_material_point_csv(file, rows, {"material: test"});
  std::ifstream is(file);
  std::string line;
  std::getline(is, line);
  EXPECT_EQ(line, "# material: test");
  std::getline(is, line);
  EXPECT_EQ(line,
            "time,exx,eyy,ezz,exy,eyz,exz,sxx,syy,szz,sxy,syz,sxz,I1,sqrtJ2,p,q,f,plastic,yielded,gamma_p,epsv_p");
  std::size_t n = 0;
  while (std::getline(is, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 22u);
    const auto& r = rows[n++];
    EXPECT_EQ(v[0], r.time);
    EXPECT_EQ(v[4], r.strain(0, 1));
    EXPECT_EQ(v[10], r.stress(0, 1));
    EXPECT_EQ(v[17], r.f);
    EXPECT_EQ(v[19], r.yielded ? 1.0 : 0.0);
    EXPECT_EQ(v[20], r.plastic_shear_strain);
  }
  EXPECT_EQ(n, rows.size());
  std::filesystem::remove(file);
  EXPECT_THROW(sph::write_material_point_csv("/nonexistent-dir/x.csv", rows), std::runtime_error);
}

TEST(MaterialPoint, InvalidPathsAreRejected) {
  const auto m = soil();
  auto p = path(StrainPathKind::simple_shear, 1.0, 10, 150e3);
  p.dt = 0.0;
  EXPECT_THROW(sph::run_material_point(m, p), std::invalid_argument);
  p = path(StrainPathKind::simple_shear, 1.0, 0, 150e3);
  EXPECT_THROW(sph::run_material_point(m, p), std::invalid_argument);
  p = path(StrainPathKind::simple_shear, 0.0, 10, 150e3);
  EXPECT_THROW(sph::run_material_point(m, p), std::invalid_argument);
}

}  // namespace
