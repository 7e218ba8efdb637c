/// Verification case approximation_convergence: observed order of SPH interpolation and gradient
/// approximations on regular lattices refined by halving dd with h/dd fixed, in 1-D, 2-D and 3-D, and
/// linear exactness of the Bonet-Lok corrected gradient at a free boundary.
/// Every parameter and tolerance comes from case.toml; see reference/README.md for the references.
#include "cases.hpp"
#include "convergence.hpp"
#include "sph_approximation.hpp"

#include <sph/kernels/kernel.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace sph::verify {
namespace {

using namespace ac;

constexpr int kVariants = 4;
const std::array<std::string, kVariants> kVariantSlug{"plain_sum", "shepard", "plain_gradient", "corrected_gradient"};

struct Params {
  std::vector<std::string> kernels;
  std::vector<int> dims;
  double length = 0.0, h_over_dd = 0.0;
  int margin_layers = 0;
  double waves = 0.0;
  std::array<double, 3> phase{};
  double lin_offset = 0.0;
  std::array<double, 3> lin_gradient{};
  double order = 0.0, order_slack = 0.0, tol_linear = 0.0;
  std::array<std::vector<int>, 3> levels;
  std::array<int, 3> boundary_n{};
  std::size_t chunk = 0;
};

struct Level {
  int n = 0;
  double dd = 0.0;
  long n_inner = 0;
  std::array<Norms, kVariants> err;
  double pu_error = 0.0, moment_error = 0.0;  ///< max over the box of |sum V W - 1|, |M - I|
};

struct Result {
  std::string kernel;
  int dim = 0;
  std::vector<Level> levels;
  std::array<double, kVariants> order{};
  double linear_corrected = 0.0, linear_plain = 0.0;  ///< max |g - a| / |a| over all particles
  int boundary_n = 0;
};

template <class Fn>
void with_dim(int d, Fn&& fn) {
  if (d == 1)
    fn(std::integral_constant<int, 1>{});
  else if (d == 2)
    fn(std::integral_constant<int, 2>{});
  else
    fn(std::integral_constant<int, 3>{});
}

std::vector<int> integer_list(const io::Config& c, const std::string& key, double lo, double hi) {
  std::vector<int> out;
  for (double v : c.reals(key, io::Bounds::closed(lo, hi))) {
    if (v != std::floor(v)) c.fail(key, "must hold integers");
    out.push_back(static_cast<int>(v));
  }
  return out;
}

std::array<double, 3> three(const io::Config& c, const std::string& key) {
  const auto v = c.reals(key);
  if (v.size() != 3) c.fail(key, "must hold three numbers (x, y, z)");
  return {v[0], v[1], v[2]};
}

class ApproximationConvergence final : public Case {
 public:
  void setup(const io::Config& c, const io::Config& tier, const RunContext&) override {
    std::vector<std::string> names(kernel_names.begin(), kernel_names.end());
    for (const auto& k : c.strings("kernels")) {
      if (std::find(names.begin(), names.end(), k) == names.end())
        c.fail("kernels", fmt::format("names an unknown kernel '{}'; valid: {}", k, fmt::join(names, ", ")));
      p_.kernels.push_back(k);
    }
    p_.dims = integer_list(c, "dims", 1, 3);
    p_.length = c.real("length", io::Bounds::positive());
    p_.h_over_dd = c.real("h_over_dd", io::Bounds::closed(0.5, 4.0));
    p_.margin_layers = static_cast<int>(c.integer("margin_layers", 0, 10));
    const auto f = c.table("field");
    p_.waves = f.real("wavelengths_per_length", io::Bounds::positive());
    p_.phase = three(f, "phases");
    const auto lin = c.table("linear_field");
    p_.lin_offset = lin.real("offset");
    p_.lin_gradient = three(lin, "gradient");
    const auto t = c.table("tolerances");
    p_.order = t.real("expected_order", io::Bounds::positive());
    p_.order_slack = t.real("order_slack", io::Bounds::non_negative());
    p_.tol_linear = t.real("linear_exactness", io::Bounds::positive());
    for (int d = 1; d <= 3; ++d) {
      const std::string key = fmt::format("levels_{}d", d);
      auto lv = integer_list(tier, key, 2, 1 << 20);
      for (std::size_t l = 1; l < lv.size(); ++l)
        if (lv[l] != 2 * lv[l - 1]) tier.fail(key, "each level must halve dd (double the particles per axis)");
      p_.levels[static_cast<std::size_t>(d - 1)] = std::move(lv);
    }
    const auto bn = integer_list(tier, "boundary_n", 2, 100000);
    if (bn.size() != 3) tier.fail("boundary_n", "must hold three integers (1-D, 2-D, 3-D)");
    std::copy(bn.begin(), bn.end(), p_.boundary_n.begin());
    p_.chunk = static_cast<std::size_t>(tier.integer("chunk", 1, 1 << 30));
    for (int d : p_.dims)
      if (p_.levels[static_cast<std::size_t>(d - 1)].size() < 2)
        tier.fail(fmt::format("levels_{}d", d), "needs at least two levels for an observed order");
  }

  void run(const RunContext& ctx) override {
    double total = 0.0, done = 0.0;  // progress weighted by particle count
    for (std::size_t k = 0; k < p_.kernels.size(); ++k)
      for (int d : p_.dims)
        for (int n : p_.levels[static_cast<std::size_t>(d - 1)]) total += std::pow(n, d);
    for (const auto& name : p_.kernels)
      for (int d : p_.dims)
        with_dim(d, [&](auto dc) {
          constexpr int D = decltype(dc)::value;
          Result r;
          r.kernel = name;
          r.dim = D;
          for (int n : p_.levels[D - 1]) {
            ctx.progress(done / total, fmt::format("{} {}-D, {} particles per axis", name, D, n));
            r.levels.push_back(level<D>(name, n));
            done += std::pow(n, D);
          }
          std::vector<double> dx;
          for (const auto& l : r.levels) dx.push_back(l.dd);
          for (int v = 0; v < kVariants; ++v) {
            std::vector<double> e;
            for (const auto& l : r.levels) e.push_back(l.err[static_cast<std::size_t>(v)].max);
            r.order[static_cast<std::size_t>(v)] = observed_order(dx, e);
          }
          r.boundary_n = p_.boundary_n[D - 1];
          linear_at_boundary<D>(name, r);
          results_.push_back(std::move(r));
        });
    write_csv(ctx);
    ctx.progress(1.0, "done");
  }

  void evaluate(CheckList& checks) override {
    const std::string norm = "max norm over the box, full support";
    for (const auto& r : results_) {
      const std::string tag = fmt::format("{} {}-D", r.kernel, r.dim);
      const auto errs = [&](int v) {
        std::string s;
        for (const auto& l : r.levels)
          s += fmt::format("{}{:.3g}", s.empty() ? "" : ", ", l.err[static_cast<std::size_t>(v)].max);
        return s;
      };
      checks.at_least(tag + ": Shepard interpolation, observed order", r.order[1], p_.order, p_.order_slack, "",
                      "second order on regular lattices, h/Δd fixed (Quinlan et al. 2006)");
      checks.at_least(tag + ": Bonet-Lok corrected gradient, observed order", r.order[3], p_.order, p_.order_slack, "",
                      "Bonet & Lok 1999, CMAME 180:97 (second order on regular lattices)");
      const auto& fine = r.levels.back();
      checks.info(tag + ": plain sum, observed order", r.order[0], "",
                  fmt::format("not expected to converge at fixed h/Δd: the error tends to |f|·|ΣVW−1|, the lattice "
                              "partition-of-unity error (= {:.3g} on the finest level); errors {}",
                              fine.pu_error, errs(0)));
      checks.info(tag + ": plain gradient, observed order", r.order[2], "",
                  fmt::format("not expected to converge at fixed h/Δd: the error tends to |(M − I)∇f|/k, "
                              "M = ΣV(x_j−x_i)⊗∇W (max |M − I| = {:.3g} on the finest level); errors {}",
                              fine.moment_error, errs(2)));
      checks.info(tag + ": Shepard / corrected gradient errors (" + norm + ")", r.levels.back().err[1].max, "",
                  "finest-level Shepard error; by level Shepard " + errs(1) + "; corrected gradient " + errs(3));
      checks.at_most(tag + ": corrected gradient of a linear field, free boundary, max rel. error (all particles)",
                     r.linear_corrected, 0.0, p_.tol_linear, "", "Bonet & Lok 1999: exact for linear fields");
      checks.info(tag + ": plain gradient of a linear field, free boundary, max rel. error", r.linear_plain, "",
                  "truncated kernel support at the boundary (no correction)");
    }
  }

 private:
  double h_of(double dd) const { return p_.h_over_dd * dd; }

  template <int D>
  Level level(const std::string& name, int n) const {
    Level lv;
    lv.n = n;
    lv.dd = p_.length / n;
    const double h = h_of(lv.dd);
    const int pad = static_cast<int>(std::ceil(2.0 * h / lv.dd)) + p_.margin_layers;
    const auto lat = make_lattice<D>(n, lv.dd, pad);
    const ProductOfSines<D> field{2.0 * pi * p_.waves / p_.length, p_.phase};
    std::vector<double> f(lat.x.size());
    for (std::size_t i = 0; i < f.size(); ++i) f[i] = field.value(lat.x[i]);
    lv.n_inner = static_cast<long>(lat.inner.size());
    std::visit(
        [&](const auto& kern) {
          approximate<D>(kern, lat, f, lat.inner, p_.chunk, [&](Index i, const Approximation<D>& a) {
            const auto& x = lat.x[static_cast<std::size_t>(i)];
            const double fe = field.value(x);
            const Vec<D> ge = field.gradient(x);
            lv.err[0].add(std::abs(a.plain - fe));
            lv.err[1].add(std::abs(a.shepard - fe));
            lv.err[2].add((a.grad_plain - ge).norm() / field.k);
            lv.err[3].add((a.grad_corrected - ge).norm() / field.k);
            lv.pu_error = std::max(lv.pu_error, std::abs(a.pu_error));
            lv.moment_error = std::max(lv.moment_error, a.moment_error);
          });
        },
        make_kernel<D>(name, h));
    return lv;
  }

  /// Linear field on a lattice with a free boundary: every particle, boundary ones included.
  template <int D>
  void linear_at_boundary(const std::string& name, Result& r) const {
    const int n = r.boundary_n;
    const double dd = p_.length / n;
    const auto lat = make_lattice<D>(n, dd, 0);
    Vec<D> a;
    for (int d = 0; d < D; ++d) a[d] = p_.lin_gradient[static_cast<std::size_t>(d)] / p_.length;
    std::vector<double> f(lat.x.size());
    for (std::size_t i = 0; i < f.size(); ++i) f[i] = p_.lin_offset + a.dot(lat.x[i]);
    std::visit(
        [&](const auto& kern) {
          approximate<D>(kern, lat, f, lat.inner, p_.chunk, [&](Index, const Approximation<D>& ap) {
            r.linear_corrected = std::max(r.linear_corrected, (ap.grad_corrected - a).norm() / a.norm());
            r.linear_plain = std::max(r.linear_plain, (ap.grad_plain - a).norm() / a.norm());
          });
        },
        make_kernel<D>(name, h_of(dd)));
  }

  void write_csv(const RunContext& ctx) const {
    std::ofstream cv(ctx.out_dir / "convergence.csv");
    cv << "kernel,dim,n_per_axis,dd,h,n_particles,variant,err_max,err_rms,pu_error_max,moment_error_max\n";
    std::ofstream od(ctx.out_dir / "orders.csv");
    od << "kernel,dim,variant,observed_order,expected_order\n";
    std::ofstream bd(ctx.out_dir / "linear_boundary.csv");
    bd << "kernel,dim,n_per_axis,corrected_max_rel_error,plain_max_rel_error\n";
    for (const auto& r : results_) {
      for (const auto& l : r.levels)
        for (int v = 0; v < kVariants; ++v) {
          const auto& e = l.err[static_cast<std::size_t>(v)];
          cv << fmt::format("{},{},{},{:.10g},{:.10g},{},{},{:.6e},{:.6e},{:.6e},{:.6e}\n", r.kernel, r.dim, l.n, l.dd,
                            h_of(l.dd), l.n_inner, kVariantSlug[static_cast<std::size_t>(v)], e.max, e.rms(),
                            l.pu_error, l.moment_error);
        }
      for (int v = 0; v < kVariants; ++v)
        od << fmt::format("{},{},{},{:.4f},{}\n", r.kernel, r.dim, kVariantSlug[static_cast<std::size_t>(v)],
                          r.order[static_cast<std::size_t>(v)], v % 2 == 1 ? fmt::format("{}", p_.order) : "");
      bd << fmt::format("{},{},{},{:.6e},{:.6e}\n", r.kernel, r.dim, r.boundary_n, r.linear_corrected, r.linear_plain);
    }
  }

  Params p_;
  std::vector<Result> results_;
};

}  // namespace

std::unique_ptr<Case> make_approximation_convergence() { return std::make_unique<ApproximationConvergence>(); }

}  // namespace sph::verify
