/// hydrostatic_column: water at rest under gravity; pressure against rho0 g d after settling, with a
/// three-resolution study (observed order of the pressure error, grid convergence index of a probe).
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
  Real l2_error = 0.0;       ///< relative L2 error of the time-averaged pressure below the top layers
  Real max_error = 0.0;      ///< max relative error there
  Real probe = 0.0;          ///< time-averaged Shepard pressure at the probe / (rho0 g (H - y_probe))
  Real bottom_force = 0.0;   ///< vertical force on the tank / weight of the water
  Index particles = 0;
};

class HydrostaticColumn final : public Case {
 public:
  void setup(const io::Config& config, const io::Config& tier, const RunContext&) override {
    config_ = config;
    const auto chk = config.table("check");
    width_ = chk.real("width", io::Bounds::positive());
    depth_ = chk.real("depth", io::Bounds::positive());
    skip_layers_ = static_cast<int>(chk.integer("skip_layers", 0, 10));
    average_from_ = chk.real("average_from", io::Bounds::half_open(0.0, 1.0));
    tolerance_ = chk.real("pressure_tolerance", io::Bounds::positive());
    probe_y_ = chk.real("gci_probe_height", io::Bounds::open(0.0, depth_));
    const Real dx = tier.real("dx", io::Bounds::positive());
    levels_ = {{4.0 * dx}, {2.0 * dx}, {dx}};  // coarse to fine, refinement ratio 2
    // Build once now so that every key of the file is read and validated before any run starts.
    (void)io::build_scene<Dim>(config, levels_.back().dx);
  }

  void run(const RunContext& ctx) override {
    for (std::size_t k = 0; k < levels_.size(); ++k) run_level(levels_[k], ctx, k);
  }

  void evaluate(CheckList& checks) override {
    const auto& fine = levels_.back();
    const std::string src = "hydrostatics p = rho0 g d (exact for the column's weight)";
    checks.at_most(fmt::format("relative L2 error of p below the top {} layers, dx = {} m", skip_layers_, fine.dx),
                   fine.l2_error, 0.0, tolerance_, "-", src + "; issue #3: within 2 %");
    checks.relative("vertical force on the tank / weight of the water", fine.bottom_force, 1.0, tolerance_, "-",
                    "equilibrium: the tank carries the weight of the water");
    std::vector<double> dx, err;
    for (const auto& l : levels_) {
      dx.push_back(l.dx);
      err.push_back(l.l2_error);
      checks.info(fmt::format("L2 / max relative error at dx = {} m ({} particles)", l.dx, l.particles), l.l2_error,
                  "-", fmt::format("max {:.4g}", l.max_error));
    }
    checks.info("observed order of the L2 pressure error (3 levels)", observed_order(dx, err), "-",
                "least-squares slope of log error against log dx");
    const auto g = grid_convergence(levels_[2].probe, levels_[1].probe, levels_[0].probe, 2.0);
    checks.info(fmt::format("probe p/(rho0 g d) at y = {} m, finest level", probe_y_), levels_[2].probe, "-",
                fmt::format("levels {:.5f} / {:.5f} / {:.5f}", levels_[0].probe, levels_[1].probe, levels_[2].probe));
    checks.info("probe observed order (Roache 1994)", g.order, "-", g.monotone ? "monotone" : "not monotone");
    checks.info("probe Richardson extrapolation", g.extrapolated, "-", "f1 + (f1 - f2)/(r^p - 1)");
    checks.info("probe GCI (fine grid, Fs = 1.25)", g.gci_fine, "-", "Roache (1994), J. Fluids Eng. 116:405");
  }

 private:
  void run_level(Level& lvl, const RunContext& ctx, std::size_t k) {
    auto scene = io::build_scene<Dim>(*config_, lvl.dx);
    auto& sim = *scene.sim;
    sim.initialise();
    const auto& water = sim.fluids().front();
    const auto& p0 = water.particles;
    const Index n = p0.size();
    lvl.particles = n;
    const Real rho0 = water.water.rho0(), g = sim.gravity().norm();
    std::vector<Real> depth(static_cast<std::size_t>(n)), p_sum(static_cast<std::size_t>(n), 0.0);
    for (Index i = 0; i < n; ++i) depth[i] = depth_ - p0.x[i][1];
    int samples = 0;
    Real probe_sum = 0.0, force_sum = 0.0;
    const Real t_avg = average_from_ * scene.output.end_time;
    const Real weight = [&] {
      Real m = 0.0;
      for (Real mi : p0.mass) m += mi;
      return m * g;
    }();
    std::vector<Observer<Dim>> obs;
    obs.push_back({scene.output.series_every, [&](const Simulation<Dim>& s) {
                     if (s.time() < t_avg) return;
                     const auto& p = s.fluids().front().particles;
                     for (Index i = 0; i < n; ++i) p_sum[i] += p.pressure[i];
                     probe_sum += shepard_pressure(s, Vec<Dim>(0.5 * width_, probe_y_));
                     force_sum += -s.boundaries().front().force[1];
                     ++samples;
                   }});
    const double frac0 = static_cast<double>(k) / static_cast<double>(levels_.size());
    run_until<Dim>(sim, scene.output.end_time, obs, [&](const ProgressInfo& pi) {
      ctx.progress(frac0 + pi.time / pi.end_time / static_cast<double>(levels_.size()),
                   fmt::format("dx = {} m: t = {:.3f} / {} s, {:.0f} steps/s, ETA {:.0f} s", lvl.dx, pi.time,
                               pi.end_time, pi.steps_per_second, pi.eta_seconds));
    });
    Real num = 0.0, den = 0.0, emax = 0.0;
    std::ofstream csv(ctx.out_dir / fmt::format("pressure_dx{}.csv", k));
    csv << "# time-averaged pressure against depth; dx = " << lvl.dx << " m\ndepth_m,p_Pa,p_ref_Pa\n";
    for (Index i = 0; i < n; ++i) {
      const Real p = p_sum[i] / samples, pref = rho0 * g * depth[i];
      csv << fmt::format("{},{},{}\n", depth[i], p, pref);
      if (depth[i] < (skip_layers_ + 0.5) * lvl.dx - 1e-12) continue;  // top layers: truncated kernel
      num += (p - pref) * (p - pref);
      den += pref * pref;
      emax = std::max(emax, std::abs(p - pref) / pref);
    }
    lvl.l2_error = std::sqrt(num / den);
    lvl.max_error = emax;
    lvl.probe = probe_sum / samples / (rho0 * g * (depth_ - probe_y_));
    lvl.bottom_force = force_sum / samples / weight;
  }

  /// Shepard interpolation of the fluid pressure at a point.
  static Real shepard_pressure(const Simulation<Dim>& s, const Vec<Dim>& x) {
    return std::visit(
        [&](const auto& W) {
          Real sw = 0.0, sp = 0.0;
          const auto& p = s.fluids().front().particles;
          for (Index j = 0; j < p.size(); ++j) {
            const Real w = W.W((x - p.x[j]).norm()) * p.mass[j] / p.rho[j];
            sw += w;
            sp += w * p.pressure[j];
          }
          return sw > 0.0 ? sp / sw : 0.0;
        },
        s.kernel());
  }

  std::optional<io::Config> config_;
  Real width_ = 0.0, depth_ = 0.0, average_from_ = 0.0, tolerance_ = 0.0, probe_y_ = 0.0;
  int skip_layers_ = 0;
  std::vector<Level> levels_;
};

}  // namespace

std::unique_ptr<Case> make_hydrostatic_column() { return std::make_unique<HydrostaticColumn>(); }

}  // namespace sph::verify
