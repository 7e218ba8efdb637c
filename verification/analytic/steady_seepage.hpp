#pragma once
/// Steady confined seepage under a sheet pile: Laplace's equation for the total head, solved by cell-centred
/// finite volumes on a regular grid (Eigen's sparse Cholesky), independent of the SPH solver. It is the
/// reference of the sheet-pile case; its own check is Harr's closed form for a thin pile (harr_thin_pile).
///
/// Geometry (x along the layer, y up from the impermeable base): a soil layer [0, length] x [0, thickness]
/// with impermeable base and sides; an impermeable pile [pile_x - width/2, pile_x + width/2] reaching from the
/// surface down to depth `embedment`; total head `head` on the upstream surface (x < pile) and 0 on the
/// downstream surface (x > pile). A pile of zero width is a barrier on the grid line x = pile_x.
#include <sph/core/types.hpp>

#include <vector>

namespace sph::verify::analytic {

struct SheetPileSection {
  Real length = 0.0;        ///< layer length [m]
  Real thickness = 0.0;     ///< layer thickness T [m]
  Real pile_x = 0.0;        ///< pile centre [m]
  Real pile_width = 0.0;    ///< pile thickness [m]; 0 = a thin barrier
  Real embedment = 0.0;     ///< D, depth of the pile tip below the soil surface [m]
  Real head = 0.0;          ///< head difference h between the upstream and downstream surfaces [m]
  Real permeability = 1.0;  ///< k [m/s]
};

struct SteadySeepage {
  Real spacing = 0.0;
  int nx = 0, ny = 0;
  std::vector<Real>
      head;  ///< cell-centred total head, index j * nx + i (cell centre ((i + 1/2) dx, (j + 1/2) dx)); NaN in the pile
  Real discharge = 0.0;       ///< per unit width through the downstream surface [m^2/s]
  Real inflow = 0.0;          ///< per unit width through the upstream surface (equals `discharge` to solver round-off)
  Real exit_gradient = 0.0;   ///< upward gradient -dh/dy at the downstream surface beside the pile (its largest value)
  Real prism_gradient = 0.0;  ///< Terzaghi's prism (depth D, width D/2 beside the pile): mean head on its base / D
  std::vector<Real> surface_x, surface_gradient;  ///< -dh/dy along the downstream surface, at the cell centres
};

/// Solve on a grid of spacing `dx`. The layer's length and thickness, the pile's faces and its embedment must
/// be whole multiples of dx, and D/2 too (the prism's width); otherwise std::invalid_argument names the value.
SteadySeepage solve_sheet_pile(const SheetPileSection& section, Real dx);

struct HarrThinPile {
  Real exit_gradient = 0.0;  ///< at the downstream surface beside the pile
  Real discharge = 0.0;      ///< per unit width [m^2/s]
};

/// Harr (1962), Groundwater and Seepage, §4: a thin sheet pile driven to depth D into a layer of thickness T,
/// infinitely long, head difference h: lambda = sin(pi D / 2T), i_exit = pi h / (4 T lambda K(lambda)),
/// Q = k h K(lambda') / (2 K(lambda)), lambda' = sqrt(1 - lambda^2), K the complete elliptic integral of the
/// first kind (modulus form, GSL).
HarrThinPile harr_thin_pile(Real thickness, Real embedment, Real head, Real permeability);

}  // namespace sph::verify::analytic
