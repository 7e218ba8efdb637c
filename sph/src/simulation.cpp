#include <sph/materials/invariants.hpp>
#include <sph/neighbors/cell_list.hpp>
#include <sph/scheme/for_each_pair.hpp>
#include <sph/scheme/simulation.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

namespace sph {

template <int Dim>
Simulation<Dim>::Simulation(const Domain<Dim>& domain, Kernel<Dim> kernel, const Vec<Dim>& gravity,
                            const TimeControl& time)
    : domain_(domain),
      kernel_(std::move(kernel)),
      h_(std::visit([](const auto& k) { return k.h(); }, kernel_)),
      gravity_(gravity),
      time_control_(time),
      dt_(time.dt) {
  if (!(time.dt > 0.0)) throw std::invalid_argument(fmt::format("time step must be > 0, got {}", time.dt));
}

template <int Dim>
Index Simulation<Dim>::add_fluid(FluidSet<Dim> set) {
  fluids_.push_back(std::move(set));
  return static_cast<Index>(fluids_.size()) - 1;
}

template <int Dim>
Index Simulation<Dim>::add_boundary(BoundarySet<Dim> set) {
  for (auto& v : set.particles.v) v = set.velocity;
  boundaries_.push_back(std::move(set));
  return static_cast<Index>(boundaries_.size()) - 1;
}

template <int Dim>
Index Simulation<Dim>::add_soil(SoilSet<Dim> set) {
  soils_.push_back(std::move(set));
  return static_cast<Index>(soils_.size()) - 1;
}

template <int Dim>
Real Simulation<Dim>::elastic_energy() const {
  Real e = 0.0;
  for (const auto& f : soils_) {
    const auto& p = f.particles;
    const auto [K, G] = std::visit(
        [](const auto& m) {
          return std::pair{m.bulk_modulus(), m.shear_modulus()};
        },
        f.material);
    for (Index i = 0; i < p.size(); ++i) {
      const Real tr = p.stress[i].trace();
      const Tensor3 s = deviator(p.stress[i]);
      e += p.mass[i] / p.rho[i] * (tr * tr / (18.0 * K) + double_dot(s, s) / (4.0 * G));
    }
  }
  return e;
}

template <int Dim>
Real Simulation<Dim>::potential_energy() const {
  Real e = 0.0;
  auto add = [&](const ParticleSet<Dim>& p) {
    for (Index i = 0; i < p.size(); ++i) e -= p.mass[i] * gravity_.dot(p.x[i]);
  };
  for (const auto& f : fluids_) add(f.particles);
  for (const auto& f : soils_) add(f.particles);
  return e;
}

template <int Dim>
Real Simulation<Dim>::max_speed() const {
  Real vmax = 0.0;
  auto fastest = [](const auto& p) { return max_over_particles(p.size(), [&](Index i) { return p.v[i].norm(); }); };
  for (const auto& f : fluids_) vmax = std::max(vmax, fastest(f.particles));
  for (const auto& f : soils_) vmax = std::max(vmax, fastest(f.particles));
  return vmax;
}

template <int Dim>
std::string Simulation<Dim>::fastest_particle() const {
  Real best = -1.0;
  std::string where = "no particles";
  auto scan = [&](const auto& p) {
    for (Index i = 0; i < p.size(); ++i)
      if (const Real v = p.v[i].norm(); v > best) {
        best = v;
        where = fmt::format("the fastest particle is {} (id {}) of set '{}' at ({}), |v| = {} m/s", i, p.id[i],
                            p.name(), fmt::join(p.x[i].data(), p.x[i].data() + Dim, ", "), v);
      }
  };
  for (const auto& f : fluids_) scan(f.particles);
  for (const auto& f : soils_) scan(f.particles);
  return where;
}

template <int Dim>
Real Simulation<Dim>::kinetic_energy() const {
  Real e = 0.0;
  for (const auto& f : fluids_)
    for (Index i = 0; i < f.particles.size(); ++i) e += 0.5 * f.particles.mass[i] * f.particles.v[i].squaredNorm();
  for (const auto& f : soils_)
    for (Index i = 0; i < f.particles.size(); ++i) e += 0.5 * f.particles.mass[i] * f.particles.v[i].squaredNorm();
  return e;
}

template <int Dim>
TimeStepLimit Simulation<Dim>::stable_dt() const {
  TimeStepLimit lim;
  const auto& fac = time_control_.factors;
  const Real vmax = max_speed();
  for (const auto& f : fluids_) {
    const Real c0 = f.water.c0();
    tighten(lim, fac.cfl * h_ / (c0 + vmax), "CFL",
            fmt::format(
                "{} * h / (c0 + max|v|) with h = {} m, c0 = {} m/s of '{}', max|v| = {} m/s (all fluid and soil sets)",
                fac.cfl, h_, c0, f.particles.name(), vmax));
    if (f.water.nu() > 0.0) {
      // A renormalised viscosity acts as nu / c: the smallest c of the last step (none before the first step).
      const Real c_min =
          f.viscous_scale.empty() ? 1.0 : *std::min_element(f.viscous_scale.begin(), f.viscous_scale.end());
      const Real nu = f.water.nu() / c_min;
      tighten(lim, fac.viscous * h_ * h_ / nu, "viscous",
              fmt::format("{} * h^2 / nu with h = {} m, nu = {} m^2/s ({}{})", fac.viscous, h_, nu, f.particles.name(),
                          c_min < 1.0 ? fmt::format(", renormalised by c = {:.4g}", c_min) : ""));
    }
  }
  for (const auto& f : soils_) {
    if (f.fixed) continue;  // a held skeleton's stress is frozen: no wave crosses it
    const Real c = f.sound_speed();
    tighten(lim, fac.cfl * h_ / (c + vmax), "CFL",
            fmt::format("{} * h / (c + max|v|) with h = {} m, c = sqrt((K + 4G/3)/rho0) = {} m/s of '{}', max|v| = {} "
                        "m/s (all fluid and soil sets)",
                        fac.cfl, h_, c, f.particles.name(), vmax));
  }
  const Real g = gravity_.norm();
  if (!fluids_.empty())
    for (const auto& f : soils_) {
      if (!f.seepage.enabled()) continue;
      const Real n = f.seepage.porosity, rho_w = fluids_.front().water.rho0();
      const Real mu = n * rho_w / f.rho0;  // water-to-soil mass ratio of the mixture
      if (!f.seepage.semi_implicit) {
        // A held skeleton does not take the reaction: the water alone relaxes, at n g / k.
        const Real rate = f.seepage.drag_rate(n, g) * (f.fixed ? 1.0 : 1.0 + mu);
        tighten(lim, 2.0 / rate, "drag",
                f.fixed ? fmt::format("2 / (n g / k) with n = {}, k = {} m/s, the skeleton held ({})", n,
                                      f.seepage.permeability, f.particles.name())
                        : fmt::format("2 / ((n g / k)(1 + n rho_w / rho_s)) with n = {}, k = {} m/s, rho_w = {}, "
                                      "rho_s = {} ({})",
                                      n, f.seepage.permeability, rho_w, f.rho0, f.particles.name()));
      } else if (mu > 1.0 && !f.fixed)
        tighten(lim, 2.0 / (f.seepage.drag_rate(n, g) * (mu - 1.0)), "semi-implicit drag",
                fmt::format("2 / ((n g / k)(n rho_w / rho_s - 1)) with n = {}, k = {} m/s, rho_w = {}, rho_s = {} ({})",
                            n, f.seepage.permeability, rho_w, f.rho0, f.particles.name()));
    }
  if (g > 0.0)
    tighten(lim, fac.body_force * std::sqrt(h_ / g), "body force",
            fmt::format("{} * sqrt(h / |g|) with h = {} m, |g| = {} m/s^2", fac.body_force, h_, g));
  for (const auto& f : soils_) {  // a prescribed load is a body force too, |g + a_ext| <= |g| + |a_ext|
    Real a = 0.0;
    for (const auto& e : f.external_acceleration) a = std::max(a, e.norm());
    if (a > 0.0)
      tighten(lim, fac.body_force * std::sqrt(h_ / (g + a)), "body force",
              fmt::format("{} * sqrt(h / (|g| + max|a_ext|)) with h = {} m, |g| = {} m/s^2, max|a_ext| = {} m/s^2 "
                          "(the external acceleration of '{}')",
                          fac.body_force, h_, g, a, f.particles.name()));
  }
  return lim;
}

template <int Dim>
void Simulation<Dim>::initialise() {
  if (fluids_.empty() && soils_.empty()) throw std::invalid_argument("simulation has no fluid or soil set");
  auto inside = [&](const ParticleSet<Dim>& p) {
    for (Index i = 0; i < p.size(); ++i)
      if (!domain_.contains(p.x[i]))
        throw std::invalid_argument(fmt::format("particle {} of set '{}' at ({}) starts outside the domain", i,
                                                p.name(), fmt::join(p.x[i].data(), p.x[i].data() + Dim, ", ")));
  };
  for (const auto& f : fluids_) inside(f.particles);
  for (const auto& f : soils_) inside(f.particles);
  coupled_ = has_coupling();
  if (coupled_ && !(gravity_.norm() > 0.0))
    throw std::invalid_argument(
        "a soil with seepage needs gravity: the permeability k is defined through the unit weight of water rho_w g");
  const auto lim = stable_dt();
  if (time_control_.adaptive)
    dt_ = std::min(time_control_.dt, lim.dt);
  else if (dt_ > lim.dt)
    throw std::invalid_argument(
        fmt::format("time step dt = {} s exceeds the {} limit {:.6g} s = {}", dt_, lim.name, lim.dt, lim.detail));
  if (coupled_) {
    build_neighbors();
    boundary_from_soil();
    porosity_from_soil();
  }
  for (auto& b : boundaries_) {  // the recorded force is zero until the first step computes it
    b.soil_reaction.clear();
    if (b.record_force)
      for (const auto& f : soils_)
        b.soil_reaction.emplace_back(static_cast<std::size_t>(f.particles.size()), Vec<Dim>::Zero());
  }
  fluid_pressure();
  validate_state();
  initialised_ = true;
}

template <int Dim>
void Simulation<Dim>::set_time_step(Real dt) {
  if (!(dt > 0.0)) throw std::invalid_argument(fmt::format("time step must be > 0, got {}", dt));
  if (initialised_) throw std::logic_error("Simulation::set_time_step called after initialise()");
  time_control_.dt = dt;
  dt_ = dt;
}

template <int Dim>
bool Simulation<Dim>::has_coupling() const {
  if (fluids_.empty()) return false;
  return std::any_of(soils_.begin(), soils_.end(), [](const auto& f) { return f.seepage.enabled(); });
}

template <int Dim>
void Simulation<Dim>::saturate_pores() {
  coupled_ = has_coupling();
  if (!coupled_) return;
  build_neighbors();
  boundary_from_soil();
  porosity_from_soil();
  for (auto& f : fluids_) {
    auto& p = f.particles;
    for (Index i = 0; i < p.size(); ++i) {
      p.mass[i] *= f.porosity[static_cast<std::size_t>(i)];
      p.rho[i] *= f.porosity[static_cast<std::size_t>(i)];
    }
  }
}

template <int Dim>
void Simulation<Dim>::fluid_pressure() {
  for (auto& f : fluids_) {
    auto& p = f.particles;
    if (f.porosity.empty())
      for_each_particle(p.size(), [&](Index i) { p.pressure[i] = f.water.pressure(p.rho[i]); });
    else
      for_each_particle(p.size(), [&](Index i) { p.pressure[i] = f.water.pressure(p.rho[i] / f.porosity_of(i)); });
  }
}

namespace {

/// Removes the pairs (i, j) of a neighbour list for which keep(i, j) is false; rows keep their order.
template <class Keep>
void keep_pairs(NeighborList& nl, Keep&& keep) {
  auto& offsets = nl.mutable_offsets();
  auto& ids = nl.mutable_ids();
  Index out = 0;
  for (std::size_t i = 0; i + 1 < offsets.size(); ++i) {
    const Index begin = offsets[i], end = offsets[i + 1];
    offsets[i] = out;
    for (Index k = begin; k < end; ++k)
      if (keep(static_cast<Index>(i), ids[static_cast<std::size_t>(k)]))
        ids[static_cast<std::size_t>(out++)] = ids[static_cast<std::size_t>(k)];
  }
  if (!offsets.empty()) offsets.back() = out;
  ids.resize(static_cast<std::size_t>(out));
}

}  // namespace

template <int Dim>
bool Simulation<Dim>::listed_positions_current() const {
  if (listed_sizes_.empty() || listed_coupled_ != coupled_) return false;
  std::size_t set = 0, at = 0;  // the next recorded set, and where its positions start
  auto unchanged = [&](const auto& sets) {
    return std::all_of(sets.begin(), sets.end(), [&](const auto& f) {
      const auto& x = f.particles.x;
      if (set >= listed_sizes_.size() || listed_sizes_[set++] != f.particles.size()) return false;
      const auto first = listed_positions_.begin() + static_cast<std::ptrdiff_t>(at);
      at += x.size();
      return std::equal(x.begin(), x.end(), first);
    });
  };
  return unchanged(fluids_) && unchanged(soils_) && unchanged(boundaries_) && set == listed_sizes_.size();
}

template <int Dim>
void Simulation<Dim>::build_neighbors() {
  if (time_control_.small_deformation && listed_positions_current()) return;
  ++neighbor_builds_;
  listed_positions_.clear();
  listed_sizes_.clear();
  if (time_control_.small_deformation) {
    auto record = [&](const auto& sets) {
      for (const auto& f : sets) {
        listed_sizes_.push_back(f.particles.size());
        listed_positions_.insert(listed_positions_.end(), f.particles.x.begin(), f.particles.x.end());
      }
    };
    record(fluids_);
    record(soils_);
    record(boundaries_);
    listed_coupled_ = coupled_;
  }
  const Real radius = support_radius(kernel_);
  // The cell lists and neighbour lists are members: rebinning and refilling them reuses their storage.
  auto bin = [&](const auto& sets, std::vector<CellList<Dim>>& cells) {
    if (cells.size() != sets.size()) {
      cells.clear();
      for (const auto& set : sets) cells.emplace_back(domain_, radius, set.particles.x);
    } else
      for (std::size_t s = 0; s < sets.size(); ++s) cells[s].rebin(sets[s].particles.x);
  };
  // lists[a][s]: neighbours in source set s of every particle of destination set a; a pair of sets for which
  // `skip(a, s)` holds gets empty rows.
  auto lists = [](const auto& dest, const std::vector<CellList<Dim>>& source_cells,
                  std::vector<std::vector<NeighborList>>& out, auto&& skip) {
    out.resize(dest.size());
    for (std::size_t a = 0; a < dest.size(); ++a) {
      out[a].resize(source_cells.size());
      for (std::size_t s = 0; s < source_cells.size(); ++s) {
        if (skip(a, s)) {
          out[a][s].mutable_offsets().assign(static_cast<std::size_t>(dest[a].particles.size()) + 1, 0);
          out[a][s].mutable_ids().clear();
        } else
          source_cells[s].build_neighbors(dest[a].particles.x, out[a][s]);
      }
    }
  };
  const auto none = [](std::size_t, std::size_t) { return false; };
  bin(fluids_, fluid_cells_);
  bin(soils_, soil_cells_);
  bin(boundaries_, boundary_cells_);
  // Water does not see a permeable boundary, nor a permeable boundary the water.
  lists(fluids_, fluid_cells_, ff_, none);
  lists(fluids_, boundary_cells_, fb_, [&](std::size_t, std::size_t b) { return boundaries_[b].permeable; });
  lists(boundaries_, fluid_cells_, bf_, [&](std::size_t b, std::size_t) { return boundaries_[b].permeable; });
  lists(soils_, soil_cells_, ss_, none);
  lists(soils_, boundary_cells_, sb_, none);
  lists(boundaries_, soil_cells_, bs_, none);
  if (coupled_) {
    lists(fluids_, soil_cells_, fs_, none);
    lists(soils_, fluid_cells_, sf_, none);
  }
  // A one-sided boundary extrapolates each particle's pressure, velocity and stress only from the particles its
  // normal faces (copies of its rows of the wall-to-particle lists); the forces keep every pair, and the
  // particles see every particle of it, so that a particle pushed into a thin structure is pushed back out.
  bf_facing_.resize(boundaries_.size());
  bs_facing_.resize(boundaries_.size());
  for (std::size_t b = 0; b < boundaries_.size(); ++b) {
    if (!boundaries_[b].one_sided) continue;
    const auto& w = boundaries_[b].particles;
    // Particle x faces wall particle k when it lies on the side of k's normal.
    auto faces = [&](const Vec<Dim>& x, Index k) { return domain_.displacement(x, w.x[k]).dot(w.normal[k]) > 0.0; };
    bf_facing_[b] = bf_[b];
    bs_facing_[b] = bs_[b];
    for (std::size_t s = 0; s < fluids_.size(); ++s) {
      const auto& f = fluids_[s].particles;
      keep_pairs(bf_facing_[b][s], [&](Index k, Index j) { return faces(f.x[j], k); });
    }
    for (std::size_t s = 0; s < soils_.size(); ++s) {
      const auto& f = soils_[s].particles;
      keep_pairs(bs_facing_[b][s], [&](Index k, Index j) { return faces(f.x[j], k); });
    }
  }
}

namespace {

/// The force of one neighbour j (fluid or boundary particle) on fluid particle i, per unit mass of i:
/// pressure (paper Eq. 11 with sigma = -p I), Monaghan 1992 artificial viscosity with `v_av` (v_i - v_j, or
/// v_i - v_wall: the viscosity then only resists interpenetration) and Morris 1997 laminar viscosity with
/// `v_visc` (v_i - v_j, or v_i minus the extrapolated no-slip/free-slip velocity). mu_sum = mu_i + mu_j.
/// `ni` is the porosity at i: pore water feels -n grad p per unit mixture volume (physics/seepage.hpp).
/// The walls' pairs use it; the fluids' pairs run the same arithmetic written out per component in
/// `add_fluid_forces` (vectorised): a change to one must be made to both.
template <int Dim, class K>
[[gnu::always_inline]] inline Vec<Dim> fluid_force(const K& W, const Vec<Dim>& xij, Real mj, Real rhoi, Real rhoj,
                                                   Real pi, Real pj, const Vec<Dim>& v_av, const Vec<Dim>& v_visc,
                                                   Real mu_sum, Real c_mean, const ArtificialViscosity_Monaghan1992& av,
                                                   Real h2, Real ni = 1.0) {
  const Real r2 = xij.squaredNorm();
  const Vec<Dim> gradW = xij * W.dWdr_over_r(std::sqrt(r2));
  const Real inv_rr = 1.0 / (rhoi * rhoj);
  const Real Pi = av(v_av.dot(xij), r2, c_mean, 0.5 * (rhoi + rhoj));
  Vec<Dim> dv = -mj * (ni * (pi + pj) * inv_rr + Pi) * gradW;
  if (mu_sum > 0.0) dv += (mj * mu_sum * inv_rr * xij.dot(gradW) / (r2 + 0.01 * h2)) * v_visc;
  return dv;
}

/// Calls f(std::true_type{}) or f(std::false_type{}): a run-time flag made a compile-time one, so that each
/// vectorised pair loop is compiled without the branches of the terms it does not have.
template <class F>
[[gnu::always_inline]] inline void with_flag(bool flag, F&& f) {
  if (flag)
    f(std::true_type{});
  else
    f(std::false_type{});
}

/// Particle i's side of the vectorised pair terms with the particles of set q: for a neighbour j, x_ij = x_i - x_j
/// (the minimum image when Periodic, as Domain::displacement), v_ij = v_i - v_j, r_ij^2 and v_ij . x_ij, per
/// component (scalar arithmetic that `add_over_row` can vectorise; positions and velocities read as Dim reals per
/// particle).
template <int Dim, bool Periodic>
struct PairGeometry {
  static_assert(sizeof(Vec<Dim>) == Dim * sizeof(Real), "positions are read as Dim reals per particle");

  PairGeometry(const Domain<Dim>& domain, const ParticleSet<Dim>& p, Index i, const ParticleSet<Dim>& q)
      : X(reinterpret_cast<const Real*>(q.x.data())), V(reinterpret_cast<const Real*>(q.v.data())) {
    for (int a = 0; a < Dim; ++a) {
      const auto u = static_cast<std::size_t>(a);
      xi[u] = p.x[i][a];
      vi[u] = p.v[i][a];
      wraps[u] = domain.periodic[u];
      period[u] = domain.hi[a] - domain.lo[a];
    }
  }

  [[gnu::always_inline]] void operator()(Index j, std::array<Real, Dim>& x, std::array<Real, Dim>& v, Real& r2,
                                         Real& vx) const {
#pragma GCC unroll 3
    for (int a = 0; a < Dim; ++a) {
      const auto u = static_cast<std::size_t>(a);
      x[u] = xi[u] - X[Dim * j + a];
      if constexpr (Periodic)
        if (wraps[u]) x[u] -= period[u] * std::nearbyint(x[u] / period[u]);
      v[u] = vi[u] - V[Dim * j + a];
    }
    r2 = x[0] * x[0];
    vx = v[0] * x[0];
#pragma GCC unroll 3
    for (std::size_t u = 1; u < Dim; ++u) {
      r2 += x[u] * x[u];
      vx += v[u] * x[u];
    }
  }

  const Real* X;
  const Real* V;
  std::array<Real, Dim> xi{}, vi{}, period{};
  std::array<bool, Dim> wraps{};
};

/// Adds fluid_force over the neighbours j of fluid particle i (set p) in fluid set q, `nl`'s row of i, to acc: the
/// same operations in the same order, written out per component so that `add_over_row` can vectorise them. mu_of(j)
/// is the pair's mu_sum (fluid_forces), used only when Viscous (a positive mu_sum); Periodic: the domain has a periodic
/// axis (the wrap costs a division per axis and pair, so the other domains do without it).
template <int Dim, bool Viscous, bool Periodic, class K, class MuOf>
[[gnu::always_inline]] inline void add_fluid_forces(const K& W, const Domain<Dim>& domain, const NeighborList& nl,
                                                    const ParticleSet<Dim>& p, Index i, const ParticleSet<Dim>& q,
                                                    MuOf mu_of, Real c_mean, const ArtificialViscosity_Monaghan1992& av,
                                                    Real h2, Real ni, Vec<Dim>& acc) {
  const PairGeometry<Dim, Periodic> geometry(domain, p, i, q);
  const Real* M = q.mass.data();
  const Real* R = q.rho.data();
  const Real* P = q.pressure.data();
  const Real rhoi = p.rho[i], pi = p.pressure[i];
  // Captured by value: the vectoriser needs the loop's invariants in registers, not behind the closure's references.
  add_over_row<Dim>(nl, i, acc.data(), [=](Index j, Real* out) {
    std::array<Real, Dim> x, v;
    Real r2, vx;
    geometry(j, x, v, r2, vx);
    const Real F = W.dWdr_over_r(std::sqrt(r2));
    const Real rhoj = R[j], mj = M[j];
    const Real inv_rr = 1.0 / (rhoi * rhoj);
    const Real Pi = av(vx, r2, c_mean, 0.5 * (rhoi + rhoj));
    const Real sp = -mj * (ni * (pi + P[j]) * inv_rr + Pi);
    std::array<Real, Dim> d;
#pragma GCC unroll 3
    for (std::size_t u = 0; u < Dim; ++u) d[u] = sp * (x[u] * F);
    if constexpr (Viscous) {
      Real xg = x[0] * (x[0] * F);
#pragma GCC unroll 3
      for (std::size_t u = 1; u < Dim; ++u) xg += x[u] * (x[u] * F);
      const Real sv = mj * mu_of(j) * inv_rr * xg / (r2 + 0.01 * h2);
#pragma GCC unroll 3
      for (std::size_t u = 0; u < Dim; ++u) d[u] += sv * v[u];
    }
#pragma GCC unroll 3
    for (std::size_t u = 0; u < Dim; ++u) out[u * pair_block] = d[u];
  });
}

/// Adds the continuity sums over the neighbours j of fluid particle i (set p) in fluid set q, `nl`'s row of i, to
/// acc = {drho/dt, XSPH sum (Dim components, when Xsph)}: fluid_continuity's pair terms, written out per component so
/// that `add_over_row` can vectorise them. Diffuse: the density diffusion of `diffusion` (pairs of one set), with the
/// porosity `n` of set p's particles (nullptr: 1) and `ni`, `rho_true_i` = rho_i / n_i.
template <int Dim, bool Diffuse, bool Xsph, bool Periodic, class K>
[[gnu::always_inline]] inline void add_fluid_continuity(const K& W, const Domain<Dim>& domain, const NeighborList& nl,
                                                        const ParticleSet<Dim>& p, Index i, const ParticleSet<Dim>& q,
                                                        const DensityDiffusion& diffusion, const Real* n, Real ni,
                                                        Real rho_true_i, const Vec<Dim>& gravity, Real* acc) {
  const PairGeometry<Dim, Periodic> geometry(domain, p, i, q);
  const Real* M = q.mass.data();
  const Real* R = q.rho.data();
  const Real* P = q.pressure.data();
  std::array<Real, Dim> g;
  for (int a = 0; a < Dim; ++a) g[static_cast<std::size_t>(a)] = gravity[a];
  const Real rhoi = p.rho[i], pi = p.pressure[i];
  add_over_row<Xsph ? Dim + 1 : 1>(nl, i, acc, [=](Index j, Real* out) {
    std::array<Real, Dim> x, v;
    Real r2, vx;
    geometry(j, x, v, r2, vx);
    const Real r = std::sqrt(r2);
    const Real F = W.dWdr_over_r(r);
    Real d = M[j] * F * vx;
    if constexpr (Diffuse) {
      const Real nj = n ? n[j] : 1.0;
      Real gx = g[0] * x[0];
#pragma GCC unroll 3
      for (std::size_t u = 1; u < Dim; ++u) gx += g[u] * x[u];
      d += diffusion.pair(pi, P[j], 0.5 * (rho_true_i + R[j] / nj), ni + nj, -gx, F, M[j] / R[j]);
    }
    out[0] = d;
    if constexpr (Xsph) {
      const Real c = M[j] / (0.5 * (rhoi + R[j])) * W.W(r);
#pragma GCC unroll 3
      for (std::size_t u = 0; u < Dim; ++u) out[(u + 1) * pair_block] = -(c * v[u]);
    }
  });
}

/// The velocity a boundary particle shows in viscous terms, from the Shepard average vt of its neighbours:
/// 2 v_b - vt (no-slip: the mean of the two sides is the wall velocity) or vt with its normal part relative to
/// the wall mirrored (free-slip). Adami, Hu & Adams (2012), Eq. 23.
template <int Dim>
inline Vec<Dim> wall_velocity(const BoundarySet<Dim>& wall, const Vec<Dim>& vt, const Vec<Dim>& n) {
  if (wall.condition == WallCondition::no_slip) return 2.0 * wall.velocity - vt;
  return vt - 2.0 * (vt - wall.velocity).dot(n) * n;
}

/// The wall-normal part of a velocity. Against boundary particles the artificial viscosity sees only the
/// normal approach speed: it is there to stop penetration, and the tangential resistance of a wall is the
/// laminar viscosity's job (no-slip or free-slip through the extrapolated velocity).
template <int Dim>
inline Vec<Dim> normal_part(const Vec<Dim>& v, const Vec<Dim>& n) {
  return n.dot(v) * n;
}

/// The stress a wall particle shows soil particle i in their pair: the wall's extrapolated stress `sw`, or with
/// `soil_stress = "mirrored"` the particle's own stress sigma_i (no-slip) or 2 n (x) n sigma_i - sigma_i (free-slip).
/// The free-slip form makes sigma_i + sigma_w = 2 n (x) n sigma_i, so that the pair's force is normal to the wall (a
/// frictionless wall carries no shear) and its work, 2 (v_i . n) n . sigma_i . grad W, cancels the pair's term in
/// i's stress power with the mirrored free-slip velocity (WallVelocity), as sigma_w = sigma_i does for no-slip. The
/// tensor is not symmetric: only the pair's sum is used.
template <int Dim>
inline Tensor3 soil_wall_stress(const BoundarySet<Dim>& wall, const Tensor3& si, const Tensor3& sw, const Vec<Dim>& n) {
  if (wall.soil_stress == WallStress::extrapolated) return sw;
  if (wall.condition == WallCondition::no_slip) return si;
  Tensor3 nn = Tensor3::Zero();
  nn.template topLeftCorner<Dim, Dim>() = n * n.transpose();
  return 2.0 * nn * si - si;
}

/// The relative velocity a soil particle shows a wall in the artificial viscosity. A free-slip wall resists
/// only the normal approach. A no-slip wall grips the soil: the artificial viscosity sees the whole velocity
/// relative to the wall, because the stress alone cannot hold particles whose stress has been returned to
/// the apex of the cone (cohesionless soil at a free surface or front), which would otherwise slide on a
/// no-slip base without friction.
template <int Dim>
inline Vec<Dim> soil_wall_velocity(const BoundarySet<Dim>& wall, const Vec<Dim>& v, const Vec<Dim>& n) {
  if (wall.condition == WallCondition::no_slip) return v - wall.velocity;
  return normal_part<Dim>(v - wall.velocity, n);
}

}  // namespace

template <int Dim>
void Simulation<Dim>::boundary_from_fluid() {
  if (fluids_.empty()) return;
  const Water& eos = fluids_.front().water;  // boundary densities follow the first fluid's equation of state
  std::visit(
      [&](const auto& W) {
        for (std::size_t b = 0; b < boundaries_.size(); ++b) {
          auto& wall = boundaries_[b];
          auto& w = wall.particles;
          for_each_particle(w.size(), [&](Index i) {
            Real sw = 0.0, sp = 0.0;
            Vec<Dim> srx = Vec<Dim>::Zero(), sv = Vec<Dim>::Zero();
            auto gather = [&](auto&& list) {
              for (std::size_t s = 0; s < fluids_.size(); ++s) {
                const auto& f = fluids_[s].particles;
                const Real* n = coupled_ ? fluids_[s].porosity.data() : nullptr;  // pore water: true density rho / n
                for_each_neighbor(list(s), i, [&](Index j) {
                  const Vec<Dim> xij = domain_.displacement(w.x[i], f.x[j]);
                  const Real Wij = W.W(xij.norm());
                  sw += Wij;
                  sp += f.pressure[j] * Wij;
                  srx += (n ? f.rho[j] / n[j] : f.rho[j]) * Wij * xij;
                  sv += f.v[j] * Wij;
                });
              }
            };
            gather([&](std::size_t s) -> const NeighborList& { return facing_fluid(b, s); });
            // A one-sided particle with no water on its own side (a pile's face above that side's water) serves
            // the other side's water, which would otherwise see a wall row at zero pressure and leak into the pile.
            if (sw == 0.0 && wall.one_sided) gather([&](std::size_t s) -> const NeighborList& { return bf_[b][s]; });
            if (sw > 0.0) {
              // a_w = 0: boundary sets move at constant velocity.
              w.pressure[i] = (sp + gravity_.dot(srx)) / sw;
              w.vbc[i] = wall_velocity<Dim>(wall, sv / sw, w.normal[i]);
            } else {
              w.pressure[i] = 0.0;
              w.vbc[i] = wall.velocity;
            }
            w.rho[i] = eos.density(w.pressure[i]);
          });
        }
      },
      kernel_);
}

namespace {

/// Force per unit mass of i from neighbour j of a soil set (paper Eq. 11 with the artificial viscosity inside the
/// sum), given the pair's kernel factor F = (dW/dr)/r, 1 / (rho_i rho_j) and Pi_ij (`accumulate_soil_forces`
/// computes them eight pairs at a time).
template <int Dim>
[[gnu::always_inline]] inline Vec<Dim> soil_force(const Vec<Dim>& xij, Real mj, const Tensor3& si, const Tensor3& sj,
                                                  Real F, Real inv_rr, Real Pi) {
  const Vec<Dim> gradW = xij * F;
  const Mat<Dim> sum = (si + sj).template topLeftCorner<Dim, Dim>();
  return mj * ((sum * gradW) * inv_rr - Pi * gradW);
}

/// The same, computing the pair's scalars: `v_av` is v_i - v_j (against a wall: soil_wall_velocity).
template <int Dim, class K>
[[gnu::always_inline]] inline Vec<Dim> soil_force(const K& W, const Vec<Dim>& xij, Real mj, Real rhoi, Real rhoj,
                                                  const Tensor3& si, const Tensor3& sj, const Vec<Dim>& v_av,
                                                  Real c_mean, const ArtificialViscosity_Monaghan1992& av) {
  const Real r2 = xij.squaredNorm();
  // One division for the pair: Eigen divides a matrix by a scalar element by element (Dim^2 divisions).
  return soil_force<Dim>(xij, mj, si, sj, W.dWdr_over_r(std::sqrt(r2)), 1.0 / (rhoi * rhoj),
                         av(v_av.dot(xij), r2, c_mean, 0.5 * (rhoi + rhoj)));
}

/// The scalars of soil_force for a pair, computed for eight pairs at a time by `accumulate_soil_forces`: the kernel's
/// (dW/dr)/r, 1 / (rho_i rho_j) and the artificial viscosity Pi_ij (the pair's divisions and its square root).
struct SoilPairScalars {
  Real F, inv_rr, Pi;
};

/// acc after `pair(j, s, acc)` for each neighbour j of soil particle i (set p) in soil set q, `nl`'s row of i, in row
/// order, with s the pair's SoilPairScalars (the same arithmetic as soil_force's, computed eight pairs at a time by
/// `accumulate_over_row`). Periodic: the domain has a periodic axis.
template <int Dim, bool Periodic, class K, class Acc, class Pair>
[[gnu::always_inline]] inline Acc accumulate_soil_forces(const K& W, const Domain<Dim>& domain, const NeighborList& nl,
                                                         const ParticleSet<Dim>& p, Index i, const ParticleSet<Dim>& q,
                                                         Real c_mean, const ArtificialViscosity_Monaghan1992& av,
                                                         Acc acc, Pair&& pair) {
  const PairGeometry<Dim, Periodic> geometry(domain, p, i, q);
  const Real* R = q.rho.data();
  const Real rhoi = p.rho[i];
  return accumulate_over_row<3>(
      nl, i, acc,
      [=](Index j, Real* out) {
        std::array<Real, Dim> x, v;
        Real r2, vx;
        geometry(j, x, v, r2, vx);
        out[0] = W.dWdr_over_r(std::sqrt(r2));
        out[pair_block] = 1.0 / (rhoi * R[j]);
        out[2 * pair_block] = av(vx, r2, c_mean, 0.5 * (rhoi + R[j]));
      },
      [&](Index j, const Real* t, Acc& sum) {
        pair(j, SoilPairScalars{t[0], t[pair_block], t[2 * pair_block]}, sum);
      });
}

}  // namespace

template <int Dim>
void Simulation<Dim>::fluid_viscous_scale() {
  const Real eta2 = 0.01 * h_ * h_;
  std::visit(
      [&](const auto& W) {
        for (std::size_t a = 0; a < fluids_.size(); ++a) {
          auto& F = fluids_[a];
          if (!F.viscosity_correction || !(F.water.nu() > 0.0)) {
            F.viscous_scale.clear();
            continue;
          }
          const auto& p = F.particles;
          F.viscous_scale.resize(static_cast<std::size_t>(p.size()));
          for_each_particle(p.size(), [&](Index i) {
            Real c = 0.0;
            auto add = [&](const ParticleSet<Dim>& q, const NeighborList& nl) {
              for_each_neighbor(nl, i, [&](Index j) {
                const Real r2 = domain_.displacement(p.x[i], q.x[j]).squaredNorm();
                c -= q.mass[j] / q.rho[j] * W.dWdr_over_r(std::sqrt(r2)) * r2 * r2 / (r2 + eta2);
              });
            };
            for (std::size_t s = 0; s < fluids_.size(); ++s) add(fluids_[s].particles, ff_[a][s]);
            for (std::size_t b = 0; b < boundaries_.size(); ++b) add(boundaries_[b].particles, fb_[a][b]);
            F.viscous_scale[static_cast<std::size_t>(i)] = std::max(c / Dim, Real{0.5});
          });
        }
      },
      kernel_);
}

template <int Dim>
void Simulation<Dim>::fluid_forces() {
  const Real h2 = h_ * h_;
  std::visit(
      [&](const auto& W) {
        for (std::size_t a = 0; a < fluids_.size(); ++a) {
          auto& F = fluids_[a];
          auto& p = F.particles;
          const ArtificialViscosity_Monaghan1992 av{F.alpha, F.beta, h_};
          const Real mu_i = F.water.nu() * F.water.rho0();
          const Real g = gravity_.norm();
          for_each_particle(p.size(), [&](Index i) {
            Vec<Dim> acc = gravity_;
            const Vec<Dim>& xi = p.x[i];
            const Vec<Dim>& vi = p.v[i];
            const Real ni = F.porosity_of(i);
            for (std::size_t s = 0; s < fluids_.size(); ++s) {
              const auto& S = fluids_[s];
              const auto& q = S.particles;
              const Real mu_sum = mu_i + S.water.nu() * S.water.rho0();
              const Real c_mean = 0.5 * (F.water.c0() + S.water.c0());
              // `mu_of(j)`: the pair's mu_i + mu_j, divided by (c_i + c_j) / 2 with the renormalised viscosity
              // (FluidSet); two instantiations, so that the plain loop carries no division for it.
              // fluid_force for each neighbour, vectorised (add_fluid_forces).
              auto pairs = [&](auto viscous, auto mu_of) {
                with_flag(domain_.any_periodic(), [&](auto periodic) {
                  add_fluid_forces<Dim, decltype(viscous)::value, decltype(periodic)::value>(
                      W, domain_, ff_[a][s], p, i, q, mu_of, c_mean, av, h2, ni, acc);
                });
              };
              if (!(mu_sum > 0.0))
                pairs(std::false_type{}, [](Index) { return Real{0}; });
              else if (!F.viscous_scale.empty() && !S.viscous_scale.empty()) {
                const Real ci = F.viscous_scale_of(i);
                const Real* cj = S.viscous_scale.data();
                pairs(std::true_type{}, [=](Index j) { return mu_sum * 2.0 / (ci + cj[j]); });
              } else
                pairs(std::true_type{}, [=](Index) { return mu_sum; });
            }
            for (std::size_t b = 0; b < boundaries_.size(); ++b) {
              const auto& B = boundaries_[b];
              const auto& w = B.particles;
              const auto& nl = fb_[a][b];
              const Real mu_wall = 2.0 * mu_i / F.viscous_scale_of(i);
              for_each_neighbor(nl, i, [&](Index j) {
                acc += fluid_force<Dim>(W, domain_.displacement(xi, w.x[j]), w.mass[j], p.rho[i], w.rho[j],
                                        p.pressure[i], w.pressure[j], normal_part<Dim>(vi - B.velocity, w.normal[j]),
                                        vi - w.vbc[j], mu_wall, F.water.c0(), av, h2, ni);
              });
            }
            if (coupled_) {  // Darcy drag, w_as = (theta_a / S_a) V_s W_as (physics/seepage.hpp)
              const auto iu = static_cast<std::size_t>(i);
              Vec<Dim> drag = Vec<Dim>::Zero();
              Real implicit_rate = 0.0;  // Lambda_a of the soils with the semi-implicit drag
              for (std::size_t s = 0; s < soils_.size(); ++s) {
                const auto& S = soils_[s];
                if (!S.seepage.enabled()) continue;
                const auto& q = S.particles;
                const Real c = F.drag_scale[iu] * S.seepage.drag_rate(ni, g);
                Real sum_w = 0.0;
                for_each_neighbor(fs_[a][s], i, [&](Index j) {
                  const Real w_as = q.mass[j] / q.rho[j] * W.W(domain_.displacement(xi, q.x[j]).norm());
                  drag -= (c * w_as) * (vi - q.v[j]);
                  sum_w += w_as;
                });
                if (S.seepage.semi_implicit) implicit_rate += c * sum_w;
              }
              if (implicit_rate > 0.0) {
                const Vec<Dim> total = (acc + drag) / (1.0 + dt_ * implicit_rate);
                F.drag[iu] = total - acc;
                acc = total;
              } else {
                F.drag[iu] = drag;
                acc += drag;
              }
            }
            p.dvdt[i] = acc;
          });
        }
      },
      kernel_);
}

template <int Dim>
void Simulation<Dim>::fluid_continuity() {
  std::visit(
      [&](const auto& W) {
        for (std::size_t a = 0; a < fluids_.size(); ++a) {
          auto& F = fluids_[a];
          auto& p = F.particles;
          const bool xsph = F.xsph > 0.0;
          const DensityDiffusion diffusion{F.delta, h_, F.water.c0()};
          for_each_particle(p.size(), [&](Index i) {
            const Vec<Dim>& xi = p.x[i];
            const Vec<Dim>& vi = p.v[i];
            const Real ni = F.porosity_of(i), rho_true_i = p.rho[i] / ni;
            // The fluids' pairs, vectorised (add_fluid_continuity): m_j F_ij v_ij . x_ij, also for pore water
            // (apparent density; the volume-weighted form rho_i sum_j V_j v_ij . grad W was tried in the
            // falling-head case and let the free water of its chamber go unstable), the density diffusion, XSPH.
            std::array<Real, Dim + 1> sums{};  // drho, XSPH
            for (std::size_t s = 0; s < fluids_.size(); ++s) {
              const auto& q = fluids_[s].particles;
              const auto& nl = ff_[a][s];
              const bool diffuse = s == a && diffusion.enabled();
              const Real* n = F.porosity.empty() ? nullptr : F.porosity.data();
              with_flag(diffuse, [&](auto diffuse_t) {
                with_flag(xsph, [&](auto xsph_t) {
                  with_flag(domain_.any_periodic(), [&](auto periodic_t) {
                    add_fluid_continuity<Dim, decltype(diffuse_t)::value, decltype(xsph_t)::value,
                                         decltype(periodic_t)::value>(W, domain_, nl, p, i, q, diffusion, n, ni,
                                                                      rho_true_i, gravity_, sums.data());
                  });
                });
              });
            }
            Real drho = sums[0];
            const Vec<Dim> dvx = Eigen::Map<const Vec<Dim>>(sums.data() + 1);
            for (std::size_t b = 0; b < boundaries_.size(); ++b) {
              const auto& B = boundaries_[b];
              const auto& w = B.particles;
              const auto& nl = fb_[a][b];
              const Index* row = nl.row(i);
              const Vec<Dim> vib = vi - B.velocity;
              // Also beside a coupled soil the wall keeps its own mass m_w here. The mirror of pore water,
              // (1 - phi_w) m_w, was tried: at dx = 0.01 m in the falling-head case it made the Darcy flux noise
              // 5 times larger (max |k_sph / k - 1| 1.46 against 0.20 over 0.6 s).
              for (Index k = 0; k < nl.num_neighbors(i); ++k) {
                const Index j = row[k];
                const Vec<Dim> xij = domain_.displacement(xi, w.x[j]);
                drho += w.mass[j] * W.dWdr_over_r(xij.norm()) * vib.dot(xij);
              }
            }
            p.drhodt[i] = drho;
            p.vxsph[i] = F.xsph * dvx;
          });
        }
      },
      kernel_);
}

template <int Dim>
void Simulation<Dim>::boundary_forces() {
  const Real h2 = h_ * h_;
  std::visit(
      [&](const auto& W) {
        for (std::size_t b = 0; b < boundaries_.size(); ++b) {
          auto& B = boundaries_[b];
          if (!B.record_force) continue;
          auto& w = B.particles;
          // The force soil particle i (of set s) exerts on wall particle j: minus the pair's force on the soil.
          std::vector<Real> c_soil;  // each soil set's sound speed, hoisted out of the pair terms
          for (const auto& F : soils_) c_soil.push_back(F.sound_speed());
          auto soil_reaction = [&](std::size_t s, Index i, Index j) -> Vec<Dim> {
            const auto& F = soils_[s];
            const auto& p = F.particles;
            const ArtificialViscosity_Monaghan1992 av{F.alpha, F.beta, h_};
            return -p.mass[i] * soil_force<Dim>(W, domain_.displacement(p.x[i], w.x[j]),
                                                p.rho[i] * w.mass[j] / w.rho[j], p.rho[i], p.rho[i], p.stress[i],
                                                soil_wall_stress<Dim>(B, p.stress[i], w.stress[j], w.normal[j]),
                                                soil_wall_velocity<Dim>(B, p.v[i], w.normal[j]), c_soil[s], av);
          };
          // Per boundary particle: minus the force its pairs exert on the fluid; then a serial sum in
          // particle order, so the total does not depend on the thread count.
          std::vector<Vec<Dim>> fw(static_cast<std::size_t>(w.size()), Vec<Dim>::Zero());
          for_each_particle(w.size(), [&](Index j) {
            for (std::size_t s = 0; s < fluids_.size(); ++s) {
              const auto& F = fluids_[s];
              const auto& p = F.particles;
              const ArtificialViscosity_Monaghan1992 av{F.alpha, F.beta, h_};
              const Real mu_i = F.water.nu() * F.water.rho0();
              const auto& nl = bf_[b][s];
              for_each_neighbor(nl, j, [&](Index i) {
                const Real ni = F.porosity_of(i);
                const Real mu_wall = 2.0 * mu_i / F.viscous_scale_of(i);
                fw[static_cast<std::size_t>(j)] -=
                    p.mass[i] * fluid_force<Dim>(W, domain_.displacement(p.x[i], w.x[j]), w.mass[j], p.rho[i], w.rho[j],
                                                 p.pressure[i], w.pressure[j],
                                                 normal_part<Dim>(p.v[i] - B.velocity, w.normal[j]), p.v[i] - w.vbc[j],
                                                 mu_wall, F.water.c0(), av, h2, ni);
              });
            }
            for (std::size_t s = 0; s < soils_.size(); ++s)
              for_each_neighbor(bs_[b][s], j,
                                [&](Index i) { fw[static_cast<std::size_t>(j)] += soil_reaction(s, i, j); });
          });
          B.force.setZero();
          for (const auto& f : fw) B.force += f;
          // The same pairs summed per soil particle, so that a case can tell where the reaction comes from.
          B.soil_reaction.resize(soils_.size());
          for (std::size_t s = 0; s < soils_.size(); ++s) {
            auto& rs = B.soil_reaction[s];
            rs.assign(static_cast<std::size_t>(soils_[s].particles.size()), Vec<Dim>::Zero());
            for_each_particle(soils_[s].particles.size(), [&](Index i) {
              for_each_neighbor(sb_[s][b], i,
                                [&](Index j) { rs[static_cast<std::size_t>(i)] += soil_reaction(s, i, j); });
            });
          }
        }
      },
      kernel_);
}

template <int Dim>
void Simulation<Dim>::boundary_from_soil() {
  if (soils_.empty()) return;
  std::visit(
      [&](const auto& W) {
        for (std::size_t b = 0; b < boundaries_.size(); ++b) {
          auto& wall = boundaries_[b];
          auto& w = wall.particles;
          const auto n_w = static_cast<std::size_t>(w.size());
          wall.soil_vbc.resize(n_w);
          if (coupled_) {
            wall.solid_fraction.assign(n_w, 0.0);
            wall.soil_presence.assign(n_w, 0.0);
          }
          for_each_particle(w.size(), [&](Index i) {
            const auto iu = static_cast<std::size_t>(i);
            Real sw = 0.0, srg = 0.0, solid = 0.0, presence = 0.0;
            Tensor3 ss = Tensor3::Zero();
            Vec<Dim> sv = Vec<Dim>::Zero();
            for (std::size_t s = 0; s < soils_.size(); ++s) {
              const auto& S = soils_[s];
              const auto& f = S.particles;
              const bool porous = coupled_ && S.seepage.enabled();
              const auto& nl = facing_soil(b, s);
              for_each_neighbor(nl, i, [&](Index j) {
                const Vec<Dim> xij = domain_.displacement(w.x[i], f.x[j]);
                const Real Wij = W.W(xij.norm());
                sw += Wij;
                ss += Wij * f.stress[j];
                srg += f.rho[j] * Wij * gravity_.dot(xij);
                sv += f.v[j] * Wij;
                if (porous) {
                  const Real VW = f.mass[j] / f.rho[j] * Wij;
                  presence += VW;
                  solid += (1.0 - S.seepage.porosity_at(f.rho[j], S.rho0)) * VW;
                }
              });
            }
            if (sw > 0.0) {
              // Adami et al. (2012) Eq. 27 for the isotropic part, applied to the stress (compression negative).
              w.stress[i] = (ss - srg * Tensor3::Identity()) / sw;
              wall.soil_vbc[iu] = wall_velocity<Dim>(wall, sv / sw, w.normal[i]);
            } else {
              w.stress[i].setZero();
              wall.soil_vbc[iu] = wall.velocity;
            }
            if (coupled_ && presence > 0.0) {
              // The mixture volume beside the wall, measured by the water that fills it (physics/seepage.hpp).
              Real omega = 0.0;
              for (std::size_t s = 0; s < fluids_.size(); ++s) {
                const auto& f = fluids_[s].particles;
                for_each_neighbor(facing_fluid(b, s), i, [&](Index j) {
                  omega += f.mass[j] / f.rho[j] * W.W(domain_.displacement(w.x[i], f.x[j]).norm());
                });
              }
              if (omega > 0.0) {
                wall.solid_fraction[iu] = std::min(1.0, solid / omega);
                wall.soil_presence[iu] = std::min(1.0, presence / omega);
              }
            }
          });
        }
      },
      kernel_);
}

template <int Dim>
void Simulation<Dim>::porosity_from_soil() {
  std::visit(
      [&](const auto& W) {
        for (std::size_t a = 0; a < fluids_.size(); ++a) {
          auto& F = fluids_[a];
          auto& p = F.particles;
          const auto n_p = static_cast<std::size_t>(p.size());
          F.porosity.resize(n_p);
          F.drag_scale.resize(n_p);
          F.drag.assign(n_p, Vec<Dim>::Zero());
          for_each_particle(p.size(), [&](Index i) {
            Real solid = 0.0, soil = 0.0, presence = 0.0;  // sum (1 - n) V W, sum_s V_s W, and with the walls
            for (std::size_t s = 0; s < soils_.size(); ++s) {
              const auto& S = soils_[s];
              if (!S.seepage.enabled()) continue;
              const auto& q = S.particles;
              for_each_neighbor(fs_[a][s], i, [&](Index j) {
                const Real VW = q.mass[j] / q.rho[j] * W.W(domain_.displacement(p.x[i], q.x[j]).norm());
                soil += VW;
                solid += (1.0 - S.seepage.porosity_at(q.rho[j], S.rho0)) * VW;
              });
            }
            presence = soil;
            for (std::size_t b = 0; b < boundaries_.size(); ++b) {
              const auto& B = boundaries_[b];
              const auto& w = B.particles;
              for_each_neighbor(fb_[a][b], i, [&](Index j) {
                const auto ju = static_cast<std::size_t>(j);
                if (B.soil_presence[ju] == 0.0) return;
                const Real VW = w.mass[j] / w.rho[j] * W.W(domain_.displacement(p.x[i], w.x[j]).norm());
                solid += B.solid_fraction[ju] * VW;
                presence += B.soil_presence[ju] * VW;
              });
            }
            const auto iu = static_cast<std::size_t>(i);
            const Real theta = Seepage::presence_weight(presence);
            F.porosity[iu] = presence > 0.0 ? 1.0 - theta * solid / presence : 1.0;
            F.drag_scale[iu] = soil > 0.0 ? theta / soil : 0.0;
          });
        }
      },
      kernel_);
}

template <int Dim>
void Simulation<Dim>::soil_pore_pressure() {
  std::visit(
      [&](const auto& W) {
        for (std::size_t a = 0; a < soils_.size(); ++a) {
          auto& S = soils_[a];
          if (!S.seepage.enabled()) continue;
          auto& p = S.particles;
          S.pore_pressure.assign(static_cast<std::size_t>(p.size()), 0.0);
          S.drag.assign(static_cast<std::size_t>(p.size()), Vec<Dim>::Zero());
          for_each_particle(p.size(), [&](Index i) {
            Real sw = 0.0, sp = 0.0;
            auto add = [&](const ParticleSet<Dim>& q, const NeighborList& nl) {
              for_each_neighbor(nl, i, [&](Index j) {
                const Real VW = q.mass[j] / q.rho[j] * W.W(domain_.displacement(p.x[i], q.x[j]).norm());
                sw += VW;
                sp += VW * q.pressure[j];
              });
            };
            for (std::size_t s = 0; s < fluids_.size(); ++s) add(fluids_[s].particles, sf_[a][s]);
            for (std::size_t b = 0; b < boundaries_.size(); ++b)
              if (!boundaries_[b].permeable) add(boundaries_[b].particles, sb_[a][b]);
            S.pore_pressure[static_cast<std::size_t>(i)] = sw > 0.0 ? sp / sw : 0.0;
          });
        }
      },
      kernel_);
}

template <int Dim>
void Simulation<Dim>::soil_forces() {
  for (auto& F : soils_) {  // Gray et al. (2001) particle terms R_i, before the pair loops read them
    if (!F.artificial_stress.enabled()) continue;
    auto& p = F.particles;
    F.artificial_stress_term.resize(static_cast<std::size_t>(p.size()));
    for_each_particle(p.size(), [&](Index i) {
      F.artificial_stress_term[static_cast<std::size_t>(i)] =
          F.artificial_stress.template particle_term<Dim>(p.stress[i], p.rho[i]);
    });
  }
  for (const auto& F : soils_)
    if (!F.external_acceleration.empty() &&
        F.external_acceleration.size() != static_cast<std::size_t>(F.particles.size()))
      throw std::logic_error(fmt::format("soil set '{}': external_acceleration has {} entries for {} particles",
                                         F.particles.name(), F.external_acceleration.size(), F.particles.size()));
  soil_force_split_.resize(soils_.size());
  std::visit(
      [&](const auto& W) {
        for (std::size_t a = 0; a < soils_.size(); ++a) {
          auto& F = soils_[a];
          auto& p = F.particles;
          const ArtificialViscosity_Monaghan1992 av{F.alpha, F.beta, h_};
          const Real ci = F.sound_speed();
          soil_force_split_[a].for_each(p.size(), [&](Index i) {
            Vec<Dim> acc = gravity_;
            for (std::size_t s = 0; s < soils_.size(); ++s) {
              const auto& q = soils_[s].particles;
              const Real c_mean = 0.5 * (ci + soils_[s].sound_speed());
              const auto& nl = ss_[a][s];
              // Artificial stress acts between particles of one set (the set's own parameters).
              const bool artificial = s == a && F.artificial_stress.enabled();
              const auto& R = F.artificial_stress_term;
              auto pair = [&](Index j, const SoilPairScalars& t, Vec<Dim>& sum) {
                const Vec<Dim> xij = domain_.displacement(p.x[i], q.x[j]);
                sum += soil_force<Dim>(xij, q.mass[j], p.stress[i], q.stress[j], t.F, t.inv_rr, t.Pi);
                if (artificial) {
                  const Real r = xij.norm();
                  const Real fn = F.artificial_stress.pair_factor(W.W(r));
                  sum += (q.mass[j] * fn) *
                         ((R[static_cast<std::size_t>(i)] + R[static_cast<std::size_t>(j)]) * (xij * W.dWdr_over_r(r)));
                }
              };
              with_flag(domain_.any_periodic(), [&](auto periodic) {
                acc = accumulate_soil_forces<Dim, decltype(periodic)::value>(W, domain_, nl, p, i, q, c_mean, av, acc,
                                                                             pair);
              });
            }
            for (std::size_t b = 0; b < boundaries_.size(); ++b) {
              const auto& B = boundaries_[b];
              const auto& w = B.particles;
              const auto& nl = sb_[a][b];
              for_each_neighbor(nl, i, [&](Index j) {
                // A boundary particle stands for its volume m_w / rho_w of the solid, at the solid's density.
                acc += soil_force<Dim>(W, domain_.displacement(p.x[i], w.x[j]), p.rho[i] * w.mass[j] / w.rho[j],
                                       p.rho[i], p.rho[i], p.stress[i],
                                       soil_wall_stress<Dim>(B, p.stress[i], w.stress[j], w.normal[j]),
                                       soil_wall_velocity<Dim>(B, p.v[i], w.normal[j]), ci, av);
              });
            }
            if (coupled_ && F.seepage.enabled()) acc += pore_water_force(a, i, W);
            if (!F.external_acceleration.empty()) acc += F.external_acceleration[static_cast<std::size_t>(i)];
            p.dvdt[i] = acc - F.damping * p.v[i];
          });
        }
      },
      kernel_);
}

template <int Dim>
template <class K>
Vec<Dim> Simulation<Dim>::pore_water_force(std::size_t a, Index i, const K& W) {
  auto& S = soils_[a];
  const auto& p = S.particles;
  const auto iu = static_cast<std::size_t>(i);
  const Real ps = S.pore_pressure[iu], g = gravity_.norm();
  // -(1 - n_s)/rho_s grad p, grad p = sum_b V_b (p_b - p_s) grad W_sb over the water and the walls.
  Vec<Dim> grad_p = Vec<Dim>::Zero(), drag = Vec<Dim>::Zero();
  for (std::size_t s = 0; s < fluids_.size(); ++s) {
    const auto& F = fluids_[s];
    const auto& q = F.particles;
    for_each_neighbor(sf_[a][s], i, [&](Index j) {
      const auto ju = static_cast<std::size_t>(j);
      const Vec<Dim> xij = domain_.displacement(p.x[i], q.x[j]);
      const Real r = xij.norm();
      grad_p += (q.mass[j] / q.rho[j] * (q.pressure[j] - ps) * W.dWdr_over_r(r)) * xij;
      // The reaction of the water's drag on this pair: m_a w_as (n_a g / k)(v_a - v_s) / m_s, w_as = (theta_a / S_a)
      // V_s W.
      const Real c = F.drag_scale[ju] * S.seepage.drag_rate(F.porosity[ju], g);
      const Real w_as = p.mass[i] / p.rho[i] * W.W(r);
      // Semi-implicit: with the water's velocity at the end of the step (its dvdt is already final).
      const Vec<Dim> v_w = S.seepage.semi_implicit ? Vec<Dim>(q.v[j] + dt_ * q.dvdt[j]) : q.v[j];
      drag += (q.mass[j] * c * w_as / p.mass[i]) * (v_w - p.v[i]);
    });
  }
  for (std::size_t b = 0; b < boundaries_.size(); ++b) {
    if (boundaries_[b].permeable) continue;  // the water passes through it: no pore pressure of its own
    const auto& w = boundaries_[b].particles;
    for_each_neighbor(sb_[a][b], i, [&](Index j) {
      const Vec<Dim> xij = domain_.displacement(p.x[i], w.x[j]);
      grad_p += (w.mass[j] / w.rho[j] * (w.pressure[j] - ps) * W.dWdr_over_r(xij.norm())) * xij;
    });
  }
  S.drag[iu] = drag;
  const Real n = S.seepage.porosity_at(p.rho[i], S.rho0);
  return drag - ((1.0 - n) / p.rho[i]) * grad_p;
}

namespace {

/// The sums over a soil particle's neighbours that soil_rates takes: drho/dt, the velocity gradient L, the gradient
/// correction's matrix M and the XSPH sum.
template <int Dim>
struct RateSums {
  Real drho = 0.0;
  Mat<Dim> L = Mat<Dim>::Zero();
  Mat<Dim> M = Mat<Dim>::Zero();
  Vec<Dim> dvx = Vec<Dim>::Zero();
};

}  // namespace

template <int Dim>
void Simulation<Dim>::soil_rates() {
  const Real dt = dt_;
  // The volumes m_j / rho_j of the velocity gradient, once per particle instead of once per pair (the same
  // division, so the same numbers).
  soil_volume_.resize(soils_.size());
  soil_rate_split_.resize(soils_.size());
  for (std::size_t s = 0; s < soils_.size(); ++s) {
    const auto& q = soils_[s].particles;
    auto& V = soil_volume_[s];
    V.resize(static_cast<std::size_t>(q.size()));
    for_each_particle(q.size(), [&](Index j) { V[static_cast<std::size_t>(j)] = q.mass[j] / q.rho[j]; });
  }
  std::visit(
      [&](const auto& W) {
        for (std::size_t a = 0; a < soils_.size(); ++a) {
          auto& F = soils_[a];
          if (F.fixed) continue;
          auto& p = F.particles;
          const bool xsph = F.xsph > 0.0;
          // The kernel-gradient correction as a compile-time switch, so that the plain loop carries none of it.
          auto rates = [&](auto corrected_gradient, auto xsph_t) {
            constexpr bool corrected = decltype(corrected_gradient)::value;
            constexpr bool with_xsph = decltype(xsph_t)::value;
            soil_rate_split_[a].for_each(p.size(), [&](Index i) {
              RateSums<Dim> sums;
              Real& drho = sums.drho;
              Mat<Dim>& L = sums.L;  // L_ab = dv_a / dx_b
              Mat<Dim>& M = sums.M;  // the correction's sum_j V_j (x_j - x_i) (x) grad W_ij
              Vec<Dim>& dvx = sums.dvx;
              const Vec<Dim>& vi = p.v[i];
              for (std::size_t s = 0; s < soils_.size(); ++s) {
                const auto& q = soils_[s].particles;
                const Real* V = soil_volume_[s].data();
                auto pair = [&](Index j, const Real* t, RateSums<Dim>& sum) {
                  const Vec<Dim> xij = domain_.displacement(p.x[i], q.x[j]);
                  const Vec<Dim> gradW = xij * t[0];
                  const Vec<Dim> vij = vi - q.v[j];
                  sum.drho += q.mass[j] * vij.dot(gradW);
                  // noalias: the outer product goes straight into L. Assuming aliasing, Eigen builds it in a
                  // temporary on the stack, stored as two 16-byte halves and read back as one 32-byte load: a
                  // failed store forward on every pair (measured: a tenth of the soil step).
                  sum.L.noalias() -= V[j] * vij * gradW.transpose();
                  if constexpr (corrected) sum.M.noalias() -= V[j] * xij * gradW.transpose();
                  if constexpr (with_xsph) sum.dvx -= t[pair_block] * vij;
                };
                const Real* Mj = q.mass.data();
                const Real* Rj = q.rho.data();
                const Real rhoi = p.rho[i];
                // The pair's (dW/dr)/r and XSPH weight m_j W_ij / rho_ij, eight pairs at a time.
                with_flag(domain_.any_periodic(), [&](auto periodic) {
                  const PairGeometry<Dim, decltype(periodic)::value> geometry(domain_, p, i, q);
                  constexpr int terms = with_xsph ? 2 : 1;
                  sums = accumulate_over_row<terms>(
                      ss_[a][s], i, sums,
                      [=](Index j, Real* out) {
                        std::array<Real, Dim> x, v;
                        Real r2, vx;
                        geometry(j, x, v, r2, vx);
                        const Real r = std::sqrt(r2);
                        out[0] = W.dWdr_over_r(r);
                        if constexpr (with_xsph) out[pair_block] = Mj[j] / (0.5 * (rhoi + Rj[j])) * W.W(r);
                      },
                      pair);
                });
              }
              for (std::size_t b = 0; b < boundaries_.size(); ++b) {
                const auto& B = boundaries_[b];
                const auto& w = B.particles;
                const auto& nl = sb_[a][b];
                const bool mirror_velocity = B.soil_velocity == WallVelocity::mirrored;
                for_each_neighbor(nl, i, [&](Index j) {
                  const Vec<Dim> xij = domain_.displacement(p.x[i], w.x[j]);
                  const Vec<Dim> gradW = xij * W.dWdr_over_r(xij.norm());
                  const Real Vw = w.mass[j] / w.rho[j];
                  drho += p.rho[i] * Vw * (vi - B.velocity).dot(gradW);
                  // The wall's no-slip or free-slip velocity, extrapolated or mirrored from v_i (WallVelocity).
                  const Vec<Dim> vbc = mirror_velocity ? wall_velocity<Dim>(B, vi, w.normal[j])
                                                       : B.soil_vbc[static_cast<std::size_t>(j)];
                  L.noalias() -= Vw * (vi - vbc) * gradW.transpose();
                  if constexpr (corrected) M.noalias() -= Vw * xij * gradW.transpose();
                });
              }
              if constexpr (corrected) {
                // The density follows the corrected strain rate too (drho/dt = -rho tr L), so that a row at a free
                // surface compacts, and its porosity falls, as much as it strains.
                // |det M|^(1/Dim) >= min_correction_scale, without the root.
                if (std::abs(M.determinant()) >= std::pow(SoilSet<Dim>::min_correction_scale, Dim)) {
                  L = L * M.inverse();
                  drho = -p.rho[i] * L.trace();
                }
              }
              p.drhodt[i] = drho;
              p.vxsph[i] = F.xsph * dvx;
              const Tensor3 Lf = embed<Dim>(L);
              const Tensor3 strain_rate = 0.5 * (Lf + Lf.transpose());
              const Tensor3 spin = 0.5 * (Lf - Lf.transpose());
              DpState st;  // this step's plastic increments only (the accumulator is the particle field below)
              p.stress[i] = std::visit(
                  [&](const auto& m) {
                    if constexpr (std::is_same_v<std::decay_t<decltype(m)>, DruckerPrager>)
                      return m.update(p.stress[i], strain_rate, spin, dt, st);
                    else {
                      ElasticState es;
                      return m.update(p.stress[i], strain_rate, spin, dt, es);
                    }
                  },
                  F.material);
              // The particle field is the persistent accumulator (checkpointed, so a restart continues it
              // bit-identically).
              p.plastic_strain[i] += st.plastic_shear_strain;
              p.pressure[i] = mean_pressure(p.stress[i]);
            });
          };
          with_flag(F.corrected_gradient,
                    [&](auto corrected) { with_flag(xsph, [&](auto with_xsph) { rates(corrected, with_xsph); }); });
        }
      },
      kernel_);
}

template <int Dim>
void Simulation<Dim>::validate_state() const {
  enum class Problem { none, position, velocity, density, non_positive_density, acceleration, stress, outside };
  // The first problem of particle i, in the order they are reported.
  auto problem = [&](const ParticleSet<Dim>& p, Index i, bool solid) {
    if (!p.x[i].allFinite()) return Problem::position;
    if (!p.v[i].allFinite()) return Problem::velocity;
    if (!std::isfinite(p.rho[i])) return Problem::density;
    if (!(p.rho[i] > 0.0)) return Problem::non_positive_density;
    if (!p.dvdt[i].allFinite()) return Problem::acceleration;
    if (solid && !p.stress[i].allFinite()) return Problem::stress;
    if (!domain_.contains(p.x[i])) return Problem::outside;
    return Problem::none;
  };
  auto report = [&](const ParticleSet<Dim>& p, Index i, Problem what) {
    const auto where =
        fmt::format("particle {} (id {}) in set '{}' at step {}, t = {:.9g} s", i, p.id[i], p.name(), step_, time_);
    switch (what) {
      case Problem::non_positive_density:
        throw SimulationError(fmt::format("non-positive density {} of {}", p.rho[i], where));
      case Problem::outside:
        throw SimulationError(
            fmt::format("particle {} (id {}) of set '{}' left the domain at step {}, t = {:.9g} s: "
                        "x = ({})",
                        i, p.id[i], p.name(), step_, time_, fmt::join(p.x[i].data(), p.x[i].data() + Dim, ", ")));
      default: {
        const char* field = what == Problem::position       ? "position"
                            : what == Problem::velocity     ? "velocity"
                            : what == Problem::density      ? "density"
                            : what == Problem::acceleration ? "acceleration"
                                                            : "stress";
        throw SimulationError(fmt::format("non-finite {} of {}", field, where));
      }
    }
  };
  auto check = [&](const ParticleSet<Dim>& p, bool solid) {
    // A parallel test first; only a set with a bad particle is searched in order for the first one to name.
    if (!any_particle(p.size(), [&](Index i) { return problem(p, i, solid) != Problem::none; })) return;
    for (Index i = 0; i < p.size(); ++i)
      if (const Problem what = problem(p, i, solid); what != Problem::none) report(p, i, what);
  };
  for (const auto& f : fluids_) check(f.particles, false);
  for (const auto& f : soils_) check(f.particles, true);
}

template <int Dim>
void Simulation<Dim>::bond(std::size_t boundary, std::size_t soil, std::vector<Index> particles) {
  if (boundary >= boundaries_.size())
    throw std::invalid_argument(fmt::format("bond: no boundary set {} (there are {})", boundary, boundaries_.size()));
  if (soil >= soils_.size())
    throw std::invalid_argument(fmt::format("bond: no soil set {} (there are {})", soil, soils_.size()));
  const auto& p = soils_[soil].particles;
  if (soils_[soil].fixed && !particles.empty())
    throw std::invalid_argument(fmt::format("bond: soil set '{}' is held fixed", p.name()));
  std::vector<char> seen(static_cast<std::size_t>(p.size()), 0);
  for (const Index i : particles) {
    if (i < 0 || i >= p.size())
      throw std::invalid_argument(
          fmt::format("bond: soil set '{}' has no particle {} (it has {})", p.name(), i, p.size()));
    if (seen[static_cast<std::size_t>(i)]++)
      throw std::invalid_argument(fmt::format("bond: particle {} of soil set '{}' is listed twice", i, p.name()));
  }
  for (std::size_t other = 0; other < boundaries_.size(); ++other)  // one body per particle
    if (other != boundary && soil < boundaries_[other].bonded.size())
      for (const Index i : boundaries_[other].bonded[soil])
        if (seen[static_cast<std::size_t>(i)])
          throw std::invalid_argument(fmt::format("bond: particle {} of soil set '{}' is bonded to boundary set '{}'",
                                                  i, p.name(), boundaries_[other].particles.name()));
  auto& b = boundaries_[boundary];
  b.bonded.resize(soils_.size());
  b.bonded[soil] = std::move(particles);
}

template <int Dim>
void Simulation<Dim>::hold_bonded() {
  // Serial, in list order: the recorded force does not depend on the thread count. The set's impulse on i over the
  // step takes it from its kicked velocity to the set's, so i's force on the set is m (v_kicked - v_set) / dt: m a
  // once i moves with the set, and on the first step also what brings it to the set's velocity.
  for (auto& b : boundaries_)
    for (std::size_t s = 0; s < b.bonded.size(); ++s) {
      if (soils_[s].fixed) continue;  // a skeleton held in place stays in place
      auto& p = soils_[s].particles;
      for (const Index i : b.bonded[s]) {
        if (b.record_force) {
          const Vec<Dim> f = p.mass[i] * (p.v[i] - b.velocity) / dt_;
          b.force += f;
          b.soil_reaction[s][static_cast<std::size_t>(i)] += f;
        }
        p.v[i] = b.velocity;
      }
    }
}

template <int Dim>
void Simulation<Dim>::step() {
  if (!initialised_) throw std::logic_error("Simulation::step called before initialise()");
  save_backup();

  if (time_control_.adaptive)
    dt_ = std::min(time_control_.dt, stable_dt().dt);
  else {
    const auto lim = stable_dt();
    if (dt_ > lim.dt)
      throw SimulationError(
          fmt::format("at step {}, t = {:.9g} s the time step dt = {} s exceeds the {} limit {:.6g} s "
                      "= {}; {}",
                      step_, time_, dt_, lim.name, lim.dt, lim.detail, fastest_particle()));
  }
  const Real dt = dt_;
  build_neighbors();
  boundary_from_soil();
  if (coupled_) porosity_from_soil();
  fluid_pressure();
  boundary_from_fluid();
  if (coupled_) soil_pore_pressure();
  fluid_viscous_scale();
  fluid_forces();
  soil_forces();
  boundary_forces();
  auto kick = [&](auto& sets) {
    for (auto& f : sets) {
      if constexpr (requires { f.fixed; })
        if (f.fixed) continue;
      auto& p = f.particles;
      for_each_particle(p.size(), [&](Index i) { p.v[i] += dt * p.dvdt[i]; });
    }
  };
  kick(fluids_);
  kick(soils_);
  hold_bonded();
  fluid_continuity();
  soil_rates();                      // density and stress from v_{n+1/2}, then the soil moves with the fluids below
  for (const auto& b : boundaries_)  // bonded particles move with their set, exactly
    for (std::size_t s = 0; s < b.bonded.size(); ++s)
      for (const Index i : b.bonded[s]) soils_[s].particles.vxsph[i] = Vec<Dim>::Zero();
  auto drift = [&](auto& sets) {
    for (auto& f : sets) {
      if constexpr (requires { f.fixed; })
        if (f.fixed) continue;
      auto& p = f.particles;
      for_each_particle(p.size(), [&](Index i) {
        p.rho[i] += dt * p.drhodt[i];
        p.x[i] = domain_.wrap(p.x[i] + dt * (p.v[i] + p.vxsph[i]));
      });
    }
  };
  if (!time_control_.small_deformation) {
    drift(fluids_);
    drift(soils_);
  }
  for (auto& b : boundaries_) {
    if (b.velocity.squaredNorm() == 0.0 || time_control_.small_deformation) continue;
    auto& p = b.particles;
    for_each_particle(p.size(), [&](Index i) { p.x[i] = domain_.wrap(p.x[i] + dt * b.velocity); });
  }
  time_ += dt;
  ++step_;
  fluid_pressure();  // for output (with the porosity of x_n; the next step recomputes it at x_{n+1})
  validate_state();
}

namespace {

enum class Kept { fluid, soil, boundary };

/// Copies the kept fields of `p` into `b` (`save`) or back (`!save`), in one parallel pass over the particles.
template <int Dim, class Backup>
void transfer(ParticleSet<Dim>& p, Backup& b, Kept kind, bool save) {
  const auto n = static_cast<std::size_t>(p.size());
  const bool boundary = kind == Kept::boundary, soil = kind == Kept::soil;
  auto for_each_kept = [&](auto&& fn) {  // fn(field, kept) for each field this kind keeps
    fn(p.x, b.x);
    fn(p.rho, b.rho);
    if (!soil) fn(p.pressure, b.pressure);  // a soil's is -tr(sigma)/3, restored below
    if (boundary) fn(p.vbc, b.vbc);         // what the walls showed the fluid and the soil
    if (!boundary) fn(p.v, b.v);
    if (boundary || soil) fn(p.stress, b.stress);
    if (soil) fn(p.plastic_strain, b.plastic_strain);
  };
  if (save)  // resize reuses the storage once the backup has reached the set's size
    for_each_kept([n](const auto&, auto& kept) { kept.resize(n); });
  else if (b.x.size() != n)
    throw std::logic_error(fmt::format("set '{}': the backup holds {} particles, the set {}", p.name(), b.x.size(), n));
  for_each_particle(p.size(), [&](Index k) {
    const auto i = static_cast<std::size_t>(k);
    for_each_kept([save, i](auto& field, auto& kept) {
      if (save)
        kept[i] = field[i];
      else
        field[i] = kept[i];
    });
    if (soil && !save) p.pressure[k] = mean_pressure(p.stress[k]);
    if (!save && !boundary) {  // the failed step's rates may be non-finite; the next step recomputes them
      p.dvdt[k] = Vec<Dim>::Zero();
      p.drhodt[k] = 0.0;
      p.vxsph[k] = Vec<Dim>::Zero();
    }
  });
}

}  // namespace

template <int Dim>
void Simulation<Dim>::transfer_backup(bool save) {
  backup_.fluids.resize(fluids_.size());
  backup_.soils.resize(soils_.size());
  backup_.boundaries.resize(boundaries_.size());
  for (std::size_t k = 0; k < fluids_.size(); ++k) transfer(fluids_[k].particles, backup_.fluids[k], Kept::fluid, save);
  for (std::size_t k = 0; k < soils_.size(); ++k) transfer(soils_[k].particles, backup_.soils[k], Kept::soil, save);
  for (std::size_t k = 0; k < boundaries_.size(); ++k) {
    transfer(boundaries_[k].particles, backup_.boundaries[k], Kept::boundary, save);
    if (save)
      backup_.boundaries[k].force = boundaries_[k].force;
    else
      boundaries_[k].force = backup_.boundaries[k].force;
  }
}

template <int Dim>
void Simulation<Dim>::save_backup() {
  transfer_backup(true);
  backup_.time = time_;
  backup_.dt = dt_;
  backup_.step = step_;
}

template <int Dim>
void Simulation<Dim>::restore_last_good() {
  transfer_backup(false);
  time_ = backup_.time;
  dt_ = backup_.dt;
  step_ = backup_.step;
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace sph
