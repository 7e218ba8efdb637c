#pragma once
/// Factories of the verification cases, one per case folder (cases/<name>/<name>.cpp).
#include "case.hpp"

#include <memory>

namespace sph::verify {

std::unique_ptr<Case> make_kernel_consistency();
std::unique_ptr<Case> make_approximation_convergence();
std::unique_ptr<Case> make_hydrostatic_column();
std::unique_ptr<Case> make_dam_break();
std::unique_ptr<Case> make_channel_flow();
std::unique_ptr<Case> make_simple_shear();
std::unique_ptr<Case> make_geostatic_column();
std::unique_ptr<Case> make_column_collapse();
std::unique_ptr<Case> make_bearing_capacity_clay();
std::unique_ptr<Case> make_bearing_capacity_sand();
std::unique_ptr<Case> make_falling_head();
std::unique_ptr<Case> make_consolidation();
std::unique_ptr<Case> make_sheet_pile_seepage();

}  // namespace sph::verify
