/// bearing_capacity_sand (paper §6.1, Table 5): a rigid rough strip footing pushed at a constant rate into a
/// cohesionless Drucker-Prager sand under gravity, from a settled geostatic state. The checked quantity is the
/// collapse load of the undeformed layer with associated flow (small-deformation kinematics: the push reaches a
/// plateau, read at s/B = 0.09-0.11) against 1/2 gamma B N_gamma for the exact rough-footing N_gamma (Martin
/// 2005), the limit load of the same body; the large-deformation runs (psi = phi and psi = 0) and the textbook
/// N_gamma values are reported beside it.
#include "cases.hpp"
#include "footing.hpp"

#include <sph/io/scene.hpp>
#include <sph/scheme/driver.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace sph::verify {
namespace {

using footing::Dim;

/// N_gamma of a strip footing for phi = 35 deg from the method of characteristics (Martin C.M. 2005, Exact
/// bearing capacity calculations using the method of characteristics, Proc. 11th IACMAG, Turin, 4:441-450).
constexpr Real kExactRough = 34.48;
constexpr Real kExactSmooth = 17.58;
/// Terzaghi (1943) tabulated N_gamma at phi = 35 deg (REFERENCE.md, case 4).
constexpr Real kTerzaghi = 45.4;
constexpr Real kPhiOfTable = 35.0;  // the tabulated values above hold for this friction angle only

using footing::n_gamma_hansen;
using footing::n_gamma_meyerhof;
using footing::n_gamma_vesic;

struct Run {
  Real psi = 0.0, dx = 0.0;
  bool small = false;    ///< small-deformation kinematics ([[check.run]] kinematics = "small_deformation")
  bool checked = false;  ///< associated flow with small deformation: the run compared with the exact N_gamma
  /// "psi = .. deg, dx = .. m", the run's name in the report's rows.
  std::string label() const {
    return fmt::format("psi = {} deg, dx = {} m{}", psi, dx, small ? ", small deformation" : "");
  }
  std::size_t bonded = 0;          ///< soil particles bonded to the footing's base (footing::Contact::bonded)
  Real q_u = 0.0, q_u_soil = 0.0;  ///< footing pressure, and the soil's -sigma_yy below it, at s/B in the window
  Real geostatic_error = 0.0;      ///< relative L2 error of sigma_v against gamma d when the footing starts
  Real heave = 0.0;                ///< highest soil beside the footing above the starting surface, in the window [m]
  Real q_u_beside = 0.0;           ///< the part of q_u from the soil above the footing's base (beside it) [Pa]
  footing::Budget energy;          ///< up to the end of the read window
  Real core_velocity = 0.0, base_stuck = 0.0;  ///< the soil's motion under the footing (footing::Series), in the window
  Index particles = 0;
  std::string stopped;    ///< why the push stopped early (empty: it reached the end)
  Real stopped_at = 0.0;  ///< settlement reached [m]
};

Run make_run(Real psi, Real dx, bool small) {
  Run r;
  r.psi = psi;
  r.dx = dx;
  r.small = small;
  return r;
}

class BearingCapacitySand final : public Case {
 public:
  void setup(const io::Config& config, const io::Config& tier, const RunContext&) override {
    config_ = config;
    const auto chk = config.table("check");
    B_ = chk.real("footing_width", io::Bounds::positive());
    H_ = chk.real("layer_depth", io::Bounds::positive());
    K0_ = chk.real("K0", io::Bounds::open(0.0, 1.0));
    settle_time_ = chk.real("settle_time", io::Bounds::positive());
    settle_damping_ = chk.real("settle_damping", io::Bounds::positive());
    push_damping_ = chk.real("push_damping", io::Bounds::non_negative());
    window_ = footing::read_window(chk);
    contact_ = footing::base_contact(chk);
    tol_ = chk.real("tolerance", io::Bounds::positive());
    geo_tol_ = chk.real("geostatic_tolerance", io::Bounds::positive());
    skip_layers_ = static_cast<int>(chk.integer("skip_layers", 0, 10));
    margin_ = chk.real("wall_margin", io::Bounds::non_negative());
    snapshot_at_ = chk.real("snapshot_at", io::Bounds::positive());
    std::vector<Real> psis;
    std::vector<bool> small;
    for (const auto& r : chk.tables("run")) {
      psis.push_back(r.real("psi", io::Bounds::non_negative()));
      small.push_back(footing::small_deformation(r));
    }
    if (psis.empty()) chk.fail("run", "at least one [[check.run]] with psi is required");
    const auto plan = footing::plan_runs(tier, psis);
    for (std::size_t k = 0; k < plan.runs.size(); ++k)
      runs_.push_back(make_run(plan.runs[k].first, plan.runs[k].second, small[plan.index[k]]));
    for (std::size_t k = 0; k < plan.refinement.size(); ++k)
      refinement_.push_back(
          make_run(plan.refinement[k].first, plan.refinement[k].second, small[plan.refinement_index[k]]));
    const Real dx = runs_.front().dx;
    auto scene = io::build_scene<Dim>(config, dx);
    const auto& sim = *scene.sim;
    base_ = footing::check_footing_scene(config, sim, dx, B_, "bearing_capacity_sand");
    if (!(sim.gravity().norm() > 0.0)) config.fail("gravity", "N_gamma is the weight term: gravity must not be zero");
    if (base_.c != 0.0) config.fail("soil", "1/2 gamma B N_gamma alone is the capacity of a cohesionless soil: c = 0");
    if (base_.phi_deg != kPhiOfTable)
      config.fail("soil", fmt::format("the exact and Terzaghi N_gamma held here are for phi = {} deg, not {} deg",
                                      kPhiOfTable, base_.phi_deg));
    bool any_checked = false;
    for (auto* runs : {&runs_, &refinement_})
      for (auto& r : *runs) {
        if (r.psi > base_.phi_deg)
          chk.fail("run", fmt::format("psi = {} deg exceeds phi = {} deg", r.psi, base_.phi_deg));
        r.checked = r.psi == base_.phi_deg && r.small;
        any_checked = any_checked || r.checked;
      }
    if (!any_checked)
      tier.fail("runs", fmt::format("none of the tier's runs is the checked one: a [[check.run]] with psi = phi = {} "
                                    "deg and kinematics = \"small_deformation\" (the collapse load the exact "
                                    "N_gamma is)",
                                    base_.phi_deg));
    Real top = -1e300;
    for (const auto& x : sim.soils()[0].particles.x) top = std::max(top, x[1] + 0.5 * dx);
    if (std::abs(top - H_) > 1e-9)
      chk.fail("layer_depth", fmt::format("the soil's surface is at y = {} m, not at layer_depth", top));
    if (!(scene.output.end_time > settle_time_))
      chk.fail("settle_time", fmt::format("{} s leaves no time to push before [time] end = {} s", settle_time_,
                                          scene.output.end_time));
    gamma_ = sim.soils()[0].rho0 * sim.gravity().norm();
    n_q_ = footing::bearing_n_q(base_.phi_deg);
  }

  void run(const RunContext& ctx) override {
    const std::size_t total = runs_.size() + refinement_.size();
    for (std::size_t k = 0; k < runs_.size(); ++k) run_one(runs_[k], ctx, k, total);
    for (std::size_t k = 0; k < refinement_.size(); ++k) run_one(refinement_[k], ctx, runs_.size() + k, total);
  }

  void evaluate(CheckList& checks) override {
    const Real unit = 0.5 * gamma_ * B_;  // q per unit N_gamma
    const std::string src = "Martin (2005), method of characteristics: exact rough-footing N_gamma = 34.48 at phi = 35";
    for (const auto* rp : all()) {
      const Run& r = *rp;
      checks.at_most(fmt::format("geostatic sigma_v error before the footing moves, dx = {} m, psi = {}{}", r.dx, r.psi,
                                 r.small ? ", small deformation" : ""),
                     r.geostatic_error, 0.0, geo_tol_, "-",
                     fmt::format("sigma_v = gamma d (the weight above); relative L2 over particles {} dx from the "
                                 "walls and below the top {} layers (issue #4: within 3 %)",
                                 margin_, skip_layers_));
    }
    for (const auto* rp : all()) {
      const Run& r = *rp;
      const std::string what = fmt::format("q_u at s/B = {}-{}, {}", window_[0], window_[1], r.label());
      if (r.checked)
        checks.relative(what, r.q_u, unit * kExactRough, tol_, "Pa",
                        src +
                            " (REFERENCE.md: associated flow, within 15 %). Read from the small-deformation run: "
                            "the exact N_gamma is the collapse load of the undeformed layer, which that run's "
                            "plateau is; under large deformation the associated sand dilates without bound and "
                            "the curve has no collapse load (NOTES.md)");
      else
        checks.info(what, r.q_u, "Pa",
                    fmt::format("{:.3f} of the exact rough 1/2 gamma B N_gamma = {:.0f} Pa",
                                r.q_u / (unit * kExactRough), unit * kExactRough) +
                        (r.psi < base_.phi_deg ? "; psi < phi: the cone acts like Mohr-Coulomb with sin phi_eff = "
                                                 "3 alpha_phi and flows without dilating, so q_u is expected lower"
                                               : "") +
                        (r.psi == base_.phi_deg && !r.small
                             ? "; large deformation with associated flow: the sand dilates without bound (no "
                               "critical state) and lifts the soil around the footing, so the curve keeps rising "
                               "and q_u here is not a collapse load (the checked run is the small-deformation one)"
                             : "") +
                        (r.small ? "; small deformation: no particle moves and densities stay put (the geometry of "
                                   "the limit theorems, for which the exact N_gamma holds), so the push reaches a "
                                   "plateau, the SPH collapse load of the undeformed layer"
                                 : ""));
      if (!r.stopped.empty())
        checks.info(fmt::format("run stopped early, {}", r.label()), r.stopped_at / B_, "s/B", r.stopped);
      checks.info(fmt::format("SPH N_gamma = q_u / (1/2 gamma B), {} ({} particles)", r.label(), r.particles),
                  r.q_u / unit, "-",
                  fmt::format("1/2 gamma B = {:.1f} Pa; {}; the soil's -sigma_yy just below the footing gives {:.2f}",
                              unit, footing::contact_note(r.bonded), r.q_u_soil / unit));
      checks.info(
          fmt::format("soil under the footing moving with it, s/B = {}-{}, {}", window_[0], window_[1], r.label()),
          r.core_velocity, "-",
          fmt::format("mean downward velocity, over the footing's, of the soil within B/4 of its axis and B/4 "
                      "below its base: 1 in the exact rough-footing mechanism, whose rigid wedge moves with the "
                      "footing. Of the first row under the footing {:.0f} % moves with it (|v - v_footing| < "
                      "|v_footing| / 2; 100 % in that mechanism){}",
                      100.0 * r.base_stuck, footing::motion_note(r.bonded)));
      if (!r.small) {  // with small deformation nothing moves: no heave, no soil beside the footing
        checks.info(
            fmt::format("surface heave beside the footing at s/B = {}-{}, {}", window_[0], window_[1], r.label()),
            r.heave, "m",
            fmt::format("the highest soil particle outside the footing's width, above the highest one when the "
                        "push began ({:.2f} B; the settlement is {:.2f} B). The exact N_gamma is the collapse "
                        "load of the undeformed layer; a surcharge gamma h of this height over the whole "
                        "mechanism would add 2 (h/B) N_q = {:.1f} to it (N_q = {:.1f}): an upper estimate of "
                        "what the heave is worth",
                        r.heave / B_, 0.5 * (window_[0] + window_[1]), 2.0 * r.heave / B_ * n_q_, n_q_));
        checks.info(fmt::format("part of N_gamma from the soil beside the footing (above its base), {}", r.label()),
                    r.q_u_beside / unit, "-",
                    fmt::format("{:.0f} Pa of q_u: the sand within the kernel's reach of the footing's edges and "
                                "bearing on its sunk sides; not part of the exact (surface footing) N_gamma",
                                r.q_u_beside));
      }
      const char* why =
          r.small ? ". With the positions fixed, gravity's work on the moving soil (the lifting of the "
                    "large-deformation runs) is not in the gravitational energy, so it shows as lost"
          : r.psi == base_.phi_deg
              ? ". With c = 0 and psi = phi the plastic work is zero, so what the footing pays for is, but for the "
                "artificial viscosity, the soil it lifts: q_u is set by the kinematics"
              : "; the rest is plastic work and artificial viscosity";
      checks.info(fmt::format("energy the footing's work left undissipated by s/B = {}, {}", window_[1], r.label()),
                  r.energy.work > 0.0 ? r.energy.gain / r.energy.work : std::nan(""), "-",
                  fmt::format("work W = {:.3f} J/m; rise of kinetic + elastic{} energy {:.3f} J/m; largest rise of "
                              "(rise - W) over any stretch {:.3f} J/m (energy nothing supplied){}",
                              r.energy.work, r.small ? "" : " + gravitational", r.energy.gain, r.energy.created, why));
    }
    const Real phi = base_.phi_deg;
    const struct {
      const char* name;
      Real value;
      const char* source;
    } textbook[] = {
        {"Terzaghi (1943)", kTerzaghi, "tabulated (REFERENCE.md)"},
        {"Meyerhof (1963)", n_gamma_meyerhof(phi), "(N_q - 1) tan(1.4 phi)"},
        {"Hansen (1970)", n_gamma_hansen(phi), "1.5 (N_q - 1) tan phi"},
        {"Vesic (1973)", n_gamma_vesic(phi), "2 (N_q + 1) tan phi"},
        {"exact, smooth footing (Martin 2005)", kExactSmooth, "method of characteristics"},
        {"exact, rough footing (Martin 2005)", kExactRough, "method of characteristics (the checked value)"},
    };
    for (const auto& t : textbook) {
      std::string ratios;
      for (const auto* r : all())
        ratios += fmt::format("; SPH / this at psi = {}, dx = {} m{}: {:.3f}", r->psi, r->dx,
                              r->small ? ", small deformation" : "", r->q_u / unit / t.value);
      checks.info(fmt::format("N_gamma, {}", t.name), t.value, "-",
                  fmt::format("{}; q = {:.1f} kPa{}", t.source, unit * t.value / 1e3, ratios));
    }
  }

 private:
  std::vector<const Run*> all() const {
    std::vector<const Run*> v;
    for (const auto& r : runs_) v.push_back(&r);
    for (const auto& r : refinement_) v.push_back(&r);
    return v;
  }

  /// Geostatic initial stress from each particle's lattice depth: every particle carries rho0 dx^2, so
  /// rho0 g d is the weight per unit width above it.
  void set_geostatic(ParticleSet<Dim>& p) const {
    for (Index i = 0; i < p.size(); ++i) {
      const Real sv = -gamma_ * (H_ - p.x[i][1]);
      Tensor3 s = Tensor3::Zero();
      s(0, 0) = s(2, 2) = K0_ * sv;
      s(1, 1) = sv;
      p.stress[i] = s;
      p.pressure[i] = -s.trace() / 3.0;
    }
  }

  Real geostatic_error(const ParticleSet<Dim>& p, const std::vector<Vec<Dim>>& x0, Real dx) const {
    Real num = 0.0, den = 0.0;
    const Real m = margin_ * dx;
    Real x_hi = -1e300;  // the layer's right edge
    for (const auto& x : x0) x_hi = std::max(x_hi, x[0] + 0.5 * dx);
    for (Index i = 0; i < p.size(); ++i) {
      const Real d = H_ - x0[i][1];
      if (d < (skip_layers_ + 0.5) * dx - 1e-12 || x0[i][0] < m || x0[i][0] > x_hi - m || x0[i][1] < m) continue;
      const Real ref = -gamma_ * d, e = p.stress[i](1, 1) - ref;
      num += e * e;
      den += ref * ref;
    }
    return den > 0.0 ? std::sqrt(num / den) : std::nan("");
  }

  void run_one(Run& r, const RunContext& ctx, std::size_t k, std::size_t total) {
    auto scene = io::build_scene<Dim>(*config_, r.dx);
    auto& sim = *scene.sim;
    if (r.small) sim.set_small_deformation(true);  // from the start: the layer settles in place too
    auto params = base_;
    params.psi_deg = r.psi;
    auto& soil = sim.soils()[0];
    soil.material = DruckerPrager(params);
    set_geostatic(soil.particles);
    r.particles = soil.particles.size();
    auto& foot = sim.boundaries().back();
    const Vec<Dim> push_velocity = foot.velocity;
    if (!(push_velocity[1] < 0.0))
      config_->fail("boundary", "the footing (last [[boundary]]) must move down: velocity[1] < 0");
    foot.velocity = Vec<Dim>::Zero();
    soil.damping = settle_damping_;
    sim.initialise();
    const auto x0 = soil.particles.x;
    const std::string header = fmt::format("bearing capacity, phi = {} deg, psi = {} deg, E = {} Pa{}", params.phi_deg,
                                           r.psi, params.E, r.small ? ", small deformation" : "");
    const Real end = scene.output.end_time;
    auto progress = [&](const char* phase) {
      return [&ctx, k, total, end, phase, &r](const ProgressInfo& pi) {
        ctx.progress((static_cast<double>(k) + pi.time / end) / static_cast<double>(total),
                     fmt::format("{}, {}: t = {:.3f} / {} s, {:.0f} steps/s, ETA {:.0f} s", r.label(), phase, pi.time,
                                 end, pi.steps_per_second, pi.eta_seconds));
      };
    };
    std::vector<Observer<Dim>> none;
    run_until<Dim>(sim, settle_time_, none, progress("settling"));
    r.geostatic_error = geostatic_error(soil.particles, x0, r.dx);

    soil.damping = push_damping_;
    foot.velocity = push_velocity;
    const Real t0 = sim.time();
    const auto snap = ctx.out_dir / fmt::format("particles_{}.csv", k);  // every run: one may stop early
    const auto series = footing::push(sim, contact_, t0, end, scene.output.series_every, r.dx, B_, snap,
                                      snapshot_at_ * B_, header, progress("pushing"));
    r.stopped = series.stopped;
    r.stopped_at = series.settlement_reached();
    r.q_u = footing::window_mean(series, series.q, B_, window_);
    r.q_u_soil = footing::window_mean(series, series.q_soil, B_, window_);
    r.bonded = series.bonded;
    r.heave = footing::window_mean(series, series.heave, B_, window_);
    r.q_u_beside = footing::window_mean(series, series.q_beside, B_, window_);
    r.energy = footing::energy_budget(series, window_[1] * B_);
    r.core_velocity = footing::window_mean(series, series.core_velocity, B_, window_);
    r.base_stuck = footing::window_mean(series, series.base_stuck, B_, window_);
    const Real unit = 0.5 * gamma_ * B_;  // q per unit N_gamma
    footing::write_series(ctx.out_dir / fmt::format("pressure_{}.csv", k), series, B_, unit,
                          header + fmt::format(", dx = {} m, q per unit N_gamma = {} Pa", r.dx, unit));
  }

  std::optional<io::Config> config_;
  DruckerPragerParams base_;
  footing::Contact contact_ = footing::Contact::wall;
  Real B_ = 0, H_ = 0, K0_ = 0, settle_time_ = 0, settle_damping_ = 0, push_damping_ = 0, tol_ = 0, geo_tol_ = 0,
       margin_ = 0;
  Real snapshot_at_ = 0, gamma_ = 0, n_q_ = 0;
  int skip_layers_ = 0;
  std::vector<Real> window_;
  std::vector<Run> runs_, refinement_;
};

}  // namespace

std::unique_ptr<Case> make_bearing_capacity_sand() { return std::make_unique<BearingCapacitySand>(); }

}  // namespace sph::verify
