#pragma once
/// Shared by the soil-water cases (falling_head, sheet_pile_seepage): starting a reservoir below the level of
/// the case file's water block.
#include <sph/scheme/simulation.hpp>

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

}  // namespace sph::verify
