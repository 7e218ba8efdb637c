/// consolidation (Terzaghi 1925, issue #5's optional check): a saturated elastic column, drained at the top and
/// impermeable at the base, is loaded on its surface. The excess pore pressure at the base, the degree of
/// consolidation from the surface's settlement and the pressure profiles (isochrones) are compared at every output
/// time with the one-dimensional theory for a compressible pore fluid and the load's ramp
/// (analytic/consolidation.hpp).
#include "consolidation.hpp"
#include "cases.hpp"
#include "reservoir.hpp"
#include "surface_load.hpp"

#include <sph/io/scene.hpp>
#include <sph/scheme/driver.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>

namespace sph::verify {
namespace {

constexpr int Dim = 2;

struct Sample {
  Real t = 0, load = 0, level = 0;
  Real u_base = 0;                          ///< mean excess pore pressure of the bottom row of soil particles [Pa]
  Real settlement = 0;                      ///< mean downward displacement of the top row of soil particles [m]
  Real u_base_ref = 0, settlement_ref = 0;  ///< the reference at the same depths (set by evaluate_level)
};

struct Isochrone {
  Real T = 0, t = 0;
  std::vector<Real> z, u;     ///< row depth below the surface [m] and its mean excess pore pressure [Pa]
  std::vector<Real> u_ref{};  ///< the reference at those depths (set by evaluate_level)
};

struct RowState {
  Real settlement = 0, sigma_yy = 0;  ///< mean downward displacement [m] and sigma_yy [Pa] of the row's particles
  Real settlement_ref = 0;            ///< the reference's settlement at the row's depth [m]
  Real strain = 0, strain_ref = 0;    ///< vertical strain between this row and the next below, and the reference's
};

struct Level {
  Real dx = 0;
  std::vector<Sample> series{};
  std::vector<Isochrone> isochrones{};
  Real z_base = 0;  ///< depth of the bottom row's centres below the surface
  Index soil = 0, water = 0;
  Real mass_error = 0;
  // Evaluated:
  Real max_u_error = 0, t_u_error = 0, max_U_error = 0, t_U_error = 0;
  Real u_start = 0, u_start_ref = 0;  ///< base pressure at t = start
  std::vector<Real> isochrone_rms{};
  std::vector<RowState> profile{};  ///< each row at the end of the run (top first)
  Real strain_spread = 0;           ///< max |strain_r / strain_ref_r - 1| over the top ten rows at the end
};

class Consolidation final : public Case {
 public:
  void setup(const io::Config& config, const io::Config& tier, const RunContext&) override {
    config_ = config;
    const auto chk = config.table("check");
    top_ = chk.real("soil_top", io::Bounds::positive());
    q_ = chk.real("load", io::Bounds::positive());
    ramp_ = chk.real("ramp", io::Bounds::positive());
    start_ = chk.real("start", io::Bounds::non_negative());
    if (start_ < ramp_)
      chk.fail("start", fmt::format("= {} s must not precede the end of the ramp, {} s", start_, ramp_));
    u_tol_ = chk.real("pressure_tolerance", io::Bounds::positive());
    U_tol_ = chk.real("degree_tolerance", io::Bounds::positive());
    iso_tol_ = chk.real("isochrone_tolerance", io::Bounds::positive());
    iso_T_ = chk.reals("isochrones", io::Bounds::positive());
    end_ = tier.real("end", io::Bounds::positive());
    if (!(end_ > start_)) tier.fail("end", fmt::format("= {} s must exceed check.start = {} s", end_, start_));
    levels_.push_back({tier.real("dx", io::Bounds::positive())});
    for (const Real dx : tier.reals("refinement", io::Bounds::positive())) {
      if (!(dx < levels_.front().dx))
        tier.fail("refinement", fmt::format("{} m is not finer than dx = {} m", dx, levels_.front().dx));
      levels_.push_back({dx});
    }

    auto scene = io::build_scene<Dim>(config, levels_.front().dx);
    const auto& sim = *scene.sim;
    if (sim.soils().size() != 1 || sim.fluids().size() != 1 || !sim.soils()[0].seepage.enabled())
      config.fail("soil", "consolidation needs one [[soil]] with [soil.seepage] and one [[fluid]]");
    const auto* le = std::get_if<LinearElastic>(&sim.soils()[0].material);
    if (le == nullptr)
      config.fail("soil", "consolidation compares with a linear skeleton: use model = \"linear_elastic\"");
    const auto& S = sim.soils()[0];
    const auto& F = sim.fluids()[0];
    Real y_lo = 1e300, y_hi = -1e300;
    for (const auto& x : S.particles.x) y_lo = std::min(y_lo, x[1]), y_hi = std::max(y_hi, x[1]);
    const Real dx0 = levels_.front().dx;
    if (std::abs(y_hi + 0.5 * dx0 - top_) > 1e-9)
      chk.fail("soil_top", fmt::format("= {} m, but the soil's top row is at {} m (its surface at {} m)", top_, y_hi,
                                       y_hi + 0.5 * dx0));
    H_ = top_ - (y_lo - 0.5 * dx0);
    E_ = le->params().E;
    nu_ = le->params().nu;
    const Real E_oed = E_ * (1.0 - nu_) / ((1.0 + nu_) * (1.0 - 2.0 * nu_));
    const Real K_w = F.water.rho0() * F.water.c0() * F.water.c0();
    ref_.H = H_;
    ref_.m_v = 1.0 / E_oed;
    ref_.n_beta = S.seepage.porosity / K_w;
    ref_.k_over_gamma = S.seepage.permeability / (F.water.rho0() * sim.gravity().norm());
    ref_.ramp = ramp_;
    const Real q = q_, tr = ramp_;
    ref_.load = [q, tr](Real t) { return t >= tr ? q : q * 0.5 * (1.0 - std::cos(pi * t / tr)); };
    ref_.load_rate = [q, tr](Real t) { return t >= tr || t < 0.0 ? 0.0 : q * 0.5 * pi / tr * std::sin(pi * t / tr); };
    series_every_ = scene.output.series_every;
    if (!(series_every_ > 0.0)) config.fail("output", "series_every must be > 0 (the checks' output times)");
    for (const Real T : iso_T_)
      if (T * H_ * H_ / ref_.c_v() > end_)
        chk.fail("isochrones", fmt::format("T = {} is reached at t = {:.4g} s, after the tier's end = {} s", T,
                                           T * H_ * H_ / ref_.c_v(), end_));
  }

  void run(const RunContext& ctx) override {
    for (std::size_t k = 0; k < levels_.size(); ++k) run_one(levels_[k], ctx, k);
  }

  void evaluate(CheckList& checks) override {
    const Real u0 = ref_.B() * q_;
    const std::string theory = fmt::format(
        "Terzaghi 1-D with a compressible pore fluid (Verruijt 2012; Biot 1941): c_v = k / (gamma_w (m_v + n / K_w)) = "
        "{:.4g} m^2/s, u0 = B q, B = m_v / (m_v + n / K_w) = {:.4f}; the load's {} s ramp by Duhamel's integral",
        ref_.c_v(), ref_.B(), ramp_);
    for (const auto& L : levels_) {
      const std::string tag = fmt::format("dx = {} m", L.dx);
      checks.at_most(fmt::format("max |u_base - u_ref| / u0 over t = {}-{} s, {}", start_, end_, tag), L.max_u_error,
                     0.0, u_tol_, "-",
                     fmt::format("{}; worst at t = {:.3f} s (T = {:.3f}); base row {:.4f} m below the surface", theory,
                                 L.t_u_error, ref_.time_factor(L.t_u_error), L.z_base));
      checks.at_most(
          fmt::format("max |U_sph - U_ref| over t = {}-{} s, {}", start_, end_, tag), L.max_U_error, 0.0, U_tol_, "-",
          fmt::format("degree of consolidation from the settlement of the top row's centres (depth dx/2), U = (s - "
                      "s_0) / (s_inf - s_0), s_inf = m_v q (H - dx/2) = {:.4g} m, s_0 = (1 - B) s_inf, against the "
                      "reference's U at the same depth; worst at t = {:.3f} s (T = {:.3f})",
                      ref_.m_v * q_ * (H_ - 0.5 * L.dx), L.t_U_error, ref_.time_factor(L.t_U_error)));
      for (std::size_t j = 0; j < L.isochrones.size(); ++j)
        checks.at_most(fmt::format("RMS of (u_sph - u_ref) / u0 over the rows at T = {}, {}", L.isochrones[j].T, tag),
                       L.isochrone_rms[j], 0.0, iso_tol_, "-",
                       fmt::format("isochrone at t = {:.4f} s, {} rows of soil particles", L.isochrones[j].t,
                                   L.isochrones[j].z.size()));
      checks.info(fmt::format("u_base / u0 at t = {} s, {}", start_, tag), L.u_start / u0, "-",
                  fmt::format("reference {:.4f} (the base has barely drained by then)", L.u_start_ref / u0));
      checks.info(fmt::format("max |strain / strain_ref - 1| of the top ten rows at t = {} s, {}", end_, tag),
                  L.strain_spread, "-",
                  "each row's vertical strain (its settlement less the next row's, over dx) against the reference's "
                  "between the same depths; profile_*.csv has every row");
      checks.info(fmt::format("relative change of the water mass, {}", tag), L.mass_error, "-",
                  fmt::format("{} water particles; their masses are constant and none can leave (validate_state stops "
                              "a run that loses one), so this is a record, not a check",
                              L.water));
    }
  }

 private:
  /// Level of the free water over the whole strip (reservoir.hpp).
  static Real level(const ParticleSet<Dim>& p, Real dx) { return free_surface_level(p, -1e300, 1e300, dx); }

  /// Geostatic start: hydrostatic pore water under the free water's level (densities from the equation of state,
  /// times the porosity), effective stress sigma'_v = -gamma' d, sigma'_h = K0 sigma'_v, K0 = nu / (1 - nu).
  void initial_state(Simulation<Dim>& sim, Real dx) const {
    auto& F = sim.fluids()[0];
    auto& S = sim.soils()[0];
    const Real g = sim.gravity().norm(), rho_w = F.water.rho0();
    const Real h_w = level(F.particles, dx);
    auto& w = F.particles;
    for (Index i = 0; i < w.size(); ++i)
      w.rho[i] = F.porosity_of(i) * F.water.density(std::max(0.0, rho_w * g * (h_w - w.x[i][1])));
    const Real n = S.seepage.porosity;
    const Real gamma_b = (S.rho0 - (1.0 - n) * rho_w) * g;  // buoyant unit weight of the mixture's skeleton
    const Real K0 = nu_ / (1.0 - nu_);
    set_k0_stress(S.particles, top_, gamma_b, K0);
  }

  /// Excess pore pressure of each soil particle: its interpolated pore pressure less the hydrostatic pressure under
  /// the free water's current level (NaN before the first step, which interpolates it).
  std::vector<Real> excess(const Simulation<Dim>& sim, Real dx) const {
    const auto& S = sim.soils()[0];
    const auto& F = sim.fluids()[0];
    const Real rho_g = F.water.rho0() * sim.gravity().norm(), h_w = level(F.particles, dx);
    std::vector<Real> u(static_cast<std::size_t>(S.particles.size()), std::nan(""));
    if (S.pore_pressure.size() != u.size()) return u;  // before the first step: not yet interpolated
    for (Index i = 0; i < S.particles.size(); ++i)
      u[static_cast<std::size_t>(i)] =
          S.pore_pressure[static_cast<std::size_t>(i)] - rho_g * (h_w - S.particles.x[i][1]);
    return u;
  }

  void run_one(Level& L, const RunContext& ctx, std::size_t k) {
    auto scene = io::build_scene<Dim>(*config_, L.dx);
    auto& sim = *scene.sim;
    const Real end = end_;
    initial_state(sim, L.dx);
    sim.initialise();
    auto& S = sim.soils()[0];
    const auto& s = S.particles;
    const auto& w = sim.fluids()[0].particles;
    L.soil = s.size();
    L.water = w.size();
    Real m0 = 0;
    for (const Real m : w.mass) m0 += m;
    const auto x0 = s.x;
    // Rows by the initial lattice position: row r has its centres at depth (r + 1/2) dx.
    std::vector<int> row(static_cast<std::size_t>(s.size()));
    std::vector<Index> top_row;
    int rows = 0;
    for (Index i = 0; i < s.size(); ++i) {
      const int r = static_cast<int>(std::floor((top_ - x0[i][1]) / L.dx));
      row[static_cast<std::size_t>(i)] = r;
      rows = std::max(rows, r + 1);
      if (r == 0) top_row.push_back(i);
    }
    L.z_base = (rows - 0.5) * L.dx;
    S.external_acceleration.assign(static_cast<std::size_t>(s.size()), Vec<Dim>::Zero());
    const auto share = traction_shares<Dim>(sim.kernel(), L.dx, rows);
    auto apply_load = [&](Real t) {
      const Real q = ref_.load(t);
      for (Index i = 0; i < s.size(); ++i) {
        const auto r = static_cast<std::size_t>(row[static_cast<std::size_t>(i)]);
        S.external_acceleration[static_cast<std::size_t>(i)] = Vec<Dim>(0.0, -q * L.dx * share[r] / s.mass[i]);
      }
    };
    std::vector<Real> iso_t;
    for (const Real T : iso_T_) iso_t.push_back(T * H_ * H_ / ref_.c_v());
    std::size_t next_iso = 0;
    std::vector<Observer<Dim>> obs;
    obs.push_back({0.0, [&](const Simulation<Dim>& sm) {
                     apply_load(sm.time());  // the load of the next step
                     // Isochrones at the first step at or after each time (the step is 1/3200 of the smallest).
                     while (next_iso < iso_t.size() && sm.time() >= iso_t[next_iso] - 1e-12) {
                       const auto u = excess(sm, L.dx);
                       Isochrone c{iso_T_[next_iso], sm.time(), std::vector<Real>(static_cast<std::size_t>(rows), 0.0),
                                   std::vector<Real>(static_cast<std::size_t>(rows), 0.0)};
                       std::vector<int> count(static_cast<std::size_t>(rows), 0);
                       for (Index i = 0; i < s.size(); ++i) {
                         const auto r = static_cast<std::size_t>(row[static_cast<std::size_t>(i)]);
                         c.u[r] += u[static_cast<std::size_t>(i)];
                         ++count[r];
                       }
                       for (int r = 0; r < rows; ++r) {
                         c.z[static_cast<std::size_t>(r)] = (r + 0.5) * L.dx;
                         c.u[static_cast<std::size_t>(r)] /= std::max(1, count[static_cast<std::size_t>(r)]);
                       }
                       L.isochrones.push_back(std::move(c));
                       ++next_iso;
                     }
                   }});
    obs.push_back({series_every_, [&](const Simulation<Dim>& sm) {
                     const auto u = excess(sm, L.dx);
                     Sample smp;
                     smp.t = sm.time();
                     smp.load = ref_.load(sm.time());
                     smp.level = level(sm.fluids()[0].particles, L.dx);
                     Real ub = 0, st = 0;
                     int nb = 0;
                     for (Index i = 0; i < s.size(); ++i)
                       if (row[static_cast<std::size_t>(i)] == rows - 1) ub += u[static_cast<std::size_t>(i)], ++nb;
                     for (const Index i : top_row) st += x0[i][1] - s.x[i][1];
                     smp.u_base = ub / nb;
                     smp.settlement = st / static_cast<Real>(top_row.size());
                     L.series.push_back(smp);
                   }});
    run_until<Dim>(sim, end, obs, [&](const ProgressInfo& pi) {
      ctx.progress((static_cast<double>(k) + pi.time / pi.end_time) / static_cast<double>(levels_.size()),
                   fmt::format("dx = {} m: t = {:.3f} / {} s, {:.0f} steps/s, ETA {:.0f} s", L.dx, pi.time, pi.end_time,
                               pi.steps_per_second, pi.eta_seconds));
    });
    // The final profile: each row's mean settlement and sigma_yy, and the strain between it and the row below.
    L.profile.assign(static_cast<std::size_t>(rows), RowState{});
    std::vector<int> count(static_cast<std::size_t>(rows), 0);
    for (Index i = 0; i < s.size(); ++i) {
      auto& rs = L.profile[static_cast<std::size_t>(row[static_cast<std::size_t>(i)])];
      rs.settlement += x0[i][1] - s.x[i][1];
      rs.sigma_yy += s.stress[i](1, 1);
      ++count[static_cast<std::size_t>(row[static_cast<std::size_t>(i)])];
    }
    for (std::size_t r = 0; r < L.profile.size(); ++r) {
      L.profile[r].settlement /= count[r];
      L.profile[r].sigma_yy /= count[r];
    }
    for (std::size_t r = 0; r + 1 < L.profile.size(); ++r)
      L.profile[r].strain = (L.profile[r].settlement - L.profile[r + 1].settlement) / L.dx;
    Real m1 = 0;
    for (const Real m : w.mass) m1 += m;
    L.mass_error = std::abs(m1 / m0 - 1.0);
    evaluate_level(L);
    write(L, ctx, k);
  }

  /// U from the settlement of the top row's centres, at depth z0 = dx/2 (the row that is measured):
  /// (s - s_0) / (s_inf - s_0) with s_inf = m_v q (H - z0) and s_0 = (1 - B) s_inf, the undrained settlement of the
  /// full load there. The reference's U is taken at the same depth (Consolidation::settlement_at).
  Real degree(Real settlement, Real z0) const {
    const Real s_inf = ref_.m_v * q_ * (H_ - z0), s_0 = (1.0 - ref_.B()) * s_inf;
    return (settlement - s_0) / (s_inf - s_0);
  }

  void evaluate_level(Level& L) const {
    const Real u0 = ref_.B() * q_, z0 = 0.5 * L.dx;
    bool first = true;
    for (auto& smp : L.series) {  // the reference once per output time (the CSV reuses it)
      smp.u_base_ref = ref_.pressure(L.z_base, smp.t);
      smp.settlement_ref = ref_.settlement_at(z0, smp.t);
      if (smp.t < start_ - 1e-12) continue;
      if (first) L.u_start = smp.u_base, L.u_start_ref = smp.u_base_ref, first = false;
      const Real eu = std::abs(smp.u_base - smp.u_base_ref) / u0;
      if (eu > L.max_u_error) L.max_u_error = eu, L.t_u_error = smp.t;
      const Real eU = std::abs(degree(smp.settlement, z0) - degree(smp.settlement_ref, z0));
      if (eU > L.max_U_error) L.max_U_error = eU, L.t_U_error = smp.t;
    }
    for (auto& c : L.isochrones) {
      Real sum = 0;
      for (std::size_t r = 0; r < c.z.size(); ++r) {
        c.u_ref.push_back(ref_.pressure(c.z[r], c.t));
        const Real e = (c.u[r] - c.u_ref[r]) / u0;
        sum += e * e;
      }
      L.isochrone_rms.push_back(std::sqrt(sum / static_cast<Real>(c.z.size())));
    }
    // The rows' strains at the end against the reference's between the same depths.
    const Real t_end = L.series.empty() ? 0.0 : L.series.back().t;
    for (std::size_t r = 0; r < L.profile.size(); ++r)  // one nested quadrature per row
      L.profile[r].settlement_ref = ref_.settlement_at((static_cast<Real>(r) + 0.5) * L.dx, t_end);
    for (std::size_t r = 0; r + 1 < L.profile.size(); ++r) {
      L.profile[r].strain_ref = (L.profile[r].settlement_ref - L.profile[r + 1].settlement_ref) / L.dx;
      if (r < 10)
        L.strain_spread = std::max(L.strain_spread, std::abs(L.profile[r].strain / L.profile[r].strain_ref - 1));
    }
  }

  void write(const Level& L, const RunContext& ctx, std::size_t k) const {
    const Real u0 = ref_.B() * q_;
    std::ofstream csv(ctx.out_dir / fmt::format("series_{}.csv", k));
    csv << fmt::format(
               "# consolidation, dx = {} m, H = {} m, q = {} Pa, ramp = {} s, c_v = {} m^2/s, B = {}, m_v = {} 1/Pa, "
               "start = {} s\n",
               L.dx, H_, q_, ramp_, ref_.c_v(), ref_.B(), ref_.m_v, start_)
        << "t_s,T,load_Pa,level_m,u_base_Pa,u_base_ref_Pa,settlement_m,settlement_ref_m,U_sph,U_ref,U_step\n";
    const Real z0 = 0.5 * L.dx;
    for (const auto& smp : L.series) {
      const Real T = ref_.time_factor(smp.t);
      csv << fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", smp.t, T, smp.load, smp.level, smp.u_base,
                         smp.u_base_ref, smp.settlement, smp.settlement_ref, degree(smp.settlement, z0),
                         degree(smp.settlement_ref, z0), analytic::terzaghi_degree(T));
    }
    std::ofstream prof(ctx.out_dir / fmt::format("profile_{}.csv", k));
    prof << fmt::format("# consolidation profile at the end of the run, t = {} s, dx = {} m\n",
                        L.series.empty() ? 0.0 : L.series.back().t, L.dx)
         << "z_m,settlement_m,strain,strain_ref,sigma_yy_Pa\n";
    for (std::size_t r = 0; r < L.profile.size(); ++r)
      prof << fmt::format("{},{},{},{},{}\n", (static_cast<Real>(r) + 0.5) * L.dx, L.profile[r].settlement,
                          L.profile[r].strain, L.profile[r].strain_ref, L.profile[r].sigma_yy);
    std::ofstream iso(ctx.out_dir / fmt::format("isochrones_{}.csv", k));
    iso << fmt::format("# consolidation isochrones, dx = {} m, H = {} m, u0 = B q = {} Pa\n", L.dx, H_, u0)
        << "T,t_s,z_m,z_over_H,u_over_u0,u_ref_over_u0\n";
    for (const auto& c : L.isochrones)
      for (std::size_t r = 0; r < c.z.size(); ++r)
        iso << fmt::format("{},{},{},{},{},{}\n", c.T, c.t, c.z[r], c.z[r] / H_, c.u[r] / u0, c.u_ref[r] / u0);
  }

  std::optional<io::Config> config_;
  Real top_ = 0, q_ = 0, ramp_ = 0, start_ = 0, u_tol_ = 0, U_tol_ = 0, iso_tol_ = 0, end_ = 0, series_every_ = 0;
  Real H_ = 0, E_ = 0, nu_ = 0;
  std::vector<Real> iso_T_;
  std::vector<Level> levels_;
  analytic::Consolidation ref_;
};

}  // namespace

std::unique_ptr<Case> make_consolidation() { return std::make_unique<Consolidation>(); }

}  // namespace sph::verify
