/// sheet_pile_seepage (paper §6.2, Table 6): water seeps under a sheet pile from a high upstream reservoir through
/// a saturated sand layer held in place. At steady state the SPH discharge per unit width and the mean upward
/// gradient in Terzaghi's prism beside the pile are compared with the independent finite-volume solution of
/// Laplace's equation for the total head on the same section (analytic/steady_seepage.hpp). Both are normalised
/// by the head difference between the two free surfaces at the same instant, which the steady solution is linear
/// in. The report also gives the SPH head field against the reference's, and Terzaghi's factor of safety
/// against heave at the paper's head.
#include "cases.hpp"
#include "convergence.hpp"
#include "net_strain.hpp"
#include "reservoir.hpp"
#include "steady_seepage.hpp"

#include <sph/io/scene.hpp>
#include <sph/scheme/driver.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace sph::verify {
namespace {

constexpr int Dim = 2;
/// The net strain's fit reaches the neighbours within 1.5 dx at the start: the first ring of the soil's lattice
/// (8 particles), so that it is as local as the lattice allows.
constexpr Real kNetStrainReach = 1.5;

struct Rect {
  Real x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

struct Sample {
  Real t = 0, level_up = 0, level_down = 0;
  Real discharge = 0;  ///< Darcy flux under the pile times its height [m^2/s]
  Real prism = 0;      ///< mean upward Darcy flux in the prism / k
  Real head() const { return level_up - level_down; }
};

/// One resolution level of the fixed-skeleton run.
struct Level {
  Real dx = 0, dt = 0;
  std::vector<Sample> series{};
  Index water = 0, soil = 0;
  Real pile_force = 0, head_error = 0;
};

/// One output time of a coupled run: the soil surface's rise [m] (top particle row, from its start).
struct HeaveSample {
  Real t = 0;
  Real near = 0;      ///< largest rise downstream within D of the pile
  Real far = 0;       ///< largest rise downstream beyond 3D from the pile
  Real upstream = 0;  ///< mean rise upstream (negative: settlement)
  Real strain = 0;    ///< largest accumulated plastic shear strain
  Real head = 0;      ///< head difference between the free surfaces [m]
};

/// What a coupled run is for: the paper's boiling run (checked: heave, strain under the tip), the no-heave control
/// (checked: no rise), or one run of the head sweep that brackets the onset of heave (reported).
enum class CoupledKind { heave, control, sweep };

/// A coupled run: the skeleton free, at one head difference.
struct CoupledRun {
  Real head = 0;  ///< m
  CoupledKind kind = CoupledKind::heave;
  std::vector<HeaveSample> series{};
  std::string stopped{};  ///< the solver's message if the run stopped early
  int recycled = 0;       ///< water particles moved from the downstream surface to the upstream one
  int added = 0;          ///< free-water particles added upstream where the recycled ones fell short
  /// Where one strain measure concentrates at the end: its largest value and the centroid of the particles with
  /// the largest values (the most-strained `strain_fraction` of the soil).
  struct Concentration {
    Real max = 0;
    Vec<Dim> at = Vec<Dim>::Zero();
    std::size_t count = 0;
  };
  Concentration plastic{};  ///< accumulated plastic shear strain (sums strain that was later undone)
  Concentration net{};      ///< maximum shear strain of the net deformation since the start (harness/net_strain.hpp)
};

/// Mean of a quantity over the window [t0, t1] of a series.
template <class F>
Real window_mean(const std::vector<Sample>& series, Real t0, Real t1, F&& value) {
  Real s = 0;
  int n = 0;
  for (const auto& smp : series)
    if (smp.t >= t0 - 1e-9 && smp.t <= t1 + 1e-9) {
      s += value(smp);
      ++n;
    }
  return n > 0 ? s / n : std::nan("");
}

class SheetPileSeepage final : public Case {
 public:
  void setup(const io::Config& config, const io::Config& tier, const RunContext&) override {
    config_ = config;
    const auto chk = config.table("check");
    auto numbers = [&](std::string_view key, std::size_t n) {
      auto v = chk.reals(key);
      if (v.size() != n) chk.fail(key, fmt::format("needs {} numbers", n));
      return v;
    };
    const auto soil = numbers("soil", 4);
    soil_ = {soil[0], soil[1], soil[2], soil[3]};
    const auto pile = numbers("pile", 2);
    pile_ = {pile[0], pile[1]};
    if (!(soil_.x1 > soil_.x0 && soil_.y1 > soil_.y0)) chk.fail("soil", "needs x1 > x0 and y1 > y0");
    if (!(pile_[0] > soil_.x0 && pile_[1] > pile_[0] && pile_[1] < soil_.x1))
      chk.fail("pile", "its faces must lie inside the layer, upstream face first");
    D_ = chk.real("embedment", io::Bounds::open(0.0, soil_.y1 - soil_.y0));
    up0_ = chk.real("upstream_level", io::Bounds::positive());
    down0_ = chk.real("downstream_level", io::Bounds::positive());
    if (!(up0_ > down0_)) chk.fail("upstream_level", "must be above downstream_level (water flows under the pile)");
    if (!(down0_ >= soil_.y1)) chk.fail("downstream_level", "must be at or above the soil surface");
    q_tol_ = chk.real("discharge_tolerance", io::Bounds::positive());
    i_tol_ = chk.real("prism_tolerance", io::Bounds::positive());
    ref_dx_ = chk.real("reference_dx", io::Bounds::positive());
    const auto cc = chk.table("coupled");
    coupled_dt_ = cc.real("dt", io::Bounds::positive());
    coupled_end_ = cc.real("end", io::Bounds::positive());
    heave_min_ = cc.real("heave_min", io::Bounds::positive());
    control_max_ = cc.real("control_max", io::Bounds::positive());
    tip_distance_ = cc.real("tip_distance", io::Bounds::positive());
    strain_fraction_ = cc.real("strain_fraction", io::Bounds::half_open(0.0, 1.0));
    const Real control_safety = cc.real("control_safety", io::Bounds::positive());
    coupled_every_ = cc.real("series_every", io::Bounds::positive());
    hold_every_ = cc.real("hold_levels_every", io::Bounds::non_negative());
    for (const Real t : cc.reals("snapshots", io::Bounds::non_negative())) snapshot_times_.push_back(t);
    const Real dx = tier.real("dx", io::Bounds::positive());
    end_ = tier.real("end", io::Bounds::positive());
    auto window = tier.reals("window", io::Bounds::non_negative());
    if (window.size() != 2 || !(window[1] > window[0])) tier.fail("window", "needs [t0, t1] with t1 > t0");
    window_ = {window[0], window[1]};
    if (end_ < window_[1] - 1e-12) tier.fail("end", fmt::format("must reach the end of the window, {} s", window_[1]));
    auto scene = io::build_scene<Dim>(config, dx);
    levels_.push_back({dx, scene.sim->dt()});
    for (const Real f : tier.reals("refinement", io::Bounds::positive())) {
      if (!(f < levels_.back().dx))
        tier.fail("refinement", fmt::format("{} m is not finer than {} m", f, levels_.back().dx));
      levels_.push_back({f, scene.sim->dt() * f / dx});  // the CFL number of the case file's dt kept
    }
    const auto& sim = *scene.sim;
    if (sim.soils().size() != 1 || sim.fluids().size() != 1 || !sim.soils()[0].seepage.enabled())
      config.fail("soil", "sheet_pile_seepage needs one [[soil]] with [soil.seepage] and one [[fluid]]");
    if (!sim.soils()[0].fixed) config.fail("soil", "the steady-seepage check needs fixed = true (a held skeleton)");
    series_every_ = scene.output.series_every;
    if (!(series_every_ > 0.0)) config.fail("output", "series_every must be > 0: the checks average the series");
    k_ = sim.soils()[0].seepage.permeability;
    rho_w_ = sim.fluids()[0].water.rho0();
    rho_sat_ = sim.soils()[0].rho0 + sim.soils()[0].seepage.porosity * rho_w_;  // partial density + pore water
    g_ = sim.gravity().norm();
    // The reference: unit head and permeability, so that Q / (k h) and i / h are its outputs.
    section_ = {soil_.x1 - soil_.x0,
                soil_.y1 - soil_.y0,
                0.5 * (pile_[0] + pile_[1]) - soil_.x0,
                pile_[1] - pile_[0],
                D_,
                1.0,
                1.0};
    try {
      reference_ = analytic::solve_sheet_pile(section_, ref_dx_);
    } catch (const std::invalid_argument& e) {
      chk.fail("reference_dx", e.what());
    }
    // Heads are whole numbers of particle layers above the downstream water (the reservoir is a lattice block).
    auto layers = [&](Real h) { return std::floor(h / dx + 1e-9) * dx; };
    auto heads = [&](std::string_view key) {  // read (and checked) whether or not the tier runs them
      const auto list = cc.reals(key, io::Bounds::positive());
      for (const Real h : list) {
        if (h > up0_ - down0_ + 1e-12)
          cc.fail(key, fmt::format("{} m exceeds the upstream water, upstream_level - downstream_level = {} m", h,
                                   up0_ - down0_));
        if (std::abs(layers(h) - h) > 1e-9)
          cc.fail(key, fmt::format("{} m is not a whole number of layers of dx = {} m", h, dx));
      }
      return list;
    };
    const auto heave_heads = heads("heads");
    const auto sweep_heads = cc.has("sweep") ? heads("sweep") : std::vector<Real>{};
    for (const auto& run : tier.strings("coupled")) {
      if (run == "heave") {
        for (const Real h : heave_heads) coupled_.push_back({h, CoupledKind::heave});
      } else if (run == "sweep") {
        if (sweep_heads.empty()) cc.fail("sweep", "the tier runs the head sweep: give its heads, sweep = [...] m");
        for (const Real h : sweep_heads) coupled_.push_back({h, CoupledKind::sweep});
      } else if (run == "control") {
        // The control head: Terzaghi's factor of safety i_c / i_prism at least control_safety (from the reference),
        // rounded down to whole layers, so that F >= control_safety.
        const Real h = layers(critical_gradient() / (control_safety * reference_.prism_gradient));
        if (!(h > 0.0))
          cc.fail("control_safety", fmt::format("{} needs a head below one layer, {} m", control_safety, dx));
        coupled_.push_back({h, CoupledKind::control});
      } else
        tier.fail("coupled", fmt::format("unknown run '{}': the runs are \"heave\", \"control\" and \"sweep\"", run));
    }
  }

  void run(const RunContext& ctx) override {
    for (std::size_t k = 0; k < levels_.size(); ++k) run_level(levels_[k], ctx, k);
    write_reference(ctx);
    for (std::size_t k = 0; k < coupled_.size(); ++k) run_coupled(coupled_[k], ctx, k);
  }

  Real critical_gradient() const { return (rho_sat_ - rho_w_) / rho_w_; }

  /// The skeleton free at the first level's spacing: heave beside the pile, strain under its tip.
  void run_coupled(CoupledRun& r, const RunContext& ctx, std::size_t k) {
    dx_ = levels_.front().dx;
    auto scene = io::build_scene<Dim>(*config_, dx_);
    auto& sim = *scene.sim;
    sim.set_time_step(coupled_dt_);
    auto& S = sim.soils()[0];
    S.fixed = false;
    drain_above(sim.fluids()[0], pile_[0], down0_ + r.head, dx_);  // the upstream reservoir starts at h
    initial_state(sim, down0_ + r.head);
    // Geostatic effective stress under the buoyant weight: sigma'_v = -gamma' d, sigma'_h = K0 sigma'_v.
    const Real n = S.seepage.porosity;
    const Real gamma_b = (S.rho0 - (1.0 - n) * rho_w_) * g_;
    const auto& dp = std::get<DruckerPrager>(S.material).params();
    const Real K0 = dp.nu / (1.0 - dp.nu);
    auto& s = S.particles;
    for (Index i = 0; i < s.size(); ++i) {
      const Real sv = -gamma_b * (soil_.y1 - s.x[i][1]);
      s.stress[i] = Tensor3::Zero();
      s.stress[i].diagonal() << K0 * sv, sv, K0 * sv;
      s.pressure[i] = -s.stress[i].trace() / 3.0;
    }
    sim.initialise();
    const auto x0 = s.x;
    auto net_strain = [&](const std::vector<Vec<Dim>>& x) {
      return max_shear_strain<Dim>(x0, x, kNetStrainReach * dx_);
    };
    std::vector<Index> top;  // the soil's top particle row
    for (Index i = 0; i < s.size(); ++i)
      if (x0[i][1] > soil_.y1 - dx_) top.push_back(i);
    auto heave = [&](const Simulation<Dim>& sm) {
      const auto& q = sm.soils()[0].particles;
      HeaveSample h;
      h.t = sm.time();
      Real up_sum = 0;
      int up_n = 0;
      for (const Index i : top) {
        const Real rise = q.x[i][1] - x0[i][1];
        const Real x = x0[i][0];
        if (x > pile_[1] && x < pile_[1] + D_) h.near = std::max(h.near, rise);
        if (x > pile_[1] + 3.0 * D_) h.far = std::max(h.far, rise);
        if (x < pile_[0]) {
          up_sum += rise;
          ++up_n;
        }
      }
      h.upstream = up_n > 0 ? up_sum / up_n : 0.0;
      for (Index i = 0; i < q.size(); ++i) h.strain = std::max(h.strain, q.plastic_strain[i]);
      const auto& w = sm.fluids()[0].particles;
      h.head = level(w, soil_.x0, pile_[0]) - level(w, pile_[1], soil_.x1);
      return h;
    };
    const std::string tag = coupled_tag(r);
    std::vector<Observer<Dim>> obs;
    obs.push_back({coupled_every_, [&](const Simulation<Dim>& sm) { r.series.push_back(heave(sm)); }});
    std::size_t next_snapshot = 0;
    obs.push_back({coupled_every_, [&](const Simulation<Dim>& sm) {
                     while (next_snapshot < snapshot_times_.size() &&
                            sm.time() >= snapshot_times_[next_snapshot] - 1e-9) {
                       const auto net = net_strain(sm.soils()[0].particles.x);
                       write_particles(ctx.out_dir / fmt::format("coupled_{}_t{:05.2f}.csv", k, sm.time()), sm, &net);
                       ++next_snapshot;
                     }
                   }});
    auto progress = [&](const ProgressInfo& pi) {
      ctx.progress((static_cast<double>(k) + pi.time / coupled_end_) / static_cast<double>(coupled_.size()),
                   fmt::format("{}: t = {:.2f} / {} s, {:.0f} steps/s, {} particles recycled, {} added", tag, pi.time,
                               coupled_end_, pi.steps_per_second, r.recycled, r.added));
    };
    try {
      if (hold_every_ > 0.0) {  // in stretches of hold_every, the levels restored between them
        bool first = true;
        while (sim.time() < coupled_end_ - 1e-9) {
          run_until<Dim>(sim, std::min(coupled_end_, sim.time() + hold_every_), obs, progress, first);
          first = false;
          const auto [moved, added] = hold_levels(sim, down0_ + r.head);
          r.recycled += moved;
          r.added += added;
        }
      } else
        run_until<Dim>(sim, coupled_end_, obs, progress);
    } catch (const SimulationError& e) {  // keep what was measured; the checks report the stop
      r.stopped = e.what();
      sim.restore_last_good();
      const auto net = net_strain(s.x);
      write_particles(ctx.out_dir / fmt::format("coupled_{}_stopped.csv", k), sim, &net);
    }
    r.plastic = concentration(s.x, s.plastic_strain);
    const auto net = net_strain(s.x);  // once for the check and the end snapshot
    r.net = concentration(s.x, net);
    write_particles(ctx.out_dir / fmt::format("coupled_{}_end.csv", k), sim, &net);
    std::ofstream csv(ctx.out_dir / fmt::format("heave_{}.csv", k));
    csv << fmt::format(
        "# {}, dx = {} m, D = {} m\nt_s,rise_near_m,rise_far_m,rise_upstream_m,max_plastic_strain,head_m\n", tag, dx_,
        D_);
    for (const auto& h : r.series)
      csv << fmt::format("{},{},{},{},{},{}\n", h.t, h.near, h.far, h.upstream, h.strain, h.head);
  }

  /// Holds both free surfaces (REFERENCE.md case 5: the head is constant), as an overflow weir downstream that
  /// feeds the reservoir upstream: free-water particles whose centre has risen above the downstream level are moved,
  /// highest first, onto the lowest columns of the upstream reservoir (not the two beside the wall and the pile, and
  /// at least 0.9 dx from any water particle) while the new particle sits at or below `upstream_level` (so both
  /// surfaces stay within dx/2 of their levels);
  /// each takes the mean velocity of the upstream surface row and the free-surface density rho0 (and keeps its mass:
  /// water of the soil's surface ramp carries n_a rho0 dx^2). Where they do not fill the reservoir to its level (the
  /// heaving soil takes water into its pores), new free-water particles (rho0 dx^2) are added the same way: the
  /// reservoir is an open constant-head tank, so the water in the domain is not of constant mass. Returns how many
  /// particles were moved and how many added.
  std::pair<int, int> hold_levels(Simulation<Dim>& sim, Real upstream_level) const {
    auto& F = sim.fluids()[0];
    auto& w = F.particles;
    const auto top_particle = column_tops(w, soil_.x0, pile_[0]);
    std::vector<Real> top(top_particle.size(), -1e300);
    for (std::size_t c = 0; c < top.size(); ++c)
      if (top_particle[c] >= 0) top[c] = w.x[top_particle[c]][1];
    Vec<Dim> v_surface = Vec<Dim>::Zero();
    int n_surface = 0;
    for (const Index i : top_particle)
      if (i >= 0) {
        v_surface += w.v[i];
        ++n_surface;
      }
    if (n_surface > 0) v_surface /= n_surface;
    std::vector<Index> spill;
    for (Index i = 0; i < w.size(); ++i)  // free water (not the pore water of a heaved soil) above the level
      if (w.x[i][0] > pile_[1] && w.x[i][0] < soil_.x1 && w.x[i][1] > down0_ + 1e-9 && F.porosity_of(i) > 0.9)
        spill.push_back(i);
    std::sort(spill.begin(), spill.end(), [&](Index a, Index b) { return w.x[a][1] > w.x[b][1]; });
    // The next place on the upstream surface: dx above the lowest column top (the columns beside the wall and the
    // pile left out: a particle dropped there was pushed into them), at least 0.9 dx from every water particle;
    // none once the reservoir is full (its surface within dx/2 of the level).
    auto next_place = [&]() -> std::optional<std::pair<std::size_t, Vec<Dim>>> {
      std::vector<std::size_t> order;
      for (std::size_t c = 1; c + 1 < top.size(); ++c)
        if (top[c] > -1e299) order.push_back(c);
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return top[a] < top[b]; });
      for (const std::size_t c : order) {
        const Vec<Dim> x(soil_.x0 + (static_cast<Real>(c) + 0.5) * dx_, top[c] + dx_);
        if (x[1] > upstream_level + 1e-9) return std::nullopt;
        bool clear = true;
        for (Index j = 0; j < w.size() && clear; ++j) clear = (w.x[j] - x).norm() >= 0.9 * dx_;
        if (clear) return std::make_pair(c, x);
      }
      return std::nullopt;
    };
    const Real rho0 = F.water.density(0.0);
    auto put = [&](Index i, const std::pair<std::size_t, Vec<Dim>>& place) {  // particle i onto the surface there
      w.x[i] = place.second;
      w.v[i] = v_surface;
      w.rho[i] = rho0;
      top[place.first] = place.second[1];
    };
    int moved = 0;
    for (const Index i : spill) {
      const auto place = next_place();
      if (!place) break;
      put(i, *place);
      ++moved;
    }
    int added = 0;
    while (const auto place = next_place()) {  // the inflow: top the reservoir up to its level
      put(w.add(place->second, rho0 * std::pow(dx_, Dim), rho0), *place);
      ++added;
    }
    return {moved, added};
  }

  /// Terzaghi's factor of safety against heave at head h: i_c / i_prism, the prism gradient from the reference.
  Real safety_factor(Real head) const { return critical_gradient() / (reference_.prism_gradient * head); }

  std::string coupled_tag(const CoupledRun& r) const {
    const char* name = r.kind == CoupledKind::control ? "control" : r.kind == CoupledKind::sweep ? "sweep" : "coupled";
    return fmt::format("{} run, h = {:.4g} m (F = {:.2f})", name, r.head, safety_factor(r.head));
  }

  void run_level(Level& lv, const RunContext& ctx, std::size_t k) {
    dx_ = lv.dx;
    auto scene = io::build_scene<Dim>(*config_, lv.dx);
    auto& sim = *scene.sim;
    sim.set_time_step(lv.dt);
    initial_state(sim, up0_);
    sim.initialise();
    const auto& w = sim.fluids()[0].particles;
    lv.water = w.size();
    lv.soil = sim.soils()[0].particles.size();
    write_particles(ctx.out_dir / fmt::format("particles_start_{}.csv", k), sim);
    auto& series = lv.series;
    // The fluxes are averaged over each output interval (every step), as in falling_head: a single instant would
    // sample the WCSPH pressure noise; the levels are read at the output time.
    std::array<Real, 2> sum{};
    int count = 0;
    std::vector<Observer<Dim>> obs;
    obs.push_back({0.0, [&](const Simulation<Dim>& sm) {
                     const auto f = fluxes(sm);
                     sum[0] += f[0];
                     sum[1] += f[1];
                     ++count;
                   }});
    obs.push_back({series_every_, [&](const Simulation<Dim>& sm) {
                     Sample smp;
                     smp.t = sm.time();
                     const auto& p = sm.fluids()[0].particles;
                     smp.level_up = level(p, soil_.x0, pile_[0]);
                     smp.level_down = level(p, pile_[1], soil_.x1);
                     smp.discharge = count > 0 ? sum[0] / count : fluxes(sm)[0];
                     smp.prism = count > 0 ? sum[1] / count : fluxes(sm)[1];
                     sum = {};
                     count = 0;
                     series.push_back(smp);
                   }});
    run_until<Dim>(sim, end_, obs, [&](const ProgressInfo& pi) {
      ctx.progress((static_cast<double>(k) + pi.time / pi.end_time) / static_cast<double>(levels_.size()),
                   fmt::format("fixed skeleton, dx = {} m: t = {:.2f} / {} s, {:.0f} steps/s, ETA {:.0f} s", lv.dx,
                               pi.time, pi.end_time, pi.steps_per_second, pi.eta_seconds));
    });
    lv.pile_force = sim.boundaries()[pile_set(sim)].force[0];
    lv.head_error = head_field_error(sim);
    write(ctx, sim, lv, k);
  }

  void evaluate(CheckList& checks) override {
    const Real t0 = window_[0], t1 = window_[1], tm = 0.5 * (t0 + t1);
    auto q_ratio = [&](const Sample& s) { return s.discharge / (k_ * s.head()); };
    auto i_ratio = [&](const Sample& s) { return s.prism / s.head(); };
    const std::string ref = fmt::format(
        "finite-volume solution of Laplace's equation on the same section (analytic/steady_seepage.hpp, grid {} m)",
        ref_dx_);
    const std::string when = fmt::format("mean over t = {}-{} s", t0, t1);
    std::vector<Real> q_err, i_err, spacings;
    for (const auto& lv : levels_) {
      const auto& series = lv.series;
      const std::string tag = fmt::format("dx = {} m", lv.dx);
      const Real q = window_mean(series, t0, t1, q_ratio), i = window_mean(series, t0, t1, i_ratio);
      q_err.push_back(std::abs(q / reference_.discharge - 1.0));
      i_err.push_back(std::abs(i / reference_.prism_gradient - 1.0));
      spacings.push_back(lv.dx);
      checks.relative(fmt::format("discharge Q / (k h) under the pile, {}, {}", tag, when), q, reference_.discharge,
                      q_tol_, "-",
                      ref + fmt::format("; Q = n (v_w - v_s) over x {}-{} m, y {}-{} m times its height (REFERENCE.md "
                                        "case 5: within {:g} %)",
                                        pile_[0], pile_[1], soil_.y0, soil_.y1 - D_, 100.0 * q_tol_));
      checks.relative(fmt::format("Terzaghi's prism gradient i / h, {}, {}", tag, when), i, reference_.prism_gradient,
                      i_tol_, "1/m",
                      ref + fmt::format("; prism depth D = {} m, width D/2 beside the pile; i = mean upward Darcy flux "
                                        "/ k (REFERENCE.md case 5: within {:g} %)",
                                        D_, 100.0 * i_tol_));
      checks.info(fmt::format("Q / (k h), second / first half of the window, {}", tag),
                  window_mean(series, tm, t1, q_ratio) / window_mean(series, t0, tm, q_ratio), "-",
                  fmt::format("steadiness: {:.4f} then {:.4f}", window_mean(series, t0, tm, q_ratio),
                              window_mean(series, tm, t1, q_ratio)));
      checks.info(fmt::format("i / h, second / first half of the window, {}", tag),
                  window_mean(series, tm, t1, i_ratio) / window_mean(series, t0, tm, i_ratio), "-",
                  fmt::format("steadiness: {:.4f} then {:.4f} 1/m", window_mean(series, t0, tm, i_ratio),
                              window_mean(series, tm, t1, i_ratio)));
      // The same discharge from the reservoirs: the upstream level falls at Q / W_up.
      std::vector<Real> ts, ups;
      for (const auto& smp : series)
        if (smp.t >= t0 - 1e-9 && smp.t <= t1 + 1e-9) {
          ts.push_back(smp.t);
          ups.push_back(smp.level_up);
        }
      const Real h_mean = window_mean(series, t0, t1, [](const Sample& smp) { return smp.head(); });
      const Real q_up = -fit_line(ts, ups).slope * (pile_[0] - soil_.x0);
      checks.info(fmt::format("discharge from the upstream level's fall, Q / (k h), {}", tag), q_up / (k_ * h_mean),
                  "-",
                  "W_up (-d level/dt), the level from the top particle row: it falls ~0.3 mm over the window, so "
                  "this is a rough cross-check");
      checks.info(fmt::format("mean head difference over the window, {}", tag), h_mean, "m",
                  fmt::format("between the free surfaces; {} m at the start", up0_ - down0_));
      checks.info(fmt::format("RMS of (H_sph - H_ref) / h over the pore water at the end, {}", tag), lv.head_error, "-",
                  "total head p / (rho_w g) + y of the pore water more than 2h below the soil's surface, against the "
                  "reference at the same head");
      checks.info(fmt::format("horizontal force of the water on the pile at the end, {}", tag), lv.pile_force, "N/m",
                  "towards +x (downstream)");
      checks.info(fmt::format("water particles at the end (of constant mass), {}", tag), static_cast<double>(lv.water),
                  "-", "none lost: a particle leaving the domain stops the run");
      checks.info(
          fmt::format("soil particles (fixed), {}", tag), static_cast<double>(lv.soil), "-",
          fmt::format("{} water particles, dt = {} s (Table 6 at dx = 0.01 m: 928 soil, 1678 water)", lv.water, lv.dt));
    }
    if (levels_.size() >= 2) {
      const auto n = levels_.size();
      auto order = [&](const std::vector<Real>& e) {
        return std::log(e[n - 2] / e[n - 1]) / std::log(spacings[n - 2] / spacings[n - 1]);
      };
      checks.info("observed order of the discharge error, last two levels", order(q_err), "-",
                  fmt::format("|error| {:.4f} then {:.4f}", q_err[n - 2], q_err[n - 1]));
      checks.info("observed order of the prism-gradient error, last two levels", order(i_err), "-",
                  fmt::format("|error| {:.4f} then {:.4f}", i_err[n - 2], i_err[n - 1]));
    }
    for (const auto& r : coupled_) evaluate_coupled(r, checks);
    if (std::any_of(coupled_.begin(), coupled_.end(), [](const auto& r) { return r.kind == CoupledKind::sweep; }))
      evaluate_onset(checks);
    const Real i_c = critical_gradient();
    const Real h_paper = up0_ - down0_;
    checks.info(fmt::format("Terzaghi factor of safety against heave at h = {:.3g} m, F = i_c / i_prism", h_paper),
                safety_factor(h_paper), "-",
                fmt::format("i_c = (rho_sat - rho_w) / rho_w = {:.3f}; reference prism gradient {:.4f} h", i_c,
                            reference_.prism_gradient));
    checks.info("head for F = 2", i_c / (2.0 * reference_.prism_gradient), "m", "the head of a no-heave control run");
  }

 private:
  /// Surface rise within D of the pile, at the end and the largest over the run [m].
  static std::pair<Real, Real> near_rise(const CoupledRun& r) {
    Real most = 0;
    for (const auto& h : r.series) most = std::max(most, h.near);
    return {r.series.empty() ? 0.0 : r.series.back().near, most};
  }

  /// The head sweep with the heave and control runs: where between Terzaghi factors of safety heave sets in. A run
  /// heaved if its rise within D of the pile exceeds heave_min dx at the end, and did not if it stayed below
  /// control_max dx throughout (the two checked criteria); runs that stopped early are left out. Reported, not
  /// checked: Terzaghi's prism criterion (F = 1) is itself an approximation of the onset.
  void evaluate_onset(CheckList& checks) const {
    Real heaved_F = 0, quiet_F = std::numeric_limits<Real>::infinity(), heaved_h = 0, quiet_h = 0;
    std::vector<std::string> between;
    for (const auto& r : coupled_) {
      if (!r.stopped.empty()) continue;
      const auto [end, most] = near_rise(r);
      const Real F = safety_factor(r.head);
      if (end > heave_min_ * dx_) {
        if (F > heaved_F) heaved_F = F, heaved_h = r.head;
      } else if (most < control_max_ * dx_) {
        if (F < quiet_F) quiet_F = F, quiet_h = r.head;
      } else
        between.push_back(fmt::format("F = {:.2f}: rise {:.2f} dx at the end", F, end / dx_));
    }
    const std::string partial = between.empty() ? std::string("none between the criteria")
                                                : fmt::format("between the criteria: {}", fmt::join(between, "; "));
    if (heaved_F > 0.0)
      checks.info("heave onset: the largest factor of safety F of a run that heaved", heaved_F, "-",
                  fmt::format("h = {:.4g} m; rise within D > {} dx at the end; Terzaghi's criterion is F = 1; {}",
                              heaved_h, heave_min_, partial));
    if (std::isfinite(quiet_F))
      checks.info("heave onset: the smallest factor of safety F of a run without heave", quiet_F, "-",
                  fmt::format("h = {:.4g} m; rise within D < {} dx throughout; {}; {}", quiet_h, control_max_,
                              heaved_F > 0.0 && quiet_F > heaved_F ? "the onset lies between the two"
                                                                   : "the runs do not bracket the onset",
                              partial));
  }

  void evaluate_coupled(const CoupledRun& r, CheckList& checks) const {
    const std::string tag = coupled_tag(r);
    const Real t_end = r.series.empty() ? 0.0 : r.series.back().t;
    const std::string stop = r.stopped.empty() ? fmt::format("ran to {} s", coupled_end_)
                                               : fmt::format("the run stopped at t = {:.3f} s: {}", t_end, r.stopped);
    Real far_end = 0, up_end = 0;
    if (!r.series.empty()) {
      far_end = r.series.back().far;
      up_end = r.series.back().upstream;
    }
    const auto [near_end, near_max] = near_rise(r);
    const Real tip_x = 0.5 * (pile_[0] + pile_[1]), tip_y = soil_.y1 - D_;
    auto tip_distance = [&](const CoupledRun::Concentration& c) {
      return std::hypot(c.at[0] - tip_x, c.at[1] - tip_y) / D_;
    };
    auto tip_name = [&](const char* measure) {
      return fmt::format("distance from the pile tip of the soil with the largest {} (centroid of {:.0f} %) / D, {}",
                         measure, 100.0 * strain_fraction_, tag);
    };
    auto tip_where = [&](const CoupledRun::Concentration& c, const char* measure) {
      return fmt::format("centroid of {} particles at ({:.3f}, {:.3f}) m, tip at ({:.3f}, {:.3f}) m; largest {} {:.3g}",
                         c.count, c.at[0], c.at[1], tip_x, tip_y, measure, c.max);
    };
    constexpr const char* kNet = "net maximum shear strain";
    constexpr const char* kPlastic = "accumulated plastic shear strain";
    const std::string net_why = fmt::format(
        "the paper's Fig. 22 measure, the maximum shear strain E_1 - E_2 of the particles' net movement since the "
        "start (Green-Lagrange, fitted over the neighbours within {} dx at the start)",
        kNetStrainReach);
    const std::string plastic_why =
        "the accumulated plastic shear strain sums every plastic increment, also of deformation since undone, so it "
        "is reported, not checked (the check until 2026-12-20)";
    if (r.kind == CoupledKind::sweep) {  // reported: the onset of heave is bracketed in evaluate()
      checks.info(fmt::format("surface rise within D of the pile at the end / dx, {}", tag), near_end / dx_, "-",
                  fmt::format("head sweep: heaved if > {} dx, no heave if < {} dx over the run (the heave and "
                              "control criteria); {}",
                              heave_min_, control_max_, stop));
      checks.info(fmt::format("largest surface rise within D of the pile over the run / dx, {}", tag), near_max / dx_,
                  "-", "head sweep");
      checks.info(tip_name(kNet), tip_distance(r.net), "-", "head sweep; " + tip_where(r.net, kNet));
      checks.info(tip_name(kPlastic), tip_distance(r.plastic), "-", "head sweep; " + tip_where(r.plastic, kPlastic));
    } else if (r.kind == CoupledKind::heave) {
      auto& c = checks.at_least(
          fmt::format("surface rise within D of the pile at the end / dx, {}", tag), near_end / dx_, heave_min_, 0.0,
          "-", fmt::format("heave develops downstream: rise > {} dx (REFERENCE.md case 5); {}", heave_min_, stop));
      if (!r.stopped.empty()) c.passed = false;  // an early stop fails whatever was reached (said in the source)
      auto& tip = checks.at_most(
          tip_name(kNet), tip_distance(r.net), 0.0, tip_distance_, "-",
          fmt::format("the maximum shear strain concentrates below the pile tip (paper Fig. 22; REFERENCE.md case 5): "
                      "within {} D; ",
                      tip_distance_) +
              net_why + "; " + tip_where(r.net, kNet) + "; " + stop);
      if (!r.stopped.empty()) tip.passed = false;
      checks.info(tip_name(kPlastic), tip_distance(r.plastic), "-",
                  plastic_why + "; " + tip_where(r.plastic, kPlastic));
    } else {
      auto& c =
          checks.at_most(fmt::format("largest surface rise within D of the pile over the run / dx, {}", tag),
                         near_max / dx_, 0.0, control_max_, "-",
                         fmt::format("no heave at F >= 2: rise < {} dx (REFERENCE.md case 5); {}", control_max_, stop));
      if (!r.stopped.empty()) c.passed = false;
    }
    checks.info(fmt::format("largest rise beyond 3D from the pile at the end / dx, {}", tag), far_end / dx_, "-",
                "heave concentrated beside the pile if this is well below the rise within D");
    checks.info(fmt::format("mean surface rise upstream at the end / dx, {}", tag), up_end / dx_, "-",
                "negative: the upstream surface settles under the downward seepage force");
    if (!r.series.empty())
      checks.info(fmt::format("head difference at the end, {}", tag), r.series.back().head, "m",
                  hold_every_ > 0.0
                      ? fmt::format("{:.4g} m at the start; levels held every {} s, {} water particles recycled from "
                                    "the downstream surface to the upstream one, {} added upstream",
                                    r.head, hold_every_, r.recycled, r.added)
                      : fmt::format("{:.4g} m at the start: the reservoirs are not held at constant levels", r.head));
  }

  /// Level of the free surface over x in (x0, x1): in each column of width dx the highest particle; the mean of
  /// those within dx/2 of their median, plus dx/2 (a particle thrown up moves only its own column, and is left out).
  Real level(const ParticleSet<Dim>& p, Real x0, Real x1) const {
    std::vector<Real> top;
    for (const Index i : column_tops(p, x0, x1))
      if (i >= 0) top.push_back(p.x[i][1]);
    if (top.empty()) return std::nan("");
    std::nth_element(top.begin(), top.begin() + static_cast<std::ptrdiff_t>(top.size() / 2), top.end());
    const Real median = top[top.size() / 2];
    Real sum = 0;
    int n = 0;
    for (const Real y : top)  // the mean of the column tops within dx/2 of the median
      if (std::abs(y - median) <= 0.5 * dx_) {
        sum += y;
        ++n;
      }
    return sum / n + 0.5 * dx_;
  }

  /// The highest particle of each column of width dx over x in (x0, x1), -1 where a column is empty.
  std::vector<Index> column_tops(const ParticleSet<Dim>& p, Real x0, Real x1) const {
    const auto columns = static_cast<std::size_t>(std::max(1.0, std::round((x1 - x0) / dx_)));
    std::vector<Index> top(columns, -1);
    for (Index i = 0; i < p.size(); ++i) {
      const Real x = p.x[i][0];
      if (!(x > x0 && x < x1)) continue;
      const auto c = std::min(columns - 1, static_cast<std::size_t>((x - x0) / dx_));
      if (top[c] < 0 || p.x[i][1] > p.x[top[c]][1]) top[c] = i;
    }
    return top;
  }

  /// Area of particle i's cell [x - dx/2, x + dx/2]^2 inside r, over dx^2.
  Real overlap(const Vec<Dim>& x, const Rect& r) const {
    auto along = [&](Real c, Real lo, Real hi) {
      return std::max(0.0, std::min(c + 0.5 * dx_, hi) - std::max(c - 0.5 * dx_, lo)) / dx_;
    };
    return along(x[0], r.x0, r.x1) * along(x[1], r.y0, r.y1);
  }

  /// {discharge under the pile [m^2/s], mean upward Darcy flux in Terzaghi's prism / k}: area-weighted means of
  /// the Darcy flux n (v_w - v_s) of the pore water over the strip under the pile and over the prism.
  std::array<Real, 2> fluxes(const Simulation<Dim>& sim) const {
    const auto& F = sim.fluids()[0];
    const auto& w = F.particles;
    const Rect strip{pile_[0], soil_.y0, pile_[1], soil_.y1 - D_};
    const Rect prism{pile_[1], soil_.y1 - D_, pile_[1] + 0.5 * D_, soil_.y1};
    Real qx = 0, ws = 0, qy = 0, wp = 0;
    for (Index i = 0; i < w.size(); ++i) {
      const Real a = overlap(w.x[i], strip), b = overlap(w.x[i], prism);
      if (a == 0.0 && b == 0.0) continue;
      const Vec<Dim> q = F.porosity_of(i) * w.v[i];  // the skeleton is fixed: v_s = 0
      qx += a * q[0];
      ws += a;
      qy += b * q[1];
      wp += b;
    }
    if (!(ws > 0.0 && wp > 0.0))
      throw std::runtime_error("sheet_pile_seepage: no water particle under the pile or in Terzaghi's prism");
    return {qx / ws * (strip.y1 - strip.y0), qy / wp / k_};
  }

  std::size_t pile_set(const Simulation<Dim>& sim) const {
    for (std::size_t b = 0; b < sim.boundaries().size(); ++b)
      if (sim.boundaries()[b].particles.name() == "pile") return b;
    config_->fail("boundary", "sheet_pile_seepage needs a [[boundary]] named \"pile\"");
  }

  /// Each side hydrostatic to its own free surface (also below the pile's tip), the water at rest.
  void initial_state(Simulation<Dim>& sim, Real upstream_level) const {
    auto& F = sim.fluids()[0];
    auto& w = F.particles;
    const Real centre = 0.5 * (pile_[0] + pile_[1]);
    for (Index i = 0; i < w.size(); ++i) {
      const Real surface = w.x[i][0] < centre ? upstream_level : down0_;
      const Real p = std::max(0.0, rho_w_ * g_ * (surface - w.x[i][1]));
      w.rho[i] = F.porosity_of(i) * F.water.density(p);
      w.v[i].setZero();
    }
  }

  /// Reference head (per unit head difference) at x by bilinear interpolation of the cell-centred grid; NaN
  /// where a stencil cell is in the pile or x is outside the layer.
  Real reference_head(const Vec<Dim>& x) const {
    const auto& R = reference_;
    const Real u = (x[0] - soil_.x0) / R.spacing - 0.5, v = (x[1] - soil_.y0) / R.spacing - 0.5;
    const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
    if (i < 0 || j < 0 || i + 1 >= R.nx || j + 1 >= R.ny) return std::nan("");
    const Real a = u - i, b = v - j;
    auto at = [&](int ii, int jj) { return R.head[static_cast<std::size_t>(jj * R.nx + ii)]; };
    return (1 - a) * (1 - b) * at(i, j) + a * (1 - b) * at(i + 1, j) + (1 - a) * b * at(i, j + 1) +
           a * b * at(i + 1, j + 1);
  }

  /// Total head of the pore water, relative to the downstream surface [m].
  Real sph_head(const Simulation<Dim>& sim, Index i, Real level_down) const {
    const auto& w = sim.fluids()[0].particles;
    return w.pressure[i] / (rho_w_ * g_) + w.x[i][1] - level_down;
  }

  Real head_field_error(const Simulation<Dim>& sim) const {
    const auto& w = sim.fluids()[0].particles;
    const Real up = level(w, soil_.x0, pile_[0]), down = level(w, pile_[1], soil_.x1), h = up - down;
    Real s = 0;
    int n = 0;
    for (Index i = 0; i < w.size(); ++i) {
      if (w.x[i][1] > soil_.y1 - 2.0 * sim.h()) continue;
      const Real ref = reference_head(w.x[i]);
      if (std::isnan(ref)) continue;
      const Real e = (sph_head(sim, i, down) - ref * h) / h;
      s += e * e;
      ++n;
    }
    return n > 0 ? std::sqrt(s / n) : std::nan("");
  }

  void write(const RunContext& ctx, const Simulation<Dim>& sim, const Level& lv, std::size_t k) const {
    const auto& series = lv.series;
    std::ofstream csv(ctx.out_dir / fmt::format("series_{}.csv", k));
    csv << fmt::format("# sheet pile, fixed skeleton, k = {} m/s, dx = {} m, reference Q/(kh) = {}, i/h = {} 1/m\n", k_,
                       dx_, reference_.discharge, reference_.prism_gradient)
        << "t_s,upstream_level_m,downstream_level_m,h_m,Q_m2_per_s,i_prism,Q_over_kh,i_over_h_per_m\n";
    for (const auto& s : series)
      csv << fmt::format("{},{},{},{},{},{},{},{}\n", s.t, s.level_up, s.level_down, s.head(), s.discharge, s.prism,
                         s.discharge / (k_ * s.head()), s.prism / s.head());
    write_particles(ctx.out_dir / fmt::format("particles_{}.csv", k), sim);
  }

  void write_reference(const RunContext& ctx) const {
    // The reference head per unit h on every second cell (enough for contours).
    const auto& R = reference_;
    std::ofstream rc(ctx.out_dir / "reference_head.csv");
    rc << "# reference total head per unit head difference, cell centres\n"
       << "x_m,y_m,head_per_h\n";
    for (int j = 0; j < R.ny; j += 2)
      for (int i = 0; i < R.nx; i += 2) {
        const Real v = R.head[static_cast<std::size_t>(j * R.nx + i)];
        if (!std::isnan(v))
          rc << fmt::format("{},{},{}\n", soil_.x0 + (i + 0.5) * R.spacing, soil_.y0 + (j + 0.5) * R.spacing, v);
      }
  }

  /// Where `strain` (one value per soil particle at `x`; NaN where it could not be fitted) concentrates.
  CoupledRun::Concentration concentration(const std::vector<Vec<Dim>>& x, const std::vector<Real>& strain) const {
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < strain.size(); ++i)
      if (std::isfinite(strain[i])) order.push_back(i);
    CoupledRun::Concentration c;
    if (order.empty()) {  // nothing could be fitted: say so rather than report a centroid at the origin
      c.max = std::nan("");
      c.at.setConstant(std::nan(""));
      return c;
    }
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return strain[a] > strain[b]; });
    c.count = std::max<std::size_t>(1, static_cast<std::size_t>(strain_fraction_ * static_cast<Real>(strain.size())));
    c.count = std::min(c.count, order.size());
    c.max = strain[order.front()];
    for (std::size_t m = 0; m < c.count; ++m) c.at += x[order[m]] / static_cast<Real>(c.count);
    return c;
  }

  /// The particles as CSV, with the soil's net maximum shear strain where the run has one (else 0).
  void write_particles(const std::filesystem::path& file, const Simulation<Dim>& sim,
                       const std::vector<Real>* net = nullptr) const {
    const auto& F = sim.fluids()[0];
    const auto& w = F.particles;
    const Real up = level(w, soil_.x0, pile_[0]), down = level(w, pile_[1], soil_.x1);
    std::ofstream pc(file);
    pc << fmt::format("# particles at t = {} s; head = p / (rho_w g) + y - downstream level, h = {} m\n", sim.time(),
                      up - down)
       << "set,x_m,y_m,vx_m_per_s,vy_m_per_s,porosity,p_Pa,head_m,plastic_strain,max_shear_strain\n"
       << "# p: pore pressure of water particles, -sigma'_yy (effective) of soil particles\n";
    for (Index i = 0; i < w.size(); ++i)
      pc << fmt::format("water,{},{},{},{},{},{},{},0,0\n", w.x[i][0], w.x[i][1], w.v[i][0], w.v[i][1],
                        F.porosity_of(i), w.pressure[i], sph_head(sim, i, down));
    const auto& S = sim.soils()[0];
    const auto& s = S.particles;
    for (Index i = 0; i < s.size(); ++i)
      pc << fmt::format("soil,{},{},{},{},{},{},nan,{},{}\n", s.x[i][0], s.x[i][1], s.v[i][0], s.v[i][1],
                        S.seepage.porosity_at(s.rho[i], S.rho0), -s.stress[i](1, 1), s.plastic_strain[i],
                        net ? (*net)[static_cast<std::size_t>(i)] : 0.0);
    for (const auto& b : sim.boundaries())
      for (Index i = 0; i < b.particles.size(); ++i)
        pc << fmt::format("{},{},{},0,0,0,{},nan,0,0\n", b.particles.name() == "pile" ? "pile" : "wall",
                          b.particles.x[i][0], b.particles.x[i][1], b.particles.pressure[i]);
  }

  std::optional<io::Config> config_;
  Rect soil_{};
  std::array<Real, 2> pile_{}, window_{};
  Real D_ = 0, up0_ = 0, down0_ = 0, q_tol_ = 0, i_tol_ = 0, ref_dx_ = 0, rho_sat_ = 0;
  Real dx_ = 0;  ///< the spacing of the level being run (level() and overlap() use it)
  Real end_ = 0, series_every_ = 0, k_ = 0, rho_w_ = 0, g_ = 0;
  analytic::SheetPileSection section_{};
  analytic::SteadySeepage reference_{};
  std::vector<Level> levels_;
  std::vector<CoupledRun> coupled_;
  Real coupled_dt_ = 0, coupled_end_ = 0, heave_min_ = 0, control_max_ = 0, tip_distance_ = 0, coupled_every_ = 0;
  Real strain_fraction_ = 0, hold_every_ = 0;
  std::vector<Real> snapshot_times_;
};

}  // namespace

std::unique_ptr<Case> make_sheet_pile_seepage() { return std::make_unique<SheetPileSeepage>(); }

}  // namespace sph::verify
