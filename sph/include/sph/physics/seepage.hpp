#pragma once
/// Soil-water coupling: the two-phase (mixture) model of a saturated porous soil with a Darcy drag.
///
/// References: Bui H.H., Sako K. & Fukagawa R. (2007), J. Terramechanics 44:339-346; Bui H.H. & Fukagawa R.
/// (2013), Int. J. Numer. Anal. Meth. Geomech. 37:31-50; Islam et al. (2020) Eqs. 37-39 with the corrections of
/// REFERENCE.md. Water and soil are separate particle sets that overlap where the soil is saturated.
///
/// Continuum model (per unit volume of mixture; n porosity, rho_w the true density of water, rho_s the soil's
/// partial density (1 - n) rho_grain, sigma' the effective stress, R the interaction drag):
///   water:  n rho_w Dv_w/Dt = -n grad p + n rho_w g - R
///   soil:   rho_s   Dv_s/Dt = div sigma' - (1 - n) grad p + rho_s g + R
///   R = (n^2 gamma_w / k) (v_w - v_s)                (paper Eq. 37 is R / n: the drag per unit pore water)
/// Adding the two gives the mixture equation div(sigma' - p I) + rho_sat g = 0 at rest (Terzaghi), and at steady
/// state the water equation is Darcy's law n (v_w - v_s) = -(k / gamma_w)(grad p - rho_w g): the Darcy flux is
/// q = n (v_w - v_s) with v_w the pore (seepage) velocity.
///
/// SPH form. A water particle a carries the apparent density rho_a (mass per mixture volume, n rho_w inside the
/// soil) and its mixture volume V_a = m_a / rho_a. Its porosity comes from the soil around it as a presence
/// theta_a and a Shepard-mean solid fraction,
///   S_a = sum_s V_s W_as,   P_a = S_a + sum_w pi_w V_w W_aw,   theta_a = clamp((P_a - 0.1) / 0.8, 0, 1),
///   n_a = 1 - theta_a (sum_s (1 - n_s) V_s W_as + sum_w phi_w V_w W_aw) / P_a,
/// where wall particles mirror the soil next to them (phi_w, pi_w below), so the kernel is complete at walls.
/// Inside the soil theta_a = 1 and n_a is exactly the soil's porosity wherever a water particle sits among the
/// soil particles. (A plain interpolation 1 - sum (1 - n_s) V_s W_as ripples by a few 0.1 % as water moves
/// through the skeleton's lattice; the equation of state turns that into pressure noise of rho c0^2 dn / n,
/// kilopascals: measured, it swamped the Darcy flux.) theta_a falls to 0 across the soil's surface over ~2h,
/// antisymmetrically about the face (Seepage::presence_weight), so that the ramp resists the flow like a sharp face.
///   pressure       p_a = EOS(rho_a / n_a)                        (the true density rho_a / n_a)
///   pressure force -n_a / rho_a sum_b m_b (p_a + p_b)/rho_b grad W_ab   (= -grad p / rho_w inside the soil)
///   drag on a      -sum_s w_as (n_a g / k_s)(v_a - v_s),  w_as = theta_a V_s W_as / S_a
///   drag on s      +(m_a / m_s) w_as (n_a g / k_s)(v_a - v_s) for every pair: Newton's third law holds pair by
///                  pair, so the two sums cancel to round-off.
/// sum_s w_as = theta_a: 1 inside the soil (also next to a wall), so a steady flow reproduces Darcy's law
/// exactly, n_a (v_a - v_s) = k i.
/// At soil particles the pore pressure p_s is the Shepard interpolation of the water pressure and the
/// pore-pressure force per unit soil mass is -(1 - n_s)/rho_s sum_{a, walls} V_b (p_b - p_s) grad W_sb
/// (summed over the water, which surrounds every saturated soil particle, so the sum is complete there).
/// The soil's porosity follows its volumetric strain: n_s = 1 - (1 - n_0) rho_s / rho_s0.
/// Walls: phi_w = sum_s (1 - n_s) V_s W_ws / sum_a V_a W_wa and pi_w = sum_s V_s W_ws / sum_a V_a W_wa (both
/// <= 1): the solid fraction and soil presence of the mixture beside the wall, measured against the water,
/// which fills the whole pore and free space.
///
/// Stability: the drag relaxes v_w - v_s at the rate lambda = (n g / k)(1 + n rho_w / rho_s) (water and soil
/// sides together); the explicit update needs dt < 2 / lambda (<= 2k / (n g), the limit of the issue).
///
/// Semi-implicit drag (`drag = "semi_implicit"`): the water's own velocity is taken at the end of the step in its
/// drag, the soil's at the start. With Lambda_a = sum_s w_as n_a g / k_s and a_a every other acceleration,
///   v_a' = v_a + dt dv_a,   dv_a = (a_a + D_a) / (1 + dt Lambda_a),   D_a = -sum_s w_as (n_a g / k_s)(v_a - v_s),
/// and the soil takes the reaction of every pair with the water's new velocity, (m_a / m_s) w_as (n_a g / k_s)
/// (v_a' - v_s), so Newton's third law still holds pair by pair. A steady flow is still exactly Darcy's (v_a' =
/// v_a gives dv_a = 0 at D_a = -a_a). For one water-soil pair (mass ratio mu = m_a / m_s = n rho_w / rho_s) the
/// relative velocity is multiplied by (1 - mu x) / (1 + x) per step, x = dt n g / k: stable at any dt when
/// mu <= 1, else for dt < 2 / ((n g / k)(mu - 1)). Low-permeability soils then run at the stress-limited step.
#include <sph/core/types.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace sph {

struct Seepage {
  Real porosity = 0.0;         ///< n_0 at the reference density rho0 of the soil, in (0, 1)
  Real permeability = 0.0;     ///< Darcy coefficient of permeability k [m/s]; 0 = the soil is not coupled
  bool semi_implicit = false;  ///< the semi-implicit drag update (above) instead of the explicit one

  /// Soil presence (sum of V W over the soil and its wall mirror) at and above which a water particle counts as
  /// fully inside the soil: below the lattice sum (1 to within 1 %) with room for a disordered skeleton.
  static constexpr Real full_presence = 0.9;

  /// theta(P): 0 up to P = 1 - full_presence, 1 from full_presence on, linear between. It is antisymmetric about
  /// P = 1/2, theta(1 - P) = 1 - theta(P), and a symmetric kernel has P = 1/2 on the soil's face (where its
  /// particles' volumes end) and P(face + d) = 1 - P(face - d), so the drag of the ramp integrates to that of a
  /// sharp face there: sum over the ramp of theta dy = the distance to the face. (min(1, P / 0.9), an earlier form,
  /// is not antisymmetric: it added 0.117 dx of soil resistance at each face, cubic spline, h = 1.2 dx, a lattice;
  /// this form within 0.002 dx.)
  static Real presence_weight(Real P) {
    return std::clamp((P - (1.0 - full_presence)) / (2.0 * full_presence - 1.0), Real{0}, Real{1});
  }

  bool enabled() const { return permeability > 0.0; }

  /// Porosity at soil density rho: the grains keep their volume, n = 1 - (1 - n0) rho / rho0.
  Real porosity_at(Real rho, Real rho0) const { return 1.0 - (1.0 - porosity) * rho / rho0; }

  /// Drag relaxation rate per unit water mass n g / k [1/s].
  Real drag_rate(Real n, Real g) const { return n * g / permeability; }

  static Seepage make(Real porosity, Real permeability) {
    if (!(porosity > 0.0 && porosity < 1.0))
      throw std::invalid_argument("porosity must lie in (0, 1), got " + std::to_string(porosity));
    if (!(permeability > 0.0))
      throw std::invalid_argument("permeability must be > 0 m/s, got " + std::to_string(permeability));
    return {porosity, permeability};
  }
};

}  // namespace sph
