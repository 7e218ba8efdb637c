/// geostatic_column: a soil column settles under gravity (damped) to sigma_v = gamma d, sigma_h = K0 sigma_v,
/// K0 = nu/(1 - nu); three resolutions give the observed order of the errors and the GCI of a probe.
#include "cases.hpp"
#include "convergence.hpp"

#include <sph/io/scene.hpp>
#include <sph/scheme/driver.hpp>

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <optional>

namespace sph::verify {
namespace {

constexpr int Dim = 2;

struct Level {
  Real dx = 0.0;
  Real err_v = 0.0, err_h = 0.0;  ///< relative L2 errors of sigma_v and sigma_h over the interior particles
  Real probe = 0.0;               ///< mean sigma_v / (-gamma d) over interior particles near mid-depth
  Index particles = 0;
};

class GeostaticColumn final : public Case {
 public:
  void setup(const io::Config& config, const io::Config& tier, const RunContext&) override {
    config_ = config;
    const auto chk = config.table("check");
    width_ = chk.real("width", io::Bounds::positive());
    depth_ = chk.real("depth", io::Bounds::positive());
    skip_layers_ = static_cast<int>(chk.integer("skip_layers", 0, 10));
    margin_ = chk.real("wall_margin", io::Bounds::non_negative());
    average_from_ = chk.real("average_from", io::Bounds::half_open(0.0, 1.0));
    tolerance_ = chk.real("tolerance", io::Bounds::positive());
    const Real dx = tier.real("dx", io::Bounds::positive());
    levels_ = {{4.0 * dx}, {2.0 * dx}, {dx}};
    auto scene = io::build_scene<Dim>(config, dx);
    if (scene.sim->soils().size() != 1) config.fail("soil", "geostatic_column needs exactly one [[soil]] set");
    const auto& m = scene.sim->soils()[0].material;
    const auto* le = std::get_if<LinearElastic>(&m);
    if (!le) config.fail("soil", "geostatic_column compares with elasticity: use model = \"linear_elastic\"");
    nu_ = le->params().nu;
  }

  void run(const RunContext& ctx) override {
    for (std::size_t k = 0; k < levels_.size(); ++k) run_level(levels_[k], ctx, k);
  }

  void evaluate(CheckList& checks) override {
    const auto& f = levels_.back();
    const Real K0 = nu_ / (1.0 - nu_);
    const std::string where = fmt::format("dx = {} m, away from the walls and the top {} layers", f.dx, skip_layers_);
    checks.at_most("relative L2 error of sigma_v against gamma d, " + where, f.err_v, 0.0, tolerance_, "-",
                   "geostatic stress: the weight of the soil above (issue #4: within 3 %)");
    checks.at_most("relative L2 error of sigma_h against K0 gamma d, " + where, f.err_h, 0.0, tolerance_, "-",
                   fmt::format("oedometric elasticity K0 = nu/(1 - nu) = {:.4f} (issue #4: within 3 %)", K0));
    std::vector<double> dx, ev, eh;
    for (const auto& l : levels_) {
      dx.push_back(l.dx);
      ev.push_back(l.err_v);
      eh.push_back(l.err_h);
      checks.info(fmt::format("sigma_v / sigma_h L2 errors at dx = {} m ({} particles)", l.dx, l.particles), l.err_v,
                  "-", fmt::format("sigma_h {:.4g}", l.err_h));
    }
    checks.info("observed order of the sigma_v error", observed_order(dx, ev), "-", "3 levels, ratio 2");
    checks.info("observed order of the sigma_h error", observed_order(dx, eh), "-", "3 levels, ratio 2");
    const auto g = grid_convergence(levels_[2].probe, levels_[1].probe, levels_[0].probe, 2.0);
    checks.info("probe sigma_v/(gamma d) near mid-depth, finest", levels_[2].probe, "-",
                fmt::format("levels {:.5f} / {:.5f} / {:.5f}", levels_[0].probe, levels_[1].probe, levels_[2].probe));
    checks.info("probe observed order (Roache 1994)", g.order, "-", g.monotone ? "monotone" : "not monotone");
    checks.info("probe GCI (fine grid, Fs = 1.25)", g.gci_fine, "-", "Roache (1994), J. Fluids Eng. 116:405");
  }

 private:
  void run_level(Level& lvl, const RunContext& ctx, std::size_t k) {
    auto scene = io::build_scene<Dim>(*config_, lvl.dx);
    auto& sim = *scene.sim;
    sim.initialise();
    const auto& p0 = sim.soils()[0].particles;
    const Index n = p0.size();
    lvl.particles = n;
    const Real gamma = sim.soils()[0].rho0 * sim.gravity().norm();
    const auto x0 = p0.x;
    std::vector<Real> sv(static_cast<std::size_t>(n), 0.0), sh(static_cast<std::size_t>(n), 0.0);
    int samples = 0;
    const Real t_avg = average_from_ * scene.output.end_time;
    std::vector<Observer<Dim>> obs;
    obs.push_back({scene.output.series_every, [&](const Simulation<Dim>& s) {
                     if (s.time() < t_avg) return;
                     const auto& p = s.soils()[0].particles;
                     for (Index i = 0; i < n; ++i) {
                       sv[i] += p.stress[i](1, 1);
                       sh[i] += p.stress[i](0, 0);
                     }
                     ++samples;
                   }});
    const double f0 = static_cast<double>(k) / static_cast<double>(levels_.size());
    run_until<Dim>(sim, scene.output.end_time, obs, [&](const ProgressInfo& pi) {
      ctx.progress(f0 + pi.time / pi.end_time / static_cast<double>(levels_.size()),
                   fmt::format("dx = {} m: t = {:.3f} / {} s, {:.0f} steps/s", lvl.dx, pi.time, pi.end_time,
                               pi.steps_per_second));
    });
    const Real K0 = nu_ / (1.0 - nu_), m = margin_ * lvl.dx;
    Real nv = 0, dv = 0, nh = 0, dh = 0, probe = 0;
    int np = 0;
    std::ofstream csv(ctx.out_dir / fmt::format("stress_dx{}.csv", k));
    csv << "# time-averaged stresses against depth; dx = " << lvl.dx << " m, gamma = " << gamma << " N/m3, K0 = " << K0
        << "\ndepth_m,x_m,sigma_v_Pa,sigma_h_Pa,interior\n";
    for (Index i = 0; i < n; ++i) {
      const Real d = depth_ - x0[i][1];
      const Real v = sv[i] / samples, hh = sh[i] / samples, ref = -gamma * d;
      const bool interior = d >= (skip_layers_ + 0.5) * lvl.dx - 1e-12 && x0[i][0] >= m && x0[i][0] <= width_ - m &&
                            x0[i][1] >= m;
      csv << fmt::format("{},{},{},{},{}\n", d, x0[i][0], v, hh, interior ? 1 : 0);
      if (!interior) continue;
      nv += (v - ref) * (v - ref);
      dv += ref * ref;
      nh += (hh - K0 * ref) * (hh - K0 * ref);
      dh += K0 * K0 * ref * ref;
      if (std::abs(x0[i][1] - 0.5 * depth_) <= 0.5 * lvl.dx + 1e-12) {
        probe += v / ref;
        ++np;
      }
    }
    lvl.err_v = std::sqrt(nv / dv);
    lvl.err_h = std::sqrt(nh / dh);
    lvl.probe = np > 0 ? probe / np : std::nan("");
  }

  std::optional<io::Config> config_;
  Real width_ = 0, depth_ = 0, margin_ = 0, average_from_ = 0, tolerance_ = 0, nu_ = 0;
  int skip_layers_ = 0;
  std::vector<Level> levels_;
};

}  // namespace

std::unique_ptr<Case> make_geostatic_column() { return std::make_unique<GeostaticColumn>(); }

}  // namespace sph::verify
