/// Verification case kernel_consistency: the smoothing kernels' continuum moments by adaptive quadrature,
/// compact support, continuity at the spline knots, and discrete moments on regular and perturbed lattices,
/// for every kernel and dimension; plus what the paper's misprinted Eq. 4 integrates to.
/// Every parameter and tolerance comes from case.toml; see reference/README.md for the references.
#include "cases.hpp"
#include "gsl_errors.hpp"
#include "lattice_sums.hpp"
#include "measurements.hpp"

#include <sph/kernels/kernel.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace sph::verify {
namespace {

using namespace kc;

const std::string kSource = "Monaghan & Lattanzio 1985; Monaghan 2005 Rep. Prog. Phys. 68:1703";
const std::string kSourceLattice = "Quinlan, Basa & Lastiwka 2006, IJNME 66:2064";

struct Params {
  std::vector<std::string> kernels;
  std::vector<int> dims;
  double h = 0.0;
  QuadratureOptions quad;
  std::vector<double> q_outside, knots;
  double knot_eps = 0.0;
  std::vector<double> h_over_dd;
  double amplitude = 0.0;
  std::uint64_t seed = 0;
  int seeds = 1, interior_side = 1;
  double tol_moment = 0.0, tol_outside = 0.0, tol_knot = 0.0, tol_pu = 0.0, tol_sym = 0.0;
  long poisson_terms = 0;
  double tol_poisson = 0.0;
  double profile_q_max = 0.0;
  int profile_points = 0;
};

struct LatticeResult {
  double h_over_dd = 0.0;
  LatticeStats regular, perturbed;  ///< perturbed: worst (max) over seeds, rms pooled
  double bound = 0.0;               ///< first-order bound on the perturbed partition-of-unity error
  bool has_poisson = false;         ///< exact Poisson-summation values exist (cubic spline, 1-D)
  PoissonSums poisson;
};

struct KernelDimResult {
  std::string kernel;
  int dim = 0;
  Moments moments;
  double outside = 0.0, jump = 0.0;
  std::vector<LatticeResult> lattice;
};

struct MisprintResult {
  int dim = 0;
  double integral = 0.0, closed_form = 0.0, gsl_error = 0.0, jump = 0.0;
};

/// Call fn(std::integral_constant<int, D>{}) for the run-time dimension d.
template <class Fn>
void with_dim(int d, Fn&& fn) {
  if (d == 1)
    fn(std::integral_constant<int, 1>{});
  else if (d == 2)
    fn(std::integral_constant<int, 2>{});
  else
    fn(std::integral_constant<int, 3>{});
}

std::string dim_name(int d) { return fmt::format("{}-D", d); }

class KernelConsistency final : public Case {
 public:
  void setup(const io::Config& c, const io::Config& tier, const RunContext&) override {
    std::vector<std::string> names(kernel_names.begin(), kernel_names.end());
    for (const auto& k : c.strings("kernels")) {
      if (std::find(names.begin(), names.end(), k) == names.end())
        c.fail("kernels", fmt::format("names an unknown kernel '{}'; valid: {}", k, fmt::join(names, ", ")));
      p_.kernels.push_back(k);
    }
    for (double d : c.reals("dims", io::Bounds::closed(1, 3))) {
      if (d != std::floor(d)) c.fail("dims", "must hold the integers 1, 2 or 3");
      p_.dims.push_back(static_cast<int>(d));
    }
    p_.h = c.real("h", io::Bounds::positive());
    const auto q = c.table("quadrature");
    p_.quad.epsabs = q.real("epsabs", io::Bounds::positive());
    p_.quad.epsrel = q.real("epsrel", io::Bounds::non_negative());
    p_.quad.limit = static_cast<std::size_t>(q.integer("limit", 10, 100000));
    p_.quad.q_outer = q.real("q_outer", io::Bounds::closed(2.0, 10.0));
    const auto s = c.table("support");
    p_.q_outside = s.reals("q_samples", io::Bounds::closed(2.0, 1e6));
    const auto k = c.table("continuity");
    p_.knots = k.reals("knots", io::Bounds::open(0.0, 2.5));
    p_.knot_eps = k.real("offset", io::Bounds::open(0.0, 1e-3));
    const auto l = c.table("lattice");
    p_.h_over_dd = l.reals("h_over_dd", io::Bounds::closed(0.5, 4.0));
    p_.amplitude = l.real("perturbation", io::Bounds::half_open(0.0, 0.5));
    p_.seed = static_cast<std::uint64_t>(l.integer("seed", 0));
    const auto t = c.table("tolerances");
    p_.tol_moment = t.real("moment", io::Bounds::positive());
    p_.tol_outside = t.real("outside_support", io::Bounds::non_negative());
    p_.tol_knot = t.real("knot_jump", io::Bounds::positive());
    p_.tol_pu = t.real("partition_of_unity", io::Bounds::positive());
    p_.tol_sym = t.real("symmetric_gradient", io::Bounds::positive());
    const auto ps = c.table("poisson");
    p_.poisson_terms = static_cast<long>(ps.integer("terms", 1, 100000000));
    p_.tol_poisson = ps.real("tolerance", io::Bounds::positive());
    const auto pr = c.table("profiles");
    p_.profile_q_max = pr.real("q_max", io::Bounds::closed(2.0, 10.0));
    p_.profile_points = static_cast<int>(pr.integer("points", 2, 100000));
    p_.interior_side = static_cast<int>(tier.integer("interior_side", 1, 200));
    p_.seeds = static_cast<int>(tier.integer("seeds", 1, 1000));
  }

  void run(const RunContext& ctx) override {
    gsl_errors_as_status();  // GSL errors come back as status codes (harness/gsl_errors.hpp)
    std::ofstream prof(ctx.out_dir / "kernel_profiles.csv");
    prof << "kernel,dim,q,W_hD,dWdq_hD\n";
    const double steps = static_cast<double>(p_.kernels.size() * p_.dims.size());
    int done = 0;
    for (const auto& name : p_.kernels) {
      for (int d : p_.dims) {
        ctx.progress(done++ / steps, fmt::format("{} {}", name, dim_name(d)));
        with_dim(d, [&](auto dc) {
          constexpr int D = decltype(dc)::value;
          std::visit([&](const auto& kern) { results_.push_back(measure<D>(name, kern, prof)); },
                     make_kernel<D>(name, p_.h));
        });
      }
    }
    for (int d : p_.dims)
      with_dim(d, [&](auto dc) {
        constexpr int D = decltype(dc)::value;
        const auto m = kc::misprint<D>(p_.h, p_.quad, p_.knot_eps);
        misprint_.push_back({D, m.integral, Misprint<D>::closed_form(), m.gsl_error, m.jump});
        const CubicSpline<D> k(p_.h);
        for (int i = 0; i < p_.profile_points; ++i) {
          const double qq = p_.profile_q_max * i / (p_.profile_points - 1), hd = std::pow(p_.h, D);
          prof << fmt::format("paper_eq4_misprint,{},{:.6f},{:.12g},{:.12g}\n", D, qq,
                              hd * k.paper_eq4_misprint(qq * p_.h), hd * p_.h * k.dWdr(qq * p_.h));
        }
      });
    write_csv(ctx);
    ctx.progress(1.0, "done");
  }

  void evaluate(CheckList& checks) override {
    for (const auto& r : results_) {
      const std::string tag = fmt::format("{} {}", r.kernel, dim_name(r.dim));
      checks.at_most(tag + ": |∫W dV − 1| (quadrature)", r.moments.w_error, 0.0, p_.tol_moment, "", kSource);
      checks.at_most(tag + ": max_a |h ∫∂W/∂x_a dV| (quadrature)", r.moments.grad_error, 0.0, p_.tol_moment, "",
                     kSource);
      checks.at_most(tag + ": max_ab |∫(x'−x)_a ∂W/∂x_b dV' − δ_ab| (x: particle; quadrature)", r.moments.moment_error,
                     0.0, p_.tol_moment, "", kSource);
      checks.at_most(tag + ": max |W|, |dW/dr| at q ≥ 2 (compact support)", r.outside, 0.0, p_.tol_outside,
                     "h^D-scaled", "definition of the kernel (support 2h)");
      checks.at_most(tag + ": max jump of W/α_d, h W'/α_d at q = 1, 2 (±1e-12)", r.jump, 0.0, p_.tol_knot, "",
                     "C¹ continuity of the spline / Wendland function");
      std::string mom_reg, mom_pert, grad_pert, pu_rms;
      double mom_reg_max = 0.0, mom_pert_max = 0.0, grad_pert_max = 0.0, pu_rms_max = 0.0, sym_max = 0.0;
      for (const auto& l : r.lattice) {
        checks.at_most(fmt::format("{}: regular lattice h/Δd = {}: |Σ V W − 1|", tag, l.h_over_dd), l.regular.pu_max,
                       0.0, p_.tol_pu, "", kSourceLattice + " (1 % guideline)");
        checks.at_most(fmt::format("{}: perturbed ±{}Δd h/Δd = {}: max |Σ V W − 1| ≤ first-order bound", tag,
                                   p_.amplitude, l.h_over_dd),
                       l.perturbed.pu_max, 0.0, l.bound, "", "|S_reg − 1| + 2a√D Δd Σ V|∇W| (Taylor, worst case)");
        if (l.has_poisson) {
          const std::string src = "Poisson summation of the B-spline's Fourier transform (Quinlan et al. 2006)";
          checks.at_most(fmt::format("{}: regular lattice h/Δd = {}: Σ V W against Poisson sum {:.9f}", tag,
                                     l.h_over_dd, l.poisson.pu),
                         std::abs(1.0 + l.regular.pu_mean - l.poisson.pu), 0.0, p_.tol_poisson, "", src);
          checks.at_most(fmt::format("{}: regular lattice h/Δd = {}: Σ V (x_j−x_i)∇W against Poisson sum {:.9f}", tag,
                                     l.h_over_dd, l.poisson.moment),
                         std::abs(1.0 + l.regular.m00_mean - l.poisson.moment), 0.0, p_.tol_poisson, "", src);
        }
        sym_max = std::max(sym_max, l.regular.grad_max);
        const auto add = [&](std::string& s, double& mx, double v) {
          s += fmt::format("{}{}: {:.3g}", s.empty() ? "" : ", ", l.h_over_dd, v);
          mx = std::max(mx, v);
        };
        add(mom_reg, mom_reg_max, l.regular.moment_max);
        add(mom_pert, mom_pert_max, l.perturbed.moment_max);
        add(grad_pert, grad_pert_max, l.perturbed.grad_max);
        add(pu_rms, pu_rms_max, l.perturbed.pu_rms);
      }
      if (r.lattice.empty()) continue;
      checks.at_most(tag + ": regular lattice max h|Σ V ∇W| over h/Δd", sym_max, 0.0, p_.tol_sym, "",
                     "point symmetry of the lattice: zero up to round-off");
      const std::string why = "lattice error, no a-priori tolerance; by h/Δd ";
      checks.info(tag + ": regular lattice max_ab |Σ V (x_j−x_i)⊗∇W − I|", mom_reg_max, "", why + mom_reg);
      checks.info(tag + ": perturbed lattice rms |Σ V W − 1|", pu_rms_max, "", why + pu_rms);
      checks.info(tag + ": perturbed lattice max h|Σ V ∇W|", grad_pert_max, "", why + grad_pert);
      checks.info(tag + ": perturbed lattice max_ab |Σ V (x_j−x_i)⊗∇W − I|", mom_pert_max, "", why + mom_pert);
    }
    for (const auto& m : misprint_)
      checks.info(fmt::format("paper Eq. 4 (misprint) {}: ∫W dV", dim_name(m.dim)), m.integral, "",
                  fmt::format("should be 1; closed form 1 + (5/6) α_d h^D |B_1| = {:.6f}", m.closed_form));
    for (const auto& m : misprint_)
      if (m.dim == 2 || misprint_.size() == 1)
        checks.info(fmt::format("paper Eq. 4 (misprint) {}: jump of W/α_d at q = 1", dim_name(m.dim)), m.jump, "",
                    "should be 0; 1.5 − 2/3 = 5/6 in every dimension");
  }

 private:
  template <int D, class K>
  KernelDimResult measure(const std::string& name, const K& k, std::ofstream& prof) const {
    KernelDimResult r;
    r.kernel = name;
    r.dim = D;
    r.moments = quadrature_moments<D>(k, p_.quad);
    r.outside = outside_support_max<D>(k, p_.q_outside);
    r.jump = knot_jump_max(k, p_.knots, p_.knot_eps);
    for (double ratio : p_.h_over_dd) {
      LatticeResult l;
      l.h_over_dd = ratio;
      const double dd = p_.h / ratio;
      l.regular = lattice_sums<D>(k, dd, p_.interior_side, 0.0, p_.seed);
      double sq = 0.0;
      for (int s = 0; s < p_.seeds; ++s) {
        const auto st = lattice_sums<D>(k, dd, p_.interior_side, p_.amplitude, p_.seed + static_cast<unsigned>(s));
        l.perturbed.pu_max = std::max(l.perturbed.pu_max, st.pu_max);
        l.perturbed.grad_max = std::max(l.perturbed.grad_max, st.grad_max);
        l.perturbed.moment_max = std::max(l.perturbed.moment_max, st.moment_max);
        l.perturbed.n_interior += st.n_interior;
        sq += st.pu_rms * st.pu_rms * st.n_interior;
        l.perturbed.abs_grad_mean += st.abs_grad_mean * st.n_interior;
        l.perturbed.pu_mean += st.pu_mean * st.n_interior;
        l.perturbed.m00_mean += st.m00_mean * st.n_interior;
      }
      const double n_all = l.perturbed.n_interior;
      l.perturbed.pu_rms = std::sqrt(sq / n_all);
      l.perturbed.abs_grad_mean /= n_all;
      l.perturbed.pu_mean /= n_all;
      l.perturbed.m00_mean /= n_all;
      // |S - 1| <= |S_reg - 1| + sum_j V |grad W| |delta_i - delta_j|, |delta_i - delta_j| <= 2 a sqrt(D) dd.
      l.bound = l.regular.pu_max + 2.0 * p_.amplitude * std::sqrt(D) * (dd / p_.h) * l.regular.abs_grad_mean;
      if constexpr (D == 1 && std::is_same_v<K, CubicSpline<1>>) {
        l.has_poisson = true;
        l.poisson = cubic_spline_1d_poisson(ratio, p_.poisson_terms);
      }
      r.lattice.push_back(l);
    }
    const double hd = std::pow(p_.h, D);
    for (int i = 0; i < p_.profile_points; ++i) {
      const double q = p_.profile_q_max * i / (p_.profile_points - 1);
      prof << fmt::format("{},{},{:.6f},{:.12g},{:.12g}\n", name, D, q, hd * k.W(q * p_.h),
                          hd * p_.h * k.dWdr(q * p_.h));
    }
    return r;
  }

  void write_csv(const RunContext& ctx) const {
    std::ofstream mo(ctx.out_dir / "quadrature_moments.csv");
    mo << "kernel,dim,quantity,a,b,value,reference,gsl_error_estimate\n";
    std::ofstream la(ctx.out_dir / "lattice_sums.csv");
    la << "kernel,dim,h_over_dd,lattice,n_interior,pu_max,pu_rms,grad_max,moment_max,abs_grad_mean,pu_bound,"
          "pu_mean,m00_mean\n";
    for (const auto& r : results_) {
      for (const auto& m : r.moments.rows)
        mo << fmt::format("{},{},{},{},{},{:.17g},{},{:.3g}\n", r.kernel, r.dim, m.quantity, m.a, m.b, m.value,
                          m.reference, m.gsl_error);
      for (const auto& l : r.lattice)
        for (const auto* st : {&l.regular, &l.perturbed})
          la << fmt::format("{},{},{},{},{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}\n", r.kernel, r.dim,
                            l.h_over_dd, st == &l.regular ? "regular" : "perturbed", st->n_interior, st->pu_max,
                            st->pu_rms, st->grad_max, st->moment_max, st->abs_grad_mean,
                            st == &l.regular ? 0.0 : l.bound, st->pu_mean, st->m00_mean);
    }
    std::ofstream mp(ctx.out_dir / "misprint.csv");
    mp << "dim,integral,closed_form,gsl_error_estimate,jump_over_alpha\n";
    for (const auto& m : misprint_)
      mp << fmt::format("{},{:.12g},{:.12g},{:.3g},{:.12g}\n", m.dim, m.integral, m.closed_form, m.gsl_error, m.jump);
  }

  Params p_;
  std::vector<KernelDimResult> results_;
  std::vector<MisprintResult> misprint_;
};

}  // namespace

std::unique_ptr<Case> make_kernel_consistency() { return std::make_unique<KernelConsistency>(); }

}  // namespace sph::verify
