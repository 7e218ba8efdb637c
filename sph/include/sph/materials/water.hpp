#pragma once
/// Weakly compressible water: equation of state and laminar viscosity parameters.
///
/// Tait equation (Batchelor 1967; Monaghan J.J. 1994, Simulating free surface flows with SPH,
/// J. Comput. Phys. 110:399-406, Eq. 3.1):  p = B ((rho/rho0)^gamma - 1),  B = c0^2 rho0 / gamma, gamma = 7.
/// Linear (Morris, Fox & Zhu 1997, J. Comput. Phys. 136:214-226, Eq. 10):  p = c0^2 (rho - rho0).
/// c0 is a numerical sound speed, chosen >= 10 max|v| so that density varies by about 1 % (Monaghan 1994).
#include <sph/core/types.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace sph {

enum class EquationOfState { tait, linear };

struct WaterParams {
  Real rho0 = 1000.0;          ///< reference density [kg/m^3]
  Real c0 = 0.0;               ///< numerical sound speed [m/s]
  EquationOfState eos = EquationOfState::tait;
  Real gamma = 7.0;            ///< Tait exponent
  Real nu = 0.0;               ///< kinematic viscosity [m^2/s] (Morris 1997 laminar term); 0 switches it off
};

class Water {
 public:
  explicit Water(const WaterParams& p) : p_(p), B_(p.c0 * p.c0 * p.rho0 / p.gamma) {
    if (!(p.rho0 > 0.0)) throw std::invalid_argument("water: rho0 must be > 0");
    if (!(p.c0 > 0.0)) throw std::invalid_argument("water: c0 must be > 0");
    if (!(p.gamma >= 1.0)) throw std::invalid_argument("water: Tait gamma must be >= 1");
    if (!(p.nu >= 0.0)) throw std::invalid_argument("water: nu must be >= 0");
  }

  const WaterParams& params() const { return p_; }
  Real rho0() const { return p_.rho0; }
  Real c0() const { return p_.c0; }
  Real nu() const { return p_.nu; }

  Real pressure(Real rho) const {
    if (p_.eos == EquationOfState::linear) return p_.c0 * p_.c0 * (rho - p_.rho0);
    const Real r = rho / p_.rho0;
    if (p_.gamma == 7.0) {  // the usual exponent: three multiplications instead of pow
      const Real r2 = r * r;
      return B_ * (r2 * r2 * r2 * r - 1.0);
    }
    return B_ * (std::pow(r, p_.gamma) - 1.0);
  }

  /// Inverse of `pressure`: the density at which the EOS gives p.
  Real density(Real p) const {
    if (p_.eos == EquationOfState::linear) return p_.rho0 + p / (p_.c0 * p_.c0);
    return p_.rho0 * std::pow(1.0 + p / B_, 1.0 / p_.gamma);
  }

  /// Local sound speed c = sqrt(dp/drho).
  Real sound_speed(Real rho) const {
    if (p_.eos == EquationOfState::linear) return p_.c0;
    return p_.c0 * std::pow(rho / p_.rho0, 0.5 * (p_.gamma - 1.0));
  }

 private:
  WaterParams p_;
  Real B_;
};

}  // namespace sph
