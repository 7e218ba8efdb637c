#pragma once
/// A set of particles stored as a structure of arrays: one contiguous std::vector per field.
///
/// A simulation holds several sets (soil, water, walls, rigid bodies); each is one ParticleSet with
/// its own name and kind. `resize` sizes every field the kind uses, so an index valid for one of them is valid
/// for all; the fields a kind does not use stay empty (a fluid has no stress, normal, vbc or plastic strain; a
/// soil no normal or vbc), which saves 104 B per water particle and 32 B per soil particle in 2-D.
#include <sph/core/types.hpp>

#include <string>
#include <utility>
#include <vector>

namespace sph {

/// Which fields a set carries: `all` (the default, for sets built by hand), or only what the scheme uses.
enum class ParticleKind { all, fluid, soil, boundary };

template <int Dim>
class ParticleSet {
 public:
  static_assert(Dim >= 1 && Dim <= 3, "ParticleSet supports 1, 2 and 3 dimensions");
  static constexpr int dim = Dim;

  explicit ParticleSet(std::string name = "particles", ParticleKind kind = ParticleKind::all)
      : name_(std::move(name)), kind_(kind) {}

  const std::string& name() const { return name_; }
  bool has_stress() const { return kind_ != ParticleKind::fluid; }
  bool has_wall_fields() const { return kind_ == ParticleKind::all || kind_ == ParticleKind::boundary; }
  Index size() const { return static_cast<Index>(x.size()); }
  bool empty() const { return x.empty(); }

  /// Resize every field to n particles; new particles are zero-initialised.
  void resize(Index n) {
    const auto un = static_cast<std::size_t>(n);
    x.resize(un, Vec<Dim>::Zero());
    v.resize(un, Vec<Dim>::Zero());
    mass.resize(un, 0.0);
    rho.resize(un, 0.0);
    pressure.resize(un, 0.0);
    if (has_stress()) stress.resize(un, Tensor3::Zero());
    dvdt.resize(un, Vec<Dim>::Zero());
    drhodt.resize(un, 0.0);
    vxsph.resize(un, Vec<Dim>::Zero());
    if (has_wall_fields()) {
      normal.resize(un, Vec<Dim>::Zero());
      vbc.resize(un, Vec<Dim>::Zero());
    }
    if (has_stress()) plastic_strain.resize(un, 0.0);
    const auto old = id.size();
    id.resize(un, 0);
    for (std::size_t k = old; k < un; ++k) id[k] = static_cast<Index>(k);
  }

  /// Append one particle at position `pos` with mass `m` and density `density`; returns its index.
  Index add(const Vec<Dim>& pos, Real m, Real density) {
    const Index i = size();
    resize(i + 1);
    x[static_cast<std::size_t>(i)] = pos;
    mass[static_cast<std::size_t>(i)] = m;
    rho[static_cast<std::size_t>(i)] = density;
    return i;
  }

  // Fields (public: the harness and writers read them by name; physics functors write them).
  std::vector<Vec<Dim>> x;      ///< position [m]
  std::vector<Vec<Dim>> v;      ///< velocity [m/s]
  std::vector<Real> mass;       ///< mass [kg] (per unit length in 2-D, per unit area in 1-D)
  std::vector<Real> rho;        ///< density [kg/m^3]
  std::vector<Real> pressure;   ///< pressure [Pa], compression positive
  std::vector<Tensor3> stress;  ///< Cauchy stress [Pa], tension positive, 3x3 also in 2-D

  // Rates and corrections written by the scheme each step.
  std::vector<Vec<Dim>> dvdt;   ///< acceleration [m/s^2]
  std::vector<Real> drhodt;     ///< density rate [kg/m^3/s]
  std::vector<Vec<Dim>> vxsph;  ///< XSPH velocity correction added to v when moving [m/s]

  // Boundary particles (walls, rigid bodies): outward normal of the wall surface and the velocity that
  // neighbours see in viscous terms (Adami et al. 2012 extrapolation). Unused by other sets.
  std::vector<Vec<Dim>> normal;
  std::vector<Vec<Dim>> vbc;

  /// Accumulated equivalent plastic shear strain (solids; the "accumulated shear strain" of the figures).
  std::vector<Real> plastic_strain;

  std::vector<Index> id;  ///< original index, stable under reordering (named in error messages)

 private:
  std::string name_;
  ParticleKind kind_ = ParticleKind::all;
};

}  // namespace sph
