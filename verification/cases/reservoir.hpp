#pragma once
/// Shared by the soil-water cases (falling_head, sheet_pile_seepage, consolidation): starting a reservoir below the
/// level of the case file's water block, reading a free water level, and the K0 effective-stress state of a
/// saturated layer.
#include <sph/scheme/simulation.hpp>

#include <algorithm>
#include <vector>

namespace sph::verify {

/// Removes the water particles of `F` at x < x_max whose cell (of spacing dx) reaches above `level`, so that the
/// reservoir there starts at that level; ids (the original indices that error messages name) and porosities
/// follow the kept particles.
template <int Dim>
void drain_above(FluidSet<Dim>& F, Real x_max, Real level, Real dx) {
  const auto& w = F.particles;
  ParticleSet<Dim> kept(w.name(), ParticleKind::fluid);
  std::vector<Real> porosity;
  for (Index i = 0; i < w.size(); ++i) {
    if (w.x[i][0] < x_max && w.x[i][1] + 0.5 * dx > level + 1e-9) continue;
    const Index j = kept.add(w.x[i], w.mass[i], w.rho[i]);
    kept.id[static_cast<std::size_t>(j)] = w.id[i];
    porosity.push_back(F.porosity_of(i));
  }
  F.particles = std::move(kept);
  F.porosity = std::move(porosity);
}

/// Level of a free water surface over x in (x0, x1): the mean height of the top particle row (the particles within
/// dx/2 of the highest) plus dx/2.
template <int Dim>
Real free_surface_level(const ParticleSet<Dim>& p, Real x0, Real x1, Real dx) {
  Real top = -1e300;
  for (Index i = 0; i < p.size(); ++i)
    if (p.x[i][0] > x0 && p.x[i][0] < x1) top = std::max(top, p.x[i][1]);
  Real s = 0;
  int n = 0;
  for (Index i = 0; i < p.size(); ++i)
    if (p.x[i][0] > x0 && p.x[i][0] < x1 && p.x[i][1] > top - 0.5 * dx) {
      s += p.x[i][1];
      ++n;
    }
  return s / n + 0.5 * dx;
}

/// Effective stress growing linearly below the surface y_top: sigma'_v = -unit_weight d, sigma'_h = sigma'_z =
/// K0 sigma'_v (compression negative), d = y_top - y; the particles' mean pressure follows.
template <int Dim>
void set_k0_stress(ParticleSet<Dim>& s, Real y_top, Real unit_weight, Real K0) {
  for (Index i = 0; i < s.size(); ++i) {
    const Real sv = -unit_weight * (y_top - s.x[i][1]);
    s.stress[i] = Tensor3::Zero();
    s.stress[i].diagonal() << K0 * sv, sv, K0 * sv;
    s.pressure[i] = -s.stress[i].trace() / 3.0;
  }
}

}  // namespace sph::verify
