/// bearing_capacity_clay (paper §6.1, Table 4): a rigid rough strip footing pushed at a constant rate into
/// weightless clay. The footing pressure at s/B = 0.10 is compared with Prandtl's (2 + pi) c for each
/// cohesion, and a three-level refinement study reports the trend, observed order and GCI of q_u / c. A run with
/// small-deformation kinematics (nothing moves) finds the collapse load of the undeformed layer, the quantity
/// Prandtl's solution is; the large-deformation runs are the paper's, whose footing sinks by 0.1 B before q_u is read.
#include "cases.hpp"
#include "convergence.hpp"
#include "footing.hpp"

#include <sph/io/scene.hpp>
#include <sph/scheme/driver.hpp>

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <optional>

namespace sph::verify {
namespace {

using footing::Dim;
constexpr Real kPrandtl = 2.0 + std::numbers::pi;  // N_c of a strip footing on weightless clay (Prandtl 1920)

struct Run {
  Real c = 0.0, dx = 0.0;
  std::size_t entry = 0;           ///< which [[check.run]]
  bool small = false;              ///< small-deformation kinematics ([[check.run]] kinematics = "small_deformation")
  Real alpha = 0.0, beta = 0.0;    ///< the soil's artificial viscosity in this run (scaled with c)
  std::size_t bonded = 0;          ///< soil particles bonded to the footing's base (footing::Contact::bonded)
  Real q_u = 0.0, q_u_soil = 0.0;  ///< footing pressure, and the soil's -sigma_yy below it, at s/B in the window
  Real q_u_beside = 0.0;           ///< the part of q_u from the soil above the footing's base (beside it)
  footing::Budget energy;          ///< up to the end of the read window
  Real core_velocity = 0.0, base_stuck = 0.0;  ///< the soil's motion under the footing (footing::Series), in the window
  Index particles = 0;
  std::string stopped;    ///< the solver's message if the push stopped early (empty: it reached the end)
  Real stopped_at = 0.0;  ///< settlement reached [m]

  /// ", small deformation" for such a run, else nothing: the labels of the large-deformation runs stay as they were.
  std::string kinematics() const { return small ? ", small deformation" : ""; }
};

Run make_run(Real c, Real dx, std::size_t entry, bool small) {
  Run r;
  r.c = c;
  r.dx = dx;
  r.entry = entry;
  r.small = small;
  return r;
}

class BearingCapacityClay final : public Case {
 public:
  void setup(const io::Config& config, const io::Config& tier, const RunContext&) override {
    config_ = config;
    const auto chk = config.table("check");
    B_ = chk.real("footing_width", io::Bounds::positive());
    E_over_c_ = chk.real("E_over_c", io::Bounds::positive());
    c_ref_ = chk.real("viscosity_c_ref", io::Bounds::positive());
    window_ = footing::read_window(chk);
    contact_ = footing::base_contact(chk);
    tol_ = chk.real("tolerance", io::Bounds::positive());
    fine_tol_ = chk.real("fine_tolerance", io::Bounds::positive());
    snapshot_at_ = chk.real("snapshot_at", io::Bounds::positive());
    std::vector<Real> cs;
    std::vector<bool> small;
    for (const auto& r : chk.tables("run")) {
      cs.push_back(r.real("c", io::Bounds::positive()));
      small.push_back(footing::small_deformation(r));
    }
    if (cs.empty()) chk.fail("run", "at least one [[check.run]] with c is required");
    const auto plan = footing::plan_runs(tier, cs);
    for (std::size_t k = 0; k < plan.runs.size(); ++k) {
      const auto e = plan.index[k];
      runs_.push_back(make_run(plan.runs[k].first, plan.runs[k].second, e, small[e]));
    }
    for (std::size_t k = 0; k < plan.refinement.size(); ++k) {
      const auto e = plan.refinement_index[k];
      refinement_.push_back(make_run(plan.refinement[k].first, plan.refinement[k].second, e, small[e]));
      if (starts_study(k) && k > 0 && small[e] == refinement_[k - 1].small)
        tier.fail("refine", "refines two runs of the same kinematics: the studies' rows would share their names");
    }
    const Real dx = runs_.front().dx;
    auto scene = io::build_scene<Dim>(config, dx);
    base_ = footing::check_footing_scene(config, *scene.sim, dx, B_, "bearing_capacity_clay");
    if (base_.phi_deg != 0.0) config.fail("soil", "Prandtl's (2 + pi) c holds for phi = 0 (undrained clay)");
  }

  void run(const RunContext& ctx) override {
    const std::size_t total = runs_.size() + refinement_.size();
    // A particle snapshot of the first run of each kinematics and of each refinement study's finest level.
    bool drawn[2] = {false, false};  // by kinematics: large, small
    for (std::size_t k = 0; k < runs_.size(); ++k) {
      const bool snapshot = !drawn[runs_[k].small];
      drawn[runs_[k].small] = true;
      run_one(runs_[k], ctx, k, total, snapshot);
    }
    for (std::size_t k = 0; k < refinement_.size(); ++k)
      run_one(refinement_[k], ctx, runs_.size() + k, total, k + 1 == refinement_.size() || starts_study(k + 1));
  }

  void evaluate(CheckList& checks) override {
    const std::string src = "Prandtl (1920): q_u = (2 + pi) c, strip footing on weightless clay";
    for (const auto& r : runs_)
      checks.relative(fmt::format("q_u at s/B = {}-{}, c = {} kPa, dx = {} m{}", window_[0], window_[1], r.c / 1e3,
                                  r.dx, r.kinematics()),
                      r.q_u, kPrandtl * r.c, tol_, "Pa",
                      src + " (REFERENCE.md: within 10 % at dx = 0.01 m)" +
                          (r.small ? "; small deformation: the collapse load of the undeformed layer, which Prandtl's "
                                     "is (no particle moves; the footing's velocity loads the soil in place)"
                                   : ""));
    for (const auto* r : {&runs_, &refinement_})
      for (const auto& run : *r)
        if (!run.stopped.empty())
          checks.info(fmt::format("run stopped early, c = {} kPa, dx = {} m{}", run.c / 1e3, run.dx, run.kinematics()),
                      run.stopped_at / B_, "s/B", run.stopped);
    for (const auto& r : runs_)
      checks.info(fmt::format("q_u / c, c = {} kPa{}", r.c / 1e3, r.kinematics()), r.q_u / r.c, "-",
                  fmt::format("Prandtl 5.142; {} particles; alpha = {:.4g}, beta = {:.4g}; {}; the soil's -sigma_yy "
                              "just below the footing (the paper's 'mean stress below the footing') gives {:.3f}",
                              r.particles, r.alpha, r.beta, footing::contact_note(r.bonded), r.q_u_soil / r.c));
    for (const auto* r : {&runs_, &refinement_})
      for (const auto& run : *r)
        if (!run.small)  // with small deformation the footing does not sink: no soil beside it
          checks.info(
              fmt::format("part of q_u / c from the soil beside the footing (above its base), c = {} kPa, dx = {} m",
                          run.c / 1e3, run.dx),
              run.q_u_beside / run.c, "-",
              fmt::format("the clay within the kernel's reach of the footing's edges and dragging on its sunk sides, "
                          "not part of Prandtl's surface footing; the soil below the base gives {:.3f}",
                          (run.q_u - run.q_u_beside) / run.c));
    for (const auto* r : {&runs_, &refinement_})
      for (const auto& run : *r)
        checks.info(fmt::format("soil under the footing moving with it, s/B = {}-{}, c = {} kPa, dx = {} m{}",
                                window_[0], window_[1], run.c / 1e3, run.dx, run.kinematics()),
                    run.core_velocity, "-",
                    fmt::format("mean downward velocity, over the footing's, of the soil within B/4 of its axis and "
                                "B/4 below its base: 1 in Prandtl's rough-footing mechanism, whose rigid wedge moves "
                                "with the footing. Of the first row under the footing {:.0f} % moves with it (|v - "
                                "v_footing| < |v_footing| / 2; 100 % in that mechanism){}",
                                100.0 * run.base_stuck, footing::motion_note(run.bonded)));
    for (const auto* r : {&runs_, &refinement_})
      for (const auto& run : *r)
        checks.info(fmt::format("energy the footing's work left undissipated by s/B = {}, c = {} kPa, dx = {} m{}",
                                window_[1], run.c / 1e3, run.dx, run.kinematics()),
                    run.energy.work > 0.0 ? run.energy.gain / run.energy.work : std::nan(""), "-",
                    fmt::format("work W = {:.4g} J/m; rise of kinetic + elastic energy {:.4g} J/m (the rest is "
                                "plastic work and artificial viscosity); largest rise of (rise - W) over any stretch "
                                "{:.3g} J/m (energy nothing supplied)",
                                run.energy.work, run.energy.gain, run.energy.created));
    // One refinement study per refined [[check.run]]: its run at the tier's dx, then its finer levels.
    for (std::size_t k = 0; k < refinement_.size(); ++k)
      if (starts_study(k)) study(checks, src, refinement_[k].entry);
  }

 private:
  /// Whether refinement_[k] is the first finer level of its [[check.run]] (plan_runs groups them by run).
  bool starts_study(std::size_t k) const { return k == 0 || refinement_[k].entry != refinement_[k - 1].entry; }

  /// The refinement study of one [[check.run]]: q_u at its finest level against Prandtl, each level's q_u / c, and
  /// with three levels the observed order and the GCI.
  void study(CheckList& checks, const std::string& src, std::size_t entry) const {
    std::vector<const Run*> levels;
    for (const auto* r : {&runs_, &refinement_})
      for (const auto& run : *r)
        if (run.entry == entry) levels.push_back(&run);
    const auto& fine = *levels.back();
    const std::string tag = fine.kinematics();
    checks.relative(fmt::format("q_u at the finest level, c = {} kPa, dx = {} m{}", fine.c / 1e3, fine.dx, tag),
                    fine.q_u, kPrandtl * fine.c, fine_tol_, "Pa",
                    src + " (REFERENCE.md: within 5 % at the finest level)");
    std::vector<double> dx, err;
    for (const auto* l : levels) {
      dx.push_back(l->dx);
      err.push_back(std::abs(l->q_u / (kPrandtl * l->c) - 1.0));
      checks.info(fmt::format("q_u / c at dx = {} m ({} particles){}", l->dx, l->particles, tag), l->q_u / l->c, "-",
                  fmt::format("relative error {:.4f}", err.back()));
    }
    if (levels.size() >= 3) {
      checks.info("observed order of the q_u error" + tag, observed_order(dx, err), "-", "levels of halved dx");
      const auto n = levels.size();
      const auto g = grid_convergence(levels[n - 1]->q_u / levels[n - 1]->c, levels[n - 2]->q_u / levels[n - 2]->c,
                                      levels[n - 3]->q_u / levels[n - 3]->c, 2.0);
      checks.info("observed order of q_u / c (Roache 1994)" + tag, g.order, "-",
                  g.monotone ? "monotone" : "not monotone");
      checks.info("GCI of q_u / c (fine grid, Fs = 1.25)" + tag, g.gci_fine, "-",
                  "Roache (1994), J. Fluids Eng. 116:405");
      checks.info("Richardson estimate of q_u / c" + tag, g.extrapolated, "-",
                  fmt::format("from the three finest levels at their observed order; Prandtl 5.142 ({:+.1f} %)",
                              100.0 * (g.extrapolated / kPrandtl - 1.0)));
    }
  }

  void run_one(Run& r, const RunContext& ctx, std::size_t k, std::size_t total, bool snapshot) {
    auto scene = io::build_scene<Dim>(*config_, r.dx);
    auto& sim = *scene.sim;
    auto params = base_;
    params.c = r.c;
    params.E = E_over_c_ * r.c;
    auto& soil = sim.soils()[0];
    soil.material = DruckerPrager(params);
    // Similarity of the artificial viscosity (case.toml, [check] viscosity_c_ref): its stresses rho alpha c_p h |grad
    // v| (c_p ~ sqrt(E) ~ sqrt(c)) and rho beta (h |grad v|)^2 stay the same fraction of c for every cohesion.
    soil.alpha *= std::sqrt(r.c / c_ref_);
    soil.beta *= r.c / c_ref_;
    r.alpha = soil.alpha;
    r.beta = soil.beta;
    if (r.small) sim.set_small_deformation(true);
    sim.initialise();
    r.particles = sim.soils()[0].particles.size();
    if (!(sim.boundaries().back().velocity[1] < 0.0))
      config_->fail("boundary", "the footing (last [[boundary]]) must move down: velocity[1] < 0");
    const std::string header = fmt::format("bearing capacity, c = {} Pa, E = {} Pa, alpha = {:.4g}, beta = {:.4g}{}",
                                           r.c, params.E, r.alpha, r.beta, r.kinematics());
    const auto snap = snapshot ? ctx.out_dir / fmt::format("particles_{}.csv", k) : std::filesystem::path{};
    const auto series = footing::push(
        sim, contact_, 0.0, scene.output.end_time, scene.output.series_every, r.dx, B_, snap, snapshot_at_ * B_, header,
        [&](const ProgressInfo& pi) {
          ctx.progress(
              (static_cast<double>(k) + pi.time / pi.end_time) / static_cast<double>(total),
              fmt::format("c = {} kPa, dx = {} m{}: t = {:.3f} / {} s, {:.0f} steps/s, ETA {:.0f} s", r.c / 1e3, r.dx,
                          r.kinematics(), pi.time, pi.end_time, pi.steps_per_second, pi.eta_seconds));
        });
    r.stopped = series.stopped;
    r.stopped_at = series.settlement_reached();
    r.q_u = footing::window_mean(series, series.q, B_, window_);
    r.q_u_soil = footing::window_mean(series, series.q_soil, B_, window_);
    r.bonded = series.bonded;
    r.q_u_beside = footing::window_mean(series, series.q_beside, B_, window_);
    r.core_velocity = footing::window_mean(series, series.core_velocity, B_, window_);
    r.base_stuck = footing::window_mean(series, series.base_stuck, B_, window_);
    r.energy = footing::energy_budget(series, window_[1] * B_);
    footing::write_series(ctx.out_dir / fmt::format("pressure_{}.csv", k), series, B_, r.c,
                          header + fmt::format(", dx = {} m", r.dx));
  }

  std::optional<io::Config> config_;
  DruckerPragerParams base_;
  footing::Contact contact_ = footing::Contact::wall;
  Real B_ = 0, E_over_c_ = 0, c_ref_ = 0, tol_ = 0, fine_tol_ = 0, snapshot_at_ = 0;
  std::vector<Real> window_;
  std::vector<Run> runs_, refinement_;
};

}  // namespace

std::unique_ptr<Case> make_bearing_capacity_clay() { return std::make_unique<BearingCapacityClay>(); }

}  // namespace sph::verify
