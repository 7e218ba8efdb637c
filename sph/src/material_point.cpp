#include <sph/io/case_file.hpp>
#include <sph/materials/invariants.hpp>
#include <sph/materials/material_point.hpp>

#include <fmt/format.h>
#include <Eigen/LU>

#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace sph {

namespace {

constexpr Real kNaN = std::numeric_limits<Real>::quiet_NaN();

struct Kinematics {
  Tensor3 strain_rate;
  Tensor3 spin;
};

Kinematics from_velocity_gradient(const Tensor3& L) { return {strain_rate_of(L), spin_of(L)}; }

Real yield_of(const LinearElastic&, const Tensor3&) { return kNaN; }
Real yield_of(const DruckerPrager& m, const Tensor3& stress) { return m.yield_function(stress); }

void record(const ElasticState&, MaterialPointRow&) {}
void record(const DpState& s, MaterialPointRow& row) {
  row.plastic = s.plastic;
  row.yielded = s.yielded;
  row.plastic_shear_strain = s.plastic_shear_strain;
  row.plastic_volumetric_strain = s.plastic_volumetric_strain;
}

template <class Material>
MaterialPointRow make_row(const Material& m, Real time, const Tensor3& strain, const Tensor3& stress,
                          const typename Material::State& state) {
  MaterialPointRow row;
  row.time = time;
  row.strain = strain;
  row.stress = stress;
  row.i1 = first_invariant(stress);
  row.sqrt_j2 = std::sqrt(second_deviatoric_invariant(stress));
  row.p = mean_pressure(stress);
  row.q = equivalent_stress(stress);
  row.f = yield_of(m, stress);
  record(state, row);
  return row;
}

/// One triaxial step: eps_dot = diag(x0, rate, x1) with x chosen so that sigma_xx, sigma_zz after the step equal
/// the targets (Newton on the discrete update, finite-difference Jacobian). `guess` carries x between steps.
template <class Material>
Tensor3 triaxial_step(const Material& m, const Tensor3& stress, Real rate, Real dt, const Eigen::Vector2d& target,
                      Eigen::Vector2d& guess, typename Material::State& state, std::int64_t step) {
  using State = typename Material::State;
  const Tensor3 spin = Tensor3::Zero();
  auto rate_of = [&](const Eigen::Vector2d& x) {
    Tensor3 d = Tensor3::Zero();
    d(0, 0) = x(0);
    d(1, 1) = rate;
    d(2, 2) = x(1);
    return d;
  };
  auto residual = [&](const Eigen::Vector2d& x, Tensor3* out) {
    State trial_state = state;
    const Tensor3 s = m.update(stress, rate_of(x), spin, dt, trial_state);
    if (out) *out = s;
    return Eigen::Vector2d(s(0, 0) - target(0), s(2, 2) - target(1));
  };
  const Real scale = std::max(stress.cwiseAbs().maxCoeff(), target.cwiseAbs().maxCoeff());
  const Real tol = 1e-12 * std::max(scale, Real{1});
  Eigen::Vector2d x = guess;
  Eigen::Vector2d r = residual(x, nullptr);
  for (int it = 0; it < 50; ++it) {
    if (r.cwiseAbs().maxCoeff() <= tol) {
      guess = x;
      return m.update(stress, rate_of(x), spin, dt, state);
    }
    const Real h = 1e-7 * std::max({std::abs(rate), x.cwiseAbs().maxCoeff(), Real{1e-300}});
    Eigen::Matrix2d J;
    for (int j = 0; j < 2; ++j) {
      Eigen::Vector2d xh = x;
      xh(j) += h;
      J.col(j) = (residual(xh, nullptr) - r) / h;
    }
    x -= J.fullPivLu().solve(r);
    r = residual(x, nullptr);
  }
  throw std::runtime_error(
      fmt::format("material point: triaxial step {}: the lateral stress control did not converge in 50 iterations "
                  "(residual {} Pa, tolerance {} Pa)",
                  step, r.cwiseAbs().maxCoeff(), tol));
}

template <class Material>
std::vector<MaterialPointRow> run(const Material& m, const StrainPath& path) {
  typename Material::State state{};
  Tensor3 stress = path.initial_stress;
  Tensor3 strain = Tensor3::Zero();
  std::vector<MaterialPointRow> rows;
  rows.reserve(static_cast<std::size_t>(path.steps / path.output_every + 2));
  rows.push_back(make_row(m, 0.0, strain, stress, state));

  Tensor3 L = Tensor3::Zero();
  if (path.kind == StrainPathKind::simple_shear) L(0, 1) = path.rate;
  if (path.kind == StrainPathKind::oedometer) L(1, 1) = path.rate;
  const Kinematics kin = from_velocity_gradient(L);

  const Eigen::Vector2d lateral_target(path.initial_stress(0, 0), path.initial_stress(2, 2));
  const Real G = m.shear_modulus();
  const Real K = m.bulk_modulus();
  const Real nu = (3.0 * K - 2.0 * G) / (2.0 * (3.0 * K + G));
  Eigen::Vector2d lateral_rate(-nu * path.rate, -nu * path.rate);  // elastic guess for the first step

  for (std::int64_t n = 1; n <= path.steps; ++n) {
    if (path.kind == StrainPathKind::triaxial) {
      stress = triaxial_step(m, stress, path.rate, path.dt, lateral_target, lateral_rate, state, n);
      strain(0, 0) += lateral_rate(0) * path.dt;
      strain(1, 1) += path.rate * path.dt;
      strain(2, 2) += lateral_rate(1) * path.dt;
    } else {
      stress = m.update(stress, kin.strain_rate, kin.spin, path.dt, state);
      strain += kin.strain_rate * path.dt;
    }
    if (n % path.output_every == 0 || n == path.steps)
      rows.push_back(make_row(m, static_cast<Real>(n) * path.dt, strain, stress, state));
  }
  return rows;
}

void validate(const StrainPath& p) {
  if (!(p.steps >= 1)) throw std::invalid_argument(fmt::format("material point: steps = {} must be >= 1", p.steps));
  if (!(p.dt > 0.0) || !std::isfinite(p.dt))
    throw std::invalid_argument(fmt::format("material point: dt = {} must be > 0 and finite", p.dt));
  if (!std::isfinite(p.rate) || p.rate == 0.0)
    throw std::invalid_argument(fmt::format("material point: rate = {} must be finite and non-zero", p.rate));
  if (!(p.output_every >= 1))
    throw std::invalid_argument(fmt::format("material point: output_every = {} must be >= 1", p.output_every));
  if (!p.initial_stress.allFinite()) throw std::invalid_argument("material point: initial_stress must be finite");
}

}  // namespace

std::string_view to_string(StrainPathKind kind) {
  switch (kind) {
    case StrainPathKind::simple_shear:
      return "simple_shear";
    case StrainPathKind::triaxial:
      return "triaxial";
    case StrainPathKind::oedometer:
      return "oedometer";
  }
  throw std::invalid_argument(fmt::format("kind = {} is not a StrainPathKind", static_cast<int>(kind)));
}

const std::vector<std::string>& strain_path_names() {
  static const std::vector<std::string> names = {"simple_shear", "triaxial", "oedometer"};
  return names;
}

std::vector<MaterialPointRow> run_material_point(const PointMaterial& material, const StrainPath& path) {
  validate(path);
  return std::visit([&](const auto& m) { return run(m, path); }, material);
}

std::string describe(const PointMaterial& material) {
  if (const auto* dp = std::get_if<DruckerPrager>(&material)) {
    const auto& p = dp->params();
    return fmt::format(
        "drucker_prager E = {} Pa, nu = {}, phi = {} deg, c = {} Pa, psi = {} deg, fit = {}, tension_cracking = {}, "
        "stress_update = {}; K = {} Pa, G = {} Pa, alpha_phi = {}, alpha_psi = {}, k_c = {} Pa",
        p.E, p.nu, p.phi_deg, p.c, p.psi_deg, to_string(p.fit), p.tension_cracking, to_string(p.stress_update),
        dp->bulk_modulus(), dp->shear_modulus(), dp->alpha_phi(), dp->alpha_psi(), dp->k_c());
  }
  const auto& le = std::get<LinearElastic>(material);
  return fmt::format("linear_elastic E = {} Pa, nu = {}; K = {} Pa, G = {} Pa", le.params().E, le.params().nu,
                     le.bulk_modulus(), le.shear_modulus());
}

std::string describe(const StrainPath& path) {
  return fmt::format(
      "{} rate = {} 1/s, dt = {} s, steps = {} (final strain measure {}), initial_stress = [{}, {}, {}] Pa",
      to_string(path.kind), path.rate, path.dt, path.steps, path.rate * path.dt * static_cast<Real>(path.steps),
      path.initial_stress(0, 0), path.initial_stress(1, 1), path.initial_stress(2, 2));
}

DruckerPragerParams read_drucker_prager_params(const io::Config& material) {
  DruckerPragerParams p;
  p.E = material.real("E", io::Bounds::positive());
  p.nu = material.real("nu", io::Bounds::open(-1.0, 0.5));
  p.phi_deg = material.real("phi", io::Bounds::half_open(0.0, 90.0));
  p.c = material.real("c", io::Bounds::non_negative());
  p.psi_deg = material.real("psi", io::Bounds::half_open(0.0, 90.0));
  if (p.psi_deg > p.phi_deg) material.fail("psi", fmt::format("= {} must be <= phi = {}", p.psi_deg, p.phi_deg));
  if (p.phi_deg == 0.0 && p.c == 0.0) material.fail("c", "= 0 with phi = 0 leaves no shear strength");
  p.fit = parse_dp_fit(material.choice("fit", dp_fit_names()));
  p.tension_cracking = material.boolean_or("tension_cracking", true);
  p.stress_update = parse_dp_stress_update(material.choice_or("stress_update", dp_stress_update_names(), "bui2008"));
  return p;
}

LinearElasticParams read_linear_elastic_params(const io::Config& material) {
  LinearElasticParams p;
  p.E = material.real("E", io::Bounds::positive());
  p.nu = material.real("nu", io::Bounds::open(-1.0, 0.5));
  return p;
}

PointMaterial read_point_material(const io::Config& material) {
  const std::string model = material.choice("model", {DruckerPrager::name, LinearElastic::name});
  try {
    if (model == DruckerPrager::name) return DruckerPrager(read_drucker_prager_params(material));
    return LinearElastic(read_linear_elastic_params(material));
  } catch (const std::invalid_argument& e) {  // the readers check ranges first; this is a second line
    throw io::CaseFileError(fmt::format("{}: [{}] {}", material.source(), material.path(), e.what()));
  }
}

StrainPath read_strain_path(const io::Config& path) {
  StrainPath p;
  const std::string kind = path.choice("kind", strain_path_names());
  p.kind = kind == "simple_shear" ? StrainPathKind::simple_shear
           : kind == "triaxial"   ? StrainPathKind::triaxial
                                  : StrainPathKind::oedometer;
  p.rate = path.real("rate");
  if (p.rate == 0.0) path.fail("rate", "= 0 must be non-zero");
  p.steps = path.integer("steps", 1, 1'000'000'000);
  p.dt = path.real("dt", io::Bounds::positive());
  const auto s0 = path.reals("initial_stress");
  if (s0.size() != 3)
    path.fail("initial_stress", fmt::format("must hold 3 numbers [sxx, syy, szz], got {}", s0.size()));
  p.initial_stress = Tensor3::Zero();
  for (int i = 0; i < 3; ++i) p.initial_stress(i, i) = s0[static_cast<std::size_t>(i)];
  p.output_every = path.integer_or("output_every", 1, 1, 1'000'000'000);
  return p;
}

MaterialPointSetup read_material_point(const io::Config& file) {
  MaterialPointSetup setup{read_point_material(file.table("material")), read_strain_path(file.table("path"))};
  file.check_all_used();
  return setup;
}

MaterialPointSetup load_material_point(const std::filesystem::path& file) {
  return read_material_point(io::Config::load(file));
}

void write_material_point_csv(const std::filesystem::path& file, const std::vector<MaterialPointRow>& rows,
                              const std::vector<std::string>& comments) {
  std::ofstream os(file);
  if (!os) throw std::runtime_error(fmt::format("material point: cannot write '{}'", file.string()));
  for (const auto& c : comments) os << "# " << c << '\n';
  os << "time,exx,eyy,ezz,exy,eyz,exz,sxx,syy,szz,sxy,syz,sxz,I1,sqrtJ2,p,q,f,plastic,yielded,gamma_p,epsv_p\n";
  os << std::setprecision(17);
  for (const auto& r : rows) {
    const Tensor3& e = r.strain;
    const Tensor3& s = r.stress;
    const std::array<Real, 18> v = {r.time,  e(0, 0), e(1, 1), e(2, 2), e(0, 1), e(1, 2),   e(0, 2), s(0, 0), s(1, 1),
                                    s(2, 2), s(0, 1), s(1, 2), s(0, 2), r.i1,    r.sqrt_j2, r.p,     r.q,     r.f};
    for (const Real x : v) os << x << ',';
    os << (r.plastic ? 1 : 0) << ',' << (r.yielded ? 1 : 0) << ',' << r.plastic_shear_strain << ','
       << r.plastic_volumetric_strain << '\n';
  }
  os.flush();
  if (!os) throw std::runtime_error(fmt::format("material point: error writing '{}'", file.string()));
}

}  // namespace sph
