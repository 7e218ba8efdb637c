#include "steady_seepage.hpp"

#include <fmt/format.h>
#include <gsl/gsl_mode.h>
#include <gsl/gsl_sf_ellint.h>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace sph::verify::analytic {

namespace {

/// v / dx as a whole number of cells; anything else is an error naming the quantity.
int cells(Real v, Real dx, const char* what) {
  const double n = std::round(v / dx);
  if (!(std::abs(n * dx - v) <= 1e-9 * std::max(1.0, std::abs(v))))
    throw std::invalid_argument(
        fmt::format("steady seepage: {} = {} m is not a whole number of cells of {} m", what, v, dx));
  return static_cast<int>(n);
}

}  // namespace

SteadySeepage solve_sheet_pile(const SheetPileSection& s, Real dx) {
  if (!(dx > 0.0)) throw std::invalid_argument(fmt::format("steady seepage: spacing = {} must be > 0", dx));
  if (!(s.permeability > 0.0))
    throw std::invalid_argument(fmt::format("steady seepage: permeability = {} must be > 0", s.permeability));
  if (!(s.embedment > 0.0 && s.embedment < s.thickness))
    throw std::invalid_argument(
        fmt::format("steady seepage: embedment = {} m must lie in (0, thickness = {} m)", s.embedment, s.thickness));
  SteadySeepage out;
  out.spacing = dx;
  out.nx = cells(s.length, dx, "length");
  out.ny = cells(s.thickness, dx, "thickness");
  const int left = cells(s.pile_x - 0.5 * s.pile_width, dx, "pile_x - pile_width/2");   // first pile column
  const int right = cells(s.pile_x + 0.5 * s.pile_width, dx, "pile_x + pile_width/2");  // first column past it
  const int d = cells(s.embedment, dx, "embedment");
  const int half_d = cells(0.5 * s.embedment, dx, "embedment/2 (the prism's width)");
  if (left < 1 || right + half_d > out.nx)
    throw std::invalid_argument(fmt::format(
        "steady seepage: the pile at x = {} m and its prism do not fit in length {} m", s.pile_x, s.length));
  const int nx = out.nx, ny = out.ny, tip = ny - d;  // rows j >= tip lie beside the pile
  auto in_pile = [&](int i, int j) { return j >= tip && i >= left && i < right; };
  // A barrier between columns i - 1 and i (a thin pile lies on the line i = left = right).
  auto blocked = [&](int i, int j) { return j >= tip && i == left && left == right; };

  std::vector<int> id(static_cast<std::size_t>(nx * ny), -1);
  int n = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (!in_pile(i, j)) id[static_cast<std::size_t>(j * nx + i)] = n++;
  auto at = [&](int i, int j) { return id[static_cast<std::size_t>(j * nx + i)]; };

  // Five-point finite volumes, conductance 1 between cells and 2 to a surface value half a cell away; k
  // cancels from the head and comes back in the fluxes.
  std::vector<Eigen::Triplet<Real>> a;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int c = at(i, j);
      if (c < 0) continue;
      Real diag = 0.0;
      auto link = [&](int i2, int j2, bool barrier) {
        if (i2 < 0 || i2 >= nx || j2 < 0 || j2 >= ny || barrier) return;  // impermeable side, base or pile face
        const int o = at(i2, j2);
        if (o < 0) return;
        a.emplace_back(c, o, -1.0);
        diag += 1.0;
      };
      link(i - 1, j, blocked(i, j));
      link(i + 1, j, blocked(i + 1, j));
      link(i, j - 1, false);
      link(i, j + 1, false);
      if (j == ny - 1) {  // the soil surface: upstream or downstream of the pile
        diag += 2.0;
        if (i < left) rhs[c] += 2.0 * s.head;
      }
      a.emplace_back(c, c, diag);
    }
  Eigen::SparseMatrix<Real> A(n, n);
  A.setFromTriplets(a.begin(), a.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<Real>> solver(A);
  if (solver.info() != Eigen::Success) throw std::runtime_error("steady seepage: the sparse factorisation failed");
  const Eigen::VectorXd h = solver.solve(rhs);

  out.head.assign(static_cast<std::size_t>(nx * ny), std::numeric_limits<Real>::quiet_NaN());
  for (int k = 0; k < nx * ny; ++k)
    if (id[static_cast<std::size_t>(k)] >= 0)
      out.head[static_cast<std::size_t>(k)] = h[id[static_cast<std::size_t>(k)]];
  auto head = [&](int i, int j) { return out.head[static_cast<std::size_t>(j * nx + i)]; };

  const Real k = s.permeability;
  for (int i = 0; i < nx; ++i) {
    const Real top = head(i, ny - 1);
    if (i < left) out.inflow += 2.0 * k * (s.head - top);
    if (i >= right) {
      out.discharge += 2.0 * k * top;
      out.surface_x.push_back((i + 0.5) * dx);
      out.surface_gradient.push_back(top / (0.5 * dx));
    }
  }
  out.exit_gradient = out.surface_gradient.front();
  Real base = 0.0;
  for (int i = right; i < right + half_d; ++i) base += 0.5 * (head(i, tip - 1) + head(i, tip));
  out.prism_gradient = base / half_d / s.embedment;
  return out;
}

HarrThinPile harr_thin_pile(Real thickness, Real embedment, Real head, Real permeability) {
  if (!(embedment > 0.0 && embedment < thickness))
    throw std::invalid_argument(
        fmt::format("Harr: embedment = {} m must lie in (0, thickness = {} m)", embedment, thickness));
  const Real lambda = std::sin(std::numbers::pi * embedment / (2.0 * thickness));
  const Real lambda_c = std::sqrt(1.0 - lambda * lambda);
  const Real K = gsl_sf_ellint_Kcomp(lambda, GSL_PREC_DOUBLE);
  const Real Kc = gsl_sf_ellint_Kcomp(lambda_c, GSL_PREC_DOUBLE);
  return {std::numbers::pi * head / (4.0 * thickness * lambda * K), permeability * head * Kc / (2.0 * K)};
}

}  // namespace sph::verify::analytic
