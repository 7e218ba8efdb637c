#include "case.hpp"
#include "cases.hpp"

#include <stdexcept>

namespace sph::verify {

const std::vector<CaseInfo>& registered_cases() {
  static const std::vector<CaseInfo> cases = {
      {"kernel_consistency",
       "Kernel moments by quadrature and lattice sums, compact support and continuity, for every kernel and dimension",
       make_kernel_consistency},
      {"approximation_convergence",
       "Observed order of SPH interpolation and gradient (plain and Bonet-Lok corrected) in 1-D, 2-D and 3-D",
       make_approximation_convergence},
      {"hydrostatic_column",
       "Water at rest in a tank: pressure against rho g d, with a three-resolution study (observed order, GCI)",
       make_hydrostatic_column},
      {"dam_break", "Collapse of a water column on a dry bed: surge front against Martin & Moyce (1952)",
       make_dam_break},
      {"channel_flow",
       "Start-up of Poiseuille and Couette flow between no-slip plates: velocity profiles against the series "
       "solutions, three resolutions",
       make_channel_flow},
      {"simple_shear",
       "Drucker-Prager layer in simple shear (paper 5.1): G, yield plateau k_c + 3 alpha p0, D-P constants by "
       "regression",
       make_simple_shear},
      {"geostatic_column",
       "Elastic soil column settling under gravity: sigma_v = gamma d, sigma_h = K0 sigma_v, three resolutions",
       make_geostatic_column},
      {"column_collapse",
       "Granular column collapse (paper 5.2): final deposit against the Bui et al. (2008) experiment",
       make_column_collapse},
      {"bearing_capacity_clay",
       "Rigid strip footing pushed into weightless clay (paper 6.1): q_u at s/B = 0.1 against Prandtl (2 + pi) c",
       make_bearing_capacity_clay},
      {"bearing_capacity_sand",
       "Rigid strip footing pushed into sand under gravity (paper 6.1): q_u at s/B = 0.1 against the exact N_gamma",
       make_bearing_capacity_sand},
      {"falling_head",
       "Falling-head permeability test (paper 5.3): soil-water coupling against Darcy's law for three permeabilities",
       make_falling_head},
      {"consolidation",
       "One-dimensional consolidation of a loaded saturated column: pore pressure and settlement against Terzaghi",
       make_consolidation},
      {"sheet_pile_seepage",
       "Seepage under a sheet pile (paper 6.2), skeleton held: discharge and prism gradient against an independent "
       "steady-seepage solution",
       make_sheet_pile_seepage},
  };
  return cases;
}

const CaseInfo& find_case(const std::string& name) {
  for (const auto& c : registered_cases())
    if (c.name == name) return c;
  std::string valid;
  for (const auto& c : registered_cases()) valid += (valid.empty() ? "" : ", ") + c.name;
  throw std::invalid_argument("unknown case '" + name + "'; valid cases: " + valid);
}

}  // namespace sph::verify
