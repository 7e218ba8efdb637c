#pragma once
/// The time-stepping engine: particle sets with their roles, one rate evaluation per step, and the
/// kick-drift-kick leapfrog.
///
/// Sets and roles. A Simulation holds any number of fluid sets (weakly compressible water) and boundary
/// sets (fixed walls, structures inside the domain, rigid bodies moving at a prescribed velocity). Every
/// set searches every other set it interacts with: fluid <- fluid, fluid <- boundary, boundary <- fluid.
///
/// One step (staggered leapfrog; velocities live at half steps, positions, densities and stresses at
/// whole steps; Bui et al. 2008, Int. J. Numer. Anal. Meth. Geomech. 32:1537, §4.4):
///  1. neighbour search at x_n;
///  2. boundary particles take pressure and velocity from the fluid around them (Adami, Hu & Adams 2012,
///     J. Comput. Phys. 231:7057-7075, Eqs. 22-28): p_w = (sum_f p_f W_wf + (g - a_w) . sum_f rho_f x_wf W_wf)
///     / sum_f W_wf and rho_w from the equation of state; the velocity seen in viscous terms is 2 v_b - v~
///     (no-slip) or v~ with its normal part mirrored (free-slip), v~ = sum_f v_f W_wf / sum_f W_wf;
///  3. forces at (x_n, rho_n, v_{n-1/2}): momentum, paper Eq. 11 with sigma = -p I and the Monaghan 1992
///     artificial viscosity inside the sum (against boundary particles with the wall-normal relative
///     velocity only), Morris 1997 laminar viscosity, gravity; and the reaction on each
///     boundary set that records it (minus the sum of the pair forces its particles exert on the fluid);
///  4. kick: v_{n+1/2} = v_{n-1/2} + dt a_n;
///  5. continuity (paper Eq. 10) and XSPH (Monaghan 1989, J. Comput. Phys. 82:1) with v_{n+1/2} at x_n:
///     rho_{n+1} = rho_n + dt drho/dt,  x_{n+1} = x_n + dt (v_{n+1/2} + dv_xsph).
/// Coupled soil and water (physics/seepage.hpp): before step 2 the walls mirror the soil's solid fraction and
/// the water takes its porosity n_a from the soil, its pressure from EOS(rho_a / n_a); step 3 adds the Darcy drag
/// (pair by pair, equal and opposite) and the pore-pressure force on the soil.
/// Density (and later stress) is updated with the new velocity, so for the acoustic and elastic modes the
/// scheme is the symplectic (Stormer-Verlet) leapfrog, stable for omega dt < 2. A scheme that evaluates the
/// continuity rate with the old velocity amplifies those modes every step. The state (x, rho, v) alone
/// defines the next step, so a restart from a checkpoint of it continues bit-identically. Reported
/// velocities are v_{n-1/2}.
#include <sph/core/particle_set.hpp>
#include <sph/integrators/time_step.hpp>
#include <sph/kernels/kernel.hpp>
#include <sph/materials/material_point.hpp>
#include <sph/materials/water.hpp>
#include <sph/neighbors/cell_list.hpp>
#include <sph/neighbors/domain.hpp>
#include <sph/neighbors/neighbor_list.hpp>
#include <sph/physics/artificial_stress.hpp>
#include <sph/physics/artificial_viscosity.hpp>
#include <sph/scheme/for_each_pair.hpp>
#include <sph/physics/density_diffusion.hpp>
#include <sph/physics/seepage.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace sph {

enum class WallCondition { no_slip, free_slip };

/// The stress a wall particle shows a soil particle in their pair.
/// - `extrapolated`: the Shepard average of the soil around the wall particle with Adami et al. (2012)'s
///   body-force term (the default; right for a wall that the soil lies against along its whole face).
/// - `mirrored`: the soil particle's own stress, sigma_w = sigma_i in each pair (the mirror/ghost idea of
///   Bui et al. 2008). For a rigid body with corners in a free surface (a footing): its corner particles
///   would otherwise show the stress of the loaded soil beneath to the unloaded soil beside it, and push it.
///   Against a free-slip wall, sigma_w = 2 n (x) n sigma_i - sigma_i: the pair's force 2 n (n . sigma_i . grad W)
///   is then normal to the wall, which carries no shear (see WallVelocity).
enum class WallStress { extrapolated, mirrored };

/// The velocity a wall particle shows a soil particle in the soil's velocity gradient (its strain rate).
/// - `extrapolated`: the no-slip or free-slip velocity made from the Shepard average of the soil around the wall
///   particle (Adami et al. 2012, Eq. 23; the default).
/// - `mirrored`: made from the soil particle's own velocity in each pair: 2 v_wall - v_i (no-slip) or v_i with its
///   normal part relative to the wall reversed (free-slip). With `soil_stress = "mirrored"` as well, a no-slip wall
///   pair then does exactly the work v_wall . f on the soil, as a rigid wall should: the pair's force on i,
///   V_i V_w (sigma_i + sigma_w) . grad W, and the pair's term in i's stress power, V_i sigma_i : V_w (v_w - v_i) (x)
///   grad W, cancel for a wall at rest when sigma_w = sigma_i and v_w = -v_i. With a wall's Shepard-averaged
///   velocity they leave sigma_i : (v_i - v_avg) (x) grad W, which the particle-scale velocity noise can make
///   positive: energy from nowhere, which an associated cohesionless soil (no plastic dissipation) cannot shed
///   (`bearing_capacity_sand`, NOTES.md). A free-slip pair with `soil_stress = "mirrored"` shows the stress
///   2 n (x) n sigma_i - sigma_i, so that its force is normal to the wall and the same cancellation holds (with
///   sigma_w = sigma_i the pair's tangential force would do the work 2 v_t . sigma_i . grad W, v_t the tangential
///   velocity: a shaken elastic block between two such walls blew up).
enum class WallVelocity { extrapolated, mirrored };

/// Raised when the state becomes invalid (NaN/Inf, a particle outside the domain, a time step above a
/// stability limit during the run). The message names the set, particle, field, step and time.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

template <int Dim>
struct FluidSet {
  ParticleSet<Dim> particles;
  Water water;
  Real alpha = 0.0;  ///< artificial viscosity alpha (Monaghan 1992)
  Real beta = 0.0;   ///< artificial viscosity beta
  Real xsph = 0.0;   ///< XSPH epsilon in [0, 1]
  Real delta = 0.0;  ///< density diffusion coefficient (delta-SPH, physics/density_diffusion.hpp); 0 = off
  /// Renormalise the laminar viscosity's Laplacian by its own lattice sum (`viscous_scale` below); off by default.
  bool viscosity_correction = false;
  // Scratch of the current step (not state; refilled every step):
  /// With `viscosity_correction`: c_a = -(1/d) sum_b V_b F_ab r_ab^4 / (r_ab^2 + 0.01 h^2) over the water and the
  /// walls, F = (dW/dr)/r, clamped to >= 1/2. The Morris operator of a quadratic velocity field is c_a times its
  /// Laplacian (c = 1 in the continuum; 0.98 on a square lattice at h/dx = 1.2, cubic spline), so each pair's
  /// viscous term is divided by (c_a + c_b)/2 (by c_a against a wall): still antisymmetric, momentum conserved.
  std::vector<Real> viscous_scale{};
  std::vector<Real> porosity{};    ///< n_a at each particle, 1 outside any coupled soil (physics/seepage.hpp)
  std::vector<Real> drag_scale{};  ///< theta_a / S_a: the drag weight of a soil neighbour is drag_scale V_s W
  std::vector<Vec<Dim>> drag{};    ///< acceleration from the soil's drag [m/s^2]

  /// n_a of particle i: 1 unless a coupled soil has filled `porosity`.
  Real porosity_of(Index i) const { return porosity.empty() ? 1.0 : porosity[static_cast<std::size_t>(i)]; }
  /// c_a of particle i: 1 unless the renormalised viscosity has filled `viscous_scale`.
  Real viscous_scale_of(Index i) const {
    return viscous_scale.empty() ? 1.0 : viscous_scale[static_cast<std::size_t>(i)];
  }
};

/// A solid (soil) set: stress from a constitutive model (Drucker-Prager or linear elastic), updated from
/// the SPH velocity gradient L_ab = dv_a/dx_b = sum_j V_j (v_j - v_i)_a (grad_i W_ij)_b with the half-step
/// velocity (Bui et al. 2008, Eqs. 20-21 and §4). Momentum: paper Eq. 11, sum_j m_j (sigma_i + sigma_j) /
/// (rho_i rho_j) . grad_i W_ij, with the artificial viscosity inside the sum (sound speed sqrt(M/rho0),
/// M = K + 4G/3 the P-wave modulus).
template <int Dim>
struct SoilSet {
  ParticleSet<Dim> particles;
  PointMaterial material;
  Real alpha = 0.0;
  Real beta = 0.0;
  Real xsph = 0.0;
  Real rho0 = 0.0;
  /// Velocity damping dv/dt -= damping v [1/s], for quasi-static settling (dynamic relaxation, e.g. the
  /// geostatic stress state before a load is applied). Zero for dynamic runs.
  Real damping = 0.0;
  /// The strain rate from the kernel-gradient-corrected velocity gradient (Bonet & Lok 1999, Eq. 43):
  /// L_i = [sum_j V_j (v_j - v_i) (x) grad W_ij] M_i^-1 with M_i = sum_j V_j (x_j - x_i) (x) grad W_ij (the soil and
  /// wall neighbours), exact for a linear velocity field also where the support is cut by a free surface, where the
  /// plain sum sees about half the normal strain rate; the density rate is then -rho tr L. A particle with
  /// |det M_i|^(1/Dim) < min_correction_scale keeps the plain sums (a lattice's face, edge and corner give 0.5^(1/Dim),
  /// 0.5^(2/Dim) and 0.5; fewer neighbours, e.g. a detached particle, less): the switch is abrupt there. The
  /// momentum equation is unchanged.
  bool corrected_gradient = false;
  static constexpr Real min_correction_scale = 0.3;
  /// A skeleton held in place (velocity zero, stress and density frozen): the steady-seepage checks with a
  /// rigid skeleton. The forces on it are still evaluated (and the drag it takes is in `drag`).
  bool fixed = false;
  /// Gray et al. (2001) artificial stress against the tensile instability (off unless epsilon > 0).
  ArtificialStress artificial_stress{};
  std::vector<Mat<Dim>> artificial_stress_term{};  ///< R_i of the current step (scratch, not state)
  /// Coupling to the water sets (physics/seepage.hpp): off unless permeability > 0. With it rho0 and the particle
  /// densities are the soil's partial density (1 - n) rho_grain and the stress is the effective stress.
  Seepage seepage{};
  /// Prescribed external acceleration of each particle [m/s^2], added to its momentum equation (a surface load
  /// on a row of particles: q dx / m per particle). Empty = none; otherwise one entry per particle. Set by the
  /// caller (a verification case) between steps; not read from case files and not checkpointed.
  std::vector<Vec<Dim>> external_acceleration{};
  std::vector<Real> pore_pressure{};  ///< p_w interpolated from the water at each particle (scratch) [Pa]
  std::vector<Vec<Dim>> drag{};       ///< acceleration from the water's drag (scratch) [m/s^2]

  /// P-wave speed sqrt((K + 4G/3)/rho0): the CFL and artificial-viscosity sound speed.
  Real sound_speed() const {
    return std::visit(
        [&](const auto& m) { return std::sqrt((m.bulk_modulus() + 4.0 / 3.0 * m.shear_modulus()) / rho0); }, material);
  }
};

template <int Dim>
struct BoundarySet {
  ParticleSet<Dim> particles;  ///< `normal` must point out of the wall into the fluid
  WallCondition condition = WallCondition::no_slip;
  WallStress soil_stress = WallStress::extrapolated;
  WallVelocity soil_velocity = WallVelocity::extrapolated;
  Vec<Dim> velocity = Vec<Dim>::Zero();  ///< prescribed rigid velocity (zero for a fixed wall)
  bool record_force = false;
  /// Water passes through (a screen that holds only the soil, e.g. the porous plate under a permeameter sample).
  bool permeable = false;
  /// A thin structure with water or soil on both faces (a sheet pile): each wall particle extrapolates pressure,
  /// velocity and stress only from the particles on the side its normal points to (Adami et al. 2012 assume one
  /// side per wall particle), so each face carries its own side's values. The particles still interact with
  /// every wall particle, so that one that strays into the structure is pushed back out; a particle within 2h
  /// of the far face (2 dx away behind a two-particle pile at h = 1.2 dx) therefore also reads that face's
  /// values, with a kernel gradient about a tenth of the near face's. The recorded force is over all pairs.
  /// A particle with no water on its own side (a pile's face above that side's water level) extrapolates the
  /// water's pressure and velocity from every side instead, so that it still holds back the water beyond it
  /// (the switch is abrupt: the first water particle on its own side takes over). The soil's stress and the
  /// mixture's solid fraction have no such fallback.
  bool one_sided = false;
  Vec<Dim> force = Vec<Dim>::Zero();  ///< force the fluid exerts on the set [N per unit length in 2-D]
  /// With record_force: for each soil set, the force each of its particles exerted on this set in the last step
  /// computed (the same pairs as `force`, summed per soil particle), so that a case can tell where the reaction
  /// comes from (e.g. a sunk footing's base from its sides).
  std::vector<std::vector<Vec<Dim>>> soil_reaction;
  /// Soil particles bonded to the set (Simulation::bond), for each soil set: a perfectly rough contact.
  std::vector<std::vector<Index>> bonded;
  // Scratch of the current step: the soil beside the wall as the wall particles mirror it.
  std::vector<Vec<Dim>> soil_vbc;    ///< velocity shown to the soil (no-slip or free-slip extrapolation)
  std::vector<Real> solid_fraction;  ///< phi_w of a coupled soil (physics/seepage.hpp)
  std::vector<Real> soil_presence;   ///< pi_w
};

struct TimeControl {
  Real dt = 0.0;  ///< fixed step, or the first/maximum step when adaptive
  bool adaptive = false;
  TimeStepFactors factors;
  /// Small-deformation (geometrically linear) kinematics: no particle moves and the densities keep their initial
  /// values, while velocities, stresses and strains evolve as usual. A body's collapse load is then that of its
  /// undeformed geometry, the quantity of the limit theorems and of the exact bearing-capacity factors. A moving
  /// boundary's velocity still acts on its neighbours (through the wall's velocity), but it does not move either;
  /// its "settlement" is its velocity times the time. Gravity does work on the moving particles that the
  /// gravitational energy (computed from positions) does not see. Case file: [time] kinematics =
  /// "small_deformation" (default "large_deformation").
  bool small_deformation = false;
};

template <int Dim>
class Simulation {
 public:
  Simulation(const Domain<Dim>& domain, Kernel<Dim> kernel, const Vec<Dim>& gravity, const TimeControl& time);

  /// Switch small-deformation kinematics (TimeControl::small_deformation) on or off, e.g. per run of a case.
  void set_small_deformation(bool on) { time_control_.small_deformation = on; }
  bool small_deformation() const { return time_control_.small_deformation; }
  /// How many times the neighbour lists have been built: at every step (and, for a coupled scene, in initialise()
  /// and saturate_pores()), except under small deformation, where a build that finds no particle moved since the
  /// last one keeps the lists.
  std::int64_t neighbor_builds() const { return neighbor_builds_; }

  Index add_fluid(FluidSet<Dim> set);
  Index add_boundary(BoundarySet<Dim> set);
  Index add_soil(SoilSet<Dim> set);

  /// Validate the set-up and check the time step against the limits; throws std::invalid_argument with
  /// the limit if a fixed dt is too large.
  void initialise();
  /// Scale the mass and density of every water particle by the porosity n_a at its position (physics/
  /// seepage.hpp), so that water placed on the lattice inside a coupled soil is pore water of apparent density
  /// n rho_w. Call once while setting up, after all sets are added and before `initialise()`.
  void saturate_pores();
  /// True when a fluid set and a soil set with seepage are coupled.
  bool coupled() const { return coupled_; }
  /// Bond particles of soil set `soil` to boundary set `boundary`: a perfectly rough contact, with no relative
  /// motion at the interface (the soil under a rough footing's base, which the exact rough-footing solutions
  /// assume moves with the footing). From the next step on, after each kick the bonded particles take the set's
  /// velocity (and no XSPH correction), so that they move with it; their stresses still evolve from their velocity
  /// gradient. Each one's force on the set is m_i (v_kicked - v_set) / dt, the impulse that takes it to the set's
  /// velocity: once it moves with the set, m_i a_i, a_i the acceleration the step gave it (the SPH sums, gravity,
  /// any external load and damping). With `record_force` it is added to `force` and to the particle's
  /// `soil_reaction`. The set bears its bonded particles' weight, so that a body resting on the soil records no
  /// force and a pushed one records what the soil around the bonded particles resists with (its bearing pressure,
  /// not the weight of the particles it carries). The bonded particles are replaced by each call (an empty list
  /// releases them); a soil set held `fixed` keeps its bonded particles in place. Bonds are set by the caller, not
  /// read from case files, and not checkpointed. Throws std::invalid_argument for a set or particle index out of
  /// range, a particle listed twice or bonded to another set, or a fixed soil set.
  void bond(std::size_t boundary, std::size_t soil, std::vector<Index> particles);
  /// Advance one step. Throws SimulationError if the new state is invalid; `restore_last_good()` then
  /// puts back the state before that step, so that the caller can checkpoint it.
  void step();
  void restore_last_good();

  /// Replace the case file's fixed (or first) time step; call before `initialise()`, which checks it against the
  /// stability limits.
  void set_time_step(Real dt);  // throws std::invalid_argument if dt <= 0, std::logic_error once initialised

  /// The smallest stability limit for the current state.
  TimeStepLimit stable_dt() const;

  Real time() const { return time_; }
  std::int64_t step_count() const { return step_; }
  Real dt() const { return dt_; }
  const Domain<Dim>& domain() const { return domain_; }
  const Kernel<Dim>& kernel() const { return kernel_; }
  Real h() const { return h_; }
  const Vec<Dim>& gravity() const { return gravity_; }
  /// Replace the body force per unit mass (a case that runs one scene under different loads); the time-step
  /// limits read it at every step.
  void set_gravity(const Vec<Dim>& g) { gravity_ = g; }

  std::vector<FluidSet<Dim>>& fluids() { return fluids_; }
  const std::vector<FluidSet<Dim>>& fluids() const { return fluids_; }
  std::vector<SoilSet<Dim>>& soils() { return soils_; }
  const std::vector<SoilSet<Dim>>& soils() const { return soils_; }
  std::vector<BoundarySet<Dim>>& boundaries() { return boundaries_; }
  const std::vector<BoundarySet<Dim>>& boundaries() const { return boundaries_; }

  /// Restore time, step and dt (the particle fields are restored by the caller, e.g. from a checkpoint).
  void restore_clock(Real time, std::int64_t step, Real dt) {
    time_ = time;
    step_ = step;
    dt_ = dt;
    initialised_ = true;
  }

  /// Energies of the moving sets per unit depth in 2-D [J/m] (J in 3-D), for energy budgets: with no work done
  /// by moving walls and no viscous or plastic dissipation their sum is constant, and every dissipation lowers it.
  /// Kinetic: sum of m v^2 / 2 over fluids and soils.
  Real kinetic_energy() const;
  /// Strain energy of the soil sets' stress, sum of V sigma : C^-1 : sigma / 2 with V = m / rho and C the set's
  /// isotropic elasticity (K, G): (tr sigma)^2 / (18 K) + s : s / (4 G) per unit volume. Plane strain: the 3 x 3
  /// stress with its sigma_zz is the whole stress, since eps_zz = 0. An initial (geostatic) stress counts too.
  Real elastic_energy() const;
  /// Gravitational potential energy of fluids and soils, -sum of m g . x (zero at the origin).
  Real potential_energy() const;
  Real max_speed() const;
  /// Which particle is the fastest, where, and how fast (for error messages).
  std::string fastest_particle() const;

 private:
  void boundary_from_fluid();
  void fluid_viscous_scale();
  void fluid_forces();
  void boundary_forces();
  void fluid_continuity();
  void boundary_from_soil();
  bool has_coupling() const;  ///< a fluid set and a soil set with seepage are both present
  void porosity_from_soil();
  void fluid_pressure();
  void soil_pore_pressure();
  template <class K>
  Vec<Dim> pore_water_force(std::size_t a, Index i, const K& W);
  void soil_forces();
  void soil_rates();
  void hold_bonded();
  void validate_state() const;
  void build_neighbors();
  bool listed_positions_current() const;  ///< small deformation: nothing has moved since the last build

  Domain<Dim> domain_;
  Kernel<Dim> kernel_;
  Real h_;
  Vec<Dim> gravity_;
  TimeControl time_control_;
  Real time_ = 0.0;
  Real dt_ = 0.0;
  std::int64_t step_ = 0;
  bool initialised_ = false;
  bool coupled_ = false;

  std::vector<FluidSet<Dim>> fluids_;
  std::vector<BoundarySet<Dim>> boundaries_;
  std::vector<SoilSet<Dim>> soils_;
  /// The state before the current step, what `restore_last_good` puts back: the fields a step changes and the
  /// next step starts from (for boundary sets also what they showed the fluid and the recorded force). Rates and
  /// scratch are not state: every step recomputes them.
  struct SetBackup {
    std::vector<Vec<Dim>> x, v, vbc;
    std::vector<Real> rho, pressure, plastic_strain;
    std::vector<Tensor3> stress;
    Vec<Dim> force = Vec<Dim>::Zero();
  };
  struct Backup {
    std::vector<SetBackup> fluids, soils, boundaries;
    Real time = 0.0, dt = 0.0;
    std::int64_t step = 0;
  } backup_;
  void save_backup();
  void transfer_backup(bool save);  ///< the kept fields into the backup (save) or back

  std::vector<std::vector<Real>> soil_volume_;  ///< m / rho of each soil particle (scratch of soil_rates)
  /// The threads' ranges of each soil set in soil_forces and soil_rates (AdaptiveSplit: the cost per particle varies
  /// along a set); not state: the results do not depend on them.
  std::vector<AdaptiveSplit> soil_force_split_, soil_rate_split_;
  // Cell lists of each set, rebinned at every build.
  std::vector<CellList<Dim>> fluid_cells_, soil_cells_, boundary_cells_;
  // Under small-deformation kinematics no particle moves, so the lists are built once: every set's positions at
  // the last build (fluids, soils, boundaries in order) and whether it was coupled. A build that finds the set
  // sizes, the positions (compared with ==) and the coupling unchanged returns at once. What else the lists
  // depend on (the boundaries' normals, `permeable` and `one_sided`, the domain, the kernel) is taken as fixed
  // after initialise(). Large-deformation runs keep this empty and rebuild at every step.
  std::vector<Vec<Dim>> listed_positions_;
  std::vector<Index> listed_sizes_;
  bool listed_coupled_ = false;
  std::int64_t neighbor_builds_ = 0;
  // Neighbour lists, rebuilt at every build: fluid f <- fluid s, fluid f <- boundary b, boundary b <- fluid f.
  std::vector<std::vector<NeighborList>> ff_, fb_, bf_;
  // soil s <- soil, soil <- boundary, boundary <- soil.
  std::vector<std::vector<NeighborList>> ss_, sb_, bs_;
  // fluid <- soil and soil <- fluid (built only when coupled).
  std::vector<std::vector<NeighborList>> fs_, sf_;
  // The rows of bf_ and bs_ that a one-sided boundary's particles extrapolate from (built only for those sets;
  // the forces use the whole lists). `facing_fluid(b, s)` and `facing_soil(b, s)` pick the list to extrapolate from;
  // a one-sided particle whose facing water row is empty extrapolates the water from bf_ (boundary_from_fluid).
  std::vector<std::vector<NeighborList>> bf_facing_, bs_facing_;
  const NeighborList& facing_fluid(std::size_t b, std::size_t s) const {
    return boundaries_[b].one_sided ? bf_facing_[b][s] : bf_[b][s];
  }
  const NeighborList& facing_soil(std::size_t b, std::size_t s) const {
    return boundaries_[b].one_sided ? bs_facing_[b][s] : bs_[b][s];
  }
};

}  // namespace sph
