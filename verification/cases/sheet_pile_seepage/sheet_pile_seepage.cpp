/// sheet_pile_seepage (paper §6.2, Table 6): water seeps under a sheet pile from a high upstream reservoir through
/// a saturated sand layer held in place. At steady state the SPH discharge per unit width and the mean upward
/// gradient in Terzaghi's prism beside the pile are compared with the independent finite-volume solution of
/// Laplace's equation for the total head on the same section (analytic/steady_seepage.hpp). Both are normalised
/// by the head difference between the two free surfaces at the same instant, which the steady solution is linear
/// in. The report also gives the SPH head field against the reference's, and Terzaghi's factor of safety
/// against heave at the paper's head.
#include "cases.hpp"
#include "convergence.hpp"
#include "steady_seepage.hpp"

#include <sph/io/scene.hpp>
#include <sph/scheme/driver.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <optional>

namespace sph::verify {
namespace {

constexpr int Dim = 2;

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
  Real mass_error = 0, pile_force = 0, head_error = 0;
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
    rho_sat_ = chk.real("critical_density", io::Bounds::positive());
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
    g_ = sim.gravity().norm();
    // The reference: unit head and permeability, so that Q / (k h) and i / h are its outputs.
    section_ = {
        soil_.x1 - soil_.x0, soil_.y1 - soil_.y0, 0.5 * (pile_[0] + pile_[1]), pile_[1] - pile_[0], D_, 1.0, 1.0};
    try {
      reference_ = analytic::solve_sheet_pile(section_, ref_dx_);
    } catch (const std::invalid_argument& e) {
      chk.fail("reference_dx", e.what());
    }
  }

  void run(const RunContext& ctx) override {
    for (std::size_t k = 0; k < levels_.size(); ++k) run_level(levels_[k], ctx, k);
    write_reference(ctx);
  }

  void run_level(Level& lv, const RunContext& ctx, std::size_t k) {
    dx_ = lv.dx;
    auto scene = io::build_scene<Dim>(*config_, lv.dx);
    auto& sim = *scene.sim;
    sim.set_time_step(lv.dt);
    initial_state(sim);
    sim.initialise();
    const auto& w = sim.fluids()[0].particles;
    lv.water = w.size();
    lv.soil = sim.soils()[0].particles.size();
    write_particles(ctx.out_dir / fmt::format("particles_start_{}.csv", k), sim);
    auto& series = lv.series;
    Real m0 = 0;
    for (Index i = 0; i < w.size(); ++i) m0 += w.mass[i];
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
    Real m1 = 0;
    for (Index i = 0; i < w.size(); ++i) m1 += w.mass[i];
    lv.mass_error = std::abs(m1 / m0 - 1.0);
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
                                        "case 5: within 10 %)",
                                        pile_[0], pile_[1], soil_.y0, soil_.y1 - D_));
      checks.relative(fmt::format("Terzaghi's prism gradient i / h, {}, {}", tag, when), i, reference_.prism_gradient,
                      i_tol_, "1/m",
                      ref + fmt::format("; prism depth D = {} m, width D/2 beside the pile; i = mean upward Darcy flux "
                                        "/ k (REFERENCE.md case 5: within 10 %)",
                                        D_));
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
      checks.at_most(fmt::format("relative change of the water mass, {}", tag), lv.mass_error, 0.0, 1e-12, "-",
                     fmt::format("mass conservation: {} water particles of constant mass", lv.water));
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
    const Real i_c = (rho_sat_ - rho_w_) / rho_w_;
    const Real h_paper = up0_ - down0_;
    checks.info(fmt::format("Terzaghi factor of safety against heave at h = {:.3g} m, F = i_c / i_prism", h_paper),
                i_c / (reference_.prism_gradient * h_paper), "-",
                fmt::format("i_c = (rho_sat - rho_w) / rho_w = {:.3f}; reference prism gradient {:.4f} h", i_c,
                            reference_.prism_gradient));
    checks.info("head for F = 2", i_c / (2.0 * reference_.prism_gradient), "m", "the head of a no-heave control run");
  }

 private:
  /// Level of the free surface over x in (x0, x1): the mean height of the top particle row plus dx/2.
  Real level(const ParticleSet<Dim>& p, Real x0, Real x1) const {
    Real top = -1e300;
    for (Index i = 0; i < p.size(); ++i)
      if (p.x[i][0] > x0 && p.x[i][0] < x1) top = std::max(top, p.x[i][1]);
    Real s = 0;
    int n = 0;
    for (Index i = 0; i < p.size(); ++i)
      if (p.x[i][0] > x0 && p.x[i][0] < x1 && p.x[i][1] > top - 0.5 * dx_) {
        s += p.x[i][1];
        ++n;
      }
    return n > 0 ? s / n + 0.5 * dx_ : std::nan("");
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
    return {qx / ws * (strip.y1 - strip.y0), qy / wp / k_};
  }

  std::size_t pile_set(const Simulation<Dim>& sim) const {
    for (std::size_t b = 0; b < sim.boundaries().size(); ++b)
      if (sim.boundaries()[b].particles.name() == "pile") return b;
    config_->fail("boundary", "sheet_pile_seepage needs a [[boundary]] named \"pile\"");
  }

  /// Each side hydrostatic to its own free surface (also below the pile's tip), the water at rest.
  void initial_state(Simulation<Dim>& sim) const {
    auto& F = sim.fluids()[0];
    auto& w = F.particles;
    const Real centre = 0.5 * (pile_[0] + pile_[1]);
    for (Index i = 0; i < w.size(); ++i) {
      const Real surface = w.x[i][0] < centre ? up0_ : down0_;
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

  void write_particles(const std::filesystem::path& file, const Simulation<Dim>& sim) const {
    const auto& F = sim.fluids()[0];
    const auto& w = F.particles;
    const Real up = level(w, soil_.x0, pile_[0]), down = level(w, pile_[1], soil_.x1);
    std::ofstream pc(file);
    pc << fmt::format("# particles at t = {} s; head = p / (rho_w g) + y - downstream level, h = {} m\n", sim.time(),
                      up - down)
       << "set,x_m,y_m,vx_m_per_s,vy_m_per_s,porosity,p_Pa,head_m\n";
    for (Index i = 0; i < w.size(); ++i)
      pc << fmt::format("water,{},{},{},{},{},{},{}\n", w.x[i][0], w.x[i][1], w.v[i][0], w.v[i][1], F.porosity_of(i),
                        w.pressure[i], sph_head(sim, i, down));
    const auto& s = sim.soils()[0].particles;
    for (Index i = 0; i < s.size(); ++i)
      pc << fmt::format("soil,{},{},0,0,{},0,nan\n", s.x[i][0], s.x[i][1], sim.soils()[0].seepage.porosity);
    for (const auto& b : sim.boundaries())
      for (Index i = 0; i < b.particles.size(); ++i)
        pc << fmt::format("{},{},{},0,0,0,{},nan\n", b.particles.name() == "pile" ? "pile" : "wall",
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
};

}  // namespace

std::unique_ptr<Case> make_sheet_pile_seepage() { return std::make_unique<SheetPileSeepage>(); }

}  // namespace sph::verify
