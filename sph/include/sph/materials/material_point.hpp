#pragma once
/// Material-point driver: one stress point integrated with a material's `update` along a prescribed,
/// homogeneous deformation, as a laboratory element test. It checks a constitutive model apart from SPH.
///
/// Paths (axes: x, y in the plane, z out of plane; tension positive; `rate` is signed):
///  - simple_shear: velocity gradient L = rate e_x (x) e_y (L_xy = gamma_dot), so eps_dot_xy = gamma_dot/2 and
///    spin omega_xy = -omega_yx = gamma_dot/2; plane strain, sigma_zz free to evolve (it stays at its initial
///    value while s_zz = 0, see the tests).
///  - oedometer: L = rate e_y (x) e_y (only eps_yy; negative rate = compression), no lateral strain.
///  - triaxial: axial strain rate eps_dot_yy = rate (negative = compression) at constant lateral stresses
///    sigma_xx, sigma_zz (their initial values) and zero shear: mixed control. Each step solves for the two
///    lateral strain rates with Newton's method on the discrete update (Jacobian by finite differences),
///    to |sigma_lateral - target| <= 1e-12 max|sigma|; a step that does not converge in 50 iterations throws.
/// Each step calls material.update(stress, strain_rate, spin, dt, state); the strain reported is the sum of
/// strain_rate * dt (small-strain measure; the engineering shear strain is 2 exy).
///
/// Case file (TOML, every key checked, SI units, angles in degrees):
///   [material]  model = "drucker_prager" | "linear_elastic";  E, nu;
///               drucker_prager also: phi, c, psi, fit (see dp_fit_names()), tension_cracking (optional, true),
///               stress_update (optional, "bui2008"; see dp_stress_update_names())
///   [path]      kind = "simple_shear" | "triaxial" | "oedometer"; rate [1/s]; steps; dt [s];
///               initial_stress = [sxx, syy, szz] [Pa]; output_every (optional, 1)
/// CSV columns (std::ofstream, 17 significant digits): time, exx, eyy, ezz, exy, eyz, exz, sxx, syy, szz,
/// sxy, syz, sxz, I1, sqrtJ2, p (= -I1/3), q (= sqrt(3 J2)), f (NaN for linear_elastic), plastic (this step),
/// yielded (ever), gamma_p (DpState::plastic_shear_strain), epsv_p (DpState::plastic_volumetric_strain).
#include <sph/core/types.hpp>
#include <sph/materials/drucker_prager.hpp>
#include <sph/materials/linear_elastic.hpp>

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace sph::io {
class Config;
}

namespace sph {

enum class StrainPathKind { simple_shear, triaxial, oedometer };

std::string_view to_string(StrainPathKind kind);
const std::vector<std::string>& strain_path_names();

struct StrainPath {
  StrainPathKind kind = StrainPathKind::simple_shear;
  Real rate = std::numeric_limits<Real>::quiet_NaN();  ///< gamma_dot (simple shear) or eps_dot_yy [1/s]
  std::int64_t steps = 0;
  Real dt = std::numeric_limits<Real>::quiet_NaN();  ///< [s]
  Tensor3 initial_stress = Tensor3::Zero();          ///< [Pa]
  std::int64_t output_every = 1;                     ///< a row every n steps (and the last step)
};

struct MaterialPointRow {
  Real time = 0.0;
  Tensor3 strain = Tensor3::Zero();
  Tensor3 stress = Tensor3::Zero();
  Real i1 = 0.0;
  Real sqrt_j2 = 0.0;
  Real p = 0.0;  ///< -I1/3
  Real q = 0.0;  ///< sqrt(3 J2)
  Real f = 0.0;  ///< yield function; NaN for a material without one
  bool plastic = false;
  bool yielded = false;
  Real plastic_shear_strain = 0.0;
  Real plastic_volumetric_strain = 0.0;
};

using PointMaterial = std::variant<LinearElastic, DruckerPrager>;

/// Integrates `material` along `path` from path.initial_stress; the first row is the initial state.
/// std::invalid_argument for a path with steps < 1, dt <= 0, a non-finite or zero rate, output_every < 1.
std::vector<MaterialPointRow> run_material_point(const PointMaterial& material, const StrainPath& path);

/// One line naming the model and every parameter, and for Drucker-Prager the fit, alpha_phi, alpha_psi, k_c.
std::string describe(const PointMaterial& material);
std::string describe(const StrainPath& path);

/// Readers of the tables described above; errors are io::CaseFileError naming the file, key and value.
DruckerPragerParams read_drucker_prager_params(const io::Config& material);
LinearElasticParams read_linear_elastic_params(const io::Config& material);
PointMaterial read_point_material(const io::Config& material);
StrainPath read_strain_path(const io::Config& path);

struct MaterialPointSetup {
  PointMaterial material;
  StrainPath path;
};
/// Reads [material] and [path] of a whole file, then rejects any key that was not read (check_all_used).
MaterialPointSetup read_material_point(const io::Config& file);
MaterialPointSetup load_material_point(const std::filesystem::path& file);

/// Writes `comments` as "# ..." lines, the header and one row per entry; std::runtime_error if the file
/// cannot be written.
void write_material_point_csv(const std::filesystem::path& file, const std::vector<MaterialPointRow>& rows,
                              const std::vector<std::string>& comments = {});

}  // namespace sph
