/// channel_flow: the start-up from rest of plane Poiseuille flow (body force, plates at rest) and Couette flow (top
/// plate moving) in a channel periodic along x, against the series solutions (analytic/channel_flow.hpp), at three
/// resolutions. It checks what the paper's cases barely exercise: the laminar viscosity (Morris et al. 1997), the
/// no-slip walls (Adami et al. 2012), a moving wall and the periodic boundary with a fluid.
#include "channel_flow.hpp"
#include "cases.hpp"
#include "convergence.hpp"

#include <sph/io/scene.hpp>
#include <sph/scheme/driver.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>

namespace sph::verify {
namespace {

constexpr int Dim = 2;

enum class Flow { poiseuille, couette };

const char* flow_name(Flow f) { return f == Flow::poiseuille ? "Poiseuille" : "Couette"; }

struct Level {
  Real dx = 0.0;
  Index particles = 0;
  std::vector<Real> l2{};  ///< relative L2 error of u at each comparison time
  std::vector<Real> t{};   ///< the time each was taken at (within one step of the nominal time)
  Real max_cross = 0.0;    ///< largest |v_y| over all particles and times, over the reference's largest speed
  /// The largest error over the times; NaN if any is NaN, infinite if none was taken (so that either fails).
  Real worst() const {
    Real w = l2.empty() ? std::numeric_limits<Real>::infinity() : 0.0;
    for (const Real e : l2)
      w = std::isnan(e) || std::isnan(w) ? std::numeric_limits<Real>::quiet_NaN() : std::max(w, e);
    return w;
  }
};

struct Run {
  Flow flow = Flow::poiseuille;
  std::vector<Level> levels{};   ///< coarse to fine
  std::optional<Level> plain{};  ///< the finest level again with the plain Morris Laplacian (reported)
};

class ChannelFlow final : public Case {
 public:
  void setup(const io::Config& config, const io::Config& tier, const RunContext&) override {
    config_ = config;
    const auto chk = config.table("check");
    width_ = chk.real("width", io::Bounds::positive());
    U_ = chk.real("couette_velocity", io::Bounds::positive());
    moving_wall_ = chk.string("moving_wall");
    times_ = chk.reals("times", io::Bounds::positive());
    if (times_.empty()) chk.fail("times", "at least one comparison time is required");
    if (!std::is_sorted(times_.begin(), times_.end()) ||
        std::adjacent_find(times_.begin(), times_.end()) != times_.end())
      chk.fail("times", "must be strictly increasing");
    tolerance_ = chk.real("tolerance", io::Bounds::positive());
    for (const auto& r : chk.tables("run"))
      runs_.push_back({r.choice("flow", {"poiseuille", "couette"}) == "poiseuille" ? Flow::poiseuille : Flow::couette});
    if (runs_.empty()) chk.fail("run", "at least one [[check.run]] with flow = \"poiseuille\" or \"couette\"");
    const Real dx = tier.real("dx", io::Bounds::positive());
    compare_plain_ = tier.boolean("compare_plain");
    for (auto& r : runs_) {
      r.levels = {{4.0 * dx}, {2.0 * dx}, {dx}};  // refinement ratio 2
      if (compare_plain_) r.plain = Level{dx};
    }
    // Build once now so that every key of the file is read and validated before any run starts.
    auto scene = io::build_scene<Dim>(config, dx);
    const auto& sim = *scene.sim;
    if (sim.fluids().size() != 1 || !sim.soils().empty())
      config.fail("fluid", "channel_flow needs exactly one [[fluid]] and no soil");
    if (!(sim.fluids().front().water.nu() > 0.0)) config.fail("fluid", "channel_flow needs a viscosity nu > 0");
    if (!sim.domain().periodic[0] || sim.domain().periodic[1])
      config.fail("domain", "channel_flow needs periodic = [true, false]");
    if (!(sim.gravity()[0] > 0.0 && sim.gravity()[1] == 0.0))
      config.fail("gravity", fmt::format("channel_flow needs gravity = [F, 0] with F > 0 (the Poiseuille run's body "
                                         "force), got [{}, {}]",
                                         sim.gravity()[0], sim.gravity()[1]));
    // Every level's lattice must tile the channel and the period: the coarsest spacing is 4 dx.
    auto whole = [](Real length, Real step) {
      const Real n = std::round(length / step);
      return n >= 1.0 && std::abs(n * step - length) <= 1e-9 * length;
    };
    const Real period = sim.domain().hi[0] - sim.domain().lo[0];
    if (!whole(width_, 4.0 * dx) || !whole(period, 4.0 * dx))
      tier.fail("dx", fmt::format("4 dx = {} m (the coarsest level) must divide the channel width {} m and the "
                                  "period {} m",
                                  4.0 * dx, width_, period));
    if (!(times_.back() <= scene.output.end_time + 1e-12))
      chk.fail("times",
               fmt::format("the last time {} s lies beyond [time] end = {} s", times_.back(), scene.output.end_time));
    const auto& x = sim.fluids().front().particles.x;
    Real ylo = 1e300, yhi = -1e300;
    for (const auto& xi : x) {
      ylo = std::min(ylo, xi[1]);
      yhi = std::max(yhi, xi[1]);
    }
    if (std::abs(ylo - 0.5 * dx) > 1e-9 * width_ || std::abs(yhi - (width_ - 0.5 * dx)) > 1e-9 * width_)
      chk.fail("width", fmt::format("the fluid block spans y = {} ... {} m, not the channel 0 ... {} m", ylo - 0.5 * dx,
                                    yhi + 0.5 * dx, width_));
    for (const auto& b : sim.boundaries())
      if (b.velocity.squaredNorm() != 0.0)
        config.fail("boundary", fmt::format("'{}' has a velocity: both plates start at rest (the Couette run moves "
                                            "'{}')",
                                            b.particles.name(), moving_wall_));
    const int moving = moving_index(sim);
    if (moving < 0) chk.fail("moving_wall", fmt::format("no [[boundary]] named '{}'", moving_wall_));
    const auto& top = sim.boundaries()[static_cast<std::size_t>(moving)].particles.x;
    if (!std::all_of(top.begin(), top.end(), [&](const Vec<Dim>& x) { return x[1] > width_; }))
      chk.fail("moving_wall", fmt::format("'{}' must be the plate above the channel (y > {} m): the series moves the "
                                          "plate at y = L",
                                          moving_wall_, width_));
  }

  void run(const RunContext& ctx) override {
    const double parts = static_cast<double>(runs_.size() * (compare_plain_ ? 4 : 3));
    double done = 0.0;
    for (auto& r : runs_) {
      for (std::size_t k = 0; k < r.levels.size(); ++k) {
        run_level(r.flow, r.levels[k], ctx, done / parts, 1.0 / parts, k == r.levels.size() - 1, false);
        done += 1.0;
      }
      if (r.plain) {
        run_level(r.flow, *r.plain, ctx, done / parts, 1.0 / parts, false, true);
        done += 1.0;
      }
    }
  }

  void evaluate(CheckList& checks) override {
    for (const auto& r : runs_) {
      const auto& fine = r.levels.back();
      const std::string name = flow_name(r.flow);
      const std::string src =
          fmt::format("{} start-up series, Morris, Fox & Zhu (1997) Eq. {}; 2 %: the solver core's tolerance", name,
                      r.flow == Flow::poiseuille ? 21 : 22);
      checks.at_most(fmt::format("{}: max over t = {} s of the relative L2 error of u, dx = {} m", name,
                                 fmt::join(times_, ", "), fine.dx),
                     fine.worst(), 0.0, tolerance_, "-", src);
      for (std::size_t k = 0; k < fine.l2.size(); ++k)
        checks.info(fmt::format("{}: relative L2 error of u at t = {:.4g} s, dx = {} m", name, fine.t[k], fine.dx),
                    fine.l2[k], "-", "");
      std::vector<double> dx, err;
      for (const auto& l : r.levels) {
        dx.push_back(l.dx);
        err.push_back(l.worst());
        checks.info(fmt::format("{}: max relative L2 error over the times, dx = {} m ({} layers, {} particles)", name,
                                l.dx, std::lround(width_ / l.dx), l.particles),
                    l.worst(), "-", fmt::format("largest |v_y| / u_max {:.2g}", l.max_cross));
      }
      checks.info(fmt::format("{}: observed order of the max error (3 levels)", name), observed_order(dx, err), "-",
                  "least-squares slope of log error against log dx");
      if (r.plain)
        checks.info(fmt::format("{}: the same with the plain Morris Laplacian (viscosity_correction off), dx = {} m",
                                name, r.plain->dx),
                    r.plain->worst(), "-",
                    fmt::format("at t = {:.4g} s: {:.4g}", r.plain->t.back(), r.plain->l2.back()));
    }
  }

 private:
  int moving_index(const Simulation<Dim>& sim) const {
    for (std::size_t b = 0; b < sim.boundaries().size(); ++b)
      if (sim.boundaries()[b].particles.name() == moving_wall_) return static_cast<int>(b);
    return -1;
  }

  void run_level(Flow flow, Level& lvl, const RunContext& ctx, double frac0, double share, bool write, bool plain) {
    auto scene = io::build_scene<Dim>(*config_, lvl.dx);
    auto& sim = *scene.sim;
    if (plain) sim.fluids().front().viscosity_correction = false;
    const Real F = sim.gravity()[0];
    if (flow == Flow::couette) {
      sim.set_gravity(Vec<Dim>::Zero());
      sim.boundaries()[static_cast<std::size_t>(moving_index(sim))].velocity = Vec<Dim>(U_, 0.0);
    }
    sim.initialise();
    const analytic::Channel channel{width_, sim.fluids().front().water.nu()};
    auto reference = [&](Real y, Real t) {
      y = std::clamp(y, 0.0, width_);
      return flow == Flow::poiseuille ? analytic::poiseuille_startup(channel, F, y, t)
                                      : analytic::couette_startup(channel, U_, y, t);
    };
    const Real u_max = flow == Flow::poiseuille ? F * width_ * width_ / (8.0 * channel.nu) : U_;
    lvl.particles = sim.fluids().front().particles.size();
    std::ofstream csv;
    if (write) {
      csv.open(ctx.out_dir / fmt::format("profile_{}.csv", flow == Flow::poiseuille ? "poiseuille" : "couette"));
      csv << fmt::format("# {} start-up, dx = {} m, L = {} m; u along the plates of every fluid particle\n",
                         flow_name(flow), lvl.dx, width_)
          << "t_s,y_m,u_m_per_s,u_ref_m_per_s\n";
    }
    std::vector<Observer<Dim>> none;
    for (const Real t_cmp : times_) {
      run_until<Dim>(
          sim, t_cmp, none,
          [&](const ProgressInfo& pi) {
            ctx.progress(
                frac0 + share * pi.time / times_.back(),
                fmt::format("{}{}, dx = {} m: t = {:.3f} / {} s, {:.0f} steps/s", flow_name(flow),
                            plain ? " (plain Laplacian)" : "", lvl.dx, pi.time, times_.back(), pi.steps_per_second));
          },
          false);
      const Real t = sim.time();
      const auto& p = sim.fluids().front().particles;
      Real num = 0.0, den = 0.0;
      for (Index i = 0; i < p.size(); ++i) {
        const Real y = p.x[i][1], u = p.v[i][0], ur = reference(y, t);
        num += (u - ur) * (u - ur);
        den += ur * ur;
        lvl.max_cross = std::max(lvl.max_cross, std::abs(p.v[i][1]) / u_max);
        if (write) csv << fmt::format("{},{},{},{}\n", t, y, u, ur);
      }
      lvl.l2.push_back(std::sqrt(num / den));
      lvl.t.push_back(t);
    }
  }

  std::optional<io::Config> config_;
  Real width_ = 0.0, U_ = 0.0, tolerance_ = 0.0;
  bool compare_plain_ = false;
  std::string moving_wall_;
  std::vector<Real> times_;
  std::vector<Run> runs_;
};

}  // namespace

std::unique_ptr<Case> make_channel_flow() { return std::make_unique<ChannelFlow>(); }

}  // namespace sph::verify
