#include "convergence.hpp"

#include <cmath>
#include <stdexcept>

namespace sph::verify {

Line fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("fit_line: x and y differ in length");
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const auto n = static_cast<double>(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return {(sy - b * sx) / n, b};
}

double observed_order(const std::vector<double>& dx, const std::vector<double>& err) {
  if (dx.size() != err.size()) throw std::invalid_argument("observed_order: dx and err differ in length");
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t k = 0; k < dx.size(); ++k) {
    if (!(err[k] > 0.0) || !(dx[k] > 0.0)) continue;
    const double x = std::log(dx[k]), y = std::log(err[k]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++n;
  }
  if (n < 2) return std::nan("");
  const double denom = n * sxx - sx * sx;
  if (denom == 0.0) return std::nan("");
  return (n * sxy - sx * sy) / denom;
}

GridConvergence grid_convergence(double f1, double f2, double f3, double r) {
  if (!(r > 1.0)) throw std::invalid_argument("grid_convergence: refinement ratio must be > 1");
  GridConvergence g;
  const double e21 = f2 - f1, e32 = f3 - f2;
  g.monotone = e21 * e32 > 0.0;
  if (e21 == 0.0) {
    g.order = std::nan("");
    g.extrapolated = f1;
    g.gci_fine = 0.0;
    return g;
  }
  g.order = std::log(std::abs(e32 / e21)) / std::log(r);
  const double rp = std::pow(r, g.order);
  g.extrapolated = f1 + (f1 - f2) / (rp - 1.0);
  g.gci_fine = 1.25 * std::abs((f1 - f2) / f1) / (rp - 1.0);
  return g;
}

}  // namespace sph::verify
