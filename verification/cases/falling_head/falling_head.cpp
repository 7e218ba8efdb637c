/// falling_head (paper §5.3, Table 3): water drains from a standpipe down through a saturated soil sample into a
/// tail pipe. At every output time the Darcy permeability k_sph = n v_pore / i (v_pore relative to the soil in
/// the middle of the sample, i = h / L) is compared with the input k; q against i must be a line through the
/// origin; ln h(t) must fall with the slope of Darcy's law; water mass is conserved and the skeleton stays put.
#include "cases.hpp"
#include "convergence.hpp"
#include "reservoir.hpp"

#include <sph/io/scene.hpp>
#include <sph/scheme/driver.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>

namespace sph::verify {
namespace {

constexpr int Dim = 2;

struct Sample {
  Real t = 0, level_up = 0, level_tail = 0, q = 0, porosity = 0;
  Real i_interior = 0;  ///< -dH/dy between two slabs 0.05 m inside the sample's faces (H = p / (rho_w g) + y)
  /// The least-squares line H(y) through the sample's interior water particles (0.05 m inside both faces),
  /// evaluated at the top and bottom faces: the head budget level_up - H_top (taken by the top face), H_top - H_bot
  /// (the interior's Darcy loss over L), H_bot - level_tail (the bottom face, the plate and the chamber).
  Real H_top = 0, H_bot = 0;
};

struct Run {
  Real k = 0.0, h0 = 0.0;  ///< permeability [m/s] and initial head [m]
  bool study = false;      ///< run with the kernel study's kernel (reported, not checked)
  std::vector<Sample> series{};
  Real max_k_error = 0.0, mean_k = 0.0;  ///< over output times after the start-up
  Real max_k_interior_error = 0.0;       ///< the same with the interior gradient (diagnostic)
  /// Head budget, means over the output times after the start-up, as fractions of h (they add up to 1).
  Real share_top = 0.0, share_interior = 0.0, share_bottom = 0.0;
  std::vector<Real> is{}, qs{};  ///< (i, q) at those output times, for the q-i line
  Real q_max = 0.0;
  Real decay = 0.0, drop = 0.0;                   ///< fitted d ln h / dt, and 1 - h_end / h_0
  Real mass_error = 0.0;                          ///< relative change of the water mass
  Real max_displacement = 0.0, settlement = 0.0;  ///< soil skeleton [m]
  Real volume_balance = 0.0;                      ///< tail rise / standpipe fall (times W_t / W_s)
  Index soil = 0, water = 0;
};

class FallingHead final : public Case {
 public:
  void setup(const io::Config& config, const io::Config& tier, const RunContext&) override {
    config_ = config;
    const auto chk = config.table("check");
    auto four = [&](std::string_view key, std::size_t n) {
      auto v = chk.reals(key);
      if (v.size() != n) chk.fail(key, fmt::format("needs {} numbers", n));
      return v;
    };
    sample_ = four("sample", 4);
    tail_ = four("tail", 2);
    middle_ = four("middle", 2);
    if (!(middle_[0] > sample_[1] && middle_[1] < sample_[3]))
      chk.fail("middle", "the middle section must lie inside the sample");
    up0_ = chk.real("standpipe_level", io::Bounds::positive());
    tail0_ = chk.real("tail_level", io::Bounds::positive());
    if (!(up0_ > tail0_)) chk.fail("standpipe_level", "must be above tail_level (water flows down the sample)");
    skip_ = chk.real("skip", io::Bounds::non_negative());
    k_tol_ = chk.real("k_tolerance", io::Bounds::positive());
    icpt_tol_ = chk.real("intercept_tolerance", io::Bounds::positive());
    decay_tol_ = chk.real("decay_tolerance", io::Bounds::positive());
    decay_min_drop_ = chk.real("decay_min_drop", io::Bounds::positive());
    disp_tol_ = chk.real("displacement_tolerance", io::Bounds::positive());
    std::vector<Real> ks;
    for (const auto& r : chk.tables("run")) ks.push_back(r.real("k", io::Bounds::positive()));
    if (ks.empty()) chk.fail("run", "at least one [[check.run]] with k is required");
    dx_ = tier.real("dx", io::Bounds::positive());
    end_ = tier.real("end", io::Bounds::positive());
    if (!(end_ > skip_ + 0.1)) tier.fail("end", fmt::format("must exceed skip + 0.1 s = {} s", skip_ + 0.1));
    const auto heads = tier.reals("heads", io::Bounds::positive());
    if (heads.empty()) tier.fail("heads", "at least one initial head is required");
    for (const auto h0 : heads)
      if (h0 > up0_ - tail0_ + 1e-12)
        tier.fail("heads", fmt::format("{} m exceeds the standpipe's water, standpipe_level - tail_level = {} m", h0,
                                       up0_ - tail0_));
    for (const auto k : tier.reals("runs", io::Bounds::closed(0, static_cast<Real>(ks.size()) - 1)))
      for (const auto h0 : heads) runs_.push_back({ks[static_cast<std::size_t>(k)], h0});
    if (runs_.empty()) tier.fail("runs", "at least one run is required");
    if (chk.has("kernel_study")) {
      // h <= 1.5 dx: the case file's walls are 3 layers thick, which covers the kernel's support 2h up to there.
      const auto ks_table = chk.table("kernel_study");
      study_ = io::KernelChoice{ks_table.choice("name", {kernel_names.begin(), kernel_names.end()}),
                                ks_table.real("h_over_dx", io::Bounds::closed(1.0, 1.5))};
    }
    if (tier.has("kernel_study")) {
      if (!study_) tier.fail("kernel_study", "needs a [check.kernel_study] table with the kernel's name and h_over_dx");
      for (const auto k : tier.reals("kernel_study", io::Bounds::closed(0, static_cast<Real>(ks.size()) - 1)))
        for (const auto h0 : heads) runs_.push_back({ks[static_cast<std::size_t>(k)], h0, true});
    }
    auto scene = io::build_scene<Dim>(config, dx_);
    const auto& sim = *scene.sim;
    // Measuring windows keep 2h of the case file's kernel from the side walls, also in a kernel study's runs, so
    // that both measure over the same strip.
    wall_margin_ = 2.0 * sim.h();
    if (sim.soils().size() != 1 || sim.fluids().size() != 1 || !sim.soils()[0].seepage.enabled())
      config.fail("soil", "falling_head needs one [[soil]] with [soil.seepage] and one [[fluid]]");
    if (!std::holds_alternative<DruckerPrager>(sim.soils()[0].material))
      config.fail("soil", "falling_head sets the K0 state from nu: use model = \"drucker_prager\"");
    series_every_ = scene.output.series_every;
    L_ = sample_[3] - sample_[1];
    Ws_ = sample_[2] - sample_[0];
    Wt_ = tail_[1] - tail_[0];
  }

  void run(const RunContext& ctx) override {
    for (std::size_t k = 0; k < runs_.size(); ++k) run_one(runs_[k], ctx, k);
  }

  void evaluate(CheckList& checks) override {
    const Real rate = 1.0 + Ws_ / Wt_;  // h(t) = h0 exp(-rate k t / L)
    const std::string darcy = "Darcy (1856): q = k i, i = h / L";
    for (const Real k : permeabilities(false)) {  // one q-i line per k, through the output times of all its heads
      const auto pts = qi_points(k, false);
      const Line qi = fit_line(pts.is, pts.qs);
      const auto [i_lo, i_hi] = std::minmax_element(pts.is.begin(), pts.is.end());
      checks.at_most(fmt::format("|intercept| / q_max of the q-i line, k = {} cm/s", k * 100.0),
                     std::abs(qi.intercept) / pts.q_max, 0.0, icpt_tol_, "-",
                     fmt::format("{}: a line through the origin (REFERENCE.md: below 5 %); {} points, i from {:.3f} to "
                                 "{:.3f}, slope / k = {:.4f}",
                                 darcy, pts.is.size(), *i_lo, *i_hi, qi.slope / k));
    }
    for (const auto& r : runs_) {
      if (r.study) continue;
      const std::string tag = fmt::format("k = {} cm/s, h0 = {} m", r.k * 100.0, r.h0);
      checks.at_most(fmt::format("max |k_sph / k - 1| over output times t >= {} s, {}", skip_, tag), r.max_k_error, 0.0,
                     k_tol_, "-", darcy + "; k_sph = n v_pore / i (REFERENCE.md: within 5 % at every output time)");
      if (r.drop >= decay_min_drop_)
        checks.relative(
            fmt::format("d ln h / dt, {}", tag), r.decay, -rate * r.k / L_, decay_tol_, "1/s",
            fmt::format("h = h0 exp(-(1 + W_s/W_t) k t / L), W_s/W_t = {:.3g} (REFERENCE.md: within 10 %)", Ws_ / Wt_));
      else
        checks.info(fmt::format("d ln h / dt, {} (h fell {:.2f} %: too little to check)", tag, 100.0 * r.drop), r.decay,
                    "1/s", fmt::format("Darcy {:.5g}", -rate * r.k / L_));
      checks.at_most(fmt::format("relative change of the water mass, {}", tag), r.mass_error, 0.0, 1e-12, "-",
                     fmt::format("mass conservation: {} water particles of constant mass, none lost", r.water));
      checks.at_most(fmt::format("largest soil displacement / dx, {}", tag), r.max_displacement / dx_, 0.0, disp_tol_,
                     "-", "the skeleton stays in place (REFERENCE.md); no particle moves half a spacing");
      checks.info(fmt::format("mean k_sph / k, {}", tag), r.mean_k / r.k, "-",
                  fmt::format("{} output times", r.series.size()));
      checks.info(fmt::format("max |q / (k i_interior) - 1| over output times t >= {} s, {}", skip_, tag),
                  r.max_k_interior_error, "-",
                  fmt::format("diagnostic: i_interior from the pore pressure {} m inside the sample's faces (at one "
                              "instant, not averaged), leaving out the head taken by the porosity ramps there",
                              interior_inset));
      checks.info(fmt::format("share of h taken by the top face, {}", tag), r.share_top, "-",
                  fmt::format("head budget, mean over t >= {} s: standpipe level minus the interior's H(y) line at "
                              "the face (H = p / (rho_w g) + y, line fitted {} m inside both faces)",
                              skip_, interior_inset));
      checks.info(fmt::format("share of h taken by the sample's interior (the line over L), {}", tag), r.share_interior,
                  "-", "the interior line's drop between the two faces; Darcy's q = k i needs 1");
      checks.info(fmt::format("share of h taken by the bottom face, the plate and the chamber, {}", tag),
                  r.share_bottom, "-", "the interior line at the bottom face minus the tail level");
      checks.info(fmt::format("tail rise / standpipe fall x W_t/W_s, {}", tag), r.volume_balance, "-",
                  "1 if the water's volume is conserved (levels from the top particle row; resolution ~1 mm)");
      checks.info(fmt::format("settlement of the sample's top, {}", tag), r.settlement, "m",
                  fmt::format("{} soil particles; elastic compression under the seepage force", r.soil));
    }
    for (const auto& r : runs_) {  // reported beside the checks above, which keep the case file's kernel
      if (!r.study) continue;
      const std::string tag = fmt::format("k = {} cm/s, h0 = {} m, kernel study: {}, h = {} dx", r.k * 100.0, r.h0,
                                          study_->name, study_->h_over_dx);
      const std::string why =
          "not the case file's kernel (REFERENCE.md: h = 1.2 dx): how much of the error above is the discretisation "
          "of the sample's faces";
      checks.info(fmt::format("max |k_sph / k - 1| over output times t >= {} s, {}", skip_, tag), r.max_k_error, "-",
                  fmt::format("{}; the check above allows {}", why, k_tol_));
      checks.info(fmt::format("mean k_sph / k, {}", tag), r.mean_k / r.k, "-", why);
      checks.info(fmt::format("share of h taken by the bottom face, the plate and the chamber, {}", tag),
                  r.share_bottom, "-", "head budget as above");
      checks.info(fmt::format("largest soil displacement / dx, {}", tag), r.max_displacement / dx_, "-",
                  fmt::format("the check above allows {}", disp_tol_));
      checks.info(fmt::format("d ln h / dt, {} (h fell {:.2f} %)", tag, 100.0 * r.drop), r.decay, "1/s",
                  fmt::format("Darcy {:.5g}; the check above allows {} relative once h has fallen {} %",
                              -rate * r.k / L_, decay_tol_, 100.0 * decay_min_drop_));
      checks.info(fmt::format("relative change of the water mass, {}", tag), r.mass_error, "-",
                  "the check above allows 1e-12");
    }
    for (const Real k : permeabilities(true)) {  // the study's q-i line per k, through its heads
      const auto pts = qi_points(k, true);
      checks.info(fmt::format("|intercept| / q_max of the q-i line, k = {} cm/s, kernel study: {}, h = {} dx",
                              k * 100.0, study_->name, study_->h_over_dx),
                  std::abs(fit_line(pts.is, pts.qs).intercept) / pts.q_max, "-",
                  fmt::format("{} points; the check above allows {}", pts.is.size(), icpt_tol_));
    }
  }

 private:
  /// The distinct permeabilities of the checked runs (`study` false) or of the kernel study's, in run order.
  std::vector<Real> permeabilities(bool study) const {
    std::vector<Real> ks;
    for (const auto& r : runs_)
      if (r.study == study && std::find(ks.begin(), ks.end(), r.k) == ks.end()) ks.push_back(r.k);
    return ks;
  }

  /// The (i, q) points of every run of permeability k among the checked runs or the study's, and their largest q.
  struct QiPoints {
    std::vector<Real> is, qs;
    Real q_max = 0.0;
  };
  QiPoints qi_points(Real k, bool study) const {
    QiPoints pts;
    for (const auto& r : runs_)
      if (r.k == k && r.study == study) {
        pts.is.insert(pts.is.end(), r.is.begin(), r.is.end());
        pts.qs.insert(pts.qs.end(), r.qs.begin(), r.qs.end());
        pts.q_max = std::max(pts.q_max, r.q_max);
      }
    return pts;
  }

  /// Level of the free surface over x in (x0, x1) (reservoir.hpp).
  Real level(const ParticleSet<Dim>& p, Real x0, Real x1) const { return free_surface_level(p, x0, x1, dx_); }

  /// The steady Darcy flow of the initial head: q0 = k i0 down the standpipe (pore velocity q0 / n in the
  /// sample), up the tail pipe at q0 W_s / W_t, and in the chamber of height H below the plate the
  /// divergence-free field that turns it: u = q0 W_s (x - x0) / (W_s H) under the sample, q0 W_s / H under the
  /// divider, falling linearly to 0 at the tail's far wall; v linear in y from 0 at the base.
  Vec<Dim> steady_velocity(const Vec<Dim>& x, Real k, Real h0, Real n) const {
    const Real q0 = k * h0 / L_, H = sample_[1];
    const Real qt = q0 * Ws_ / Wt_;
    if (x[1] >= H) {
      if (x[0] < sample_[2]) return Vec<Dim>(0.0, -q0 / n);
      if (x[0] > tail_[0]) return Vec<Dim>(0.0, qt);
      return Vec<Dim>::Zero();
    }
    const Real eta = std::clamp(x[1] / H, 0.0, 1.0);
    if (x[0] < sample_[2]) return Vec<Dim>(q0 * (x[0] - sample_[0]) / H, -q0 * eta);
    if (x[0] < tail_[0]) return Vec<Dim>(q0 * Ws_ / H, 0.0);
    return Vec<Dim>(qt * (tail_[1] - x[0]) / H, qt * eta);
  }

  /// Steady-seepage initial state: pore pressure from the head (linear through the sample), water densities from
  /// the equation of state (apparent: times the porosity), effective stress from the weight and seepage force.
  void initial_state(Simulation<Dim>& sim, const Run& r) const {
    auto& F = sim.fluids()[0];
    auto& S = sim.soils()[0];
    const Real g = sim.gravity().norm(), rho_w = F.water.rho0();
    const Real y0 = sample_[1], y1 = sample_[3];
    auto in_sample_column = [&](const Vec<Dim>& x) { return x[0] < sample_[2]; };
    auto head = [&](const Vec<Dim>& x) {
      if (!in_sample_column(x) || x[1] < y0) return tail0_;
      if (x[1] > y1) return tail0_ + r.h0;
      return tail0_ + r.h0 * (x[1] - y0) / L_;
    };
    auto& w = F.particles;
    for (Index i = 0; i < w.size(); ++i) {
      const Real p = std::max(0.0, rho_w * g * (head(w.x[i]) - w.x[i][1]));
      w.rho[i] = F.porosity[static_cast<std::size_t>(i)] * F.water.density(p);
      w.v[i] = steady_velocity(w.x[i], r.k, r.h0, F.porosity[static_cast<std::size_t>(i)]);
    }
    const Real n = S.seepage.porosity;
    const Real i0 = r.h0 / L_;
    const Real gamma_eff = (S.rho0 - (1.0 - n) * rho_w) * g + i0 * rho_w * g;  // gamma' + i gamma_w
    const auto& dp = std::get<DruckerPrager>(S.material).params();
    const Real K0 = dp.nu / (1.0 - dp.nu);
    set_k0_stress(S.particles, y1, gamma_eff, K0);
  }

  Sample measure(const Simulation<Dim>& sim) const {
    Sample out;
    out.t = sim.time();
    std::tie(out.q, out.porosity) = measure_flux(sim);
    out.level_up = level(sim.fluids()[0].particles, sample_[0], sample_[2]);
    out.level_tail = level(sim.fluids()[0].particles, tail_[0], tail_[1]);
    out.i_interior = interior_gradient(sim);
    std::tie(out.H_top, out.H_bot) = interior_line(sim);
    return out;
  }

  /// The least-squares line through (y, H) of the water particles in the sample's interior (away from the side
  /// walls and `interior_inset` inside both faces), evaluated at the top and the bottom face.
  std::pair<Real, Real> interior_line(const Simulation<Dim>& sim) const {
    const auto& w = sim.fluids()[0].particles;
    const Real rho_g = sim.fluids()[0].water.rho0() * sim.gravity().norm(), margin = wall_margin_;
    std::vector<Real> ys, Hs;
    for (Index i = 0; i < w.size(); ++i) {
      const Vec<Dim>& x = w.x[i];
      if (x[0] > sample_[0] + margin && x[0] < sample_[2] - margin && x[1] > sample_[1] + interior_inset &&
          x[1] < sample_[3] - interior_inset) {
        ys.push_back(x[1]);
        Hs.push_back(w.pressure[i] / rho_g + x[1]);
      }
    }
    if (ys.size() < 2) return {std::nan(""), std::nan("")};
    const Line line = fit_line(ys, Hs);
    return {line.intercept + line.slope * sample_[3], line.intercept + line.slope * sample_[1]};
  }

  /// Inside the sample, away from the porosity ramps at its faces: the total head's mean fall per unit length
  /// between two slabs two spacings thick, centred `interior_inset` inside the top and bottom faces (diagnostic: the
  /// gradient that drives the flux, against i = h / L, which includes the faces).
  Real interior_gradient(const Simulation<Dim>& sim) const {
    const auto& w = sim.fluids()[0].particles;
    const Real rho_g = sim.fluids()[0].water.rho0() * sim.gravity().norm(), margin = wall_margin_;
    const Real y_top = sample_[3] - interior_inset, y_bot = sample_[1] + interior_inset;
    Real h_top = 0, h_bot = 0;
    int n_top = 0, n_bot = 0;
    for (Index i = 0; i < w.size(); ++i) {
      const Vec<Dim>& x = w.x[i];
      if (!(x[0] > sample_[0] + margin && x[0] < sample_[2] - margin)) continue;
      const Real H = w.pressure[i] / rho_g + x[1];
      if (std::abs(x[1] - y_top) < dx_) h_top += H, ++n_top;
      if (std::abs(x[1] - y_bot) < dx_) h_bot += H, ++n_bot;
    }
    if (n_top == 0 || n_bot == 0) return std::nan("");
    return (h_top / n_top - h_bot / n_bot) / (y_top - y_bot);
  }
  static constexpr Real interior_inset = 0.05;  ///< m, beyond the ~2h-wide porosity ramp at each face

  /// Darcy flux (downwards positive) q = n (v_w - v_s), averaged over the middle section, and the mean n there.
  std::pair<Real, Real> measure_flux(const Simulation<Dim>& sim) const {
    const auto& F = sim.fluids()[0];
    const auto& w = F.particles;
    const auto& s = sim.soils()[0].particles;
    const Real margin = wall_margin_;  // away from the side walls (as every window)
    auto in_middle = [&](const Vec<Dim>& x) {
      return x[0] > sample_[0] + margin && x[0] < sample_[2] - margin && x[1] > middle_[0] && x[1] < middle_[1];
    };
    Real nv = 0, nsum = 0, vs = 0;
    int nw = 0, ns = 0;
    for (Index i = 0; i < w.size(); ++i)
      if (in_middle(w.x[i])) {
        const Real n = F.porosity_of(i);
        nv += n * w.v[i][1];
        nsum += n;
        ++nw;
      }
    for (Index i = 0; i < s.size(); ++i)
      if (in_middle(s.x[i])) {
        vs += s.v[i][1];
        ++ns;
      }
    const Real n = nsum / nw;
    return {-(nv / nw - n * vs / ns), n};
  }

  void run_one(Run& r, const RunContext& ctx, std::size_t k) {
    auto scene = io::build_scene<Dim>(*config_, dx_, r.study ? study_ : std::nullopt);
    auto& sim = *scene.sim;
    sim.soils()[0].seepage.permeability = r.k;
    drain_above(sim.fluids()[0], sample_[2], tail0_ + r.h0, dx_);  // the standpipe starts at h0
    initial_state(sim, r);
    sim.initialise();
    const auto& w = sim.fluids()[0].particles;
    const auto& s = sim.soils()[0].particles;
    r.water = w.size();
    r.soil = s.size();
    Real m0 = 0;
    for (Index i = 0; i < w.size(); ++i) m0 += w.mass[i];
    const auto x0 = s.x;
    // q is averaged over each output interval (every step): the WCSPH pressure noise of the pore water drives
    // a flux noise k dp / (gamma_w l) that a single instant would sample; levels are read at the output time.
    std::vector<Observer<Dim>> obs;
    Real q_sum = 0.0;
    int q_count = 0;
    obs.push_back({0.0, [&](const Simulation<Dim>& sm) {
                     q_sum += measure_flux(sm).first;
                     ++q_count;
                   }});
    obs.push_back({series_every_, [&](const Simulation<Dim>& sm) {
                     auto smp = measure(sm);
                     if (q_count > 0) smp.q = q_sum / q_count;
                     q_sum = 0.0;
                     q_count = 0;
                     r.series.push_back(smp);
                   }});
    run_until<Dim>(sim, end_, obs, [&](const ProgressInfo& pi) {
      ctx.progress((static_cast<double>(k) + pi.time / pi.end_time) / static_cast<double>(runs_.size()),
                   fmt::format("k = {} cm/s, h0 = {} m, dx = {} m{}: t = {:.2f} / {} s, {:.0f} steps/s, ETA {:.0f} s",
                               r.k * 100, r.h0, dx_, r.study ? ", kernel study" : "", pi.time, pi.end_time,
                               pi.steps_per_second, pi.eta_seconds));
    });
    Real m1 = 0;
    for (Index i = 0; i < w.size(); ++i) m1 += w.mass[i];
    r.mass_error = std::abs(m1 / m0 - 1.0);
    Real top0 = -1e300, top1 = -1e300;
    for (Index i = 0; i < s.size(); ++i) {
      r.max_displacement = std::max(r.max_displacement, (s.x[i] - x0[i]).norm());
      top0 = std::max(top0, x0[i][1]);
      top1 = std::max(top1, s.x[i][1]);
    }
    r.settlement = top0 - top1;
    evaluate_run(r);
    write(r, ctx, k, sim);
  }

  void evaluate_run(Run& r) const {
    std::vector<Real> ts, lnh;
    auto& is = r.is;
    auto& qs = r.qs;
    Real sum_k = 0;
    for (const auto& smp : r.series) {
      if (smp.t < skip_ - 1e-12) continue;
      const Real h = smp.level_up - smp.level_tail, i = h / L_;
      r.share_top += (smp.level_up - smp.H_top) / h;
      r.share_interior += (smp.H_top - smp.H_bot) / h;
      r.share_bottom += (smp.H_bot - smp.level_tail) / h;
      is.push_back(i);
      qs.push_back(smp.q);
      ts.push_back(smp.t);
      lnh.push_back(std::log(h));
      const Real ksph = smp.q / i;
      sum_k += ksph;
      r.max_k_error = std::max(r.max_k_error, std::abs(ksph / r.k - 1.0));
      r.max_k_interior_error = std::max(r.max_k_interior_error, std::abs(smp.q / (r.k * smp.i_interior) - 1.0));
      r.q_max = std::max(r.q_max, std::abs(smp.q));
    }
    r.mean_k = sum_k / static_cast<Real>(is.size());
    r.share_top /= static_cast<Real>(is.size());
    r.share_interior /= static_cast<Real>(is.size());
    r.share_bottom /= static_cast<Real>(is.size());
    r.decay = fit_line(ts, lnh).slope;
    const auto& a = r.series.front();
    const auto& b = r.series.back();
    r.drop = 1.0 - (b.level_up - b.level_tail) / (a.level_up - a.level_tail);
    r.volume_balance = (b.level_tail - a.level_tail) * Wt_ / ((a.level_up - b.level_up) * Ws_);
  }

  void write(const Run& r, const RunContext& ctx, std::size_t k, const Simulation<Dim>& sim) const {
    // A kernel study's files are named study_*.csv, so that the figures tell them from the checked runs.
    const std::string prefix = r.study ? "study_" : "";
    std::ofstream csv(ctx.out_dir / fmt::format("{}series_{}.csv", prefix, k));
    csv << fmt::format(
               "# falling head, k = {} m/s, h0 = {} m, dx = {} m, L = {} m, W_s = {} m, W_t = {} m, kernel = {}, "
               "h_over_dx = {}\n",
               r.k, r.h0, dx_, L_, Ws_, Wt_, kernel_names[sim.kernel().index()], sim.h() / dx_)
        << "t_s,standpipe_level_m,tail_level_m,h_m,i,q_m_per_s,k_sph_m_per_s,porosity,i_interior,H_top_face_m,"
           "H_bottom_face_m\n";
    for (const auto& smp : r.series) {
      const Real h = smp.level_up - smp.level_tail;
      csv << fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", smp.t, smp.level_up, smp.level_tail, h, h / L_, smp.q,
                         smp.q / (h / L_), smp.porosity, smp.i_interior, smp.H_top, smp.H_bot);
    }
    std::ofstream pc(ctx.out_dir / fmt::format("{}particles_{}.csv", prefix, k));
    pc << fmt::format(
        "# particles at t = {} s, k = {} m/s\nset,x_m,y_m,vx_m_per_s,vy_m_per_s,porosity,p_Pa\n"
        "# p: pore pressure of water particles, -sigma'_yy (effective) of soil particles\n",
        sim.time(), r.k);
    const auto& F = sim.fluids()[0];
    for (Index i = 0; i < F.particles.size(); ++i)
      pc << fmt::format("water,{},{},{},{},{},{}\n", F.particles.x[i][0], F.particles.x[i][1], F.particles.v[i][0],
                        F.particles.v[i][1], F.porosity[static_cast<std::size_t>(i)], F.particles.pressure[i]);
    const auto& s = sim.soils()[0].particles;
    for (Index i = 0; i < s.size(); ++i)
      pc << fmt::format("soil,{},{},{},{},{},{}\n", s.x[i][0], s.x[i][1], s.v[i][0], s.v[i][1],
                        sim.soils()[0].seepage.porosity_at(s.rho[i], sim.soils()[0].rho0), -s.stress[i](1, 1));
  }

  std::optional<io::Config> config_;
  std::optional<io::KernelChoice> study_;  ///< [check.kernel_study]
  Real wall_margin_ = 0;                   ///< measuring windows keep this far from the side walls [m]
  std::vector<Real> sample_, tail_, middle_;
  Real up0_ = 0, tail0_ = 0, skip_ = 0, k_tol_ = 0, icpt_tol_ = 0, decay_tol_ = 0, decay_min_drop_ = 0, disp_tol_ = 0;
  Real dx_ = 0, end_ = 0, series_every_ = 0, L_ = 0, Ws_ = 0, Wt_ = 0;
  std::vector<Run> runs_;
};

}  // namespace

std::unique_ptr<Case> make_falling_head() { return std::make_unique<FallingHead>(); }

}  // namespace sph::verify
