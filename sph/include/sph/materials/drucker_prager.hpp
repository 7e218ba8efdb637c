#pragma once
/// Elastic-perfectly plastic Drucker-Prager soil with non-associated flow.
///
/// References: Islam, Rahman & Hayano (2020), SN Appl. Sci. 2:1-16, §3 ("paper"; equation numbers below are
/// the paper's), with the corrections of shared/REFERENCE.md (Eq. 36: s:eps_dot, not s_dot, in the
/// numerator; the return to the surface that §3 leaves out). The model, the stress-return steps and their
/// names follow Bui H.H., Fukagawa R., Sako K. & Ohno S. (2008), Lagrangian meshfree particles method (SPH)
/// for large deformation and failure flows of geomaterial using elastic-plastic soil constitutive model,
/// Int. J. Numer. Anal. Meth. Geomech. 32:1537-1570 (cited by section: its equation numbers could not be
/// checked here). Cone fits: the Mohr-Coulomb matching cones of Drucker & Prager (1952) and e.g. Chen &
/// Mizuno (1990), Nonlinear Analysis in Soil Mechanics, Elsevier.
///
/// Conventions: tension positive; I1 = tr sigma; s = sigma - I1/3 I; J2 = 1/2 s:s; strain rate
/// eps_dot = 1/2 (L + L^T) and spin omega = 1/2 (L - L^T) with L_ij = d v_i / d x_j.
///
/// Yield function and plastic potential (paper Eqs. 28 and 33):
///   f = sqrt(J2) + alpha_phi I1 - k_c,      g = sqrt(J2) + alpha_psi I1 - const.
/// With tension positive a compressive I1 < 0 lowers f (the printed form needs no sign change). The cone
/// has its apex on the tension side at I1 = k_c / alpha_phi.
///
/// Stress rate (paper Eq. 35, Jaumann rate), K = E/(3(1-2nu)), G = E/(2(1+nu)), e_dot = dev(eps_dot):
///   d sigma/dt = 2 G e_dot + K eps_dot_kk I - lambda_dot [3 K alpha_psi I + (G / sqrt(J2)) s]
///                + sigma omega^T + omega sigma
/// where 3 K alpha_psi I + (G / sqrt(J2)) s = D : dg/dsigma (paper Eq. 27 with Eq. 33). Plastic multiplier
/// from the consistency condition df = 0 (paper Eq. 25; Eq. 36 as corrected in REFERENCE.md):
///   lambda_dot = (3 alpha_phi K eps_dot_kk + (G / sqrt(J2)) s:eps_dot) / (9 alpha_phi alpha_psi K + G),
/// applied only when the stress is on the surface (f >= -1e-12 (k_c + alpha_phi |I1| + sqrt(J2)), i.e. f >= 0
/// up to the rounding left by the previous return) and lambda_dot > 0 (loading), and only when J2 > 0 (at
/// the apex the flow direction is undefined; the return below handles that point). The rate is integrated
/// with forward Euler (explicit), sigma* = sigma_n + dt * rate(sigma_n).
///
/// Return to the yield surface (Bui 2008, stress-return algorithms; explicit integration drifts off f = 0):
///  1. tension-cracking treatment, if -alpha_phi I1 + k_c < 0 (beyond the apex):
///       sigma_ii -> sigma_ii - (I1 - k_c / alpha_phi) / 3 (shear components unchanged): I1 on the apex;
///  2. stress-scaling back, if -alpha_phi I1 + k_c < sqrt(J2) (f > 0):
///       s -> r s, r = (-alpha_phi I1 + k_c) / sqrt(J2), I1 unchanged.
/// After step 1 the cone's radius is zero, so the two steps together return any point beyond the apex to the
/// apex. With `tension_cracking = false` step 1 is skipped and r is clamped at 0: a point beyond the apex
/// keeps its isotropic tension (f > 0 there); this switch exists for comparisons only.
///
/// Plastic strain bookkeeping (DpState): each step's plastic strain increment is
///   d eps_p = dt lambda_dot (alpha_psi I + s / (2 sqrt(J2))) - [ds_ret / (2 G) + dI1_ret / (9 K) I],
/// the flow-rule part (paper Eq. 24 with Eq. 33) plus the strain that the return's stress correction
/// (ds_ret, dI1_ret) stands for under Hooke's law.
///
/// `stress_update = "return_mapping"` replaces the rate form's corrector and return by the implicit
/// (backward Euler) closest-point return of de Souza Neto, Peric & Owen (2008), Computational Methods for
/// Plasticity, Wiley, §8.3.3 (Box 8.9; their eta = 3 alpha_phi, eta_bar = 3 alpha_psi, perfect plasticity):
/// the elastic trial sigma* = sigma_n + dt (2 G e_dot + K eps_dot_kk I + sigma omega^T + omega sigma); if
/// f* > 0, dgamma = f* / (G + 9 K alpha_phi alpha_psi) and
///   s = (1 - G dgamma / sqrt(J2*)) s*,   I1 = I1* - 9 K alpha_psi dgamma   (f = 0 exactly),
/// valid while G dgamma <= sqrt(J2*); otherwise the return is to the apex, s = 0, I1 = k_c / alpha_phi.
/// The plastic strain increment is the strain the correction stands for under Hooke's law, and its
/// volumetric part (dilatancy, 3 alpha_psi dgamma on the cone) is in the stress (the rate form's scaling
/// back keeps I1 and so carries no dilatancy). This return needs no tension-cracking step: a trial point
/// beyond the apex goes to the apex.
#include <sph/core/types.hpp>
#include <sph/materials/linear_elastic.hpp>

#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace sph {

/// How alpha and k are fitted to the Mohr-Coulomb phi and c. Every report states the fit in use.
enum class DpFit {
  /// Plane strain, matches Mohr-Coulomb for associated flow (paper Eqs. 31-32, 34):
  /// alpha = tan(phi) / sqrt(9 + 12 tan^2 phi), k = 3 c / sqrt(9 + 12 tan^2 phi). The paper's default.
  /// With psi = 0 the cone acts like Mohr-Coulomb with sin(phi_eff) = 3 alpha_phi (REFERENCE.md).
  plane_strain_associated,
  /// Plane strain, matches Mohr-Coulomb for non-dilatant (psi = 0) flow, where sigma_zz = (sigma_1 + sigma_3)/2
  /// at failure: alpha = sin(phi) / 3, k = c cos(phi).
  plane_strain_nonassociated,
  /// 3-D cone through the extension corners of Mohr-Coulomb:
  /// alpha = 2 sin(phi) / (sqrt(3) (3 + sin phi)), k = 6 c cos(phi) / (sqrt(3) (3 + sin phi)).
  inner_cone,
  /// 3-D cone through the compression corners of Mohr-Coulomb:
  /// alpha = 2 sin(phi) / (sqrt(3) (3 - sin phi)), k = 6 c cos(phi) / (sqrt(3) (3 - sin phi)).
  outer_cone,
};

/// How the stress is advanced over a step (see the header).
enum class DpStressUpdate {
  bui2008,         ///< rate form (paper Eq. 35) by forward Euler, then tension cracking and scaling back
  return_mapping,  ///< elastic trial, then the implicit closest-point return (de Souza Neto et al. 2008)
};
std::string_view to_string(DpStressUpdate u);
/// Every stress update's name ("bui2008", "return_mapping").
const std::vector<std::string>& dp_stress_update_names();
/// The stress update called `name`; std::invalid_argument listing the valid names otherwise.
DpStressUpdate parse_dp_stress_update(std::string_view name);

/// The name of a fit as used in case files and reports ("plane_strain_associated", ...).
std::string_view to_string(DpFit fit);
/// Every fit's name, in declaration order.
const std::vector<std::string>& dp_fit_names();
/// The fit called `name`; std::invalid_argument listing the valid names otherwise.
DpFit parse_dp_fit(std::string_view name);

/// alpha and k of a fit for an angle [degrees] and a cohesion [Pa]; alpha_psi is dp_constants(fit, psi, 0).alpha.
struct DpConstants {
  Real alpha;
  Real k;
};
DpConstants dp_constants(DpFit fit, Real angle_deg, Real cohesion);

struct DruckerPragerParams {
  Real E = std::numeric_limits<Real>::quiet_NaN();         ///< Young's modulus [Pa], > 0
  Real nu = std::numeric_limits<Real>::quiet_NaN();        ///< Poisson's ratio, in (-1, 0.5)
  Real phi_deg = std::numeric_limits<Real>::quiet_NaN();   ///< friction angle [degrees], in [0, 90)
  Real c = std::numeric_limits<Real>::quiet_NaN();         ///< cohesion [Pa], >= 0
  Real psi_deg = std::numeric_limits<Real>::quiet_NaN();   ///< dilatancy angle [degrees], in [0, phi]
  DpFit fit = DpFit::plane_strain_associated;              ///< the paper's fit by default
  bool tension_cracking = true;                            ///< Bui 2008 tension-cracking treatment
  DpStressUpdate stress_update = DpStressUpdate::bui2008;  ///< the paper's rate form by default
};

/// Internal variables of a Drucker-Prager point.
struct DpState {
  /// Accumulated equivalent plastic shear strain, sum over steps of sqrt(2 de_p : de_p) with de_p the
  /// deviatoric plastic strain increment (in simple shear: the plastic engineering shear strain).
  Real plastic_shear_strain = 0.0;
  /// Accumulated plastic volumetric strain, sum of tr(d eps_p); dilation positive.
  Real plastic_volumetric_strain = 0.0;
  /// Plastic multiplier lambda_dot [1/s] of the flow-rule corrector in the last update (0 if none).
  Real lambda_dot = 0.0;
  /// The last update was plastic (flow-rule corrector applied or the return moved the stress).
  bool plastic = false;
  /// The point has been plastic at least once.
  bool yielded = false;
};

class DruckerPrager {
 public:
  using Params = DruckerPragerParams;
  using State = DpState;
  static constexpr const char* name = "drucker_prager";

  /// Validates E > 0, -1 < nu < 0.5, 0 <= phi < 90, c >= 0, 0 <= psi <= phi and (phi > 0 or c > 0);
  /// std::invalid_argument naming the parameter and its value (e.g. "nu = 0.5 must be < 0.5").
  /// Derives K, G, alpha_phi, alpha_psi and k_c.
  explicit DruckerPrager(const DruckerPragerParams& p);

  const DruckerPragerParams& params() const { return params_; }
  Real bulk_modulus() const { return moduli_.K; }
  Real shear_modulus() const { return moduli_.G; }
  Real alpha_phi() const { return alpha_phi_; }
  Real alpha_psi() const { return alpha_psi_; }
  Real k_c() const { return k_c_; }
  /// I1 at the apex of the cone, k_c / alpha_phi (+inf for phi = 0).
  Real apex_i1() const;

  /// f = sqrt(J2) + alpha_phi I1 - k_c.
  Real yield_function(const Tensor3& stress) const;

  /// lambda_dot of the corrected Eq. 36, without the loading/surface conditions (0 when J2 = 0).
  Real plastic_multiplier(const Tensor3& stress, const Tensor3& strain_rate) const;

  /// Steps 1-2 of the return (tension cracking, then scaling onto the cone); a stress with f <= 0 comes back
  /// unchanged.
  Tensor3 return_to_surface(const Tensor3& stress) const;

  /// One explicit step: the stress rate above (elastic predictor, plastic corrector, Jaumann terms) times
  /// dt, then the return to the surface; updates `state`. Pure otherwise (const, no I/O, no globals).
  /// A plane state (the stress, strain rate and spin of a 2-D simulation: no xz, yz components, no zz strain rate)
  /// takes the same steps on its four stress components (`update_general` on the whole tensors gives the same
  /// result to rounding; unit-tested).
  Tensor3 update(const Tensor3& stress, const Tensor3& strain_rate, const Tensor3& spin, Real dt, DpState& state) const;

  /// `update` on the whole 3 x 3 tensors, whatever their form.
  Tensor3 update_general(const Tensor3& stress, const Tensor3& strain_rate, const Tensor3& spin, Real dt,
                         DpState& state) const;

  /// The closest-point return of a trial stress (see the header). dgamma (>= 0, 0 when f* <= 0) is the cone
  /// return's multiplier f* / (G + 9 K alpha_phi alpha_psi), also on an apex return (where it is not the apex's
  /// multiplier; the plastic strain is always the elastic image of the correction). A stress with f <= 0 comes back
  /// unchanged.
  Tensor3 closest_point_return(const Tensor3& trial, Real& dgamma) const;

 private:
  Tensor3 update_plane(const Tensor3& stress, const Tensor3& strain_rate, Real spin_xy, Real dt, DpState& state) const;
  Tensor3 update_return_mapping(const Tensor3& stress, const Tensor3& strain_rate, const Tensor3& spin, Real dt,
                                DpState& state) const;

  DruckerPragerParams params_;
  ElasticModuli moduli_;
  Real alpha_phi_;
  Real alpha_psi_;
  Real k_c_;
};

}  // namespace sph
