#pragma once
/// Shared by the bearing-capacity cases: a rigid footing (the last [[boundary]] set, moving down at its
/// prescribed velocity, record_force = true) pushed into a soil set, with the footing pressure recorded
/// against settlement and read off as a mean over a window of s/B.
#include "case.hpp"

#include <sph/io/scene.hpp>
#include <sph/scheme/driver.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace sph::verify::footing {

constexpr int Dim = 2;

inline Real radians(Real deg) { return deg * std::numbers::pi / 180.0; }

/// Reissner's N_q = e^(pi tan phi) tan^2(45 deg + phi/2), on which the textbook N_gamma formulas build.
inline Real bearing_n_q(Real phi_deg) {
  const Real t = std::tan(radians(45.0 + 0.5 * phi_deg));
  return std::exp(std::numbers::pi * std::tan(radians(phi_deg))) * t * t;
}
/// Meyerhof (1963): N_gamma = (N_q - 1) tan(1.4 phi).
inline Real n_gamma_meyerhof(Real phi_deg) { return (bearing_n_q(phi_deg) - 1.0) * std::tan(radians(1.4 * phi_deg)); }
/// Hansen (1970): N_gamma = 1.5 (N_q - 1) tan phi.
inline Real n_gamma_hansen(Real phi_deg) { return 1.5 * (bearing_n_q(phi_deg) - 1.0) * std::tan(radians(phi_deg)); }
/// Vesic (1973): N_gamma = 2 (N_q + 1) tan phi.
inline Real n_gamma_vesic(Real phi_deg) { return 2.0 * (bearing_n_q(phi_deg) + 1.0) * std::tan(radians(phi_deg)); }

struct Series {
  std::vector<Real> s, q;    ///< settlement [m] and footing pressure F_y / B [Pa]
  std::vector<Real> q_soil;  ///< mean -sigma_yy of the soil particles just below the footing (the paper's measure)
  /// The part of q from soil particles above the footing's base [Pa]: the soil beside the footing, within the
  /// kernel's reach of its edges and, once it has sunk, dragging on its sides (a rough footing's adhesion or
  /// friction), which a surface footing's collapse load (Prandtl's, the exact N_gamma) does not include.
  std::vector<Real> q_beside;
  /// Rise of the highest soil particle beside the footing (outside its width) above the soil's highest particle
  /// when the push began [m]: the heave that a dilating soil builds beside the footing, a surcharge the exact
  /// (small-deformation) collapse loads do not include.
  std::vector<Real> heave;
  /// Energy budget since the push began [J/m]: the work the footing has done on the soil, W = int F_y V dt (F_y
  /// the soil's upward force on the footing, V its downward speed), and the rise of the moving sets' kinetic,
  /// elastic and gravitational energy. Artificial viscosity and plastic flow can only dissipate, so
  /// `energy_gain - work` should never rise above zero by more than the time integration's error.
  std::vector<Real> work, energy_gain;
  /// How the soil under the footing moves with it (the exact mechanisms under a rough footing, Prandtl's and the
  /// exact N_gamma's, carry a rigid wedge down with the footing): `core_velocity` is the mean downward velocity,
  /// over the footing's, of the soil within B/4 of its axis and B/4 below its base (inside any such wedge: 1 in
  /// those mechanisms); `base_stuck` the share of the soil's first row under it that moves with it, |v -
  /// v_footing| < |v_footing| / 2 (1 in those mechanisms; the rest slips, squeezed out under the footing's edges).
  /// With a bonded base (Contact::bonded) both are measured below the bonded row, which moves with the footing by
  /// construction: the core from the row's lower face, and the first row being the second row of soil.
  std::vector<Real> core_velocity, base_stuck;
  std::string stopped;     ///< the solver's message if the state became invalid before the end (empty: it did not)
  std::size_t bonded = 0;  ///< soil particles bonded to the footing's base (Contact::bonded), 0 with Contact::wall

  Real settlement_reached() const { return s.empty() ? 0.0 : s.back(); }
};

/// The runs of a tier: (value of the case's [[check.run]] key, dx) at the tier's dx for each index in `runs`,
/// and the `refinement` levels (finer dx) for the first of them, or for each [[check.run]] index listed in the
/// tier's optional `refine` (each must be one of its `runs`).
struct RunPlan {
  std::vector<std::pair<Real, Real>> runs, refinement;
  std::vector<std::size_t> index, refinement_index;  ///< which [[check.run]] each run is
};

inline RunPlan plan_runs(const io::Config& tier, const std::vector<Real>& values) {
  RunPlan plan;
  const Real dx = tier.real("dx", io::Bounds::positive());
  const auto entry = io::Bounds::closed(0, static_cast<Real>(values.size()) - 1);
  auto listed = [](const std::vector<std::size_t>& v, std::size_t e) {
    return std::find(v.begin(), v.end(), e) != v.end();
  };
  for (const auto k : tier.reals("runs", entry)) {
    const auto e = static_cast<std::size_t>(k);
    if (listed(plan.index, e)) tier.fail("runs", fmt::format("run {} is listed twice", e));
    plan.runs.emplace_back(values[e], dx);
    plan.index.push_back(e);
  }
  if (plan.runs.empty()) tier.fail("runs", "at least one run is required");
  const auto levels = tier.reals("refinement", io::Bounds::positive());
  std::vector<std::size_t> refined{plan.index.front()};
  if (tier.has("refine")) {
    refined.clear();
    for (const auto k : tier.reals("refine", entry)) {
      const auto e = static_cast<std::size_t>(k);
      if (!listed(plan.index, e)) tier.fail("refine", fmt::format("run {} is not one of the tier's runs", e));
      if (listed(refined, e)) tier.fail("refine", fmt::format("run {} is listed twice", e));
      refined.push_back(e);
    }
    if (refined.empty() && !levels.empty())
      tier.fail("refine", "is empty while `refinement` has levels: name the runs to refine, or leave `refine` out");
  }
  for (const Real f : levels)
    if (!(f < dx)) tier.fail("refinement", fmt::format("{} m is not finer than dx = {} m", f, dx));
  for (const auto e : refined)
    for (const Real f : levels) {
      plan.refinement.emplace_back(values[e], f);
      plan.refinement_index.push_back(e);
    }
  return plan;
}

/// A [[check.run]]'s optional `kinematics`: true for "small_deformation" (no particle moves: the collapse load of the
/// undeformed layer), false for "large_deformation", the default.
inline bool small_deformation(const io::Config& run) {
  return run.choice_or("kinematics", {"large_deformation", "small_deformation"}, "large_deformation") ==
         "small_deformation";
}

/// [check] read_at = [s0/B, s1/B]: the settlement window q_u is read over.
inline std::vector<Real> read_window(const io::Config& chk) {
  auto w = chk.reals("read_at", io::Bounds::positive());
  if (w.size() != 2 || !(w[1] > w[0])) chk.fail("read_at", "needs [s0/B, s1/B] with s1 > s0");
  return w;
}

/// The footing's extent: its base (the bottom row's lower face) and its width [x0, x1], from its particles' cells.
struct Span {
  Real base = 1e300, x0 = 1e300, x1 = -1e300;
};
inline Span footing_span(const Simulation<Dim>& s, Real dx) {
  Span sp;
  for (const auto& x : s.boundaries().back().particles.x) {
    sp.base = std::min(sp.base, x[1] - 0.5 * dx);
    sp.x0 = std::min(sp.x0, x[0] - 0.5 * dx);
    sp.x1 = std::max(sp.x1, x[0] + 0.5 * dx);
  }
  return sp;
}

/// The soil's first row under the footing: the particles under its width within one spacing below its base.
inline std::vector<Index> first_row_under(const Simulation<Dim>& s, Real dx) {
  const auto [base, x0, x1] = footing_span(s, dx);
  const auto& p = s.soils()[0].particles;
  std::vector<Index> row;
  for (Index i = 0; i < p.size(); ++i)
    if (p.x[i][0] > x0 && p.x[i][0] < x1 && p.x[i][1] < base && p.x[i][1] > base - dx) row.push_back(i);
  return row;
}

/// Mean -sigma_yy of the soil's first row under the footing.
inline Real soil_pressure_below(const Simulation<Dim>& s, Real dx) {
  const auto& p = s.soils()[0].particles;
  const auto row = first_row_under(s, dx);
  Real sum = 0.0;
  for (const Index i : row) sum -= p.stress[i](1, 1);
  return row.empty() ? std::nan("") : sum / static_cast<Real>(row.size());
}

/// How a rough footing's base holds the soil under it ([check] base_contact).
/// - `bonded`: the soil's first row under the base is bonded to the footing when the push begins
///   (Simulation::bond): it moves with the footing, so that there is no relative motion at the base, the
///   condition a perfectly rough footing stands for in the exact solutions (Prandtl's rigid wedge, the exact rough
///   N_gamma), as prescribed velocities on the contact nodes do in finite elements. The force that holds the row is
///   part of the footing's reaction, and the row's own weight is not.
/// - `wall`: the footing's particles alone, a no-slip wall whose pairs grip the soil only through the kernel: at
///   dx = 0.01 m two thirds of the first row under a 7-particle footing slip out from under it (NOTES.md).
enum class Contact { wall, bonded };
inline Contact base_contact(const io::Config& chk) {
  return chk.choice("base_contact", {"wall", "bonded"}) == "bonded" ? Contact::bonded : Contact::wall;
}
/// How a run's base held the soil, for the report's notes.
inline std::string contact_note(std::size_t bonded) {
  return bonded > 0 ? fmt::format("base: the soil's first row under the footing ({} particles) bonded to it", bonded)
                    : "base: the footing's particles alone (no-slip wall pairs)";
}
/// Where the core and first row of Series::core_velocity and Series::base_stuck are measured from.
inline std::string motion_note(std::size_t bonded) {
  return bonded > 0 ? " (measured below the bonded first row, which moves with the footing by construction: the "
                      "first row here is the soil's second)"
                    : "";
}

/// Vertical force on the footing from the soil particles beside it (above its base), per unit footing width [Pa].
inline Real pressure_from_beside(const Simulation<Dim>& s, Real dx, Real B) {
  const auto& rs = s.boundaries().back().soil_reaction;
  const auto& p = s.soils()[0].particles;
  if (rs.empty() || rs[0].size() != static_cast<std::size_t>(p.size()))
    throw std::logic_error("the footing's reaction per soil particle is not recorded (record_force, initialise())");
  const Real base = footing_span(s, dx).base;
  Real f = 0.0;
  for (Index i = 0; i < p.size(); ++i)
    if (p.x[i][1] > base) f += rs[0][static_cast<std::size_t>(i)][1];
  return f / B;
}

/// The soil's motion under the footing (Series::core_velocity, Series::base_stuck), and how many particles each
/// is over. The regions' edges fall on particle columns and rows at some spacings (B/4 = 1.75 dx at dx = 0.01 m
/// is clear of them, 3.5 dx at 0.005 m is not): a particle within 1e-6 dx of an edge counts as inside the core and
/// outside the first row, the footing's edges, so that both regions are symmetric about the axis whatever the
/// rounding. NaN where a region is empty or the footing is at rest.
struct MotionUnder {
  Real core_velocity = 0.0, base_stuck = 0.0;
  int core_particles = 0, row_particles = 0;
};
inline MotionUnder motion_under(const Simulation<Dim>& s, Real dx, Real B, Real contact_depth) {
  auto [base, x0, x1] = footing_span(s, dx);
  base -= contact_depth;  // below a bonded row, which moves with the footing by construction
  const auto& foot = s.boundaries().back();
  const Real V = foot.velocity.norm();
  const Real xc = 0.5 * (x0 + x1), eps = 1e-6 * dx;
  const auto& p = s.soils()[0].particles;
  MotionUnder m;
  Real core = 0.0;
  int stuck = 0;
  for (Index i = 0; i < p.size(); ++i) {
    const auto& x = p.x[i];
    if (x[1] >= base) continue;
    if (std::abs(x[0] - xc) <= 0.25 * B + eps && x[1] >= base - 0.25 * B - eps) {
      core += p.v[i].dot(foot.velocity);
      ++m.core_particles;
    }
    if (x[0] > x0 + eps && x[0] < x1 - eps && x[1] > base - dx) {
      stuck += (p.v[i] - foot.velocity).norm() < 0.5 * V ? 1 : 0;
      ++m.row_particles;
    }
  }
  const Real nan = std::nan("");
  m.core_velocity = m.core_particles > 0 && V > 0.0 ? core / (m.core_particles * V * V) : nan;
  m.base_stuck = m.row_particles > 0 && V > 0.0 ? static_cast<Real>(stuck) / m.row_particles : nan;
  return m;
}

/// Highest soil particle outside the footing's width [m] (the footing moves vertically only).
inline Real highest_beside(const Simulation<Dim>& s, Real dx) {
  const Span f = footing_span(s, dx);
  Real top = -1e300;
  for (const auto& x : s.soils()[0].particles.x)
    if (x[0] < f.x0 || x[0] > f.x1) top = std::max(top, x[1]);
  return top;
}

/// Width spanned by the footing's bottom row of particles.
inline Real footing_width(const Simulation<Dim>& sim, Real dx) {
  const auto& f = sim.boundaries().back().particles;
  Real ymin = 1e300;
  for (const auto& x : f.x) ymin = std::min(ymin, x[1]);
  int bottom = 0;
  for (const auto& x : f.x) bottom += std::abs(x[1] - ymin) < 1e-9 ? 1 : 0;
  return bottom * dx;
}

/// The shape every footing case needs: one Drucker-Prager [[soil]] set and the footing as the last
/// [[boundary]] with record_force = true, whose bottom row spans [check] footing_width. Returns the soil's
/// parameters.
inline DruckerPragerParams check_footing_scene(const io::Config& config, const Simulation<Dim>& sim, Real dx, Real B,
                                               const std::string& case_name) {
  if (sim.soils().size() != 1 || sim.boundaries().empty() || !sim.boundaries().back().record_force)
    config.fail("boundary", case_name +
                                " needs one [[soil]] set and the footing as the last [[boundary]], with "
                                "record_force = true");
  if (!std::holds_alternative<DruckerPrager>(sim.soils()[0].material))
    config.fail("soil", case_name + " needs model = \"drucker_prager\"");
  const Real width = footing_width(sim, dx);
  if (std::abs(width - B) > 1e-9)
    config.table("check").fail("footing_width",
                               fmt::format("the footing's bottom row spans {} m at dx = {} m, not B", width, dx));
  return std::get<DruckerPrager>(sim.soils()[0].material).params();
}

/// Mean of `v` over the samples whose settlement lies in [w0 B, w1 B]; NaN if there are none.
inline Real window_mean(const Series& r, const std::vector<Real>& v, Real B, const std::vector<Real>& window) {
  Real sum = 0.0;
  int n = 0;
  for (std::size_t j = 0; j < r.s.size(); ++j)
    if (r.s[j] >= window[0] * B && r.s[j] <= window[1] * B) {
      sum += v[j];
      ++n;
    }
  return n > 0 ? sum / n : std::nan("");
}

/// The energy budget up to settlement `s_end`: the footing's work, the moving sets' energy gain, and the largest
/// rise of (gain - work) over any stretch of the push, energy that nothing supplied (zero for a scheme that only
/// dissipates; the time integration's error makes it slightly positive).
struct Budget {
  Real work = 0.0, gain = 0.0, created = 0.0;
};
inline Budget energy_budget(const Series& r, Real s_end) {
  Budget b;
  Real lowest = 0.0;  // the lowest (gain - work) so far
  for (std::size_t j = 0; j < r.s.size() && r.s[j] <= s_end; ++j) {
    const Real e = r.energy_gain[j] - r.work[j];
    lowest = std::min(lowest, e);
    b.created = std::max(b.created, e - lowest);
    b.work = r.work[j];
    b.gain = r.energy_gain[j];
  }
  return b;
}

/// Push the footing (moving at its prescribed velocity from the current time) until `end_time`, sampling
/// every `every` seconds; settlement counts from `t0`. With Contact::bonded the soil's first row under the base
/// is bonded to the footing first. Writes the particles once the settlement reaches `snapshot_s` (if a file is
/// given). If the state becomes invalid (NaN, a particle leaving the domain) the series so far is returned with
/// the solver's message in `stopped`.
inline Series push(Simulation<Dim>& sim, Contact contact, Real t0, Real end_time, Real every, Real dx, Real B,
                   const std::filesystem::path& snapshot_file, Real snapshot_s, const std::string& header,
                   const std::function<void(const ProgressInfo&)>& progress) {
  const Real contact_depth = contact == Contact::bonded ? dx : 0.0;
  Series r;
  if (contact == Contact::bonded) {
    auto row = first_row_under(sim, dx);
    r.bonded = row.size();
    sim.bond(sim.boundaries().size() - 1, 0, std::move(row));
  }
  const Real V = -sim.boundaries().back().velocity[1];
  Real surface = -1e300;  // the soil's highest particle when the push begins
  for (const auto& x : sim.soils()[0].particles.x) surface = std::max(surface, x[1]);
  auto energy = [](const Simulation<Dim>& s) { return s.kinetic_energy() + s.elastic_energy() + s.potential_energy(); };
  const Real energy0 = energy(sim);
  Real work = 0.0, t_prev = sim.time(), f_prev = sim.boundaries().back().force[1];
  std::vector<Observer<Dim>> obs;
  obs.push_back({0.0, [&](const Simulation<Dim>& s) {  // every step: the footing's work, by the trapezoidal rule
                   const Real f = s.boundaries().back().force[1];
                   work += 0.5 * (f + f_prev) * V * (s.time() - t_prev);
                   f_prev = f;
                   t_prev = s.time();
                 }});
  obs.push_back({every, [&](const Simulation<Dim>& s) {
                   r.s.push_back(V * (s.time() - t0));
                   r.q.push_back(s.boundaries().back().force[1] / B);
                   r.q_soil.push_back(soil_pressure_below(s, dx));
                   r.q_beside.push_back(pressure_from_beside(s, dx, B));
                   r.heave.push_back(highest_beside(s, dx) - surface);
                   r.work.push_back(work);
                   r.energy_gain.push_back(energy(s) - energy0);
                   const auto m = motion_under(s, dx, B, contact_depth);
                   r.core_velocity.push_back(m.core_velocity);
                   r.base_stuck.push_back(m.base_stuck);
                 }});
  bool written = snapshot_file.empty();
  auto snapshot = [&](const Simulation<Dim>& s, const char* when) {
    written = true;
    const auto& p = s.soils()[0].particles;
    const auto& foot = s.boundaries().back();
    std::ofstream out(snapshot_file);
    out << fmt::format(
        "# {}, dx = {} m, t = {:.4f} s, B = {} m{}\nset,x_m,y_m,plastic_shear_strain,vx_m_s,vy_m_s,p_Pa\n", header, dx,
        s.time(), B, when);
    for (Index i = 0; i < p.size(); ++i)
      out << fmt::format("soil,{},{},{},{},{},{}\n", p.x[i][0], p.x[i][1], p.plastic_strain[i], p.v[i][0], p.v[i][1],
                         -p.stress[i].trace() / 3.0);
    for (Index i = 0; i < foot.particles.size(); ++i)
      out << fmt::format("footing,{},{},0,{},{},{}\n", foot.particles.x[i][0], foot.particles.x[i][1], foot.velocity[0],
                         foot.velocity[1], -foot.particles.stress[i].trace() / 3.0);
  };
  obs.push_back({0.0, [&](const Simulation<Dim>& s) {
                   if (!written && V * (s.time() - t0) >= snapshot_s) snapshot(s, "");
                 }});
  try {
    run_until<Dim>(sim, end_time, obs, progress);
  } catch (const SimulationError& e) {  // keep what was measured up to here; the checks report the stop
    r.stopped = e.what();
    sim.restore_last_good();
    if (!written) snapshot(sim, " (the last good step before the run stopped)");
  }
  return r;
}

/// The pressure series as CSV, headed with `header` (which must carry "c = ... Pa" and "dx = ... m").
inline void write_series(const std::filesystem::path& file, const Series& r, Real B, Real c_ref,
                         const std::string& header) {
  std::ofstream csv(file);
  csv << "# " << header
      << fmt::format(
             ", B = {} "
             "m\nsettlement_m,s_over_B,q_Pa,q_over_ref,q_soil_Pa,heave_m,q_beside_Pa,footing_work_J_m,energy_gain_J_"
             "m,core_velocity,base_stuck\n",
             B);
  for (std::size_t j = 0; j < r.s.size(); ++j)
    csv << fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", r.s[j], r.s[j] / B, r.q[j], r.q[j] / c_ref, r.q_soil[j],
                       r.heave[j], r.q_beside[j], r.work[j], r.energy_gain[j], r.core_velocity[j], r.base_stuck[j]);
}

}  // namespace sph::verify::footing
