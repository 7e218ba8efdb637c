#include <sph/materials/drucker_prager.hpp>
#include <sph/materials/invariants.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sph {

namespace {

/// "On the yield surface" tolerance relative to k_c + alpha_phi |I1| + sqrt(J2): the previous step's return
/// leaves f = 0 only to rounding, and a point a few ulps inside must still count as plastic.
constexpr Real kOnSurface = 1e-12;

Real radians(Real deg) { return deg * pi / 180.0; }

/// The strain a stress correction stands for under Hooke's law, C^-1 : correction (the plastic strain of a return
/// is its negative).
Tensor3 elastic_strain_of(const Tensor3& correction, const ElasticModuli& m) {
  return deviator(correction) / (2.0 * m.G) + (correction.trace() / (9.0 * m.K)) * Tensor3::Identity();
}

/// Adds a plastic step's strain increment to the point's accumulated measures and marks it yielded.
void accumulate_plastic_strain(DpState& state, const Tensor3& d_eps_p) {
  state.yielded = true;
  const Tensor3 de = deviator(d_eps_p);
  state.plastic_shear_strain += std::sqrt(2.0 * double_dot(de, de));
  state.plastic_volumetric_strain += d_eps_p.trace();
}

}  // namespace

std::string_view to_string(DpFit fit) {
  switch (fit) {
    case DpFit::plane_strain_associated:
      return "plane_strain_associated";
    case DpFit::plane_strain_nonassociated:
      return "plane_strain_nonassociated";
    case DpFit::inner_cone:
      return "inner_cone";
    case DpFit::outer_cone:
      return "outer_cone";
  }
  throw std::invalid_argument(fmt::format("fit = {} is not a DpFit", static_cast<int>(fit)));
}

const std::vector<std::string>& dp_fit_names() {
  static const std::vector<std::string> names = {
      std::string(to_string(DpFit::plane_strain_associated)), std::string(to_string(DpFit::plane_strain_nonassociated)),
      std::string(to_string(DpFit::inner_cone)), std::string(to_string(DpFit::outer_cone))};
  return names;
}

DpFit parse_dp_fit(std::string_view name) {
  for (const DpFit f :
       {DpFit::plane_strain_associated, DpFit::plane_strain_nonassociated, DpFit::inner_cone, DpFit::outer_cone})
    if (to_string(f) == name) return f;
  throw std::invalid_argument(
      fmt::format("fit = \"{}\" is not a Drucker-Prager fit; valid: {}", name, fmt::join(dp_fit_names(), ", ")));
}

std::string_view to_string(DpStressUpdate u) {
  switch (u) {
    case DpStressUpdate::bui2008:
      return "bui2008";
    case DpStressUpdate::return_mapping:
      return "return_mapping";
  }
  throw std::invalid_argument(fmt::format("stress_update = {} is not a DpStressUpdate", static_cast<int>(u)));
}

const std::vector<std::string>& dp_stress_update_names() {
  static const std::vector<std::string> names = {std::string(to_string(DpStressUpdate::bui2008)),
                                                 std::string(to_string(DpStressUpdate::return_mapping))};
  return names;
}

DpStressUpdate parse_dp_stress_update(std::string_view name) {
  for (const DpStressUpdate u : {DpStressUpdate::bui2008, DpStressUpdate::return_mapping})
    if (to_string(u) == name) return u;
  throw std::invalid_argument(fmt::format("stress_update = \"{}\" is not a Drucker-Prager stress update; valid: {}",
                                          name, fmt::join(dp_stress_update_names(), ", ")));
}

DpConstants dp_constants(DpFit fit, Real angle_deg, Real cohesion) {
  const Real a = radians(angle_deg);
  const Real sin_a = std::sin(a);
  const Real cos_a = std::cos(a);
  switch (fit) {
    case DpFit::plane_strain_associated: {  // paper Eqs. 31-32 (Eq. 34 for psi)
      const Real t = std::tan(a);
      const Real d = std::sqrt(9.0 + 12.0 * t * t);
      return {t / d, 3.0 * cohesion / d};
    }
    case DpFit::plane_strain_nonassociated:
      return {sin_a / 3.0, cohesion * cos_a};
    case DpFit::inner_cone: {
      const Real d = std::sqrt(3.0) * (3.0 + sin_a);
      return {2.0 * sin_a / d, 6.0 * cohesion * cos_a / d};
    }
    case DpFit::outer_cone: {
      const Real d = std::sqrt(3.0) * (3.0 - sin_a);
      return {2.0 * sin_a / d, 6.0 * cohesion * cos_a / d};
    }
  }
  throw std::invalid_argument(fmt::format("fit = {} is not a DpFit", static_cast<int>(fit)));
}

DruckerPrager::DruckerPrager(const DruckerPragerParams& p) : params_(p), moduli_(elastic_moduli(p.E, p.nu, name)) {
  // Written as !(x >= lo) so that NaN (a parameter left unset) fails too.
  if (!(p.phi_deg >= 0.0)) throw std::invalid_argument(fmt::format("{}: phi_deg = {} must be >= 0", name, p.phi_deg));
  if (!(p.phi_deg < 90.0)) throw std::invalid_argument(fmt::format("{}: phi_deg = {} must be < 90", name, p.phi_deg));
  if (!(p.c >= 0.0)) throw std::invalid_argument(fmt::format("{}: c = {} must be >= 0", name, p.c));
  if (!std::isfinite(p.c)) throw std::invalid_argument(fmt::format("{}: c = {} must be finite", name, p.c));
  if (!(p.psi_deg >= 0.0)) throw std::invalid_argument(fmt::format("{}: psi_deg = {} must be >= 0", name, p.psi_deg));
  if (!(p.psi_deg <= p.phi_deg))
    throw std::invalid_argument(fmt::format("{}: psi_deg = {} must be <= phi_deg = {}", name, p.psi_deg, p.phi_deg));
  if (p.phi_deg == 0.0 && p.c == 0.0)
    throw std::invalid_argument(fmt::format("{}: phi_deg = 0 and c = 0 leave no shear strength", name));
  const DpConstants strength = dp_constants(p.fit, p.phi_deg, p.c);
  alpha_phi_ = strength.alpha;
  k_c_ = strength.k;
  alpha_psi_ = dp_constants(p.fit, p.psi_deg, 0.0).alpha;
}

Real DruckerPrager::apex_i1() const {
  return alpha_phi_ > 0.0 ? k_c_ / alpha_phi_ : std::numeric_limits<Real>::infinity();
}

Real DruckerPrager::yield_function(const Tensor3& stress) const {
  return drucker_prager_yield(stress, alpha_phi_, k_c_);
}

Real DruckerPrager::plastic_multiplier(const Tensor3& stress, const Tensor3& strain_rate) const {
  const Tensor3 s = deviator(stress);
  const Real sqrt_j2 = std::sqrt(0.5 * double_dot(s, s));
  if (!(sqrt_j2 > 0.0)) return 0.0;
  const Real K = moduli_.K;
  const Real G = moduli_.G;
  // Paper Eq. 36 as corrected in REFERENCE.md (s:eps_dot in the numerator).
  return (3.0 * alpha_phi_ * K * strain_rate.trace() + (G / sqrt_j2) * double_dot(s, strain_rate)) /
         (9.0 * alpha_phi_ * alpha_psi_ * K + G);
}

Tensor3 DruckerPrager::return_to_surface(const Tensor3& stress) const {
  Real i1 = stress.trace();
  Tensor3 s = deviator(stress);
  const Real sqrt_j2 = std::sqrt(0.5 * double_dot(s, s));
  if (sqrt_j2 + alpha_phi_ * i1 - k_c_ <= 0.0) return stress;  // inside or on the cone: unchanged
  // 1. Tension cracking (Bui 2008): beyond the apex, sigma_ii -= (I1 - k_c/alpha_phi)/3, i.e. I1 = k_c/alpha_phi.
  if (params_.tension_cracking && alpha_phi_ > 0.0 && -alpha_phi_ * i1 + k_c_ < 0.0) i1 = k_c_ / alpha_phi_;
  // 2. Stress-scaling back (Bui 2008): s -> r s with r = (-alpha_phi I1 + k_c)/sqrt(J2) when that is < 1.
  //    The radius is clamped at 0 for points beyond the apex when tension cracking is off.
  const Real radius = std::max(Real{0}, -alpha_phi_ * i1 + k_c_);
  if (radius < sqrt_j2) s *= radius / sqrt_j2;
  return s + (i1 / 3.0) * Tensor3::Identity();
}

Tensor3 DruckerPrager::closest_point_return(const Tensor3& trial, Real& dgamma) const {
  dgamma = 0.0;
  const Real i1 = trial.trace();
  const Tensor3 s = deviator(trial);
  const Real sqrt_j2 = std::sqrt(0.5 * double_dot(s, s));
  const Real f = sqrt_j2 + alpha_phi_ * i1 - k_c_;
  if (f <= 0.0) return trial;
  const Real K = moduli_.K;
  const Real G = moduli_.G;
  dgamma = f / (G + 9.0 * K * alpha_phi_ * alpha_psi_);
  if (G * dgamma < sqrt_j2) {  // return to the smooth cone
    const Real i1_new = i1 - 9.0 * K * alpha_psi_ * dgamma;
    return (1.0 - G * dgamma / sqrt_j2) * s + (i1_new / 3.0) * Tensor3::Identity();
  }
  // Return to the apex (alpha_phi > 0 here: with phi = 0 the cone is a cylinder and G dgamma = f < sqrt(J2)
  // whenever f > 0, since k_c > 0).
  return (k_c_ / (3.0 * alpha_phi_)) * Tensor3::Identity();
}

Tensor3 DruckerPrager::update_return_mapping(const Tensor3& stress, const Tensor3& strain_rate, const Tensor3& spin,
                                             Real dt, DpState& state) const {
  const Tensor3 trial = stress + dt * (hooke_rate(strain_rate, moduli_) + jaumann_spin_terms(stress, spin));
  Real dgamma = 0.0;
  const Tensor3 out = closest_point_return(trial, dgamma);
  state.lambda_dot = dgamma / dt;
  state.plastic = dgamma > 0.0;
  if (state.plastic) accumulate_plastic_strain(state, -elastic_strain_of(out - trial, moduli_));
  return out;
}

namespace {

/// The four components a plane (2-D) stress or strain can have: xx, yy, zz and xy = yx.
struct Plane {
  Real xx, yy, zz, xy;
};

Real trace(const Plane& a) { return a.xx + a.yy + a.zz; }

Plane deviator(const Plane& a) {
  const Real m = trace(a) / 3.0;
  return {a.xx - m, a.yy - m, a.zz - m, a.xy};
}

/// a : b, the xy component counted twice (xy and yx).
Real double_dot(const Plane& a, const Plane& b) { return a.xx * b.xx + a.yy * b.yy + a.zz * b.zz + 2.0 * a.xy * b.xy; }

Plane operator+(const Plane& a, const Plane& b) { return {a.xx + b.xx, a.yy + b.yy, a.zz + b.zz, a.xy + b.xy}; }
Plane operator-(const Plane& a, const Plane& b) { return {a.xx - b.xx, a.yy - b.yy, a.zz - b.zz, a.xy - b.xy}; }
Plane operator*(Real c, const Plane& a) { return {c * a.xx, c * a.yy, c * a.zz, c * a.xy}; }
Plane isotropic(Real c) { return {c, c, c, 0.0}; }

Tensor3 to_tensor(const Plane& a) {
  Tensor3 t;
  t << a.xx, a.xy, 0.0, a.xy, a.yy, 0.0, 0.0, 0.0, a.zz;
  return t;
}

/// Whether the tensors are those of a plane state (xz, yz, zx, zy zero; the stress and the strain rate symmetric
/// in xy; no zz strain rate; the spin's only components xy = -yx).
bool is_plane(const Tensor3& stress, const Tensor3& strain_rate, const Tensor3& spin) {
  auto out_of_plane_zero = [](const Tensor3& t) {
    return t(0, 2) == 0.0 && t(1, 2) == 0.0 && t(2, 0) == 0.0 && t(2, 1) == 0.0;
  };
  return out_of_plane_zero(stress) && out_of_plane_zero(strain_rate) && out_of_plane_zero(spin) &&
         stress(0, 1) == stress(1, 0) && strain_rate(0, 1) == strain_rate(1, 0) && strain_rate(2, 2) == 0.0 &&
         spin(0, 0) == 0.0 && spin(1, 1) == 0.0 && spin(2, 2) == 0.0 && spin(1, 0) == -spin(0, 1);
}

}  // namespace

Tensor3 DruckerPrager::update(const Tensor3& stress, const Tensor3& strain_rate, const Tensor3& spin, Real dt,
                              DpState& state) const {
  if (params_.stress_update == DpStressUpdate::bui2008 && is_plane(stress, strain_rate, spin))
    return update_plane(stress, strain_rate, spin(0, 1), dt, state);
  return update_general(stress, strain_rate, spin, dt, state);
}

// The steps of update_general below on the four components of a plane state, written out (a 2-D soil step spent a
// quarter of its time in the 3 x 3 form). The spin's Jaumann terms, sigma w^T + w sigma with w_xy = -w_yx = w:
// 2 w sigma_xy on xx, -2 w sigma_xy on yy, w (sigma_yy - sigma_xx) on xy.
Tensor3 DruckerPrager::update_plane(const Tensor3& stress, const Tensor3& strain_rate, Real w, Real dt,
                                    DpState& state) const {
  const Real K = moduli_.K;
  const Real G = moduli_.G;
  const Plane sigma{stress(0, 0), stress(1, 1), stress(2, 2), stress(0, 1)};
  const Plane eps{strain_rate(0, 0), strain_rate(1, 1), 0.0, strain_rate(0, 1)};
  const Real i1 = trace(sigma);
  const Plane s = deviator(sigma);
  const Real sqrt_j2 = std::sqrt(0.5 * double_dot(s, s));

  const Plane jaumann{2.0 * w * sigma.xy, -2.0 * w * sigma.xy, 0.0, w * (sigma.yy - sigma.xx)};
  Plane rate = (2.0 * G) * deviator(eps) + isotropic(K * trace(eps)) + jaumann;

  Real lambda_dot = 0.0;
  const Real f = sqrt_j2 + alpha_phi_ * i1 - k_c_;
  if (sqrt_j2 > 0.0 && f >= -kOnSurface * (k_c_ + alpha_phi_ * std::abs(i1) + sqrt_j2)) {
    const Real l = (3.0 * alpha_phi_ * K * trace(eps) + (G / sqrt_j2) * double_dot(s, eps)) /
                   (9.0 * alpha_phi_ * alpha_psi_ * K + G);
    if (l > 0.0) {
      lambda_dot = l;
      rate = rate - l * (isotropic(3.0 * K * alpha_psi_) + (G / sqrt_j2) * s);
    }
  }
  const Plane trial = sigma + dt * rate;

  // return_to_surface on the plane components.
  Plane out = trial;
  {
    Real t1 = trace(trial);
    Plane ts = deviator(trial);
    const Real t_sqrt_j2 = std::sqrt(0.5 * double_dot(ts, ts));
    if (t_sqrt_j2 + alpha_phi_ * t1 - k_c_ > 0.0) {
      if (params_.tension_cracking && alpha_phi_ > 0.0 && -alpha_phi_ * t1 + k_c_ < 0.0) t1 = k_c_ / alpha_phi_;
      const Real radius = std::max(Real{0}, -alpha_phi_ * t1 + k_c_);
      if (radius < t_sqrt_j2) ts = (radius / t_sqrt_j2) * ts;
      out = ts + isotropic(t1 / 3.0);
    }
  }

  Plane d_eps_p{0.0, 0.0, 0.0, 0.0};
  if (lambda_dot > 0.0) d_eps_p = (dt * lambda_dot) * (isotropic(alpha_psi_) + (1.0 / (2.0 * sqrt_j2)) * s);
  const Plane correction = out - trial;
  const bool returned = correction.xx != 0.0 || correction.yy != 0.0 || correction.zz != 0.0 || correction.xy != 0.0;
  if (returned)  // minus the elastic strain of the correction, C^-1 : correction
    d_eps_p = d_eps_p - ((1.0 / (2.0 * G)) * deviator(correction) + isotropic(trace(correction) / (9.0 * K)));

  state.lambda_dot = lambda_dot;
  state.plastic = lambda_dot > 0.0 || returned;
  if (state.plastic) {
    state.yielded = true;
    const Plane de = deviator(d_eps_p);
    state.plastic_shear_strain += std::sqrt(2.0 * double_dot(de, de));
    state.plastic_volumetric_strain += trace(d_eps_p);
  }
  return to_tensor(out);
}

Tensor3 DruckerPrager::update_general(const Tensor3& stress, const Tensor3& strain_rate, const Tensor3& spin, Real dt,
                                      DpState& state) const {
  if (params_.stress_update == DpStressUpdate::return_mapping)
    return update_return_mapping(stress, strain_rate, spin, dt, state);
  const Real K = moduli_.K;
  const Real G = moduli_.G;
  const Real i1 = stress.trace();
  const Tensor3 s = deviator(stress);
  const Real sqrt_j2 = std::sqrt(0.5 * double_dot(s, s));

  // Elastic predictor and Jaumann terms: paper Eq. 35 without its plastic term.
  Tensor3 rate = hooke_rate(strain_rate, moduli_) + jaumann_spin_terms(stress, spin);

  // Plastic corrector, paper Eq. 35, with lambda_dot from the corrected Eq. 36, on the surface and loading.
  Real lambda_dot = 0.0;
  const Real f = sqrt_j2 + alpha_phi_ * i1 - k_c_;
  if (sqrt_j2 > 0.0 && f >= -kOnSurface * (k_c_ + alpha_phi_ * std::abs(i1) + sqrt_j2)) {
    const Real l = (3.0 * alpha_phi_ * K * strain_rate.trace() + (G / sqrt_j2) * double_dot(s, strain_rate)) /
                   (9.0 * alpha_phi_ * alpha_psi_ * K + G);
    if (l > 0.0) {
      lambda_dot = l;
      rate -= l * ((3.0 * K * alpha_psi_) * Tensor3::Identity() + (G / sqrt_j2) * s);
    }
  }

  // Explicit (forward Euler) step, then the return to the surface.
  const Tensor3 trial = stress + dt * rate;
  const Tensor3 out = return_to_surface(trial);

  // Plastic strain of this step: flow rule (paper Eq. 24 with Eq. 33) plus the strain that stands for the
  // return's stress correction under Hooke's law.
  Tensor3 d_eps_p = Tensor3::Zero();
  if (lambda_dot > 0.0) d_eps_p += (dt * lambda_dot) * (alpha_psi_ * Tensor3::Identity() + s / (2.0 * sqrt_j2));
  const Tensor3 correction = out - trial;
  const bool returned = (correction.array() != 0.0).any();
  if (returned) d_eps_p -= elastic_strain_of(correction, moduli_);

  state.lambda_dot = lambda_dot;
  state.plastic = lambda_dot > 0.0 || returned;
  if (state.plastic) accumulate_plastic_strain(state, d_eps_p);
  return out;
}

}  // namespace sph
