#pragma once
/// Explicit time-step limits of weakly compressible SPH.
///
///   CFL:        dt <= C_cfl h / (c0 + max|v|)            (Monaghan 1992, Annu. Rev. Astron. Astrophys. 30:543, §10;
///                                                         Morris et al. 1997, J. Comput. Phys. 136:214, Eq. 21)
///   viscous:    dt <= C_visc h^2 / nu,   C_visc = 0.125  (Morris et al. 1997, Eq. 22)
///   body force: dt <= C_force sqrt(h / |g|), C_force = 0.25 (Monaghan 1992; Morris et al. 1997, Eq. 23)
/// A fixed time step above any limit is refused with the limit in the message; the adaptive option takes
/// the smallest limit.
#include <sph/core/types.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace sph {

struct TimeStepLimit {
  Real dt = std::numeric_limits<Real>::infinity();
  std::string name = "none";     ///< which limit is the smallest
  std::string detail;            ///< the numbers that give it
};

struct TimeStepFactors {
  Real cfl = 0.25;
  Real viscous = 0.125;
  Real body_force = 0.25;
};

inline void tighten(TimeStepLimit& lim, Real dt, const std::string& name, const std::string& detail) {
  if (dt < lim.dt) {
    lim.dt = dt;
    lim.name = name;
    lim.detail = detail;
  }
}

}  // namespace sph
