#pragma once
/// Building a Simulation from a case file: domain, kernel, gravity, time control, fluid blocks and
/// boundary walls. Every parameter comes from the file; errors name the file, key and value.
///
/// Schema (2-D shown; 3-D boxes have 6 numbers [x0, y0, z0, x1, y1, z1]):
///   dimension = 2
///   [kernel]   name = "cubic_spline", h_over_dx = 1.2
///   [domain]   lo = [x, y], hi = [x, y], periodic = [false, false]
///   gravity = [0.0, -9.81]
///   [time]     dt = 1e-4, adaptive = false, end = 1.0, cfl = 0.25, viscous = 0.125, body_force = 0.25
///   [output]   snapshot_every = 0.05, checkpoint_every = 0.5, series_every = 0.005
///   [[fluid]]  name, rho0, c0, eos = "tait"|"linear", nu, alpha, beta, xsph,
///              delta (optional, 0: density diffusion, physics/density_diffusion.hpp),
///              viscosity_correction (optional, false: the laminar term's Laplacian renormalised by its lattice
///              sum, FluidSet in scheme/simulation.hpp),
///              hydrostatic_level (optional: initial density in hydrostatic balance below this level)
///     [[fluid.block]] box = [x0, y0, x1, y1]
///   [[soil]]   name, rho0, alpha, beta, xsph, damping (1/s, 0 for dynamics),
///              initial_stress = [sxx, syy, szz] (Pa, tension positive), fixed = false (optional: skeleton held),
///              velocity_gradient = "plain"|"corrected" (optional: Bonet-Lok kernel-gradient correction of the
///              strain rate, exact for a linear field at free surfaces; SoilSet::corrected_gradient)
///     [soil.material] model = "drucker_prager"|"linear_elastic", E, nu, phi, c, psi, fit (see material_point.hpp)
///     [soil.artificial_stress] epsilon = 0.3, n = 4 (optional; Gray et al. 2001, physics/artificial_stress.hpp)
///     [soil.seepage] porosity = 0.4, permeability = 0.01 (m/s), drag = "explicit"|"semi_implicit" (optional;
///                    physics/seepage.hpp) (optional table: couples the soil to every fluid set,
///                    physics/seepage.hpp; rho0 is then the partial density (1 - n) rho_grain = rho_sat - n rho_w,
///                    and fluid blocks placed inside the soil become pore water of mass n rho dx^d)
///     [[soil.block]] box = [x0, y0, x1, y1]
///   [[boundary]] name, condition = "no_slip"|"free_slip", velocity = [vx, vy], record_force = false,
///                permeable = false (optional: water passes through; the boundary holds only the soil),
///                soil_stress = "extrapolated"|"mirrored" (optional), soil_velocity = "extrapolated"|"mirrored"
///                (optional; WallStress and WallVelocity in sph/scheme/simulation.hpp), one_sided = false (optional:
///                each wall particle extrapolates only from the side its normal faces; for thin structures such as a
///                sheet pile with water on both faces)
///     [[boundary.wall]] box = [x0, y0, x1, y1], pad = [l0, b0, r0, t0] (layers of dx added on each side),
///                       normal = [nx, ny] (into the fluid)
/// The particle spacing `dx` is an argument: cases read it from their tier table (`[tiers.quick]`,
/// `[tiers.full]`) and refinement studies build the same scene at several spacings.
/// Particles fill a box on the lattice x0 + (i + 1/2) dx, so a box of side L holds L/dx particles per axis.
#include <sph/io/case_file.hpp>
#include <sph/scheme/simulation.hpp>

#include <memory>
#include <optional>
#include <string>

namespace sph::io {

struct OutputSettings {
  Real end_time = 0.0;
  Real snapshot_every = 0.0;    ///< 0: no snapshots
  Real checkpoint_every = 0.0;  ///< 0: no periodic checkpoints
  Real series_every = 0.0;      ///< interval of the CSV time series (0: every step)
};

template <int Dim>
struct Scene {
  std::unique_ptr<Simulation<Dim>> sim;
  OutputSettings output;
  Real dx = 0.0;
};

/// Read the dimension of a case file (key `dimension`, 2 or 3).
int scene_dimension(const Config& config);

/// A kernel in place of the case file's [kernel] table, whose keys are still read and checked: for a case that
/// reports a kernel study beside the results of the case file's own kernel.
struct KernelChoice {
  std::string name;      ///< "cubic_spline" or "wendland_c2"
  Real h_over_dx = 0.0;  ///< in [1, 3], as the table's key
};

/// Build the scene at particle spacing dx (with `kernel`, that kernel instead of the case file's).
template <int Dim>
Scene<Dim> build_scene(const Config& config, Real dx, const std::optional<KernelChoice>& kernel = std::nullopt);

/// Lattice points x0 + (i + 1/2) dx filling box [lo, hi] (inclusive within dx/1000).
template <int Dim>
std::vector<Vec<Dim>> fill_box(const Vec<Dim>& lo, const Vec<Dim>& hi, Real dx);

}  // namespace sph::io
