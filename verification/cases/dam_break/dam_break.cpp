/// dam_break: surge front of a collapsing water column against Martin & Moyce (1952), and against
/// Ritter's shallow-water front x = a + 2 t sqrt(g H) as an upper bound.
#include "cases.hpp"
#include "reference_data.hpp"

#include <sph/io/scene.hpp>
#include <sph/scheme/driver.hpp>

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <optional>

namespace sph::verify {
namespace {

constexpr int Dim = 2;

class DamBreak final : public Case {
 public:
  void setup(const io::Config& config, const io::Config& tier, const RunContext&) override {
    config_ = config;
    const auto chk = config.table("check");
    a_ = chk.real("a", io::Bounds::positive());
    const auto table = read_reference(chk.string("reference")).where("series", chk.string("series"));
    if (table.rows.empty()) chk.fail("series", "no rows of this series in the reference file");
    T_exp_ = table.numbers("T");
    Z_exp_ = table.numbers("Z");
    source_ = table.file.filename().string();
    tolerance_ = chk.real("front_tolerance", io::Bounds::positive());
    dx_ = tier.real("dx", io::Bounds::positive());
    (void)io::build_scene<Dim>(config, dx_);
  }

  void run(const RunContext& ctx) override {
    auto scene = io::build_scene<Dim>(*config_, dx_);
    auto& sim = *scene.sim;
    sim.initialise();
    particles_ = sim.fluids().front().particles.size();
    std::vector<Observer<Dim>> obs;
    obs.push_back({scene.output.series_every, [&](const Simulation<Dim>& s) {
                     Real xmax = -1e300;
                     for (const auto& x : s.fluids().front().particles.x) xmax = std::max(xmax, x[0]);
                     t_.push_back(s.time());
                     front_.push_back(xmax + 0.5 * dx_);
                   }});
    run_until<Dim>(sim, scene.output.end_time, obs, [&](const ProgressInfo& p) {
      ctx.progress(p.time / p.end_time, fmt::format("t = {:.4f} / {} s, {:.0f} steps/s, ETA {:.0f} s", p.time,
                                                    p.end_time, p.steps_per_second, p.eta_seconds));
    });
    g_ = sim.gravity().norm();
    std::ofstream csv(ctx.out_dir / "front.csv");
    csv << "# surge front; T = t sqrt(2g/a), Z = x_front/a, a = " << a_ << " m, dx = " << dx_ << " m\nt_s,T,Z\n";
    const Real tscale = std::sqrt(2.0 * g_ / a_);
    for (std::size_t k = 0; k < t_.size(); ++k) csv << fmt::format("{},{},{}\n", t_[k], t_[k] * tscale, front_[k] / a_);
    std::ofstream ex(ctx.out_dir / "experiment.csv");
    ex << "T,Z\n";
    for (std::size_t k = 0; k < T_exp_.size(); ++k) ex << fmt::format("{},{}\n", T_exp_[k], Z_exp_[k]);
  }

  void evaluate(CheckList& checks) override {
    const Real tscale = std::sqrt(2.0 * g_ / a_);
    Real worst = 0.0, worst_T = 0.0;
    int compared = 0;
    for (std::size_t k = 0; k < T_exp_.size(); ++k) {
      const Real t = T_exp_[k] / tscale;
      if (t > t_.back()) continue;
      const Real Z = interpolate(t) / a_;
      const Real err = std::abs(Z - Z_exp_[k]) / Z_exp_[k];
      checks.info(fmt::format("Z at T = {}", T_exp_[k]), Z, "-", fmt::format("experiment {}", Z_exp_[k]));
      if (err > worst) worst = err, worst_T = T_exp_[k];
      ++compared;
    }
    checks.at_most(fmt::format("max relative front error over {} experimental points (worst at T = {})", compared,
                               worst_T),
                   worst, 0.0, tolerance_, "-", "Martin & Moyce (1952) Fig. 3, " + source_);
    // Ritter (1892): the shallow-water front of a dam break of depth H moves at 2 sqrt(g H); a real front is
    // slower (the column first has to fall, and the front is resisted by the bed).
    const Real H = 2.0 * a_;
    Real ratio = 0.0;
    for (std::size_t k = 0; k < t_.size(); ++k)
      if (t_[k] > 0.0) ratio = std::max(ratio, (front_[k] - a_) / (2.0 * t_[k] * std::sqrt(g_ * H)));
    checks.at_most("max front advance / Ritter's 2 t sqrt(g H)", ratio, 1.0, 0.0, "-",
                   "Ritter (1892) shallow-water dam break: upper bound");
    checks.info("water particles", particles_, "-", fmt::format("dx = {} m (a/dx = {:.0f})", dx_, a_ / dx_));
  }

 private:
  Real interpolate(Real t) const {
    for (std::size_t k = 1; k < t_.size(); ++k)
      if (t_[k] >= t) {
        const Real w = (t - t_[k - 1]) / (t_[k] - t_[k - 1]);
        return (1 - w) * front_[k - 1] + w * front_[k];
      }
    return front_.back();
  }

  std::optional<io::Config> config_;
  Real a_ = 0.0, dx_ = 0.0, tolerance_ = 0.0, g_ = 9.81;
  Index particles_ = 0;
  std::vector<double> T_exp_, Z_exp_;
  std::string source_;
  std::vector<Real> t_, front_;
};

}  // namespace

std::unique_ptr<Case> make_dam_break() { return std::make_unique<DamBreak>(); }

}  // namespace sph::verify
