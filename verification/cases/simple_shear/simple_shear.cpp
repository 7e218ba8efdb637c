/// simple_shear (paper §5.1): a Drucker-Prager layer sheared between a fixed base and a moving plate.
/// Checks the elastic shear modulus, the yield plateau tau_y = k_c + 3 alpha_phi p0 for each run, and the
/// D-P constants recovered by regression of the yielded stress path (I1, sqrt(J2)).
#include "cases.hpp"
#include "convergence.hpp"

#include <sph/io/scene.hpp>
#include <sph/materials/invariants.hpp>
#include <sph/scheme/driver.hpp>

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <optional>

namespace sph::verify {
namespace {

constexpr int Dim = 2;

struct Run {
  Real c = 0.0, p0 = 0.0;
  std::vector<Real> gamma, tau, i1, sqrt_j2;  ///< time series of the central-area averages
  std::vector<Real> nominal_gamma;            ///< V t / H, for comparison
};

class SimpleShear final : public Case {
 public:
  void setup(const io::Config& config, const io::Config& tier, const RunContext&) override {
    config_ = config;
    const auto chk = config.table("check");
    height_ = chk.real("height", io::Bounds::positive());
    y0_ = chk.real("measure_from");
    y1_ = chk.real("measure_to");
    if (!(y1_ > y0_)) chk.fail("measure_to", "must exceed measure_from");
    elastic_ = chk.reals("elastic_gamma", io::Bounds::non_negative());
    plateau_ = chk.reals("plateau_gamma", io::Bounds::non_negative());
    if (elastic_.size() != 2 || plateau_.size() != 2) chk.fail("elastic_gamma", "ranges need two numbers");
    tol_G_ = chk.real("G_tolerance", io::Bounds::positive());
    tol_tau_ = chk.real("tau_tolerance", io::Bounds::positive());
    tol_fit_ = chk.real("fit_tolerance", io::Bounds::positive());
    for (const auto& r : chk.tables("run"))
      all_runs_.push_back(
          {r.real("c", io::Bounds::non_negative()), r.real("p0", io::Bounds::positive()), {}, {}, {}, {}, {}});
    if (all_runs_.empty()) chk.fail("run", "at least one [[check.run]] is required");
    dx_ = tier.real("dx", io::Bounds::positive());
    for (const auto k : tier.reals("runs", io::Bounds::closed(0, static_cast<Real>(all_runs_.size()) - 1)))
      runs_.push_back(all_runs_[static_cast<std::size_t>(k)]);
    auto scene = io::build_scene<Dim>(config, dx_);
    if (scene.sim->soils().size() != 1 || scene.sim->boundaries().size() != 2)
      config.fail("soil", "simple_shear needs one [[soil]] set and two [[boundary]] sets (base, plate)");
    base_ = std::get<DruckerPrager>(scene.sim->soils()[0].material).params();
  }

  void run(const RunContext& ctx) override {
    for (std::size_t k = 0; k < runs_.size(); ++k) run_one(runs_[k], ctx, k);
    const DruckerPrager dp(base_);  // the analytic failure line sqrt(J2) = k_c - alpha_phi I1, for the figure
    std::ofstream line(ctx.out_dir / "dp_line.csv");
    line << fmt::format("# Drucker-Prager failure line, c = {} Pa, fit {}\nI1_Pa,sqrtJ2_Pa\n", base_.c,
                        to_string(base_.fit));
    for (const Real i1 : {0.0, -1.2e6}) line << fmt::format("{},{}\n", i1, dp.k_c() - dp.alpha_phi() * i1);
  }

  void evaluate(CheckList& checks) override {
    const Real G_ref = base_.E / (2.0 * (1.0 + base_.nu));
    const std::string dp_src = fmt::format("Drucker-Prager, fit {} (paper Eqs. 31-32)", to_string(base_.fit));
    std::vector<Real> yi1, ysj2;  // yielded stress-path points of the runs at the base cohesion
    for (const auto& r : runs_) {
      auto params = base_;
      params.c = r.c;
      const DruckerPrager dp(params);
      std::vector<Real> ge, te;
      Real plateau = 0.0;
      int np = 0;
      for (std::size_t k = 0; k < r.gamma.size(); ++k) {
        if (r.gamma[k] >= elastic_[0] && r.gamma[k] <= elastic_[1]) {
          ge.push_back(r.gamma[k]);
          te.push_back(r.tau[k]);
        }
        // After yield the shear localises and the central strain stalls: the plateau is read over the
        // nominal strain V t / H.
        if (r.nominal_gamma[k] >= plateau_[0] && r.nominal_gamma[k] <= plateau_[1]) {
          plateau += r.tau[k];
          ++np;
          if (r.c == base_.c) {
            yi1.push_back(r.i1[k]);
            ysj2.push_back(r.sqrt_j2[k]);
          }
        }
      }
      const std::string label = fmt::format("c = {} kPa, p0 = {} kPa", r.c / 1e3, r.p0 / 1e3);
      const Real G = ge.size() >= 2 ? fit_line(ge, te).slope : std::nan("");
      checks.relative("G from the elastic slope, " + label, G, G_ref, tol_G_, "Pa", "G = E / (2 (1 + nu))");
      const Real tau_ref = dp.k_c() + 3.0 * dp.alpha_phi() * r.p0;
      checks.relative("yield plateau tau_y, " + label, np > 0 ? plateau / np : std::nan(""), tau_ref, tol_tau_, "Pa",
                      "tau_y = k_c + 3 alpha_phi p0, " + dp_src);
    }
    // sqrt(J2) = k_c - alpha_phi I1 on the cone (tension positive): regression over the yielded points.
    const DruckerPrager dp(base_);
    if (yi1.size() >= 2) {
      const auto [a, b] = fit_line(yi1, ysj2);  // intercept, slope
      checks.relative("alpha_phi from the yielded stress path", -b, dp.alpha_phi(), tol_fit_, "-", dp_src);
      checks.relative("k_c from the yielded stress path", a, dp.k_c(), tol_fit_, "Pa", dp_src);
    } else {
      checks.add("stress-path regression has points", 0.0, 1.0, 0.0, ToleranceKind::absolute, "-",
                 "needs runs at the base cohesion with different p0");
    }
    checks.info("particles", n_particles_, "-", fmt::format("dx = {} m, h = {} m", dx_, 1.2 * dx_));
  }

 private:
  void run_one(Run& r, const RunContext& ctx, std::size_t k) {
    auto scene = io::build_scene<Dim>(*config_, dx_);
    auto& sim = *scene.sim;
    auto& soil = sim.soils()[0];
    auto params = base_;
    params.c = r.c;
    soil.material = DruckerPrager(params);
    for (auto& s : soil.particles.stress) s = -r.p0 * Tensor3::Identity();
    sim.initialise();
    n_particles_ = soil.particles.size();
    const Real V = sim.boundaries()[1].velocity[0];
    const auto x0 = soil.particles.x;
    std::vector<Observer<Dim>> obs;
    obs.push_back({scene.output.series_every, [&](const Simulation<Dim>& s) {
                     const auto& p = s.soils()[0].particles;
                     Real tau = 0, i1 = 0, sj2 = 0;
                     int n = 0;
                     std::vector<Real> ys, us;  // shear strain measured in the central area: d u_x / d y
                     for (Index i = 0; i < p.size(); ++i) {
                       if (x0[i][1] < y0_ || x0[i][1] > y1_) continue;
                       tau += p.stress[i](0, 1);
                       i1 += first_invariant(p.stress[i]);
                       sj2 += std::sqrt(second_deviatoric_invariant(p.stress[i]));
                       ys.push_back(x0[i][1]);
                       us.push_back(s.domain().displacement(p.x[i], x0[i])[0]);
                       ++n;
                     }
                     r.gamma.push_back(fit_line(ys, us).slope);
                     r.nominal_gamma.push_back(V * s.time() / height_);
                     r.tau.push_back(tau / n);
                     r.i1.push_back(i1 / n);
                     r.sqrt_j2.push_back(sj2 / n);
                   }});
    const double f0 = static_cast<double>(k) / static_cast<double>(runs_.size());
    run_until<Dim>(sim, scene.output.end_time, obs, [&](const ProgressInfo& pi) {
      ctx.progress(f0 + pi.time / pi.end_time / static_cast<double>(runs_.size()),
                   fmt::format("c = {} kPa, p0 = {} kPa: t = {:.3f} / {} s, {:.0f} steps/s", r.c / 1e3, r.p0 / 1e3,
                               pi.time, pi.end_time, pi.steps_per_second));
    });
    std::ofstream csv(ctx.out_dir / fmt::format("run{}.csv", k));
    csv << fmt::format("# simple shear, c = {} Pa, p0 = {} Pa, central-area averages\n", r.c, r.p0);
    csv << "gamma,nominal_gamma,tau_Pa,I1_Pa,sqrtJ2_Pa\n";
    for (std::size_t j = 0; j < r.gamma.size(); ++j)
      csv << fmt::format("{},{},{},{},{}\n", r.gamma[j], r.nominal_gamma[j], r.tau[j], r.i1[j], r.sqrt_j2[j]);
  }

  std::optional<io::Config> config_;
  DruckerPragerParams base_;
  Real height_ = 0, y0_ = 0, y1_ = 0, dx_ = 0, tol_G_ = 0, tol_tau_ = 0, tol_fit_ = 0;
  std::vector<Real> elastic_, plateau_;
  std::vector<Run> all_runs_, runs_;
  Index n_particles_ = 0;
};

}  // namespace

std::unique_ptr<Case> make_simple_shear() { return std::make_unique<SimpleShear>(); }

}  // namespace sph::verify
